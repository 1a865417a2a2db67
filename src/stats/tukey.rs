//! Tukey post-hoc comparisons of all pairs of means: between subjects
//! ([`tukey_hsd`], Tukey–Kramer for unequal group sizes) and within subjects
//! with the repeated-measures error term ([`tukey_within`]).
//!
//! For means m_0 … m_(k−1) with a common error variance estimate MSE on `df`
//! degrees of freedom, each pair (a, b), a < b, gets
//!
//! ```text
//! diff  = m_a − m_b
//! q     = |diff| / (se / √2)                (studentized range statistic)
//! p_adj = P(Q_(k, df) > q)                  (studentized range upper tail)
//! CI    = diff ± q_(conf; k, df) · se / √2  (simultaneous, family-wise conf)
//! ```
//!
//! with the standard error `se` of the difference given by the design. The
//! distribution functions are [`super::studentized_range`].
//!
//! References: Tukey (1953), *The problem of multiple comparisons*; Kramer
//! (1956), Biometrics 12, 307–310 (unequal n); R `TukeyHSD`, SciPy
//! `scipy.stats.tukey_hsd`, and for the within-subjects case R
//! `emmeans(afex::aov_ez(...), ~ level, model = "univariate")` followed by
//! `pairs(adjust = "tukey")`.

use super::studentized_range::{ptukey_sf, qtukey};
use super::{check_finite, check_len, StatsError, StatsResult};
use serde::Serialize;

/// One pairwise comparison, oriented as `mean[a] − mean[b]` (the emmeans
/// `pairs()` orientation "A − B"; R's `TukeyHSD` reports `b − a`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TukeyPair {
    /// Index of the first group / level.
    pub a: usize,
    /// Index of the second group / level (a < b).
    pub b: usize,
    /// mean[a] − mean[b].
    pub diff: f64,
    /// Standard error of the difference.
    pub se: f64,
    /// Degrees of freedom of the error term.
    pub df: f64,
    /// Studentized range statistic |diff| / (se / √2).
    pub q: f64,
    /// Tukey-adjusted p-value P(Q > q) for k means.
    pub p_adj: f64,
    /// Lower limit of the simultaneous confidence interval for diff.
    pub ci_low: f64,
    /// Upper limit of the simultaneous confidence interval for diff.
    pub ci_high: f64,
}

/// All pairwise Tukey comparisons of k means.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TukeyResult {
    /// Pairs in the order (0,1), (0,2), …, (0,k−1), (1,2), …, (k−2,k−1).
    pub pairs: Vec<TukeyPair>,
    /// Number of means compared.
    pub k: usize,
    /// Error degrees of freedom.
    pub df: f64,
    /// Error mean square used for the standard errors.
    pub mse: f64,
    /// Family-wise confidence level of the intervals.
    pub conf_level: f64,
}

/// Tukey's HSD for independent groups, in the Tukey–Kramer form for unequal
/// sizes: MSE is the pooled within-group variance
/// `Σ_g Σ_i (y_gi − ȳ_g)² / (N − k)` on df = N − k, and
/// `se = sqrt(MSE (1/n_a + 1/n_b))`. Matches R's `TukeyHSD(aov(y ~ g))` and
/// SciPy's `tukey_hsd(*groups)`.
///
/// Errors: fewer than 2 groups (`TooFewGroups`), a group with fewer than 2
/// values (`TooFewObservations`), a non-finite value (`NonFinite`), all
/// groups constant (`ZeroVariance`), `conf_level` outside (0, 1).
pub fn tukey_hsd(groups: &[&[f64]], conf_level: f64) -> StatsResult<TukeyResult> {
    let k = groups.len();
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: "tukey_hsd".to_string(), needed: 2, got: k });
    }
    check_conf(conf_level)?;
    let mut means = Vec::with_capacity(k);
    let mut ss = 0.0;
    let mut total = 0usize;
    for (g, ys) in groups.iter().enumerate() {
        check_len(ys, 2, &format!("tukey_hsd: group {g}"))?;
        check_finite(ys, &format!("tukey_hsd: group {g}"))?;
        let n = ys.len() as f64;
        let mean0 = ys.iter().sum::<f64>() / n;
        // corrected two-pass mean and sum of squares (Chan, Golub & LeVeque 1983)
        let (mut s2, mut s1) = (0.0, 0.0);
        for &y in ys.iter() {
            let d = y - mean0;
            s2 += d * d;
            s1 += d;
        }
        ss += s2 - s1 * s1 / n;
        means.push(mean0 + s1 / n);
        total += ys.len();
    }
    let df = (total - k) as f64;
    let mse = ss / df;
    if mse.is_nan() || mse <= 0.0 {
        return Err(StatsError::ZeroVariance { what: "tukey_hsd: pooled within-group variance".to_string() });
    }
    let sizes: Vec<f64> = groups.iter().map(|g| g.len() as f64).collect();
    compare_all(&means, |a, b| (mse * (1.0 / sizes[a] + 1.0 / sizes[b])).sqrt(), df, mse, conf_level)
}

/// Tukey comparisons of the k level means of a one-way within-subjects
/// design, with the repeated-measures error term: `se = sqrt(2 MSE / n)` for
/// every pair, where `mse` and `df` are the error mean square and degrees of
/// freedom of the repeated-measures ANOVA (for a one-way design
/// df = (n − 1)(k − 1), the level × subject interaction). This is what
/// `emmeans(aov_ez(...), ~ level, model = "univariate")` then
/// `pairs(adjust = "tukey")` reports. `df` may be fractional or infinite.
///
/// Errors: fewer than 2 means (`TooFewGroups`), n < 2 (`TooFewObservations`),
/// a non-finite mean or mse, NaN or non-positive df, mse ≤ 0 (`ZeroVariance`),
/// `conf_level` outside (0, 1).
pub fn tukey_within(means: &[f64], n: usize, mse: f64, df: f64, conf_level: f64) -> StatsResult<TukeyResult> {
    let k = means.len();
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: "tukey_within".to_string(), needed: 2, got: k });
    }
    if n < 2 {
        return Err(StatsError::TooFewObservations { what: "tukey_within: subjects".to_string(), needed: 2, got: n });
    }
    check_finite(means, "tukey_within: means")?;
    check_finite(&[mse], "tukey_within: mse")?;
    if df.is_nan() || df <= 0.0 {
        return Err(StatsError::InvalidArgument(format!("tukey_within: df must be > 0, got {df}")));
    }
    if mse <= 0.0 {
        return Err(StatsError::ZeroVariance { what: "tukey_within: error mean square".to_string() });
    }
    check_conf(conf_level)?;
    let se = (2.0 * mse / n as f64).sqrt();
    compare_all(means, |_, _| se, df, mse, conf_level)
}

fn check_conf(conf_level: f64) -> StatsResult<()> {
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("tukey: conf_level must be in (0, 1), got {conf_level}")));
    }
    Ok(())
}

/// All pairs a < b with the standard error `se(a, b)` of mean[a] − mean[b].
fn compare_all(
    means: &[f64],
    se: impl Fn(usize, usize) -> f64,
    df: f64,
    mse: f64,
    conf_level: f64,
) -> StatsResult<TukeyResult> {
    let k = means.len();
    let q_crit = qtukey(conf_level, k, df)?;
    let mut pairs = Vec::with_capacity(k * (k - 1) / 2);
    for a in 0..k {
        for b in a + 1..k {
            let diff = means[a] - means[b];
            let se_ab = se(a, b);
            let half = se_ab / std::f64::consts::SQRT_2;
            let q = diff.abs() / half;
            let p_adj = ptukey_sf(q, k, df)?;
            pairs.push(TukeyPair {
                a,
                b,
                diff,
                se: se_ab,
                df,
                q,
                p_adj,
                ci_low: diff - q_crit * half,
                ci_high: diff + q_crit * half,
            });
        }
    }
    Ok(TukeyResult { pairs, k, df, mse, conf_level })
}
