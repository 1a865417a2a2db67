//! `study`: simulate cohorts of virtual participants in published
//! human–robot-interaction studies, and analyse simulated or real study data
//! with the statistics those papers report.
//!
//! The tidy table is the seam: a simulator produces tables, a real study's CSV
//! is read into the same tables, and the analysis plan only ever sees tables.
//!
//! - [`shared`]: the thread pool and atomic file writes, below every layer;
//! - [`stats`]: numeric kernels (pure functions over slices);
//! - [`data`]: reading tidy tables and long-format data;
//! - [`analysis`]: the analysis plan executed over a table;
//! - [`config`]: the study file, typed and validated;
//! - [`sim`]: the simulation engine and the parts every model shares;
//! - [`report`]: results.json, CSV tables, summaries;
//! - [`models`]: the study models, one folder each, and their registry;
//! - [`commands`]: the subcommands the binary exposes.
//!
//! # The public surface
//!
//! What is meant to be used from outside the crate (the binary, the
//! integration tests, the benches and the doctests use nothing else):
//!
//! - the numeric kernels of [`stats`], each a pure function over slices with
//!   its formula and reference in its doc comment (`stats::ttest::welch_t`,
//!   `stats::rm_anova::rm_anova`, `stats::tukey`, `stats::nonparametric`,
//!   `stats::distributions::{normal_cdf, t_sf, f_sf, …}`, …);
//! - reading data: [`data::Table`], [`data::LongData`], [`data::Design`];
//! - the analysis of a table: [`analysis::AnalysisPlan`],
//!   [`analysis::run_plan`], its [`analysis::AnalysisOutput`] of
//!   [`analysis::AnalysisRecord`]s, and the test kinds' contract
//!   ([`analysis::kinds`]: [`analysis::kinds::Kind`],
//!   [`analysis::kinds::Summary`], [`analysis::kinds::Record`], how to add
//!   a kind);
//! - study files and models: [`config`], [`models::load_study`],
//!   [`models::parse_study`] and the models' registry ([`models::registry`]);
//! - running: [`commands`] (one module per subcommand), [`power`],
//!   [`check`], and the writers of [`report`] (`results.json`, the CSV
//!   tables, the plots of [`report::plots`]).
//!
//! - reading results back: a record of `results.json` is an
//!   [`analysis::kinds::Record`]; each kind's record type
//!   (`analysis::kinds::anova::RmAnovaRecord`, `…::posthoc::TukeyRecord`,
//!   [`analysis::nonpar_records`], [`analysis::survival_records`], …) is
//!   public so that `AnalysisRecord::get::<T>()` and `Record::get::<T>()`
//!   can name it.
//!
//! Internal (`pub(crate)`), because each is reached through one of the
//! above and its shape is free to change:
//!
//! - the report's renderer (`report::render`: its reading of
//!   `results.json`, figures, sections and writers) and the ownership
//!   checks of output folders (`report::ownership`): `study report DIR`
//!   ([`commands::report`]) and [`report::output_dir`] are their interface;
//! - the helpers of the analysis plan that [`analysis::run_plan`] calls
//!   (`analysis::{ancova, assumptions, binary_within, events,
//!   level_correlations}`), of the power sweep (`power::fast`, reached
//!   through [`power::evaluate`] and [`power::tests`]) and of the
//!   subcommands (`commands::{power_outcomes, power_ranks, run_shard,
//!   seeds_shard}`, `check::seeds_partial`);
//! - file reading below [`data::Table`] (`data::{csv_text, digest,
//!   frame_codec, input_file, suggest, workbook}`), the rank helper
//!   `stats::ranks`, atomic file writes (`shared::atomic_file`), the
//!   `[check]` table's parser (`config::tolerance`, used through
//!   [`check`]) and the simulation's building blocks
//!   (`sim::{likert, questionnaire, world2d}`, used by the models).

pub mod analysis;
pub mod check;
pub mod commands;
pub mod config;
pub mod data;
pub mod error;
mod layering;
pub mod models;
pub mod power;
pub mod report;
pub mod shared;
pub mod sim;
pub mod stats;

pub use error::{StudyError, StudyResult};
