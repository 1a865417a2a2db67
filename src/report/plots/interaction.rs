//! Interaction plot of a factorial design: the cell means of one metric with
//! their 95 % confidence intervals, the levels of one factor on the x axis
//! and one line per level of a second factor (each line dodged a little so
//! the intervals do not hide one another); with a third factor one figure
//! of side-by-side panels, one per level (or combination of levels) of the
//! further factors, on a shared y axis.

use std::path::Path;

use plotters::style::Color;
use serde::{Deserialize, Serialize};

use super::box_plot::darken;
use super::canvas::{
    palette_order, AxisKind, Canvas, Frame, FrameSpec, HAlign, LegendEntry, Linear, Mark, VAlign, GRID, TEXT,
};
use super::error::{check_finite, check_len, check_non_empty, PlotError};
use super::style::FigureStyle;
use super::Labels;

/// One cell: its mean and confidence limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CellMean {
    /// The mean.
    pub mean: f64,
    /// Lower confidence limit.
    pub lower: f64,
    /// Upper confidence limit.
    pub upper: f64,
}

/// One line: a level of the line factor, with a cell per x level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InteractionLine {
    /// The level (a condition of the style, which fixes its colour).
    pub label: String,
    /// One cell per x level, in x order.
    pub cells: Vec<CellMean>,
}

/// Input of [`interaction_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InteractionPlot {
    /// Title and axis labels.
    pub labels: Labels,
    /// The levels of the x factor.
    pub x_levels: Vec<String>,
    /// The lines.
    pub lines: Vec<InteractionLine>,
    /// What the bars show, e.g. "Error bars: 95 % CI"; shown in the legend.
    pub error_label: String,
}

/// One panel of a [`PanelledInteraction`]: the levels of the further factors
/// it shows and its lines.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InteractionPanel {
    /// Its heading, e.g. `robot = humanoid`.
    pub title: String,
    /// The lines, the same levels in the same order in every panel.
    pub lines: Vec<InteractionLine>,
}

/// Input of [`interaction_panels`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelledInteraction {
    /// Title and axis labels.
    pub labels: Labels,
    /// The levels of the x factor (repeated in every panel).
    pub x_levels: Vec<String>,
    /// The panels, left to right.
    pub panels: Vec<InteractionPanel>,
    /// What the bars show; shown in the legend.
    pub error_label: String,
}

/// Writes the interaction plot: per line, its means joined by a line in the
/// level's colour, a dot at each mean and the confidence interval as an error
/// bar with caps.
pub fn interaction_plot(path: &Path, style: &FigureStyle, fig: &InteractionPlot) -> Result<(), PlotError> {
    let one = PanelledInteraction {
        labels: fig.labels.clone(),
        x_levels: fig.x_levels.clone(),
        panels: vec![InteractionPanel { title: String::new(), lines: fig.lines.clone() }],
        error_label: fig.error_label.clone(),
    };
    interaction_panels(path, style, &one)
}

/// Writes the panels of an interaction plot side by side in one figure: a
/// shared y axis, the x levels repeated under each panel, the panel's heading
/// at its top and a thin rule between panels; within a panel as
/// [`interaction_plot`] (one panel without a heading is exactly that plot).
pub fn interaction_panels(path: &Path, style: &FigureStyle, fig: &PanelledInteraction) -> Result<(), PlotError> {
    check_non_empty(fig.x_levels.len(), || "x levels".into())?;
    check_non_empty(fig.panels.len(), || "panels".into())?;
    let first = &fig.panels[0].lines;
    check_non_empty(first.len(), || "lines".into())?;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for panel in &fig.panels {
        check_len(first.len(), panel.lines.len(), || format!("lines of panel {:?}", panel.title))?;
        for (line, l0) in panel.lines.iter().zip(first) {
            if line.label != l0.label {
                return Err(PlotError::InvalidArgument(format!(
                    "panel {:?} has line {:?} where the first panel has {:?}",
                    panel.title, line.label, l0.label
                )));
            }
            check_len(fig.x_levels.len(), line.cells.len(), || format!("cells of line {:?}", line.label))?;
            for c in &line.cells {
                check_finite(&[c.mean, c.lower, c.upper], || format!("a cell of line {:?}", line.label))?;
                lo = lo.min(c.lower.min(c.mean));
                hi = hi.max(c.upper.max(c.mean));
            }
        }
    }
    let headed = fig.panels.iter().any(|p| !p.title.is_empty());
    if headed {
        // headroom for the panel headings
        hi += 0.12 * (hi - lo).max(f64::MIN_POSITIVE);
    }
    let labels: Vec<&str> = first.iter().map(|l| l.label.as_str()).collect();
    let order = palette_order(style, &labels)?;
    let c = Canvas::new(path, style)?;
    let mut legend = Vec::new();
    for &i in &order {
        legend.push(LegendEntry { label: labels[i].to_string(), colour: style.colour(labels[i])?, mark: Mark::Dot });
    }
    if !fig.error_label.trim().is_empty() {
        legend.push(LegendEntry {
            label: fig.error_label.clone(),
            colour: plotters::style::RGBColor(0x55, 0x55, 0x55),
            mark: Mark::ErrorBar,
        });
    }
    let frame = Frame::layout(
        &c,
        FrameSpec {
            title: &fig.labels.title,
            x_title: &fig.labels.x,
            y_title: &fig.labels.y,
            x: AxisKind::Categories(fig.panels.iter().flat_map(|_| fig.x_levels.iter().cloned()).collect()),
            y: AxisKind::Linear(Linear::from_data(lo, hi, 0.08, false)),
            legend,
            right_reserve: 0.0,
            x_grid: false,
            y_grid: true,
            axis_lines: true,
        },
    )?;
    frame.draw_grid(&c)?;
    let s = c.sizes;
    let k = first.len() as f64;
    // dodge: the lines spread over a fifth of a category slot
    let spread = 0.2;
    let offset = |i: usize| if k > 1.0 { spread * (i as f64 / (k - 1.0) - 0.5) } else { 0.0 };
    let radius = 0.4 * s.tick;
    let cap = 0.3 * s.tick;
    let lw = (0.7 * s.line).max(2.0);
    let nx = fig.x_levels.len();
    for (pi, panel) in fig.panels.iter().enumerate() {
        let base = (pi * nx) as f64;
        if pi > 0 {
            let x = frame.px(base - 0.5);
            c.line(&[(x, frame.plot.t), (x, frame.plot.b)], GRID.to_rgba(), (s.line * 0.6).max(1.0))?;
        }
        if !panel.title.is_empty() {
            let centre = frame.px(base + (nx as f64 - 1.0) / 2.0);
            let max_w = frame.x_slot() * nx as f64 * 0.95;
            let lines = c.wrap(&panel.title, s.tick, max_w)?;
            c.text(&lines, s.tick, true, &TEXT, centre, frame.plot.t + 0.3 * s.tick, HAlign::Center, VAlign::Top)?;
        }
        for &i in &order {
            let line = &panel.lines[i];
            let colour = style.colour(&line.label)?;
            let pts: Vec<(f64, f64)> = line
                .cells
                .iter()
                .enumerate()
                .map(|(x, cell)| (frame.px(base + x as f64 + offset(i)), frame.py(cell.mean)))
                .collect();
            c.line(&pts, colour.to_rgba(), lw)?;
            for (x, cell) in line.cells.iter().enumerate() {
                let px = frame.px(base + x as f64 + offset(i));
                let (top, bottom) = (frame.py(cell.upper), frame.py(cell.lower));
                c.line(&[(px, top), (px, bottom)], colour.to_rgba(), lw)?;
                for y in [top, bottom] {
                    c.line(&[(px - cap, y), (px + cap, y)], colour.to_rgba(), lw)?;
                }
            }
            for (px, py) in &pts {
                c.dot(*px, *py, radius, colour.mix(0.9), Some((darken(colour).to_rgba(), 2.0 * style.scale())))?;
            }
        }
    }
    frame.draw_axes(&c)?;
    c.finish()
}
