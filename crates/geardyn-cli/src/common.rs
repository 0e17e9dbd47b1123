//! Arguments, scenario loading, progress and the two kinds of failure shared
//! by every analysis command.
use anyhow::Result;
use std::path::{Path, PathBuf};

/// Flags every analysis accepts.
#[derive(Debug, Clone, clap::Args)]
pub struct CommonArgs {
    /// Scenario file (TOML); the model's built-in defaults when absent
    /// (`geardyn example <model>` prints them).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Output folder for CSV, summary.json and PNG plots (created if missing).
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON document with the results on standard output.
    #[arg(long)]
    pub json: bool,
    /// Override one field by its dotted path, after the file:
    /// `--set mesh.half_backlash_um=5` (repeatable; units as the field name says).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// Bad user input: printed as one line, exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// A run that did not complete (divergence, step limit, Newton failure):
/// printed as one line with time and coordinate, exit code 1.
#[derive(Debug)]
pub struct RunError(pub String);

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RunError {}

/// Wraps any displayable error as an [`InputError`].
pub fn input_error(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(InputError(e.to_string()))
}

/// Sorts a library error into bad input of `label` (the scenario file; exit
/// code 2) or a failed run (exit code 1).
pub fn lib_error(label: &str) -> impl Fn(geardyn::Error) -> anyhow::Error + '_ {
    move |e| {
        if e.is_input() {
            input_error(geardyn::scenario::in_file(e, label))
        } else {
            anyhow::Error::new(RunError(e.to_string()))
        }
    }
}

/// Largest scenario file read [bytes]: a parameter file is a few kB.
pub const MAX_SCENARIO_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a text file of at most `MAX_SCENARIO_BYTES` (so `--params /dev/zero` is refused).
pub fn read_text(path: &Path, what: &str) -> Result<String> {
    use std::io::Read;
    let label = path.display().to_string();
    let f = std::fs::File::open(path)
        .map_err(|e| input_error(format!("{label}: cannot read {what}: {e}")))?;
    let mut text = String::new();
    f.take(MAX_SCENARIO_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| input_error(format!("{label}: cannot read {what}: {e}")))?;
    if text.len() as u64 > MAX_SCENARIO_BYTES {
        return Err(input_error(format!(
            "{label}: {what} larger than {} MiB",
            MAX_SCENARIO_BYTES / (1024 * 1024)
        )));
    }
    Ok(text)
}

/// Reads the scenario: the model's defaults, the file given with `--params`
/// (whole or partial) merged onto them, then every `--set`. Returns the
/// parsed value and the label used in error messages.
pub fn load_params<T: serde::de::DeserializeOwned>(
    common: &CommonArgs,
    default_toml: &str,
) -> Result<(T, String)> {
    let overrides = common
        .set
        .iter()
        .map(|s| geardyn::scenario::load::Override::parse(s))
        .collect::<geardyn::Result<Vec<_>>>()
        .map_err(input_error)?;
    let text = match &common.params {
        Some(path) => Some((
            read_text(path, "scenario file")?,
            path.display().to_string(),
        )),
        None => None,
    };
    geardyn::scenario::load::load(
        default_toml,
        text.as_ref().map(|(t, l)| (t.as_str(), l.as_str())),
        &overrides,
    )
    .map_err(input_error)
}

/// Creates the output folder (and registers its staging folder, which also
/// proves it writable; see [`crate::stage`]).
pub fn prepare_out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| {
        input_error(format!(
            "output folder {}: cannot create: {e}",
            dir.display()
        ))
    })?;
    if !dir.is_dir() {
        return Err(input_error(format!(
            "output folder {}: not a folder",
            dir.display()
        )));
    }
    crate::stage::register(dir).map_err(|e| input_error(format!("{e:#}: not writable")))
}

/// Prepares `--out` when given (before any work, so a bad folder fails fast).
pub fn out_dir(common: &CommonArgs) -> Result<Option<PathBuf>> {
    if let Some(d) = &common.out {
        prepare_out_dir(d)?;
    }
    Ok(common.out.clone())
}

/// Prints an informational line on standard error (never on standard output).
pub fn info(message: impl AsRef<str>) {
    eprintln!("{}", message.as_ref());
}

/// A progress bar on standard error fed by the library's [`Monitor`]
/// reports; hidden when standard error is not a terminal.
///
/// [`Monitor`]: geardyn::integrate::Monitor
pub struct Bar {
    bar: indicatif::ProgressBar,
}

impl Bar {
    /// A bar of 1000 steps.
    pub fn new() -> Self {
        Bar {
            bar: crate::output::progress("", 1000),
        }
    }
}

impl Default for Bar {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl geardyn::integrate::Monitor for Bar {
    fn progress(&self, label: &str, fraction: f64) {
        self.bar.set_message(label.to_string());
        self.bar
            .set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
    }
}
