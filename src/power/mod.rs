//! Statistical power by simulation: how often would the study's analysis
//! plan find each effect with n participants?
//!
//! For every cohort size n the sweep simulates `reps` independent cohorts
//! and runs the plan's significance tests on each; the share of cohorts
//! with p < α estimates the power of each test at that n.
//!
//! - [`rows`]: the long-format builder of a simulator's row structs (it
//!   lives in [`crate::data::long`], with the table path's checks);
//! - [`cohort`]: one cohort of a study model, with only the analysed table;
//! - [`fast`]: the plan's tests computed from long-format data with the
//!   statistics kernels, keeping p, effect size and statistic;
//! - [`factorial`]: the same for a plan of several factors: every effect of
//!   every metric, from the factorial layout of a cohort's analysed table;
//! - [`sweep`]: the replications (seeding, threads, shards) and their tallies;
//! - [`outcomes`]: the log-rank, Fisher and χ² tests of the times to an
//!   event and binary outcomes, by the run's own code on a cohort's table;
//! - [`summary`]: power, Wilson interval and medians; `power.csv`;
//! - [`partial`]: a shard's raw results as a file, and merging shards.
//!
//! The fast path does per replication what [`crate::analysis::run_plan`]
//! does over a polars table, with no frame and no file: the kernels and
//! their inputs are the same, so are the p-values (`tests/it/power.rs` checks
//! this on simulated cohorts of both shipped studies). A sweep keeps of each
//! p-value only whether it is below α, and a Tukey pair whose q is clearly
//! away from the critical value gets its decision without the p-value
//! ([`fast::evaluate_decisions`]; the same tallies, also checked there).

pub mod cohort;
pub mod error;
pub mod factorial;
pub(crate) mod fast;
pub mod outcomes;
pub mod partial;
pub mod rows;
pub mod summary;
pub mod sweep;

pub use cohort::{CohortRows, CohortTable, PowerCohort};
pub use error::{PowerError, PowerResult};
pub use fast::{evaluate, evaluate_decisions, tests, Outcome, PowerTest};
pub use summary::{power_csv, summarise, PowerRow};
pub use sweep::{replication_seed, run_factorial_sweep, run_sweep, Shard, Sweep, SweepConfig, Tally};
