//! Scenario-file validation helpers.
//!
//! Parameter structs of the models derive `serde::Deserialize` with
//! `deny_unknown_fields`; this module checks their values and produces errors
//! that name the field, its value, its unit and the admissible range. The CLI
//! adds the file name.
use crate::{Error, Result};

/// Parses a scenario from TOML text. `file` labels the source in errors
/// (a path, or `"built-in defaults"`). Unknown fields are rejected by the
/// schema's `deny_unknown_fields`; the error is one line naming the file, the
/// line and column, and the field.
pub fn from_toml_str<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    toml::from_str::<T>(text).map_err(|e| {
        let mut message = e.message().replace('\n', " ");
        if let Some(span) = e.span() {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            message = format!("line {line}, column {column}: {message}");
        }
        Error::Scenario {
            file: file.to_string(),
            message,
        }
    })
}

/// Adds the file name to a validation error of a scenario's values.
pub fn in_file(error: Error, file: &str) -> Error {
    match error {
        Error::Scenario { .. } => error,
        other => Error::Scenario {
            file: file.to_string(),
            message: other.to_string(),
        },
    }
}

pub use crate::check::Checker;

pub mod apvsa;
pub mod housing;
pub mod housing_coupling;
pub mod load;
pub mod mechanism;
pub mod planetary;
pub mod roller_screw;
pub mod solver;
pub mod spur_pair;
