//! Kaplan–Meier curves: per group the step function of the estimated
//! survival Ŝ(t) from (0, 1), its pointwise confidence band as a light
//! stepped ribbon, a tick (+) at each censoring time, and the number at risk
//! at the x-axis ticks in the legend. The y axis is the probability 0–1.

use std::path::Path;

use plotters::style::Color;
use serde::{Deserialize, Serialize};

use super::canvas::{palette_order, AxisKind, Canvas, Frame, FrameSpec, LegendEntry, Linear, Mark};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::Labels;

/// One group's curve, at its distinct times (in increasing order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KmCurve {
    /// The group (a condition of the style, which fixes its colour).
    pub label: String,
    /// The distinct times.
    pub time: Vec<f64>,
    /// At risk just before each time.
    pub n_risk: Vec<usize>,
    /// Censored at each time.
    pub censored: Vec<usize>,
    /// Ŝ at each time.
    pub survival: Vec<f64>,
    /// Lower limit at each time (`None`: undefined; the band ends there).
    pub lower: Vec<Option<f64>>,
    /// Upper limit at each time.
    pub upper: Vec<Option<f64>>,
}

/// Input of [`km_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KmPlot {
    /// Title and axis labels.
    pub labels: Labels,
    /// The curves.
    pub curves: Vec<KmCurve>,
    /// What the band shows, e.g. "95 % CI (log)"; shown in the legend.
    pub band_label: String,
}

/// The at-risk count of `curve` at time `t`: those with time ≥ t.
fn at_risk(curve: &KmCurve, t: f64) -> usize {
    curve.time.iter().position(|x| *x >= t).map_or(0, |i| curve.n_risk[i])
}

/// The steps of a right-continuous function from (0, `start`) through
/// (tᵢ, vᵢ), up to the first missing value.
fn steps(time: &[f64], values: impl Iterator<Item = Option<f64>>, start: f64) -> Vec<(f64, f64)> {
    let mut pts = vec![(0.0, start)];
    let mut prev = start;
    for (t, v) in time.iter().zip(values) {
        pts.push((*t, prev));
        let Some(v) = v else { return pts };
        pts.push((*t, v));
        prev = v;
    }
    pts
}

/// Writes the figure (see the module documentation).
pub fn km_plot(path: &Path, style: &FigureStyle, fig: &KmPlot) -> Result<(), PlotError> {
    check_non_empty(fig.curves.len(), || "curves".into())?;
    let mut t_max = 0.0f64;
    for c in &fig.curves {
        let what = || format!("curve {:?}", c.label);
        check_non_empty(c.time.len(), what)?;
        for n in [c.n_risk.len(), c.censored.len(), c.survival.len(), c.lower.len(), c.upper.len()] {
            check_len(c.time.len(), n, what)?;
        }
        check_finite(&c.time, what)?;
        check_finite(&c.survival, what)?;
        if c.time.iter().any(|t| *t < 0.0) || c.survival.iter().any(|s| !(0.0..=1.0).contains(s)) {
            return Err(PlotError::InvalidArgument(format!("{}: times must be ≥ 0 and Ŝ in [0, 1]", what())));
        }
        t_max = t_max.max(c.time[c.time.len() - 1]);
    }
    let x_axis = Linear::fixed(0.0, if t_max > 0.0 { t_max } else { 1.0 }, false);
    let labels: Vec<&str> = fig.curves.iter().map(|c| c.label.as_str()).collect();
    let order = palette_order(style, &labels)?;
    let c = Canvas::new(path, style)?;
    let ticks: Vec<String> = x_axis.labels();
    let mut legend = Vec::new();
    for &i in &order {
        let curve = &fig.curves[i];
        let risk: Vec<String> = x_axis.ticks.iter().map(|t| at_risk(curve, *t).to_string()).collect();
        legend.push(LegendEntry {
            label: format!("{} (at risk: {})", curve.label, risk.join(" · ")),
            colour: style.colour(&curve.label)?,
            mark: Mark::LineRibbon,
        });
    }
    let grey = plotters::style::RGBColor(0x55, 0x55, 0x55);
    legend.push(LegendEntry { label: format!("at risk at t = {}", ticks.join(" · ")), colour: grey, mark: Mark::Dot });
    if !fig.band_label.trim().is_empty() {
        legend.push(LegendEntry { label: fig.band_label.clone(), colour: grey, mark: Mark::DashedRibbon });
    }
    legend.push(LegendEntry { label: "+ censored".into(), colour: grey, mark: Mark::Dot });
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Linear(x_axis.clone()),
            y: AxisKind::Linear(Linear::fixed(0.0, 1.0, false)),
            legend,
            right_reserve: 0.0,
            x_grid: false,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    let lw = (0.7 * s.line).max(2.0);
    let to_px =
        |pts: &[(f64, f64)]| -> Vec<(f64, f64)> { pts.iter().map(|(x, y)| (frame.px(*x), frame.py(*y))).collect() };
    for &i in &order {
        let curve = &fig.curves[i];
        let colour = style.colour(&curve.label)?;
        let upper = steps(&curve.time, curve.upper.iter().copied(), 1.0);
        let lower = steps(&curve.time, curve.lower.iter().copied(), 1.0);
        let n = upper.len().min(lower.len());
        if n >= 2 {
            let mut band = upper[..n].to_vec();
            band.extend(lower[..n].iter().rev());
            c.polygon(&to_px(&band), colour.mix(0.14))?;
        }
    }
    for &i in &order {
        let curve = &fig.curves[i];
        let colour = style.colour(&curve.label)?;
        let line = steps(&curve.time, curve.survival.iter().map(|s| Some(*s)), 1.0);
        c.line(&to_px(&line), colour.to_rgba(), lw)?;
        let half = 0.35 * s.tick;
        for ((t, cens), surv) in curve.time.iter().zip(&curve.censored).zip(&curve.survival) {
            if *cens > 0 {
                let (px, py) = (frame.px(*t), frame.py(*surv));
                c.line(&[(px, py - half), (px, py + half)], colour.to_rgba(), lw * 0.8)?;
                c.line(&[(px - half, py), (px + half, py)], colour.to_rgba(), lw * 0.8)?;
            }
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_and_risk() {
        let pts = steps(&[1.0, 3.0], [Some(0.5), None].into_iter(), 1.0);
        assert_eq!(pts, [(0.0, 1.0), (1.0, 1.0), (1.0, 0.5), (3.0, 0.5)]);
        let c = KmCurve {
            label: "a".into(),
            time: vec![1.0, 3.0],
            n_risk: vec![4, 2],
            censored: vec![1, 0],
            survival: vec![0.75, 0.375],
            lower: vec![None; 2],
            upper: vec![None; 2],
        };
        assert_eq!((at_risk(&c, 0.0), at_risk(&c, 2.0), at_risk(&c, 4.0)), (4, 2, 0));
    }
}
