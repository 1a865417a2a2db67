//! Counts of observed interaction patterns per condition as horizontal
//! grouped bars: pattern names down the y axis (room for long names), one
//! bar per condition, each labelled with its count.
//!
//! Stands for handover table V (and the full table VIII): how often "Human
//! takes object from robot with force", "Robot drops object", … occurred with
//! each robot personality.

use std::path::Path;

use plotters::style::Color;
use serde::{Deserialize, Serialize};

use super::box_plot::darken;
use super::canvas::{
    fmt_num, palette_order, AxisKind, Canvas, Frame, FrameSpec, HAlign, LegendEntry, Linear, Mark, Rect, VAlign, TEXT,
};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::{Labels, Series};

/// Input of [`pattern_counts`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PatternCounts {
    /// Title and axis labels (x: e.g. "Occurrences (count)", y: e.g.
    /// "Interaction pattern").
    pub labels: Labels,
    /// Pattern names, drawn top to bottom in this order.
    pub patterns: Vec<String>,
    /// Per condition, the count of each pattern (non-negative; whole numbers
    /// are printed without decimals).
    pub series: Vec<Series>,
}

/// Writes the interaction-pattern chart.
///
/// Stands for handover table V / VIII. From a run: count the coded pattern
/// events per condition and pattern.
pub fn pattern_counts(path: &Path, style: &FigureStyle, fig: &PatternCounts) -> Result<(), PlotError> {
    check_non_empty(fig.patterns.len(), || "patterns".into())?;
    check_non_empty(fig.series.len(), || "series".into())?;
    let mut max: f64 = 0.0;
    let mut whole = true;
    for s in &fig.series {
        check_len(fig.patterns.len(), s.values.len(), || format!("counts of condition {:?}", s.label))?;
        check_finite(&s.values, || format!("counts of condition {:?}", s.label))?;
        if let Some(v) = s.values.iter().find(|v| **v < 0.0) {
            return Err(PlotError::InvalidArgument(format!("count {v} of condition {:?} is negative", s.label)));
        }
        whole &= s.values.iter().all(|v| v.fract() == 0.0);
        max = s.values.iter().fold(max, |m, &v| m.max(v));
    }
    let conditions: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    let order = palette_order(style, &conditions)?;

    let c = Canvas::new(path, style)?;
    let s = c.sizes;
    let mut legend = Vec::new();
    for &i in &order {
        legend.push(LegendEntry {
            label: conditions[i].to_string(),
            colour: style.colour(conditions[i])?,
            mark: Mark::Square,
        });
    }
    let fmt = |v: f64| if whole { fmt_num(v, 0) } else { fmt_num(v, 1) };
    // room right of the longest bar for its count
    let widest = fmt(max);
    let label_w = c.text_width(&widest, s.tick, false)?;
    let top = if max > 0.0 { max } else { 1.0 };
    let frame0 = Frame::layout(&c, spec(fig, Linear::fixed(0.0, top * 1.05, whole), legend.clone()))?;
    // widen the range so the count label of the longest bar fits inside
    let px_per_unit = frame0.plot.width() / (top * 1.05);
    let extra = (label_w + 0.6 * s.tick) / px_per_unit.max(1e-9);
    let x_axis = Linear::fixed(0.0, top + extra, whole);
    let frame = Frame::layout(&c, spec(fig, x_axis, legend))?;
    frame.draw_grid(&c)?;

    let slot = frame.y_slot();
    let k = order.len() as f64;
    let group_h = (0.82 * slot).min(k * 90.0 * style.scale());
    let bar_h = group_h / k;
    let label_size = s.tick.min(0.9 * bar_h / 0.95).max(s.min * 0.8);
    let x0 = frame.px(0.0);
    for (pos, &i) in order.iter().enumerate() {
        let colour = style.colour(conditions[i])?;
        for (pat, &v) in fig.series[i].values.iter().enumerate() {
            let y_top = frame.py(pat as f64) - group_h / 2.0 + pos as f64 * bar_h;
            let xv = frame.px(v);
            let r = Rect::new(x0, y_top + 0.08 * bar_h, xv.max(x0 + 1.0), y_top + 0.92 * bar_h);
            c.fill_rect(r, colour.mix(0.9))?;
            c.stroke_rect(r, darken(colour).to_rgba(), 1.5 * style.scale())?;
            c.text1(
                &fmt(v),
                label_size,
                false,
                &TEXT,
                xv + 0.3 * s.tick,
                y_top + bar_h / 2.0,
                HAlign::Left,
                VAlign::Middle,
            )?;
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}

fn spec<'a>(fig: &'a PatternCounts, x_axis: Linear, legend: Vec<LegendEntry>) -> FrameSpec<'a> {
    FrameSpec {
        title: &fig.labels.title,
        x_title: &fig.labels.x,
        y_title: &fig.labels.y,
        x: AxisKind::Linear(x_axis),
        y: AxisKind::Categories(fig.patterns.clone()),
        legend,
        right_reserve: 0.0,
        x_grid: true,
        y_grid: false,
        axis_lines: true,
    }
}
