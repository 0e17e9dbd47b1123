//! Parameter studies, ensembles and tolerance studies over any analysis of
//! the registry: a study file ([`file`]) expands into a [`Plan`] of runs
//! ([`plan`]); each run is a pure function of `(plan, run index)` that gives
//! one row ([`row`]); rows become a deterministic Parquet/CSV table
//! ([`table`]); [`run_shard`] runs a shard of the study into a folder,
//! resumable after a kill, and [`merge`] joins the shards ([`shard`]).
//! [`bifurcation`] holds the nonlinear-dynamics study of a mechanism file
//! over its reference speed.
//!
//! ```no_run
//! use geardyn::study::{run_shard, Plan, Shard};
//! let plan = Plan::from_file("scenarios/study.toml".as_ref())?;
//! let summary = run_shard(&plan, Shard::ALL, 2, "out/study".as_ref(), &geardyn::integrate::Silent)?;
//! println!("{} runs, {} ok", summary.runs, summary.status.ok);
//! # Ok::<(), geardyn::Error>(())
//! ```
//!
//! **Determinism.** A run's values come from the plan alone (random draws
//! from ChaCha8 streams keyed by the study seed and the group/sample or run
//! index); each run is sequential inside; rows are sorted by run index
//! before writing and the Parquet writer is configured without variable
//! metadata. The table is therefore bit-identical at any thread count, any
//! sharding and after an interruption. See `docs/studies.md`.
pub mod bifurcation;
pub mod file;
pub mod plan;
pub mod row;
pub mod shard;
pub mod table;

pub use file::StudyFile;
pub use plan::Plan;
pub use row::{RunOutput, RunStatus};
pub use shard::{compute_rows, merge, run_shard, MergeSummary, Shard, ShardSummary, StatusCounts};
pub use table::{Cell, ColumnInfo, ColumnKind, StudyTable};
