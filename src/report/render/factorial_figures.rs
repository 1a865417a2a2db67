//! The figures of a factorial design: one interaction plot per metric (with a
//! third and further factors, one figure with a panel per combination of
//! their levels), drawn from the cell descriptives of `results.json`.
//!
//! The x axis is the first within factor (the first factor when there is
//! none), the lines are the levels of the next factor; with a single factor
//! there is one line.

use std::path::Path;

use super::figures::{file_stem, FigureSet, RenderedFigure, FIGURES_DIR};
use super::labels::{self, Measures};
use super::results::{FactorView, Results};
use crate::analysis::kinds::describe::DescriptivesRecord;
use crate::report::error::{ReportError, ReportResult};
use crate::report::plots::{
    interaction_panels, CellMean, FigureStyle, InteractionLine, InteractionPanel, Labels, PanelledInteraction,
    PlotError,
};

/// The most panels (combinations of the third and further factors) drawn per metric.
const MAX_PANELS: usize = 12;

/// Draws the interaction plots into `out` (the figures folder), the metrics
/// labelled by `measures`.
pub(super) fn draw(out: &Path, results: &Results, measures: &Measures) -> ReportResult<FigureSet> {
    let mut set = FigureSet::default();
    let factors = &results.factors;
    // Cell names in results.json order: levels joined by " × ", the last factor fastest.
    let x = factors.iter().position(|f| f.within).unwrap_or(0);
    let line = (0..factors.len()).find(|&i| i != x);
    let panels: Vec<usize> = (0..factors.len()).filter(|&i| i != x && Some(i) != line).collect();
    // the legend names the lines' factor with each level: "undo = on"
    let line_levels: Vec<String> = match line {
        Some(i) => factors[i].levels.iter().map(|l| format!("{} = {l}", factors[i].name)).collect(),
        None => vec!["all participants".to_string()],
    };
    let style = match FigureStyle::new(&line_levels) {
        Ok(s) => s,
        Err(e) => {
            set.skipped.push(format!("Interaction plots: not drawn, {e}."));
            return Ok(set);
        }
    };
    let panel_count: usize = panels.iter().map(|&i| factors[i].levels.len()).product();
    let conf =
        results.read::<DescriptivesRecord>().map(|r| r.result.conf_level).find(|c| c.is_finite()).unwrap_or(0.95);
    let by = if panels.is_empty() {
        String::new()
    } else {
        format!(
            ", one panel per level of {}",
            panels.iter().map(|&p| factors[p].name.as_str()).collect::<Vec<_>>().join(" × ")
        )
    };
    for metric in &results.metrics {
        let label = measures.measure(metric);
        let title = format!(
            "{} by {}{}",
            label.short,
            factors[x].name,
            line.map(|l| format!(" and {}", factors[l].name)).unwrap_or_default()
        );
        let mut drawn = Vec::new();
        let mut missing = None;
        for panel in 0..panel_count.min(MAX_PANELS) {
            let panel_levels = decode(panel, &panels, factors);
            let mut lines = Vec::new();
            for (li, name) in line_levels.iter().enumerate() {
                let mut cells = Vec::new();
                for xi in 0..factors[x].levels.len() {
                    let mut levels = vec![0usize; factors.len()];
                    levels[x] = xi;
                    if let Some(l) = line {
                        levels[l] = li;
                    }
                    for (&p, &v) in panels.iter().zip(&panel_levels) {
                        levels[p] = v;
                    }
                    let cell = cell_name(factors, &levels);
                    match results.find::<DescriptivesRecord>(&[("metric", metric), ("level", &cell)]) {
                        Some(DescriptivesRecord { result: r, .. }) => {
                            cells.push(CellMean { mean: r.mean, lower: r.ci_low, upper: r.ci_high })
                        }
                        None => missing = Some(cell),
                    }
                }
                lines.push(InteractionLine { label: name.clone(), cells });
            }
            let panel_text: Vec<String> = panels
                .iter()
                .zip(&panel_levels)
                .map(|(&p, &v)| format!("{} = {}", factors[p].name, factors[p].levels[v]))
                .collect();
            drawn.push(InteractionPanel { title: panel_text.join(", "), lines });
        }
        if let Some(cell) = missing {
            set.skipped.push(format!("{title}: not drawn, results.json has no descriptives of cell {cell}."));
            continue;
        }
        let fig = PanelledInteraction {
            labels: Labels::new(title.clone(), labels::prettify(&factors[x].name), label.axis()),
            x_levels: factors[x].levels.clone(),
            panels: drawn,
            error_label: format!("Error bars: {} % CI of the cell mean", crate::stats::apa::fmt_fixed(100.0 * conf, 0)),
        };
        let stem = file_stem(&format!("interaction_{metric}"));
        let path = out.join(format!("{stem}.png"));
        match interaction_panels(&path, &style, &fig) {
            Ok(()) => set.figures.push(RenderedFigure {
                file: format!("{FIGURES_DIR}/{stem}.png"),
                title: title.clone(),
                caption: format!(
                    "Interaction plot of {}: the mean of each cell with its {} % confidence interval (t, per cell), \
                     {} on the x axis{}{by}. Parallel lines mean no interaction.",
                    label.short,
                    crate::stats::apa::fmt_fixed(100.0 * conf, 0),
                    factors[x].name,
                    line.map(|l| format!(", one line per level of {}", factors[l].name)).unwrap_or_default()
                ),
                width: style.width(),
                height: style.height(),
            }),
            Err(e @ (PlotError::Empty { .. } | PlotError::NonFinite { .. } | PlotError::LengthMismatch { .. })) => {
                let _ = std::fs::remove_file(&path);
                set.skipped.push(format!("{title}: not drawn, the data do not allow it ({e})."));
            }
            Err(e) => return Err(ReportError::Output(format!("{}: {e}", path.display()))),
        }
        if panel_count > MAX_PANELS {
            set.skipped.push(format!(
                "Interaction plots of {}: {} of {panel_count} panels drawn (at most {MAX_PANELS}).",
                label.short, MAX_PANELS
            ));
        }
    }
    Ok(set)
}

/// The level of each panel factor for panel number `panel` (last factor fastest).
fn decode(mut panel: usize, panels: &[usize], factors: &[FactorView]) -> Vec<usize> {
    let mut out = vec![0; panels.len()];
    for (k, &p) in panels.iter().enumerate().rev() {
        let n = factors[p].levels.len();
        out[k] = panel % n;
        panel /= n;
    }
    out
}

/// The name of the cell at `levels` (one per factor): the levels joined by ` × `.
fn cell_name(factors: &[FactorView], levels: &[usize]) -> String {
    factors.iter().zip(levels).map(|(f, &l)| f.levels[l].as_str()).collect::<Vec<_>>().join(" × ")
}
