//! The CSV tables of the time-to-event and binary-outcome tests under
//! `tables/`: `kaplan_meier.csv` (one row per group and distinct time),
//! `km_medians.csv` (one row per group), `logrank.csv` (one row per test
//! and group, the test's χ², df and p repeated) and `binary_tests.csv` (one
//! row per Fisher or χ² test). Empty cells are NA: a limit where Ŝ = 0, a
//! median not reached, an infinite odds ratio or limit (written `inf`).

use std::path::Path;

use super::frame::{write_csv, FrameBuilder};
use super::tables::{build, Frame};
use crate::analysis::survival_records::{ChiSquareRecord, FisherRecord, KaplanMeierRecord, LogRankRecord};
use crate::analysis::AnalysisRecord;
use crate::report::error::ReportResult;
use crate::stats::apa;

/// Writes the tables `records` have rows for into `dir`.
pub(super) fn write(dir: &Path, records: &[AnalysisRecord]) -> ReportResult<()> {
    let km: Vec<&KaplanMeierRecord> = records.iter().filter_map(AnalysisRecord::get).collect();
    let lr: Vec<&LogRankRecord> = records.iter().filter_map(AnalysisRecord::get).collect();
    let tables = [
        ("kaplan_meier.csv", curves(&km)?),
        ("km_medians.csv", medians(&km)?),
        ("logrank.csv", logrank(&lr)?),
        ("binary_tests.csv", binary(records)?),
    ];
    for (name, frame) in tables {
        if let Some(mut frame) = frame {
            write_csv(&mut frame, &dir.join(name))?;
        }
    }
    Ok(())
}

fn na(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

fn curves(km: &[&KaplanMeierRecord]) -> ReportResult<Frame> {
    let rows: Vec<(&KaplanMeierRecord, usize)> =
        km.iter().flat_map(|k| (0..k.time.len()).map(move |i| (*k, i))).collect();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|(k, _)| &k.metric))
        .text("event", rows.iter().map(|(k, _)| &k.event))
        .text("grouping", rows.iter().map(|(k, _)| &k.effect))
        .text("group", rows.iter().map(|(k, _)| &k.level))
        .float("time", rows.iter().map(|(k, i)| k.time[*i]))
        .int("n_risk", rows.iter().map(|(k, i)| k.n_risk[*i] as i64))
        .int("events", rows.iter().map(|(k, i)| k.events[*i] as i64))
        .int("censored", rows.iter().map(|(k, i)| k.censored[*i] as i64))
        .float("survival", rows.iter().map(|(k, i)| k.survival[*i]))
        .float("se", rows.iter().map(|(k, i)| na(k.se[*i])))
        .float("ci_low", rows.iter().map(|(k, i)| na(k.ci_low[*i])))
        .float("ci_high", rows.iter().map(|(k, i)| na(k.ci_high[*i])));
    build(b, rows.len())
}

fn medians(km: &[&KaplanMeierRecord]) -> ReportResult<Frame> {
    let b = FrameBuilder::new()
        .text("metric", km.iter().map(|k| &k.metric))
        .text("event", km.iter().map(|k| &k.event))
        .text("grouping", km.iter().map(|k| &k.effect))
        .text("group", km.iter().map(|k| &k.level))
        .int("n", km.iter().map(|k| k.n as i64))
        .int("events", km.iter().map(|k| k.n_events as i64))
        .float("median", km.iter().map(|k| na(k.median)))
        .float("median_ci_low", km.iter().map(|k| na(k.median_ci_low)))
        .float("median_ci_high", km.iter().map(|k| na(k.median_ci_high)))
        .float("conf_level", km.iter().map(|k| k.conf_level));
    build(b, km.len())
}

fn logrank(lr: &[&LogRankRecord]) -> ReportResult<Frame> {
    let rows: Vec<(&LogRankRecord, usize)> =
        lr.iter().flat_map(|r| (0..r.groups.len()).map(move |i| (*r, i))).collect();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|(r, _)| &r.metric))
        .text("event", rows.iter().map(|(r, _)| &r.event))
        .text("grouping", rows.iter().map(|(r, _)| &r.effect))
        .text("group", rows.iter().map(|(r, i)| &r.groups[*i]))
        .int("n", rows.iter().map(|(r, i)| r.n[*i] as i64))
        .float("observed", rows.iter().map(|(r, i)| r.observed[*i]))
        .float("expected", rows.iter().map(|(r, i)| r.expected[*i]))
        .float("chi2", rows.iter().map(|(r, _)| r.chi2))
        .float("df", rows.iter().map(|(r, _)| r.df))
        .float("p", rows.iter().map(|(r, _)| r.p))
        .text("sig", rows.iter().map(|(r, _)| apa::sig(r.p)));
    build(b, rows.len())
}

/// One row of `binary_tests.csv`.
struct BinaryRow {
    metric: String,
    grouping: String,
    test: &'static str,
    counts: String,
    statistic: f64,
    df: f64,
    p: f64,
    odds_ratio: f64,
    ci_low: f64,
    ci_high: f64,
    cramers_v: f64,
    min_expected: f64,
}

fn counts(levels: &[String], table: &[[u64; 2]]) -> String {
    levels.iter().zip(table).map(|(l, t)| format!("{l}: {}/{}", t[0], t[0] + t[1])).collect::<Vec<_>>().join("; ")
}

fn fisher_row(f: &FisherRecord) -> BinaryRow {
    BinaryRow {
        metric: f.metric.clone(),
        grouping: f.effect.clone(),
        test: "fisher_exact",
        counts: counts(&[f.a.clone(), f.b.clone()], &f.table),
        statistic: f64::NAN,
        df: f64::NAN,
        p: f.p,
        odds_ratio: f.odds_ratio.unwrap_or(f64::INFINITY),
        ci_low: f.ci_low,
        ci_high: f.ci_high.unwrap_or(f64::INFINITY),
        cramers_v: f64::NAN,
        min_expected: f64::NAN,
    }
}

fn chi_row(c: &ChiSquareRecord) -> BinaryRow {
    BinaryRow {
        metric: c.metric.clone(),
        grouping: c.effect.clone(),
        test: if c.yates { "chi_square_yates" } else { "chi_square" },
        counts: counts(&c.levels, &c.table),
        statistic: c.chi2,
        df: c.df,
        p: c.p,
        odds_ratio: f64::NAN,
        ci_low: f64::NAN,
        ci_high: f64::NAN,
        cramers_v: c.cramers_v,
        min_expected: c.min_expected,
    }
}

fn binary(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<BinaryRow> =
        records.iter().filter_map(|r| r.get().map(fisher_row).or_else(|| r.get().map(chi_row))).collect();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| &r.metric))
        .text("grouping", rows.iter().map(|r| &r.grouping))
        .text("test", rows.iter().map(|r| r.test))
        .text("ones_per_group", rows.iter().map(|r| &r.counts))
        .float("statistic", rows.iter().map(|r| r.statistic))
        .float("df", rows.iter().map(|r| r.df))
        .float("p", rows.iter().map(|r| r.p))
        .float("odds_ratio", rows.iter().map(|r| r.odds_ratio))
        .float("ci_low", rows.iter().map(|r| r.ci_low))
        .float("ci_high", rows.iter().map(|r| r.ci_high))
        .float("cramers_v", rows.iter().map(|r| r.cramers_v))
        .float("min_expected", rows.iter().map(|r| r.min_expected))
        .text("sig", rows.iter().map(|r| apa::sig(r.p)));
    build(b, rows.len())
}
