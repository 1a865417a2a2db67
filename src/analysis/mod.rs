//! The analysis plan: which tests run on which columns, executed over
//! long-format data and producing [`AnalysisRecord`]s.
//!
//! `study analyze` builds a plan from its command line; `study run` builds the
//! same plan from the study file's `[analysis]` table, so simulated and real
//! data go through one code path.

pub(crate) mod ancova;
pub(crate) mod assumptions;
pub(crate) mod binary_within;
pub mod checks;
pub mod choices;
pub mod design;
pub mod error;
pub(crate) mod events;
pub mod factorial;
pub mod families;
pub mod kinds;
pub(crate) mod level_correlations;
pub mod nonpar_records;
pub mod nonparametric;
pub(crate) mod pairs;
pub mod plan;
mod realdata;
pub mod records;
pub mod survival;
pub mod survival_records;
mod units;
pub mod unitwise;

pub use checks::PlanFault;
pub use events::count_events;
pub use factorial::{run_factorial, FactorialPlan};
pub use plan::{analyse_long, run_plan, AnalysisOutput, AnalysisPlan};
pub use records::AnalysisRecord;
