//! `geardyn planetary <modes|time|campbell>` and `geardyn modes-compare`:
//! planetary trains and the two-stage reducer of seed 001.
use crate::common::{
    info, input_error, lib_error, load_params, out_dir, prepare_out_dir, Bar, CommonArgs,
};
use crate::output::{emit_json, write_json, write_records, write_result, write_tables};
use crate::plot::{
    heatmap, kind_colour, line_plot, plot, plot_marked, shape_drawing, to_db, DrawnBody,
    HeatmapSpec, Marker, MarkerKind, PlotSpec, Series, ShapePanel,
};
use crate::report::Figure;
use anyhow::Result;
use geardyn::analysis::planetary as an;
use geardyn::modal::{parse_mode_csv, ModeComparison, ModeTable, RelativeTo};
use geardyn::model::planetary::analysis::{
    CampbellResult, ModesResult, RunupWaterfall, TransientResult,
};
use geardyn::scenario::planetary::PlanetaryFile;
use std::path::{Path, PathBuf};

/// The default scenario: the seed 001 reducer (`geardyn example reducer`).
pub const EXAMPLE_TOML: &str = geardyn::scenario::planetary::REDUCER_TOML;

/// Analyses of planetary trains.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Natural frequencies [Hz] at mean mesh stiffness, mode shapes, strain energy over meshes and bearings, and each mode's class (rotational / translational / planet) and multiplicity, found from the shapes (seed 001 Table 1 layout).
    Modes {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Transient at the scenario speed with every nonlinear factor (seed 001 §5.2, Figs. 8–9): mesh forces [N], DTE [m], input/output and housing accelerations [m/s²], sensor aliasing check, steady-state spectra with mesh frequencies and sidebands.
    Time {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Campbell diagram (natural frequencies [Hz] against input speed [rpm] with mesh-frequency orders, crossings = predicted resonances) and a slow run-up (RMS housing acceleration [m/s²] against speed [rpm]). Extends seed 001 (modes of Table 1 at the mean stiffness; the seed has no Campbell figure).
    Campbell {
        #[command(flatten)]
        common: CommonArgs,
    },
}

/// `geardyn modes-compare`: the seed's verification tables for two mode sets.
#[derive(Debug, Clone, clap::Args)]
pub struct ModesCompareArgs {
    /// Reference modes (e.g. measured): CSV with a header, a column `hz`, optionally `order` and one column per shape coordinate.
    #[arg(long, value_name = "A.csv")]
    pub reference: PathBuf,
    /// Model modes (e.g. computed, such as `planetary modes`' modes.csv), same format.
    #[arg(long, value_name = "B.csv")]
    pub model: PathBuf,
    /// Divide the relative error by `model` (seed 001 Table 1) or `reference`.
    #[arg(long, value_enum, default_value = "model")]
    pub relative_to: RelativeToArg,
    /// Output folder.
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON document.
    #[arg(long)]
    pub json: bool,
}

/// `--relative-to` values.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum RelativeToArg {
    /// Divide by the model frequency (seed 001 Table 1).
    Model,
    /// Divide by the reference frequency.
    Reference,
}

fn load(common: &CommonArgs) -> Result<(PlanetaryFile, String)> {
    load_params(common, EXAMPLE_TOML)
}

/// Runs a planetary analysis.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Modes { common } => {
            let (f, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = an::modes(&f).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_modes(d, &r)?;
                info(format!(
                    "modes: {} modes written to {}",
                    r.modes.len(),
                    d.display()
                ));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Time { common } => {
            let (f, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = an::time(&f, &Bar::new()).map_err(lib_error(&label))?;
            for w in &r.alias_warnings {
                info(format!(
                    "warning: sensor rate {} Hz is below twice the stage-{} mesh frequency {:.2} Hz: the housing signal aliases (appears at {:.2} Hz)",
                    w.rate_hz, w.stage + 1, w.mesh_hz, w.alias_hz
                ));
            }
            if let Some(d) = &dir {
                write_time(d, &r)?;
                info(format!(
                    "time: {} steps, written to {}",
                    r.stats.steps,
                    d.display()
                ));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Campbell { common } => {
            let (f, label) = load(&common)?;
            let dir = out_dir(&common)?;
            let r = an::campbell(&f, &Bar::new()).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_campbell(d, &r)?;
                info(format!("campbell: written to {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
    }
    Ok(())
}

/// `modes.csv`, `strain_energy.csv`, `summary.json`, `mode_shapes_NN.png`.
pub fn write_modes(dir: &Path, r: &ModesResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let n = r.dofs;
    let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let elastic: Vec<usize> = (0..r.modes.len())
        .filter(|&j| r.modes[j].hz > 0.0)
        .take(8)
        .collect();
    let mut figs = Vec::new();
    for chunk in elastic.chunks(4) {
        let series = chunk
            .iter()
            .map(|&j| {
                let s = &r.shapes[j];
                let peak = s
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()))
                    .max(f64::MIN_POSITIVE);
                Series::line(
                    format!("mode {} {:.0} Hz {}", j + 1, r.modes[j].hz, r.modes[j].kind),
                    x.clone(),
                    s.iter().map(|v| v / peak).collect(),
                )
            })
            .collect();
        let file = format!("mode_shapes_{:02}.png", chunk[0] + 1);
        line_plot(
            &dir.join(&file),
            "Mode shapes (normalised; coordinate order in modes.csv)",
            "coordinate index",
            "φ / max|φ|",
            series,
        )?;
        figs.push(Figure::new(&file, "modes"));
    }
    let mut figs: Vec<Figure> = figs.into_iter().take(1).collect();
    if !elastic.is_empty() {
        let first: Vec<usize> = elastic.iter().copied().take(6).collect();
        draw_mode_shapes(&dir.join("mode_drawing.png"), r, &first)?;
        figs.push(Figure::new(
            "mode_drawing.png",
            "mode shapes on the mechanism",
        ));
    }
    Ok(figs)
}

/// Colour of a body in the mode drawing: ring black, carrier grey, sun blue,
/// planets green.
fn body_colour(name: &str) -> (u8, u8, u8) {
    match name {
        "ring" => (20, 20, 20),
        "carrier" => (130, 130, 130),
        "sun" => (31, 119, 180),
        _ => (44, 160, 44),
    }
}

/// `mode_drawing.png`: modes `modes` (0-based) drawn on the mechanism, the
/// stages side by side, each mode's largest displacement (translation or
/// rotation arc `u = r θ`) drawn as a quarter of the largest ring radius.
fn draw_mode_shapes(path: &Path, r: &ModesResult, modes: &[usize]) -> Result<()> {
    let ring = r
        .bodies
        .iter()
        .map(|b| b.radius)
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let gap = 2.3 * ring;
    let panels: Vec<ShapePanel> = modes
        .iter()
        .map(|&j| {
            let shapes = r.body_shapes(j);
            let peak = shapes
                .iter()
                .map(|b| b.translation.0.hypot(b.translation.1).max(b.rotation.abs()))
                .fold(0.0f64, f64::max)
                .max(f64::MIN_POSITIVE);
            let k = 0.25 * ring / peak;
            let m = &r.modes[j];
            ShapePanel {
                title: format!("mode {} · {:.1} Hz · {}", j + 1, m.hz, m.kind),
                bodies: shapes
                    .iter()
                    .map(|b| {
                        let off = (b.body.stage - 1) as f64 * gap;
                        DrawnBody {
                            centre: (b.body.centre.0 + off, b.body.centre.1),
                            radius: b.body.radius,
                            translation: (k * b.translation.0, k * b.translation.1),
                            rotation: k * b.rotation / b.body.radius,
                            colour: body_colour(&b.body.name),
                            label: if b.body.name == "ring" {
                                format!("stage {}", b.body.stage)
                            } else {
                                String::new()
                            },
                        }
                    })
                    .collect(),
            }
        })
        .collect();
    shape_drawing(
        path,
        "Mode shapes on the mechanism (ring black, carrier grey, sun blue, planets green)",
        "grey: at rest; coloured: displaced, the largest displacement drawn as 1/4 of the ring radius; the marked radius shows the rotation u = r·θ",
        &panels,
    )
}

/// `time.csv`, `sensors.csv`, `spectra.csv`, `summary.json` and the plots of seed Figs. 8–9.
pub fn write_time(dir: &Path, r: &TransientResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let rec = &r.record;
    let times = rec.column("t").unwrap_or(&[]);
    let fs = r.record_rate_hz;
    let k0 = times
        .iter()
        .position(|&t| t >= r.steady_after_s)
        .unwrap_or(0);
    let k1 = (k0 + (0.1 * fs) as usize).min(times.len());
    let tw = times[k0..k1].to_vec();
    let col = |name: &str| rec.column(name).unwrap_or(&[])[k0..k1].to_vec();
    let stages = r.mesh_hz.len();
    let mut ring_series: Vec<Series> = (1..=stages)
        .map(|j| {
            Series::line(
                format!("stage {j} ring (housing), {fs} Hz model output"),
                tw.clone(),
                col(&format!("s{j}_ring_sensor_acc")),
            )
        })
        .collect();
    let sensors = &r.sensor_series;
    let ts = sensors.column("t").unwrap_or(&[]);
    let m = ts
        .iter()
        .take_while(|&&t| k1 > 0 && t <= times[k1 - 1])
        .count();
    for (name, v) in sensors.iter().skip(1) {
        ring_series.push(Series::points(
            format!("{name} sampled at {} Hz", r.sensor_rate_hz),
            ts[..m].to_vec(),
            v[..m].to_vec(),
        ));
    }
    line_plot(
        &dir.join("housing_acceleration.png"),
        "Tangential housing acceleration over the rings (cf. seed Fig. 8)",
        "t [s]",
        "a [m/s²]",
        ring_series,
    )?;
    line_plot(
        &dir.join("input_output_acceleration.png"),
        "Input (stage-1 sun) and output (last carrier) acceleration (cf. seed Fig. 9)",
        "t [s]",
        "u'' [m/s²]",
        vec![
            Series::line("input", tw.clone(), col("input_acc")),
            Series::line("output", tw.clone(), col("output_acc")),
        ],
    )?;
    let k2 = (k0 + (0.02 * fs) as usize).min(times.len());
    let tf = times[k0..k2].to_vec();
    let mf: Vec<Series> = rec
        .iter()
        .filter(|(n, _)| n.starts_with("s1_p") && n.ends_with("_mesh_force"))
        .map(|(n, v)| Series::line(n, tf.clone(), v[k0..k2].to_vec()))
        .collect();
    line_plot(
        &dir.join("mesh_forces_stage1.png"),
        "Dynamic mesh forces, stage 1",
        "t [s]",
        "F [N]",
        mf,
    )?;
    let sp = &r.spectrum_table;
    let hz = sp.column("hz").unwrap_or(&[]);
    let fmax = 3.5 * r.mesh_hz.iter().cloned().fold(0.0, f64::max);
    let m = hz.iter().take_while(|&&f| f <= fmax).count();
    let mut orders = Vec::new();
    for (j, &f) in r.mesh_hz.iter().enumerate() {
        for k in 1..=3 {
            orders.push(Marker::new(
                MarkerKind::Order,
                k as f64 * f,
                format!("{k}×f_m{}", j + 1),
            ));
        }
    }
    for (name, amp) in sp.iter().skip(1) {
        // The computed sidebands of this channel: f_m ± j·|f_s − f_c|.
        let mut markers = orders.clone();
        if let Some(ch) = r.spectra.iter().find(|c| c.channel == name) {
            for sb in &ch.mesh_sidebands {
                for (sign, side) in [(-1.0, &sb.sidebands.lower), (1.0, &sb.sidebands.upper)] {
                    for (j, p) in side.iter().enumerate() {
                        if p.is_some() {
                            let k = (j + 1) as f64;
                            markers.push(Marker::new(
                                MarkerKind::Sideband,
                                sb.mesh_hz + sign * k * sb.spacing_hz,
                                format!("{}{}", if sign < 0.0 { "−" } else { "+" }, j + 1),
                            ));
                        }
                    }
                }
            }
        }
        let (f, a) = (hz[..m].to_vec(), amp[..m].to_vec());
        plot_marked(
            &dir.join(format!("spectrum_{name}.png")),
            &PlotSpec {
                title: format!("Steady-state spectrum of {name}"),
                x_label: "f [Hz]".into(),
                y_label: "amplitude [m/s²]".into(),
                series: vec![Series::line(name, f.clone(), a.clone())],
                markers: vec![],
            },
            &markers,
        )?;
        plot_marked(
            &dir.join(format!("spectrum_{name}_db.png")),
            &PlotSpec {
                title: format!("Steady-state spectrum of {name}, dB re 1 m/s²"),
                x_label: "f [Hz]".into(),
                y_label: "amplitude [dB re 1 m/s²]".into(),
                series: vec![Series::line(name, f, to_db(&a, 1.0))],
                markers: vec![],
            },
            &markers,
        )?;
    }
    Ok(vec![
        Figure::new("housing_acceleration.png", "housing"),
        Figure::new("input_output_acceleration.png", "io"),
        Figure::new("mesh_forces_stage1.png", "forces"),
        Figure::new("spectrum_s1_ring_sensor_acc.png", "spectrum"),
        Figure::new("spectrum_s1_ring_sensor_acc_db.png", "spectrum (dB)"),
    ])
}

/// Natural-frequency lines of the Campbell diagram, coloured by mode kind, the
/// first of each kind named (one legend entry per kind), over `[0, max_rpm]`.
fn natural_series(r: &CampbellResult, max_rpm: f64) -> Vec<Series> {
    let mut seen: Vec<&str> = Vec::new();
    r.natural
        .iter()
        .map(|line| {
            let name = if seen.contains(&line.kind) {
                String::new()
            } else {
                seen.push(line.kind);
                format!("{} modes", line.kind)
            };
            Series::line(name, vec![0.0, max_rpm], vec![line.hz, line.hz])
                .coloured(kind_colour(line.kind))
        })
        .collect()
}

/// Grey shades of the mesh-order lines: darker for higher stages.
fn order_colour(stage: usize) -> (u8, u8, u8) {
    [(90, 90, 90), (170, 40, 40), (40, 40, 160)][stage % 3]
}

/// `runup.csv`, `crossings.csv`, `campbell.csv`, `waterfall_sJ.csv`,
/// `order_tracks_sJ.csv`, `summary.json`, `campbell.png`, `runup.png`,
/// `waterfall_sJ.png`, `order_tracks_sJ.png`.
pub fn write_campbell(dir: &Path, r: &CampbellResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    write_records(&dir.join("campbell.csv"), &r.rows())?;
    let speeds = vec![0.0, r.max_speed_rpm];
    let mut series = Vec::new();
    for (j, per_rpm) in r.mesh_orders_hz_per_rpm.iter().enumerate() {
        for h in 1..=r.harmonics {
            series.push(
                Series::line(
                    if h == 1 {
                        format!("stage {} mesh orders 1–{}", j + 1, r.harmonics)
                    } else {
                        String::new()
                    },
                    speeds.clone(),
                    speeds.iter().map(|n| h as f64 * per_rpm * n).collect(),
                )
                .coloured(order_colour(j)),
            );
        }
    }
    series.extend(natural_series(r, r.max_speed_rpm));
    series.push(
        Series::points(
            "crossings (predicted resonances)",
            r.crossings.iter().map(|c| c.speed_rpm).collect(),
            r.crossings.iter().map(|c| c.mode_hz).collect(),
        )
        .coloured((0, 0, 0)),
    );
    // The order lines run far above the highest natural line: clip the
    // frequency axis there (an invisible point spans the frame).
    let top = r.natural.iter().map(|l| l.hz).fold(0.0, f64::max) * 1.1;
    let series: Vec<Series> = if top > 0.0 {
        series.into_iter().map(|s| clip_to(s, top)).collect()
    } else {
        series
    };
    line_plot(
        &dir.join("campbell.png"),
        "Campbell diagram (natural lines by mode kind)",
        "input speed [rpm]",
        "f [Hz]",
        series,
    )?;
    let env = &r.envelope;
    let sx = env.column("speed_rpm").unwrap_or(&[]).to_vec();
    let markers = r
        .crossings
        .iter()
        .filter(|c| {
            c.harmonic == 1 && c.speed_rpm >= r.runup.from_rpm && c.speed_rpm <= r.runup.to_rpm
        })
        .map(|c| (c.speed_rpm, format!("{:.0} Hz", c.mode_hz)))
        .collect();
    plot(
        &dir.join("runup.png"),
        &PlotSpec {
            title:
                "Run-up: RMS housing acceleration (50 ms windows); markers at 1st-order crossings"
                    .into(),
            x_label: "input speed [rpm]".into(),
            y_label: "RMS a [m/s²]".into(),
            series: env
                .iter()
                .skip(1)
                .map(|(n, v)| Series::line(n, sx.clone(), v.to_vec()))
                .collect(),
            markers,
        },
    )?;
    let mut figs = vec![
        Figure::new("campbell.png", "campbell"),
        Figure::new("runup.png", "runup"),
    ];
    for w in &r.waterfalls {
        let tag = w.channel.trim_end_matches("_ring_sensor_acc").to_string();
        write_waterfall(dir, r, w, &tag)?;
        figs.push(Figure::new(&format!("waterfall_{tag}.png"), "waterfall"));
        figs.push(Figure::new(
            &format!("order_tracks_{tag}.png"),
            "order tracks",
        ));
    }
    Ok(figs)
}

/// Keeps the points of a two-point line below `top`, cutting it there.
fn clip_to(s: Series, top: f64) -> Series {
    if s.points || s.x.len() != 2 || s.y[1] <= top || s.y[1] == s.y[0] {
        return s;
    }
    let t = (top - s.y[0]) / (s.y[1] - s.y[0]);
    Series {
        x: vec![s.x[0], s.x[0] + t * (s.x[1] - s.x[0])],
        y: vec![s.y[0], top],
        ..s
    }
}

/// `waterfall_{tag}.png` (amplitude in dB against speed and frequency, mesh
/// orders and the Campbell natural lines drawn over it) and
/// `order_tracks_{tag}.png`.
fn write_waterfall(dir: &Path, r: &CampbellResult, w: &RunupWaterfall, tag: &str) -> Result<()> {
    let fmax = r.natural.iter().map(|l| l.hz).fold(0.0, f64::max).max(1.0) * 1.1;
    let bins = w
        .frequencies_hz
        .iter()
        .take_while(|&&f| f <= fmax)
        .count()
        .max(2);
    let z: Vec<Vec<f64>> = w
        .amplitude
        .iter()
        .map(|row| to_db(&row[..bins.min(row.len())], 1.0))
        .collect();
    let hi = z
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = if hi.is_finite() { hi.ceil() } else { 0.0 };
    let (n0, n1) = (
        w.speed_rpm.first().copied().unwrap_or(0.0),
        w.speed_rpm.last().copied().unwrap_or(1.0),
    );
    let mut overlays = Vec::new();
    for (j, per_rpm) in r.mesh_orders_hz_per_rpm.iter().enumerate() {
        for h in 1..=r.harmonics {
            overlays.push(
                Series::line(
                    if h == 1 {
                        format!("stage {} orders 1–{}", j + 1, r.harmonics)
                    } else {
                        String::new()
                    },
                    vec![n0, n1],
                    vec![h as f64 * per_rpm * n0, h as f64 * per_rpm * n1],
                )
                .coloured(order_colour(j)),
            );
        }
    }
    overlays.extend(natural_series(r, n1).into_iter().map(|s| Series {
        x: vec![n0, n1],
        ..s
    }));
    heatmap(
        &dir.join(format!("waterfall_{tag}.png")),
        &HeatmapSpec {
            title: format!(
                "Run-up waterfall of {} (Hann, {} samples, hop {})",
                w.channel, w.frame_len, w.hop
            ),
            x_label: "input speed [rpm]".into(),
            y_label: "f [Hz]".into(),
            z_label: "dB re 1 m/s²".into(),
            x: w.speed_rpm.clone(),
            y: w.frequencies_hz[..bins.min(w.frequencies_hz.len())].to_vec(),
            z,
            z_range: (hi - 60.0, hi),
            overlays,
        },
    )?;
    let markers: Vec<Marker> = r
        .crossings
        .iter()
        .filter(|c| c.harmonic == 1 && c.speed_rpm >= n0 && c.speed_rpm <= n1)
        .map(|c| {
            Marker::new(
                MarkerKind::Other,
                c.speed_rpm,
                format!("{:.0} Hz ×f_m{}", c.mode_hz, c.stage),
            )
        })
        .collect();
    plot_marked(
        &dir.join(format!("order_tracks_{tag}.png")),
        &PlotSpec {
            title: format!("Order tracks of {} (lines: crossings)", w.channel),
            x_label: "input speed [rpm]".into(),
            y_label: "amplitude [dB re 1 m/s²]".into(),
            series: w
                .tracks
                .iter()
                .map(|t| {
                    // Above Nyquist a track is NaN: draw the finite part.
                    let (x, a): (Vec<f64>, Vec<f64>) = w
                        .speed_rpm
                        .iter()
                        .zip(&t.amplitude)
                        .filter(|(_, a)| a.is_finite())
                        .map(|(n, a)| (*n, *a))
                        .unzip();
                    Series::line(
                        format!("stage {} order {}", t.stage, t.harmonic),
                        x,
                        to_db(&a, 1.0),
                    )
                })
                .collect(),
            markers: vec![],
        },
        &markers,
    )
}

/// `frequency_table.csv`, `mac.csv` (with shapes) and `modes_compare.json`.
pub fn write_compare(dir: &Path, r: &ModeComparison) -> Result<()> {
    write_tables(dir, r)?;
    write_json(&dir.join("modes_compare.json"), r)
}

/// Runs `geardyn modes-compare`.
pub fn run_modes_compare(args: ModesCompareArgs) -> Result<()> {
    let read = |p: &Path| -> Result<ModeTable> {
        let label = p.display().to_string();
        let text = std::fs::read_to_string(p)
            .map_err(|e| input_error(format!("{label}: cannot read: {e}")))?;
        parse_mode_csv(&text, &label).map_err(input_error)
    };
    let relative_to = match args.relative_to {
        RelativeToArg::Model => RelativeTo::Model,
        RelativeToArg::Reference => RelativeTo::Reference,
    };
    let (a, b) = (read(&args.reference)?, read(&args.model)?);
    if a.hz.len() != b.hz.len() {
        info(format!(
            "modes-compare: {} reference and {} model modes; comparing the first {}",
            a.hz.len(),
            b.hz.len(),
            a.hz.len().min(b.hz.len())
        ));
    }
    let v = an::modes_compare(&a, &b, relative_to).map_err(input_error)?;
    if let Some(dir) = &args.out {
        prepare_out_dir(dir)?;
        write_compare(dir, &v)?;
    }
    if args.json {
        emit_json(&v)?;
    } else {
        for r in &v.rows {
            println!(
                "{:>3}  {:>10.2} Hz  {:>10.2} Hz  {:>6.2} %",
                r.order,
                r.reference_hz,
                r.model_hz,
                100.0 * r.rel_error
            );
        }
    }
    Ok(())
}
