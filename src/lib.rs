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
