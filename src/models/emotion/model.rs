//! The emotion model as the rest of the program sees it: its study-file
//! table, its tables, its report entries, its power cohorts and the tables
//! and figures it writes beside the generic report (table 1 beside the
//! paper's, the event-vs-interval contrast, the learning curves, the arena).

use std::path::Path;

use polars::prelude::{Column, DataFrame};
use serde::Deserialize;

use super::config::{EmotionModel, OutputConfig, Unit, TRIAL_METRICS};
use super::rows::{DurationRow, EmotionOutput, PeriodRow};
use super::{simulate, trial::run_trial, EmotionStudy, NAME};
use crate::config::{ModelSchema, StudyFile, TableBox};
use crate::data::LongData;
use crate::error::StudyResult;
use crate::models::{present, SimulatedTables, StudyModel};
use crate::power::rows::RowReader;
use crate::power::{CohortRows, PowerCohort, PowerResult};
use crate::report::render::ModelReport;
use crate::report::rows::rows_to_frame;
use crate::sim::footprint::Footprint;
use crate::sim::SimError;

/// The table `study run` analyses: one row per trial.
const ANALYSIS_TABLE: &str = "trials";

/// Study 3, emotion-triggered learning of a simulated Khepera robot.
#[derive(Debug, Clone, Copy)]
pub struct Emotion;

/// What the report knows of the emotion model (the paper's table 1 is in
/// `tables/table1.csv` beside the simulated values).
static REPORT: ModelReport = ModelReport {
    name: NAME,
    expected: &[],
    paper_figures: &[
        ("box:reinforcement", "table 1"),
        ("box:event_reinforcement", "table 1"),
        ("box:energy", "table 1"),
        ("box:collisions_pct", "table 1"),
        ("box:events_pct", "table 1"),
    ],
    data_files: &[
        ("trials.csv", "one row per robot trial: the means over the summary periods (table 1's unit)"),
        ("periods.csv", "one row per trial × evaluation period (fig. 5, fig. 8)"),
        (
            "event_intervals.csv",
            "events experiment: one row per trial × 500-event interval (fig. 6), with the steps it took",
        ),
        ("durations.csv", "events experiment: one row per trial, the steps it took for its events (table 2)"),
        ("triggers.csv", "the first triggers of each trial: rule, emotions, reward, behaviours, utilities"),
        ("trace.csv", "trial 0 every k-th step: pose, energy, emotions, behaviour"),
    ],
    measures: super::labels::MEASURES,
};

impl ModelSchema for Emotion {
    fn name(&self) -> &'static str {
        NAME
    }

    fn parse_table(&self, value: toml::de::ValueDeserializer<'_>) -> Result<TableBox, toml::de::Error> {
        EmotionModel::deserialize(value).map(TableBox::new)
    }

    fn subject_column(&self) -> &'static str {
        "trial"
    }

    fn metric_columns(&self) -> &'static [&'static str] {
        &TRIAL_METRICS
    }

    fn table_schema(&self, generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        generator.subschema_for::<EmotionModel>()
    }
}

impl StudyModel for Emotion {
    fn report(&self) -> &'static ModelReport {
        &REPORT
    }

    fn shipped(&self) -> &'static [crate::config::shipped::Shipped] {
        super::shipped::SHIPPED
    }

    fn footprint(&self, file: &StudyFile) -> Result<Footprint, SimError> {
        Ok(EmotionStudy::from_file(file)?.footprint())
    }

    fn simulate(&self, file: &StudyFile, seed: u64, n: usize, threads: Option<usize>) -> StudyResult<SimulatedTables> {
        let study = EmotionStudy::from_file(file)?;
        let out = simulate(&study, seed, n, threads)?;
        tables(&study, out)
    }

    fn simulate_range(
        &self,
        file: &StudyFile,
        seed: u64,
        range: std::ops::Range<usize>,
        threads: Option<usize>,
    ) -> StudyResult<Option<SimulatedTables>> {
        let study = EmotionStudy::from_file(file)?;
        let out = super::simulate_range(&study, seed, range, threads)?;
        tables(&study, out).map(Some)
    }

    fn power_cohort(&self, file: &StudyFile) -> PowerResult<PowerCohort> {
        let mut study = EmotionStudy::from_file(file)?;
        study.model.output =
            OutputConfig { periods: false, triggers_per_trial: 0, trace_every: 0, ..OutputConfig::default() };
        Ok(PowerCohort::new(ANALYSIS_TABLE, Box::new(Cohort(study))))
    }

    fn extra_outputs(&self, file: &StudyFile, simulated: &SimulatedTables, dir: &Path) -> StudyResult<()> {
        super::tables::write_extras(file, simulated, dir)
    }
}

/// `rows` as a frame, or (`asked` and no rows) an empty frame of the same
/// columns, so every shard of a sharded run has the same tables (the trace
/// is trial 0's and goes with one shard only).
fn frame_of<T: serde::Serialize + Default>(rows: &[T], asked: bool) -> StudyResult<Option<DataFrame>> {
    if !rows.is_empty() {
        return Ok(rows_to_frame(rows)?);
    }
    if !asked {
        return Ok(None);
    }
    Ok(rows_to_frame(&[T::default()])?.map(|f| f.head(Some(0))))
}

/// The simulated tables of a cohort (or slice) `out`, in the order they are
/// written.
fn tables(study: &EmotionStudy, out: EmotionOutput) -> StudyResult<SimulatedTables> {
    let o = &study.model.output;
    let unit = study.model.protocol.unit;
    let (curve_table, _) = super::tables::curve_table(unit);
    let mut periods = rows_to_frame(&out.periods)?;
    let mut durations = None;
    if unit == Unit::Events {
        if let Some(frame) = periods.as_mut() {
            event_interval_columns(frame, &out.periods)?;
        }
        let rows: Vec<DurationRow> = out.trials.iter().map(DurationRow::of).collect();
        durations = rows_to_frame(&rows)?;
    }
    let tables = present([
        (ANALYSIS_TABLE, rows_to_frame(&out.trials)?),
        (curve_table, periods),
        ("durations", durations),
        ("triggers", frame_of(&out.triggers, o.triggers_per_trial > 0)?),
        ("trace", frame_of(&out.trace, o.trace_every > 0 && o.trace_rows > 0)?),
    ]);
    Ok(SimulatedTables { tables, analysis_table: ANALYSIS_TABLE, events_table: None })
}

/// The periods frame of the events experiment as the `event_intervals`
/// table: `period` is the 500-event interval (`interval`), with the steps
/// it took (`steps_in_interval` = step_to − step_from + 1) and the steps
/// since the trial's start (`steps_cumulative` = step_to) after `step_to`.
fn event_interval_columns(frame: &mut DataFrame, rows: &[PeriodRow]) -> StudyResult<()> {
    let internal = |e: polars::prelude::PolarsError| crate::error::StudyError::Internal(format!("event intervals: {e}"));
    frame.rename("period", "interval".into()).map_err(internal)?;
    let at = frame.get_column_index("step_to").map_or(frame.width(), |i| i + 1);
    let within: Vec<u64> = rows.iter().map(|r| r.step_to + 1 - r.step_from).collect();
    let cumulative: Vec<u64> = rows.iter().map(|r| r.step_to).collect();
    frame.insert_column(at, Column::new("steps_in_interval".into(), within)).map_err(internal)?;
    frame.insert_column(at + 1, Column::new("steps_cumulative".into(), cumulative)).map_err(internal)?;
    Ok(())
}

/// Emotion cohorts producing only their trials rows.
struct Cohort(EmotionStudy);

impl CohortRows for Cohort {
    fn footprint(&self) -> Footprint {
        self.0.footprint()
    }

    fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        let rows: Vec<_> = (0..n).map(|i| run_trial(&self.0, seed, i, self.0.level_of(i)).trial).collect();
        reader.long_data(&rows)
    }
}
