//! Issue 14 items 4 and 5 on the files themselves: nothing malformed is
//! accepted silently, and every rejection names its dotted field, the value
//! (in the file's unit) and the valid range.
use geardyn::analysis::registry::Scenario;
use geardyn::integrate::Silent;
use geardyn::scenario::mechanism::{MechanismFile, GEARBOX_TOML};

/// The error of `text` as a mechanism file, parsed and built.
fn mechanism_error(text: &str) -> String {
    match MechanismFile::parse(text, "m.toml") {
        Err(e) => {
            assert!(e.is_input(), "{e}");
            e.to_string()
        }
        Ok(f) => {
            let e = f.build().expect_err("the file builds");
            assert!(e.is_input(), "{e}");
            e.to_string()
        }
    }
}

/// `[[element]]` tables are read by type with the path kept: a type error
/// inside one names `element[i].key` (and the line of its header), as the
/// other files do; so does a bad `type`, a nested gear field and a
/// contact-law field of a mesh.
#[test]
fn mechanism_element_errors_name_the_dotted_field() {
    // The first mesh's stiffness (line 44 of the example) as a string.
    let text = GEARBOX_TOML.replacen(
        "stiffness_n_per_m = 4.0e8",
        "stiffness_n_per_m = \"stiff\"",
        1,
    );
    let e = mechanism_error(&text);
    assert!(
        e.starts_with("m.toml: line 36: element[0].stiffness_n_per_m: invalid type: string"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "{e}");
    // An element-level field of the second mesh.
    let text = GEARBOX_TOML.replacen("module_mm = 4.0", "module_mm = true", 1);
    let e = mechanism_error(&text);
    assert!(
        e.contains("element[1].module_mm: invalid type: boolean"),
        "{e}"
    );
    // Nested: a gear's teeth.
    let text = GEARBOX_TOML.replacen("teeth = 63", "teeth = -63", 1);
    let e = mechanism_error(&text);
    assert!(e.contains("element[0].gear_2.teeth"), "{e}");
    // The type.
    let text = GEARBOX_TOML.replacen("type = \"bearing\"", "type = \"bering\"", 1);
    let e = mechanism_error(&text);
    assert!(e.contains("element[2].type") && e.contains("bering"), "{e}");
    let text = GEARBOX_TOML.replacen("type = \"bearing\"", "type = 3", 1);
    assert!(mechanism_error(&text).contains("element[2].type: invalid type: integer"));
    // An unknown key of a mesh lists the mesh's and the contact law's fields.
    let text = GEARBOX_TOML.replacen("backlash_um = 10.0", "backlash_mu = 10.0", 1);
    let e = mechanism_error(&text);
    assert!(
        e.contains("element[0]: unknown field `backlash_mu`")
            && e.contains("`module_mm`")
            && e.contains("`backlash_um`"),
        "{e}"
    );
    // A gear given as an array where the table is expected.
    let text = GEARBOX_TOML.replacen(
        "gear_1 = { body = \"input\", teeth = 21, axial_position_mm = 0.0 }",
        "gear_1 = [\"input\", 21, 0.0]",
        1,
    );
    let e = mechanism_error(&text);
    assert!(
        e.contains("element[0].gear_1: invalid type: array, expected a table"),
        "{e}"
    );
}

/// Absurd finite values in a mechanism file are refused at validation with
/// the field, the value in the file's unit and the bounds, before any
/// model is built or solved (issue 14 item 2).
#[test]
fn mechanism_values_beyond_any_mechanism_are_refused_with_bounds() {
    for (from, to, needles) in [
        (
            "stiffness_n_per_m = 4.0e8",
            "stiffness_n_per_m = 1e308",
            &["element[0].stiffness_n_per_m = 1e308 N/m", "1e15"][..],
        ),
        (
            "backlash_um = 15.0",
            "backlash_um = 1e300",
            &["element[1].backlash_um = 1e300 µm", "[0, 1000000]"][..],
        ),
        (
            "teeth = 76",
            "teeth = 4000000000",
            &["element[1].gear_2.teeth = 4e9", "10000"][..],
        ),
        (
            "reference_speed_rpm = 1500.0",
            "reference_speed_rpm = 1e300",
            &["mechanism.reference_speed_rpm = 1e300 rpm", "10000000"][..],
        ),
    ] {
        assert!(GEARBOX_TOML.contains(from), "{from} not in the example");
        let e = mechanism_error(&GEARBOX_TOML.replacen(from, to, 1));
        for n in needles {
            assert!(e.contains(n), "{to}: `{n}` not in: {e}");
        }
    }
    // A body's mass: 0 (no free translation) or within bounds.
    let f = MechanismFile::parse(GEARBOX_TOML, "m.toml").unwrap();
    let mut heavy = f.clone();
    heavy.body[0].mass_kg = 1e300;
    let e = heavy.build().unwrap_err().to_string();
    assert!(
        e.contains("body[0].mass_kg = 1e300 kg") && e.contains("10000000"),
        "{e}"
    );
    let mut run = f.clone();
    run.run.as_mut().unwrap().duration_s = 1e308;
    let e = run.validate_run().unwrap_err().to_string();
    assert!(e.contains("run.duration_s = 1e308 s"), "{e}");
    let mut run = f;
    run.run.as_mut().unwrap().sample_rate_hz = 1e308;
    let e = run.validate_run().unwrap_err().to_string();
    assert!(e.contains("run.sample_rate_hz = 1e308 Hz"), "{e}");
}

/// The hand-written element reader and the derived writer agree: every
/// example written back to TOML reads back equal (defaults, the contact
/// law's fields, optional fields).
#[test]
fn mechanism_files_round_trip_through_toml() {
    for (name, text) in geardyn::scenario::mechanism::EXAMPLES {
        let f = MechanismFile::parse(text, name).unwrap();
        let written = toml::to_string(&f).unwrap();
        let back = MechanismFile::parse(&written, name).unwrap();
        assert_eq!(f, back, "{name}");
    }
}

/// An array where a table is expected (`drive = [1, 2]`, which serde would
/// read as the table's fields in order), and a list of the wrong length
/// (`backlash_um = [1, 2, 3, 4]` for the two values of Figure 13): each is
/// an input error naming the field, through the registry and through the
/// CLI's loader.
#[test]
fn arrays_for_tables_and_lists_of_the_wrong_length_are_refused() {
    for (text, needles) in [
        ("drive = [1, 2]\n", &["drive", "expected a table"][..]),
        (
            "[nonlinear_effects]\nbacklash_um = [1.0, 2.0, 3.0, 4.0]\n",
            &["nonlinear_effects.backlash_um", "4"][..],
        ),
    ] {
        let s = Scenario::from_text("apvsa", text, "a.toml").unwrap();
        let e = s.validate().unwrap_err();
        assert!(e.is_input(), "{e}");
        let m = e.to_string();
        for n in needles {
            assert!(m.contains(n), "`{n}` not in: {m}");
        }
        assert!(s.run("stiffness", &Silent).is_err());
        let e = geardyn::scenario::load::load::<geardyn::scenario::apvsa::ApvsaScenario>(
            geardyn::scenario::apvsa::EXAMPLE_TOML,
            Some((text, "a.toml")),
            &[],
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("a.toml: ") && e.contains(needles[0]), "{e}");
    }
    // A table that is an inline table is still a table.
    let s = Scenario::from_text(
        "apvsa",
        "drive = { stiffness = 2.0e4, damping = 4.0 }\n",
        "a.toml",
    )
    .unwrap();
    s.validate().unwrap();
    // An array of tables given as a plain value, and an entry that is not a table.
    let e = Scenario::from_text("planetary", "stage = 3\n", "p.toml")
        .unwrap()
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("stage") && e.contains("array of tables"), "{e}");
}
