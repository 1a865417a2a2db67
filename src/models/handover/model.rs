//! The handover model as the rest of the program sees it: its study-file
//! table, its tables, its figures in the report and its power cohorts.

use serde::Deserialize;

use super::config::{HandoverModel, OutputConfig, QTableEntries, QTableSnapshots, RUN_METRICS};
use super::{simulate, simulate_participant, HandoverStudy, NAME};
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

/// The table `study run` analyses: one row per participant × run.
const ANALYSIS_TABLE: &str = "runs";

/// Study 1, co-learning a handover with robot personalities.
#[derive(Debug, Clone, Copy)]
pub struct Handover;

/// What the report knows of the handover model (figure numbers of Dolfin 2025).
static REPORT: ModelReport = ModelReport {
    name: NAME,
    expected: &[
        Expected::Personality,
        Expected::RewardSplit,
        Expected::EpisodeMetrics,
        Expected::EpisodeOutcomes,
        Expected::EntropyQgap,
        Expected::Patterns,
    ],
    paper_figures: &[
        ("scatter", "fig. 7"),
        ("heatmap", "fig. 11"),
        ("personality", "fig. 5"),
        ("box:stability", "fig. 6"),
        ("box:avg_action_consistency", "fig. 8"),
        ("box:avg_convergence", "fig. 12"),
        ("box:avg_entropy", "fig. 13"),
        ("box:avg_qgap", "fig. 14"),
        ("box:fluency_score", "fig. 15"),
        ("box:performance_rate", "fig. 16"),
        ("box:total_strategy_changes", "fig. 17"),
        ("reward_split", "fig. 18"),
        ("entropy_qgap", "fig. 20"),
        ("episodes:action_consistency", "fig. 9"),
        ("episodes:entropy", "fig. 21"),
        ("episodes:convergence", "fig. 22"),
        ("episodes:qgap", "fig. 23"),
        ("patterns", "tables V and VIII"),
    ],
    data_files: &[
        ("runs.csv", "one row per participant × run: the metrics of the run"),
        ("episodes.csv", "one row per episode: strategies, outcome, reward and observed events"),
        ("episode_metrics.csv", "one row per episode: Q-table metrics after the episode"),
        ("items.csv", "one row per questionnaire answer"),
        ("scores.csv", "questionnaire scores per participant and run"),
        ("participants.csv", "one row per participant"),
        ("qtables.csv", "Q-table entries"),
    ],
    measures: super::labels::MEASURES,
};

impl ModelSchema for Handover {
    fn name(&self) -> &'static str {
        NAME
    }

    fn parse_table(&self, value: toml::de::ValueDeserializer<'_>) -> Result<TableBox, toml::de::Error> {
        HandoverModel::deserialize(value).map(TableBox::new)
    }

    fn table_schema(&self, generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        generator.subschema_for::<HandoverModel>()
    }

    fn subject_column(&self) -> &'static str {
        "participant"
    }

    fn metric_columns(&self) -> &'static [&'static str] {
        &RUN_METRICS
    }
}

impl StudyModel for Handover {
    fn report(&self) -> &'static ModelReport {
        &REPORT
    }

    fn shipped(&self) -> &'static [crate::config::shipped::Shipped] {
        super::shipped::SHIPPED
    }

    fn footprint(&self, file: &StudyFile) -> Result<Footprint, SimError> {
        Ok(HandoverStudy::from_file(file)?.footprint())
    }

    fn simulate(
        &self,
        file: &StudyFile,
        seed: u64,
        n: usize,
        threads: Option<usize>,
    ) -> StudyResult<SimulatedTables> {
        let study = HandoverStudy::from_file(file)?;
        tables(simulate(&study, seed, n, threads)?)
    }

    fn simulate_range(
        &self,
        file: &StudyFile,
        seed: u64,
        range: std::ops::Range<usize>,
        threads: Option<usize>,
    ) -> StudyResult<Option<SimulatedTables>> {
        let study = HandoverStudy::from_file(file)?;
        tables(super::simulate_range(&study, seed, range, threads)?).map(Some)
    }

    fn power_cohort(&self, file: &StudyFile) -> PowerResult<PowerCohort> {
        let mut study = HandoverStudy::from_file(file)?;
        study.set_output(OutputConfig {
            episodes: false,
            items: false,
            episode_metrics: false,
            qtables: QTableSnapshots::None,
            qtable_entries: QTableEntries::Valid,
        });
        Ok(PowerCohort::new(ANALYSIS_TABLE, Box::new(Cohort(study))))
    }
}

/// The tables of a simulated cohort (or slice of one), in the order they are written.
fn tables(out: super::HandoverOutput) -> StudyResult<SimulatedTables> {
    let tables = present([
        (ANALYSIS_TABLE, rows_to_frame(&out.runs)?),
        ("episodes", rows_to_frame(&out.episodes)?),
        ("episode_metrics", rows_to_frame(&out.episode_metrics)?),
        ("items", rows_to_frame(&out.items)?),
        ("scores", rows_to_frame(&out.scores)?),
        ("participants", rows_to_frame(&out.participants)?),
        ("qtables", rows_to_frame(&out.qtables)?),
    ]);
    Ok(SimulatedTables { tables, analysis_table: ANALYSIS_TABLE, events_table: Some("episodes") })
}

/// Handover cohorts producing only their runs.
struct Cohort(HandoverStudy);

impl CohortRows for Cohort {
    fn footprint(&self) -> Footprint {
        self.0.footprint()
    }

    fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        let study = &self.0;
        let mut runs = Vec::with_capacity(n * study.sequences.first().map_or(1, Vec::len));
        for p in 0..n {
            runs.extend(simulate_participant(study, seed, p).runs);
        }
        reader.long_data(&runs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_figures_are_the_papers() {
        assert_eq!(REPORT.paper_figure("box:stability"), Some("fig. 6"));
        assert_eq!(REPORT.paper_figure("box:unknown"), None);
        assert!(REPORT.expects(Expected::Patterns) && !REPORT.expects(Expected::Feedback));
    }
}
