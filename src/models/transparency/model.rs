//! The transparency model as the rest of the program sees it: its study-file
//! table, its tables, its figures in the report and its power cohorts.

use serde::Deserialize;

use super::config::{OutputConfig, TransparencyModel, PARTICIPANT_METRICS};
use super::{simulate, simulate_participant, TransparencyStudy, NAME};
use crate::config::{ModelSchema, StudyFile, TableBox};
use crate::data::LongData;
use crate::error::StudyResult;
use crate::models::{present, SimulatedTables, StudyModel};
use crate::power::rows::RowReader;
use crate::power::{CohortRows, PowerCohort, PowerResult};
use crate::report::render::{Expected, ModelReport};
use crate::report::rows::rows_to_frame;
use crate::sim::footprint::Footprint;
use crate::sim::SimError;

/// The table `study run` analyses: one row per participant (between design).
const ANALYSIS_TABLE: &str = "participants";

/// Study 2, a Mastermind-learning robot expressing emotions.
#[derive(Debug, Clone, Copy)]
pub struct Transparency;

/// What the report knows of the transparency model (figure numbers of its paper).
static REPORT: ModelReport = ModelReport {
    name: NAME,
    expected: &[
        Expected::Answers("believed_learned_answer"),
        Expected::Answers("understood_next_move_answer"),
        Expected::Feedback,
    ],
    paper_figures: &[
        ("answers:believed_learned_answer", "fig. 1"),
        ("answers:understood_next_move_answer", "fig. 2a"),
        ("means:meets_expectations", "fig. 2b"),
        ("reward", "fig. 3"),
    ],
    data_files: &[
        ("participants.csv", "one row per participant"),
        ("attempts.csv", "one row per attempt of the robot with its feedback"),
        ("items.csv", "one row per questionnaire answer"),
    ],
    measures: super::labels::MEASURES,
};

impl ModelSchema for Transparency {
    fn name(&self) -> &'static str {
        NAME
    }

    fn parse_table(&self, value: toml::de::ValueDeserializer<'_>) -> Result<TableBox, toml::de::Error> {
        TransparencyModel::deserialize(value).map(TableBox::new)
    }

    fn table_schema(&self, generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        generator.subschema_for::<TransparencyModel>()
    }

    fn subject_column(&self) -> &'static str {
        "participant"
    }

    fn metric_columns(&self) -> &'static [&'static str] {
        &PARTICIPANT_METRICS
    }

    fn factor_columns(&self) -> &'static [&'static str] {
        &["gender"]
    }
}

impl StudyModel for Transparency {
    fn report(&self) -> &'static ModelReport {
        &REPORT
    }

    fn shipped(&self) -> &'static [crate::config::shipped::Shipped] {
        super::shipped::SHIPPED
    }

    fn footprint(&self, file: &StudyFile) -> Result<Footprint, SimError> {
        Ok(TransparencyStudy::from_file(file)?.footprint())
    }

    fn simulate(
        &self,
        file: &StudyFile,
        seed: u64,
        n: usize,
        threads: Option<usize>,
    ) -> StudyResult<SimulatedTables> {
        let study = TransparencyStudy::from_file(file)?;
        tables(simulate(&study, seed, n, threads)?)
    }

    fn simulate_range(
        &self,
        file: &StudyFile,
        seed: u64,
        range: std::ops::Range<usize>,
        threads: Option<usize>,
    ) -> StudyResult<Option<SimulatedTables>> {
        let study = TransparencyStudy::from_file(file)?;
        tables(super::simulate_range(&study, seed, range, threads)?).map(Some)
    }

    fn power_cohort(&self, file: &StudyFile) -> PowerResult<PowerCohort> {
        let mut study = TransparencyStudy::from_file(file)?;
        study.set_output(OutputConfig { attempts: false, items: false });
        Ok(PowerCohort::new(ANALYSIS_TABLE, Box::new(Cohort(study))))
    }
}

/// The tables of a simulated cohort (or slice of one), in the order they are written.
fn tables(out: super::TransparencyOutput) -> StudyResult<SimulatedTables> {
    let tables = present([
        (ANALYSIS_TABLE, rows_to_frame(&out.participants)?),
        ("attempts", rows_to_frame(&out.attempts)?),
        ("items", rows_to_frame(&out.items)?),
    ]);
    Ok(SimulatedTables { tables, analysis_table: ANALYSIS_TABLE, events_table: None })
}

/// Transparency cohorts producing only their participants rows.
struct Cohort(TransparencyStudy);

impl CohortRows for Cohort {
    fn footprint(&self) -> Footprint {
        self.0.footprint()
    }

    fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        let rows: Vec<_> = (0..n).map(|p| simulate_participant(&self.0, seed, p).participant).collect();
        reader.long_data(&rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_figures_are_the_papers() {
        assert_eq!(REPORT.paper_figure("reward"), Some("fig. 3"));
        assert!(REPORT.expects(Expected::Answers("believed_learned_answer")) && !REPORT.expects(Expected::Patterns));
    }
}
