//! Scatter plot coloured by condition, with the least-squares line and the
//! 95 % confidence band of the mean response, and a text annotation (e.g.
//! the correlation coefficients) placed in the emptiest corner. A condition
//! with more than [`sample::MAX_POINTS`] points draws a fixed random
//! subsample of them (see [`sample`]) and the annotation says so; the axes
//! cover every point.
//!
//! Stands for handover fig. 7 (mean performance rate vs stability), fig. 19
//! (stability vs strategy changes) and fig. 20 (entropy vs Q-gap). The caller
//! computes the fit and band, e.g. `ŷ(x) ± t(0.975, n − 2) · s · √(1/n + (x − x̄)² / Sxx)`
//! on a grid of x values; this module only draws them.

use std::path::Path;

use plotters::style::{Color, RGBColor, WHITE};
use serde::{Deserialize, Serialize};

use super::box_plot::darken;
use super::canvas::{
    palette_order, AxisKind, Canvas, Frame, FrameSpec, HAlign, LegendEntry, Linear, Mark, Rect, VAlign, LEGEND_BORDER,
    TEXT,
};
use super::error::{check_finite, check_non_empty, PlotError};
use super::sample;
use super::style::FigureStyle;
use super::Labels;

/// One observation (e.g. one participant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScatterPoint {
    /// The condition (sets the colour).
    pub condition: String,
    /// Horizontal value.
    pub x: f64,
    /// Vertical value.
    pub y: f64,
}

/// The fitted line and its confidence band at one x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandSample {
    /// Position on the x axis.
    pub x: f64,
    /// Fitted value `ŷ(x)`.
    pub fit: f64,
    /// Lower bound of the 95 % CI of the mean at x.
    pub lower: f64,
    /// Upper bound of the 95 % CI of the mean at x.
    pub upper: f64,
}

/// Input of [`scatter_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScatterPlot {
    /// Title and axis labels.
    pub labels: Labels,
    /// The observations.
    pub points: Vec<ScatterPoint>,
    /// Fit and band samples (any order; sorted by x). May be empty when no fit
    /// is to be drawn.
    pub band: Vec<BandSample>,
    /// Text for a corner of the plot, e.g. `"r = 0.72, ρ = 0.73"`; lines are
    /// separated by `\n`. Empty: no annotation.
    pub annotation: String,
    /// Legend text for the fit, e.g. `"Least-squares fit, 95 % CI"`.
    pub fit_label: String,
}

/// Writes the scatter plot: band (grey, translucent), dashed fit line, points
/// coloured by condition (legend at the right, conditions in the style's
/// order; at most [`sample::MAX_POINTS`] per condition), and the annotation
/// in whichever plot corner covers the fewest points and band samples.
///
/// Stands for handover figs. 7, 19, 20. From a run: one point per participant
/// from the participant table; the band from the regression of y on x.
pub fn scatter_plot(path: &Path, style: &FigureStyle, fig: &ScatterPlot) -> Result<(), PlotError> {
    check_non_empty(fig.points.len(), || "points".into())?;
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut conditions: Vec<&str> = Vec::new();
    for (i, p) in fig.points.iter().enumerate() {
        check_finite(&[p.x, p.y], || format!("point {i} (x, y)"))?;
        style.palette().index(&p.condition)?;
        if !conditions.contains(&p.condition.as_str()) {
            conditions.push(&p.condition);
        }
        xlo = xlo.min(p.x);
        xhi = xhi.max(p.x);
        ylo = ylo.min(p.y);
        yhi = yhi.max(p.y);
    }
    let mut band = fig.band.clone();
    for (i, b) in band.iter().enumerate() {
        check_finite(&[b.x, b.fit, b.lower, b.upper], || format!("band sample {i} (x, fit, lower, upper)"))?;
        if b.lower > b.upper {
            return Err(PlotError::InvalidArgument(format!(
                "band sample {i}: lower {} exceeds upper {}",
                b.lower, b.upper
            )));
        }
        xlo = xlo.min(b.x);
        xhi = xhi.max(b.x);
        ylo = ylo.min(b.lower.min(b.fit));
        yhi = yhi.max(b.upper.max(b.fit));
    }
    band.sort_by(|a, b| a.x.total_cmp(&b.x));
    let order = palette_order(style, &conditions)?;

    let c = Canvas::new(path, style)?;
    let mut legend = Vec::new();
    for &i in &order {
        legend.push(LegendEntry {
            label: conditions[i].to_string(),
            colour: style.colour(conditions[i])?,
            mark: Mark::Dot,
        });
    }
    if !band.is_empty() && !fig.fit_label.trim().is_empty() {
        legend.push(LegendEntry { label: fig.fit_label.clone(), colour: FIT, mark: Mark::DashedRibbon });
    }
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Linear(Linear::from_data(xlo, xhi, 0.05, false)),
            y: AxisKind::Linear(Linear::from_data(ylo, yhi, 0.06, false)),
            legend,
            right_reserve: 0.0,
            x_grid: true,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    let (shown, note) = drawn_points(&fig.points, &conditions);
    // few points are drawn over the band; a subsample of many is a cloud of
    // small translucent dots under it, so that the fit stays visible
    let many = note.is_some();
    let fit = |c: &Canvas| -> Result<(), PlotError> {
        if band.len() >= 2 {
            let mut poly: Vec<(f64, f64)> = band.iter().map(|b| (frame.px(b.x), frame.py(b.upper))).collect();
            poly.extend(band.iter().rev().map(|b| (frame.px(b.x), frame.py(b.lower))));
            c.polygon(&poly, FIT.mix(0.18))?;
            let line: Vec<(f64, f64)> = band.iter().map(|b| (frame.px(b.x), frame.py(b.fit))).collect();
            c.dashed(&line, FIT.to_rgba(), s.line * 0.9, 6.0 * s.line, 3.5 * s.line)?;
        }
        Ok(())
    };
    if !many {
        fit(&c)?;
    }
    let radius = if many { (0.15 * s.tick).max(2.0) } else { (0.3 * s.tick).max(4.0) };
    let mut marks: Vec<(f64, f64)> = Vec::with_capacity(shown.len());
    for p in shown.iter().map(|&i| &fig.points[i]) {
        let colour = style.colour(&p.condition)?;
        let (x, y) = (frame.px(p.x), frame.py(p.y));
        if many {
            c.dot(x, y, radius, colour.mix(0.35), None)?;
        } else {
            c.dot(x, y, radius, colour.mix(0.85), Some((darken(colour).to_rgba(), 1.5 * style.scale())))?;
        }
        marks.push((x, y));
    }
    if many {
        fit(&c)?;
    }
    // the band, resampled densely so that sparse samples still mark its area
    let mut band_px: Vec<(f64, f64, f64)> = Vec::new();
    for w in band.windows(2) {
        for k in 0..50 {
            let f = k as f64 / 50.0;
            let lerp = |a: f64, b: f64| a + f * (b - a);
            band_px.push((
                frame.px(lerp(w[0].x, w[1].x)),
                frame.py(lerp(w[0].upper, w[1].upper)),
                frame.py(lerp(w[0].lower, w[1].lower)),
            ));
        }
    }
    if let Some(b) = band.last() {
        band_px.push((frame.px(b.x), frame.py(b.upper), frame.py(b.lower)));
    }
    let annotation = match note {
        Some(note) if fig.annotation.trim().is_empty() => note,
        Some(note) => format!("{}\n{note}", fig.annotation),
        None => fig.annotation.clone(),
    };
    if !annotation.trim().is_empty() {
        let lines: Vec<String> = annotation.split('\n').map(str::to_string).collect();
        let size = s.note;
        let inner = 0.4 * size;
        let w = c.lines_width(&lines, size, false)? + 2.0 * inner;
        let h = Canvas::lines_height(lines.len(), size) + 2.0 * inner;
        let r = corner_box(&frame.plot, w, h, 0.6 * s.pad, &marks, radius, &band_px);
        c.fill_rect(r, WHITE.mix(0.85))?;
        c.stroke_rect(r, LEGEND_BORDER.to_rgba(), 1.0)?;
        c.text(&lines, size, false, &TEXT, r.l + inner, r.t + inner, HAlign::Left, VAlign::Top)?;
    }
    frame.draw_axes(&c)?;
    c.finish()
}

/// The indices of the points drawn, in input order (per condition the
/// positions [`sample::drawn`] picks among that condition's points), and the
/// note saying how many are drawn when not all are.
fn drawn_points(points: &[ScatterPoint], conditions: &[&str]) -> (Vec<usize>, Option<String>) {
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); conditions.len()];
    for (i, p) in points.iter().enumerate() {
        if let Some(k) = conditions.iter().position(|c| *c == p.condition) {
            members[k].push(i);
        }
    }
    let sizes: Vec<usize> = members.iter().map(Vec::len).collect();
    let Some(note) = sample::note(&sizes, "condition") else { return ((0..points.len()).collect(), None) };
    let mut shown: Vec<usize> =
        members.iter().flat_map(|m| sample::drawn(m.len()).into_iter().map(|p| m[p]).collect::<Vec<_>>()).collect();
    shown.sort_unstable();
    (shown, Some(note))
}

/// Colour of the fit line and band.
const FIT: RGBColor = RGBColor(0x40, 0x40, 0x40);

/// The corner rectangle of size `w × h` (inset by `inset`) that overlaps the
/// fewest marks and band samples; ties go to upper left, upper right, lower
/// right, lower left in that order.
pub(crate) fn corner_box(
    plot: &Rect,
    w: f64,
    h: f64,
    inset: f64,
    marks: &[(f64, f64)],
    radius: f64,
    band: &[(f64, f64, f64)],
) -> Rect {
    let candidates = [
        Rect::new(plot.l + inset, plot.t + inset, plot.l + inset + w, plot.t + inset + h),
        Rect::new(plot.r - inset - w, plot.t + inset, plot.r - inset, plot.t + inset + h),
        Rect::new(plot.r - inset - w, plot.b - inset - h, plot.r - inset, plot.b - inset),
        Rect::new(plot.l + inset, plot.b - inset - h, plot.l + inset + w, plot.b - inset),
    ];
    let mut best = candidates[0];
    let mut best_score = usize::MAX;
    for cand in candidates {
        let grown = Rect::new(cand.l - radius, cand.t - radius, cand.r + radius, cand.b + radius);
        let mut score = marks.iter().filter(|&&(x, y)| grown.contains_point(x, y)).count() * 4;
        score += band
            .iter()
            .filter(|&&(x, top, bottom)| x >= cand.l && x <= cand.r && top <= cand.b && bottom >= cand.t)
            .count();
        if score < best_score {
            best_score = score;
            best = cand;
        }
    }
    best
}
