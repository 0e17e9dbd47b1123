//! The study file (TOML): a base scenario, the analysis, the fields to vary
//! and the metrics to collect. The schema, field by field (units where a
//! field has one):
//!
//! ```text
//! [study]
//! name       = "..."            label of the study (free text)
//! model      = "spur-pair"      a registry model (spur-pair, apvsa, planetary, roller-screw) or "mechanism"
//! analysis   = "time"           one of the model's analyses
//! scenario   = "base.toml"      optional: a scenario file relative to the study file
//!                               (model scenarios: merged onto the defaults; mechanism: the whole mechanism)
//! seed       = 1                seed of every random input [-], 0 ≤ seed < 2^64
//! set        = ["stage[1].planets=4"]   optional base overrides, --set syntax (any dotted path)
//! run_seed_path = "identify.seed"       optional: field set to each run's own seed drawn from (seed, run)
//! chunk_runs = 16               optional: finished runs are saved in chunks of at most this many, 1 … 100000
//!
//! [base]                        optional partial scenario merged onto the scenario
//! run.duration = 0.03           (dotted keys nest as in any TOML file)
//!
//! [[vary]]                      one group: its fields are zipped (equal lengths); groups are crossed,
//! fields = [                    the last group varying fastest
//!   { path = "mesh.half_backlash_um", values = [0.0, 5.0, 10.0] },          explicit list (numbers, strings or booleans)
//!   { path = "load.pinion_torque", linear = [5.0, 40.0], points = 3 },    from, to, points ≥ 2, inclusive
//!   { path = "mesh.stiffness_mean", log = [1e8, 1e9], points = 3 },        geometric, from and to > 0
//! ]
//! [[vary]]
//! sampling = "latin-hypercube"  or "random"; a sampled group draws `samples` points
//! samples  = 16                 1 … 10^7
//! fields = [
//!   { path = "mesh.damping_ratio", uniform = [0.03, 0.07] },               lo < hi
//!   { path = "mesh.stiffness_mean", log_uniform = [2.5e8, 3.5e8] },        0 < lo < hi
//! ]
//!
//! [[metric]]                    any scalar of the analysis's summary by dotted path
//! path = "dynamic_factor"       (`stats.steps`, `points[3].dte_rms`; booleans read 1/0)
//! name = "dynamic_factor"       optional column name (default: the path)
//! unit = "-"                    optional unit for the schema
//!
//! [series]                      optional time series, saved per shard in series/*.parquet
//! table   = "time"              one of the result's tables
//! columns = ["t", "dte"]        its columns (default: all)
//! every   = 10                  keep every n-th row, ≥ 1
//! ```
//!
//! Every varied field and metric has a `name` (default: its path); names
//! must be distinct and must not collide with the fixed columns (`run`,
//! `run_seed`, `status`, `message`, `steps`, `rhs_evaluations`).
use crate::check::Checker;
use crate::{Error, Result};

/// The whole study file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// `[study]`.
    pub study: StudySection,
    /// `[base]`: a partial scenario merged onto the base scenario.
    #[serde(default)]
    pub base: toml::Table,
    /// `[[vary]]`: the groups of varied fields (none: a single run).
    #[serde(default)]
    pub vary: Vec<Group>,
    /// `[[metric]]`: the scalars collected per run.
    #[serde(default)]
    pub metric: Vec<Metric>,
    /// `[series]`: time series kept per run.
    #[serde(default)]
    pub series: Option<Series>,
}

/// `[study]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Label.
    #[serde(default)]
    pub name: String,
    /// Registry model (`spur-pair`, `apvsa`, `planetary`, `roller-screw`, `mechanism`).
    pub model: String,
    /// Analysis of the model.
    pub analysis: String,
    /// Scenario file relative to the study file.
    #[serde(default)]
    pub scenario: Option<String>,
    /// Seed of every random input [-].
    #[serde(default)]
    pub seed: u64,
    /// Base overrides, `PATH=VALUE` as `--set` takes them.
    #[serde(default)]
    pub set: Vec<String>,
    /// Scenario field that receives each run's own seed.
    #[serde(default)]
    pub run_seed_path: Option<String>,
    /// Runs per saved chunk (default 16).
    #[serde(default = "default_chunk_runs")]
    pub chunk_runs: usize,
}

fn default_chunk_runs() -> usize {
    16
}

/// How a group's points are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Explicit lists and ranges, zipped.
    Grid,
    /// Independent uniform draws, one stream per (seed, group, sample).
    Random,
    /// Latin hypercube: each field's range cut in `samples` strata, one draw
    /// per stratum, strata permuted per field.
    LatinHypercube,
}

/// One `[[vary]]` group.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Group {
    /// `grid` (default), `random` or `latin-hypercube`.
    #[serde(default = "default_sampling")]
    pub sampling: Sampling,
    /// Points of a sampled group.
    #[serde(default)]
    pub samples: Option<usize>,
    /// The fields, zipped.
    pub fields: Vec<Field>,
}

fn default_sampling() -> Sampling {
    Sampling::Grid
}

/// One varied field: its path and exactly one way to give its values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Field {
    /// Dotted path in the scenario (`mesh.half_backlash_um`, `stage[1].planets`).
    pub path: String,
    /// Column name (default: the path).
    #[serde(default)]
    pub name: Option<String>,
    /// Explicit values.
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// Linear range `[from, to]` with `points`.
    #[serde(default)]
    pub linear: Option<[f64; 2]>,
    /// Geometric range `[from, to]` with `points`.
    #[serde(default)]
    pub log: Option<[f64; 2]>,
    /// Points of a range, `≥ 2`.
    #[serde(default)]
    pub points: Option<usize>,
    /// Uniform distribution `[lo, hi]` (sampled groups).
    #[serde(default)]
    pub uniform: Option<[f64; 2]>,
    /// Log-uniform distribution `[lo, hi]`, `0 < lo` (sampled groups).
    #[serde(default)]
    pub log_uniform: Option<[f64; 2]>,
    /// Send the value as a TOML integer (rounded): for integer fields such
    /// as `gears.pinion_teeth` given by a range (default: the values' own type).
    #[serde(default)]
    pub integer: bool,
}

/// One `[[metric]]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metric {
    /// Dotted path in the result's summary.
    pub path: String,
    /// Column name (default: the path).
    #[serde(default)]
    pub name: Option<String>,
    /// Unit for the schema (free text; SI unless the path names one).
    #[serde(default)]
    pub unit: Option<String>,
}

/// `[series]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Series {
    /// Table of the result (`time` → the `time.csv` of the CLI).
    pub table: String,
    /// Columns kept (default all).
    #[serde(default)]
    pub columns: Vec<String>,
    /// Keep every n-th row.
    #[serde(default = "one")]
    pub every: usize,
}

fn one() -> usize {
    1
}

/// Largest number of runs in one study.
pub const MAX_RUNS: usize = 100_000_000;

/// The fixed columns of the result table.
pub const FIXED_COLUMNS: [&str; 6] = [
    "run",
    "run_seed",
    "status",
    "message",
    "steps",
    "rhs_evaluations",
];

impl StudyFile {
    /// Parses a study file's text (`label` names it in errors) and checks
    /// every field that does not need the model.
    pub fn parse(text: &str, label: &str) -> Result<Self> {
        let doc = crate::scenario::load::parse_document(text, label)?;
        let f: StudyFile = crate::scenario::load::from_document(doc, label)?;
        f.validate()
            .map_err(|e| crate::scenario::in_file(e, label))?;
        Ok(f)
    }

    /// Checks counts, ranges and names (errors name the dotted path).
    pub fn validate(&self) -> Result<()> {
        let s = &self.study;
        Checker::new()
            .require(
                (1..=100_000).contains(&s.chunk_runs),
                "study.chunk_runs",
                s.chunk_runs as f64,
                "runs",
                "in [1, 100000]",
            )
            .finish()?;
        for (i, o) in s.set.iter().enumerate() {
            crate::scenario::load::Override::parse(o).map_err(|e| Error::Scenario {
                file: format!("study.set[{i}]"),
                message: e.to_string(),
            })?;
        }
        let mut runs: usize = 1;
        for (g, group) in self.vary.iter().enumerate() {
            let n = group.validate(g)?;
            runs = runs
                .checked_mul(n)
                .filter(|r| *r <= MAX_RUNS)
                .ok_or_else(|| {
                    Error::out_of_range(
                        &format!("vary[{g}]"),
                        n as f64,
                        "points",
                        &format!("a product of group sizes <= {MAX_RUNS} runs"),
                    )
                })?;
        }
        let mut names: Vec<String> = FIXED_COLUMNS.iter().map(|s| s.to_string()).collect();
        let mut add = |name: String, at: String| -> Result<()> {
            if name.is_empty() || names.contains(&name) {
                return Err(Error::Unsupported {
                    field: at,
                    value: name,
                    expected: "a non-empty column name used once, not one of run, run_seed, status, message, steps, rhs_evaluations".into(),
                });
            }
            names.push(name);
            Ok(())
        };
        for (g, group) in self.vary.iter().enumerate() {
            for (k, f) in group.fields.iter().enumerate() {
                add(f.column(), format!("vary[{g}].fields[{k}].name"))?;
            }
        }
        for (m, metric) in self.metric.iter().enumerate() {
            add(metric.column(), format!("metric[{m}].name"))?;
        }
        if let Some(series) = &self.series {
            Checker::new()
                .require(
                    series.every >= 1,
                    "series.every",
                    series.every as f64,
                    "rows",
                    ">= 1",
                )
                .finish()?;
        }
        Ok(())
    }
}

impl Field {
    /// The column name: `name`, or the path.
    pub fn column(&self) -> String {
        self.name.clone().unwrap_or_else(|| self.path.clone())
    }
}

impl Metric {
    /// The column name: `name`, or the path.
    pub fn column(&self) -> String {
        self.name.clone().unwrap_or_else(|| self.path.clone())
    }
}

impl Group {
    /// Checks the group `vary[g]` and returns its number of points.
    fn validate(&self, g: usize) -> Result<usize> {
        let at = |k: usize, what: &str| format!("vary[{g}].fields[{k}].{what}");
        if self.fields.is_empty() {
            return Err(Error::Dimension {
                what: format!("vary[{g}].fields"),
                expected: 1,
                actual: 0,
            });
        }
        let mut size: Option<(usize, usize)> = None;
        for (k, f) in self.fields.iter().enumerate() {
            let given = [
                f.values.is_some(),
                f.linear.is_some(),
                f.log.is_some(),
                f.uniform.is_some(),
                f.log_uniform.is_some(),
            ];
            if given.iter().filter(|x| **x).count() != 1 {
                return Err(Error::Unsupported {
                    field: format!("vary[{g}].fields[{k}]"),
                    value: f.path.clone(),
                    expected: "exactly one of values, linear, log (grid groups) or uniform, log_uniform (sampled groups)".into(),
                });
            }
            crate::scenario::load::Override::parse(&format!("{}=0", f.path)).map_err(|e| {
                Error::Scenario {
                    file: at(k, "path"),
                    message: e.to_string(),
                }
            })?;
            let n = match self.sampling {
                Sampling::Grid => {
                    if f.uniform.is_some() || f.log_uniform.is_some() {
                        return Err(Error::Unsupported {
                            field: format!("vary[{g}].sampling"),
                            value: "grid".into(),
                            expected: format!(
                                "random or latin-hypercube for the distribution of vary[{g}].fields[{k}]"
                            ),
                        });
                    }
                    if let Some(v) = &f.values {
                        check_values(v, &at(k, "values"))?;
                        if f.points.is_some() {
                            return Err(Error::Unsupported {
                                field: at(k, "points"),
                                value: f.path.clone(),
                                expected: "no points with an explicit list of values".into(),
                            });
                        }
                        v.len()
                    } else {
                        let points = f.points.unwrap_or(0);
                        Checker::new()
                            .require(
                                (2..=MAX_RUNS).contains(&points),
                                &at(k, "points"),
                                points as f64,
                                "",
                                &format!("in [2, {MAX_RUNS}] for a range"),
                            )
                            .finish()?;
                        if let Some([a, b]) = f.linear {
                            Checker::new()
                                .finite(&at(k, "linear[0]"), a, "unit of the field")
                                .finite(&at(k, "linear[1]"), b, "unit of the field")
                                .finish()?;
                        }
                        if let Some([a, b]) = f.log {
                            Checker::new()
                                .positive(&at(k, "log[0]"), a, "unit of the field")
                                .positive(&at(k, "log[1]"), b, "unit of the field")
                                .finish()?;
                        }
                        points
                    }
                }
                Sampling::Random | Sampling::LatinHypercube => {
                    let samples = self.samples.unwrap_or(0);
                    Checker::new()
                        .require(
                            (1..=10_000_000).contains(&samples),
                            &format!("vary[{g}].samples"),
                            samples as f64,
                            "",
                            "in [1, 10000000] for a sampled group",
                        )
                        .finish()?;
                    let (lo, hi, what) = match (f.uniform, f.log_uniform) {
                        (Some([a, b]), _) => (a, b, "uniform"),
                        (_, Some([a, b])) => (a, b, "log_uniform"),
                        _ => {
                            return Err(Error::Unsupported {
                                field: format!("vary[{g}].fields[{k}]"),
                                value: f.path.clone(),
                                expected: "uniform or log_uniform in a sampled group".into(),
                            })
                        }
                    };
                    let mut c = Checker::new();
                    if what == "log_uniform" {
                        c.positive(&at(k, "log_uniform[0]"), lo, "unit of the field");
                    } else {
                        c.finite(&at(k, "uniform[0]"), lo, "unit of the field");
                    }
                    c.require(
                        hi > lo && hi.is_finite(),
                        &at(k, &format!("{what}[1]")),
                        hi,
                        "unit of the field",
                        &format!("finite and > {what}[0] = {lo}"),
                    )
                    .finish()?;
                    samples
                }
            };
            match size {
                None => size = Some((n, k)),
                Some((m, first)) if m != n => {
                    return Err(Error::Dimension {
                        what: format!(
                            "vary[{g}].fields[{k}] ({}): a group's fields are zipped, so its length must equal that of vary[{g}].fields[{first}]",
                            f.path
                        ),
                        expected: m,
                        actual: n,
                    })
                }
                _ => {}
            }
        }
        if self.sampling == Sampling::Grid && self.samples.is_some() {
            return Err(Error::Unsupported {
                field: format!("vary[{g}].samples"),
                value: format!("{}", self.samples.unwrap_or(0)),
                expected: "samples only with sampling = \"random\" or \"latin-hypercube\"".into(),
            });
        }
        Ok(size.map_or(1, |s| s.0))
    }
}

/// An explicit list: non-empty, finite numbers or strings or booleans, one kind.
fn check_values(values: &[toml::Value], at: &str) -> Result<()> {
    if values.is_empty() {
        return Err(Error::Dimension {
            what: at.into(),
            expected: 1,
            actual: 0,
        });
    }
    let kind = |v: &toml::Value| match v {
        toml::Value::Integer(_) | toml::Value::Float(_) => Some("number"),
        toml::Value::String(_) => Some("string"),
        toml::Value::Boolean(_) => Some("boolean"),
        _ => None,
    };
    let first = kind(&values[0]);
    for (i, v) in values.iter().enumerate() {
        if kind(v).is_none() || kind(v) != first {
            return Err(Error::Unsupported {
                field: format!("{at}[{i}]"),
                value: v.to_string(),
                expected: "numbers, strings or booleans, all of one kind".into(),
            });
        }
        if let toml::Value::Float(x) = v {
            Checker::new()
                .finite(&format!("{at}[{i}]"), *x, "unit of the field")
                .finish()?;
        }
    }
    Ok(())
}
