//! Grouped bar charts: categories along the x axis, one bar per condition in
//! each category.
//!
//! - [`share_bars`]: share of answers (in %) per answer category and
//!   condition, each bar labelled with its share — transparency fig. 1
//!   (confidence that the robot learned) and fig. 2a (expectation after the
//!   feedback).
//! - [`mean_bars`]: mean per category and condition with its confidence
//!   interval as an error bar — transparency fig. 2b (how well the robot met
//!   expectations) and fig. 3 (reward given to the robot).

use std::path::Path;

use plotters::style::{Color, RGBColor};
use serde::{Deserialize, Serialize};

use super::box_plot::darken;
use super::canvas::{
    fmt_num, palette_order, AxisKind, Canvas, Frame, FrameSpec, HAlign, LegendEntry, Linear, Mark, Rect, VAlign, AXIS,
    TEXT,
};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::{Labels, Series};

/// Input of [`share_bars`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShareBars {
    /// Title and axis labels (y e.g. "Share of participants (%)").
    pub labels: Labels,
    /// Answer categories along the x axis, e.g. `["Yes", "Unsure", "No"]`.
    pub categories: Vec<String>,
    /// Per condition, the share in percent (0–100) of each category, in the
    /// order of `categories`.
    pub series: Vec<Series>,
}

/// A mean with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanCi {
    /// The mean (bar height).
    pub mean: f64,
    /// Lower end of the interval.
    pub ci_low: f64,
    /// Upper end of the interval.
    pub ci_high: f64,
}

/// One condition's means per category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanCiSeries {
    /// The condition.
    pub label: String,
    /// One mean and interval per category, in the order of the categories.
    pub values: Vec<MeanCi>,
}

/// Input of [`mean_bars`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanBars {
    /// Title and axis labels (y: the measure with its scale).
    pub labels: Labels,
    /// Categories along the x axis (e.g. the questionnaire items); one
    /// category is fine.
    pub categories: Vec<String>,
    /// One series per condition.
    pub series: Vec<MeanCiSeries>,
    /// What the error bars show, e.g. `"Error bars: 95 % CI"`; shown in the
    /// legend.
    pub error_label: String,
    /// Value the bars grow from: 0 for most measures, the scale's lowest
    /// point (e.g. 1) for a rating scale without a zero.
    pub baseline: f64,
}

/// Writes grouped bars of answer shares: y from 0 to 100 % (or less when all
/// shares are small), each bar labelled with its rounded share.
///
/// Stands for transparency figs. 1 and 2a. From a run: per condition, count
/// the answers of each category and divide by the condition's number of
/// respondents (× 100).
pub fn share_bars(path: &Path, style: &FigureStyle, fig: &ShareBars) -> Result<(), PlotError> {
    check_non_empty(fig.categories.len(), || "categories".into())?;
    check_non_empty(fig.series.len(), || "series".into())?;
    let mut max: f64 = 0.0;
    for s in &fig.series {
        check_len(fig.categories.len(), s.values.len(), || format!("shares of condition {:?}", s.label))?;
        check_finite(&s.values, || format!("shares of condition {:?}", s.label))?;
        if let Some(v) = s.values.iter().find(|v| !(0.0..=100.0).contains(*v)) {
            return Err(PlotError::InvalidArgument(format!(
                "share {v} of condition {:?} lies outside 0–100 %",
                s.label
            )));
        }
        max = s.values.iter().fold(max, |m, &v| m.max(v));
    }
    let top = ((max + 12.0) / 10.0).ceil() * 10.0;
    let mut y_axis = Linear::fixed(0.0, top.clamp(10.0, 110.0), false);
    y_axis.ticks.retain(|&t| t <= 100.0 + 1e-9);
    let bars: Vec<Vec<Bar>> = fig
        .series
        .iter()
        .map(|s| {
            s.values
                .iter()
                .map(|&v| Bar { value: v, interval: None, label: Some(format!("{} %", fmt_num(v, 0))) })
                .collect()
        })
        .collect();
    let conditions: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    draw_grouped(path, style, &fig.labels, &fig.categories, &conditions, bars, y_axis, 0.0, None)
}

/// Writes grouped bars of means with confidence-interval error bars. Bars
/// grow from `baseline` (means below it go down); the y axis covers the
/// baseline and every interval.
///
/// Stands for transparency figs. 2b and 3. From a run: per condition and
/// item, mean and t-based 95 % CI of the ratings.
pub fn mean_bars(path: &Path, style: &FigureStyle, fig: &MeanBars) -> Result<(), PlotError> {
    check_non_empty(fig.categories.len(), || "categories".into())?;
    check_non_empty(fig.series.len(), || "series".into())?;
    check_finite(&[fig.baseline], || "baseline".into())?;
    let base = fig.baseline;
    let (mut lo, mut hi) = (base, base);
    for s in &fig.series {
        check_len(fig.categories.len(), s.values.len(), || format!("means of condition {:?}", s.label))?;
        for (k, m) in s.values.iter().enumerate() {
            check_finite(&[m.mean, m.ci_low, m.ci_high], || {
                format!("condition {:?}, category {k} (mean, ci_low, ci_high)", s.label)
            })?;
            if m.ci_low > m.ci_high {
                return Err(PlotError::InvalidArgument(format!(
                    "condition {:?}, category {k}: ci_low {} exceeds ci_high {}",
                    s.label, m.ci_low, m.ci_high
                )));
            }
            lo = lo.min(m.ci_low).min(m.mean);
            hi = hi.max(m.ci_high).max(m.mean);
        }
    }
    let span = hi - lo;
    let y_axis = Linear::fixed(
        if lo < base { lo - 0.06 * span } else { base },
        if hi > base { hi + 0.06 * span } else { base },
        false,
    );
    let bars: Vec<Vec<Bar>> = fig
        .series
        .iter()
        .map(|s| {
            s.values.iter().map(|m| Bar { value: m.mean, interval: Some((m.ci_low, m.ci_high)), label: None }).collect()
        })
        .collect();
    let error = if fig.error_label.trim().is_empty() { None } else { Some(fig.error_label.as_str()) };
    let conditions: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    draw_grouped(path, style, &fig.labels, &fig.categories, &conditions, bars, y_axis, base, error)
}

/// One bar.
struct Bar {
    value: f64,
    interval: Option<(f64, f64)>,
    label: Option<String>,
}

#[allow(clippy::too_many_arguments)]
fn draw_grouped(
    path: &Path,
    style: &FigureStyle,
    labels: &Labels,
    categories: &[String],
    conditions: &[&str],
    bars: Vec<Vec<Bar>>,
    y_axis: Linear,
    baseline: f64,
    error_label: Option<&str>,
) -> Result<(), PlotError> {
    let order = palette_order(style, conditions)?;
    let c = Canvas::new(path, style)?;
    let mut legend = Vec::new();
    for &i in &order {
        legend.push(LegendEntry {
            label: conditions[i].to_string(),
            colour: style.colour(conditions[i])?,
            mark: Mark::Square,
        });
    }
    if let Some(e) = error_label {
        legend.push(LegendEntry { label: e.to_string(), colour: AXIS, mark: Mark::ErrorBar });
    }
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &labels.title,
            x_title: &labels.x,
            y_title: &labels.y,
            x: AxisKind::Categories(categories.to_vec()),
            y: AxisKind::Linear(y_axis),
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
    let k = order.len() as f64;
    let group_w = (0.8 * slot).min(k * 240.0 * style.scale());
    let bar_w = group_w / k;
    let y0 = frame.py(baseline);
    // value labels: the largest size at which every label fits its bar,
    // dropping the unit when needed, and no labels when even that fails
    let mut label_size = s.tick;
    let mut bars = bars;
    let widest = |bars: &[Vec<Bar>], size: f64| -> Result<f64, PlotError> {
        let mut w: f64 = 0.0;
        for b in bars.iter().flatten() {
            if let Some(l) = &b.label {
                w = w.max(c.text_width(l, size, false)?);
            }
        }
        Ok(w)
    };
    while label_size > s.min * 0.8 && widest(&bars, label_size)? > 0.95 * bar_w {
        label_size -= 1.0;
    }
    if widest(&bars, label_size)? > 0.95 * bar_w {
        for b in bars.iter_mut().flatten() {
            b.label = b.label.take().map(|l| l.trim_end_matches(" %").to_string());
        }
        if widest(&bars, label_size)? > 0.95 * bar_w {
            for b in bars.iter_mut().flatten() {
                b.label = None;
            }
        }
    }
    for (pos, &i) in order.iter().enumerate() {
        let colour = style.colour(conditions[i])?;
        let dark = darken(colour);
        for (cat, b) in bars[i].iter().enumerate() {
            let x_left = frame.px(cat as f64) - group_w / 2.0 + pos as f64 * bar_w;
            let yv = frame.py(b.value);
            let r = Rect::new(x_left + 0.06 * bar_w, yv.min(y0), x_left + 0.94 * bar_w, yv.max(y0));
            c.fill_rect(r, colour.mix(0.9))?;
            c.stroke_rect(r, dark.to_rgba(), 1.5 * style.scale())?;
            let xm = x_left + bar_w / 2.0;
            if let Some((lo, hi)) = b.interval {
                let (yl, yh) = (frame.py(lo), frame.py(hi));
                let w = (0.6 * s.line).max(2.0);
                let cap = (0.18 * bar_w).min(0.5 * s.tick);
                let ink = RGBColor(0x22, 0x22, 0x22).to_rgba();
                c.line(&[(xm, yl), (xm, yh)], ink, w)?;
                c.line(&[(xm - cap, yl), (xm + cap, yl)], ink, w)?;
                c.line(&[(xm - cap, yh), (xm + cap, yh)], ink, w)?;
            }
            if let Some(l) = &b.label {
                let gap = 0.25 * label_size;
                if b.value >= baseline {
                    c.text1(l, label_size, false, &TEXT, xm, yv - gap, HAlign::Center, VAlign::Bottom)?;
                } else {
                    c.text1(l, label_size, false, &TEXT, xm, yv + gap, HAlign::Center, VAlign::Top)?;
                }
            }
        }
    }
    // the baseline over the bars
    c.line(&[(frame.plot.l, y0), (frame.plot.r, y0)], AXIS.to_rgba(), (0.5 * s.line).max(1.0))?;
    frame.draw_axes(&c)?;
    c.finish()
}
