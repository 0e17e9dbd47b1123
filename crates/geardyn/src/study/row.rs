//! One run of a study: the plan's scenario of run `r`, the analysis, and its
//! row — a pure function of `(plan, r)`, so any worker (a thread, a shard, a
//! Ray task) computes the same row.
use super::plan::{Plan, ValueKind};
use super::table::{Cell, ColumnInfo, ColumnKind, StudyTable};
use crate::analysis::registry::{scalar, table};
use crate::integrate::Monitor;
use crate::table::Table;

/// How a run ended (the `status` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunStatus {
    /// Completed, every metric finite.
    Ok,
    /// The simulation did not complete ([`crate::Error::Run`]: divergence,
    /// step limit, Newton failure); the message has the time and coordinate.
    Failed,
    /// This run's values are bad input (a varied value out of its range).
    Invalid,
    /// Completed, but a metric is absent from the result or not finite.
    BadMetric,
    /// The analysis panicked (a bug: the message has the panic text).
    Panicked,
}

impl RunStatus {
    /// The label in the table (`ok`, `failed`, `invalid`, `bad-metric`, `panicked`).
    pub fn label(&self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed => "failed",
            RunStatus::Invalid => "invalid",
            RunStatus::BadMetric => "bad-metric",
            RunStatus::Panicked => "panicked",
        }
    }

    /// Every status, in table order.
    pub const ALL: [RunStatus; 5] = [
        RunStatus::Ok,
        RunStatus::Failed,
        RunStatus::Invalid,
        RunStatus::BadMetric,
        RunStatus::Panicked,
    ];
}

/// One computed run: its row (cells in the plan's column order) and, with
/// `[series]`, its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Run index.
    pub index: usize,
    /// The row.
    pub row: Vec<Cell>,
    /// The status (also in the row).
    pub status: RunStatus,
    /// The kept series (`[series]`), decimated.
    pub series: Option<Table>,
}

/// Forwards cancellation only: a study's runs report progress as a whole.
struct CancelOnly<'a>(&'a dyn Monitor);

impl Monitor for CancelOnly<'_> {
    fn cancelled(&self) -> bool {
        self.0.cancelled()
    }
}

impl Plan {
    /// The table's columns (names, types, units): see [`super::table`].
    pub fn schema(&self) -> Vec<ColumnInfo> {
        let col = |name: &str, kind, nullable, unit: &str, description: String| ColumnInfo {
            name: name.into(),
            kind,
            nullable,
            unit: unit.into(),
            description,
        };
        let mut c = vec![col(
            "run",
            ColumnKind::UInt64,
            false,
            "",
            "run index".into(),
        )];
        for v in &self.columns {
            c.push(col(
                &v.name,
                match v.kind {
                    ValueKind::Number => ColumnKind::Float64,
                    ValueKind::Text => ColumnKind::Utf8,
                    ValueKind::Boolean => ColumnKind::Boolean,
                },
                false,
                &unit_of_path(&v.path),
                format!("varied field {} (vary group {})", v.path, v.group),
            ));
        }
        if let Some(p) = &self.file.study.run_seed_path {
            c.push(col(
                "run_seed",
                ColumnKind::UInt64,
                false,
                "",
                format!("the run's own seed, set at {p}"),
            ));
        }
        for m in &self.file.metric {
            let unit = m.unit.clone().unwrap_or_else(|| unit_of_path(&m.path));
            c.push(col(
                &m.column(),
                ColumnKind::Float64,
                true,
                &unit,
                format!(
                    "metric {} of the {} result",
                    m.path, self.file.study.analysis
                ),
            ));
        }
        c.push(col(
            "status",
            ColumnKind::Utf8,
            false,
            "",
            "ok, failed, invalid, bad-metric or panicked".into(),
        ));
        c.push(col(
            "message",
            ColumnKind::Utf8,
            false,
            "",
            "why the run is not ok (empty when ok)".into(),
        ));
        c.push(col(
            "steps",
            ColumnKind::UInt64,
            true,
            "",
            "integrator steps (stats.steps), null when the result has none".into(),
        ));
        c.push(col(
            "rhs_evaluations",
            ColumnKind::UInt64,
            true,
            "",
            "right-hand-side evaluations (stats.rhs_evaluations), null when the result has none"
                .into(),
        ));
        c
    }

    /// The table's Parquet metadata (independent of shards and threads).
    pub fn metadata(&self) -> Vec<(String, String)> {
        let mut m = vec![
            (
                "geardyn.fingerprint".to_string(),
                self.fingerprint().to_string(),
            ),
            ("geardyn.runs".to_string(), self.runs().to_string()),
            ("geardyn.study".to_string(), self.name().to_string()),
            (
                "geardyn.version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
        ];
        m.sort();
        m
    }

    /// An empty table with this plan's schema and metadata.
    pub fn table(&self, rows: Vec<Vec<Cell>>) -> StudyTable {
        let mut t = StudyTable {
            columns: self.schema(),
            metadata: self.metadata(),
            rows,
        };
        t.sort();
        t
    }

    /// Runs `index` and returns its row: never an error — a failed, invalid
    /// or panicking run is a row with its status and message. `monitor` is
    /// asked for cancellation only.
    pub fn compute(&self, index: usize, monitor: &dyn Monitor) -> RunOutput {
        let monitor = CancelOnly(monitor);
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let s = self.scenario(index)?;
            s.run(&self.file.study.analysis, &monitor)
        }));
        let mut metrics = vec![Cell::Null; self.file.metric.len()];
        let (mut status, mut message) = (RunStatus::Ok, String::new());
        let (mut steps, mut rhs) = (Cell::Null, Cell::Null);
        let mut series = None;
        match outcome {
            Err(panic) => {
                status = RunStatus::Panicked;
                message = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "panic".into());
            }
            Ok(Err(e)) => {
                status = if e.is_input() {
                    RunStatus::Invalid
                } else {
                    RunStatus::Failed
                };
                message = e.to_string();
            }
            Ok(Ok(result)) => {
                let summary = result.summary();
                for (cell, m) in metrics.iter_mut().zip(&self.file.metric) {
                    match scalar(&summary, &m.path) {
                        Some(x) => {
                            *cell = Cell::Float(x);
                            if !x.is_finite() && status == RunStatus::Ok {
                                status = RunStatus::BadMetric;
                                message = format!("metric {} = {x}", m.column());
                            }
                        }
                        None => {
                            if status == RunStatus::Ok {
                                status = RunStatus::BadMetric;
                                message = format!(
                                    "metric {}: no number at `{}` in the {} result",
                                    m.column(),
                                    m.path,
                                    self.file.study.analysis
                                );
                            }
                        }
                    }
                }
                let counter = |path: &str| match scalar(&summary, path) {
                    Some(x) if x >= 0.0 && x.fract() == 0.0 && x < 1.8e19 => Cell::UInt(x as u64),
                    _ => Cell::Null,
                };
                steps = counter("stats.steps");
                rhs = counter("stats.rhs_evaluations");
                if let Some(spec) = &self.file.series {
                    series = Some(match table(result.as_ref(), &spec.table) {
                        Some(t) => select(&t, &spec.columns, spec.every).unwrap_or_else(|e| {
                            if status == RunStatus::Ok {
                                status = RunStatus::BadMetric;
                                message = e;
                            }
                            Table::new()
                        }),
                        None => {
                            if status == RunStatus::Ok {
                                status = RunStatus::BadMetric;
                                message = format!(
                                    "series.table = {:?}: the {} result has tables {:?}",
                                    spec.table,
                                    self.file.study.analysis,
                                    result.tables().into_iter().map(|t| t.0).collect::<Vec<_>>()
                                );
                            }
                            Table::new()
                        }
                    });
                }
            }
        }
        let mut row = Vec::with_capacity(self.columns.len() + metrics.len() + 6);
        row.push(Cell::UInt(index as u64));
        for v in self.values(index) {
            row.push(match v {
                toml::Value::Integer(k) => Cell::Float(k as f64),
                toml::Value::Float(x) => Cell::Float(x),
                toml::Value::String(s) => Cell::Text(s),
                toml::Value::Boolean(b) => Cell::Bool(b),
                other => Cell::Text(other.to_string()),
            });
        }
        if self.file.study.run_seed_path.is_some() {
            row.push(Cell::UInt(self.run_seed(index)));
        }
        row.extend(metrics);
        row.push(Cell::Text(status.label().into()));
        row.push(Cell::Text(message));
        row.push(steps);
        row.push(rhs);
        RunOutput {
            index,
            row,
            status,
            series,
        }
    }
}

/// The columns `names` (all when empty) of `t`, every `every`-th row.
fn select(t: &Table, names: &[String], every: usize) -> std::result::Result<Table, String> {
    let names: Vec<String> = if names.is_empty() {
        t.names().to_vec()
    } else {
        names.to_vec()
    };
    let mut out = Table::new();
    for n in &names {
        let c = t.column(n).ok_or_else(|| {
            format!(
                "series.columns: no column {n:?}; the table has {:?}",
                t.names()
            )
        })?;
        out.push(n.clone(), c.iter().step_by(every.max(1)).copied().collect())
            .map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// The unit a field's name carries (`_um` → µm, `_rpm` → rpm, …), or "SI".
fn unit_of_path(path: &str) -> String {
    let last = path.rsplit('.').next().unwrap_or(path);
    let last = last.split('[').next().unwrap_or(last);
    for (suffix, unit) in [
        ("_um", "µm"),
        ("_mm", "mm"),
        ("_deg", "deg"),
        ("_rpm", "rpm"),
        ("_hz", "Hz"),
        ("_s", "s"),
        ("_kg", "kg"),
        ("_kgm2", "kg·m²"),
        ("_n", "N"),
        ("_nm", "N·m"),
    ] {
        if last.ends_with(suffix) {
            return unit.into();
        }
    }
    "SI".into()
}
