//! The kitchen model as the rest of the program sees it: its study-file
//! table, its tables, its report entries, its power cohorts and the tables
//! and figures it writes beside the generic report.

use std::path::Path;

use polars::prelude::DataFrame;
use serde::Deserialize;

use super::config::{KitchenModel, OutputConfig, QTables, SESSION_METRICS};
use super::rows::{KitchenOutput, ReferenceRow};
use super::sweep::SweepRow;
use super::{simulate, simulate_teacher, KitchenStudy, NAME};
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

/// The table `study run` analyses: one row per teacher.
const ANALYSIS_TABLE: &str = "sessions";

/// Study 4, Sophie's Kitchen.
#[derive(Debug, Clone, Copy)]
pub struct Kitchen;

/// What the report knows of the kitchen model (the paper has one figure, a
/// screenshot, and no tables: nothing to put beside the simulated values).
static REPORT: ModelReport = ModelReport {
    name: NAME,
    expected: &[],
    paper_figures: &[],
    data_files: &[
        ("sessions.csv", "one row per teacher: the session's metrics (the unit of analysis)"),
        ("participants.csv", "one row per teacher: the virtual teacher's traits"),
        ("episodes.csv", "one row per episode of a session: its steps, outcome and returns"),
        ("rewards.csv", "one row per human reward: times, value, the step meant and the step credited"),
        ("steps.csv", "one row per action (optional): state, action, gaze target, outcome"),
        ("qtables.csv", "the final Q-values of every teacher's agent (optional, changed pairs only)"),
        ("reference_runs.csv", "one row per episode of the environment-reward-only reference agent"),
        ("latency_sweep_teachers.csv", "one row per teacher of the latency sweep: the population's median latency, the session's misattribution and learning"),
    ],    measures: super::labels::MEASURES,
};

impl ModelSchema for Kitchen {
    fn name(&self) -> &'static str {
        NAME
    }

    fn parse_table(&self, value: toml::de::ValueDeserializer<'_>) -> Result<TableBox, toml::de::Error> {
        KitchenModel::deserialize(value).map(TableBox::new)
    }

    fn subject_column(&self) -> &'static str {
        "participant"
    }

    fn metric_columns(&self) -> &'static [&'static str] {
        &SESSION_METRICS
    }

    /// The two mechanisms the four conditions cross: gaze (off/on) × undo
    /// (off/on), columns of the sessions table, for `[analysis] between`.
    fn factor_columns(&self) -> &'static [&'static str] {
        &["gaze", "undo"]
    }

    fn table_schema(&self, generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        generator.subschema_for::<KitchenModel>()
    }
}

/// The reference table of a slice: its rows, or an empty frame of the same
/// columns for a slice without them (so every shard has the same tables).
fn reference_frame(rows: &[ReferenceRow]) -> StudyResult<Option<DataFrame>> {
    if !rows.is_empty() {
        return Ok(rows_to_frame(rows)?);
    }
    let probe = ReferenceRow { seed: 0, episode: 0, actions: 0, cumulative_actions: 0, outcome: "open", greedy_success: 0 };
    Ok(rows_to_frame(&[probe])?.map(|f| f.head(Some(0))))
}

/// The latency sweep's table of a slice: its rows, or an empty frame of the
/// same columns for a slice without them.
fn sweep_frame(rows: &[SweepRow]) -> StudyResult<Option<DataFrame>> {
    if !rows.is_empty() {
        return Ok(rows_to_frame(rows)?);
    }
    let probe = SweepRow {
        latency: 0.0,
        participant: 0,
        condition: String::new(),
        gaze: "off",
        undo: "off",
        latency_median: 0.0,
        actions: 0,
        rewards_given: 0,
        misattributed_share: 0.0,
        first_goal_reached: 0,
        actions_to_first_goal: 0,
        goals: 0,
        learned: 0,
        quit: 0,
    };
    Ok(rows_to_frame(&[probe])?.map(|f| f.head(Some(0))))
}

/// The tables of a simulated cohort (or slice), in the order they are written.
fn tables(study: &KitchenStudy, out: KitchenOutput) -> StudyResult<SimulatedTables> {
    let o = &study.model.output;
    let reference = if o.reference && study.model.timing.reference_seeds > 0 && study.model.timing.reference_episodes > 0 {
        reference_frame(&out.reference)?
    } else {
        None
    };
    let sweep = if study.model.latency_sweep.is_some() { sweep_frame(&out.sweep)? } else { None };
    let tables = present([
        (ANALYSIS_TABLE, rows_to_frame(&out.sessions)?),
        ("participants", rows_to_frame(&out.participants)?),
        ("episodes", if o.episodes { rows_to_frame(&out.episodes)? } else { None }),
        ("rewards", if o.rewards { rows_to_frame(&out.rewards)? } else { None }),
        ("steps", if o.steps { rows_to_frame(&out.steps)? } else { None }),
        ("qtables", if o.qtables == QTables::Final { rows_to_frame(&out.qtables)? } else { None }),
        ("reference_runs", reference),
        ("latency_sweep_teachers", sweep),
    ]);
    Ok(SimulatedTables { tables, analysis_table: ANALYSIS_TABLE, events_table: None })
}

impl StudyModel for Kitchen {
    fn report(&self) -> &'static ModelReport {
        &REPORT
    }

    fn shipped(&self) -> &'static [crate::config::shipped::Shipped] {
        super::shipped::SHIPPED
    }

    fn footprint(&self, file: &StudyFile) -> Result<Footprint, SimError> {
        Ok(KitchenStudy::from_file(file)?.footprint())
    }

    fn simulate(&self, file: &StudyFile, seed: u64, n: usize, threads: Option<usize>) -> StudyResult<SimulatedTables> {
        let study = KitchenStudy::from_file(file)?;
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
        let study = KitchenStudy::from_file(file)?;
        let out = super::simulate_range(&study, seed, range, threads)?;
        tables(&study, out).map(Some)
    }

    fn power_cohort(&self, file: &StudyFile) -> PowerResult<PowerCohort> {
        let mut study = KitchenStudy::from_file(file)?;
        study.model.output =
            OutputConfig { steps: false, rewards: false, episodes: false, qtables: QTables::None, reference: false };
        study.model.latency_sweep = None;
        // the sessions table alone (no reference agent, no other table) for
        // the sweeps of the form of several factors
        let sessions = Sessions(study.clone());
        Ok(PowerCohort::new(ANALYSIS_TABLE, Box::new(Cohort(study))).with_table(Box::new(sessions)))
    }

    fn extra_outputs(&self, file: &StudyFile, simulated: &SimulatedTables, dir: &Path) -> StudyResult<()> {
        super::extras::write_extras(file, simulated, dir)
    }
}

/// The sessions rows of teachers `0..n` of the cohort seeded with `seed`.
fn sessions(study: &KitchenStudy, seed: u64, n: usize) -> Vec<super::rows::SessionRow> {
    (0..n).flat_map(|p| simulate_teacher(study, seed, p).sessions).collect()
}

/// Kitchen cohorts producing only their sessions rows.
struct Cohort(KitchenStudy);

/// Kitchen cohorts producing only their sessions table, as `study run`
/// writes it (the teachers are simulated exactly as there).
struct Sessions(KitchenStudy);

impl crate::power::CohortTable for Sessions {
    fn table(&self, seed: u64, n: usize) -> PowerResult<crate::data::Table> {
        let rows = sessions(&self.0, seed, n);
        let frame = rows_to_frame(&rows)
            .map_err(|e| crate::power::PowerError::Output(e.to_string()))?
            .ok_or_else(|| crate::power::PowerError::Internal("a cohort without sessions".into()))?;
        Ok(crate::data::Table::from_frame(format!("simulated table '{ANALYSIS_TABLE}'"), frame))
    }
}

impl CohortRows for Cohort {
    fn footprint(&self) -> Footprint {
        self.0.footprint()
    }

    fn long_data(&self, seed: u64, n: usize, reader: &mut RowReader) -> PowerResult<LongData> {
        let rows = sessions(&self.0, seed, n);
        reader.long_data(&rows)
    }
}
