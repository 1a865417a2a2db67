//! What the form of several factors runs beside the factorial ANOVA, in one
//! place for `study run`, `study power` and `study check --seeds`: the
//! correlations over the participants' rows (as `study analyze --correlate`
//! without a factor), and the times to an event and binary outcomes
//! ([`crate::analysis::survival`]) per between factor, in its declared
//! level order, then over their cells.

use super::analysis::FactorialSection;
use crate::analysis::survival::{factor_groupings, run_groupings, Grouping};
use crate::analysis::{AnalysisOutput, AnalysisPlan};
use crate::data::Table;

impl FactorialSection {
    /// The between factors with their declared levels (`[analysis.levels]`),
    /// in the order of `between`.
    pub fn between_levels(&self) -> Vec<(&str, Option<&[String]>)> {
        self.between.iter().map(|name| (name.as_str(), self.levels.get(name).map(Vec::as_slice))).collect()
    }

    /// The plan of the times to an event and binary outcomes this section
    /// asks for: `common` with the section's `survival` and `binary`
    /// entries; `None` when it asks for neither.
    pub fn outcome_plan(&self, common: &AnalysisPlan) -> Option<AnalysisPlan> {
        if self.survival.is_empty() && self.binary.is_empty() {
            return None;
        }
        let mut plan = common.clone();
        plan.survival = self.survival.clone();
        plan.binary = self.binary.clone();
        Some(plan)
    }

    /// The groupings of `table` the outcomes are compared over
    /// ([`factor_groupings`] of [`FactorialSection::between_levels`]).
    pub fn outcome_groupings(&self, table: &Table) -> crate::analysis::error::AnalysisResult<Vec<Grouping>> {
        factor_groupings(table, &self.between_levels())
    }

    /// Runs the correlations and the outcome tests of this section on
    /// `table` (the analysed table), appending records and notes to
    /// `output`; `common` is the file's common plan.
    pub fn run_extras(
        &self,
        table: &Table,
        common: &AnalysisPlan,
        output: &mut AnalysisOutput,
    ) -> crate::analysis::error::AnalysisResult<()> {
        if !self.correlate.is_empty() {
            let pairs = crate::analysis::unitwise::UnitPlan {
                subject: Some(self.subject.clone()),
                correlate: self.correlate.clone(),
                conf_level: self.conf_level,
                ..Default::default()
            };
            let (correlations, _) = crate::analysis::unitwise::run_units(table, &pairs)?;
            output.analyses.extend(correlations.analyses);
            output.notes.extend(correlations.notes);
        }
        if let Some(plan) = self.outcome_plan(common) {
            run_groupings(table, &plan, &self.outcome_groupings(table)?, output)?;
        }
        Ok(())
    }
}
