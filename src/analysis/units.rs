//! Results in the data's units that a double cannot hold.
//!
//! The kernels compute on data scaled by a power of two ([`crate::stats::unit_scale`]),
//! so their scale-free results (t, F, p, r, ε, α) are right for any finite data. What
//! they report in the data's units (means, differences, intervals, sums of squares)
//! can still exceed the largest double (about 1.8e308): a sum of squares of values
//! beyond ~1e154, an interval or a difference of values near 1e308. Such a result is
//! refused with "values too large" rather than reported as ∞ or NaN.

use crate::analysis::error::{AnalysisError, AnalysisResult};
use crate::stats::StatsError;

/// `Ok` when every value of `values` is finite; else the "values too large" error
/// of `context` (the analysis) about `column`.
pub(crate) fn representable(context: &str, column: &str, values: &[f64]) -> AnalysisResult<()> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(AnalysisError::stats(context, StatsError::TooLarge { what: format!("column '{column}'") }))
    }
}
