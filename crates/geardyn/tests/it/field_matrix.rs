//! The field matrix of issue 14: every leaf field of every model's built-in
//! scenario, set to each of the hostile values below (and removed, and
//! written twice), through parse → validate → a bounded run of the model's
//! cheapest analysis. Requirements checked (issue 14, "How we will know"):
//! no panic anywhere; every rejection is an input error whose one-line
//! message names the field as written in the file; an accepted value either
//! runs to a result or fails as a run error (never a panic, never a hang).
use geardyn::analysis::registry::{Scenario, MODELS};
use geardyn::integrate::Monitor;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The hostile values of the issue: negative, zero, NaN, ±inf, 1e308,
/// 1e-300 and a string (a float field also gets the integer-typed and
/// table-typed cases through the string and the array).
fn hostile(value: &toml::Value) -> Vec<(&'static str, toml::Value)> {
    use toml::Value as V;
    let mut v = vec![
        ("a string", V::String("nonsense".into())),
        ("an array", V::Array(vec![V::Integer(1), V::Integer(2)])),
    ];
    match value {
        V::Float(x) => v.extend([
            ("negative", V::Float(-x.abs().max(1.0))),
            ("zero", V::Float(0.0)),
            ("NaN", V::Float(f64::NAN)),
            ("+inf", V::Float(f64::INFINITY)),
            ("-inf", V::Float(f64::NEG_INFINITY)),
            ("1e308", V::Float(1e308)),
            ("1e-300", V::Float(1e-300)),
        ]),
        V::Integer(i) => v.extend([
            ("negative", V::Integer(-i.abs().max(1))),
            ("zero", V::Integer(0)),
            ("huge", V::Integer(i64::MAX)),
            ("1e308", V::Float(1e308)),
        ]),
        V::String(_) => v[0] = ("another string", V::String("no-such-choice".into())),
        _ => {}
    }
    v
}

/// Dotted paths of every leaf (arrays and scalars; tables recurse).
fn leaves(table: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => leaves(t, &path, out),
            // An array of tables (`[[stage]]`): the array itself, then
            // every field of each of its tables (`stage.0.sun_teeth`).
            toml::Value::Array(a) if !a.is_empty() && a.iter().all(|x| x.is_table()) => {
                out.push((path.clone(), v.clone()));
                for (i, x) in a.iter().enumerate() {
                    leaves(x.as_table().unwrap(), &format!("{path}.{i}"), out);
                }
            }
            other => out.push((path, other.clone())),
        }
    }
}

fn set(doc: &mut toml::Table, path: &str, value: Option<toml::Value>) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap();
    let mut t = doc;
    let mut i = 0;
    while i < parts.len() {
        let v = t.get_mut(parts[i]).unwrap();
        t = match v {
            toml::Value::Array(a) => {
                i += 1;
                let k: usize = parts[i].parse().unwrap();
                a[k].as_table_mut().unwrap()
            }
            other => other.as_table_mut().unwrap(),
        };
        i += 1;
    }
    match value {
        Some(v) => {
            t.insert(last.into(), v);
        }
        None => {
            t.remove(last);
        }
    }
}

/// Cancels a run after `limit` of wall time: a run still going then counts
/// as a hang (a bound on termination, not a speed requirement: every
/// default run here takes well under a second in the test profile).
pub(super) struct Deadline {
    pub(super) start: Instant,
    pub(super) limit: Duration,
    pub(super) hit: AtomicBool,
}

impl Monitor for Deadline {
    fn cancelled(&self) -> bool {
        let over = self.start.elapsed() > self.limit;
        if over {
            self.hit.store(true, Ordering::Relaxed);
        }
        over
    }
}

/// The model's cheapest analysis, run on accepted mutations.
pub(super) fn cheapest(model: &str) -> &'static str {
    match model {
        "spur-pair" => "time",
        "apvsa" => "stiffness",
        "planetary" => "modes",
        "roller-screw" => "kinematics",
        _ => "modes",
    }
}

/// Shortens the base scenario's cheapest run (the APVSA's stiffness cycle at
/// one slider distance, two load cycles; the roller screw's kinematics at one
/// friction value for 10 ms) so that the few hundred accepted
/// cases stay quick; every field is still mutated.
fn cheapen(model: &str, doc: &mut toml::Table) {
    if model == "roller-screw" {
        if let Some(t) = doc.get_mut("kinematics").and_then(|v| v.as_table_mut()) {
            t.insert(
                "viscous_friction".into(),
                toml::Value::Array(vec![toml::Value::Float(10.0)]),
            );
            t.insert("duration".into(), toml::Value::Float(0.01));
        }
    }
    if model == "apvsa" {
        if let Some(t) = doc.get_mut("stiffness").and_then(|v| v.as_table_mut()) {
            t.insert(
                "h_mm".into(),
                toml::Value::Array(vec![toml::Value::Float(110.0)]),
            );
            t.insert("cycles".into(), toml::Value::Integer(2));
        }
    }
}

/// Further base documents of a model whose optional fields the built-in
/// example leaves commented out, so that those fields are mutated too: the
/// spur pair with its inertias and mean stiffness derived from face width and
/// material (every material field given, the potential-energy method), run
/// for 5 ms.
fn variants(model: &str, base: &toml::Table) -> Vec<toml::Table> {
    if model != "spur-pair" {
        return vec![];
    }
    let mut doc = base.clone();
    let gears = doc["gears"].as_table_mut().unwrap();
    gears.remove("pinion_inertia");
    gears.remove("gear_inertia");
    for (k, v) in [
        ("face_width_mm", toml::Value::Float(20.0)),
        ("material", toml::Value::String("steel".into())),
        ("youngs_modulus_gpa", toml::Value::Float(206.0)),
        ("poisson_ratio", toml::Value::Float(0.3)),
        ("density_kg_m3", toml::Value::Float(7850.0)),
    ] {
        gears.insert(k.into(), v);
    }
    let mesh = doc["mesh"].as_table_mut().unwrap();
    mesh.remove("stiffness_mean");
    mesh.insert(
        "stiffness_method".into(),
        toml::Value::String("potential-energy".into()),
    );
    // A tenth of the run: this variant is about `[gears]` and `[mesh]`.
    let run = doc["run"].as_table_mut().unwrap();
    run.insert("duration".into(), toml::Value::Float(0.005));
    run.insert("steady_state_from".into(), toml::Value::Float(0.002));
    vec![doc]
}

#[derive(Default, Debug)]
struct Counts {
    cases: usize,
    rejected: usize,
    ran: usize,
    run_errors: usize,
    unnamed: usize,
    failures: Vec<String>,
}

/// Models whose rejections do not all name the field yet (counted and
/// printed, not failed). Empty: since mechanism files' `[[element]]` tables
/// are read with their paths kept and their values bounded, every model's
/// every rejection names its field.
const NAMING_NOT_YET: &[&str] = &[];

/// The outcome of one case, decided on its own thread.
enum Outcome {
    Ran,
    Unnamed,
    Rejected,
    RunError,
    Failure(String),
}

fn decide(model: &'static str, label: &str, doc: toml::Table, field: &str) -> Outcome {
    let last = field.rsplit('.').next().unwrap_or(field).to_string();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let s = Scenario::from_document(model, doc, "mutated.toml")?;
        s.validate()?;
        let deadline = Deadline {
            start: Instant::now(),
            limit: Duration::from_secs(60),
            hit: AtomicBool::new(false),
        };
        let r = s.run(cheapest(model), &deadline).map(|_| ());
        if deadline.hit.load(Ordering::Relaxed) {
            return Ok(Err("no end within the 60 s bound".to_string()));
        }
        r.map(Ok)
    }));
    let fail = |why: String| Outcome::Failure(format!("{model}: {field} = {label}: {why}"));
    match outcome {
        Err(_) => fail("panic".into()),
        Ok(Ok(Ok(()))) => Outcome::Ran,
        Ok(Ok(Err(hang))) => fail(hang),
        Ok(Err(e)) => {
            let msg = e.to_string();
            if e.is_input() {
                if !msg.contains(&last) && NAMING_NOT_YET.contains(&model) {
                    Outcome::Unnamed
                } else if !msg.contains(&last) {
                    fail(format!("message does not name `{last}`: {msg}"))
                } else if msg.lines().count() != 1 {
                    fail(format!("not one line: {msg}"))
                } else {
                    Outcome::Rejected
                }
            } else if e.run_status().is_some() {
                Outcome::RunError
            } else {
                fail(format!("neither input nor run error: {msg}"))
            }
        }
    }
}

/// Runs one case on its own thread with a wall-time bound (a case that
/// computes without an integrator cannot be cancelled through the monitor;
/// its thread is then left behind and the case counts as a hang).
fn check_case(
    model: &'static str,
    label: &str,
    doc: toml::Table,
    field: &str,
    counts: &mut Counts,
) {
    counts.cases += 1;
    let (tx, rx) = std::sync::mpsc::channel();
    let (l, f) = (label.to_string(), field.to_string());
    std::thread::spawn(move || {
        let _ = tx.send(decide(model, &l, doc, &f));
    });
    match rx.recv_timeout(Duration::from_secs(90)) {
        Ok(Outcome::Ran) => counts.ran += 1,
        Ok(Outcome::Rejected) => counts.rejected += 1,
        Ok(Outcome::Unnamed) => {
            counts.rejected += 1;
            counts.unnamed += 1
        }
        Ok(Outcome::RunError) => counts.run_errors += 1,
        Ok(Outcome::Failure(why)) => {
            eprintln!("FAIL {why}");
            counts.failures.push(why)
        }
        Err(_) => {
            let why = format!("{model}: {field} = {label}: no answer within 90 s");
            eprintln!("FAIL {why}");
            counts.failures.push(why)
        }
    }
}

#[test]
fn every_field_with_every_hostile_value() {
    let mut total = Counts::default();
    let only = std::env::var("GEARDYN_MATRIX_MODELS").unwrap_or_default();
    for m in MODELS.iter() {
        if !only.is_empty() && !only.split(',').any(|x| x == m.name) {
            continue;
        }
        let mut base = Scenario::example(m.name).unwrap().document;
        cheapen(m.name, &mut base);
        let mut bases = vec![base.clone()];
        bases.extend(variants(m.name, &base));
        let mut counts = Counts::default();
        let mut n_fields = 0;
        for base in &bases {
            let mut fields = Vec::new();
            leaves(base, "", &mut fields);
            n_fields += fields.len();
            for (path, value) in &fields {
                for (label, bad) in hostile(value) {
                    let mut doc = base.clone();
                    set(&mut doc, path, Some(bad));
                    check_case(m.name, label, doc, path, &mut counts);
                }
                if m.merge_defaults {
                    // Missing: a partial file takes the default, so this must run.
                    let mut doc = base.clone();
                    set(&mut doc, path, None);
                    check_case(m.name, "missing", doc, path, &mut counts);
                }
                // Written twice: a TOML error naming the key (fields of an
                // array of tables are covered through its first table's keys).
                if path.split('.').any(|p| p.parse::<usize>().is_ok()) {
                    continue;
                }
                let (table, key) = path.rsplit_once('.').unwrap_or(("", path.as_str()));
                let line = format!("{key} = {value}\n{key} = {value}\n");
                let text = if table.is_empty() {
                    line
                } else {
                    format!("[{table}]\n{line}")
                };
                counts.cases += 1;
                match catch_unwind(|| Scenario::from_text(m.name, &text, "twice.toml")) {
                    Err(_) => counts
                        .failures
                        .push(format!("{}: {path} twice: panic", m.name)),
                    Ok(Ok(_)) => counts
                        .failures
                        .push(format!("{}: {path} twice: accepted", m.name)),
                    Ok(Err(e)) => {
                        counts.rejected += 1;
                        if !e.is_input() || !e.to_string().contains(key) {
                            counts
                                .failures
                                .push(format!("{}: {path} twice: {e}", m.name));
                        }
                    }
                }
            }
        }
        eprintln!(
            "field matrix {}: {} fields, {} cases, {} rejected ({} without the field's name), {} ran, {} run errors, {} failures",
            m.name,
            n_fields,
            counts.cases,
            counts.rejected,
            counts.unnamed,
            counts.ran,
            counts.run_errors,
            counts.failures.len()
        );
        total.cases += counts.cases;
        total.rejected += counts.rejected;
        total.ran += counts.ran;
        total.run_errors += counts.run_errors;
        total.failures.extend(counts.failures);
    }
    eprintln!(
        "field matrix total: {} cases, {} rejected, {} ran, {} run errors",
        total.cases, total.rejected, total.ran, total.run_errors
    );
    assert!(
        total.failures.is_empty(),
        "{} failures:\n{}",
        total.failures.len(),
        total.failures.join("\n")
    );
}
