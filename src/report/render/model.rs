//! What the report knows of a study model, as plain data the model supplies
//! (`crate::models`): the renderer itself names no model.
//!
//! Every figure is drawn when its data are in the folder, whatever the model;
//! a model says which figures its runs should have, so the report can say why
//! one is missing, the figure or table of its paper each report figure stands
//! for, what its data files hold, and the labels and units of its measures.

use super::labels::Measure;

/// A figure a model's runs should have: when it cannot be drawn, the report
/// says why.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expected {
    /// The perceived-personality map (`patient_impatient_score`,
    /// `leader_follower_score` in the analysed table).
    Personality,
    /// The positive and negative reward split (`data/episodes.csv`).
    RewardSplit,
    /// The metrics over episodes (`data/episode_metrics.csv`).
    EpisodeMetrics,
    /// Success rate and reward over episodes (`data/episodes.csv`).
    EpisodeOutcomes,
    /// Policy entropy against Q-gap (`entropy`, `qgap` of
    /// `data/episode_metrics.csv`).
    EntropyQgap,
    /// The interaction-pattern counts (`interaction_pattern` records).
    Patterns,
    /// The feedback per condition (`data/attempts.csv`).
    Feedback,
    /// The answer shares of this `*_answer` column.
    Answers(&'static str),
}

/// What the report knows of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelReport {
    /// The model's name, as `results.json` records it (`run.model`).
    pub name: &'static str,
    /// The figures its runs should have.
    pub expected: &'static [Expected],
    /// `(key, reference)`: the figure or table of the model's paper that a
    /// report figure stands for, e.g. `("box:stability", "fig. 6")`. Keys:
    /// `box:METRIC`, `episodes:COLUMN`, `scatter`, `heatmap`, `personality`,
    /// `patterns`, `reward_split`, `entropy_qgap`, `answers:COLUMN`,
    /// `means:METRIC`, `reward`.
    pub paper_figures: &'static [(&'static str, &'static str)],
    /// `(file, description)` of the data files the model writes, e.g.
    /// `("runs.csv", "one row per participant × run: …")`.
    pub data_files: &'static [(&'static str, &'static str)],
    /// The labels of the model's measures (its metric columns and any other
    /// column its figures show): short name, unit, scale and anchors. A
    /// name not declared here keeps its column name in the report.
    pub measures: &'static [Measure],
}

impl ModelReport {
    /// Whether the model's runs should have `figure`.
    pub fn expects(&self, figure: Expected) -> bool {
        self.expected.contains(&figure)
    }

    /// The paper's figure for report figure `key`, when the paper has one.
    pub fn paper_figure(&self, key: &str) -> Option<&'static str> {
        self.paper_figures.iter().find(|t| t.0 == key).map(|t| t.1)
    }

    /// The description of data file `file`, when the model writes it.
    pub fn data_file(&self, file: &str) -> Option<&'static str> {
        self.data_files.iter().find(|t| t.0 == file).map(|t| t.1)
    }
}

/// The model of the run in `results` among `models` (none for `study
/// analyze`, or a model this version does not know).
pub fn run_model(results: &super::results::Results, models: ModelReports<'_>) -> Option<&'static ModelReport> {
    let name = results.run.model.as_deref()?;
    models.iter().copied().find(|m| m.name == name)
}

/// The models a renderer knows (`crate::models::registry::reports`).
pub type ModelReports<'a> = &'a [&'static ModelReport];
