//! The console summary's lines of the time-to-event and binary-outcome
//! tests: one per log-rank test (with the groups' medians) and one per
//! Fisher or χ² test.

use crate::analysis::survival_records::{ChiSquareRecord, FisherRecord, LogRankRecord};
use crate::analysis::AnalysisRecord;
use crate::stats::apa;

/// The summary line of `record`, if it is one of these tests.
pub(super) fn line(record: &AnalysisRecord) -> Option<String> {
    let apa = record.summary().apa()?;
    if let Some(LogRankRecord { metric, effect, groups, observed, expected, .. }) = record.get() {
        let per: Vec<String> = groups
            .iter()
            .zip(observed.iter().zip(expected))
            .map(|(g, (o, e))| format!("{g} {}/{}", apa::fmt_fixed(*o, 0), apa::fmt_fixed(*e, 1)))
            .collect();
        return Some(format!(
            "\n{metric} by {effect}: log-rank {apa} (events observed/expected: {})\n",
            per.join(", ")
        ));
    }
    if let Some(FisherRecord { metric, effect, a, b, .. }) = record.get() {
        return Some(format!("\n{metric} by {effect} ({a} vs {b}): Fisher's exact test, {apa}\n"));
    }
    let ChiSquareRecord { metric, effect, .. } = record.get()?;
    Some(format!("\n{metric} by {effect}: Pearson's χ², {apa}\n"))
}
