//! `geardyn spur-pair <time|sweep|spectrum|bifurcation>`: parse, call the library, write, draw.
use crate::common::{info, lib_error, load_params, out_dir, Bar, CommonArgs};
use crate::output::{emit_json, write_json, write_result, CsvStream};
use crate::plot::{
    line_plot, plot_marked, plot_zoomed, scatter_plot, to_db, Marker, MarkerKind, PlotSpec, Series,
};
use crate::report::Figure;
use anyhow::Result;
use geardyn::analysis::spur_pair as an;
use geardyn::model::spur_pair::analysis::{SpectrumResponse, TimeResponse};
use geardyn::model::spur_pair::{SweepDirection, SweepResult};
use geardyn::nonlinear::BifurcationDiagram;
use geardyn::scenario::spur_pair::SpurPairScenario;
use geardyn::study::bifurcation::{impact_code, period_code, SpurPairBifurcation};
use std::path::Path;

/// The default scenario (`geardyn example spur-pair`).
pub const EXAMPLE_TOML: &str = geardyn::scenario::spur_pair::EXAMPLE_TOML;

/// Analyses of the single-DOF spur pair.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Time response at the scenario's speed: DTE [m], mesh force [N], contact state; steady-state statistics and the dynamic factor F_max/F_m [-] (CSV, summary.json, plots: the whole run and its last mesh cycles). Core model, no seed figure.
    Time {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Frequency-response curve (Kahraman & Singh 1990 Fig. 6): mesh frequency swept up then down with continuation; RMS and amplitude of the DTE [m] per point, jumps reported.
    Sweep {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Amplitude spectrum [m, and dB re 1 µm] of the steady-state DTE against f [Hz], the mesh orders k·f_m and the natural frequency marked; warns when f_m is above the Nyquist frequency. Core model, no seed figure.
    Spectrum {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Bifurcation diagram of the dimensionless pair of [bifurcation] (default Kahraman & Singh 1990 at light load): Poincaré samples at the mesh period on up and down continuation, period, largest Lyapunov exponent and impact regime per point (samples.csv, points.csv, summary.json, plots; docs/nonlinear.md).
    Bifurcation {
        #[command(flatten)]
        common: CommonArgs,
    },
}

fn load(common: &CommonArgs) -> Result<(SpurPairScenario, String)> {
    let (mut s, label): (SpurPairScenario, String) = load_params(common, EXAMPLE_TOML)?;
    // `mesh.stiffness_table` is relative to the scenario file.
    s.base_dir = common
        .params
        .as_ref()
        .and_then(|p| p.parent())
        .map(|d| d.to_path_buf());
    Ok((s, label))
}

/// Runs a spur-pair analysis.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Time { common } => {
            let (s, label) = load(&common)?;
            let dir = out_dir(&common)?;
            // Streamed: the samples go to time.csv as they are computed (or
            // nowhere without -o), so memory does not grow with the duration.
            let r = match &dir {
                Some(dir) => {
                    let expected =
                        (s.run.duration * s.run.sample_rate_hz).clamp(0.0, 1e9) as usize + 1;
                    let mut csv =
                        CsvStream::create(&dir.join("time.csv"), &an::output_names(), expected)?;
                    let run = an::time_streamed(&s, &Bar::new(), &mut csv);
                    let mut r = match run {
                        Ok(r) => r,
                        // A failed write cancels the run: report the write error.
                        Err(e) => {
                            return Err(csv.take_error().unwrap_or_else(|| lib_error(&label)(e)))
                        }
                    };
                    r.series = csv.plot_table();
                    csv.finish()?;
                    write_json(&dir.join("summary.json"), &r)?;
                    draw_time(dir, &r)?;
                    info(format!("wrote {}", dir.display()));
                    r
                }
                None => an::time_streamed(&s, &Bar::new(), &mut geardyn::integrate::Discard)
                    .map_err(lib_error(&label))?,
            };
            warn_time_alias(&r, s.run.sample_rate_hz);
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Sweep { common } => {
            let (s, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = an::sweep(&s).map_err(lib_error(&label))?;
            if let Some(dir) = dir {
                write_sweep(&dir, &r)?;
                info(format!("wrote {}", dir.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Spectrum { common } => {
            let (s, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = an::spectrum(&s, &Bar::new()).map_err(lib_error(&label))?;
            warn_alias(&r);
            if let Some(dir) = dir {
                write_spectrum(&dir, &r)?;
                info(format!("wrote {}", dir.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Bifurcation { common } => {
            let (s, label) = load(&common)?;
            let dir = out_dir(&common)?;
            info(format!(
                "bifurcation over {} = {} … {}, {} points per branch",
                s.bifurcation.parameter,
                s.bifurcation.start,
                s.bifurcation.end,
                s.bifurcation.points
            ));
            let r = geardyn::study::bifurcation::spur_pair_bifurcation(&s)
                .map_err(lib_error(&label))?;
            if let Some(dir) = dir {
                write_bifurcation(&dir, &r)?;
                info(format!("wrote {}", dir.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
    }
    Ok(())
}

/// `samples.csv`, `points.csv`, `summary.json` and the plots of a spur-pair diagram.
pub fn write_bifurcation(dir: &Path, r: &SpurPairBifurcation) -> Result<()> {
    write_result(dir, r)?;
    let d = &r.diagram;
    let x = |s: &geardyn::nonlinear::SectionSample| s.state[0];
    draw_diagram(
        dir,
        d,
        &x,
        &Labels {
            parameter: d.parameter.clone(),
            state: "DTE at the section x̄ = q/b [-]".into(),
            title: format!(
                "Spur pair (ζ = {}, F̄m = {}, ē = {})",
                r.damping_ratio, r.mean_force, r.error_amplitude
            ),
        },
        None,
    )?;
    poincare_plot(
        dir,
        d,
        r.poincare_parameter,
        &|s| (s.state[0], s.state[1]),
        "x̄ [-]",
        "dx̄/dτ [-]",
    )
}

/// Axis labels of the diagram plots.
pub struct Labels {
    /// The parameter axis.
    pub parameter: String,
    /// The sampled quantity.
    pub state: String,
    /// Title prefix.
    pub title: String,
}

/// `bifurcation.png` (the samples of both branches against the parameter),
/// `lyapunov.png` (λT per point, when computed), `period.png` and
/// `impact.png` (the motion and impact codes along the parameter).
pub fn draw_diagram(
    dir: &Path,
    d: &BifurcationDiagram,
    value: &dyn Fn(&geardyn::nonlinear::SectionSample) -> f64,
    labels: &Labels,
    impact: Option<&[Option<geardyn::nonlinear::ImpactSummary>]>,
) -> Result<()> {
    use geardyn::nonlinear::Branch;
    let branch_samples = |b: Branch, name: &str| {
        let s: Vec<_> = d.samples.iter().filter(|s| s.branch == b).collect();
        Series::points(
            name,
            s.iter().map(|s| s.parameter).collect(),
            s.iter().map(|s| value(s)).collect(),
        )
    };
    scatter_plot(
        &dir.join("bifurcation.png"),
        &format!(
            "{}: bifurcation diagram (Poincaré samples at the mesh period)",
            labels.title
        ),
        &labels.parameter,
        &labels.state,
        vec![
            branch_samples(Branch::Up, "up"),
            branch_samples(Branch::Down, "down"),
        ],
        1,
    )?;
    let per_point = |b: Branch, name: &str, f: &dyn Fn(usize) -> f64| {
        let idx: Vec<usize> = (0..d.points.len())
            .filter(|i| d.points[*i].branch == b)
            .collect();
        let mut pairs: Vec<(f64, f64)> = idx
            .iter()
            .map(|i| (d.points[*i].parameter, f(*i)))
            .collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        Series::points(
            name,
            pairs.iter().map(|p| p.0).collect(),
            pairs.iter().map(|p| p.1).collect(),
        )
    };
    let lyap = |i: usize| d.points[i].lyapunov.map_or(f64::NAN, |l| l.per_period);
    if d.points.iter().any(|p| p.lyapunov.is_some()) {
        scatter_plot(
            &dir.join("lyapunov.png"),
            &format!("{}: largest Lyapunov exponent", labels.title),
            &labels.parameter,
            "λT [1/mesh period] (< 0 periodic, > 0 chaotic)",
            vec![
                per_point(Branch::Up, "up", &lyap),
                per_point(Branch::Down, "down", &lyap),
            ],
            3,
        )?;
    }
    let period = |i: usize| period_code(d.points[i].motion);
    scatter_plot(
        &dir.join("period.png"),
        &format!("{}: motion", labels.title),
        &labels.parameter,
        "period n (0 quasi-periodic, −1 chaotic)",
        vec![
            per_point(Branch::Up, "up", &period),
            per_point(Branch::Down, "down", &period),
        ],
        3,
    )?;
    let class = |i: usize| {
        impact_code(match impact {
            Some(v) => v[i].map(|s| s.class),
            None => d.points[i].impact.map(|s| s.class),
        })
    };
    scatter_plot(
        &dir.join("impact.png"),
        &format!("{}: impact regime", labels.title),
        &labels.parameter,
        "0 no impact, 1 single-sided, 2 double-sided, 3 no contact",
        vec![
            per_point(Branch::Up, "up", &class),
            per_point(Branch::Down, "down", &class),
        ],
        3,
    )
}

/// `poincare.png`: the samples of the grid point `at` on each branch in the plane `plane(sample)`.
pub fn poincare_plot(
    dir: &Path,
    d: &BifurcationDiagram,
    at: f64,
    plane: &dyn Fn(&geardyn::nonlinear::SectionSample) -> (f64, f64),
    x_label: &str,
    y_label: &str,
) -> Result<()> {
    use geardyn::nonlinear::Branch;
    let series = |b: Branch, name: &str| {
        let pts: Vec<(f64, f64)> = d
            .samples
            .iter()
            .filter(|s| s.branch == b && s.parameter == at)
            .map(plane)
            .collect();
        Series::points(
            name,
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1).collect(),
        )
    };
    let label = d
        .points
        .iter()
        .filter(|p| p.parameter == at)
        .map(|p| format!("{:?} {}", p.branch, p.motion_label))
        .collect::<Vec<_>>()
        .join(", ");
    scatter_plot(
        &dir.join("poincare.png"),
        &format!("Poincaré map at {} = {at} ({label})", d.parameter),
        x_label,
        y_label,
        vec![series(Branch::Up, "up"), series(Branch::Down, "down")],
        2,
    )
}

/// The aliasing warning of the time record (`run.sample_rate_hz` = `rate`
/// [Hz] against f_m).
fn warn_time_alias(r: &TimeResponse, rate: f64) {
    crate::common::warn_aliasing(
        "recorded DTE",
        &[("the".into(), r.mesh_frequency_hz)],
        rate,
        "run.sample_rate_hz",
    );
}

fn warn_alias(r: &SpectrumResponse) {
    if r.mesh_frequency_aliased {
        info(format!(
            "warning: the mesh frequency {:.1} Hz is at or above the Nyquist frequency {:.1} Hz of run.sample_rate_hz: the DTE spectrum aliases",
            r.mesh_frequency_hz, r.nyquist_hz
        ));
    }
}

fn draw_time(dir: &Path, r: &TimeResponse) -> Result<Vec<Figure>> {
    let col = |n: &str| r.series.column(n).unwrap_or(&[]).to_vec();
    let t_ms: Vec<f64> = col("t").iter().map(|t| t * 1e3).collect();
    // The zoom: the last ZOOM_CYCLES mesh periods [ms].
    let window_ms = ZOOM_CYCLES / r.mesh_frequency_hz * 1e3;
    let zoom = format!("last {ZOOM_CYCLES} mesh cycles");
    plot_zoomed(
        &dir.join("dte.png"),
        &PlotSpec {
            title: "Dynamic transmission error".into(),
            x_label: "t [ms]".into(),
            y_label: "DTE [µm]".into(),
            series: vec![Series::line(
                "dte",
                t_ms.clone(),
                col("dte").iter().map(|x| x * 1e6).collect(),
            )],
            markers: vec![],
        },
        window_ms,
        &format!("Dynamic transmission error, {zoom}"),
    )?;
    plot_zoomed(
        &dir.join("mesh_force.png"),
        &PlotSpec {
            title: "Mesh force".into(),
            x_label: "t [ms]".into(),
            y_label: "F [N]".into(),
            series: vec![Series::line("mesh force", t_ms, col("mesh_force"))],
            markers: vec![],
        },
        window_ms,
        &format!("Mesh force, {zoom}"),
    )?;
    Ok(vec![
        Figure::new("dte.png", "DTE: whole run and its last mesh cycles"),
        Figure::new(
            "mesh_force.png",
            "mesh force: whole run and its last mesh cycles",
        ),
    ])
}

/// Mesh periods in the zoomed panel of the time plots.
const ZOOM_CYCLES: f64 = 5.0;

/// `sweep.csv`, `summary.json`, `sweep.png`.
pub fn write_sweep(dir: &Path, r: &SweepResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let branch = |d: SweepDirection, name: &str| {
        let b: Vec<_> = r.points.iter().filter(|p| p.direction == d).collect();
        Series::line(
            name,
            b.iter().map(|p| p.frequency_ratio).collect(),
            b.iter().map(|p| p.dte_amplitude * 1e6).collect(),
        )
    };
    line_plot(
        &dir.join("sweep.png"),
        "Frequency response of the backlash pair (DTE half peak-to-peak)",
        "mesh frequency / natural frequency [-]",
        "DTE amplitude [µm]",
        vec![
            branch(SweepDirection::Up, "sweep up"),
            branch(SweepDirection::Down, "sweep down"),
        ],
    )?;
    Ok(vec![Figure::new("sweep.png", "sweep")])
}

/// The time outputs plus `spectrum.csv`, `spectrum.png` (linear amplitude)
/// and `spectrum_db.png` (dB re 1 µm), both with the mesh orders `k f_m`
/// and the natural frequency marked.
pub fn write_spectrum(dir: &Path, r: &SpectrumResponse) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let mut figs = draw_time(dir, &r.time)?;
    let mesh_hz = r.mesh_frequency_hz;
    let fmax = (6.0 * mesh_hz).min(r.nyquist_hz);
    let sp = &r.spectrum;
    let keep = sp.frequencies_hz.partition_point(|f| *f <= fmax);
    let mut markers: Vec<Marker> = (1..=5)
        .map(|k| Marker::new(MarkerKind::Order, k as f64 * mesh_hz, format!("{k}×f_m")))
        .collect();
    markers.push(Marker::new(
        MarkerKind::Natural,
        r.natural_frequency_hz,
        format!("f_n {:.0} Hz", r.natural_frequency_hz),
    ));
    let f = sp.frequencies_hz[..keep].to_vec();
    let um: Vec<f64> = sp.amplitude[..keep].iter().map(|a| a * 1e6).collect();
    plot_marked(
        &dir.join("spectrum.png"),
        &PlotSpec {
            title: "Spectrum of the steady-state DTE (Hann)".into(),
            x_label: "f [Hz]".into(),
            y_label: "amplitude [µm]".into(),
            series: vec![Series::line("dte", f.clone(), um.clone())],
            markers: vec![],
        },
        &markers,
    )?;
    plot_marked(
        &dir.join("spectrum_db.png"),
        &PlotSpec {
            title: "Spectrum of the steady-state DTE (Hann), dB re 1 µm".into(),
            x_label: "f [Hz]".into(),
            y_label: "amplitude [dB re 1 µm]".into(),
            series: vec![Series::line("dte", f, to_db(&um, 1.0))],
            markers: vec![],
        },
        &markers,
    )?;
    figs.push(Figure::new("spectrum_db.png", "spectrum (dB)"));
    figs.push(Figure::new("spectrum.png", "spectrum"));
    Ok(figs)
}
