//! `study power`'s figure beside the power curve when the plan runs the
//! rank tests: per metric the power of the parametric omnibus test and of
//! its rank-based alternative on the same simulated cohorts
//! (`power_rank_tests.png`), e.g. the repeated-measures ANOVA against
//! Friedman's test, for the first four metrics (all of them are in
//! `power.csv`).

use std::path::Path;

use crate::analysis::kinds::{self, nonparametric as np, Kind};
use crate::error::StudyResult;
use crate::power::partial::SweepMeta;
use crate::power::summary::PowerRow;
use crate::report::plots::{power_curve, FigureStyle, Labels, PowerCurve, PowerPoint, PowerSeries};

/// The most metrics drawn (two curves each); every row is in `power.csv`.
const MAX_METRICS: usize = 4;

/// The rank tests compared, with their short names.
const RANK: [(&Kind, &str); 4] = [
    (&np::WILCOXON, "Wilcoxon"),
    (&np::FRIEDMAN, "Friedman"),
    (&np::MANN_WHITNEY, "Mann–Whitney"),
    (&np::KRUSKAL, "Kruskal–Wallis"),
];

/// The short name of a compared row's test: a parametric omnibus test or
/// a rank-based omnibus (or two-level) test.
pub fn compared_test(row: &PowerRow) -> Option<&'static str> {
    let kind = kinds::kind(&row.analysis)?;
    if let Some((_, name)) = RANK.iter().find(|(k, _)| *k == kind) {
        return Some(name);
    }
    if !kind.omnibus {
        return None;
    }
    Some(match kind.name {
        "rm_anova" => "RM-ANOVA",
        "welch_t" => "Welch t",
        "anova" => "ANOVA",
        other => other,
    })
}

/// Whether `row` is a rank test's omnibus row (listed in the summary).
pub fn is_rank_omnibus(row: &PowerRow) -> bool {
    kinds::kind(&row.analysis).is_some_and(|k| RANK.iter().any(|(r, _)| *r == k))
}

/// Draws the comparison into `path` when `rows` hold a rank test; returns
/// whether it was drawn.
pub fn figure(path: &Path, meta: &SweepMeta, rows: &[PowerRow]) -> StudyResult<bool> {
    if !rows.iter().any(is_rank_omnibus) {
        return Ok(false);
    }
    let mut series: Vec<PowerSeries> = Vec::new();
    let mut metrics: Vec<&str> = Vec::new();
    for row in rows {
        let Some(test) = compared_test(row) else { continue };
        if !metrics.contains(&row.metric.as_str()) {
            metrics.push(&row.metric);
        }
        if metrics.iter().position(|m| *m == row.metric).is_some_and(|i| i >= MAX_METRICS) {
            continue;
        }
        if !row.power.is_finite() {
            continue;
        }
        let label = format!("{} ({test})", row.metric);
        let point = PowerPoint { n: row.n as f64, power: row.power, ci_low: row.ci_low, ci_high: row.ci_high };
        match series.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(point),
            None => series.push(PowerSeries { label, points: vec![point] }),
        }
    }
    if series.is_empty() {
        return Ok(false);
    }
    let labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
    let style = FigureStyle::new(&labels)?;
    let fig = PowerCurve {
        labels: Labels::new(
            format!(
                "Power of the parametric and the rank tests on the same cohorts, {}{} (α = {}, {} cohorts per n)",
                meta.study,
                if metrics.len() > MAX_METRICS {
                    format!(", first {MAX_METRICS} of {} metrics", metrics.len())
                } else {
                    String::new()
                },
                meta.alpha,
                meta.reps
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
