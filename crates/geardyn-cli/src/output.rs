//! Output files, written atomically (temporary file, then rename), and JSON on stdout.
use anyhow::{Context, Result};
use geardyn::table::{Table, Tables};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` through a temporary file (created new with a
/// random suffix) and a rename, so that a reader never sees a half-written
/// file. Under an output folder the file goes to its staging folder and
/// reaches `path` when the command commits its outputs (see [`crate::stage`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let target = crate::stage::resolve(path);
    let (mut f, tmp) = crate::stage::create_temporary(&target)?;
    let written = f
        .write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    f.sync_all().ok();
    std::fs::rename(&tmp, &target).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::anyhow!("cannot write {}: {e}", path.display())
    })
}

/// Writes a table as CSV (a header row, then one row per sample), atomically.
/// Numbers are written with full round-trip precision.
pub fn write_table(path: &Path, table: &Table) -> Result<()> {
    let rows = table.rows();
    let mut w = csv::Writer::from_writer(Vec::with_capacity(rows * table.width() * 12 + 64));
    w.write_record(table.names())?;
    let mut record: Vec<String> = Vec::with_capacity(table.width());
    for r in 0..rows {
        record.clear();
        record.extend(table.columns().iter().map(|c| format!("{}", c[r])));
        w.write_record(&record)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("CSV buffer: {e}"))?;
    write_atomic(path, &bytes)
}

/// Writes typed rows as CSV (a header of the field names, one row per item;
/// `None` is an empty cell), atomically.
pub fn write_records<T: serde::Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("CSV buffer: {e}"))?;
    write_atomic(path, &bytes)
}

/// Writes every table of `result` as `dir/<name>.csv`.
pub fn write_tables(dir: &Path, result: &dyn Tables) -> Result<()> {
    for (name, table) in result.tables() {
        write_table(&dir.join(format!("{name}.csv")), &table)?;
    }
    Ok(())
}

/// Writes any serialisable value as pretty JSON, atomically.
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Writes a result's tables and its `summary.json` into `dir`.
pub fn write_result<T: serde::Serialize + Tables>(dir: &Path, result: &T) -> Result<()> {
    write_tables(dir, result)?;
    write_json(&dir.join("summary.json"), result)
}

/// Prints the one JSON document of a `--json` run on standard output.
pub fn emit_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<()> {
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    serde_json::to_writer_pretty(&mut lock, value)?;
    writeln!(lock)?;
    Ok(())
}

/// A plain progress bar of `len` steps on standard error.
pub fn progress(label: &str, len: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(len),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg:>12} [{bar:40}] {percent:>3}% {elapsed}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(label.to_string());
    bar
}

/// Largest number of samples kept for the figures of a streamed run.
pub const PLOT_SAMPLES: usize = 20_000;

/// Streams a run's samples to a CSV file as they are computed (the bytes
/// [`write_table`] writes for the same samples), through a temporary file in
/// the output folder's staging area, so that memory does not grow with the
/// duration (issue 14 item 6). It keeps a bounded copy for the figures: every
/// sample when the run has at most [`PLOT_SAMPLES`], otherwise, per bucket of
/// consecutive samples, the two samples where the first output is smallest
/// and largest (the envelope a line plot of the whole run shows), and the
/// last [`PLOT_TAIL_SAMPLES`] at full rate (for the zoom on the last cycles).
/// A failed write stops the run (`cancelled`) and is returned by [`finish`](Self::finish).
pub struct CsvStream {
    path: std::path::PathBuf,
    target: std::path::PathBuf,
    tmp: std::path::PathBuf,
    writer: Option<csv::Writer<std::io::BufWriter<std::fs::File>>>,
    error: Option<anyhow::Error>,
    record: Vec<String>,
    names: Vec<String>,
    stride: usize,
    bucket: Vec<f64>,
    bucket_len: usize,
    kept: Vec<Vec<f64>>,
    tail: Vec<f64>,
    tail_next: usize,
    tail_len: usize,
}

/// Samples kept at full rate at the end of a long streamed run (the zoom
/// panel of the last mesh cycles draws them, not the bucket extremes).
pub const PLOT_TAIL_SAMPLES: usize = 4096;

impl CsvStream {
    /// A stream to `path` with columns `t` and `outputs`, for a run of about
    /// `expected_samples` samples.
    pub fn create(path: &Path, outputs: &[String], expected_samples: usize) -> Result<Self> {
        let target = crate::stage::resolve(path);
        let (file, tmp) = crate::stage::create_temporary(&target)?;
        let mut writer = csv::Writer::from_writer(std::io::BufWriter::with_capacity(1 << 16, file));
        let mut names = vec!["t".to_string()];
        names.extend(outputs.iter().cloned());
        if let Err(e) = writer.write_record(&names) {
            let _ = std::fs::remove_file(&tmp);
            return Err(anyhow::anyhow!("cannot write {}: {e}", path.display()));
        }
        let stride = expected_samples.div_ceil(PLOT_SAMPLES / 2).max(1);
        let stride = if expected_samples <= PLOT_SAMPLES {
            1
        } else {
            stride
        };
        Ok(CsvStream {
            path: path.to_path_buf(),
            target,
            tmp,
            writer: Some(writer),
            error: None,
            record: Vec::with_capacity(names.len()),
            kept: vec![Vec::new(); names.len()],
            bucket: Vec::with_capacity(2 * names.len()),
            bucket_len: 0,
            tail: vec![
                0.0;
                if stride > 1 {
                    PLOT_TAIL_SAMPLES * names.len()
                } else {
                    0
                }
            ],
            tail_next: 0,
            tail_len: 0,
            names,
            stride,
        })
    }

    fn flush_bucket(&mut self) {
        let w = self.names.len();
        if self.bucket_len == 0 {
            return;
        }
        // The two kept rows (smallest and largest first output), in time order.
        let (lo, hi) = (0, w);
        let (first, second) = if self.bucket[lo] <= self.bucket[hi] {
            (lo, hi)
        } else {
            (hi, lo)
        };
        let same = self.bucket[lo] == self.bucket[hi];
        for at in [first, second].into_iter().take(if same { 1 } else { 2 }) {
            for (c, v) in self.kept.iter_mut().zip(&self.bucket[at..at + w]) {
                c.push(*v);
            }
        }
        self.bucket_len = 0;
    }

    /// Closes the file and moves it to its place in the staging area; the
    /// first write error of the run, if any.
    pub fn finish(mut self) -> Result<()> {
        let done = match (self.error.take(), self.writer.take()) {
            (Some(e), _) => Err(e),
            (None, Some(w)) => w
                .into_inner()
                .map_err(|e| anyhow::anyhow!("cannot write {}: {}", self.path.display(), e.error()))
                .and_then(|b| {
                    b.into_inner().map_err(|e| {
                        anyhow::anyhow!("cannot write {}: {}", self.path.display(), e.error())
                    })
                })
                .map(|f| {
                    f.sync_all().ok();
                }),
            (None, None) => Ok(()),
        };
        let renamed = done.and_then(|_| {
            std::fs::rename(&self.tmp, &self.target)
                .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", self.path.display()))
        });
        if renamed.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        renamed
    }

    /// The write error that stopped the run, if any (the temporary file is
    /// removed when the stream is dropped).
    pub fn take_error(&mut self) -> Option<anyhow::Error> {
        self.error.take()
    }

    /// The samples kept for the figures, as a table with the file's columns:
    /// for a long run the bucket extremes up to the full-rate tail, then the tail.
    pub fn plot_table(&mut self) -> Table {
        self.flush_bucket();
        if self.tail_len > 0 {
            let w = self.names.len();
            let start = (self.tail_next + PLOT_TAIL_SAMPLES - self.tail_len) % PLOT_TAIL_SAMPLES;
            let t0 = self.tail[start * w];
            let keep = self.kept[0].partition_point(|t| *t < t0);
            for c in self.kept.iter_mut() {
                c.truncate(keep);
            }
            for k in 0..self.tail_len {
                let i = (start + k) % PLOT_TAIL_SAMPLES;
                for (c, v) in self.kept.iter_mut().zip(&self.tail[i * w..(i + 1) * w]) {
                    c.push(*v);
                }
            }
        }
        let mut t = Table::new();
        for (n, c) in self.names.iter().zip(std::mem::take(&mut self.kept)) {
            let _ = t.push(n, c);
        }
        t
    }
}

impl geardyn::integrate::Observer for CsvStream {
    fn observe(&mut self, t: f64, outputs: &[f64]) {
        if self.error.is_some() {
            return;
        }
        use std::fmt::Write as _;
        self.record.resize(outputs.len() + 1, String::new());
        for (field, v) in self
            .record
            .iter_mut()
            .zip(std::iter::once(&t).chain(outputs))
        {
            field.clear();
            let _ = write!(field, "{v}");
        }
        if let Some(w) = self.writer.as_mut() {
            if let Err(e) = w.write_record(&self.record) {
                self.error = Some(anyhow::anyhow!("cannot write {}: {e}", self.path.display()));
                return;
            }
        }
        if self.stride == 1 {
            self.kept[0].push(t);
            for (c, v) in self.kept[1..].iter_mut().zip(outputs) {
                c.push(*v);
            }
            return;
        }
        let w = self.names.len();
        let at = self.tail_next * w;
        self.tail[at] = t;
        self.tail[at + 1..at + w].copy_from_slice(outputs);
        self.tail_next = (self.tail_next + 1) % PLOT_TAIL_SAMPLES;
        self.tail_len = (self.tail_len + 1).min(PLOT_TAIL_SAMPLES);
        let x = outputs.first().copied().unwrap_or(0.0);
        if self.bucket_len == 0 {
            self.bucket.clear();
            for _ in 0..2 {
                self.bucket.push(t);
                self.bucket.extend_from_slice(outputs);
            }
        } else {
            if x < self.bucket[1] {
                self.bucket[0] = t;
                self.bucket[1..w].copy_from_slice(outputs);
            }
            if x > self.bucket[w + 1] {
                self.bucket[w] = t;
                self.bucket[w + 1..].copy_from_slice(outputs);
            }
        }
        self.bucket_len += 1;
        if self.bucket_len == self.stride {
            self.flush_bucket();
        }
    }

    fn cancelled(&self) -> bool {
        self.error.is_some()
    }
}

impl Drop for CsvStream {
    fn drop(&mut self) {
        // Not finished (an error path): leave no temporary file behind.
        if self.writer.is_some() {
            drop(self.writer.take());
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
