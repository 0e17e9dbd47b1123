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
