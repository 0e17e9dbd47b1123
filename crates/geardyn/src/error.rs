//! The library's one error type.
//!
//! Two kinds of failure are kept apart, because a user reacts to them
//! differently (and the CLI gives them different exit codes):
//!
//! * **bad input** — every variant but [`Error::Run`]: a field out of range, a
//!   malformed file, matrices of the wrong size, a signal too short for a
//!   spectrum. Nothing was computed. The message names the field (its dotted
//!   path in the file where there is one), the value, its unit and the range.
//! * **a failed run** — [`Error::Run`]: valid settings, but the simulation
//!   diverged, hit its step limit or its Newton loop failed. The message says
//!   when and which coordinate; the samples recorded up to the failure travel
//!   with the error.
use crate::integrate::Status;
use crate::table::Table;
use thiserror::Error as ThisError;

/// Result alias with the library's [`enum@Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong when building a model or running an analysis.
///
/// Messages print every field: the parameter, its value, unit and admissible range.
#[derive(Debug, Clone, PartialEq, ThisError)]
pub enum Error {
    /// A parameter is outside its admissible range.
    #[error("{field} = {} is out of range: must be {range}", crate::error::with_unit(*.value, unit))]
    OutOfRange {
        /// Parameter name (the scenario field's dotted path where there is one).
        field: String,
        /// The offending value.
        value: f64,
        /// Unit of the value as given.
        unit: String,
        /// Human-readable admissible range, e.g. "> 0" or "in [0, 1)".
        range: String,
    },
    /// Two inputs disagree in size.
    #[error("{what}: expected length {expected}, got {actual}")]
    Dimension {
        /// What was being checked.
        what: String,
        /// Required length.
        expected: usize,
        /// Supplied length.
        actual: usize,
    },
    /// A matrix factorisation failed.
    #[error("{what}: matrix is not positive definite (pivot {pivot} = {value})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: String,
        /// Index of the failing pivot.
        pivot: usize,
        /// Value of the failing pivot.
        value: f64,
    },
    /// A matrix that must be invertible is singular.
    #[error("{what}: matrix is singular ({hint})")]
    Singular {
        /// Which matrix.
        what: String,
        /// What usually causes it, e.g. "a free body without support".
        hint: String,
    },
    /// A scenario file (or another text input) could not be read as its schema requires.
    #[error("{file}: {message}")]
    Scenario {
        /// File name (or label) of the input.
        file: String,
        /// One-line description with line, column and field.
        message: String,
    },
    /// An option or setting that is not one of the admissible choices.
    #[error("{field} = {value:?} is not supported: {expected}")]
    Unsupported {
        /// Field or option name.
        field: String,
        /// The value given.
        value: String,
        /// What is admissible.
        expected: String,
    },
    /// A model that cannot be built from its input, described in words
    /// (a mesh, a geometry or a topology problem: an inverted element, a
    /// group missing from the mesh, dependent couplings).
    #[error("{context}: {message}")]
    Model {
        /// Which model (e.g. `"finite-element model"`).
        context: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// A signal-processing step failed (too few samples, bad rate, ...).
    #[error("{0}")]
    Signal(#[from] crate::signal::SignalError),
    /// A modal-analysis step failed.
    #[error("{0}")]
    Modal(#[from] crate::modal::ModalError),
    /// A parameter-identification step failed.
    #[error("{0}")]
    Identify(#[from] crate::identify::IdentifyError),
    /// A stiffness computation failed (gear geometry, Hertz contact).
    #[error("{0}")]
    Stiffness(#[from] crate::stiffness::StiffnessError),
    /// Another error with the context it arose in (e.g. `"geometry: roller–ring gear pair"`).
    #[error("{context}: {source}")]
    Context {
        /// Where the error arose.
        context: String,
        /// The error.
        source: Box<Error>,
    },
    /// A simulation did not complete: it diverged, ran out of steps, or its
    /// Newton loop failed. Not bad input: the settings were valid.
    #[error("{what}: {status}")]
    Run {
        /// The run that failed (e.g. `"spur-pair time"`).
        what: String,
        /// How it ended, with time and coordinate.
        status: Status,
        /// The samples recorded up to the failure (may be empty).
        samples: Box<Table>,
    },
}

impl Error {
    /// Shorthand for [`Error::OutOfRange`].
    pub fn out_of_range(field: &str, value: f64, unit: &str, range: &str) -> Self {
        Error::OutOfRange {
            field: field.to_string(),
            value,
            unit: unit.to_string(),
            range: range.to_string(),
        }
    }

    /// A [`Error::Model`] of the finite-element housing.
    pub fn fem(message: impl Into<String>) -> Self {
        Error::Model {
            context: "finite-element model".into(),
            message: message.into(),
        }
    }

    /// A [`Error::Model`] of a mechanism (model language, mechanism file).
    pub fn mechanism(message: impl Into<String>) -> Self {
        Error::Model {
            context: "mechanism".into(),
            message: message.into(),
        }
    }

    /// A failed run of `what` that ended with `status`, without samples.
    pub fn run(what: impl Into<String>, status: Status) -> Self {
        Error::Run {
            what: what.into(),
            status,
            samples: Box::default(),
        }
    }

    /// True for bad input (every variant but [`Error::Run`]).
    pub fn is_input(&self) -> bool {
        match self {
            Error::Run { .. } => false,
            Error::Context { source, .. } => source.is_input(),
            _ => true,
        }
    }

    /// The failed run's status, if this is (or wraps) [`Error::Run`].
    pub fn run_status(&self) -> Option<&Status> {
        match self {
            Error::Run { status, .. } => Some(status),
            Error::Context { source, .. } => source.run_status(),
            _ => None,
        }
    }

    /// The error wrapped with the `context` it arose in.
    pub fn context(self, context: impl Into<String>) -> Self {
        Error::Context {
            context: context.into(),
            source: Box::new(self),
        }
    }

    /// Rewrites a model parameter's out-of-range error as the scenario
    /// file's field (issue 14 item 5): the first entry of `fields` whose
    /// `param` pattern matches the error's field gives the file's dotted path,
    /// unit and the factor from SI to that unit. A `*` in a pattern matches an
    /// index (`stages[*].sun_mesh.stiffness_mean`) and is copied into the path;
    /// a pattern ending in `.` renames a prefix (`stages[*].` → `stage[*].`).
    /// Other errors pass unchanged.
    pub fn as_in_file(self, fields: &[FileField]) -> Self {
        match self {
            Error::OutOfRange {
                field,
                value,
                unit,
                range,
            } => {
                for f in fields {
                    if let Some((index, rest)) = match_pattern(f.param, &field) {
                        let path = f.path.replacen('*', &index, 1);
                        if f.param.ends_with('.') {
                            return Error::OutOfRange {
                                field: format!("{path}{rest}"),
                                value,
                                unit,
                                range,
                            };
                        }
                        if rest.is_empty() {
                            return Error::OutOfRange {
                                field: path,
                                value: value * f.per_si,
                                unit: f.unit.to_string(),
                                range,
                            };
                        }
                    }
                }
                Error::OutOfRange {
                    field,
                    value,
                    unit,
                    range,
                }
            }
            Error::Context { context, source } => Error::Context {
                context,
                source: Box::new(source.as_in_file(fields)),
            },
            other => other,
        }
    }

    /// The error with its field names prefixed by `prefix.` (for settings that
    /// sit in a table of a scenario file, e.g. `"solver"`).
    pub fn in_section(self, prefix: &str) -> Self {
        match self {
            Error::OutOfRange {
                field,
                value,
                unit,
                range,
            } if !field.starts_with(&format!("{prefix}.")) => Error::OutOfRange {
                field: format!("{prefix}.{field}"),
                value,
                unit,
                range,
            },
            Error::Unsupported {
                field,
                value,
                expected,
            } if !field.starts_with(&format!("{prefix}.")) => Error::Unsupported {
                field: format!("{prefix}.{field}"),
                value,
                expected,
            },
            other => other,
        }
    }
}

/// Adds context to the error of a result.
pub trait Context<T> {
    /// Wraps an error in [`Error::Context`] with `context`.
    fn context(self, context: &str) -> Result<T>;
}

impl<T, E: Into<Error>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: &str) -> Result<T> {
        self.map_err(|e| e.into().context(context))
    }
}

/// A value and its unit for a message (`"0.5 s"`, or `"0.5"` without a unit).
pub fn with_unit(x: f64, unit: &str) -> String {
    if unit.is_empty() {
        show(x)
    } else {
        format!("{} {unit}", show(x))
    }
}

/// A number for an error message: plain when short, scientific when huge or
/// tiny (so 1e308 is not printed as 309 digits).
pub fn show(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_fields_are_renamed_to_the_files_fields_in_the_files_unit() {
        const F: [FileField; 3] = [
            FileField::scaled(
                "stages[*].sun_mesh.half_backlash",
                "stage[*].sun_mesh.backlash_um",
                1e6,
                "µm",
            ),
            FileField::si("sun_inertia", "gears.sun_inertia", "kg·m²"),
            FileField::prefix("stages[*].", "stage[*]."),
        ];
        let e = Error::out_of_range("stages[1].sun_mesh.half_backlash", -1e-6, "m", ">= 0");
        assert_eq!(
            e.as_in_file(&F).to_string(),
            "stage[1].sun_mesh.backlash_um = -1 µm is out of range: must be >= 0"
        );
        let e = Error::out_of_range("sun_inertia", -1.0, "kg·m²", "> 0").context("model");
        assert!(e
            .as_in_file(&F)
            .to_string()
            .contains("gears.sun_inertia = -1 kg·m²"));
        let e = Error::out_of_range("stages[0].planets", 0.0, "", ">= 1");
        assert!(e
            .as_in_file(&F)
            .to_string()
            .starts_with("stage[0].planets = 0"));
        // No match: unchanged.
        let e = Error::out_of_range("speed", 1.0, "rad/s", "> 2");
        assert!(e.as_in_file(&F).to_string().starts_with("speed = 1 rad/s"));
    }

    #[test]
    fn huge_and_tiny_values_print_in_scientific_notation() {
        let e = Error::out_of_range("run.duration", 1e308, "s", "<= 1e6");
        assert_eq!(
            e.to_string(),
            "run.duration = 1e308 s is out of range: must be <= 1e6"
        );
        let e = Error::out_of_range("solver.step", 1e-300, "s", ">= 1e-12");
        assert!(e.to_string().contains("1e-300 s"), "{e}");
        let e = Error::out_of_range("mesh.damping_ratio", 0.5, "", "in [0, 0.3]");
        assert_eq!(
            e.to_string(),
            "mesh.damping_ratio = 0.5 is out of range: must be in [0, 0.3]"
        );
    }

    #[test]
    fn run_errors_are_not_input_errors_and_sections_prefix_fields() {
        let s = Status::Diverged {
            t: 0.5,
            coordinate: "dte".into(),
            value: f64::NAN,
        };
        let e = Error::run("spur-pair time", s);
        assert!(!e.is_input());
        assert!(e.to_string().contains("t = 5.000000e-1 s") && e.to_string().contains("dte"));
        let e = Error::out_of_range("step", 0.0, "s", "> 0").in_section("solver");
        assert!(e.is_input());
        assert!(e.to_string().starts_with("solver.step = 0 s"), "{e}");
    }
}

/// Where a model parameter sits in a scenario file (see [`Error::as_in_file`]).
#[derive(Debug, Clone, Copy)]
pub struct FileField {
    /// The parameter's name in the model's checks (`sun_mesh_stiffness`).
    pub param: &'static str,
    /// Its dotted path in the file (`mesh.sun_stiffness`).
    pub path: &'static str,
    /// File unit per SI unit (1e6 for a `_um` field).
    pub per_si: f64,
    /// The file's unit.
    pub unit: &'static str,
}

impl FileField {
    /// A field in SI under another name.
    pub const fn si(param: &'static str, path: &'static str, unit: &'static str) -> Self {
        FileField {
            param,
            path,
            per_si: 1.0,
            unit,
        }
    }
    /// A field in a scaled unit.
    pub const fn scaled(
        param: &'static str,
        path: &'static str,
        per_si: f64,
        unit: &'static str,
    ) -> Self {
        FileField {
            param,
            path,
            per_si,
            unit,
        }
    }
    /// A renamed prefix (`param` and `path` end in `.`).
    pub const fn prefix(param: &'static str, path: &'static str) -> Self {
        FileField {
            param,
            path,
            per_si: 1.0,
            unit: "",
        }
    }
}

/// `Some((index, rest))` when `field` matches `pattern` (one `*` standing
/// for an index; a trailing `.` matching any rest).
fn match_pattern(pattern: &str, field: &str) -> Option<(String, String)> {
    let (head, tail) = match pattern.split_once('*') {
        Some((h, t)) => (h, Some(t)),
        None => (pattern, None),
    };
    let after = field.strip_prefix(head)?;
    let (index, after) = match tail {
        Some(t) => {
            let n = after.find(|c: char| !c.is_ascii_digit())?;
            if n == 0 {
                return None;
            }
            let rest = after[n..].strip_prefix(t)?;
            (after[..n].to_string(), rest)
        }
        None => (String::new(), after),
    };
    if pattern.ends_with('.') {
        Some((index, after.to_string()))
    } else if after.is_empty() {
        Some((index, String::new()))
    } else {
        None
    }
}
