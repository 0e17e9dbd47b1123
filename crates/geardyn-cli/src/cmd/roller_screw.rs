//! `geardyn roller-screw <kinematics|vibration|clearance-sweep|fault|modes|axial-readings>` and
//! `geardyn mesh-stiffness` (seed 002).
use crate::common::{info, lib_error, load_params, out_dir, CommonArgs};
use crate::output::{emit_json, write_result};
use crate::plot::{
    line_plot, plot_marked, plot_stacked, plot_zoomed, to_db, Marker, MarkerKind, PlotSpec, Series,
};
use crate::report::Figure;
use anyhow::Result;
use geardyn::analysis::roller_screw::{
    self as an, ClearanceSweepResult, FaultResult, MeshStiffnessResult,
};
use geardyn::model::roller_screw::analysis::{KinematicsResult, ScrewModes, VibrationResult};
use geardyn::scenario::roller_screw::RollerScrewScenario;
use std::path::{Path, PathBuf};

/// The default scenario (`geardyn example roller-screw`).
pub const EXAMPLE_TOML: &str = geardyn::scenario::roller_screw::EXAMPLE_TOML;

/// Analyses of the planetary roller screw.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Carrier/screw velocity ratio [-] from rest at 1 rad/s and 100 N (seed §5.1) beside the rigid-body ratio; settling time [s] per screw–roller friction value; roller spin and lead [m].
    Kinematics {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Nut circumferential and axial acceleration [m/s²] at 100 rad/s and their spectra, the gear mesh frequency f_m = f_p Z_N [Hz] marked (seed §5.2).
    Vibration {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Dominant axial frequency [Hz] and acceleration range [m/s²] per thread half clearance [µm] (seed §5.3 table), steady and reversing load, cases in parallel.
    ClearanceSweep {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Chipped roller-gear tooth and pitted screw flank against the healthy screw: nut acceleration spectra [m/s²] against f [Hz], sidebands, features (RMS [m/s²], crest factor and kurtosis [-]). The seed's §6 outlook (no seed figure).
    Fault {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Natural modes [Hz] of the loaded screw with every flank in contact (linearised; undamped and damped, non-symmetric K). Not a seed table: seed 002 reports no modes.
    Modes {
        #[command(flatten)]
        common: CommonArgs,
    },
    /// Axial modes [Hz] of the loaded screw under each payload reading (bare nut, 100 N as the payload's weight) and per-roller thread stiffness [N/m] (given, series, equal sharing, load distribution; secant and tangent).
    AxialReadings {
        #[command(flatten)]
        common: CommonArgs,
    },
}

/// `geardyn mesh-stiffness`: potential-energy mesh stiffness [N/m] of the roller–ring
/// gear pair and the thread-pair stiffness of the roller-screw scenario (seed 002 §4);
/// with `--teeth Z1,Z2`, of any external spur or helical pair beside ISO 6336-1
/// Method B (c′, c_γα [N/(mm·µm)] and the PE/ISO ratios; docs/models/stiffness.md).
#[derive(Debug, clap::Args)]
pub struct MeshStiffnessArgs {
    #[command(flatten)]
    common: CommonArgs,
    /// Teeth of pinion and gear, `Z1,Z2`: any external pair instead of the
    /// roller screw's (the other gear options below apply then).
    #[arg(long, value_delimiter = ',', value_name = "Z1,Z2")]
    teeth: Option<Vec<u32>>,
    /// Normal module [mm].
    #[arg(long, default_value_t = 3.0)]
    module_mm: f64,
    /// Normal pressure angle [deg].
    #[arg(long, default_value_t = 20.0)]
    pressure_angle_deg: f64,
    /// Helix angle [deg] (0: spur; helical by uncoupled slices).
    #[arg(long, default_value_t = 0.0)]
    helix_angle_deg: f64,
    /// Face width [mm].
    #[arg(long, default_value_t = 20.0)]
    face_width_mm: f64,
    /// Addendum coefficient h_a* [-].
    #[arg(long, default_value_t = 1.0)]
    addendum: f64,
    /// Dedendum coefficient h_f* [-] (also ISO's h_fP/m for C_B).
    #[arg(long, default_value_t = 1.25)]
    dedendum: f64,
    /// Young's modulus [GPa] (both gears).
    #[arg(long, default_value_t = 206.0)]
    youngs_modulus_gpa: f64,
    /// Poisson's ratio [-].
    #[arg(long, default_value_t = 0.3)]
    poisson_ratio: f64,
    /// Bore radius over root radius r_int/r_f [-] of the Sainsot fillet foundation.
    #[arg(long, default_value_t = 0.4)]
    bore_over_root: f64,
    /// Leave the fillet foundation out (tooth clamped on its root circle).
    #[arg(long)]
    no_foundation: bool,
    /// Slices of a helical face [-].
    #[arg(long, default_value_t = 20)]
    slices: usize,
    /// Samples over one mesh cycle [-].
    #[arg(long, default_value_t = 360)]
    samples: usize,
}

fn load(common: &CommonArgs) -> Result<(RollerScrewScenario, String, Option<PathBuf>)> {
    let (s, label): (RollerScrewScenario, String) = load_params(common, EXAMPLE_TOML)?;
    let dir = out_dir(common)?;
    Ok((s, label, dir))
}

macro_rules! analysis {
    ($common:expr, $call:path, $write:ident) => {{
        let (s, label, dir) = load(&$common)?;
        let r = $call(&s).map_err(lib_error(&label))?;
        if let Some(d) = &dir {
            $write(d, &r)?;
            info(format!("wrote {}", d.display()));
        }
        if $common.json {
            emit_json(&r)?;
        }
    }};
}

/// Runs a roller-screw analysis.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Kinematics { common } => {
            let (s, label, dir) = load(&common)?;
            let r = an::kinematics(&s).map_err(lib_error(&label))?;
            for line in kinematics_summary(&r) {
                info(line);
            }
            if let Some(d) = &dir {
                write_kinematics(d, &r)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::Vibration { common } => {
            let (s, label, dir) = load(&common)?;
            let r = an::vibration(&s).map_err(lib_error(&label))?;
            if let Some(rate) = crate::common::sample_rate_hz(&r.times) {
                crate::common::warn_aliasing(
                    "nut acceleration",
                    &[("the roller–ring".into(), r.mesh_frequency_hz)],
                    rate,
                    "run.sample_rate_hz",
                );
            }
            if let Some(d) = &dir {
                write_vibration(d, &r)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            }
        }
        Command::ClearanceSweep { common } => {
            analysis!(common, an::clearance_sweep, write_clearance_sweep)
        }
        Command::Fault { common } => analysis!(common, an::fault, write_fault),
        Command::Modes { common } => analysis!(common, an::modes, write_modes),
        Command::AxialReadings { common } => {
            analysis!(common, an::axial_readings, write_axial_readings)
        }
    }
    Ok(())
}

/// Runs `geardyn mesh-stiffness`.
pub fn run_mesh_stiffness(args: MeshStiffnessArgs) -> Result<()> {
    if let Some(teeth) = &args.teeth {
        if teeth.len() != 2 {
            return Err(crate::common::input_error(format!(
                "--teeth: {} values given, expected two (Z1,Z2)",
                teeth.len()
            )));
        }
        return run_gear_pair_stiffness(&args, [teeth[0], teeth[1]]);
    }
    analysis!(args.common, an::mesh_stiffness, write_mesh_stiffness);
    Ok(())
}

fn run_gear_pair_stiffness(a: &MeshStiffnessArgs, teeth: [u32; 2]) -> Result<()> {
    use geardyn::analysis::gear_stiffness::{gear_pair_stiffness, GearPairInput};
    let input = GearPairInput {
        teeth,
        module: a.module_mm * 1e-3,
        pressure_angle: a.pressure_angle_deg.to_radians(),
        helix_angle: a.helix_angle_deg.to_radians(),
        face_width: a.face_width_mm * 1e-3,
        addendum_coefficient: a.addendum,
        dedendum_coefficient: a.dedendum,
        youngs_modulus: a.youngs_modulus_gpa * 1e9,
        poisson_ratio: a.poisson_ratio,
        bore_over_root: (!a.no_foundation).then_some(a.bore_over_root),
        slices: a.slices,
        samples: a.samples,
    };
    let dir = out_dir(&a.common)?;
    let r = gear_pair_stiffness(&input).map_err(lib_error("command line"))?;
    let per = |x: f64| x * 1e-9;
    info(format!(
        "z = {}/{}, ε_α = {:.3}: PE c_γα = {:.2}, ISO 6336-1 c_γα = {:.2} N/(mm·µm) (ratio {:.3}){}",
        teeth[0],
        teeth[1],
        r.contact_ratio,
        per(r.pe_c_gamma_alpha),
        per(r.iso.c_gamma_alpha),
        r.c_gamma_alpha_ratio,
        match (r.pe_c_prime, r.c_prime_ratio) {
            (Some(c), Some(q)) => format!(
                "; PE c′ = {:.2}, ISO c′ = {:.2} (ratio {:.3})",
                per(c),
                per(r.iso.c_prime),
                q
            ),
            _ => String::new(),
        }
    ));
    if let Some(d) = &dir {
        write_result(d, &r)?;
        let angle: Vec<f64> = r
            .cycle
            .column("pinion_angle_rad")
            .unwrap_or(&[])
            .iter()
            .map(|a| a.to_degrees())
            .collect();
        let mut series = vec![Series::line(
            "meshing K(θ)",
            angle.clone(),
            r.cycle
                .column("mesh_stiffness")
                .unwrap_or(&[])
                .iter()
                .map(|x| x * 1e-6)
                .collect(),
        )];
        if let Some(k) = r.cycle.column("single_pair_stiffness") {
            series.push(Series::line(
                "single pair",
                angle.clone(),
                k.iter().map(|x| x * 1e-6).collect(),
            ));
        }
        series.push(Series::line(
            "ISO 6336-1 c_γα b",
            vec![
                angle.first().copied().unwrap_or(0.0),
                angle.last().copied().unwrap_or(0.0),
            ],
            vec![r.iso.mesh_stiffness * 1e-6; 2],
        ));
        line_plot(
            &d.join("mesh_stiffness.png"),
            "Mesh stiffness over one mesh cycle (potential energy) and ISO 6336-1",
            "pinion rotation [deg]",
            "K [N/µm]",
            series,
        )?;
        info(format!("wrote {}", d.display()));
    }
    if a.common.json {
        emit_json(&r)?;
    }
    Ok(())
}

/// `axial_readings.csv` and `summary.json`.
pub fn write_axial_readings(dir: &Path, r: &an::AxialReadingsResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    Ok(vec![])
}

/// `modes.csv` and `summary.json`.
pub fn write_modes(dir: &Path, r: &ScrewModes) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    Ok(vec![])
}

/// The kinematics in words (standard error): velocity ratio, roller spin and
/// lead, geometric and simulated per friction case.
pub fn kinematics_summary(r: &KinematicsResult) -> Vec<String> {
    let mut lines = vec![format!(
        "rigid body: velocity ratio {:.5}, roller spin {:.4} turns per screw turn (relative to the carrier, opposite sense), lead {:.4} mm",
        r.geometric_ratio,
        r.roller_spin_per_screw_turn,
        r.lead * 1e3
    )];
    for c in &r.cases {
        lines.push(format!(
            "c_sc = {} N·s/m: velocity ratio {:.5} ({:+.3} %), roller spin {:.4}, lead {:.4} mm, settling {:.3} ms",
            c.viscous_friction,
            c.steady_ratio,
            100.0 * c.ratio_error,
            c.roller_spin_per_screw_turn,
            c.lead * 1e3,
            c.settling_time * 1e3
        ));
    }
    lines
}

/// `kinematics.csv`, `summary.json`, `velocity_ratio.png`.
pub fn write_kinematics(dir: &Path, r: &KinematicsResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let mut series: Vec<Series> = r
        .cases
        .iter()
        .map(|c| {
            Series::line(
                format!("c_sc = {} N·s/m", c.viscous_friction),
                c.times.iter().map(|t| t * 1e3).collect(),
                c.ratio.clone(),
            )
        })
        .collect();
    if let Some(c0) = r.cases.first() {
        series.push(Series::line(
            "rigid-body r_s/(2 r_pb)",
            vec![0.0, c0.times.last().copied().unwrap_or(0.0) * 1e3],
            vec![r.geometric_ratio; 2],
        ));
    }
    line_plot(
        &dir.join("velocity_ratio.png"),
        "Carrier/screw velocity ratio from rest (seed §5.1)",
        "t [ms]",
        "θ̇_p / θ̇_s [-]",
        series,
    )?;
    Ok(vec![Figure::new("velocity_ratio.png", "velocity ratio")])
}

fn draw_vibration(dir: &Path, v: &VibrationResult, tag: &str) -> Result<Vec<Figure>> {
    let t_ms: Vec<f64> = v.times.iter().map(|t| t * 1e3).collect();
    // Beside the whole window, its last five mesh periods [ms].
    plot_zoomed(
        &dir.join(format!("{tag}acceleration.png")),
        &PlotSpec {
            title: "Nut acceleration (steady state)".into(),
            x_label: "t [ms]".into(),
            y_label: "acceleration [m/s²]".into(),
            series: vec![
                Series::line(
                    "circumferential r_N θ̈_N",
                    t_ms.clone(),
                    v.circumferential_acceleration.clone(),
                ),
                Series::line("axial z̈_N", t_ms, v.axial_acceleration.clone()),
            ],
            markers: vec![],
        },
        5.0 / v.mesh_frequency_hz * 1e3,
        "Nut acceleration, last 5 mesh cycles",
    )?;
    let fmax = (4.0 * v.mesh_frequency_hz).min(
        v.circumferential_spectrum
            .frequencies_hz
            .last()
            .copied()
            .unwrap_or(0.0),
    );
    let keep = v
        .circumferential_spectrum
        .frequencies_hz
        .partition_point(|f| *f <= fmax);
    let mut figs = Vec::new();
    for (name, spec) in [
        ("circumferential", &v.circumferential_spectrum),
        ("axial", &v.axial_spectrum),
    ] {
        let file = format!("{tag}{name}_spectrum.png");
        let markers: Vec<Marker> = (1..=4)
            .map(|k| {
                let label = if k == 1 {
                    format!("f_m = {:.0} Hz", v.mesh_frequency_hz)
                } else {
                    format!("{k}×f_m")
                };
                Marker::new(MarkerKind::Order, k as f64 * v.mesh_frequency_hz, label)
            })
            .collect();
        let f = spec.frequencies_hz[..keep].to_vec();
        let a = spec.amplitude[..keep].to_vec();
        plot_marked(
            &dir.join(&file),
            &PlotSpec {
                title: format!("Spectrum of the nut {name} acceleration (Hann)"),
                x_label: "f [Hz]".into(),
                y_label: "amplitude [m/s²]".into(),
                series: vec![Series::line(name, f.clone(), a.clone())],
                markers: vec![],
            },
            &markers,
        )?;
        figs.push(Figure::new(&file, &format!("{name} spectrum")));
        let file_db = format!("{tag}{name}_spectrum_db.png");
        plot_marked(
            &dir.join(&file_db),
            &PlotSpec {
                title: format!("Spectrum of the nut {name} acceleration (Hann), dB re 1 m/s²"),
                x_label: "f [Hz]".into(),
                y_label: "amplitude [dB re 1 m/s²]".into(),
                series: vec![Series::line(name, f, to_db(&a, 1.0))],
                markers: vec![],
            },
            &markers,
        )?;
        figs.push(Figure::new(&file_db, &format!("{name} spectrum (dB)")));
    }
    Ok(figs)
}

/// `acceleration.csv`, `spectrum.csv`, `summary.json` and the plots.
pub fn write_vibration(dir: &Path, v: &VibrationResult) -> Result<Vec<Figure>> {
    write_result(dir, v)?;
    draw_vibration(dir, v, "")
}

/// `clearance_sweep.csv`, `clearance_sweep_reversing.csv`, `summary.json`, two spectra plots.
pub fn write_clearance_sweep(dir: &Path, r: &ClearanceSweepResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let mut figs = Vec::new();
    for (file, title, regime) in [
        (
            "clearance_axial_spectra.png",
            format!(
                "Nut axial acceleration spectra, steady {} N load (seed §5.3)",
                r.steady.mean
            ),
            &r.steady,
        ),
        (
            "clearance_axial_spectra_reversing.png",
            format!(
                "Nut axial acceleration spectra, reversing load {} ± {} N at {} Hz",
                r.reversing.mean, r.reversing.amplitude, r.reversing.frequency_hz
            ),
            &r.reversing,
        ),
    ] {
        // Small multiples, one clearance per panel on a shared frequency
        // axis: overlaid, the spectra hid each other (only the last colour
        // showed).
        let specs: Vec<PlotSpec> = regime
            .cases
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let sp = &c.vibration.axial_spectrum;
                let keep = sp.frequencies_hz.partition_point(|f| *f <= 6000.0);
                PlotSpec {
                    title: if i == 0 {
                        format!("{title}; b = {} µm", c.half_clearance_um)
                    } else {
                        format!("b = {} µm", c.half_clearance_um)
                    },
                    x_label: "f [Hz]".into(),
                    y_label: "amplitude [m/s²]".into(),
                    series: vec![Series::line(
                        format!("b = {} µm", c.half_clearance_um),
                        sp.frequencies_hz[..keep].to_vec(),
                        sp.amplitude[..keep].to_vec(),
                    )],
                    markers: vec![],
                }
            })
            .collect();
        plot_stacked(&dir.join(file), &specs, 300)?;
        figs.push(Figure::new(file, "clearance sweep"));
    }
    Ok(figs)
}

/// Per condition `{healthy,chipped,pitted}_{acceleration,spectrum}.csv` and
/// plots, `fault_spectra.png`, `summary.json`.
pub fn write_fault(dir: &Path, r: &FaultResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    for (sig, tag) in r.conditions.iter().zip(an::FAULT_TAGS) {
        draw_vibration(dir, &sig.vibration, &format!("{tag}_"))?;
    }
    let series = r
        .conditions
        .iter()
        .map(|g| {
            let sp = &g.vibration.circumferential_spectrum;
            let fm = g.vibration.mesh_frequency_hz;
            let (lo, hi) = (
                sp.frequencies_hz.partition_point(|f| *f < 0.5 * fm),
                sp.frequencies_hz.partition_point(|f| *f <= 1.5 * fm),
            );
            Series::line(
                g.condition.clone(),
                sp.frequencies_hz[lo..hi].to_vec(),
                sp.amplitude[lo..hi].to_vec(),
            )
        })
        .collect();
    let markers: Vec<Marker> = r
        .conditions
        .first()
        .map(|g| {
            vec![Marker::new(
                MarkerKind::Order,
                g.vibration.mesh_frequency_hz,
                "f_m",
            )]
        })
        .unwrap_or_default();
    plot_marked(
        &dir.join("fault_spectra.png"),
        &PlotSpec {
            title: "Nut circumferential spectra around f_m: healthy vs faults".into(),
            x_label: "f [Hz]".into(),
            y_label: "amplitude [m/s²]".into(),
            series,
            markers: vec![],
        },
        &markers,
    )?;
    Ok(vec![Figure::new("fault_spectra.png", "faults")])
}

/// `mesh_stiffness.csv`, `summary.json`, `mesh_stiffness.png`.
pub fn write_mesh_stiffness(dir: &Path, r: &MeshStiffnessResult) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let angle = r.cycle.column("roller_angle_rad").unwrap_or(&[]);
    let k = r.cycle.column("mesh_stiffness").unwrap_or(&[]);
    line_plot(
        &dir.join("mesh_stiffness.png"),
        "Roller–ring mesh stiffness over one mesh cycle (potential energy)",
        "roller rotation [deg]",
        "K_m [N/µm]",
        vec![Series::line(
            "K_m",
            angle.iter().map(|a| a.to_degrees()).collect(),
            k.iter().map(|x| x * 1e-6).collect(),
        )],
    )?;
    Ok(vec![Figure::new("mesh_stiffness.png", "mesh stiffness")])
}
