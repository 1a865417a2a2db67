//! Figures of a run, written as PNG files (`DIR/figures/*.png`).
//!
//! Every figure kind is one function taking a [`FigureStyle`] (size and the
//! run's ordered list of conditions, which fixes each condition's colour), a
//! small typed input struct of plain values (slices, labels) and a target
//! path. The inputs carry no knowledge of a particular study, so any study's
//! tables can feed them.
//!
//! | kind | function | figures it stands for |
//! | --- | --- | --- |
//! | box plot with jittered points | [`box_plot()`], [`grouped_box_plot()`] | handover figs. 6, 8, 12–18 |
//! | metric over episodes, mean and 95 % CI ribbon | [`episode_plot()`] | handover figs. 9, 21–23 |
//! | scatter with least-squares line and confidence band | [`scatter_plot()`] | handover figs. 7, 19, 20 |
//! | correlation heat map | [`correlation_heatmap()`] | handover fig. 11 |
//! | perceived-personality map (means with error bars on both axes) | [`personality_plot()`] | handover fig. 5 |
//! | grouped bars: answer shares / mean ± CI | [`share_bars()`], [`mean_bars()`] | transparency figs. 1–3 |
//! | interaction-pattern counts | [`pattern_counts()`] | handover table V |
//! | interaction plot: cell means ± 95 % CI, lines per level of a second factor | [`interaction_plot()`] | factorial designs |
//! | normal Q–Q plot with 95 % envelope | [`qq_plot()`] | the Shapiro–Wilk checks |
//!
//! Text is drawn with DejaVu Sans taken from the `dejavu` crate's embedded
//! bytes (see [`style::ensure_fonts`]), so figures render identically on a
//! machine without any system fonts.
//!
//! A box or a condition of a scatter plot with more than
//! [`sample::MAX_POINTS`] observations draws a fixed random subsample of its
//! points and says so in the figure ([`sample`]); everything computed from
//! the observations uses all of them.
//!
//! Inputs are validated before anything is drawn: empty inputs, non-finite
//! values, mismatched lengths and conditions missing from the style's
//! condition list are reported as [`PlotError`], never as a panic.

pub mod bars;
pub mod box_plot;
mod canvas;
pub mod episodes;
mod error;
mod font;
mod glyphs;
pub mod heatmap;
pub mod interaction;
pub mod km;
pub mod patterns;
pub mod personality;
pub mod power_curve;
pub mod qq;
mod raster;
pub mod sample;
pub mod scatter;
pub mod style;

pub use bars::{mean_bars, share_bars, MeanBars, MeanCi, MeanCiSeries, ShareBars};
pub use box_plot::{box_plot, box_stats, grouped_box_plot, BoxPlot, BoxStats, CategorySeries, GroupedBoxPlot};
pub use episodes::{episode_plot, EpisodePlot, EpisodePoint, EpisodeSeries};
pub use error::PlotError;
pub use heatmap::{correlation_heatmap, CorrelationHeatmap};
pub use interaction::{
    interaction_panels, interaction_plot, CellMean, InteractionLine, InteractionPanel, InteractionPlot,
    PanelledInteraction,
};
pub use patterns::{pattern_counts, PatternCounts};
pub use personality::{personality_plot, PersonalityPlot, PersonalityPoint};
pub use power_curve::{power_curve, PowerCurve, PowerPoint, PowerSeries};
pub use qq::{qq_plot, QqPlot};
pub use scatter::{scatter_plot, BandSample, ScatterPlot, ScatterPoint};
pub use style::{ConditionPalette, FigureStyle};

use serde::{Deserialize, Serialize};

/// Title and axis labels of a figure. Axis labels should carry their unit,
/// e.g. `"Stability (proportion of episodes)"` or `"Reward (−3 … 3)"`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Labels {
    /// Figure title drawn above the plot.
    pub title: String,
    /// Label of the horizontal axis.
    pub x: String,
    /// Label of the vertical axis.
    pub y: String,
}

impl Labels {
    /// Builds labels from anything string-like.
    pub fn new(title: impl Into<String>, x: impl Into<String>, y: impl Into<String>) -> Self {
        Self { title: title.into(), x: x.into(), y: y.into() }
    }
}

/// A named list of values, e.g. one condition's per-participant scores, or one
/// condition's value per category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// The condition (or group) the values belong to.
    pub label: String,
    /// The values, in the order the figure documents.
    pub values: Vec<f64>,
}

impl Series {
    /// Builds a series from a label and values.
    pub fn new(label: impl Into<String>, values: Vec<f64>) -> Self {
        Self { label: label.into(), values }
    }
}
