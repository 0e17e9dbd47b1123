//! `geardyn study run STUDY.toml -o DIR [--shard i/K] [--threads N] [--json]`
//! and `geardyn study merge DIR... -o OUT [--json]`: parse, call
//! `geardyn::study`, print the summary.
use crate::common::{info, input_error, prepare_out_dir, RunError};
use crate::output::emit_json;
use anyhow::Result;
use geardyn::study::{merge, run_shard, Plan, Shard};
use std::path::PathBuf;

/// The worked example study (`geardyn example study`).
pub const EXAMPLE_TOML: &str = include_str!("../../../../scenarios/study.toml");

/// Parameter studies: many runs of one analysis, as a Parquet/CSV table.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Run a study (or one shard of it) into DIR: results.parquet, results.csv (one row per run: index, varied values, metrics, status, message, work counters), schema.json, summary.json. Run it again on the same DIR to resume after an interruption.
    Run {
        /// The study file (TOML; `geardyn example study` prints a worked example).
        study: PathBuf,
        /// Output folder (created if missing; a folder of the same study and shard is resumed).
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        out: PathBuf,
        /// Run only the runs r ≡ i (mod K) (e.g. `--shard $SLURM_ARRAY_TASK_ID/8`); join the parts with `geardyn study merge`.
        #[arg(long, value_name = "i/K", default_value = "0/1")]
        shard: String,
        /// Worker threads (default: one per core).
        #[arg(long, value_name = "N", default_value_t = 0)]
        threads: usize,
        /// Print one JSON document with the study's summary.
        #[arg(long)]
        json: bool,
    },
    /// Join the folders of every shard of a study into OUT: the same table, byte for byte, as an unsharded run.
    Merge {
        /// The shard folders.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(short = 'o', long = "out", value_name = "OUT")]
        out: PathBuf,
        /// Print one JSON document with the merge summary.
        #[arg(long)]
        json: bool,
    },
}

/// A progress bar with the runs done and the ETA on standard error (hidden
/// when standard error is not a terminal).
struct StudyBar {
    bar: indicatif::ProgressBar,
}

impl StudyBar {
    fn new(runs: usize, label: &str) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(runs as u64),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, ETA {eta}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(label.to_string());
        StudyBar { bar }
    }
}

impl Drop for StudyBar {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl geardyn::integrate::Monitor for StudyBar {
    fn progress(&self, _label: &str, fraction: f64) {
        let len = self.bar.length().unwrap_or(0) as f64;
        self.bar
            .set_position((fraction.clamp(0.0, 1.0) * len).round() as u64);
    }
}

/// Bad input (exit 2) or a failure (exit 1): a cancelled study, or I/O in
/// the study folder (the library reports those as `Model` errors of the
/// "study folder"/"study table").
fn classify(e: geardyn::Error) -> anyhow::Error {
    let io = matches!(&e, geardyn::Error::Model { context, .. } if context.starts_with("study"));
    if e.is_input() && !io {
        input_error(e)
    } else {
        anyhow::Error::new(RunError(e.to_string()))
    }
}

/// Runs a study command.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Run {
            study,
            out,
            shard,
            threads,
            json,
        } => {
            let plan = Plan::from_file(&study).map_err(input_error)?;
            let shard = Shard::parse(&shard).map_err(input_error)?;
            prepare_out_dir(&out)?;
            info(format!(
                "study {}: {} runs, shard {shard}: {} runs → {}",
                plan.name(),
                plan.runs(),
                shard.len(plan.runs()),
                out.display()
            ));
            let bar = StudyBar::new(shard.len(plan.runs()), "study");
            let summary = run_shard(&plan, shard, threads, &out, &bar).map_err(classify)?;
            drop(bar);
            let s = &summary.status;
            info(format!(
                "{} runs ({} reused, {} computed in {:.1} s): {} ok, {} failed, {} invalid, {} bad-metric, {} panicked; wrote {}",
                summary.runs,
                summary.reused_runs,
                summary.computed_runs,
                summary.elapsed_s,
                s.ok,
                s.failed,
                s.invalid,
                s.bad_metric,
                s.panicked,
                summary.table.display()
            ));
            if json {
                emit_json(&summary)?;
            }
        }
        Command::Merge { dirs, out, json } => {
            prepare_out_dir(&out)?;
            let summary = merge(&dirs, &out).map_err(classify)?;
            info(format!(
                "merged {} shards, {} runs: wrote {}",
                summary.shards,
                summary.runs,
                summary.table.display()
            ));
            if json {
                emit_json(&summary)?;
            }
        }
    }
    Ok(())
}
