//! The library's two kinds of failure as Python exceptions, and panics caught
//! before they reach the interpreter.
use crate::convert::{json_to_py, table_to_dict};
use geardyn::integrate::Status;
use geardyn::table::Table;
use geardyn::Error;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    geardyn,
    InputError,
    PyValueError,
    "Bad input: a field out of range, a malformed scenario, an unknown model or analysis.\n\n\
     The message is the library's one line: the file (or `--set` for an override),\n\
     the field's dotted path, the value with its unit and the admissible range.\n\
     Nothing was computed."
);

pyo3::create_exception!(
    geardyn,
    RunError,
    PyRuntimeError,
    "A simulation that did not complete (diverged, step limit, step size too small,\n\
     Newton failure, cancelled); the settings were valid.\n\n\
     Attributes: `what` (the run), `status` (kind: \"diverged\", \"max-steps-reached\",\n\
     \"step-size-too-small\", \"newton-failed\", \"cancelled\"), `t` [s] (time reached),\n\
     `coordinate` (the diverged coordinate, else None), `details` (the whole status\n\
     as a dict) and `samples` (dict of float64 arrays recorded up to the failure,\n\
     possibly empty)."
);

pyo3::create_exception!(
    geardyn,
    InternalError,
    PyRuntimeError,
    "A bug in geardyn: a Rust panic caught at the boundary (the interpreter keeps running).\n\
     The message is the panic's; please report it with the scenario that caused it."
);

/// The failed run inside `e` (through any [`Error::Context`]): what, status, samples.
fn run_parts(e: &Error) -> Option<(&str, &Status, &Table)> {
    match e {
        Error::Run {
            what,
            status,
            samples,
        } => Some((what.as_str(), status, samples.as_ref())),
        Error::Context { source, .. } => run_parts(source),
        _ => None,
    }
}

/// The time a status reached [s] (`None` for a completed run).
fn status_time(s: &Status) -> Option<f64> {
    match s {
        Status::Completed => None,
        Status::MaxStepsReached { t, .. }
        | Status::StepSizeTooSmall { t, .. }
        | Status::Diverged { t, .. }
        | Status::Cancelled { t }
        | Status::NewtonFailed { t, .. } => Some(*t),
    }
}

/// A library error as a Python exception: [`InputError`] for bad input,
/// [`RunError`] (with its attributes) for a failed run.
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    let Some((what, status, samples)) = run_parts(&e) else {
        return InputError::new_err(message);
    };
    let err = RunError::new_err(message);
    let value = err.value(py);
    let set = || -> PyResult<()> {
        let details = serde_json::to_value(status).unwrap_or(serde_json::Value::Null);
        let kind = details
            .get("kind")
            .and_then(|k| k.as_str())
            .unwrap_or("unknown")
            .to_string();
        value.setattr("what", what)?;
        value.setattr("status", kind)?;
        value.setattr("t", status_time(status))?;
        let coordinate = match status {
            Status::Diverged { coordinate, .. } => Some(coordinate.clone()),
            _ => None,
        };
        value.setattr("coordinate", coordinate)?;
        value.setattr("details", json_to_py(py, &details)?)?;
        value.setattr("samples", table_to_dict(py, samples.clone())?)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The message of a caught panic.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Runs `f` without the GIL, turning a panic into [`InternalError`].
pub fn detached<T: Send>(py: Python<'_>, what: &str, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|p| {
            InternalError::new_err(format!(
                "{what}: internal error (a bug in geardyn, please report it): {}",
                panic_message(p.as_ref())
            ))
        })
}
