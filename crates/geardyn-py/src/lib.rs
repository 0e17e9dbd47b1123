//! `geardyn._geardyn`: the native part of the `geardyn` Python package.
//!
//! Thin bindings over the library's registry ([`geardyn::analysis::registry`]):
//! scenarios in, the typed results' JSON summary and tables out (wrapped
//! into `geardyn.Result` by the Python layer). Every run releases the GIL,
//! polls Ctrl-C through a [`geardyn::integrate::Monitor`], and turns the
//! library's errors into `InputError`/`RunError` and panics into
//! `InternalError`. Nothing here computes physics: everything is library API.
#![deny(missing_docs)]

mod convert;
mod errors;
mod monitor;
mod scenario;

use crate::convert::json_to_py;
use crate::errors::{to_py, InputError, InternalError, RunError};
use crate::scenario::{run_monitored, PyScenario, Raw};
use geardyn::analysis::registry::{self, AnalysisResult, MODELS};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The scenario `name` as `geardyn example` knows it: a model name (its
/// defaults; `reducer` is `planetary`, `mechanism` the default gearbox) or
/// `mechanism-<example>` (`mechanism-gearbox`, `mechanism-rack-pinion`,
/// `mechanism-planetary`).
pub(crate) fn example(name: &str) -> geardyn::Result<registry::Scenario> {
    if let Some(which) = name.strip_prefix("mechanism-") {
        let examples = geardyn::scenario::mechanism::EXAMPLES;
        let Some((_, text)) = examples.iter().find(|(n, _)| *n == which) else {
            return Err(geardyn::Error::Unsupported {
                field: "example".into(),
                value: name.into(),
                expected: format!(
                    "a model name or one of {}",
                    examples
                        .iter()
                        .map(|(n, _)| format!("mechanism-{n}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        };
        let label = format!("built-in {name}");
        return registry::Scenario::from_text("mechanism", text, &label);
    }
    registry::Scenario::example(name)
}

/// The models and their analyses: a list of dicts with `name`,
/// `description`, `analyses`, `merge_defaults` and `defaults` (TOML text).
#[pyfunction]
fn models(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let l = PyList::empty(py);
    for m in MODELS {
        let d = PyDict::new(py);
        d.set_item("name", m.name)?;
        d.set_item("description", m.description)?;
        d.set_item("analyses", m.analyses.to_vec())?;
        d.set_item("merge_defaults", m.merge_defaults)?;
        d.set_item("defaults", m.defaults)?;
        l.append(d)?;
    }
    Ok(l)
}

/// The names of the built-in mechanism examples (`mechanism-<name>`).
#[pyfunction]
fn mechanism_examples() -> Vec<String> {
    geardyn::scenario::mechanism::EXAMPLES
        .iter()
        .map(|(n, _)| format!("mechanism-{n}"))
        .collect()
}

/// Amplitude spectrum, largest lines and condition-monitoring features of a
/// signal `x` sampled at `sample_rate_hz` [Hz] (`geardyn spectrum`).
#[pyfunction]
#[pyo3(signature = (x, sample_rate_hz, window = "hann", mesh_hz = None))]
fn spectrum<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    sample_rate_hz: f64,
    window: &str,
    mesh_hz: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let window: geardyn::signal::Window =
        serde_json::from_value(serde_json::Value::String(window.into())).map_err(|_| {
            InputError::new_err(format!(
                "window = {window:?} is not supported: one of rectangular, hann, hamming, blackman, flat-top"
            ))
        })?;
    let x: Vec<f64> = x
        .as_slice()
        .map(<[f64]>::to_vec)
        .unwrap_or_else(|_| x.as_array().to_vec());
    let settings = geardyn::analysis::signal::SpectrumSettings {
        sample_rate_hz,
        window,
        reference_hz: mesh_hz,
    };
    let raw = run_monitored(py, "spectrum", |_| {
        geardyn::analysis::signal::spectrum(&x, &settings).map(|r| Raw::of(&r))
    })?;
    raw.into_py(py, "signal", "spectrum")
}

/// Seed 001 Tables 1–2 for two mode sets given as mode CSV text (a header
/// with `hz`, optionally `order`, and one column per shape coordinate; the
/// format of `geardyn modes-compare`), divided by the `relative_to` ("model"
/// or "reference") frequency.
#[pyfunction]
#[pyo3(signature = (reference_csv, model_csv, relative_to = "model", reference_label = "reference", model_label = "model"))]
fn modes_compare_csv<'py>(
    py: Python<'py>,
    reference_csv: &str,
    model_csv: &str,
    relative_to: &str,
    reference_label: &str,
    model_label: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let rel: geardyn::modal::RelativeTo =
        serde_json::from_value(serde_json::Value::String(relative_to.into())).map_err(|_| {
            InputError::new_err(format!(
                "relative_to = {relative_to:?} is not supported: \"model\" (seed 001 Table 1) or \"reference\""
            ))
        })?;
    let parse = |text: &str, label: &str| geardyn::modal::parse_mode_csv(text, label);
    let a = parse(reference_csv, reference_label).map_err(|e| to_py(py, e))?;
    let b = parse(model_csv, model_label).map_err(|e| to_py(py, e))?;
    let raw = run_monitored(py, "modes-compare", |_| {
        geardyn::analysis::planetary::modes_compare(&a, &b, rel).map(|r| Raw::of(&r))
    })?;
    raw.into_py(py, "planetary", "modes-compare")
}

/// APVSA identification (seed 000 Eqs. 27–49) with `filters` ("ukf",
/// "ckf" or both) on measured `data` (a list of the nine columns of
/// `IDENTIFY_COLUMNS`, in order) or, without data, on a simulated noisy record.
#[pyfunction]
#[pyo3(signature = (scenario, data = None, filters = vec!["ukf".to_string(), "ckf".to_string()], label = "data"))]
fn apvsa_identify<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    data: Option<Vec<Vec<f64>>>,
    filters: Vec<String>,
    label: &str,
) -> PyResult<Bound<'py, PyAny>> {
    use geardyn::identify::FilterKind;
    let s = &scenario.inner;
    if s.model.name != "apvsa" {
        return Err(InputError::new_err(format!(
            "apvsa.identify needs an apvsa scenario, got a {} scenario",
            s.model.name
        )));
    }
    let kinds = filters
        .iter()
        .map(|f| match f.as_str() {
            "ukf" | "unscented" => Ok(FilterKind::Unscented),
            "ckf" | "cubature" => Ok(FilterKind::Cubature),
            other => Err(InputError::new_err(format!(
                "filters: {other:?} is not supported: \"ukf\" (unscented) or \"ckf\" (cubature)"
            ))),
        })
        .collect::<PyResult<Vec<_>>>()?;
    let record = match data {
        Some(cols) => Some(
            geardyn::analysis::apvsa::identification_data(cols, label).map_err(|e| to_py(py, e))?,
        ),
        None => None,
    };
    let doc = s.document.clone();
    let l = s.label.clone();
    let raw = run_monitored(py, "apvsa identify", |_| {
        let parsed: geardyn::scenario::apvsa::ApvsaScenario =
            geardyn::scenario::load::from_document(doc, &l)?;
        geardyn::analysis::apvsa::identify(&parsed, record, &kinds)
            .map(|r| Raw::of(&r))
            .map_err(|e| {
                if e.is_input() {
                    geardyn::scenario::in_file(e, &l)
                } else {
                    e
                }
            })
    })?;
    raw.into_py(py, "apvsa", "identify")
}

/// The seed reproductions of `target` ("all", "spur-pair", "apvsa",
/// "reducer", "roller-screw") on the built-in scenarios: a list of dicts
/// with `id`, `title`, `markdown`, `comparisons` (rows: quantity, seed,
/// ours, difference, seed_value, ours_value, unit, relative_difference,
/// reading) and `results` (name → result of the analyses behind them).
#[pyfunction]
#[pyo3(signature = (target = "all"))]
fn reproduce<'py>(py: Python<'py>, target: &str) -> PyResult<Bound<'py, PyList>> {
    use geardyn::reproduce as rp;
    const TARGETS: [&str; 4] = ["spur-pair", "apvsa", "reducer", "roller-screw"];
    if target != "all" && !TARGETS.contains(&target) {
        return Err(InputError::new_err(format!(
            "target = {target:?} is not supported: one of all, {}",
            TARGETS.join(", ")
        )));
    }
    type Named = Vec<(&'static str, &'static str, Raw)>;
    let out = PyList::empty(py);
    for id in TARGETS {
        if target != "all" && target != id {
            continue;
        }
        let (section, results): (rp::Section, Named) =
            run_monitored(py, &format!("reproduce {id}"), |m| {
                let with =
                    |model: &'static str, pairs: Vec<(&'static str, &dyn AnalysisResult)>| {
                        pairs
                            .into_iter()
                            .map(|(n, r)| (model, n, Raw::of(r)))
                            .collect::<Named>()
                    };
                Ok(match id {
                    "spur-pair" => {
                        let (s, r) = rp::spur_pair(m)?;
                        let named = with(
                            "spur-pair",
                            vec![("spectrum", &r.spectrum), ("sweep", &r.sweep)],
                        );
                        (s, named)
                    }
                    "apvsa" => {
                        let (s, r) = rp::apvsa()?;
                        let named = with(
                            "apvsa",
                            vec![
                                ("stiffness", &r.stiffness),
                                ("impact", &r.impact),
                                ("nonlinear-effects", &r.nonlinear_effects),
                                ("dynamic-stiffness", &r.dynamic_stiffness),
                                ("identify", &r.identify),
                                ("compare", &r.compare),
                            ],
                        );
                        (s, named)
                    }
                    "reducer" => {
                        let (s, r) = rp::reducer(m)?;
                        let named = with(
                            "planetary",
                            vec![
                                ("modes-compare", &r.table_1),
                                ("modes", &r.modes),
                                ("time", &r.time),
                                ("campbell", &r.campbell),
                            ],
                        );
                        (s, named)
                    }
                    _ => {
                        let (s, r) = rp::roller_screw()?;
                        let named = with(
                            "roller-screw",
                            vec![
                                ("mesh-stiffness", &r.mesh_stiffness),
                                ("kinematics", &r.kinematics),
                                ("vibration", &r.vibration),
                                ("clearance-sweep", &r.clearance_sweep),
                                ("fault", &r.fault),
                                ("modes", &r.modes),
                            ],
                        );
                        (s, named)
                    }
                })
            })?;
        let d = PyDict::new(py);
        d.set_item("id", &section.id)?;
        d.set_item("title", &section.title)?;
        d.set_item("markdown", &section.markdown)?;
        let rows = serde_json::to_value(&section.comparisons).unwrap_or_default();
        d.set_item("comparisons", json_to_py(py, &rows)?)?;
        let r = PyDict::new(py);
        for (model, name, raw) in results {
            r.set_item(name, raw.into_py(py, model, name)?)?;
        }
        d.set_item("results", r)?;
        out.append(d)?;
    }
    Ok(out)
}

/// Panics on purpose, to test that a Rust panic reaches Python as
/// `InternalError` and the interpreter survives (not public API).
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    crate::errors::detached(py, "test", || -> () { panic!("deliberate test panic") })
}

/// The native module.
#[pymodule]
fn _geardyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add_class::<PyScenario>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(mechanism_examples, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(modes_compare_csv, m)?)?;
    m.add_function(wrap_pyfunction!(apvsa_identify, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::_register_result_class, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add(
        "IDENTIFY_COLUMNS",
        geardyn::analysis::apvsa::IDENTIFY_CSV_COLUMNS.to_vec(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
