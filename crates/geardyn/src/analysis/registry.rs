//! Every analysis by name: a scenario document (defaults, file, overrides)
//! and an analysis name in, a result with a JSON summary and tables out —
//! the one entry point of the Python package and the study runner.
use super::{apvsa, planetary, roller_screw, spur_pair};
use crate::integrate::Monitor;
use crate::scenario::load::{from_document, merge_scenario, parse_document, set_path, Override};
use crate::table::{Table, Tables};
use crate::{Error, Result};

/// A typed analysis result seen through its two faces: the serialised
/// scalars and the tables.
pub trait AnalysisResult: Tables + Send {
    /// The result's scalars as JSON (what `--json` prints): SI units unless the
    /// key names one.
    fn summary(&self) -> serde_json::Value;
}

impl<T: serde::Serialize + Tables + Send> AnalysisResult for T {
    fn summary(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// A model the registry knows. (`mechanism` stands for any mechanism file.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelInfo {
    /// Name (`"spur-pair"`, `"apvsa"`, `"planetary"`, `"roller-screw"`, `"mechanism"`).
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Its built-in scenario (TOML).
    pub defaults: &'static str,
    /// Its analyses, by name.
    pub analyses: &'static [&'static str],
    /// Whether a file is merged onto the defaults (`true` for the model
    /// scenarios) or is the whole description (`false`: mechanism files).
    pub merge_defaults: bool,
}

/// The models and their analyses.
pub const MODELS: [ModelInfo; 5] = [
    ModelInfo {
        name: "spur-pair",
        description: "single-DOF nonlinear spur pair (Kahraman & Singh 1990)",
        defaults: crate::scenario::spur_pair::EXAMPLE_TOML,
        analyses: &["time", "sweep", "spectrum"],
        merge_defaults: true,
    },
    ModelInfo {
        name: "apvsa",
        description: "active–passive variable stiffness actuator (seed 000)",
        defaults: crate::scenario::apvsa::EXAMPLE_TOML,
        analyses: &[
            "stiffness",
            "impact",
            "identify",
            "nonlinear-effects",
            "dynamic-stiffness",
            "compare",
        ],
        merge_defaults: true,
    },
    ModelInfo {
        name: "planetary",
        description: "planetary trains; default the two-stage reducer of seed 001",
        defaults: crate::scenario::planetary::REDUCER_TOML,
        analyses: &["modes", "time", "campbell"],
        merge_defaults: true,
    },
    ModelInfo {
        name: "roller-screw",
        description: "planetary roller screw (seed 002)",
        defaults: crate::scenario::roller_screw::EXAMPLE_TOML,
        analyses: &[
            "kinematics",
            "vibration",
            "clearance-sweep",
            "fault",
            "modes",
            "mesh-stiffness",
        ],
        merge_defaults: true,
    },
    ModelInfo {
        name: "mechanism",
        description: "any mechanism in the model language (docs/mechanisms.md); default the two-stage helical gearbox",
        defaults: crate::scenario::mechanism::GEARBOX_TOML,
        analyses: &["modes", "time", "sweep"],
        merge_defaults: false,
    },
];

/// The model called `name` (`reducer` is an alias of `planetary`).
pub fn model(name: &str) -> Result<&'static ModelInfo> {
    let name = if name == "reducer" { "planetary" } else { name };
    MODELS
        .iter()
        .find(|m| m.name == name)
        .ok_or_else(|| Error::Unsupported {
            field: "model".into(),
            value: name.into(),
            expected: format!(
                "one of {}",
                MODELS.iter().map(|m| m.name).collect::<Vec<_>>().join(", ")
            ),
        })
}

/// A model's scenario as a TOML document: its defaults with a file and
/// overrides merged on, not yet checked against the schema.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The model.
    pub model: &'static ModelInfo,
    /// The merged document.
    pub document: toml::Table,
    /// What it came from, for messages (`built-in defaults`, a file name, `(with --set)`).
    pub label: String,
}

impl Scenario {
    /// The built-in scenario of `model`.
    pub fn example(model: &str) -> Result<Self> {
        let m = self::model(model)?;
        Ok(Scenario {
            model: m,
            document: parse_document(m.defaults, "built-in defaults")?,
            label: "built-in defaults".into(),
        })
    }

    /// The defaults of `model` with `text` (a whole or partial scenario file,
    /// labelled `label` in errors) merged on.
    pub fn from_text(model: &str, text: &str, label: &str) -> Result<Self> {
        Self::from_document(model, parse_document(text, label)?, label)
    }

    /// The defaults of `model` with a document merged on (e.g. from a Python dict).
    /// (A mechanism file is not merged: it is the whole mechanism.)
    pub fn from_document(model: &str, document: toml::Table, label: &str) -> Result<Self> {
        let mut s = Self::example(model)?;
        if s.model.merge_defaults {
            merge_scenario(&mut s.document, document);
        } else {
            s.document = document;
        }
        s.label = label.into();
        Ok(s)
    }

    /// Sets one field by its dotted path.
    pub fn set(&mut self, path: &str, value: toml::Value) -> Result<&mut Self> {
        set_path(&mut self.document, path, value)?;
        if !self.label.ends_with("(with --set)") {
            self.label = format!("{} (with --set)", self.label);
        }
        Ok(self)
    }

    /// Applies overrides in order.
    pub fn with_overrides(mut self, overrides: &[Override]) -> Result<Self> {
        for o in overrides {
            self.set(&o.path, o.value.clone())?;
        }
        Ok(self)
    }

    /// The document as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.document).unwrap_or_default()
    }

    /// Every table of the model's built-in scenario is a table here too
    /// ([`crate::scenario::load::check_tables`]: `drive = [1, 2]` is refused,
    /// not read as the table's fields in order).
    fn check_tables(&self) -> Result<()> {
        let template = parse_document(self.model.defaults, "built-in defaults")?;
        crate::scenario::load::check_tables(&template, &self.document, &self.label)
    }

    /// Checks the document against the model's schema and the model's ranges
    /// without running anything.
    pub fn validate(&self) -> Result<()> {
        let d = self.document.clone();
        let l = &self.label;
        self.check_tables()?;
        let r = match self.model.name {
            "spur-pair" => {
                let s: crate::scenario::spur_pair::SpurPairScenario = from_document(d, l)?;
                s.model().and_then(|m| s.time_settings(&m)).map(|_| ())
            }
            "apvsa" => {
                let s: crate::scenario::apvsa::ApvsaScenario = from_document(d, l)?;
                s.params().map(|_| ())
            }
            "planetary" => {
                let s: crate::scenario::planetary::PlanetaryFile = from_document(d, l)?;
                s.train().map(|_| ())
            }
            "mechanism" => {
                let s: crate::scenario::mechanism::MechanismFile = from_document(d, l)?;
                s.build().map(|_| ())
            }
            _ => {
                let s: crate::scenario::roller_screw::RollerScrewScenario = from_document(d, l)?;
                s.params().and_then(|_| s.validate_run())
            }
        };
        r.map_err(|e| crate::scenario::in_file(e, l))
    }

    /// Runs `analysis` on this scenario. Input errors name the scenario's
    /// label; a failed run is [`Error::Run`].
    pub fn run(&self, analysis: &str, monitor: &dyn Monitor) -> Result<Box<dyn AnalysisResult>> {
        let d = self.document.clone();
        let l = self.label.as_str();
        let name = self.model.name;
        self.check_tables()?;
        if !self.model.analyses.contains(&analysis) {
            return Err(Error::Unsupported {
                field: "analysis".into(),
                value: analysis.into(),
                expected: format!(
                    "one of {} for the {name} model",
                    self.model.analyses.join(", ")
                ),
            });
        }
        fn boxed<T: AnalysisResult + 'static>(r: Result<T>) -> Result<Box<dyn AnalysisResult>> {
            r.map(|x| Box::new(x) as Box<dyn AnalysisResult>)
        }
        let r = match name {
            "spur-pair" => {
                let s = from_document(d, l)?;
                match analysis {
                    "time" => boxed(spur_pair::time(&s, monitor)),
                    "sweep" => boxed(spur_pair::sweep(&s)),
                    _ => boxed(spur_pair::spectrum(&s, monitor)),
                }
            }
            "apvsa" => {
                let s = from_document(d, l)?;
                match analysis {
                    "stiffness" => boxed(apvsa::stiffness(&s)),
                    "impact" => boxed(apvsa::impact(&s)),
                    "identify" => {
                        boxed(apvsa::identify(&s, None, &crate::scenario::apvsa::FILTERS))
                    }
                    "nonlinear-effects" => boxed(apvsa::nonlinear_effects(&s)),
                    "dynamic-stiffness" => boxed(apvsa::dynamic_stiffness(&s)),
                    _ => boxed(apvsa::compare(&s)),
                }
            }
            "planetary" => {
                let f = from_document(d, l)?;
                match analysis {
                    "modes" => boxed(planetary::modes(&f)),
                    "time" => boxed(planetary::time(&f, monitor)),
                    _ => boxed(planetary::campbell(&f, monitor)),
                }
            }
            "mechanism" => {
                let f = from_document(d, l)?;
                match analysis {
                    "modes" => boxed(crate::model::mechanism::modes(&f)),
                    "time" => boxed(crate::model::mechanism::time(&f, monitor)),
                    _ => boxed(crate::model::mechanism::sweep(&f)),
                }
            }
            _ => {
                let s = from_document(d, l)?;
                match analysis {
                    "kinematics" => boxed(roller_screw::kinematics(&s)),
                    "vibration" => boxed(roller_screw::vibration(&s)),
                    "clearance-sweep" => boxed(roller_screw::clearance_sweep(&s)),
                    "fault" => boxed(roller_screw::fault(&s)),
                    "modes" => boxed(roller_screw::modes(&s)),
                    _ => boxed(roller_screw::mesh_stiffness(&s)),
                }
            }
        };
        r.map_err(|e| {
            if e.is_input() {
                crate::scenario::in_file(e, l)
            } else {
                e
            }
        })
    }
}

/// A scalar of a summary by dotted path (`dynamic_factor`,
/// `stats.steps`, `points[3].dte_rms`); `None` when absent or not a number.
pub fn scalar(summary: &serde_json::Value, path: &str) -> Option<f64> {
    let mut cur = summary;
    for part in path.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            cur = cur.get(key)?;
        }
        let mut r = rest;
        while let Some(x) = r.strip_prefix('[') {
            let end = x.find(']')?;
            cur = cur.get(x[..end].trim().parse::<usize>().ok()?)?;
            r = &x[end + 1..];
        }
    }
    match cur {
        serde_json::Value::Number(n) => n.as_f64(),
        serde_json::Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
        _ => None,
    }
}

/// The tables of a result by name.
pub fn table(result: &dyn AnalysisResult, name: &str) -> Option<Table> {
    result
        .tables()
        .into_iter()
        .find(|(n, _)| n == name)
        .map(|(_, t)| t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Silent;

    #[test]
    fn every_model_has_valid_defaults_and_rejects_unknown_analyses() {
        for m in MODELS {
            let s = Scenario::example(m.name).unwrap();
            s.validate().unwrap();
            let e = s.run("nope", &Silent).err().unwrap().to_string();
            assert!(e.contains("nope") && e.contains(m.analyses[0]), "{e}");
        }
        assert!(model("reducer").is_ok());
        assert!(model("gearbox").is_err());
    }

    #[test]
    fn an_override_reaches_the_result() {
        // Halving the speed halves the mesh frequency (z_1 Ω_1 / 2π, closed form).
        let mut s = Scenario::example("spur-pair").unwrap();
        s.set("load.speed_rpm", toml::Value::Float(4500.0)).unwrap();
        s.set("run.duration", toml::Value::Float(0.005)).unwrap();
        s.set("run.steady_state_from", toml::Value::Float(0.002))
            .unwrap();
        let r = s.run("time", &Silent).unwrap();
        let f = scalar(&r.summary(), "mesh_frequency_hz").unwrap();
        assert!((f - 25.0 * 4500.0 / 60.0).abs() < 1e-9, "{f}");
        assert!(scalar(&r.summary(), "stats.steps").unwrap() > 0.0);
        assert!(table(r.as_ref(), "time").unwrap().rows() > 1);
        s.set("mesh.damping_ratio", toml::Value::Float(-1.0))
            .unwrap();
        let e = s.run("time", &Silent).err().unwrap().to_string();
        assert!(e.contains("--set") && e.contains("damping_ratio"), "{e}");
    }
}
