//! `figures/kitchen/latency_sweep.png`: the latency sweep's dose–response
//! ([`super::sweep`]), two panels over the population's median latency:
//! the mean misattributed share of a teacher's rewards and the share of
//! teachers whose agent reached a first goal, one line per cell, each point
//! with its confidence interval (t for the mean, Wilson for the share).

use std::path::Path;

use plotters::prelude::*;

use super::figures::plot_err;
use super::sweep::SweepSummaryRow;
use crate::error::{StudyError, StudyResult};
use crate::report::plots::style::{condition_colour, ensure_fonts, FONT_FAMILY};

/// One panel: `metric` of `rows` per cell against the latency.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[SweepSummaryRow],
    levels: &[String],
    metric: &str,
    title: &str,
    legend: SeriesLabelPosition,
) -> StudyResult<()>
where
    DB::ErrorType: 'static,
{
    let pts: Vec<&SweepSummaryRow> = rows.iter().filter(|r| r.metric == metric).collect();
    let x_max = pts.iter().map(|r| r.latency).fold(0.0f64, f64::max) * 1.08;
    let y_top = pts.iter().map(|r| r.ci_high.unwrap_or(r.mean)).fold(0.0f64, f64::max);
    let y_max = if y_top <= 1.0 { (y_top * 1.1).clamp(0.05, 1.0) } else { y_top * 1.1 };
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT_FAMILY, 19))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max.max(0.1), 0.0..y_max)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(super::labels::axis("latency"))
        .y_desc(super::labels::axis(metric))
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    // a small horizontal offset per cell keeps the intervals apart
    let step = x_max / 250.0;
    for (i, level) in levels.iter().enumerate() {
        let colour = condition_colour(i);
        let dx = (i as f64 - (levels.len() as f64 - 1.0) / 2.0) * step;
        let cell: Vec<&&SweepSummaryRow> = pts.iter().filter(|r| &r.condition == level).collect();
        if cell.is_empty() {
            continue;
        }
        for r in &cell {
            if let (Some(lo), Some(hi)) = (r.ci_low, r.ci_high) {
                let x = r.latency + dx;
                chart
                    .draw_series(std::iter::once(PathElement::new(vec![(x, lo), (x, hi)], colour.stroke_width(1))))
                    .map_err(plot_err)?;
            }
        }
        chart
            .draw_series(cell.iter().map(|r| Circle::new((r.latency + dx, r.mean), 4, colour.filled())))
            .map_err(plot_err)?;
        chart
            .draw_series(LineSeries::new(cell.iter().map(|r| (r.latency + dx, r.mean)), colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(level.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
    }
    super::figures::legend_at(&mut chart, legend)
}

/// Draws the figure of the sweep's summary `rows` (intervals at confidence
/// `conf`) into `path`.
pub fn draw(rows: &[SweepSummaryRow], levels: &[String], conf: f64, path: &Path) -> StudyResult<()> {
    ensure_fonts()?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    }
    let root = BitMapBackend::new(path, (1500, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let panels = root.split_evenly((1, 2));
    let conf = format!(" ({} % CI over teachers)", conf * 100.0);
    panel(
        &panels[0],
        rows,
        levels,
        "misattributed_share",
        &format!("Rewards credited to another action than the one judged{conf}"),
        SeriesLabelPosition::UpperLeft,
    )?;
    panel(
        &panels[1],
        rows,
        levels,
        "first_goal_reached",
        &format!("Teachers whose agent reached a first goal{conf}"),
        SeriesLabelPosition::UpperRight,
    )?;
    root.present().map_err(plot_err)
}
