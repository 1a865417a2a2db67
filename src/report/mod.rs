//! Writing results: `results.json`, CSV tables, and the summary printed to
//! the terminal. Each writer is its own module.

pub mod error;
mod factorial_summary;
mod factorial_tables;
pub mod frame;
pub mod json;
pub mod output_dir;
pub(crate) mod ownership;
pub mod plots;
pub(crate) mod render;
pub mod rows;
pub mod summary;
mod summary_paired;
mod summary_survival;
pub mod tables;
mod tables_paired;
mod tables_survival;

pub use output_dir::StagedDir;
