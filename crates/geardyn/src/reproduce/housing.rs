//! Seed 001's finite-element side, as far as the seed allows (issue 17, item 6):
//! the representative housing's free–free modes as the seed's hammer test is run,
//! beside Table 1 and its mode types, and the reducer coupled to the housing on
//! its bench at the sensor points 4 and 5 beside Fig. 8.
//!
//! Rows to add to the reducer section ([`super::reducer`]); the meshes are the
//! committed quadratic tetrahedral housing of `crates/geardyn/tests/data/`
//! (`scenarios/housing-tet10.toml`), coarse enough to run in well under a minute
//! in release.
use super::sig3;
use crate::fem::couple::{
    couple, coupled_modes, coupled_transient, CoupledModes, CoupledTransient,
};
use crate::fem::{HousingModes, ModeKind};
use crate::integrate::Monitor;
use crate::model::planetary::analysis::ChannelStats;
use crate::reference::seed_001 as seed;
use crate::reference::Comparison;
use crate::scenario::housing::{repository_root, HousingFile};
use crate::scenario::housing_coupling::{CouplingFile, COUPLED_TOML};
use crate::Result;

/// The housing file of the reproduction (quadratic tetrahedra, free–free).
pub const HOUSING_TET10_TOML: &str = include_str!("../../../../scenarios/housing-tet10.toml");

/// Seed 001 §4.4.2: the kinds of the six modes of Table 1, in order ("the first and
/// second modes of vibration are axial bending, … third and fourth … axial torsion,
/// … fifth and sixth … axial compression").
pub const TABLE_1_KINDS: [&str; 6] = [
    "bending",
    "bending",
    "torsion",
    "torsion",
    "axial compression",
    "axial compression",
];

/// Seed 001 §5.3, Fig. 8a: bench (test) acceleration at point 4, Y, as read from the text.
pub const FIG_8A_TEST_RANGE: &str = "−4 … 3 (mean ≈ −1) m/s²";
/// Seed 001 §5.3, Fig. 8b: bench (test) acceleration at point 5, Y.
pub const FIG_8B_TEST_RANGE: &str = "−3 … 2 (mean ≈ −0.5) m/s²";

/// The geometry of the representative housing (tools/mesh/housing.py `HOUSING`,
/// reasons in docs/models/housing.md), as stated in the report.
pub const GEOMETRY: &str = "casing bore radius 245 mm (takes the Table 3 rings, pitch diameters 460/464 mm), \
outer radius 280 mm (the sensor radius), length 420 mm, 25 mm end walls and a diaphragm at x = 190 mm, \
bearing bores of radius 60/75/90 mm in 60 mm bosses, 320 mm flanges, 8 axial ribs, two feet on a base at z = −330 mm, \
cast steel E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³; sensors 4 and 5 on the casing top at x = 95 and 305 mm";

/// The results behind the housing rows.
#[derive(Debug, Clone)]
pub struct HousingResults {
    /// Free–free modes of the housing.
    pub modes: HousingModes,
    /// Modes of the reducer in its housing on the bench.
    pub coupled_modes: CoupledModes,
    /// The coupled transient.
    pub time: CoupledTransient,
}

/// The housing rows and their Markdown paragraph.
#[derive(Debug, Clone)]
pub struct HousingRows {
    /// Markdown: what was run, the geometry, how to read the rows.
    pub markdown: String,
    /// Seed values beside ours.
    pub comparisons: Vec<Comparison>,
    /// The results they come from.
    pub results: HousingResults,
}

fn range(s: Option<&ChannelStats>) -> String {
    s.map_or("—".into(), |s| {
        format!(
            "{:.2} … {:.2} (mean {:.2}) m/s²",
            s.stats.min, s.stats.max, s.stats.mean
        )
    })
}

fn find<'a>(v: &'a [ChannelStats], ch: &str) -> Option<&'a ChannelStats> {
    v.iter().find(|c| c.channel == ch)
}

/// The free–free housing file of the reproduction.
pub fn housing_file() -> HousingFile {
    HousingFile::parse(
        HOUSING_TET10_TOML,
        "scenarios/housing-tet10.toml",
        &repository_root(),
    )
    .expect("the built-in tet10 housing scenario parses")
}

/// The coupling of the reproduction: `scenarios/housing-coupled.toml` on the tet10 housing.
pub fn coupling_file() -> CouplingFile {
    let text = COUPLED_TOML.replace(
        "housing = \"scenarios/housing.toml\"",
        "housing = \"scenarios/housing-tet10.toml\"",
    );
    CouplingFile::parse(
        &text,
        "scenarios/housing-coupled.toml (tet10 housing)",
        &repository_root(),
    )
    .expect("the built-in coupling scenario parses")
}

/// Runs the free–free modes, the coupled modes and the coupled transient and
/// builds the rows (seed Table 1 and its mode kinds, Fig. 8).
pub fn housing(monitor: &dyn Monitor) -> Result<HousingRows> {
    let file = housing_file();
    let modes = crate::fem::modes(&file)?;
    let elastic: Vec<(f64, &ModeKind)> = modes
        .frequencies_hz
        .iter()
        .zip(&modes.kinds)
        .skip(modes.rigid_body_modes)
        .map(|(f, k)| (*f, k))
        .collect();
    let mut cmp = Vec::new();
    for k in 0..6 {
        let fe = seed::TABLE_1_FE_HZ[k];
        let test = seed::TABLE_1_TEST_HZ[k];
        if let Some((f, kind)) = elastic.get(k) {
            cmp.push(Comparison {
                seed_value: Some(test),
                ours_value: Some(*f),
                unit: "Hz".into(),
                relative_difference: Some((f - test) / test),
                ..Comparison::text(
                    format!(
                        "housing free–free elastic mode {} (Table 1, test / FE, {})",
                        k + 1,
                        TABLE_1_KINDS[k]
                    ),
                    format!("{test} / {fe} Hz"),
                    format!("{f:.1} Hz ({})", kind.kind),
                    format!(
                        "{:+.1} % vs test; our housing alone, not the seed's 29-part assembly",
                        100.0 * (f - test) / test
                    ),
                )
            });
        }
    }
    let top = elastic.last().map_or(0.0, |e| e.0);
    for kind in ["bending", "torsion", "axial compression"] {
        let seed_orders: Vec<usize> = (0..6).filter(|&k| TABLE_1_KINDS[k] == kind).collect();
        let seed_hz: Vec<String> = seed_orders
            .iter()
            .map(|&k| format!("{}", seed::TABLE_1_TEST_HZ[k]))
            .collect();
        let ours: Vec<String> = elastic
            .iter()
            .enumerate()
            .filter(|(_, (_, k))| k.kind == kind)
            .map(|(j, (f, _))| format!("{f:.0} Hz (elastic mode {})", j + 1))
            .collect();
        let global = format!("global {kind}");
        let by_sections: Vec<String> = modes
            .frequencies_hz
            .iter()
            .zip(&modes.sections)
            .skip(modes.rigid_body_modes)
            .enumerate()
            .filter(|(_, (_, s))| s.kind == global)
            .map(|(j, (f, s))| {
                format!(
                    "{f:.0} Hz (elastic mode {}, section share {:.2})",
                    j + 1,
                    s.section
                )
            })
            .collect();
        cmp.push(Comparison::text(
            format!(
                "mode type \"axial {kind}\" (Table 1, §4.4.2)",
                kind = kind.trim_start_matches("axial ")
            ),
            format!(
                "modes {} at {} Hz (test)",
                seed_orders
                    .iter()
                    .map(|k| (k + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                seed_hz.join(", ")
            ),
            format!(
                "harmonics: {}; rigid sections: {}",
                if ours.is_empty() {
                    format!(
                        "not among the lowest {} elastic modes (≤ {top:.0} Hz)",
                        elastic.len()
                    )
                } else {
                    ours.join(", ")
                },
                if by_sections.is_empty() {
                    "none".to_string()
                } else {
                    by_sections.join(", ")
                }
            ),
            "kinds by the shape's circumferential harmonics (fem::classify) and by rigid cross-sections \
             (fem::sections: 12 slabs, global when ≥ 50 % of the kinetic energy is rigid-section motion)",
        ));
    }
    // The reducer in its housing on the bench.
    let cf = coupling_file();
    let coupled = couple(&cf)?;
    let cmodes = coupled_modes(
        &coupled.model,
        &coupled.train,
        &coupled.reduction,
        cf.modes.count,
    )?;
    let first_housing = cmodes.modes.iter().find(|m| m.kind == "housing");
    cmp.push(Comparison::text(
        "coupled reducer + housing on the bench: lowest modes",
        "(FE modal analysis of the assembly, Table 1)",
        format!(
            "{:.1} Hz ({}), lowest housing-dominated {}",
            cmodes.modes[0].hz,
            cmodes.modes[0].kind,
            first_housing.map_or("none".into(), |m| format!("{:.1} Hz", m.hz))
        ),
        format!(
            "{} DOF: {} gear + {} housing (Craig–Bampton of {} FE DOF)",
            cmodes.dofs, cmodes.gear_dofs, cmodes.housing_dofs, coupled.fe_dofs
        ),
    ));
    let settings = coupled
        .planetary
        .transient_settings()
        .map_err(|e| crate::scenario::in_file(e, &cf.label))?;
    let time = coupled_transient(&coupled.model, &settings, monitor)?;
    for (j, point, fig, test, seed_swing, src) in [
        (
            1,
            4,
            seed::FIG_8A_RANGE,
            FIG_8A_TEST_RANGE,
            seed::FIG_8A_SWING,
            "Fig. 8a",
        ),
        (
            2,
            5,
            seed::FIG_8B_RANGE,
            FIG_8B_TEST_RANGE,
            seed::FIG_8B_SWING,
            "Fig. 8b",
        ),
    ] {
        let ch = format!("point_{point}_tangential");
        let ring = format!("s{j}_ring_sensor_acc");
        let sampled = find(&time.sensors, &ch);
        let swing = sampled.map_or(0.0, |s| s.stats.max - s.stats.min);
        cmp.push(Comparison::text(
            format!(
                "point {point}, housing surface Y (tangential), point-sampled at 512 Hz ({src})"
            ),
            format!("simulation {fig}; test {test}"),
            range(sampled),
            format!(
                "not tuned: {}× the seed's simulated swing",
                sig3(swing / seed_swing)
            ),
        ));
        cmp.push(Comparison::text(
            format!("point {point}, housing surface Y, anti-alias filtered to 512 Hz ({src})"),
            fig,
            range(find(&time.sensors_filtered, &ch)),
            "the bench's unfiltered 512 Hz sampling aliases the 385.8 Hz stage-1 mesh; this reading removes it",
        ));
        cmp.push(Comparison::text(
            format!("point {point}, housing surface Y at the record rate ({src})"),
            fig,
            range(find(&time.steady, &ch)),
            format!(
                "the ring body's formula in the same run: {}",
                range(find(&time.steady, &ring))
            ),
        ));
    }
    let (h, c) = (&modes, &coupled);
    let markdown = format!(
        "**Housing (finite elements, issue 17).** Seed 001 gives no housing drawing; the representative housing is \
built from the dimensions the seed implies ({GEOMETRY}). Mesh: {} nodes, {} DOF of quadratic tetrahedra, {:.0} kg \
(Gmsh, `tools/mesh/housing.py housing --size 0.05 --order 2`); run free–free as the seed's hammer test hangs the \
assembly on elastic strips, but of the housing alone (the seed tests the 29-part assembly with shafts, gears, \
bearings and covers). The rows give its lowest elastic modes beside Table 1 with the kinds found from the shapes, and \
whether the seed's three mode types (axial bending, torsion, compression) appear. Then the reducer of Table 3 in this \
housing, bolted to a rigid bench by its feet: the housing reduced by Craig–Bampton to its four bearing seats and two \
ring seats ({} coordinates), every sun, ring and carrier support moved from ground to its seat, {} coordinates in \
all; the transient at points 4 and 5 is the housing's own surface acceleration (recovery basis of the sensor nodes), \
tangential (the seed's Y), point-sampled at 512 Hz as the bench, anti-alias filtered to 512 Hz, and at the record \
rate. Housing damping (2 % modal) and the supports are our choices; the levels are reported, not tuned.\n",
        h.nodes,
        h.dofs,
        h.mass_kg,
        c.reduction.body.size,
        crate::system::StructuralSystem::dofs(&c.model),
    );
    Ok(HousingRows {
        markdown,
        comparisons: cmp,
        results: HousingResults {
            modes,
            coupled_modes: cmodes,
            time,
        },
    })
}
