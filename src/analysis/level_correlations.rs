//! Per-level correlations of a within design: Pearson's r of two metrics
//! within each level of the within factor, one row per participant
//! (n = the participants with both values at that level), with its t test
//! (t = r √(n − 2) / √(1 − r²), df = n − 2), Fisher-z interval and, where
//! asked, p-values adjusted over the levels (Holm 1979 or Bonferroni, R's
//! `p.adjust`). Each is R's `cor.test(x[level == l], y[level == l])`.
//!
//! They answer "do participants who score high on X at this level also
//! score high on Y there?" (a between-participant correlation at each
//! level), which is neither the repeated-measures correlation r_rm (the
//! common within-participant association, the within design's default)
//! nor the pooled r over all participant × level rows (which treats a
//! participant's rows as independent). A study file asks for them with
//! `[analysis.choices] per_level_correlations = true`, `study analyze` with
//! `--per-level`.

use super::kinds::level_correlation::PearsonLevelRecord;
use super::{AnalysisOutput, AnalysisRecord};
use crate::data::shown::quoted;
use crate::data::LongData;
use crate::stats::pairwise::{p_adjust, PAdjust};

/// Pushes the per-level Pearson correlations of `x` and `y` over the rows
/// of `data` (complete in both), one record per level in level order; a
/// level where r is not defined (fewer than 3 participants, a constant
/// variable) gets a note instead. With `adjust`, every record's `p_adj` is
/// its p adjusted over the pair's records.
pub(crate) fn per_level(
    data: &LongData,
    x: &str,
    y: &str,
    conf: f64,
    adjust: Option<PAdjust>,
    out: &mut AnalysisOutput,
) {
    let (xs, ys) = (data.column(x).unwrap_or(&[]), data.column(y).unwrap_or(&[]));
    let mut records = Vec::new();
    for (index, level) in data.levels.iter().enumerate() {
        let (a, b): (Vec<f64>, Vec<f64>) = data
            .cells
            .iter()
            .zip(xs.iter().zip(ys))
            .filter(|((_, l), (u, v))| *l == index && !u.is_nan() && !v.is_nan())
            .map(|(_, (u, v))| (*u, *v))
            .unzip();
        match crate::stats::correlation::pearson(&a, &b, conf) {
            Ok(result) => records.push(PearsonLevelRecord {
                x: x.to_string(),
                y: y.to_string(),
                level: level.clone(),
                result,
                conf_level: conf,
                adjust: None,
                p_adj: None,
            }),
            Err(e) => out.notes.push(format!(
                "{x} vs {y} at level {}: the per-level Pearson correlation is not computed: {e}",
                quoted(level)
            )),
        }
    }
    if let Some(method) = adjust {
        let adjusted = p_adjust(&records.iter().map(|r| r.result.p).collect::<Vec<_>>(), method);
        for (record, q) in records.iter_mut().zip(adjusted) {
            record.adjust = Some(method);
            record.p_adj = Some(q);
        }
    }
    out.analyses.extend(records.into_iter().map(AnalysisRecord::from));
}
