//! Loading a scenario: the model's defaults, a (possibly partial) file merged
//! onto them, and dotted-path overrides (`mesh.half_backlash_um=5`), in that
//! order; then one typed, validated struct.
//!
//! ```text
//! defaults (built-in TOML)  ←merge←  user file (any subset of the tables/fields)  ←set←  overrides
//! merge: tables merge key by key, recursively; any other value (numbers,
//!        strings, arrays, arrays of tables such as [[stage]]) replaces the default
//! path:  dotted keys with optional indices, e.g. `stage[0].sun_mesh.backlash_um`
//! ```
//! Every error names the input (file or `--set`), the field's dotted path as
//! written in the file, and what was expected; values then go through the
//! model's own validation (units and ranges).
use crate::{Error, Result};
use serde::de::DeserializeOwned;

/// A parsed override `path = value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Dotted path, e.g. `mesh.half_backlash_um` or `stage[1].planets`.
    pub path: String,
    /// The value (TOML: number, boolean, string, array, inline table).
    pub value: toml::Value,
}

impl Override {
    /// Parses `path=value`; the value is read as TOML (`5`, `1e-6`, `true`,
    /// `[1, 2]`, `"rk4"`), or as a bare string when it is not TOML (`rk4`).
    pub fn parse(text: &str) -> Result<Self> {
        let err = |m: String| Error::Scenario {
            file: "--set".into(),
            message: m,
        };
        let (path, value) = text.split_once('=').ok_or_else(|| {
            err(format!(
                "`{text}`: expected PATH=VALUE, e.g. mesh.half_backlash_um=5"
            ))
        })?;
        let path = path.trim().to_string();
        if path.is_empty() || path.split('.').any(|p| p.trim().is_empty()) {
            return Err(err(format!(
                "`{text}`: the path before `=` is empty or has an empty part"
            )));
        }
        let raw = value.trim();
        let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
            Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(raw.into())),
            Err(_) => toml::Value::String(raw.to_string()),
        };
        if let toml::Value::Float(f) = value {
            if !f.is_finite() {
                return Err(err(format!("{path} = {raw}: must be a finite number")));
            }
        }
        Ok(Override { path, value })
    }
}

/// One step of a dotted path.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn parse_path(path: &str) -> Result<Vec<Step>> {
    let bad = |why: &str| Error::Scenario {
        file: "--set".into(),
        message: format!("{path}: {why}"),
    };
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(bad("empty key"));
        }
        steps.push(Step::Key(key.to_string()));
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']').ok_or_else(|| bad("missing `]`"))?;
            let i: usize = r[..end]
                .trim()
                .parse()
                .map_err(|_| bad("index is not a number"))?;
            steps.push(Step::Index(i));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return Err(bad("unexpected text after `]`"));
        }
    }
    Ok(steps)
}

/// Sets `path` in `doc` to `value`. Tables on the way are created when
/// missing (an unknown field is then rejected by the schema, naming it);
/// indices must exist.
pub fn set_path(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<()> {
    let steps = parse_path(path)?;
    let err = |m: String| Error::Scenario {
        file: "--set".into(),
        message: format!("{path}: {m}"),
    };
    let mut root = toml::Value::Table(std::mem::take(doc));
    let result = walk(&mut root, &steps, value, "", &err);
    if let toml::Value::Table(t) = root {
        *doc = t;
    }
    result
}

fn walk(
    cur: &mut toml::Value,
    steps: &[Step],
    value: toml::Value,
    at: &str,
    err: &dyn Fn(String) -> Error,
) -> Result<()> {
    let Some((first, rest)) = steps.split_first() else {
        *cur = value;
        return Ok(());
    };
    let here = if at.is_empty() { "the scenario" } else { at };
    match first {
        Step::Key(k) => {
            let t = cur
                .as_table_mut()
                .ok_or_else(|| err(format!("{here} is not a table, cannot set `{k}` in it")))?;
            let child = t
                .entry(k.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            let next = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            walk(child, rest, value, &next, err)
        }
        Step::Index(i) => {
            let a = cur.as_array_mut().ok_or_else(|| {
                err(format!(
                    "{here} is not an array, cannot index it with [{i}]"
                ))
            })?;
            let n = a.len();
            let child = a.get_mut(*i).ok_or_else(|| {
                err(format!(
                    "index [{i}] is out of range: {here} has {n} entries"
                ))
            })?;
            walk(child, rest, value, &format!("{at}[{i}]"), err)
        }
    }
}

/// Merges `partial` onto `base`: tables key by key (recursively), every
/// other value replaces the base's.
pub fn merge(base: &mut toml::Table, partial: toml::Table) {
    for (k, v) in partial {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(p)) => merge(b, p),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// Defaults that a partial file replaces by giving what they derive from:
/// `(needs, derived)`: when the partial file gives, for every group of
/// `needs`, at least one of its fields, each `derived` field it does not give
/// is dropped from the defaults before [`merge`], so the model derives it
/// (what the file gives wins; what it leaves out is derived, not defaulted).
/// The spur pair's face width and material (docs/models/spur-pair.md):
/// inertias from `face_width_mm` and a density, the mean mesh stiffness from
/// `face_width_mm` and a Young's modulus, or from a stiffness table.
pub const DERIVED_DEFAULTS: &[(&[&[&str]], &[&str])] = &[
    (
        &[
            &["gears.face_width_mm"],
            &["gears.material", "gears.density_kg_m3"],
        ],
        &["gears.pinion_inertia", "gears.gear_inertia"],
    ),
    (
        &[
            &["gears.face_width_mm"],
            &["gears.material", "gears.youngs_modulus_gpa"],
        ],
        &["mesh.stiffness_mean"],
    ),
    (&[&["mesh.stiffness_table"]], &["mesh.stiffness_mean"]),
];

fn has_path(doc: &toml::Table, path: &str) -> bool {
    let mut t = doc;
    let mut parts = path.split('.').peekable();
    while let Some(p) = parts.next() {
        match (t.get(p), parts.peek()) {
            (Some(_), None) => return true,
            (Some(toml::Value::Table(inner)), Some(_)) => t = inner,
            _ => return false,
        }
    }
    false
}

fn remove_path(doc: &mut toml::Table, path: &str) {
    match path.split_once('.') {
        None => {
            doc.remove(path);
        }
        Some((head, rest)) => {
            if let Some(toml::Value::Table(inner)) = doc.get_mut(head) {
                remove_path(inner, rest);
            }
        }
    }
}

/// [`merge`] of a partial scenario onto a model's defaults, after dropping
/// the defaults the partial file asks to derive ([`DERIVED_DEFAULTS`]).
pub fn merge_scenario(base: &mut toml::Table, partial: toml::Table) {
    for (needs, derived) in DERIVED_DEFAULTS {
        if needs
            .iter()
            .all(|group| group.iter().any(|p| has_path(&partial, p)))
        {
            for d in derived.iter() {
                if !has_path(&partial, d) {
                    remove_path(base, d);
                }
            }
        }
    }
    merge(base, partial);
}

/// Parses TOML text as a document, with errors that name the file, the line
/// and column and, where the text shows it, the key.
pub fn parse_document(text: &str, label: &str) -> Result<toml::Table> {
    toml::from_str::<toml::Table>(text).map_err(|e| {
        let mut message = e.message().replace('\n', " ");
        if let Some(span) = e.span() {
            let start = span.start.min(text.len());
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            let key = key_at(text, start);
            message = match key {
                Some(k) => format!("line {line}, column {column}: `{k}`: {message}"),
                None => format!("line {line}, column {column}: {message}"),
            };
        }
        Error::Scenario {
            file: label.to_string(),
            message,
        }
    })
}

/// The dotted key of the line containing byte `at` (its table header and its
/// `key =`), as far as a line-based reading finds it.
fn key_at(text: &str, at: usize) -> Option<String> {
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let line = text[line_start..line_end].trim();
    let header = text[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    if line.starts_with('[') {
        return Some(
            line.trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string(),
        );
    }
    let key = line.split('=').next()?.trim();
    if key.is_empty() || key.starts_with('#') {
        return header;
    }
    Some(match header {
        Some(h) if !h.is_empty() => format!("{h}.{key}"),
        _ => key.to_string(),
    })
}

/// Deserialises `T` from a document, naming the failing field's dotted path.
/// A hand-written reader below a path (a mechanism file's `[[element]]`)
/// reports the rest of the path itself, as a message starting `.key: `; it is
/// joined on (`element[2]` + `.stiffness_n_per_m: …`).
pub fn from_document<T: DeserializeOwned>(doc: toml::Table, label: &str) -> Result<T> {
    serde_path_to_error::deserialize(doc).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let message = inner.message().replace('\n', " ");
        let top = path.is_empty() || path == ".";
        Error::Scenario {
            file: label.to_string(),
            message: match message.strip_prefix('.') {
                Some(rest) if top => rest.to_string(),
                Some(_) => format!("{path}{message}"),
                None if top => message,
                None => format!("{path}: {message}"),
            },
        }
    })
}

/// Checks that every table of `template` (a model's built-in scenario) is a
/// table in `doc` too, and every array of tables an array of tables, at any
/// depth (issue 14 item 4): serde reads a struct from an array as well, so
/// without this `drive = [1, 2]` would silently be `stiffness = 1, damping
/// = 2`. The entries of an array of tables are checked against the tables
/// of all the template's entries. Errors name `label` and the dotted path.
pub fn check_tables(template: &toml::Table, doc: &toml::Table, label: &str) -> Result<()> {
    check_tables_at(template, doc, "").map_err(|message| Error::Scenario {
        file: label.to_string(),
        message,
    })
}

fn check_tables_at(
    template: &toml::Table,
    doc: &toml::Table,
    at: &str,
) -> std::result::Result<(), String> {
    use toml::Value as V;
    for (k, t) in template {
        let path = if at.is_empty() {
            k.clone()
        } else {
            format!("{at}.{k}")
        };
        let Some(v) = doc.get(k) else { continue };
        match (t, v) {
            (V::Table(t), V::Table(v)) => check_tables_at(t, v, &path)?,
            (V::Table(_), other) => {
                let hint = if path.contains('[') {
                    String::new()
                } else {
                    format!(" (`[{path}]` or `{k} = {{ … }}`)")
                };
                return Err(format!(
                    "{path}: invalid type: {}, expected a table{hint}",
                    other.type_str()
                ));
            }
            (V::Array(ts), v) if !ts.is_empty() && ts.iter().all(|x| x.is_table()) => {
                let V::Array(entries) = v else {
                    return Err(format!(
                        "{path}: invalid type: {}, expected an array of tables (`[[{path}]]`)",
                        v.type_str()
                    ));
                };
                // One template holding every table-valued key of the entries.
                let mut union = toml::Table::new();
                for x in ts.iter().filter_map(|x| x.as_table()) {
                    for (key, value) in x {
                        if value.is_table() || value.is_array() {
                            union.entry(key.clone()).or_insert_with(|| value.clone());
                        }
                    }
                }
                for (i, e) in entries.iter().enumerate() {
                    match e {
                        V::Table(e) => check_tables_at(&union, e, &format!("{path}[{i}]"))?,
                        other => {
                            return Err(format!(
                                "{path}[{i}]: invalid type: {}, expected a table (`[[{path}]]`)",
                                other.type_str()
                            ))
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// The scenario of type `T`: `defaults` (built-in TOML), the file `text`
/// (labelled `label`; any subset of the defaults' tables and fields) merged
/// onto them, then `overrides`. Errors name `label` (or `--set`) and the
/// field's path. The model's own range checks run when the caller builds
/// its parameters.
pub fn load<T: DeserializeOwned>(
    defaults: &str,
    file: Option<(&str, &str)>,
    overrides: &[Override],
) -> Result<(T, String)> {
    let mut doc = parse_document(defaults, "built-in defaults")?;
    let mut label = "built-in defaults".to_string();
    if let Some((text, name)) = file {
        merge_scenario(&mut doc, parse_document(text, name)?);
        label = name.to_string();
    }
    for o in overrides {
        set_path(&mut doc, &o.path, o.value.clone())?;
    }
    if !overrides.is_empty() {
        label = format!("{label} (with --set)");
    }
    check_tables(
        &parse_document(defaults, "built-in defaults")?,
        &doc,
        &label,
    )?;
    Ok((from_document(doc, &label)?, label))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::spur_pair::{SpurPairScenario, EXAMPLE_TOML};

    #[test]
    fn a_partial_file_and_overrides_change_only_their_fields() {
        let partial = "[mesh]\nhalf_backlash_um = 20.0\n";
        let sets = [
            Override::parse("load.speed_rpm=4500").unwrap(),
            Override::parse("solver.method=rk4").unwrap(),
        ];
        let (s, label): (SpurPairScenario, _) =
            load(EXAMPLE_TOML, Some((partial, "p.toml")), &sets).unwrap();
        let base = SpurPairScenario::example();
        assert_eq!(s.mesh.half_backlash_um, 20.0);
        assert_eq!(s.load.speed_rpm, 4500.0);
        assert_eq!(s.solver.method, crate::scenario::solver::MethodName::Rk4);
        assert_eq!(s.mesh.damping_ratio, base.mesh.damping_ratio);
        assert_eq!(s.gears, base.gears);
        assert!(label.contains("p.toml") && label.contains("--set"));
    }

    #[test]
    fn errors_name_the_field_path() {
        let e = load::<SpurPairScenario>(
            EXAMPLE_TOML,
            Some(("[mesh]\nstiffness_mean = \"x\"\n", "t.toml")),
            &[],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("t.toml") && e.contains("mesh.stiffness_mean"),
            "{e}"
        );
        let e = load::<SpurPairScenario>(
            EXAMPLE_TOML,
            Some(("[gears]\npinion_teeth = 3\npinion_teeth = 4\n", "d.toml")),
            &[],
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("d.toml") && e.contains("gears.pinion_teeth"),
            "{e}"
        );
        let e = load::<SpurPairScenario>(
            EXAMPLE_TOML,
            None,
            &[Override::parse("mesh.stifness=1").unwrap()],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("stifness"), "{e}");
        let e = load::<SpurPairScenario>(
            EXAMPLE_TOML,
            None,
            &[Override::parse("gears.pinion_teeth=-3").unwrap()],
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("gears.pinion_teeth"), "{e}");
        assert!(Override::parse("no-equals").is_err());
        assert!(Override::parse("a.b=nan").is_err());
    }

    #[test]
    fn indexed_paths_reach_arrays_of_tables() {
        let mut doc = parse_document("[[stage]]\nx = 1\n[[stage]]\nx = 2\n", "s").unwrap();
        set_path(&mut doc, "stage[1].x", toml::Value::Integer(5)).unwrap();
        assert_eq!(
            doc["stage"].as_array().unwrap()[1]["x"].as_integer(),
            Some(5)
        );
        let e = set_path(&mut doc, "stage[7].x", toml::Value::Integer(5)).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
    }

    /// A partial file that gives face width and material derives the
    /// inertias and mean stiffness it leaves out, instead of taking the
    /// defaults'; what it gives wins.
    #[test]
    fn face_width_and_material_replace_the_derivable_defaults() {
        let partial = "[gears]\nface_width_mm = 20.0\nmaterial = \"steel\"\ngear_inertia = 1e-3\n";
        let (s, _) =
            load::<SpurPairScenario>(EXAMPLE_TOML, Some((partial, "p.toml")), &[]).unwrap();
        assert_eq!(s.gears.pinion_inertia, None);
        assert_eq!(s.gears.gear_inertia, Some(1e-3));
        assert_eq!(s.mesh.stiffness_mean, None);
        let d = s.derived_inputs().unwrap();
        assert_eq!(d.mesh_stiffness_mean.source, "ISO 6336-1 Method B");
        assert_eq!(d.gear_inertia.source, "given");
        // Face width alone derives nothing: the defaults stay.
        let (s, _) = load::<SpurPairScenario>(
            EXAMPLE_TOML,
            Some(("[gears]\nface_width_mm = 20.0\n", "p.toml")),
            &[],
        )
        .unwrap();
        assert_eq!(s.gears.pinion_inertia, Some(4.8769e-4));
        assert_eq!(s.mesh.stiffness_mean, Some(3.0e8));
    }
}
