//! The study models, one folder each, behind one trait and one registry.
//!
//! A study model (`handover`, `transparency`) is everything specific to one
//! published study: its table of the study file (`[NAME]`: types, defaults,
//! validation), the simulation of its virtual participants, the tables it
//! writes and the one the analysis plan runs on, and what the report knows of
//! it (which figures its runs should have, their figure numbers in the paper,
//! the descriptions of its data files, the labels and units of its measures). The [`StudyModel`] trait says all of
//! that; [`registry`] lists the models, and nothing outside a model's folder
//! and the registry names a model.
//!
//! The trait gathers the narrow interfaces the lower layers define and take
//! as arguments, so none of them depends on a model:
//!
//! - the study file: [`crate::config::ModelSchema`] (the table and the
//!   analysed columns; [`registry::parse_study`] hands the models to the
//!   parser);
//! - the simulation: [`crate::sim::engine`] runs any model's participants
//!   through the seeded streams; the shared parts (Q-learning, Likert
//!   responders, questionnaires, policy metrics) are in [`crate::sim`];
//! - the report: [`ModelReport`], plain data the renderer reads, with the
//!   model's [`crate::report::render::Measure`]s (declared in its folder's
//!   `labels.rs`), by which the report labels the run's metrics;
//! - the power sweep: [`crate::power::PowerCohort`], built from the model's
//!   [`crate::power::CohortRows`].
//!
//! Adding a model: a folder `src/models/NAME/` with its table type
//! (implementing [`crate::config::ModelTable`] and deriving
//! `schemars::JsonSchema` beside serde's traits, so `study schema` has it),
//! its simulation, and a unit
//! struct implementing [`crate::config::ModelSchema`] and [`StudyModel`];
//! then one line in the list below (which declares the folder's module and
//! registers the model; [`registry`] finds models in it).

/// Declares each model's folder as a module and lists the models, in the
/// order messages name them.
macro_rules! study_models {
    ($($folder:ident => $model:path),* $(,)?) => {
        $(pub mod $folder;)*

        /// Every model, in the order messages list them.
        static MODELS: &[&dyn StudyModel] = &[$(&$model),*];
    };
}

study_models! {
    handover => handover::model::Handover,
    transparency => transparency::model::Transparency,
    emotion => emotion::model::Emotion,
    kitchen => kitchen::model::Kitchen,
}

pub mod registry;

use polars::prelude::DataFrame;

use crate::config::{ModelSchema, StudyFile};
use crate::data::Table;
use crate::error::StudyResult;
use crate::power::{PowerCohort, PowerResult};
pub use crate::report::render::ModelReport;
use crate::sim::footprint::Footprint;
use crate::sim::SimError;
pub use registry::{load_study, parse_study};

/// A study model: everything the program needs to know about it beyond its
/// study-file table ([`ModelSchema`]).
pub trait StudyModel: ModelSchema {
    /// The report's knowledge of the model (its figures, their paper
    /// references, its data files, the labels of its measures).
    fn report(&self) -> &'static ModelReport;

    /// The study files shipped with the model (`studies/NAME.toml`),
    /// embedded so they run by name from any folder.
    fn shipped(&self) -> &'static [crate::config::shipped::Shipped] {
        &[]
    }

    /// Builds the model's simulator from `file` without running it and
    /// returns what one participant of it holds in memory: `Ok` exactly when
    /// the file can be simulated. Errors name the field and its line.
    fn footprint(&self, file: &StudyFile) -> Result<Footprint, SimError>;

    /// Simulates `n` participants of the study in `file` with `seed` on
    /// `threads` threads (the output does not depend on them).
    fn simulate(&self, file: &StudyFile, seed: u64, n: usize, threads: Option<usize>) -> StudyResult<SimulatedTables>;

    /// Simulates only the participants (or trials) `range` of the cohort
    /// seeded with `seed`: their rows of the tables [`StudyModel::simulate`]
    /// writes, exactly as they are there, so the slices of consecutive
    /// ranges stacked in order are the whole cohort's tables (`study run
    /// --shard`). `None` for a model whose units cannot be simulated apart.
    fn simulate_range(
        &self,
        _file: &StudyFile,
        _seed: u64,
        _range: std::ops::Range<usize>,
        _threads: Option<usize>,
    ) -> StudyResult<Option<SimulatedTables>> {
        Ok(None)
    }

    /// The model ready for the power sweep: every table but the analysed one
    /// switched off (which does not change the random draws).
    fn power_cohort(&self, file: &StudyFile) -> PowerResult<PowerCohort>;

    /// Writes the model's own tables and figures into the report folder
    /// `dir` beside the generic ones (for example a paper's table beside the
    /// simulated values), from the simulated tables; nothing by default.
    /// Figures go below `figures/NAME/`, which re-rendering leaves alone.
    fn extra_outputs(
        &self,
        _file: &StudyFile,
        _simulated: &SimulatedTables,
        _dir: &std::path::Path,
    ) -> StudyResult<()> {
        Ok(())
    }
}

/// A simulated cohort as named tidy tables.
pub struct SimulatedTables {
    /// `(name, frame)` in the order they are written; names become `data/NAME.csv`.
    pub tables: Vec<(&'static str, DataFrame)>,
    /// The table the analysis plan runs on (one row per participant × level).
    pub analysis_table: &'static str,
    /// The table with an `events` column, for interaction-pattern counts.
    pub events_table: Option<&'static str>,
}

impl SimulatedTables {
    /// The table called `name`, wrapped for analysis.
    pub fn table(&self, name: &str) -> Option<Table> {
        self.tables
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, frame)| Table::from_frame(format!("simulated table '{n}'"), frame.clone()))
    }
}

/// The tables of `tables` that exist (a model switched off by its output
/// settings has no frame), in order.
pub(crate) fn present<const N: usize>(
    tables: [(&'static str, Option<DataFrame>); N],
) -> Vec<(&'static str, DataFrame)> {
    tables.into_iter().filter_map(|(name, frame)| frame.map(|f| (name, f))).collect()
}
