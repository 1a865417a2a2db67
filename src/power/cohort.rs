//! One simulated cohort as long-format data, for the power sweep: the model
//! runs with its heavy tables switched off (only the analysed rows are
//! produced), participants one after the other on the calling thread, and
//! the analysed rows go straight into [`LongData`] (see [`super::rows`]).
//!
//! The analysed table is the one `study run` analyses (e.g. the runs of a
//! within design, one row per participant × level). Switching the other
//! tables off does not change the random draws, so a cohort gives the same
//! analysed rows here as in `study run` with the same seed and n.
//!
//! The sweep knows no model: a model supplies its analysed rows through
//! [`CohortRows`] (see `crate::models`), and [`PowerCohort`] is what the
//! sweep runs.

use crate::analysis::AnalysisPlan;
use crate::data::{LongData, Table};
use crate::power::error::{PowerError, PowerResult};
use crate::sim::footprint::Footprint;

use super::rows::{RowReader, RowSpec};

/// What a study model gives the power sweep: its simulator, built from the
/// study file with only the analysed table switched on.
pub trait CohortRows: Send + Sync {
    /// What one simulated cohort member holds in memory with the heavy
    /// tables switched off ([`crate::sim::footprint`]).
    fn footprint(&self) -> Footprint;

    /// Simulates participants `0..n` with `seed` on the calling thread and
    /// reads their analysed rows with `reader` ([`RowReader::long_data`]);
    /// `n` ≥ 1.
    fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData>;
}

/// The analysed table of a simulated cohort, for a plan of several factors
/// ([`super::factorial`]): the table `study run` analyses, simulated with
/// the same seeding, so a cohort gives the same rows here as in `study run`
/// with the same seed and n.
pub trait CohortTable: Send + Sync {
    /// Simulates participants `0..n` with `seed` and returns the analysed
    /// table; `n` ≥ 1.
    fn table(&self, seed: u64, n: usize) -> PowerResult<Table>;
}

/// A study model ready to simulate cohorts for the power sweep.
pub struct PowerCohort {
    analysis_table: &'static str,
    rows: Box<dyn CohortRows>,
    table: Option<Box<dyn CohortTable>>,
}

impl std::fmt::Debug for PowerCohort {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PowerCohort").field("analysis_table", &self.analysis_table).finish_non_exhaustive()
    }
}

impl PowerCohort {
    /// The cohorts of `rows`, whose analysed table is called `analysis_table`
    /// (as in `study run`'s `data/` folder).
    pub fn new(analysis_table: &'static str, rows: Box<dyn CohortRows>) -> PowerCohort {
        PowerCohort { analysis_table, rows, table: None }
    }

    /// The same cohorts, also giving their analysed table through `table`
    /// (what a plan of several factors reads, [`PowerCohort::table`]).
    pub fn with_table(self, table: Box<dyn CohortTable>) -> PowerCohort {
        PowerCohort { table: Some(table), ..self }
    }

    /// Simulates `n` participants with `seed` and returns their analysed
    /// table ([`CohortTable`]); an error when the cohorts were built
    /// without one ([`PowerCohort::with_table`]).
    pub fn table(&self, seed: u64, n: usize) -> PowerResult<Table> {
        if n == 0 {
            return Err(PowerError::Invalid("a cohort needs at least 1 participant".into()));
        }
        match &self.table {
            Some(table) => table.table(seed, n),
            None => Err(PowerError::Internal("the cohorts were built without their analysed table".into())),
        }
    }

    /// Whether the cohorts give their analysed table ([`PowerCohort::with_table`]).
    pub fn has_table(&self) -> bool {
        self.table.is_some()
    }

    /// The name of the analysed table (as in `study run`'s `data/` folder).
    pub fn analysis_table(&self) -> &'static str {
        self.analysis_table
    }

    /// What one simulated cohort member holds in memory with the heavy tables
    /// switched off ([`crate::sim::footprint`]).
    pub fn footprint(&self) -> Footprint {
        self.rows.footprint()
    }

    /// A reader of the analysed rows for `plan`, keeping `levels` in that order.
    pub fn reader(&self, plan: &AnalysisPlan, levels: &[String]) -> RowReader {
        let spec = RowSpec {
            subject: plan.subject.clone(),
            factor: plan.factor.clone(),
            columns: super::fast::columns(plan),
            levels: levels.to_vec(),
            design: plan.design,
        };
        RowReader::new(spec, format!("simulated table '{}'", self.analysis_table()))
    }

    /// Simulates `n` participants with `seed` on the calling thread and
    /// returns the analysed rows as long-format data.
    pub fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        if n == 0 {
            return Err(PowerError::Invalid("a cohort needs at least 1 participant".into()));
        }
        self.rows.long_data(seed, n, reader)
    }
}
