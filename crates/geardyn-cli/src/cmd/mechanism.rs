//! `geardyn mechanism <modes|time|sweep|bifurcation> --params FILE.toml [-o DIR] [--json]`:
//! any mechanism written in the model language (`docs/mechanisms.md`). The
//! command parses, calls the library analysis, serialises and draws.
use crate::common::{info, input_error, lib_error, out_dir, read_text, Bar, CommonArgs};
use crate::output::{emit_json, write_json, write_result, CsvStream};
use crate::plot::{line_plot, Series};
use anyhow::Result;
use geardyn::integrate::Discard;
use geardyn::model::mechanism::{
    self, MechanismFile, MechanismModes, MechanismSweep, MechanismTime,
};
use geardyn::model::spur_pair::SweepDirection;
use geardyn::nonlinear::Branch;
use geardyn::study::bifurcation::MechanismBifurcation;
use std::path::Path;

/// The default mechanism when `--params` is absent (`geardyn example mechanism-gearbox`).
pub const DEFAULT_TOML: &str = geardyn::scenario::mechanism::GEARBOX_TOML;

/// The worked examples, `(name, text)`: `geardyn example mechanism-<name>`.
pub const EXAMPLES: [(&str, &str); 3] = geardyn::scenario::mechanism::EXAMPLES;

/// Analyses of a mechanism file.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Natural modes about the static equilibrium (or q = 0): frequencies, shapes, kinetic-energy split per body, damped modes; with [mechanism.frame] gyroscopic modes at carrier speeds and the first instability; frequencies [Hz], shapes in the coordinates' units [m or rad] (modes.csv, summary.json, plot). Your own model: no seed figure.
    Modes {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Time response from the static equilibrium with the file's [solver]: every [[output]] against t [s], in the output's unit ([m], [rad], [N], [N·m], ...; time.csv, summary.json, plots). Your own model: no seed figure.
    Time {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Frequency response: speed or load frequency swept up then down with continuation; RMS, amplitude and contact loss of the [sweep] output per point against speed [rpm] or frequency [Hz] (sweep.csv, summary.json, plot). Your own model: no seed figure.
    Sweep {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Bifurcation diagram over the reference speed [rpm]: Poincaré samples at the mesh period of one mesh on up and down continuation (the mechanism rebuilt at each speed), period, impact regime of that mesh, optional Lyapunov exponent (samples.csv, points.csv, summary.json, plots; docs/nonlinear.md).
    Bifurcation {
        #[command(flatten)]
        common: CommonArgs,
        /// The mesh whose period is the section period (default: [sweep].mesh, or the only mesh).
        #[arg(long, value_name = "NAME")]
        mesh: Option<String>,
        /// Diagram settings (TOML, the fields of docs/nonlinear.md's BifurcationSettings: start, end [rpm], points, transient_periods, sampled_periods, lyapunov, [period], [integrator]); start/end/points default to the file's [sweep] speed range.
        #[arg(long, value_name = "FILE.toml")]
        settings: Option<std::path::PathBuf>,
        /// Mesh periods of each point's impact pass.
        #[arg(long, value_name = "N", default_value_t = 50)]
        impact_periods: usize,
        /// Speed [rpm] of the Poincaré-map plot (default: the middle of the grid).
        #[arg(long, value_name = "RPM")]
        poincare_at: Option<f64>,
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
            let r = match &dir {
                // Streamed to time.csv (issue 14 item 6): memory does not
                // grow with the duration; the plots draw the stream's kept rows.
                Some(d) => {
                    let run = file.validate_run().map_err(lib_error(&label))?;
                    let names = mechanism::output_names(&file).map_err(lib_error(&label))?;
                    let expected =
                        (run.duration_s * run.sample_rate_hz).clamp(0.0, 1e9) as usize + 1;
                    let mut csv = CsvStream::create(&d.join("time.csv"), &names, expected)?;
                    let mut r = match mechanism::time_streamed(&file, &Bar::new(), &mut csv) {
                        Ok(r) => r,
                        // A failed write cancels the run: report the write error.
                        Err(e) => {
                            return Err(csv.take_error().unwrap_or_else(|| lib_error(&label)(e)))
                        }
                    };
                    r.series = csv.plot_table();
                    csv.finish()?;
                    write_json(&d.join("summary.json"), &r)?;
                    draw_time(d, &r)?;
                    info(format!("wrote {}", d.display()));
                    r
                }
                None => mechanism::time_streamed(&file, &Bar::new(), &mut Discard)
                    .map_err(lib_error(&label))?,
            };
            crate::common::warn_aliasing(
                "mechanism output",
                &r.mesh_hz,
                r.sample_rate_hz,
                "run.sample_rate_hz",
            );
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
        Command::Bifurcation {
            common,
            mesh,
            settings,
            impact_periods,
            poincare_at,
        } => {
            let (file, label) = load(&common)?;
            let (settings, mesh) = bifurcation_settings(&file, settings.as_deref(), mesh)?;
            let dir = out_dir(&common)?;
            info(format!(
                "bifurcation over the reference speed {} … {} rpm, {} points per branch, section at the period of mesh {mesh}",
                settings.start, settings.end, settings.points
            ));
            let r = geardyn::study::bifurcation::mechanism_bifurcation(
                &file,
                &mesh,
                &settings,
                impact_periods,
            )
            .map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                let grid = settings.grid();
                let at = poincare_at.unwrap_or(grid[grid.len() / 2]);
                let at = grid
                    .iter()
                    .copied()
                    .min_by(|a, b| (a - at).abs().total_cmp(&(b - at).abs()))
                    .unwrap_or(at);
                write_bifurcation(d, &r, at)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
    }
    Ok(())
}

/// The diagram settings: `--settings` (any subset of the fields), the
/// speed range from `[sweep]` where the file does not give one, and the mesh.
fn bifurcation_settings(
    file: &MechanismFile,
    path: Option<&Path>,
    mesh: Option<String>,
) -> Result<(geardyn::nonlinear::BifurcationSettings, String)> {
    let (doc, label) = match path {
        Some(p) => {
            let label = p.display().to_string();
            let text = read_text(p, "bifurcation settings")?;
            (
                geardyn::scenario::load::parse_document(&text, &label).map_err(input_error)?,
                label,
            )
        }
        None => (toml::Table::new(), "built-in defaults".to_string()),
    };
    let mut s: geardyn::nonlinear::BifurcationSettings =
        geardyn::scenario::load::from_document(doc.clone(), &label).map_err(input_error)?;
    let sweep = file
        .sweep
        .as_ref()
        .filter(|s| s.parameter == geardyn::scenario::mechanism::SweepParameter::Speed);
    for (key, value) in [
        ("start", sweep.map(|s| s.from)),
        ("end", sweep.map(|s| s.to)),
        ("points", sweep.map(|s| s.points as f64)),
    ] {
        if !doc.contains_key(key) {
            let v = value.ok_or_else(|| {
                input_error(format!(
                    "{label}: {key} [rpm] is missing and the mechanism file has no [sweep] with parameter = \"speed\" to take it from"
                ))
            })?;
            match key {
                "start" => s.start = v,
                "end" => s.end = v,
                _ => s.points = v as usize,
            }
        }
    }
    let mesh = match mesh.or_else(|| sweep.and_then(|s| s.mesh.clone())) {
        Some(m) => m,
        None => {
            let built = file.build().map_err(lib_error(&label))?;
            match built.meshes.as_slice() {
                [only] => only.name.clone(),
                many => {
                    return Err(input_error(format!(
                        "--mesh: the mechanism has {} meshes ({}); name the one whose period is the section period",
                        many.len(),
                        many.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", ")
                    )))
                }
            }
        }
    };
    Ok((s, mesh))
}

/// `samples.csv` (with the mesh deflection at each sample), `points.csv`,
/// `summary.json` and the plots: the diagram of the mesh deflection, λT
/// (when computed), period and impact regime along the speed, and the
/// return map `δ_k ↦ δ_{k+1}` at `at` [rpm].
pub fn write_bifurcation(dir: &Path, r: &MechanismBifurcation, at: f64) -> Result<()> {
    write_result(dir, r)?;
    let d = &r.diagram;
    let index: std::collections::HashMap<(bool, usize, usize), f64> = d
        .samples
        .iter()
        .zip(&r.sample_deflection)
        .map(|(s, x)| ((s.branch == Branch::Up, s.point, s.sample), *x))
        .collect();
    let deflection = |s: &geardyn::nonlinear::SectionSample| {
        index
            .get(&(s.branch == Branch::Up, s.point, s.sample))
            .map_or(f64::NAN, |x| x * 1e6)
    };
    let impact: Vec<_> = r.points.iter().map(|p| p.impact).collect();
    crate::cmd::spur_pair::draw_diagram(
        dir,
        d,
        &deflection,
        &crate::cmd::spur_pair::Labels {
            parameter: "reference speed [rpm]".into(),
            state: format!("deflection of {} at the section [µm]", r.mesh),
            title: r.name.clone(),
        },
        Some(&impact),
    )?;
    let next = |s: &geardyn::nonlinear::SectionSample| {
        index
            .get(&(s.branch == Branch::Up, s.point, s.sample + 1))
            .map_or(f64::NAN, |x| x * 1e6)
    };
    crate::cmd::spur_pair::poincare_plot(
        dir,
        d,
        at,
        &|s| (deflection(s), next(s)),
        "δ_k [µm]",
        "δ_{k+1} [µm]",
    )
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
    let file = MechanismFile::from_document(doc, &label).map_err(input_error)?;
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

/// One plot per output of `r.series` (the first 12).
fn draw_time(dir: &Path, r: &MechanismTime) -> Result<()> {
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
