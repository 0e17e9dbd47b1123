//! The `geardyn` command-line tool.
//!
//! `geardyn <model> <analysis> [--params FILE.toml] [-o DIR] [--json]`;
//! `geardyn example <model>` prints a model's default scenario;
//! `geardyn reproduce all -o DIR` runs every seed reproduction with its report.
//! Exit codes: 0 success, 1 run-time failure (divergence, I/O), 2 bad input.
#![deny(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: it rejects NaN, which `x <= 0.0` lets through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Numerical kernels index several equal-length arrays in one loop; iterators obscure them.
#![allow(clippy::needless_range_loop)]
// Units are written `[m]`, `[N·m]` as the style guide asks; rustdoc would read them as links.
#![allow(rustdoc::broken_intra_doc_links)]
mod bench;
mod cmd;
mod common;
mod html;
mod output;
mod plot;
mod report;
mod stage;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// geardyn: nonlinear dynamics of gear-driven mechanisms.
#[derive(Debug, Parser)]
#[command(name = "geardyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print a model's default scenario file (TOML) on standard output.
    Example {
        /// Which model.
        model: ExampleModel,
    },
    /// Single-DOF nonlinear spur gear pair (backlash, time-varying stiffness, transmission error).
    #[command(subcommand)]
    SpurPair(cmd::spur_pair::Command),
    /// Active–passive variable stiffness actuator (seed 000).
    #[command(subcommand)]
    Apvsa(cmd::apvsa::Command),
    /// Planetary gear sets and the two-stage reducer (seed 001).
    #[command(subcommand)]
    Planetary(cmd::planetary::Command),
    /// Seed 001 verification tables for two mode sets: frequency pairs with relative error (Table 1) and MAC (Table 2).
    ModesCompare(cmd::planetary::ModesCompareArgs),
    /// Planetary roller screw (seed 002).
    #[command(subcommand)]
    RollerScrew(cmd::roller_screw::Command),
    /// Any gear-driven mechanism from a file of bodies, elements, loads and outputs (docs/mechanisms.md).
    #[command(subcommand)]
    Mechanism(cmd::mechanism::Command),
    /// Finite-element housings: modes, Craig–Bampton reduction, and the reducer coupled to its housing (seed 001, docs/models/housing.md).
    #[command(subcommand)]
    Housing(cmd::housing::Command),
    /// Time-varying mesh stiffness [N/m] by the potential energy method: the roller screw's roller–ring pair and Hertzian thread stiffness [N/m] (seed 002 §4), or with --teeth any external spur or helical pair beside ISO 6336-1 Method B c′ and c_γα [N/(mm·µm)] (docs/models/stiffness.md).
    MeshStiffness(cmd::roller_screw::MeshStiffnessArgs),
    /// Amplitude spectrum (in the column's unit, and dB), peaks [Hz], mesh orders and condition-monitoring features of a CSV column (any measured or simulated signal; no seed figure).
    Spectrum(cmd::spectrum::Args),
    /// Run the seed reproductions and write report.md and report.json (seed numbers beside ours).
    Reproduce {
        /// Which reproduction (`all` for every one).
        target: report::Target,
        /// Output folder.
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: PathBuf,
    },
    /// Parameter studies over any analysis: runs in parallel, shards, resume, a Parquet/CSV table (docs/studies.md).
    #[command(subcommand)]
    Study(cmd::study::Command),
    /// Throughput benchmarks of the integrators and models.
    Bench {
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ExampleModel {
    SpurPair,
    Apvsa,
    Reducer,
    RollerScrew,
    MechanismGearbox,
    MechanismRackPinion,
    MechanismPlanetary,
    Housing,
    HousingCoupled,
    Study,
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Example { model } => {
            let text = match model {
                ExampleModel::SpurPair => cmd::spur_pair::EXAMPLE_TOML,
                ExampleModel::Apvsa => cmd::apvsa::EXAMPLE_TOML,
                ExampleModel::Reducer => cmd::planetary::EXAMPLE_TOML,
                ExampleModel::RollerScrew => cmd::roller_screw::EXAMPLE_TOML,
                ExampleModel::MechanismGearbox => cmd::mechanism::EXAMPLES[0].1,
                ExampleModel::MechanismRackPinion => cmd::mechanism::EXAMPLES[1].1,
                ExampleModel::MechanismPlanetary => cmd::mechanism::EXAMPLES[2].1,
                ExampleModel::Housing => cmd::housing::EXAMPLE_TOML,
                ExampleModel::HousingCoupled => cmd::housing::COUPLED_EXAMPLE_TOML,
                ExampleModel::Study => cmd::study::EXAMPLE_TOML,
            };
            print!("{text}");
            Ok(())
        }
        Command::SpurPair(c) => cmd::spur_pair::run(c),
        Command::Apvsa(c) => cmd::apvsa::run(c),
        Command::Planetary(c) => cmd::planetary::run(c),
        Command::ModesCompare(a) => cmd::planetary::run_modes_compare(a),
        Command::RollerScrew(c) => cmd::roller_screw::run(c),
        Command::Mechanism(c) => cmd::mechanism::run(c),
        Command::Housing(c) => cmd::housing::run(c),
        Command::MeshStiffness(a) => cmd::roller_screw::run_mesh_stiffness(a),
        Command::Spectrum(a) => cmd::spectrum::run(a),
        Command::Reproduce { target, out } => report::run(target, &out),
        Command::Study(c) => cmd::study::run(c),
        Command::Bench { json } => bench::run(json),
    }
}

fn main() {
    let cli = Cli::parse();
    stage::install_signal_handlers();
    let result = run(cli).and_then(|()| stage::commit_all());
    if result.is_err() {
        stage::abort_all();
    }
    if let Err(e) = result {
        // 2: bad input (nothing was computed); 1: a run that failed, or I/O.
        let code = if e.downcast_ref::<common::InputError>().is_some() {
            2
        } else {
            1
        };
        eprintln!("error: {e:#}");
        std::process::exit(code);
    }
}
