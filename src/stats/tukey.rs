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

use super::studentized_range::{ptukey_sf, ptukey_sf_below, qtukey};
use super::{check_finite, check_len, unit_scale, StatsError, StatsResult};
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

/// One pairwise comparison reduced to its test decision at a level α, for
/// uses that keep only the decision (power by simulation): see
/// [`tukey_within_decisions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDecision {
    /// Index of the first group / level.
    pub a: usize,
    /// Index of the second group / level (a < b).
    pub b: usize,
    /// mean[a] − mean[b], as in [`TukeyPair::diff`].
    pub diff: f64,
    /// The studentized range statistic, as in [`TukeyPair::q`].
    pub q: f64,
    /// Whether [`TukeyPair::p_adj`] < α.
    pub significant: bool,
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
///
/// # Example
/// R's `TukeyHSD(aov(weight ~ group, PlantGrowth))`: trt2 − trt1 = 0.865,
/// 95 % CI [0.1738, 1.5562], p adj = .0120.
/// ```
/// use study::stats::tukey::tukey_hsd;
/// let ctrl = [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14];
/// let trt1 = [4.81, 4.17, 4.41, 3.59, 5.87, 3.83, 6.03, 4.89, 4.32, 4.69];
/// let trt2 = [6.31, 5.12, 5.54, 5.50, 5.37, 5.29, 4.92, 6.15, 5.80, 5.26];
/// let t = tukey_hsd(&[&ctrl, &trt1, &trt2], 0.95).unwrap();
/// let pair = t.pairs.iter().find(|p| (p.a, p.b) == (1, 2)).unwrap();
/// assert!((pair.diff.abs() - 0.865).abs() < 1e-12);
/// assert!((pair.p_adj - 0.012_006_424_0).abs() < 1e-9);
/// assert!((pair.ci_low.abs().min(pair.ci_high.abs()) - 0.173_783_948_6).abs() < 1e-8);
/// ```
pub fn tukey_hsd(groups: &[&[f64]], conf_level: f64) -> StatsResult<TukeyResult> {
    let pooled = pooled_groups(groups, conf_level)?;
    let se = |a: usize, b: usize| pooled.se(a, b);
    Ok(compare_all(&pooled.means, se, pooled.df, pooled.mse, conf_level)?.rescaled(1.0 / pooled.scale))
}

impl TukeyResult {
    /// The same comparisons in units `factor` times larger: differences, standard
    /// errors and intervals multiplied by `factor`, the error mean square by `factor²`
    /// (in two steps, so that it overflows only if the result does). Used to report
    /// comparisons computed on data scaled by [`unit_scale`] in the data's units.
    pub fn rescaled(mut self, factor: f64) -> TukeyResult {
        for p in &mut self.pairs {
            p.diff *= factor;
            p.se *= factor;
            p.ci_low *= factor;
            p.ci_high *= factor;
        }
        self.mse = self.mse * factor * factor;
        self
    }
}

/// [`tukey_hsd`] reduced to the decisions at level `alpha`, written to `out`
/// (cleared first) in the same pair order, with the same errors; see
/// [`tukey_within_decisions`].
pub fn tukey_hsd_decisions(
    groups: &[&[f64]],
    conf_level: f64,
    alpha: f64,
    out: &mut Vec<PairDecision>,
) -> StatsResult<()> {
    out.clear();
    let pooled = pooled_groups(groups, conf_level)?;
    let se = |a: usize, b: usize| pooled.se(a, b);
    decide_all(&pooled.means, se, pooled.df, conf_level, alpha, out)?;
    let inv = 1.0 / pooled.scale;
    out.iter_mut().for_each(|d| d.diff *= inv);
    Ok(())
}

/// Means, sizes and pooled error of independent groups (Tukey–Kramer), computed on
/// the values multiplied by `scale` (a power of two from [`unit_scale`], so that the
/// pooled sum of squares neither over- nor underflows).
struct Pooled {
    means: Vec<f64>,
    sizes: Vec<f64>,
    df: f64,
    mse: f64,
    scale: f64,
}

impl Pooled {
    /// `sqrt(MSE (1/n_a + 1/n_b))`.
    fn se(&self, a: usize, b: usize) -> f64 {
        (self.mse * (1.0 / self.sizes[a] + 1.0 / self.sizes[b])).sqrt()
    }
}

/// The checks and pooled quantities of [`tukey_hsd`].
fn pooled_groups(groups: &[&[f64]], conf_level: f64) -> StatsResult<Pooled> {
    let k = groups.len();
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: "tukey_hsd".to_string(), needed: 2, got: k });
    }
    check_conf(conf_level)?;
    for (g, ys) in groups.iter().enumerate() {
        check_len(ys, 2, &format!("tukey_hsd: group {g}"))?;
        check_finite(ys, &format!("tukey_hsd: group {g}"))?;
    }
    let scale = unit_scale(groups.iter().flat_map(|g| g.iter()));
    let mut means = Vec::with_capacity(k);
    let mut ss = 0.0;
    let mut total = 0usize;
    for ys in groups {
        let n = ys.len() as f64;
        let mean0 = ys.iter().map(|y| y * scale).sum::<f64>() / n;
        // corrected two-pass mean and sum of squares (Chan, Golub & LeVeque 1983)
        let (mut s2, mut s1) = (0.0, 0.0);
        for &y in ys.iter() {
            let d = y * scale - mean0;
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
    let sizes = groups.iter().map(|g| g.len() as f64).collect();
    Ok(Pooled { means, sizes, df, mse, scale })
}

/// Tukey comparisons of the k level means of a one-way within-subjects
/// design, with the repeated-measures error term: `se = sqrt(2 MSE / n)` for
/// every pair, where `mse` and `df` are the error mean square and degrees of
/// freedom of the repeated-measures ANOVA (for a one-way design
/// df = (n − 1)(k − 1), the level × subject interaction). This is what
/// `emmeans(aov_ez(...), ~ level, model = "univariate")` then
/// `pairs(adjust = "tukey")` reports. `df` may be fractional or infinite.
/// The means and `mse` come in the data's units; for data whose squares do not fit
/// in a double, pass those of the data scaled by [`unit_scale`] and report
/// [`TukeyResult::rescaled`] by its inverse (as the analysis plan does).
///
/// Errors: fewer than 2 means (`TooFewGroups`), n < 2 (`TooFewObservations`),
/// a non-finite mean or mse, NaN or non-positive df, mse ≤ 0 (`ZeroVariance`),
/// `conf_level` outside (0, 1).
pub fn tukey_within(means: &[f64], n: usize, mse: f64, df: f64, conf_level: f64) -> StatsResult<TukeyResult> {
    let se = within_se(means, n, mse, df, conf_level)?;
    compare_all(means, |_, _| se, df, mse, conf_level)
}

/// [`tukey_within`] reduced to what a power simulation keeps: per pair, in the
/// same order, `diff` and `q` (the same values) and whether `p_adj < alpha`,
/// decided by [`ptukey_sf_below`] (which needs the p-value only for q near
/// the critical value), written to `out` (cleared first). The same errors as
/// [`tukey_within`], the failure of the confidence intervals' critical value
/// included, so that a cohort fails here exactly when it fails there.
pub fn tukey_within_decisions(
    means: &[f64],
    n: usize,
    mse: f64,
    df: f64,
    conf_level: f64,
    alpha: f64,
    out: &mut Vec<PairDecision>,
) -> StatsResult<()> {
    out.clear();
    let se = within_se(means, n, mse, df, conf_level)?;
    decide_all(means, |_, _| se, df, conf_level, alpha, out)
}

/// The checks of [`tukey_within`] and its common `se = sqrt(2 MSE / n)`.
fn within_se(means: &[f64], n: usize, mse: f64, df: f64, conf_level: f64) -> StatsResult<f64> {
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
    Ok((2.0 * mse / n as f64).sqrt())
}

fn check_conf(conf_level: f64) -> StatsResult<()> {
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("tukey: conf_level must be in (0, 1), got {conf_level}")));
    }
    Ok(())
}

/// Pair (a, b) with standard error `se_ab`: `(diff, half, q)` with
/// `half = se_ab / √2` and `q = |diff| / half`.
fn pair_stat(means: &[f64], a: usize, b: usize, se_ab: f64) -> (f64, f64, f64) {
    let diff = means[a] - means[b];
    let half = se_ab / std::f64::consts::SQRT_2;
    (diff, half, diff.abs() / half)
}

/// The pairs a < b in output order.
fn pairs_of(k: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..k).flat_map(move |a| (a + 1..k).map(move |b| (a, b)))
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
    for (a, b) in pairs_of(k) {
        let se_ab = se(a, b);
        let (diff, half, q) = pair_stat(means, a, b, se_ab);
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
    Ok(TukeyResult { pairs, k, df, mse, conf_level })
}

/// [`compare_all`]'s pairs reduced to decisions at level `alpha`, appended to
/// `out`; fails where `compare_all` fails (`qtukey` at `conf_level`, a NaN q).
fn decide_all(
    means: &[f64],
    se: impl Fn(usize, usize) -> f64,
    df: f64,
    conf_level: f64,
    alpha: f64,
    out: &mut Vec<PairDecision>,
) -> StatsResult<()> {
    let k = means.len();
    qtukey(conf_level, k, df)?;
    for (a, b) in pairs_of(k) {
        let (diff, _, q) = pair_stat(means, a, b, se(a, b));
        let significant = ptukey_sf_below(q, k, df, alpha)?;
        out.push(PairDecision { a, b, diff, q, significant });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic, uneven data: group g, observation i.
    fn value(g: usize, i: usize) -> f64 {
        ((g * 37 + i * 11) % 17) as f64 * 0.25 + g as f64 * 0.4 + (i % 3) as f64 * 0.1
    }

    fn same(pairs: &[TukeyPair], decisions: &[PairDecision], alpha: f64) {
        assert_eq!(pairs.len(), decisions.len());
        for (p, d) in pairs.iter().zip(decisions) {
            assert_eq!((p.a, p.b), (d.a, d.b));
            assert_eq!(p.diff.to_bits(), d.diff.to_bits());
            assert_eq!(p.q.to_bits(), d.q.to_bits());
            assert_eq!(p.p_adj < alpha, d.significant, "{p:?} at {alpha}");
        }
    }

    #[test]
    fn decisions_match_the_full_comparisons() {
        let mut out = Vec::new();
        let mut significant = [0usize; 2];
        for k in 2..7 {
            for scale in [0.05, 0.3, 1.0, 4.0] {
                let means: Vec<f64> = (0..k).map(|g| value(g, 0) * scale).collect();
                for alpha in [0.05, 0.01] {
                    let full = tukey_within(&means, 12, 0.4, (11 * (k - 1)) as f64, 0.95).unwrap();
                    tukey_within_decisions(&means, 12, 0.4, (11 * (k - 1)) as f64, 0.95, alpha, &mut out).unwrap();
                    same(&full.pairs, &out, alpha);
                    let groups: Vec<Vec<f64>> =
                        (0..k).map(|g| (0..6 + g).map(|i| value(g, i) * scale + g as f64 * scale).collect()).collect();
                    let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
                    let full = tukey_hsd(&slices, 0.95).unwrap();
                    tukey_hsd_decisions(&slices, 0.95, alpha, &mut out).unwrap();
                    same(&full.pairs, &out, alpha);
                    for d in &out {
                        significant[usize::from(d.significant)] += 1;
                    }
                }
            }
        }
        assert!(significant[0] > 20 && significant[1] > 20, "both decisions occur: {significant:?}");
    }

    #[test]
    fn decisions_fail_where_the_comparisons_fail() {
        let mut out = vec![PairDecision { a: 0, b: 1, diff: 0.0, q: 0.0, significant: false }];
        let means = [1.0, 2.0, 3.0];
        let bad: [(&[f64], usize, f64, f64, f64); 6] = [
            (&means[..1], 10, 1.0, 18.0, 0.95),
            (&means, 1, 1.0, 18.0, 0.95),
            (&means, 10, 0.0, 18.0, 0.95),
            (&means, 10, 1.0, 0.0, 0.95),
            (&means, 10, f64::NAN, 18.0, 0.95),
            (&means, 10, 1.0, 18.0, 1.0),
        ];
        for (m, n, mse, df, conf) in bad {
            assert!(tukey_within(m, n, mse, df, conf).is_err());
            assert!(tukey_within_decisions(m, n, mse, df, conf, 0.05, &mut out).is_err());
            assert!(out.is_empty());
        }
        let constant = [2.0, 2.0, 2.0];
        assert!(tukey_hsd(&[&constant, &constant], 0.95).is_err());
        assert!(tukey_hsd_decisions(&[&constant, &constant], 0.95, 0.05, &mut out).is_err());
        assert!(tukey_hsd_decisions(&[&means], 0.95, 0.05, &mut out).is_err());
    }
}
