//! `geardyn housing <modes|reduce|couple> [--params FILE.toml] [--set PATH=VALUE] [-o DIR] [--json]`:
//! finite-element housings (issue 17, docs/models/housing.md). The command parses,
//! calls the library (`geardyn::fem`), writes the typed result and draws.
use crate::common::{info, input_error, lib_error, out_dir, read_text, Bar, CommonArgs};
use crate::output::{emit_json, write_atomic, write_result};
use crate::plot::{line_plot, Series};
use crate::report::Figure;
use anyhow::Result;
use geardyn::fem::couple::{couple_analysis, Coupled, CoupledAnalysis};
use geardyn::fem::{HousingModes, HousingReduction};
use geardyn::scenario::housing::{repository_root, HousingFile, HOUSING_TOML};
use geardyn::scenario::housing_coupling::{CouplingFile, COUPLED_TOML};
use std::path::{Path, PathBuf};

/// `geardyn example housing`: the free–free housing (`scenarios/housing.toml`).
pub const EXAMPLE_TOML: &str = HOUSING_TOML;
/// `geardyn example housing-coupled`: the reducer in its housing (`scenarios/housing-coupled.toml`).
pub const COUPLED_EXAMPLE_TOML: &str = COUPLED_TOML;

/// Extra flags of `modes` and `reduce`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// Also write K and M of the FE model as Matrix Market (`housing_K.mtx`, `housing_M.mtx` in
    /// the output folder; `reduce` adds the reduced `housing_Kr.mtx`, `housing_Mr.mtx`) for
    /// `scipy.io.mmread` (tools/fem/eigsh_compare.py solves them with ARPACK).
    #[arg(long)]
    pub export_matrices: bool,
}

/// Analyses of a housing file.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Lowest modes of the FE housing (free–free, clamped or on springs) by shift-invert Lanczos: frequencies [Hz], residuals, each mode's kind (bending, torsion, axial compression, shell, local) and the shapes at the sensors (modes.csv, summary.json, modes.vtu for ParaView, frequencies.png).
    Modes {
        #[command(flatten)]
        common: CommonArgs,
        #[command(flatten)]
        export: ExportArgs,
    },
    /// Craig–Bampton reduction to the [[interface]] master nodes (6 DOF each) plus fixed-interface modes: the reduced body's frequencies [Hz], the interface modes, the sensor recovery rows (reduced.csv, interface_modes.csv, summary.json, interface_modes.vtu).
    Reduce {
        #[command(flatten)]
        common: CommonArgs,
        #[command(flatten)]
        export: ExportArgs,
    },
    /// The reducer coupled to its housing (a coupling file: housing file, planetary scenario, seats and stiffnesses): coupled modes [Hz] with the housing's share, and the transient with the housing's own surface accelerations at the sensors [m/s²], point-sampled at the bench rate and anti-alias filtered (modes.csv, time.csv, sensors.csv, summary.json, coupled_modes.vtu, sensors.png).
    Couple {
        #[command(flatten)]
        common: CommonArgs,
        /// Only the coupled modes (skip the transient).
        #[arg(long)]
        modes_only: bool,
    },
}

/// Runs a housing analysis.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Modes { common, export } => {
            let (file, label) = load_housing(&common)?;
            let dir = out_dir(&common)?;
            let h = geardyn::fem::load(&file).map_err(lib_error(&label))?;
            let r = geardyn::fem::modes_of(&h, &file).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_modes(d, &r)?;
                if export.export_matrices {
                    export_fe_matrices(d, &h)?;
                }
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            } else {
                print_modes(&r);
            }
        }
        Command::Reduce { common, export } => {
            let (file, label) = load_housing(&common)?;
            let dir = out_dir(&common)?;
            let h = geardyn::fem::load(&file).map_err(lib_error(&label))?;
            let r = geardyn::fem::reduce_of(&h, &file).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_reduction(d, &h, &r)?;
                if export.export_matrices {
                    export_fe_matrices(d, &h)?;
                    // Through the staging folder, like every output (crate::stage).
                    geardyn::fem::export_reduced(
                        &r.body,
                        &crate::stage::resolve(&d.join("housing")),
                    )
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                }
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            } else {
                println!(
                    "reduced body: {} coordinates ({} masters × 6 + {} fixed-interface modes) of {} FE DOF",
                    r.body.size,
                    r.body.masters.len(),
                    r.body.interface_mode_hz.len(),
                    r.body.n_dof
                );
                for (j, f) in r.reduced_hz.iter().enumerate().take(20) {
                    println!("{:>3}  {:>10.2} Hz", j + 1, f);
                }
            }
        }
        Command::Couple { common, modes_only } => {
            let (file, label) = load_coupling(&common)?;
            let dir = out_dir(&common)?;
            let (r, c) =
                couple_analysis(&file, !modes_only, &Bar::new()).map_err(lib_error(&label))?;
            if let Some(d) = &dir {
                write_couple(d, &r, &c)?;
                info(format!("wrote {}", d.display()));
            }
            if common.json {
                emit_json(&r)?;
            } else {
                print_couple(&r);
            }
        }
    }
    Ok(())
}

/// The document of `--params` (or the built-in `default`) with every `--set` applied,
/// and the folder relative paths start from.
fn document(
    common: &CommonArgs,
    default: &str,
    what: &str,
) -> Result<(toml::Table, String, PathBuf)> {
    let (text, label, base) = match &common.params {
        Some(path) => (
            read_text(path, what)?,
            path.display().to_string(),
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
        ),
        // The built-in examples' paths start at the repository root.
        None => (
            default.to_string(),
            "built-in defaults".to_string(),
            repository_root(),
        ),
    };
    let mut doc = geardyn::scenario::load::parse_document(&text, &label).map_err(input_error)?;
    for s in &common.set {
        let o = geardyn::scenario::load::Override::parse(s).map_err(input_error)?;
        geardyn::scenario::load::set_path(&mut doc, &o.path, o.value).map_err(input_error)?;
    }
    let label = if common.set.is_empty() {
        label
    } else {
        format!("{label} (with --set)")
    };
    Ok((doc, label, base))
}

/// A housing file is a whole housing (not merged onto a default); `--set` applies to it.
fn load_housing(common: &CommonArgs) -> Result<(HousingFile, String)> {
    let (doc, label, base) = document(common, EXAMPLE_TOML, "housing file")?;
    let mut file: HousingFile =
        geardyn::scenario::load::from_document(doc, &label).map_err(input_error)?;
    file.base_dir = base;
    file.label = label.clone();
    file.validate().map_err(input_error)?;
    Ok((file, label))
}

/// A coupling file (whole); `--set` applies to it.
fn load_coupling(common: &CommonArgs) -> Result<(CouplingFile, String)> {
    let (doc, label, base) = document(common, COUPLED_EXAMPLE_TOML, "coupling file")?;
    let mut file: CouplingFile =
        geardyn::scenario::load::from_document(doc, &label).map_err(input_error)?;
    file.base_dir = base;
    file.label = label.clone();
    file.validate().map_err(input_error)?;
    Ok((file, label))
}

fn print_modes(r: &HousingModes) {
    println!(
        "{} nodes, {} DOF, {:.1} kg; {} rigid-body modes",
        r.nodes, r.dofs, r.mass_kg, r.rigid_body_modes
    );
    for (j, (f, k)) in r.frequencies_hz.iter().zip(&r.kinds).enumerate() {
        let s = &r.sections[j];
        println!(
            "{:>3}  {:>10.2} Hz  {:<18} {:<26} section {:.2} (compression {:.2}, torsion {:.2}, bending {:.2})",
            j + 1,
            f,
            k.kind,
            s.kind,
            s.section,
            s.compression,
            s.torsion,
            s.bending
        );
    }
}

fn print_couple(r: &CoupledAnalysis) {
    println!(
        "{} coordinates: {} gear + {} housing ({} FE DOF)",
        r.modes.dofs, r.modes.gear_dofs, r.modes.housing_dofs, r.fe_dofs
    );
    for m in r.modes.modes.iter().take(20) {
        println!(
            "{:>3}  {:>10.2} Hz  {:<8} housing share {:.3}",
            m.order, m.hz, m.kind, m.housing_kinetic
        );
    }
    if let Some(t) = &r.time {
        for s in &t.sensors {
            println!(
                "{:<28} {:>8.2} … {:>8.2} m/s² (mean {:.2}) at {} Hz",
                s.channel, s.stats.min, s.stats.max, s.stats.mean, t.sensor_rate_hz
            );
        }
    }
}

/// `housing_K.mtx`, `housing_M.mtx` (Matrix Market, the FE model's DOF order) into `dir`,
/// through its staging folder like every output (`crate::stage`).
fn export_fe_matrices(dir: &Path, h: &geardyn::fem::Housing) -> Result<()> {
    geardyn::fem::export_matrices(&h.model, &crate::stage::resolve(&dir.join("housing")))
        .map_err(|e| anyhow::anyhow!("{e}"))
}

/// A `.vtu` of `model` with `modes`, written atomically under the output folder.
fn write_vtu(
    path: &Path,
    model: &geardyn::fem::model::FeModel,
    modes: &[(String, &[f64])],
) -> Result<()> {
    let doc = geardyn::fem::vtu::vtu_document(model, modes).map_err(|e| anyhow::anyhow!("{e}"))?;
    write_atomic(path, doc.as_bytes())
}

/// `modes.csv`, `summary.json`, `modes.vtu`, `frequencies.png`; returns the figure.
pub fn write_modes(dir: &Path, r: &HousingModes) -> Result<Vec<Figure>> {
    write_result(dir, r)?;
    let n = r.dofs;
    let named: Vec<(String, &[f64])> = (0..r.frequencies_hz.len())
        .map(|j| {
            (
                geardyn::fem::vtu::mode_name(j, r.frequencies_hz[j]),
                &r.shapes[j * n..(j + 1) * n],
            )
        })
        .collect();
    write_vtu(&dir.join("modes.vtu"), &r.model, &named)?;
    let index: Vec<f64> = (1..=r.frequencies_hz.len()).map(|i| i as f64).collect();
    line_plot(
        &dir.join("frequencies.png"),
        "housing: natural frequencies",
        "mode",
        "frequency [Hz]",
        vec![Series::points("", index, r.frequencies_hz.clone())],
    )?;
    Ok(vec![Figure::new(
        "frequencies.png",
        "Representative housing, free–free: natural frequencies (modes.vtu holds the shapes)",
    )])
}

/// `reduced.csv`, `interface_modes.csv`, `summary.json`, `interface_modes.vtu`.
pub fn write_reduction(dir: &Path, h: &geardyn::fem::Housing, r: &HousingReduction) -> Result<()> {
    write_result(dir, r)?;
    let n = r.body.n_dof;
    let first = 6 * r.body.masters.len();
    let named: Vec<(String, &[f64])> = r
        .body
        .interface_mode_hz
        .iter()
        .enumerate()
        .map(|(j, f)| {
            let c = first + j;
            (
                geardyn::fem::vtu::mode_name(j, *f),
                &r.body.basis[c * n..(c + 1) * n],
            )
        })
        .collect();
    write_vtu(&dir.join("interface_modes.vtu"), &h.model, &named)
}

/// `sensors.png`: the housing's tangential surface accelerations at the sensors beside the
/// ring body's formula, point-sampled at the bench rate (seed 001 Fig. 8).
pub fn write_sensor_plot(
    dir: &Path,
    t: &geardyn::fem::couple::CoupledTransient,
) -> Result<Vec<Figure>> {
    let time = t.sensor_series.column("t").unwrap_or(&[]).to_vec();
    let series: Vec<Series> = t
        .sensor_series
        .iter()
        .skip(1)
        .filter(|(name, _)| name.ends_with("_tangential") || name.ends_with("_ring_sensor_acc"))
        .map(|(name, v)| Series::line(name, time.clone(), v.to_vec()))
        .collect();
    line_plot(
        &dir.join("sensors.png"),
        &format!(
            "housing sensors (tangential) at {} Hz, point-sampled (seed 001 Fig. 8)",
            t.sensor_rate_hz
        ),
        "t [s]",
        "acceleration [m/s²]",
        series,
    )?;
    Ok(vec![Figure::new(
        "sensors.png",
        "Housing surface acceleration at points 4 and 5 (tangential, the seed's Y) beside the ring body's formula, point-sampled at the bench rate (seed 001 Fig. 8)",
    )])
}

/// `modes.csv` (and `time.csv`, `sensors.csv`), `summary.json`, `coupled_modes.vtu`
/// (the housing part of each coupled mode), `sensors.png`.
pub fn write_couple(dir: &Path, r: &CoupledAnalysis, c: &Coupled) -> Result<()> {
    write_result(dir, r)?;
    let fields: Vec<(String, Vec<f64>)> = r
        .modes
        .modes
        .iter()
        .zip(&r.modes.shapes)
        .map(|(m, s)| {
            (
                geardyn::fem::vtu::mode_name(m.order - 1, m.hz),
                c.housing_field(s),
            )
        })
        .collect();
    let named: Vec<(String, &[f64])> = fields.iter().map(|(n, f)| (n.clone(), &f[..])).collect();
    write_vtu(&dir.join("coupled_modes.vtu"), &c.housing.model, &named)?;
    if let Some(t) = &r.time {
        write_sensor_plot(dir, t)?;
    }
    Ok(())
}
