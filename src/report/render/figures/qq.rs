//! The figures of the assumption checks and the rank tests: a normal Q–Q
//! plot of the sample each Shapiro–Wilk test was run on (per metric and
//! level, [`crate::analysis::assumptions::normality_samples`], rebuilt from
//! the analysed table) with the test's result, and the rank test's result
//! for a metric's box-plot caption.

use super::{Ctx, Rows};
use crate::analysis::assumptions::normality_samples;
use crate::analysis::kinds::Record;
use crate::analysis::nonpar_records::{MannWhitneyRecord, ShapiroRecord, SignedRankRecord};
use crate::data::{Design, LongData};
use crate::report::error::ReportResult;
use crate::report::plots::qq::{qq_plot, QqPlot};
use crate::report::plots::Labels;
use crate::report::render::results::Results;
use crate::stats::apa::apa_p;

/// The rank tests whose result a box plot's caption names, in order.
const RANK_TESTS: [&str; 5] = ["friedman", "wilcoxon", "mann_whitney", "kruskal", "cochran_q"];

/// " Rank test: Friedman rank sum test, χ²(3) = 9.12, p = .028, W = 0.20." for
/// `metric`, or "" when no rank test ran.
pub(super) fn rank_caption(results: &Results, metric: &str) -> String {
    let found: Vec<String> = RANK_TESTS
        .iter()
        .filter_map(|test| results.record_where(test, "metric", metric))
        .filter_map(Record::from_value)
        .filter_map(|r| {
            let s = r.summary()?;
            let levels = r.get::<SignedRankRecord>().map(|w| (&w.a, &w.b));
            let levels = levels.or_else(|| r.get::<MannWhitneyRecord>().map(|u| (&u.a, &u.b)));
            let pair = levels.map(|(a, b)| format!(" {a} vs {b}")).unwrap_or_default();
            Some(format!("{}{pair}, {}", s.kind.method, s.apa()?))
        })
        .collect();
    if found.is_empty() {
        String::new()
    } else {
        format!(" Rank test: {}.", found.join("; "))
    }
}

/// The x-axis title of a metric's box plot: the factor, with the rank
/// test's result when one ran ("Personality — Friedman: χ²(3) = 9.12, p =
/// .028, W = 0.20"), so the figure carries it.
pub(super) fn axis_with_rank_test(factor: &str, results: &Results, metric: &str) -> String {
    const SHORT: [&str; 5] = ["Friedman", "Wilcoxon", "Mann–Whitney", "Kruskal–Wallis", "Cochran's Q"];
    let found = RANK_TESTS.iter().zip(SHORT).find_map(|(test, name)| {
        let r = Record::from_value(results.record_where(test, "metric", metric)?)?;
        Some(format!("{name}: {}", r.summary()?.apa()?))
    });
    match found {
        Some(t) => format!("{factor} — {t}"),
        None => factor.to_string(),
    }
}

/// The metric's values rebuilt as the analysis holds them (participant ×
/// level cells of the kept rows).
fn long_data(rows: &Rows, results: &Results, metric: &str) -> Option<LongData> {
    let runs = rows.per_run(metric)?;
    let mut subjects: Vec<&str> = runs.keys().map(|(_, s)| *s).collect();
    subjects.sort_unstable();
    subjects.dedup();
    let mut cells = Vec::new();
    let mut values = Vec::new();
    for ((level, subject), v) in &runs {
        let s = subjects.binary_search(subject).ok()?;
        for x in v {
            cells.push((s, *level));
            values.push(*x);
        }
    }
    Some(LongData {
        design: if results.is_within() { Design::Within } else { Design::Between },
        levels: results.levels.clone(),
        subjects: subjects.iter().map(|s| s.to_string()).collect(),
        dropped_subjects: Vec::new(),
        columns: vec![(metric.to_string(), values)],
        cells,
    })
}

/// One Q–Q plot per Shapiro–Wilk record (metric and level).
pub(super) fn qq_plots(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let results = ctx.results;
    let shapiro: Vec<ShapiroRecord> = results.read().collect();
    if shapiro.is_empty() {
        return Ok(());
    }
    let Some(rows) = rows else { return Ok(()) };
    for metric in &results.metrics {
        let tested: Vec<&ShapiroRecord> = shapiro.iter().filter(|r| r.metric == *metric).collect();
        if tested.is_empty() {
            continue;
        }
        let label = ctx.measures.measure(metric);
        let Some(data) = long_data(rows, results, metric) else {
            ctx.skip(&format!("Q–Q plots of {}", label.short), format!("the table has no column '{metric}'"));
            continue;
        };
        for (level, of, values) in normality_samples(&data, metric) {
            let Some(r) = tested.iter().find(|r| r.level == level) else { continue };
            let title = format!("Normal Q–Q plot: {} at {level}", label.short);
            let annotation = format!("Shapiro–Wilk W = {:.3}, {}\nn = {}", r.w, apa_p(r.p), values.len());
            let condition = results.levels.iter().find(|l| **l == level).unwrap_or(&results.levels[0]).clone();
            let caption = format!(
                "Normal Q–Q plot of the {of} of {} at {level}: standardized sample quantiles against the normal \
                 quantiles at R's plotting positions (ppoints), with the identity line and its pointwise 95 % \
                 envelope. Shapiro–Wilk W = {:.3}, {} (n = {}).",
                label.short,
                r.w,
                apa_p(r.p),
                values.len()
            );
            let fig = QqPlot {
                labels: Labels::new(&title, "Normal quantile", format!("Standardized {of}")),
                condition,
                values,
                annotation,
            };
            ctx.emit(&format!("qq_{metric}_{level}"), &title, caption, move |p, s| qq_plot(p, s, &fig))?;
        }
    }
    Ok(())
}
