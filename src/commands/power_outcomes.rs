//! `study power`'s figure of the times to an event and binary outcomes
//! (`power_outcomes.png`, when the plan has `survival` or `binary`
//! entries): per tracked log-rank, Fisher and χ² test
//! ([`crate::power::outcomes`]) its power against n, for the first
//! [`MAX_CURVES`] of them (all of them are in `power.csv`).

use std::path::Path;

use crate::analysis::kinds::{self, contingency, survival};
use crate::error::StudyResult;
use crate::power::partial::SweepMeta;
use crate::power::summary::PowerRow;
use crate::report::plots::{power_curve, FigureStyle, Labels, PowerCurve, PowerPoint, PowerSeries};

/// The most curves drawn: their two-line legend entries fill the panel.
pub const MAX_CURVES: usize = 9;

/// The short name of an outcome test's row, else `None`.
fn test_name(row: &PowerRow) -> Option<&'static str> {
    let kind = kinds::kind(&row.analysis)?;
    if kind == &survival::LOGRANK {
        Some("log-rank")
    } else if kind == &contingency::FISHER_EXACT {
        Some("Fisher")
    } else if kind == &contingency::CHI_SQUARE {
        Some("χ²")
    } else {
        None
    }
}

/// The label of an outcome test's row (`actions_to_first_goal by gaze
/// (log-rank)`), else `None`.
pub fn label(row: &PowerRow) -> Option<String> {
    test_name(row).map(|test| format!("{} by {} ({test})", row.metric, row.a))
}

/// Draws the curves into `path` when `rows` hold an outcome test; returns
/// whether it was drawn.
pub fn figure(path: &Path, meta: &SweepMeta, rows: &[PowerRow]) -> StudyResult<bool> {
    let mut series: Vec<PowerSeries> = Vec::new();
    let mut all = std::collections::BTreeSet::new();
    for row in rows {
        let Some(label) = label(row) else { continue };
        all.insert(label.clone());
        let point = PowerPoint { n: row.n as f64, power: row.power, ci_low: row.ci_low, ci_high: row.ci_high };
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) if row.power.is_finite() => s.points.push(point),
            Some(_) => {}
            None => {
                if series.len() < MAX_CURVES && row.power.is_finite() {
                    series.push(PowerSeries { label, points: vec![point] });
                }
            }
        }
    }
    if series.is_empty() {
        return Ok(false);
    }
    let shown = if all.len() > series.len() {
        format!("; the first {} of {} tests, all in power.csv", series.len(), all.len())
    } else {
        String::new()
    };
    let labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
    let style = FigureStyle::new(&labels)?;
    let fig = PowerCurve {
        labels: Labels::new(
            format!(
                "Power by simulation, {}: log-rank tests of the times to an event, Fisher's exact and χ² tests of \
                 the binary outcomes (α = {}, {} cohorts per n{shown})",
                meta.study, meta.alpha, meta.reps
            ),
            "Participants (n)",
            "Power (share of cohorts with p < α)",
        ),
        series,
        target: Some(super::power::TARGET_POWER),
        target_label: "80 % power".into(),
    };
    power_curve(path, &style, &fig)?;
    Ok(true)
}
