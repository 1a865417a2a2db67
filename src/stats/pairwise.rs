//! Multiplicity adjustment of p-values and pairwise paired t-tests between
//! the levels of a within-subjects factor.

use super::ttest::paired_t;
use super::{Alternative, StatsError, StatsResult};
use serde::Serialize;

/// p-value adjustment method (R: `p.adjust(method = ...)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PAdjust {
    /// Holm's step-down method (Holm 1979).
    Holm,
    /// Bonferroni: min(1, m p).
    Bonferroni,
    /// No adjustment.
    None,
}

/// Adjusts p-values for multiple comparisons as R's `p.adjust`.
///
/// With m the number of non-NaN p-values:
/// * Bonferroni: p̃ᵢ = min(1, m pᵢ);
/// * Holm: with p₍₁₎ ≤ … ≤ p₍ₘ₎ sorted ascending (ties in input order),
///   p̃₍ᵢ₎ = min(1, maxⱼ≤ᵢ (m − j + 1) p₍ⱼ₎);
/// * None: unchanged.
///
/// NaN entries stay NaN and do not count towards m (R's handling of `NA`).
/// The output has the input's order.
pub fn p_adjust(ps: &[f64], method: PAdjust) -> Vec<f64> {
    let mut out = ps.to_vec();
    let valid: Vec<usize> = (0..ps.len()).filter(|&i| !ps[i].is_nan()).collect();
    let m = valid.len() as f64;
    match method {
        PAdjust::None => {}
        PAdjust::Bonferroni => {
            for &i in &valid {
                out[i] = (m * ps[i]).min(1.0);
            }
        }
        PAdjust::Holm => {
            let mut order = valid;
            // Stable sort: equal p-values keep their input order, as R's order().
            order.sort_by(|&i, &j| ps[i].total_cmp(&ps[j]));
            let mut running = f64::NEG_INFINITY;
            for (rank, &i) in order.iter().enumerate() {
                running = running.max((m - rank as f64) * ps[i]);
                out[i] = running.min(1.0);
            }
        }
    }
    out
}

/// One comparison of [`pairwise_paired_t`]: level `a` against level `b`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairwiseT {
    /// Index of the first level.
    pub a: usize,
    /// Index of the second level.
    pub b: usize,
    /// Paired t statistic of the differences level a − level b.
    pub t: f64,
    /// n − 1.
    pub df: f64,
    /// Unadjusted two-sided p-value.
    pub p: f64,
    /// p-value adjusted over all pairs with the chosen method.
    pub p_adj: f64,
    /// Mean of level a − level b.
    pub mean_diff: f64,
    /// Lower limit of the two-sided 95% CI of mean_diff (unadjusted).
    pub ci_low: f64,
    /// Upper limit of the two-sided 95% CI of mean_diff (unadjusted).
    pub ci_high: f64,
}

/// Two-sided paired t-tests between all pairs of levels, in the order
/// (0,1), (0,2), …, (0,k−1), (1,2), …, with p-values adjusted by `method`
/// over the k(k−1)/2 tests (R: `pairwise.t.test(y, g, paired = TRUE,
/// p.adjust.method = ...)`; t, df and CI as `t.test(paired = TRUE)` per pair).
///
/// `levels[j][i]` is subject i's value at level j. Errors: fewer than 2
/// levels (`TooFewGroups`), levels of different lengths (`LengthMismatch`),
/// and any error of [`paired_t`] for a pair (too few subjects, non-finite
/// values, identical differences).
pub fn pairwise_paired_t(levels: &[&[f64]], method: PAdjust) -> StatsResult<Vec<PairwiseT>> {
    let what = "pairwise paired t-tests";
    if levels.len() < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: levels.len() });
    }
    let n = levels[0].len();
    if let Some(l) = levels.iter().find(|l| l.len() != n) {
        return Err(StatsError::LengthMismatch { what: what.into(), a: n, b: l.len() });
    }
    let mut out = Vec::with_capacity(levels.len() * (levels.len() - 1) / 2);
    for a in 0..levels.len() {
        for b in a + 1..levels.len() {
            let r = paired_t(levels[a], levels[b], Alternative::TwoSided, 0.95)?;
            out.push(PairwiseT {
                a,
                b,
                t: r.t,
                df: r.df,
                p: r.p,
                p_adj: r.p,
                mean_diff: r.mean_diff,
                ci_low: r.ci_low,
                ci_high: r.ci_high,
            });
        }
    }
    let ps: Vec<f64> = out.iter().map(|r| r.p).collect();
    for (r, q) in out.iter_mut().zip(p_adjust(&ps, method)) {
        r.p_adj = q;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_adjust_matches_r() {
        // R: p.adjust(c(0.01, 0.04, 0.03, 0.005, NA), "holm")
        //    = 0.030 0.060 0.060 0.020 NA ; "bonferroni" = 0.04 0.16 0.12 0.02 NA
        let p = [0.01, 0.04, 0.03, 0.005, f64::NAN];
        let holm = p_adjust(&p, PAdjust::Holm);
        let want = [0.03, 0.06, 0.06, 0.02];
        for (g, w) in holm.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{holm:?}");
        }
        assert!(holm[4].is_nan());
        let bonf = p_adjust(&p, PAdjust::Bonferroni);
        for (g, w) in bonf.iter().zip([0.04, 0.16, 0.12, 0.02]) {
            assert!((g - w).abs() < 1e-15, "{bonf:?}");
        }
        assert_eq!(p_adjust(&[0.5, 0.9], PAdjust::Bonferroni), vec![1.0, 1.0]);
        assert_eq!(p_adjust(&[0.2, 0.3], PAdjust::None), vec![0.2, 0.3]);
        assert!(p_adjust(&[], PAdjust::Holm).is_empty());
    }

    #[test]
    fn pairwise_errors() {
        let x = [1.0, 2.0, 3.0];
        assert!(matches!(pairwise_paired_t(&[&x], PAdjust::Holm), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(pairwise_paired_t(&[&x, &[1.0, 2.0]], PAdjust::Holm), Err(StatsError::LengthMismatch { .. })));
    }
}
