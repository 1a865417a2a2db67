//! Power curves: per test the estimated power against the cohort size, with
//! its confidence interval as a bar at every size and a dashed reference
//! line at the target power (conventionally 80 %).
//!
//! Stands for the figure of `study power` (no figure of the papers). The
//! caller passes per series the power estimates and interval limits (e.g.
//! Wilson 95 % intervals of the share of significant replications); this
//! module only draws them. Series take their colours from the style's
//! condition list, so pass a style built from the series labels; after
//! eight series the colours repeat and the lines are drawn dashed.

use std::path::Path;

use plotters::style::{Color, RGBColor, WHITE};
use serde::{Deserialize, Serialize};

use super::canvas::{palette_order, AxisKind, Canvas, Frame, FrameSpec, LegendEntry, Linear, Mark};
use super::error::{check_finite, check_non_empty, PlotError};
use super::style::{FigureStyle, OKABE_ITO};
use super::Labels;

/// The power of one test at one cohort size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerPoint {
    /// Cohort size (x position).
    pub n: f64,
    /// Estimated power, in [0, 1].
    pub power: f64,
    /// Lower limit of its interval, in [0, power].
    pub ci_low: f64,
    /// Upper limit of its interval, in [power, 1].
    pub ci_high: f64,
}

/// One test's power at each cohort size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PowerSeries {
    /// The test, e.g. `"stability"` (a label of the style's list).
    pub label: String,
    /// Points in any order (sorted by n); sizes must be distinct.
    pub points: Vec<PowerPoint>,
}

/// Input of [`power_curve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PowerCurve {
    /// Title and axis labels (x: e.g. "Participants (n)", y: "Power").
    pub labels: Labels,
    /// One series per test.
    pub series: Vec<PowerSeries>,
    /// The target power drawn as a dashed horizontal line, e.g. `Some(0.8)`.
    pub target: Option<f64>,
    /// Legend text of the target line, e.g. `"80 % power"`.
    pub target_label: String,
}

/// Colour of the target line.
const TARGET: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// Writes the power-curve figure: the y axis spans power 0 … 1, the x axis
/// the cohort sizes; per series (in the style's order) interval bars, the
/// power line and a marker per size (the line dashed for series beyond the
/// eighth colour); the target line dashed in grey; legend at the right.
///
/// Errors: no series, a series without points, a non-finite value, a power
/// or limit outside [0, 1] or an interval not containing its power, a size
/// listed twice, a label missing from the style, a target outside (0, 1).
pub fn power_curve(path: &Path, style: &FigureStyle, fig: &PowerCurve) -> Result<(), PlotError> {
    check_non_empty(fig.series.len(), || "series".into())?;
    if let Some(t) = fig.target {
        if !(t > 0.0 && t < 1.0) {
            return Err(PlotError::InvalidArgument(format!("target power {t} is not in (0, 1)")));
        }
    }
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut sorted: Vec<Vec<PowerPoint>> = Vec::with_capacity(fig.series.len());
    let mut all_integer = true;
    for s in &fig.series {
        check_non_empty(s.points.len(), || format!("points of series {:?}", s.label))?;
        for (i, p) in s.points.iter().enumerate() {
            check_finite(&[p.n, p.power, p.ci_low, p.ci_high], || {
                format!("point {i} of series {:?} (n, power, ci_low, ci_high)", s.label)
            })?;
            let in_unit = |v: f64| (0.0..=1.0).contains(&v);
            if !(in_unit(p.power) && in_unit(p.ci_low) && in_unit(p.ci_high))
                || p.ci_low > p.power
                || p.power > p.ci_high
            {
                return Err(PlotError::InvalidArgument(format!(
                    "series {:?}, n = {}: need 0 ≤ ci_low ≤ power ≤ ci_high ≤ 1, got {} ≤ {} ≤ {}",
                    s.label, p.n, p.ci_low, p.power, p.ci_high
                )));
            }
            all_integer &= p.n.fract() == 0.0;
            xlo = xlo.min(p.n);
            xhi = xhi.max(p.n);
        }
        let mut pts = s.points.clone();
        pts.sort_by(|a, b| a.n.total_cmp(&b.n));
        if let Some(w) = pts.windows(2).find(|w| w[0].n == w[1].n) {
            return Err(PlotError::InvalidArgument(format!("series {:?} lists n = {} twice", s.label, w[0].n)));
        }
        sorted.push(pts);
    }
    let labels: Vec<&str> = fig.series.iter().map(|s| s.label.as_str()).collect();
    let order = palette_order(style, &labels)?;
    let dashed = |label: &str| -> Result<bool, PlotError> { Ok(style.palette().index(label)? >= OKABE_ITO.len()) };

    let c = Canvas::new(path, style)?;
    let mut legend = Vec::new();
    for &i in &order {
        let label = &fig.series[i].label;
        let mark = if dashed(label)? { Mark::DashedRibbon } else { Mark::LineRibbon };
        legend.push(LegendEntry { label: label.clone(), colour: style.colour(label)?, mark });
    }
    if fig.target.is_some() && !fig.target_label.trim().is_empty() {
        legend.push(LegendEntry { label: fig.target_label.clone(), colour: TARGET, mark: Mark::DashedRibbon });
    }
    let mut y_axis = Linear::fixed(-0.03, 1.03, false);
    y_axis.ticks = vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0];
    y_axis.decimals = 1;
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Linear(Linear::from_data(xlo, xhi, 0.04, all_integer)),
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
    if let Some(t) = fig.target {
        let y = frame.py(t);
        c.dashed(&[(p.l, y), (p.r, y)], TARGET.to_rgba(), 0.7 * s.line, 4.0 * s.line, 2.5 * s.line)?;
    }
    // interval bars under the lines, nudged apart so that series sharing a
    // size stay readable
    let nudge = 0.35 * s.line;
    let mid = (order.len() as f64 - 1.0) / 2.0;
    for (rank, &i) in order.iter().enumerate() {
        let colour = style.colour(&fig.series[i].label)?;
        let dx = (rank as f64 - mid) * nudge;
        for pt in &sorted[i] {
            let x = frame.px(pt.n) + dx;
            c.line(&[(x, frame.py(pt.ci_low)), (x, frame.py(pt.ci_high))], colour.mix(0.55), (0.5 * s.line).max(1.0))?;
        }
    }
    for &i in &order {
        let label = &fig.series[i].label;
        let colour = style.colour(label)?;
        let line: Vec<(f64, f64)> = sorted[i].iter().map(|pt| (frame.px(pt.n), frame.py(pt.power))).collect();
        if line.len() >= 2 {
            if dashed(label)? {
                c.dashed(&line, colour.to_rgba(), s.line, 5.0 * s.line, 2.5 * s.line)?;
            } else {
                c.line(&line, colour.to_rgba(), s.line)?;
            }
        }
        for &(x, y) in &line {
            c.dot(x, y, 1.6 * s.line, colour.to_rgba(), Some((WHITE.to_rgba(), 0.5 * s.line)))?;
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(n: f64, power: f64) -> PowerPoint {
        PowerPoint { n, power, ci_low: (power - 0.05).max(0.0), ci_high: (power + 0.05).min(1.0) }
    }

    fn figure(series: Vec<PowerSeries>) -> PowerCurve {
        PowerCurve {
            labels: Labels::new("Power", "Participants (n)", "Power"),
            series,
            target: Some(0.8),
            target_label: "80 % power".into(),
        }
    }

    #[test]
    fn draws_many_series_and_rejects_bad_points() {
        let labels: Vec<String> = (0..10).map(|i| format!("metric {i}")).collect();
        let style = FigureStyle::new(&labels).expect("valid labels");
        let series = labels
            .iter()
            .enumerate()
            .map(|(i, l)| PowerSeries {
                label: l.clone(),
                points: [10.0, 20.0, 40.0].iter().map(|&n| point(n, (i as f64 * 0.01 + n / 50.0).min(1.0))).collect(),
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("study-power-curve-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        let path = dir.join("power.png");
        power_curve(&path, &style, &figure(series)).expect("draws");
        let bytes = std::fs::read(&path).expect("written");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");

        let one = |points| vec![PowerSeries { label: labels[0].clone(), points }];
        let bad = [
            one(vec![PowerPoint { n: 10.0, power: 1.2, ci_low: 0.9, ci_high: 1.0 }]),
            one(vec![PowerPoint { n: 10.0, power: 0.5, ci_low: 0.6, ci_high: 0.7 }]),
            one(vec![point(10.0, 0.5), point(10.0, 0.6)]),
            one(vec![point(f64::NAN, 0.5)]),
            one(Vec::new()),
            vec![PowerSeries { label: "unknown".into(), points: vec![point(10.0, 0.5)] }],
            Vec::new(),
        ];
        for series in bad {
            assert!(power_curve(&path, &style, &figure(series.clone())).is_err(), "{series:?}");
        }
        let mut wrong_target = figure(one(vec![point(10.0, 0.5)]));
        wrong_target.target = Some(1.0);
        assert!(power_curve(&path, &style, &wrong_target).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
