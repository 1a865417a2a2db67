//! Perceived-personality map: per condition one point at the mean of two
//! rating scales, with error bars on both axes, labelled with the condition.
//!
//! Stands for handover fig. 5 (perceived personality: patient–impatient score
//! against leader–follower score per robot personality). The caller passes
//! the means and the half-widths of the bars (e.g. the standard error or the
//! 95 % CI half-width) and says which in `error_label`.

use std::path::Path;

use plotters::style::{Color, RGBColor, WHITE};
use serde::{Deserialize, Serialize};

use super::box_plot::darken;
use super::canvas::{
    palette_order, AxisKind, Canvas, Frame, FrameSpec, HAlign, LegendEntry, Linear, Mark, Rect, VAlign,
};
use super::error::{check_finite, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::Labels;

/// One condition's mean ratings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PersonalityPoint {
    /// The condition.
    pub condition: String,
    /// Mean on the horizontal scale.
    pub x: f64,
    /// Mean on the vertical scale.
    pub y: f64,
    /// Half-width of the horizontal error bar (≥ 0).
    pub x_half_width: f64,
    /// Half-width of the vertical error bar (≥ 0).
    pub y_half_width: f64,
}

/// Input of [`personality_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PersonalityPlot {
    /// Title and axis labels (name each scale with its range, e.g.
    /// "Patient (−3) … impatient (+3)").
    pub labels: Labels,
    /// One point per condition.
    pub points: Vec<PersonalityPoint>,
    /// Axis range of the horizontal scale, e.g. `Some((-3.0, 3.0))`; widened if
    /// a bar reaches beyond it. `None`: fitted to the data.
    pub x_range: Option<(f64, f64)>,
    /// Axis range of the vertical scale.
    pub y_range: Option<(f64, f64)>,
    /// What the bars show, e.g. `"Error bars: ± 1 SE"`; shown in the legend.
    pub error_label: String,
}

/// Writes the perceived-personality map: dashed reference lines at 0 on both
/// scales (when inside the range), error bars in the condition's colour, a
/// large marker at the mean and the condition's name beside it, placed where
/// it overlaps no other label, marker or bar.
///
/// Stands for handover fig. 5. From a run: per condition, mean and SE (or CI
/// half-width) of the two perceived-personality scores across participants.
pub fn personality_plot(path: &Path, style: &FigureStyle, fig: &PersonalityPlot) -> Result<(), PlotError> {
    check_non_empty(fig.points.len(), || "points".into())?;
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ylo, mut yhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, p) in fig.points.iter().enumerate() {
        check_finite(&[p.x, p.y, p.x_half_width, p.y_half_width], || {
            format!("point {i} of condition {:?} (x, y, x_half_width, y_half_width)", p.condition)
        })?;
        if p.x_half_width < 0.0 || p.y_half_width < 0.0 {
            return Err(PlotError::InvalidArgument(format!(
                "condition {:?}: error-bar half-widths must not be negative",
                p.condition
            )));
        }
        xlo = xlo.min(p.x - p.x_half_width);
        xhi = xhi.max(p.x + p.x_half_width);
        ylo = ylo.min(p.y - p.y_half_width);
        yhi = yhi.max(p.y + p.y_half_width);
    }
    let axis = |range: Option<(f64, f64)>, lo: f64, hi: f64, what: &str| -> Result<Linear, PlotError> {
        match range {
            Some((a, b)) => {
                check_finite(&[a, b], || format!("{what} range"))?;
                if a >= b {
                    return Err(PlotError::InvalidArgument(format!("{what} range must have min < max")));
                }
                let (a, b) = (a.min(lo), b.max(hi));
                let pad = 0.04 * (b - a);
                let mut ax = Linear::fixed(a - pad, b + pad, false);
                ax.ticks.retain(|&t| t >= a - 1e-9 && t <= b + 1e-9);
                Ok(ax)
            }
            None => Ok(Linear::from_data(lo.min(0.0), hi.max(0.0), 0.12, false)),
        }
    };
    let x_axis = axis(fig.x_range, xlo, xhi, "x")?;
    let y_axis = axis(fig.y_range, ylo, yhi, "y")?;
    let conditions: Vec<&str> = fig.points.iter().map(|p| p.condition.as_str()).collect();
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
    if !fig.error_label.trim().is_empty() {
        legend.push(LegendEntry {
            label: fig.error_label.clone(),
            colour: RGBColor(0x55, 0x55, 0x55),
            mark: Mark::ErrorBar,
        });
    }
    let (x0_in, y0_in) = (x_axis.lo < 0.0 && x_axis.hi > 0.0, y_axis.lo < 0.0 && y_axis.hi > 0.0);
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Linear(x_axis),
            y: AxisKind::Linear(y_axis),
            legend,
            right_reserve: 0.0,
            x_grid: true,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    let p = frame.plot;
    let zero = RGBColor(0x77, 0x77, 0x77).to_rgba();
    if x0_in {
        let x = frame.px(0.0);
        c.dashed(&[(x, p.t), (x, p.b)], zero, 0.5 * s.line, 3.0 * s.line, 2.0 * s.line)?;
    }
    if y0_in {
        let y = frame.py(0.0);
        c.dashed(&[(p.l, y), (p.r, y)], zero, 0.5 * s.line, 3.0 * s.line, 2.0 * s.line)?;
    }

    let radius = 0.45 * s.tick;
    let cap = 0.35 * s.tick;
    let lw = (0.7 * s.line).max(2.0);
    // obstacles for label placement: markers and bars
    let mut obstacles: Vec<Rect> = Vec::new();
    for pt in &fig.points {
        let (x, y) = (frame.px(pt.x), frame.py(pt.y));
        let (xl, xr) = (frame.px(pt.x - pt.x_half_width), frame.px(pt.x + pt.x_half_width));
        let (yt, yb) = (frame.py(pt.y + pt.y_half_width), frame.py(pt.y - pt.y_half_width));
        obstacles.push(Rect::new(x - radius, y - radius, x + radius, y + radius));
        obstacles.push(Rect::new(xl, y - cap, xr, y + cap));
        obstacles.push(Rect::new(x - cap, yt, x + cap, yb));
    }
    for &i in &order {
        let pt = &fig.points[i];
        let colour = style.colour(&pt.condition)?;
        let dark = darken(colour);
        let (x, y) = (frame.px(pt.x), frame.py(pt.y));
        let (xl, xr) = (frame.px(pt.x - pt.x_half_width), frame.px(pt.x + pt.x_half_width));
        let (yt, yb) = (frame.py(pt.y + pt.y_half_width), frame.py(pt.y - pt.y_half_width));
        c.line(&[(xl, y), (xr, y)], colour.to_rgba(), lw)?;
        c.line(&[(x, yt), (x, yb)], colour.to_rgba(), lw)?;
        for xe in [xl, xr] {
            c.line(&[(xe, y - cap), (xe, y + cap)], colour.to_rgba(), lw)?;
        }
        for ye in [yt, yb] {
            c.line(&[(x - cap, ye), (x + cap, ye)], colour.to_rgba(), lw)?;
        }
        c.dot(x, y, radius, colour.mix(0.8), Some((dark.to_rgba(), 2.0 * style.scale())))?;
    }
    // labels after all marks, so none is painted over
    let mut placed: Vec<Rect> = Vec::new();
    for &i in &order {
        let pt = &fig.points[i];
        let colour = style.colour(&pt.condition)?;
        let (x, y) = (frame.px(pt.x), frame.py(pt.y));
        let size = s.legend;
        let w = c.text_width(&pt.condition, size, true)?;
        let h = Canvas::lines_height(1, size);
        let d = radius + 0.3 * size;
        // candidate boxes around the marker: NE, NW, SE, SW, E, W, N, S
        let candidates = [
            Rect::new(x + d, y - d - h, x + d + w, y - d),
            Rect::new(x - d - w, y - d - h, x - d, y - d),
            Rect::new(x + d, y + d, x + d + w, y + d + h),
            Rect::new(x - d - w, y + d, x - d, y + d + h),
            Rect::new(x + d + cap, y - h / 2.0, x + d + cap + w, y + h / 2.0),
            Rect::new(x - d - cap - w, y - h / 2.0, x - d - cap, y + h / 2.0),
            Rect::new(x - w / 2.0, y - d - cap - h, x + w / 2.0, y - d - cap),
            Rect::new(x - w / 2.0, y + d + cap, x + w / 2.0, y + d + cap + h),
        ];
        let mut best = candidates[0];
        let mut best_score = f64::INFINITY;
        for (k, cand) in candidates.iter().enumerate() {
            let mut score = k as f64 * 0.01;
            if !cand.inside(&p) {
                score += 1000.0;
            }
            score += 10.0 * placed.iter().filter(|r| r.intersects(cand)).count() as f64;
            score += obstacles.iter().filter(|r| r.intersects(cand)).count() as f64;
            if score < best_score {
                best_score = score;
                best = *cand;
            }
        }
        let halo = Rect::new(best.l - 4.0, best.t - 2.0, best.r + 4.0, best.b + 2.0);
        c.fill_rect(halo, WHITE.mix(0.75))?;
        c.text1(&pt.condition, size, true, &darken(colour), best.l, best.t, HAlign::Left, VAlign::Top)?;
        placed.push(best);
    }
    frame.draw_axes(&c)?;
    c.finish()
}
