//! Running a study, or one shard of it, into a folder — resumable after a
//! kill at any instant — and merging shards.
//!
//! ```text
//! shard i/K         the runs r ≡ i (mod K), 0 ≤ i < K (i/K = 0/1: the whole study)
//! DIR/study.json    the plan's fingerprint, name, runs and shard: a resumed run must match
//! DIR/study.toml    the study file as given (provenance)
//! DIR/chunks/       finished runs: runs-FIRST-LAST.parquet (+ series-FIRST-LAST.parquet),
//!                   each written to a temporary name, synced and renamed
//! DIR/results.parquet, results.csv   the shard's table (all of it for 0/1), written atomically at the end
//! DIR/schema.json   the columns: name, type, unit, description
//! DIR/series/shard-I-of-K.parquet    the kept time series (with [series]), long format
//! DIR/summary.json  counts by status, runs reused and computed
//! ```
//! On a rerun the chunk files that read back (a file is complete or absent:
//! rename is atomic) give the finished runs; only the others are computed.
//! Chunks run in parallel on `threads` rayon threads; the rows are sorted by
//! run index before writing, so the table's bytes do not depend on the
//! thread count, the chunking, the sharding or an interruption.
use super::plan::Plan;
use super::row::{RunOutput, RunStatus};
use super::table::{write_atomic, Cell, ColumnInfo, ColumnKind, StudyTable};
use crate::integrate::Monitor;
use crate::{Error, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A deterministic part of a study: the runs `r ≡ index (mod count)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// `i`, `0 ≤ i < count`.
    pub index: usize,
    /// `K ≥ 1`.
    pub count: usize,
}

impl Shard {
    /// The whole study (0/1).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `i/K` (`0 ≤ i < K`, e.g. `--shard $SLURM_ARRAY_TASK_ID/4`).
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || Error::Unsupported {
            field: "--shard".into(),
            value: text.into(),
            expected: "i/K with integers 0 <= i < K, K >= 1 (e.g. 0/4)".into(),
        };
        let (i, k) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = k.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// The shard's runs of a study of `runs` runs, increasing.
    pub fn runs(&self, runs: usize) -> impl Iterator<Item = usize> {
        (self.index..runs).step_by(self.count)
    }

    /// Number of the shard's runs.
    pub fn len(&self, runs: usize) -> usize {
        if self.index >= runs {
            0
        } else {
            (runs - self.index).div_ceil(self.count)
        }
    }

    /// True when the shard has no runs.
    pub fn is_empty(&self, runs: usize) -> bool {
        self.len(runs) == 0
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// Counts by status.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct StatusCounts {
    /// `ok`.
    pub ok: usize,
    /// `failed` (the simulation did not complete).
    pub failed: usize,
    /// `invalid` (the run's values are bad input).
    pub invalid: usize,
    /// `bad-metric`.
    pub bad_metric: usize,
    /// `panicked`.
    pub panicked: usize,
}

impl StatusCounts {
    fn of(table: &StudyTable) -> Self {
        let mut c = StatusCounts::default();
        for cell in table.column("status").unwrap_or_default() {
            match cell {
                Cell::Text(s) if s == "ok" => c.ok += 1,
                Cell::Text(s) if s == "failed" => c.failed += 1,
                Cell::Text(s) if s == "invalid" => c.invalid += 1,
                Cell::Text(s) if s == "bad-metric" => c.bad_metric += 1,
                _ => c.panicked += 1,
            }
        }
        c
    }
}

/// What [`run_shard`] did (also `summary.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShardSummary {
    /// The study's name.
    pub study: String,
    /// The plan's fingerprint.
    pub fingerprint: String,
    /// `i/K`.
    pub shard: String,
    /// Runs of the whole study.
    pub study_runs: usize,
    /// Runs of this shard.
    pub runs: usize,
    /// Runs found finished in the folder (not recomputed).
    pub reused_runs: usize,
    /// Runs computed now.
    pub computed_runs: usize,
    /// Rows by status.
    pub status: StatusCounts,
    /// The table (Parquet).
    pub table: PathBuf,
    /// The table (CSV).
    pub csv: PathBuf,
    /// The series file, with `[series]`.
    pub series: Option<PathBuf>,
    /// Wall time of this invocation [s] (not part of the table).
    pub elapsed_s: f64,
}

/// `study.json`: what a folder holds.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct FolderInfo {
    study: String,
    fingerprint: String,
    runs: usize,
    shard: Shard,
    geardyn: String,
}

fn io_error(what: String, e: impl std::fmt::Display) -> Error {
    Error::Model {
        context: "study folder".into(),
        message: format!("{what}: {e}"),
    }
}

fn create_dir(p: &Path) -> Result<()> {
    std::fs::create_dir_all(p).map_err(|e| io_error(format!("cannot create {}", p.display()), e))
}

/// Runs the runs of `shard` of `plan` on `threads` threads (0: rayon's
/// default) into `out_dir`, resuming from the finished chunks already there.
/// A failed run is a row with its status; the error here is bad input (a
/// folder holding another study or shard) or I/O. `monitor` receives
/// `progress("study", done / runs)` and can cancel (then the finished
/// chunks stay for a resume and the result is [`Error::Run`] with
/// `Status::Cancelled`).
pub fn run_shard(
    plan: &Plan,
    shard: Shard,
    threads: usize,
    out_dir: &Path,
    monitor: &dyn Monitor,
) -> Result<ShardSummary> {
    let start = std::time::Instant::now();
    let chunks_dir = out_dir.join("chunks");
    create_dir(&chunks_dir)?;
    let info = FolderInfo {
        study: plan.name().to_string(),
        fingerprint: plan.fingerprint().to_string(),
        runs: plan.runs(),
        shard,
        geardyn: env!("CARGO_PKG_VERSION").into(),
    };
    let info_path = out_dir.join("study.json");
    if let Ok(text) = std::fs::read_to_string(&info_path) {
        let old: Option<FolderInfo> = serde_json::from_str(&text).ok();
        if let Some(old) = old {
            if old.fingerprint != info.fingerprint || old.shard != info.shard {
                return Err(Error::Unsupported {
                    field: "-o".into(),
                    value: out_dir.display().to_string(),
                    expected: format!(
                        "a new folder or one of this study: it holds study {:?} (fingerprint {}, shard {}), this is {:?} (fingerprint {}, shard {shard})",
                        old.study, old.fingerprint, old.shard, info.study, info.fingerprint
                    ),
                });
            }
        }
    }
    write_atomic(
        &info_path,
        serde_json::to_string_pretty(&info)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    write_atomic(
        &out_dir.join("study.toml"),
        toml::to_string(&plan.file).unwrap_or_default().as_bytes(),
    )?;
    let schema = plan.schema();
    write_atomic(
        &out_dir.join("schema.json"),
        serde_json::to_string_pretty(&schema)
            .unwrap_or_default()
            .as_bytes(),
    )?;

    // Finished runs: the chunk files that read back with this plan's schema
    // (and the final table, when a previous invocation got that far).
    let mine: Vec<usize> = shard.runs(plan.runs()).collect();
    let mut done: Vec<Option<Vec<Cell>>> = vec![None; mine.len()];
    let slot = |r: usize| -> Option<usize> {
        (r % shard.count == shard.index && r < plan.runs()).then_some(r / shard.count)
    };
    let mut chunk_files = Vec::new();
    for entry in std::fs::read_dir(&chunks_dir)
        .map_err(|e| io_error(format!("cannot list {}", chunks_dir.display()), e))?
        .flatten()
    {
        let name = entry.file_name().to_string_lossy().to_string();
        if name.starts_with(".tmp-") {
            let _ = std::fs::remove_file(entry.path());
        } else if name.starts_with("runs-") && name.ends_with(".parquet") {
            chunk_files.push(entry.path());
        }
    }
    chunk_files.sort();
    let mut sources: Vec<PathBuf> = chunk_files.clone();
    let final_path = out_dir.join("results.parquet");
    if final_path.exists() {
        sources.push(final_path.clone());
    }
    for path in &sources {
        let table = std::fs::read(path)
            .ok()
            .and_then(|b| StudyTable::from_parquet(&b).ok())
            .filter(|t| {
                t.columns == schema && t.meta("geardyn.fingerprint") == Some(plan.fingerprint())
            });
        match table {
            Some(t) => {
                for row in t.rows {
                    if let Some(Cell::UInt(r)) = row.first() {
                        if let Some(s) = slot(*r as usize) {
                            done[s] = Some(row);
                        }
                    }
                }
            }
            None if path != &final_path => {
                // Not this plan's, or unreadable: computed again.
                let _ = std::fs::remove_file(path);
            }
            None => {}
        }
    }
    let reused = done.iter().filter(|d| d.is_some()).count();
    let todo: Vec<usize> = mine
        .iter()
        .zip(&done)
        .filter(|(_, d)| d.is_none())
        .map(|(r, _)| *r)
        .collect();

    let total = mine.len().max(1);
    let finished = AtomicUsize::new(reused);
    let stop = AtomicBool::new(false);
    monitor.progress("study", reused as f64 / total as f64);
    let chunk_runs = plan.file.study.chunk_runs;
    let work = |chunk: &[usize]| -> Result<Vec<RunOutput>> {
        let mut outs = Vec::with_capacity(chunk.len());
        for &r in chunk {
            if stop.load(Ordering::Relaxed) || monitor.cancelled() {
                stop.store(true, Ordering::Relaxed);
                return Ok(Vec::new());
            }
            outs.push(plan.compute(r, monitor));
        }
        let first = chunk[0];
        let last = chunk[chunk.len() - 1];
        if plan.file.series.is_some() {
            let t = series_table(plan, &outs);
            write_atomic(
                &chunks_dir.join(format!("series-{first:012}-{last:012}.parquet")),
                &t.to_parquet()?,
            )?;
        }
        // The runs file last: its presence marks the chunk finished.
        let t = plan.table(outs.iter().map(|o| o.row.clone()).collect());
        write_atomic(
            &chunks_dir.join(format!("runs-{first:012}-{last:012}.parquet")),
            &t.to_parquet()?,
        )?;
        let n = finished.fetch_add(chunk.len(), Ordering::Relaxed) + chunk.len();
        monitor.progress("study", n as f64 / total as f64);
        Ok(outs)
    };
    let chunks: Vec<&[usize]> = todo.chunks(chunk_runs).collect();
    let results: Vec<Result<Vec<RunOutput>>> = {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| io_error("thread pool".into(), e))?;
        pool.install(|| chunks.par_iter().map(|c| work(c)).collect())
    };
    for r in results {
        for o in r? {
            if let Some(s) = slot(o.index) {
                done[s] = Some(o.row);
            }
        }
    }
    if stop.load(Ordering::Relaxed) || done.iter().any(|d| d.is_none()) {
        return Err(Error::run(
            format!("study {} shard {shard}", plan.name()),
            crate::integrate::Status::Cancelled { t: 0.0 },
        ));
    }

    // The shard's table, its CSV and its series, then the chunks go.
    let table = plan.table(done.into_iter().flatten().collect());
    write_atomic(&final_path, &table.to_parquet()?)?;
    let csv_path = out_dir.join("results.csv");
    write_atomic(&csv_path, table.to_csv().as_bytes())?;
    let series = if plan.file.series.is_some() {
        let mut rows = Vec::new();
        let mut columns = None;
        for path in std::fs::read_dir(&chunks_dir)
            .map_err(|e| io_error(format!("cannot list {}", chunks_dir.display()), e))?
            .flatten()
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("series-"))
            })
        {
            if let Some(t) = std::fs::read(&path)
                .ok()
                .and_then(|b| StudyTable::from_parquet(&b).ok())
            {
                columns.get_or_insert(t.columns.clone());
                rows.extend(t.rows);
            }
        }
        let mut t = StudyTable {
            columns: columns.unwrap_or_else(|| series_columns(plan)),
            metadata: plan.metadata(),
            rows,
        };
        // Sorted by (run, sample): the run is the first cell, the sample the second.
        t.rows.sort_by(|a, b| match (&a[0], &b[0], &a[1], &b[1]) {
            (Cell::UInt(r1), Cell::UInt(r2), Cell::UInt(s1), Cell::UInt(s2)) => {
                (r1, s1).cmp(&(r2, s2))
            }
            _ => std::cmp::Ordering::Equal,
        });
        let dir = out_dir.join("series");
        create_dir(&dir)?;
        let p = dir.join(format!("shard-{}-of-{}.parquet", shard.index, shard.count));
        // A finished folder run again has no chunks left: its series file stays.
        if !(t.rows.is_empty() && todo.is_empty() && p.exists()) {
            write_atomic(&p, &t.to_parquet()?)?;
        }
        Some(p)
    } else {
        None
    };
    for p in chunk_files_in(&chunks_dir) {
        let _ = std::fs::remove_file(p);
    }
    let _ = std::fs::remove_dir(&chunks_dir);
    let summary = ShardSummary {
        study: plan.name().to_string(),
        fingerprint: plan.fingerprint().to_string(),
        shard: shard.to_string(),
        study_runs: plan.runs(),
        runs: mine.len(),
        reused_runs: reused,
        computed_runs: mine.len() - reused,
        status: StatusCounts::of(&table),
        table: final_path,
        csv: csv_path,
        series,
        elapsed_s: start.elapsed().as_secs_f64(),
    };
    write_atomic(
        &out_dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    Ok(summary)
}

fn chunk_files_in(dir: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(dir)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default()
}

/// The long-format series columns: `run`, `sample`, then the kept columns.
fn series_columns(plan: &Plan) -> Vec<ColumnInfo> {
    let c = |name: &str, kind| ColumnInfo {
        name: name.into(),
        kind,
        nullable: false,
        unit: String::new(),
        description: String::new(),
    };
    let mut v = vec![
        c("run", ColumnKind::UInt64),
        c("sample", ColumnKind::UInt64),
    ];
    if let Some(s) = &plan.file.series {
        v.extend(s.columns.iter().map(|n| c(n, ColumnKind::Float64)));
    }
    v
}

/// The series of a chunk in long format (`run`, `sample`, columns).
fn series_table(plan: &Plan, outs: &[RunOutput]) -> StudyTable {
    let mut columns = series_columns(plan);
    if let Some(first) = outs
        .iter()
        .filter_map(|o| o.series.as_ref())
        .find(|t| t.width() > 0)
    {
        columns.truncate(2);
        columns.extend(first.names().iter().map(|n| ColumnInfo {
            name: n.clone(),
            kind: ColumnKind::Float64,
            nullable: true,
            unit: String::new(),
            description: format!("series column {n}"),
        }));
    }
    let width = columns.len() - 2;
    let mut rows = Vec::new();
    for o in outs {
        if let Some(t) = &o.series {
            if t.width() != width {
                continue;
            }
            for i in 0..t.rows() {
                let mut row = vec![Cell::UInt(o.index as u64), Cell::UInt(i as u64)];
                row.extend(t.columns().iter().map(|c| Cell::Float(c[i])));
                rows.push(row);
            }
        }
    }
    StudyTable {
        columns,
        metadata: plan.metadata(),
        rows,
    }
}

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MergeSummary {
    /// The study's name.
    pub study: String,
    /// Fingerprint shared by every part.
    pub fingerprint: String,
    /// Runs.
    pub runs: usize,
    /// Shards merged.
    pub shards: usize,
    /// Rows by status.
    pub status: StatusCounts,
    /// The merged table.
    pub table: PathBuf,
}

/// Joins the shard folders `dirs` (each a finished `run_shard` output of one
/// study, together every shard of one `K`) into `out`: the same
/// `results.parquet` and `results.csv`, byte for byte, as the unsharded run;
/// the series files are copied into `out/series/`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeSummary> {
    let bad = |field: &str, value: String, expected: String| Error::Unsupported {
        field: field.into(),
        value,
        expected,
    };
    if dirs.is_empty() {
        return Err(bad(
            "DIR",
            String::new(),
            "at least one shard folder".into(),
        ));
    }
    let mut infos: Vec<(FolderInfo, &PathBuf)> = Vec::new();
    for d in dirs {
        let p = d.join("study.json");
        let info: FolderInfo = std::fs::read_to_string(&p)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .ok_or_else(|| {
                bad(
                    "DIR",
                    d.display().to_string(),
                    "a folder written by `geardyn study run` (no readable study.json)".into(),
                )
            })?;
        infos.push((info, d));
    }
    let (first, _) = &infos[0];
    let k = first.shard.count;
    let mut seen = vec![false; k];
    for (info, d) in &infos {
        if info.fingerprint != first.fingerprint || info.shard.count != k {
            return Err(bad(
                "DIR",
                d.display().to_string(),
                format!(
                    "a shard of study {:?} (fingerprint {}) out of {k}; it holds {:?} (fingerprint {}, shard {})",
                    first.study, first.fingerprint, info.study, info.fingerprint, info.shard
                ),
            ));
        }
        if std::mem::replace(&mut seen[info.shard.index], true) {
            return Err(bad(
                "DIR",
                d.display().to_string(),
                format!("shard {} given twice", info.shard),
            ));
        }
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        return Err(bad(
            "DIR",
            format!("{} folders", dirs.len()),
            format!("every shard of {k}: shard {missing}/{k} is missing"),
        ));
    }
    let mut merged: Option<StudyTable> = None;
    for (info, d) in &infos {
        let p = d.join("results.parquet");
        let t = std::fs::read(&p)
            .ok()
            .and_then(|b| StudyTable::from_parquet(&b).ok())
            .ok_or_else(|| {
                bad(
                    "DIR",
                    d.display().to_string(),
                    format!(
                        "a finished shard: {} is missing or unreadable (run `geardyn study run` on it again to finish it)",
                        p.display()
                    ),
                )
            })?;
        if t.rows.len() != info.shard.len(info.runs) {
            return Err(bad(
                "DIR",
                d.display().to_string(),
                format!(
                    "a finished shard of {} runs: its table has {}",
                    info.shard.len(info.runs),
                    t.rows.len()
                ),
            ));
        }
        match &mut merged {
            None => merged = Some(t),
            Some(m) => {
                if m.columns != t.columns {
                    return Err(bad(
                        "DIR",
                        d.display().to_string(),
                        "the same columns in every shard".into(),
                    ));
                }
                m.rows.extend(t.rows);
            }
        }
    }
    let mut table = merged.unwrap_or_else(|| StudyTable {
        columns: Vec::new(),
        metadata: Vec::new(),
        rows: Vec::new(),
    });
    table.sort();
    let expected: Vec<u64> = (0..first.runs as u64).collect();
    if table.run_indices() != expected {
        return Err(bad(
            "DIR",
            format!("{} folders", dirs.len()),
            format!("runs 0 … {} exactly once", first.runs.saturating_sub(1)),
        ));
    }
    create_dir(out)?;
    let table_path = out.join("results.parquet");
    write_atomic(&table_path, &table.to_parquet()?)?;
    write_atomic(&out.join("results.csv"), table.to_csv().as_bytes())?;
    write_atomic(
        &out.join("schema.json"),
        serde_json::to_string_pretty(&table.columns)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    let whole = FolderInfo {
        shard: Shard::ALL,
        ..first.clone()
    };
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&whole)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    if let Ok(t) = std::fs::read(infos[0].1.join("study.toml")) {
        write_atomic(&out.join("study.toml"), &t)?;
    }
    for (_, d) in &infos {
        for p in chunk_files_in(&d.join("series")) {
            if let Some(name) = p.file_name() {
                create_dir(&out.join("series"))?;
                let bytes = std::fs::read(&p)
                    .map_err(|e| io_error(format!("cannot read {}", p.display()), e))?;
                write_atomic(&out.join("series").join(name), &bytes)?;
            }
        }
    }
    let summary = MergeSummary {
        study: first.study.clone(),
        fingerprint: first.fingerprint.clone(),
        runs: first.runs,
        shards: k,
        status: StatusCounts::of(&table),
        table: table_path,
    };
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    Ok(summary)
}

/// Computes the runs `indices` of `plan` on the current rayon pool and
/// returns their rows sorted by run index: the pure per-chunk function a
/// distributed worker (a Ray task) calls; [`Plan::table`] turns the rows
/// of all chunks into the table.
pub fn compute_rows(plan: &Plan, indices: &[usize], monitor: &dyn Monitor) -> Vec<RunOutput> {
    use rayon::prelude::*;
    let mut v: Vec<RunOutput> = indices
        .par_iter()
        .map(|&r| plan.compute(r, monitor))
        .collect();
    v.sort_by_key(|o| o.index);
    v
}

/// Status counts by label, for reports.
pub fn status_labels() -> Vec<&'static str> {
    RunStatus::ALL.iter().map(|s| s.label()).collect()
}
