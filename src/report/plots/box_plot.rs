//! Box plots per condition with every observation drawn on top.
//!
//! Stands for the handover study's distribution figures: fig. 6 (stability),
//! fig. 8 (action consistency), figs. 12–17 (convergence, entropy, Q-gap,
//! fluency, mean performance rate, strategy changes) and, with
//! [`grouped_box_plot`], fig. 18 (cumulative reward split into positive and
//! negative rewards).
//!
//! Box: first quartile, median, third quartile (R's `quantile(type = 7)`, the
//! default of R, NumPy and seaborn). Whiskers: Tukey's rule, reaching the most
//! extreme observation within 1.5 × IQR of the box (Tukey 1977, *Exploratory
//! Data Analysis*). The observations are drawn as points, shifted sideways by
//! a deterministic jitter (a hash of the point's index), so the same data
//! always gives the same picture; a box of more than [`sample::MAX_POINTS`]
//! observations draws a fixed random subsample of them (see [`sample`]) and
//! the x-axis title says so, while its box and whiskers use every value.

use std::path::Path;

use plotters::style::{Color, RGBColor};
use serde::{Deserialize, Serialize};

use crate::stats::descriptive::quantile_type7_unchecked;

use super::canvas::{jitter, palette_order, AxisKind, Canvas, Frame, FrameSpec, LegendEntry, Linear, Mark, Rect, AXIS};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::sample;
use super::style::FigureStyle;
use super::{Labels, Series};

/// Input of [`box_plot`]: one series of observations per condition (e.g. one
/// value per participant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxPlot {
    /// Title and axis labels (the x label names the grouping, e.g.
    /// "Robot personality"; the y label the metric with its unit).
    pub labels: Labels,
    /// One series per condition; `label` must be in the style's conditions.
    pub series: Vec<Series>,
    /// Whether value i of every series is the same participant's: each
    /// participant's points are then joined by a thin line across the
    /// conditions (a profile, or spaghetti, plot), drawn when the series have
    /// one length and no box is subsampled.
    #[serde(default)]
    pub profiles: bool,
}

/// Input of [`grouped_box_plot`]: categories on the x axis, one box per
/// condition inside each category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupedBoxPlot {
    /// Title and axis labels.
    pub labels: Labels,
    /// Category names along the x axis (e.g. "Positive rewards",
    /// "Negative rewards").
    pub categories: Vec<String>,
    /// Per condition, one list of observations per category (same order as
    /// `categories`). A list may be empty (nothing is drawn there).
    pub series: Vec<CategorySeries>,
}

/// One condition's observations per category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CategorySeries {
    /// The condition.
    pub label: String,
    /// Observations per category.
    pub values: Vec<Vec<f64>>,
}

/// Five-number summary drawn by a box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoxStats {
    /// Number of observations.
    pub n: usize,
    /// Smallest observation.
    pub min: f64,
    /// First quartile (type 7).
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile (type 7).
    pub q3: f64,
    /// Largest observation.
    pub max: f64,
    /// Lower whisker end: smallest observation ≥ q1 − 1.5 IQR.
    pub whisker_low: f64,
    /// Upper whisker end: largest observation ≤ q3 + 1.5 IQR.
    pub whisker_high: f64,
}

/// The box-plot summary of `values` (quartiles of type 7, Tukey whiskers).
pub fn box_stats(values: &[f64]) -> Result<BoxStats, PlotError> {
    check_non_empty(values.len(), || "values".into())?;
    check_finite(values, || "values".into())?;
    let mut v = values.to_vec();
    // values equal in the total order have the same bits: an unstable sort
    // gives the same sequence as a stable one
    v.sort_unstable_by(f64::total_cmp);
    let q1 = quantile_type7_unchecked(&v, 0.25);
    let median = quantile_type7_unchecked(&v, 0.5);
    let q3 = quantile_type7_unchecked(&v, 0.75);
    let iqr = q3 - q1;
    let lo_fence = q1 - 1.5 * iqr;
    let hi_fence = q3 + 1.5 * iqr;
    let whisker_low = v.iter().copied().find(|&x| x >= lo_fence).unwrap_or(q1);
    let whisker_high = v.iter().rev().copied().find(|&x| x <= hi_fence).unwrap_or(q3);
    Ok(BoxStats { n: v.len(), min: v[0], q1, median, q3, max: v[v.len() - 1], whisker_low, whisker_high })
}

/// Writes a box plot with one box per condition, conditions along the x axis
/// in the style's order, each observation drawn as a jittered point (at most
/// [`sample::MAX_POINTS`] per box). The x tick labels give each condition's n.
///
/// Stands for handover figs. 6, 8, 12–17. From a run: per condition, the
/// per-participant values of one metric of the participant table.
pub fn box_plot(path: &Path, style: &FigureStyle, fig: &BoxPlot) -> Result<(), PlotError> {
    check_non_empty(fig.series.len(), || "series".into())?;
    for s in &fig.series {
        check_non_empty(s.values.len(), || format!("values of condition {:?}", s.label))?;
        check_finite(&s.values, || format!("values of condition {:?}", s.label))?;
    }
    let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    let order = palette_order(style, &labels)?;
    let mut groups = Vec::new();
    for &i in &order {
        let s = &fig.series[i];
        groups.push(Group {
            category: groups.len(),
            slot_pos: 0,
            slots: 1,
            colour: style.colour(&s.label)?,
            values: &s.values,
            seed: i,
        });
    }
    let categories: Vec<String> =
        order.iter().map(|&i| format!("{} (n = {})", fig.series[i].label, fig.series[i].values.len())).collect();
    let n = fig.series[0].values.len();
    let profiles = fig.profiles
        && fig.series.iter().all(|s| s.values.len() == n)
        && !sample::is_subsampled(n)
        && fig.series.len() > 1;
    draw(path, style, &fig.labels, categories, groups, Vec::new(), profiles)
}

/// Writes a grouped box plot: categories along the x axis, within each one
/// box per condition (coloured by condition, legend at the right).
///
/// Stands for handover fig. 18 (cumulative reward per personality, split into
/// positive and negative rewards). From a run: per condition, the
/// per-participant values of each category.
pub fn grouped_box_plot(path: &Path, style: &FigureStyle, fig: &GroupedBoxPlot) -> Result<(), PlotError> {
    check_non_empty(fig.categories.len(), || "categories".into())?;
    check_non_empty(fig.series.len(), || "series".into())?;
    let mut total = 0;
    for s in &fig.series {
        check_len(fig.categories.len(), s.values.len(), || format!("categories of condition {:?}", s.label))?;
        for (k, v) in s.values.iter().enumerate() {
            check_finite(v, || format!("values of condition {:?}, category {k}", s.label))?;
            total += v.len();
        }
    }
    check_non_empty(total, || "values of all conditions".into())?;
    let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    let order = palette_order(style, &labels)?;
    let mut groups = Vec::new();
    let mut legend = Vec::new();
    for (slot, &i) in order.iter().enumerate() {
        let s = &fig.series[i];
        let colour = style.colour(&s.label)?;
        legend.push(LegendEntry { label: s.label.clone(), colour, mark: Mark::Square });
        for (k, v) in s.values.iter().enumerate() {
            if v.is_empty() {
                continue;
            }
            groups.push(Group {
                category: k,
                slot_pos: slot,
                slots: order.len(),
                colour,
                values: v,
                seed: i * 1000 + k,
            });
        }
    }
    draw(path, style, &fig.labels, fig.categories.clone(), groups, legend, false)
}

/// One box to draw.
struct Group<'v> {
    category: usize,
    slot_pos: usize,
    slots: usize,
    colour: RGBColor,
    values: &'v [f64],
    seed: usize,
}

fn draw(
    path: &Path,
    style: &FigureStyle,
    labels: &Labels,
    categories: Vec<String>,
    groups: Vec<Group>,
    legend: Vec<LegendEntry>,
    profiles: bool,
) -> Result<(), PlotError> {
    let mut stats = Vec::with_capacity(groups.len());
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for g in &groups {
        let st = box_stats(g.values)?;
        lo = lo.min(st.min);
        hi = hi.max(st.max);
        stats.push(st);
    }
    let sizes: Vec<usize> = groups.iter().map(|g| g.values.len()).collect();
    let x_title = match sample::note(&sizes, "box") {
        Some(note) if labels.x.is_empty() => note,
        Some(note) => format!("{} ({note})", labels.x),
        None => labels.x.clone(),
    };
    let c = Canvas::new(path, style)?;
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &labels.title,
            x_title: &x_title,
            y_title: &labels.y,
            x: AxisKind::Categories(categories),
            y: AxisKind::Linear(Linear::from_data(lo, hi, 0.06, false)),
            legend,
            right_reserve: 0.0,
            x_grid: false,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    let slot = frame.x_slot();
    let lw = (s.line * 0.75).max(2.0);
    // where each observation is drawn: its group's centre plus its jitter
    let mut drawn_points: Vec<Vec<(f64, f64)>> = Vec::with_capacity(groups.len());
    let mut late_points = Vec::new();
    for (g, st) in groups.iter().zip(&stats) {
        let group_w = if g.slots > 1 { 0.84 * slot } else { slot };
        let sub = group_w / g.slots as f64;
        let centre = frame.px(g.category as f64) - group_w / 2.0 + (g.slot_pos as f64 + 0.5) * sub;
        let box_w = (0.7 * sub).min(0.55 * slot).min(260.0 * style.scale());
        let half = box_w / 2.0;
        let dark = darken(g.colour);
        // observations: on top of the box when there are few; a subsample
        // of many is a cloud of small translucent dots under it, so that
        // the box, whiskers and median stay visible
        let many = sample::is_subsampled(g.values.len());
        let (radius, fill, outline) = if many {
            ((0.14 * s.tick).max(2.0), g.colour.mix(0.3), None)
        } else {
            ((0.28 * s.tick).max(4.0), g.colour.mix(0.9), Some((dark.to_rgba(), 1.5 * style.scale())))
        };
        let spread = (half * 0.75).max(radius);
        let at: Vec<(f64, f64)> = sample::drawn(g.values.len())
            .into_iter()
            .map(|i| (centre + jitter(g.seed, i) * spread, frame.py(g.values[i])))
            .collect();
        if many {
            for &(x, y) in &at {
                c.dot(x, y, radius, fill, outline)?;
            }
        }
        // whiskers with caps
        let (ylo, yhi) = (frame.py(st.whisker_low), frame.py(st.whisker_high));
        let (yq1, yq3) = (frame.py(st.q1), frame.py(st.q3));
        c.line(&[(centre, yq1), (centre, ylo)], dark.to_rgba(), lw)?;
        c.line(&[(centre, yq3), (centre, yhi)], dark.to_rgba(), lw)?;
        for y in [ylo, yhi] {
            c.line(&[(centre - half * 0.45, y), (centre + half * 0.45, y)], dark.to_rgba(), lw)?;
        }
        // box
        let r = Rect::new(centre - half, yq3.min(yq1 - 1.0), centre + half, yq1);
        c.fill_rect(r, g.colour.mix(0.35))?;
        c.stroke_rect(r, dark.to_rgba(), lw)?;
        // median
        let ym = frame.py(st.median);
        c.line(&[(centre - half, ym), (centre + half, ym)], AXIS.to_rgba(), lw * 1.6)?;
        if !many {
            late_points.push((drawn_points.len(), radius, fill, outline));
        }
        drawn_points.push(at);
    }
    // profiles: participant i's points joined in the order of the categories,
    // over the boxes and under the points
    if profiles {
        let mut by_category: Vec<usize> = (0..groups.len()).collect();
        by_category.sort_by_key(|&k| groups[k].category);
        let n = drawn_points.first().map_or(0, Vec::len);
        let paths = (0..n).map(|i| by_category.iter().map(|&k| drawn_points[k][i]).collect::<Vec<(f64, f64)>>());
        for path in paths {
            c.line(&path, PROFILE.mix(0.45), (0.5 * lw).max(1.0))?;
        }
    }
    for (k, radius, fill, outline) in late_points {
        for &(x, y) in &drawn_points[k] {
            c.dot(x, y, radius, fill, outline)?;
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}

/// The colour of the participants' profile lines (a mid grey).
const PROFILE: RGBColor = RGBColor(0x60, 0x60, 0x60);

/// A darker shade of `c` for outlines (60 % of each channel).
pub(crate) fn darken(c: RGBColor) -> RGBColor {
    RGBColor((c.0 as f64 * 0.6) as u8, (c.1 as f64 * 0.6) as u8, (c.2 as f64 * 0.6) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_r_type7() {
        // R: quantile(c(7, 1, 3, 9, 4, 12), type = 7) -> 3.25 5.5 8.5
        let st = box_stats(&[7.0, 1.0, 3.0, 9.0, 4.0, 12.0]).unwrap();
        assert!((st.q1 - 3.25).abs() < 1e-12);
        assert!((st.median - 5.5).abs() < 1e-12);
        assert!((st.q3 - 8.5).abs() < 1e-12);
        assert_eq!(st.whisker_low, 1.0);
        assert_eq!(st.whisker_high, 12.0);
    }

    #[test]
    fn tukey_whiskers_exclude_outliers() {
        // upper fence 4.75 + 1.5 * 2.5 = 8.5, so 40 is beyond the whisker
        let st = box_stats(&[1.0, 2.0, 3.0, 4.0, 5.0, 40.0]).unwrap();
        // R: quantile(c(1,2,3,4,5,40)) -> 25% 2.25, 75% 4.75
        assert!((st.q1 - 2.25).abs() < 1e-12);
        assert!((st.q3 - 4.75).abs() < 1e-12);
        assert_eq!(st.whisker_high, 5.0);
        assert_eq!(st.max, 40.0);
    }
}
