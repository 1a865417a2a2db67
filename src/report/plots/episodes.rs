//! A metric over learning episodes: per condition the mean as a line with
//! markers and its 95 % confidence interval as a translucent ribbon.
//!
//! Stands for handover fig. 9 (action consistency over episodes) and
//! figs. 21–23 (entropy, Q-table convergence and Q-gap over episodes). The
//! caller computes the means and interval bounds (e.g. a t interval across
//! participants per episode); this module only draws them.

use std::path::Path;

use plotters::style::{Color, WHITE};
use serde::{Deserialize, Serialize};

use super::canvas::{palette_order, AxisKind, Canvas, Frame, FrameSpec, LegendEntry, Linear, Mark};
use super::error::{check_finite, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::Labels;

/// One episode's summary of a condition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EpisodePoint {
    /// Episode number (x position).
    pub episode: f64,
    /// Mean across participants.
    pub mean: f64,
    /// Lower bound of the 95 % CI.
    pub ci_low: f64,
    /// Upper bound of the 95 % CI.
    pub ci_high: f64,
}

/// One condition's per-episode summaries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeSeries {
    /// The condition.
    pub label: String,
    /// Points in any order (they are sorted by episode); episodes must be
    /// distinct.
    pub points: Vec<EpisodePoint>,
}

/// Input of [`episode_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodePlot {
    /// Title and axis labels (x: e.g. "Episode", y: the metric with unit).
    pub labels: Labels,
    /// One series per condition.
    pub series: Vec<EpisodeSeries>,
}

/// Writes the metric-over-episodes figure: for each condition (in the style's
/// order) a ribbon from `ci_low` to `ci_high`, the mean line and a marker per
/// episode (left out when episodes are too dense to tell apart); legend at
/// the right, outside the data.
///
/// Stands for handover figs. 9, 21–23. From a run: group the episode table by
/// condition and episode, and pass mean and CI of the metric per group.
pub fn episode_plot(path: &Path, style: &FigureStyle, fig: &EpisodePlot) -> Result<(), PlotError> {
    check_non_empty(fig.series.len(), || "series".into())?;
    let mut sorted: Vec<Vec<EpisodePoint>> = Vec::with_capacity(fig.series.len());
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut all_integer = true;
    for s in &fig.series {
        let what = || format!("points of condition {:?}", s.label);
        check_non_empty(s.points.len(), what)?;
        for (i, p) in s.points.iter().enumerate() {
            check_finite(&[p.episode, p.mean, p.ci_low, p.ci_high], || {
                format!("point {i} of condition {:?} (episode, mean, ci_low, ci_high)", s.label)
            })?;
            if p.ci_low > p.ci_high {
                return Err(PlotError::InvalidArgument(format!(
                    "condition {:?}, episode {}: ci_low {} exceeds ci_high {}",
                    s.label, p.episode, p.ci_low, p.ci_high
                )));
            }
            all_integer &= p.episode.fract() == 0.0;
            xlo = xlo.min(p.episode);
            xhi = xhi.max(p.episode);
            ylo = ylo.min(p.ci_low.min(p.mean));
            yhi = yhi.max(p.ci_high.max(p.mean));
        }
        let mut pts = s.points.clone();
        pts.sort_by(|a, b| a.episode.total_cmp(&b.episode));
        if let Some(w) = pts.windows(2).find(|w| w[0].episode == w[1].episode) {
            return Err(PlotError::InvalidArgument(format!(
                "condition {:?} lists episode {} twice",
                s.label, w[0].episode
            )));
        }
        sorted.push(pts);
    }
    let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    let order = palette_order(style, &labels)?;

    let c = Canvas::new(path, style)?;
    let mut legend = Vec::new();
    for &i in &order {
        legend.push(LegendEntry {
            label: fig.series[i].label.clone(),
            colour: style.colour(&fig.series[i].label)?,
            mark: Mark::LineRibbon,
        });
    }
    // whole episodes: one tick per episode when there are few of them
    let x_axis = if all_integer && xhi - xlo <= 15.0 {
        let mut a = Linear::fixed(xlo - 0.5, xhi + 0.5, true);
        a.ticks = (0..=((xhi - xlo) as usize)).map(|k| xlo + k as f64).collect();
        a
    } else {
        Linear::from_data(xlo, xhi, 0.03, all_integer)
    };
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Linear(x_axis),
            y: AxisKind::Linear(Linear::from_data(ylo, yhi, 0.05, false)),
            legend,
            right_reserve: 0.0,
            x_grid: false,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    // ribbons first, so no ribbon hides another condition's line
    for &i in &order {
        let colour = style.colour(&fig.series[i].label)?;
        let pts = &sorted[i];
        if pts.len() >= 2 {
            let mut poly: Vec<(f64, f64)> = pts.iter().map(|p| (frame.px(p.episode), frame.py(p.ci_high))).collect();
            poly.extend(pts.iter().rev().map(|p| (frame.px(p.episode), frame.py(p.ci_low))));
            c.polygon(&poly, colour.mix(0.18))?;
        } else if let Some(p) = pts.first() {
            // a single episode: draw its interval as a bar
            let x = frame.px(p.episode);
            c.line(&[(x, frame.py(p.ci_low)), (x, frame.py(p.ci_high))], colour.mix(0.6), s.line)?;
        }
    }
    for &i in &order {
        let colour = style.colour(&fig.series[i].label)?;
        let pts = &sorted[i];
        let line: Vec<(f64, f64)> = pts.iter().map(|p| (frame.px(p.episode), frame.py(p.mean))).collect();
        if line.len() >= 2 {
            c.line(&line, colour.to_rgba(), s.line)?;
        }
        // markers only where episodes are far enough apart to tell them apart
        let radius = 1.6 * s.line;
        let crowded = line.windows(2).any(|w| (w[1].0 - w[0].0).abs() < 5.0 * radius);
        if !crowded {
            for &(x, y) in &line {
                c.dot(x, y, radius, colour.to_rgba(), Some((WHITE.to_rgba(), 0.5 * s.line)))?;
            }
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}
