//! Nonparametric tests: the rank tests (Wilcoxon signed-rank, Mann–Whitney U,
//! Friedman and Kruskal–Wallis with their post-hoc comparisons) and Cochran's
//! Q and McNemar's test for related binary outcomes.
//!
//! Ranks are midranks ([`super::ranks::average_ranks`]); a run of t tied
//! values enters the variance of a rank statistic through the tie term
//! Σ (t³ − t) ([`tie_term`]).

pub mod cochran;
pub mod exact;
pub mod friedman;
pub mod kruskal;
pub mod mann_whitney;
pub mod qnorm;
pub mod wilcoxon;
pub mod zeroin;

use crate::stats::pairwise::{p_adjust, PAdjust};
use crate::stats::{Alternative, StatsError, StatsResult};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// How the p-value of a rank test is to be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MethodChoice {
    /// The exact null distribution when it applies (small samples without
    /// ties or zeros, R's default rule), the normal approximation otherwise.
    #[default]
    Auto,
    /// The exact null distribution; an error when the data have ties (or zeros).
    Exact,
    /// The normal approximation.
    Asymptotic,
}

/// How the p-value of a rank test was computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TestMethod {
    /// From the exact permutation distribution of the statistic.
    Exact,
    /// From the normal (or χ², F) approximation.
    Asymptotic,
}

/// Options of the Wilcoxon signed-rank ([`wilcoxon`]) and Mann–Whitney
/// ([`mann_whitney`]) tests.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RankTestOptions {
    /// Location under H0 (of x or of the differences a − b), or the location
    /// shift of x against y.
    pub mu: f64,
    /// The alternative hypothesis.
    pub alternative: Alternative,
    /// Exact or normal-approximation p-value.
    pub method: MethodChoice,
    /// Continuity correction of the normal approximation (R's default for both
    /// tests and SciPy's for `mannwhitneyu`; SciPy's `wilcoxon` does not correct
    /// by default).
    pub correct: bool,
    /// Level of the Hodges–Lehmann interval; `None` skips the estimate.
    pub conf_level: Option<f64>,
}

impl Default for RankTestOptions {
    /// R's defaults: μ = 0, two-sided, exact below 50 (per sample) without ties
    /// or zeros, continuity correction, a 95% interval.
    fn default() -> Self {
        RankTestOptions {
            mu: 0.0,
            alternative: Alternative::TwoSided,
            method: MethodChoice::Auto,
            correct: true,
            conf_level: Some(0.95),
        }
    }
}

impl RankTestOptions {
    /// Checks μ and the confidence level.
    pub(crate) fn check(&self, what: &str) -> StatsResult<()> {
        if !self.mu.is_finite() {
            return Err(StatsError::InvalidArgument(format!("{what}: mu must be finite, got {}", self.mu)));
        }
        if let Some(cl) = self.conf_level {
            crate::stats::descriptive::check_conf_level(cl)?;
        }
        Ok(())
    }
}

impl MethodChoice {
    /// The method to use: `Auto` takes the exact distribution when it applies
    /// (`exact_ok`: no ties or zeros) and the sample is small (`auto_exact`);
    /// `Exact` is an error when it does not apply or the sample is beyond what
    /// the exact distribution is computed for (`size_ok`, with `limit` saying so).
    pub(crate) fn resolve(
        self,
        exact_ok: bool,
        auto_exact: bool,
        size_ok: bool,
        limit: &str,
        what: &str,
    ) -> StatsResult<TestMethod> {
        match self {
            MethodChoice::Auto if exact_ok && auto_exact => Ok(TestMethod::Exact),
            MethodChoice::Auto | MethodChoice::Asymptotic => Ok(TestMethod::Asymptotic),
            MethodChoice::Exact if !exact_ok => Err(StatsError::InvalidArgument(format!(
                "{what}: the exact p-value needs data without ties (and zero differences); use the asymptotic method"
            ))),
            MethodChoice::Exact if !size_ok => Err(StatsError::InvalidArgument(format!(
                "{what}: the exact p-value is computed {limit}; use the asymptotic method"
            ))),
            MethodChoice::Exact => Ok(TestMethod::Exact),
        }
    }
}

/// Checks an n × k layout (n rows of k values, row-major) of at least 2 × 2.
pub(crate) fn check_layout(values: &[f64], n: usize, k: usize, what: &str) -> StatsResult<()> {
    if n.checked_mul(k) != Some(values.len()) {
        return Err(StatsError::LengthMismatch {
            what: format!("{what}: values vs n·k"),
            a: values.len(),
            b: n.saturating_mul(k),
        });
    }
    if n < 2 {
        return Err(StatsError::TooFewObservations { what: format!("{what} (rows)"), needed: 2, got: n });
    }
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: k });
    }
    Ok(())
}

/// One pairwise comparison of a post-hoc procedure: group (treatment) `a` against `b`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairwiseRank {
    /// Index of the first group.
    pub a: usize,
    /// Index of the second group (a < b).
    pub b: usize,
    /// The pair's statistic: Dunn's z (mean rank a − mean rank b), the
    /// Mann–Whitney U of group a, or the signed-rank W+ of a − b.
    pub statistic: f64,
    /// Unadjusted two-sided p-value.
    pub p: f64,
    /// p adjusted over all pairs.
    pub p_adj: f64,
    /// Exact or asymptotic.
    pub method: TestMethod,
    /// Rank-biserial correlation of the pair (Wilcoxon and Mann–Whitney pairs).
    pub rank_biserial: Option<f64>,
}

/// Runs `test` on all pairs (0,1), (0,2), …, (1,2), … of k groups and adjusts
/// the p-values over them with `method`. `test` gives (statistic, p, method,
/// rank-biserial).
pub(crate) fn all_pairs(
    k: usize,
    method: PAdjust,
    what: &str,
    mut test: impl FnMut(usize, usize) -> StatsResult<(f64, f64, TestMethod, Option<f64>)>,
) -> StatsResult<Vec<PairwiseRank>> {
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: k });
    }
    let mut out = Vec::new();
    for a in 0..k {
        for b in a + 1..k {
            let (statistic, p, m, rank_biserial) =
                test(a, b).map_err(|e| StatsError::InvalidArgument(format!("{what}, groups {a} and {b}: {e}")))?;
            out.push(PairwiseRank { a, b, statistic, p, p_adj: f64::NAN, method: m, rank_biserial });
        }
    }
    let adjusted = p_adjust(&out.iter().map(|r| r.p).collect::<Vec<_>>(), method);
    for (r, p) in out.iter_mut().zip(adjusted) {
        r.p_adj = p;
    }
    Ok(out)
}

/// Σ (t³ − t) over the runs of equal values in `ranks` (midranks, so equal
/// ranks are exactly the tied values): the tie term of the variance of a rank
/// statistic. 0 without ties.
pub fn tie_term(ranks: &[f64]) -> f64 {
    let mut sorted = ranks.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut total = 0.0;
    let mut start = 0;
    while start < sorted.len() {
        let mut end = start + 1;
        while end < sorted.len() && sorted[end] == sorted[start] {
            end += 1;
        }
        let t = (end - start) as f64;
        total += t * t * t - t;
        start = end;
    }
    total
}

/// The median of the sorted, non-empty slice `sorted` (mean of the two middle
/// values for an even length, as R's `median`).
pub(crate) fn median_sorted(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        let (a, b) = (sorted[n / 2 - 1], sorted[n / 2]);
        // Halves first when the sum would overflow.
        let s = a + b;
        if s.is_finite() {
            s / 2.0
        } else {
            a / 2.0 + b / 2.0
        }
    }
}

/// `x` rounded to `digits` significant digits, as R's `signif` (round half
/// to even of x · 10^e, e = digits − 1 − ⌊log₁₀|x|⌋).
pub(crate) fn signif(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let e10 = digits - 1 - x.abs().log10().floor() as i32;
    if e10 > 0 {
        let p = 10f64.powi(e10);
        (x * p).round_ties_even() / p
    } else {
        let p = 10f64.powi(-e10);
        (x / p).round_ties_even() * p
    }
}

/// A confidence interval of a location parameter (a Hodges–Lehmann estimate)
/// with the level it achieves. One-sided intervals have an infinite limit,
/// written as JSON `null` and read back as −∞ (low) or +∞ (high).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LocationInterval {
    /// The point estimate (pseudomedian or location shift).
    pub estimate: f64,
    /// Lower limit (−∞ for `Less`).
    #[serde(serialize_with = "finite_or_null", deserialize_with = "null_as_neg_inf")]
    pub ci_low: f64,
    /// Upper limit (+∞ for `Greater`).
    #[serde(serialize_with = "finite_or_null", deserialize_with = "null_as_pos_inf")]
    pub ci_high: f64,
    /// The confidence level the interval achieves: the requested one unless it
    /// is not attainable with so few observations (R lowers it then).
    pub conf_level: f64,
}

pub(crate) fn finite_or_null<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

pub(crate) fn null_as_neg_inf<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NEG_INFINITY))
}

pub(crate) fn null_as_pos_inf<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tie_term_counts_runs() {
        assert_eq!(tie_term(&[1.0, 2.0, 3.0]), 0.0);
        // two runs: a pair (6) and a triple (24)
        assert_eq!(tie_term(&[1.5, 1.5, 4.0, 4.0, 4.0, 6.0]), 30.0);
        assert_eq!(tie_term(&[]), 0.0);
    }

    #[test]
    fn signif_as_r() {
        // R: signif(0.0390625, 2) = 0.039; signif(0.0625, 2) = 0.062; signif(123456, 2) = 120000
        assert_eq!(signif(0.0390625, 2), 0.039);
        assert_eq!(signif(0.0625, 2), 0.062);
        assert_eq!(signif(123456.0, 2), 120000.0);
    }

    #[test]
    fn median_of_sorted() {
        assert_eq!(median_sorted(&[1.0, 2.0, 10.0]), 2.0);
        assert_eq!(median_sorted(&[1.0, 2.0, 3.0, 10.0]), 2.5);
        assert_eq!(median_sorted(&[f64::MAX, f64::MAX]), f64::MAX);
    }
}
