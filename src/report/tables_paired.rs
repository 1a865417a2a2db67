//! The CSV table of the paired t-tests (`tables/paired_ttests.csv`), one
//! row per metric.

use super::tables::{build, Frame};
use crate::analysis::kinds::paired::PairedTRecord;
use crate::analysis::AnalysisRecord;
use crate::report::error::ReportResult;
use crate::report::frame::FrameBuilder;
use crate::stats::apa;

/// The paired t-tests of `records`, `None` when there are none.
pub(super) fn paired_ttests(records: &[AnalysisRecord]) -> ReportResult<Frame> {
    let rows: Vec<_> = records
        .iter()
        .filter_map(AnalysisRecord::get::<PairedTRecord>)
        .map(|PairedTRecord { metric, a, b, result }| (metric, a, b, result))
        .collect();
    let b = FrameBuilder::new()
        .text("metric", rows.iter().map(|r| r.0))
        .text("a", rows.iter().map(|r| r.1))
        .text("b", rows.iter().map(|r| r.2))
        .int("n", rows.iter().map(|r| r.3.n as i64))
        .float("mean_diff", rows.iter().map(|r| r.3.mean_diff))
        .float("ci_low", rows.iter().map(|r| r.3.ci_low))
        .float("ci_high", rows.iter().map(|r| r.3.ci_high))
        .float("t", rows.iter().map(|r| r.3.t))
        .float("df", rows.iter().map(|r| r.3.df))
        .float("p", rows.iter().map(|r| r.3.p))
        .float("dz", rows.iter().map(|r| r.3.dz))
        .float("dz_ci_low", rows.iter().map(|r| r.3.dz_ci_low))
        .float("dz_ci_high", rows.iter().map(|r| r.3.dz_ci_high))
        .float("g_av", rows.iter().map(|r| r.3.g_av))
        .text("apa", rows.iter().map(|r| apa::apa_t(r.3.t, r.3.df, r.3.p)));
    build(b, rows.len())
}
