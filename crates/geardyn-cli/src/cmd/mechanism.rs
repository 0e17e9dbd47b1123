//! `geardyn mechanism <modes|time|sweep> --params FILE.toml [-o DIR] [--json]`:
//! any mechanism written in the model language (`docs/mechanisms.md`). The
//! command parses, calls the library analysis, serialises and draws.
use crate::common::{info, input_error, lib_error, out_dir, read_text, Bar, CommonArgs};
use crate::output::{emit_json, write_result};
use crate::plot::{line_plot, Series};
use anyhow::Result;
use geardyn::model::mechanism::{
    self, MechanismFile, MechanismModes, MechanismSweep, MechanismTime,
};
use geardyn::model::spur_pair::SweepDirection;
use std::path::Path;

/// The default mechanism when `--params` is absent (`geardyn example mechanism-gearbox`).
pub const DEFAULT_TOML: &str = geardyn::scenario::mechanism::GEARBOX_TOML;

/// The worked examples, `(name, text)`: `geardyn example mechanism-<name>`.
pub const EXAMPLES: [(&str, &str); 3] = geardyn::scenario::mechanism::EXAMPLES;

/// Analyses of a mechanism file.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Natural modes about the static equilibrium (or q = 0): frequencies, shapes, kinetic-energy split per body, damped modes; with [mechanism.frame] gyroscopic modes at carrier speeds and the first instability (modes.csv, summary.json, plot).
    Modes {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Time response from the static equilibrium with the file's [solver]: every [[output]] (time.csv, summary.json, plots).
    Time {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Frequency response: speed or load frequency swept up then down with continuation; RMS, amplitude and contact loss of the [sweep] output per point (sweep.csv, summary.json, plot).
    Sweep {
        #[command(flatten)]
        common: CommonArgs,
    },
}

/// Runs a mechanism analysis.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Modes { common } => {
            let (file, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = mechanism::modes(&file).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_modes(d, &r)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Time { common } => {
            let (file, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = mechanism::time(&file, &Bar::new()).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_time(d, &r)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Sweep { common } => {
            let (file, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = mechanism::sweep(&file).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_sweep(d, &r)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
    }
    Ok(())
}

/// A mechanism file is a whole mechanism: it is not merged onto a default
/// (unlike the model scenarios); `--set` overrides apply to it.
fn load(common: &CommonArgs) -> Result<(MechanismFile, String)> {
    let (text, label) = match &common.params {
        Some(path) => (
            read_text(path, "mechanism file")?,
            path.display().to_string(),
        ),
        None => (DEFAULT_TOML.to_string(), "built-in defaults".to_string()),
    };
    if common.set.is_empty() {
        let file = MechanismFile::parse(&text, &label).map_err(input_error)?;
        return Ok((file, label));
    }
    let mut doc = geardyn::scenario::load::parse_document(&text, &label).map_err(input_error)?;
    for s in &common.set {
        let o = geardyn::scenario::load::Override::parse(s).map_err(input_error)?;
        geardyn::scenario::load::set_path(&mut doc, &o.path, o.value).map_err(input_error)?;
    }
    let label = format!("{label} (with --set)");
    let file = geardyn::scenario::load::from_document(doc, &label).map_err(input_error)?;
    Ok((file, label))
}

/// `modes.csv`, `summary.json`, `frequencies.png`.
pub fn write_modes(dir: &Path, r: &MechanismModes) -> Result<()> {
    write_result(dir, r)?;
    let index: Vec<f64> = (1..=r.modes.len()).map(|i| i as f64).collect();
    let hz: Vec<f64> = r.modes.iter().map(|m| m.frequency_hz).collect();
    line_plot(
        &dir.join("frequencies.png"),
        &format!("{}: natural frequencies", r.name),
        "mode",
        "frequency [Hz]",
        vec![Series::points("", index, hz)],
    )
}

/// `time.csv`, `summary.json`, one plot per output (the first 12).
pub fn write_time(dir: &Path, r: &MechanismTime) -> Result<()> {
    write_result(dir, r)?;
    let t = r.series.column("t").unwrap_or(&[]).to_vec();
    for (name, values) in r.series.iter().skip(1).take(12) {
        line_plot(
            &dir.join(format!("{name}.png")),
            &format!("{}: {name}", r.name),
            "t [s]",
            name,
            vec![Series::line("", t.clone(), values.to_vec())],
        )?;
    }
    Ok(())
}

/// `sweep.csv`, `summary.json`, `sweep.png`.
pub fn write_sweep(dir: &Path, r: &MechanismSweep) -> Result<()> {
    write_result(dir, r)?;
    let branch = |d: SweepDirection, name: &str| {
        let b: Vec<&mechanism::SweepRecord> =
            r.points.iter().filter(|p| p.direction == d).collect();
        Series::line(
            name,
            b.iter().map(|p| p.excitation_hz).collect(),
            b.iter().map(|p| p.rms).collect(),
        )
    };
    line_plot(
        &dir.join("sweep.png"),
        &format!("{}: frequency response of {}", r.name, r.output),
        "excitation frequency [Hz]",
        &format!("RMS of {}", r.output),
        vec![
            branch(SweepDirection::Up, "up"),
            branch(SweepDirection::Down, "down"),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_writes_its_files() {
        let dir = std::env::temp_dir().join(format!("geardyn-mechanism-{}", std::process::id()));
        let file = dir.join("rp.toml");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&file, EXAMPLES[1].1).unwrap();
        let common = CommonArgs {
            params: Some(file),
            out: Some(dir.join("out")),
            json: false,
            set: vec![],
        };
        run(Command::Modes { common }).unwrap();
        crate::stage::commit_all().unwrap();
        for f in ["modes.csv", "summary.json", "frequencies.png"] {
            assert!(dir.join("out").join(f).exists(), "{f}");
        }
        let csv = std::fs::read_to_string(dir.join("out/modes.csv")).unwrap();
        assert!(
            csv.starts_with("mode,frequency_hz,pinion.rz,rack.x"),
            "{csv}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
