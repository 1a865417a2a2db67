//! The emotion study's figures (`figures/emotion/`): the learning curves of
//! figures 5, 6 and 8 (each of the five statistics over periods or event
//! intervals, one line per controller with its 95 % t ribbon) and the arena
//! with the traced trial's trajectory (figures 2 and 7).

use std::path::Path;

use plotters::prelude::*;

use super::config::EmotionModel;
use super::labels;
use super::tables::{CurveRow, TABLE1_METRICS};
use crate::error::{StudyError, StudyResult};
use crate::report::plots::style::{condition_colour, ensure_fonts, FONT_FAMILY};
use crate::report::plots::PlotError;

fn plot_err<E: std::fmt::Display>(e: E) -> StudyError {
    StudyError::from(PlotError::Drawing(e.to_string()))
}

/// The range a statistic can take, as the model declares it
/// ([`labels::scale`]): reinforcement in −1 … 1, energy a level in 0 … 1,
/// collisions and events shares of steps in per cent. A t interval over a
/// few trials can reach past it; the ribbons are clipped to it
/// (tables/learning_curves.csv keeps the interval as computed).
fn bounds(metric: &str) -> Option<(f64, f64)> {
    labels::scale(metric)
}

/// Draws the figures into `dir` (created).
pub fn draw(
    model: &EmotionModel,
    levels: &[String],
    curves: &[CurveRow],
    trace: Option<&polars::prelude::DataFrame>,
    dir: &Path,
) -> StudyResult<()> {
    ensure_fonts()?;
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    learning_curves(levels, curves, &dir.join("learning_curves.png"))?;
    arena(model, trace, &dir.join("arena.png"))
}

fn learning_curves(levels: &[String], curves: &[CurveRow], path: &Path) -> StudyResult<()> {
    let root = BitMapBackend::new(path, (1500, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let kind = curves.first().map_or("period", |c| c.x_kind);
    let panels = root.split_evenly((2, 3));
    for (metric, panel) in TABLE1_METRICS.iter().zip(panels.iter()) {
        let rows: Vec<&CurveRow> = curves.iter().filter(|c| c.metric == *metric).collect();
        if rows.is_empty() {
            continue;
        }
        let x_max = rows.iter().map(|r| r.x).max().unwrap_or(1) as f64;
        let clip = |v: f64| bounds(metric).map_or(v, |(lo, hi)| v.clamp(lo, hi));
        let lo = rows.iter().map(|r| clip(r.ci_low)).fold(f64::INFINITY, f64::min);
        let hi = rows.iter().map(|r| clip(r.ci_high)).fold(f64::NEG_INFINITY, f64::max);
        let pad = ((hi - lo) * 0.05).max(1e-3);
        let mut chart = ChartBuilder::on(panel)
            .caption(labels::short(metric), (FONT_FAMILY, 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(72)
            .build_cartesian_2d(0.5..x_max + 0.5, lo - pad..hi + pad)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(if kind == "period" { "period (steps / period length)" } else { "interval of events" })
            .y_desc(labels::label(metric).map_or_else(String::new, |l| l.unit))
            .label_style((FONT_FAMILY, 14))
            .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
            .draw()
            .map_err(plot_err)?;
        for (i, level) in levels.iter().enumerate() {
            let pts: Vec<&&CurveRow> = rows.iter().filter(|r| &r.controller == level).collect();
            if pts.is_empty() {
                continue;
            }
            let colour = condition_colour(i);
            let mut ribbon: Vec<(f64, f64)> = pts.iter().map(|r| (r.x as f64, clip(r.ci_high))).collect();
            ribbon.extend(pts.iter().rev().map(|r| (r.x as f64, clip(r.ci_low))));
            chart.draw_series(std::iter::once(Polygon::new(ribbon, colour.mix(0.2).filled()))).map_err(plot_err)?;
            chart
                .draw_series(LineSeries::new(pts.iter().map(|r| (r.x as f64, r.mean)), colour.stroke_width(2)))
                .map_err(plot_err)?
                .label(level.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
        }
        if *metric == "reinforcement" {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(RGBColor(0xBB, 0xBB, 0xBB))
                .label_font((FONT_FAMILY, 14))
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(plot_err)?;
        }
    }
    root.present().map_err(plot_err)
}

fn arena(model: &EmotionModel, trace: Option<&polars::prelude::DataFrame>, path: &Path) -> StudyResult<()> {
    let a = &model.arena;
    let [w, h] = a.size_mm;
    let side = 900u32;
    let height = ((side as f64) * h / w).round().clamp(200.0, 2000.0) as u32;
    let root = BitMapBackend::new(path, (side, height + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Arena and the traced trial's trajectory", (FONT_FAMILY, 20))
        .margin(10)
        .build_cartesian_2d(0.0..w, 0.0..h)
        .map_err(plot_err)?;
    if let Some(t) = trace {
        let col = |name: &str| -> Vec<f64> {
            t.column(name)
                .ok()
                .and_then(|c| c.f64().ok().map(|v| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect()))
                .unwrap_or_default()
        };
        let (xs, ys) = (col("x"), col("y"));
        let pts: Vec<(f64, f64)> = xs.into_iter().zip(ys).filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        chart.draw_series(LineSeries::new(pts, condition_colour(1).mix(0.6).stroke_width(1))).map_err(plot_err)?;
    }
    let wall = BLACK.stroke_width(4);
    let outer = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)];
    chart.draw_series(std::iter::once(PathElement::new(outer.to_vec(), wall))).map_err(plot_err)?;
    for s in &a.walls {
        chart
            .draw_series(std::iter::once(PathElement::new(vec![(s[0], s[1]), (s[2], s[3])], wall)))
            .map_err(plot_err)?;
    }
    let px_per_mm = side as f64 / w;
    for l in &a.lamps {
        let ring = (a.ring_radius_mm * px_per_mm).round().max(2.0) as i32;
        chart
            .draw_series(std::iter::once(Circle::new((l[0], l[1]), ring, RGBColor(0xA0, 0x52, 0x2D).filled())))
            .map_err(plot_err)?;
        chart
            .draw_series(std::iter::once(Circle::new(
                (l[0], l[1]),
                (ring / 3).max(2),
                RGBColor(0xFF, 0xD7, 0x00).filled(),
            )))
            .map_err(plot_err)?;
    }
    root.present().map_err(plot_err)
}
