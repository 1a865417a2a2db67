//! The Friedman test of k related samples (n blocks × k treatments), with
//! Kendall's coefficient of concordance W, the Iman–Davenport F beside it,
//! and pairwise Wilcoxon signed-rank tests between the treatments.
//!
//! With rᵢⱼ the midrank of treatment j within block i, Rⱼ = Σᵢ rᵢⱼ and Σ(t³ − t)
//! the tie term summed over the blocks:
//!
//! ```text
//! χ²_F = 12 Σⱼ (Rⱼ − n(k + 1)/2)² / [n k (k + 1) − Σ(t³ − t)/(k − 1)],  df = k − 1
//! W    = χ²_F / (n (k − 1))
//! F_ID = (n − 1) χ²_F / (n (k − 1) − χ²_F),  df = (k − 1, (n − 1)(k − 1))
//! ```
//!
//! p = P(χ²_(k−1) > χ²_F) (R's `friedman.test`); W is pingouin's tie-corrected
//! `friedman` W; F_ID is the Iman & Davenport (1980) statistic (pingouin's
//! `method="f"` F), referred here to F with the integer df of Iman & Davenport
//! (pingouin uses df₁ = k − 1 − 2/n). With W = 1 F_ID is infinite and its p 0.
//!
//! References: Friedman (1937), JASA 32, 675–701; Kendall & Babington Smith
//! (1939); Iman & Davenport (1980), Commun. Stat. A 9, 571–595; Hollander,
//! Wolfe & Chicken (2014) §7.1.

use super::wilcoxon::{wilcoxon_paired, ZeroMethod};
use super::{all_pairs, check_layout, tie_term, PairwiseRank, RankTestOptions, TestMethod};
use crate::stats::distributions::{chisq_sf, f_sf};
use crate::stats::pairwise::PAdjust;
use crate::stats::ranks::average_ranks;
use crate::stats::{check_finite, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Result of [`friedman`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Friedman {
    /// The statistic χ²_F.
    pub statistic: f64,
    /// k − 1.
    pub df: f64,
    /// P(χ²_(k−1) > χ²_F).
    pub p: f64,
    /// Kendall's W, the effect size.
    pub kendall_w: f64,
    /// The Iman–Davenport F statistic (infinite for W = 1).
    pub iman_davenport_f: f64,
    /// Numerator df of F_ID, k − 1.
    pub iman_davenport_df1: f64,
    /// Denominator df of F_ID, (n − 1)(k − 1).
    pub iman_davenport_df2: f64,
    /// p-value of F_ID.
    pub iman_davenport_p: f64,
    /// Rank sums Rⱼ of the treatments.
    pub rank_sums: Vec<f64>,
    /// Always asymptotic (χ² and F approximations).
    pub method: TestMethod,
    /// Number of blocks.
    pub n: usize,
    /// Number of treatments.
    pub k: usize,
}

/// Treatments up to which a block is ranked by counting (k² comparisons).
const SMALL_K: usize = 16;

/// Friedman test on `values`, n blocks × k treatments in row-major order
/// (block i, treatment j at i·k + j), as R's `friedman.test(matrix)`.
///
/// Errors: `LengthMismatch` unless values has n·k entries, fewer than 2 blocks
/// (`TooFewObservations`) or 2 treatments (`TooFewGroups`), non-finite values,
/// `ZeroVariance` when every block is entirely tied.
pub fn friedman(values: &[f64], n: usize, k: usize) -> StatsResult<Friedman> {
    let what = "Friedman test";
    check_layout(values, n, k, what)?;
    check_finite(values, what)?;
    let (nf, kf) = (n as f64, k as f64);
    let mut rank_sums = vec![0.0; k];
    let mut ties = 0.0;
    if k <= SMALL_K {
        // midranks by counting (no sort, no allocation): value j has rank
        // 1 + #{less} + (#{equal} − 1)/2, and a run of t ties adds t³ − t =
        // Σ over its members of (t² − 1) to the tie term — the numbers
        // `average_ranks` and `tie_term` give, exactly (halves and integers)
        for block in values.chunks(k) {
            for (j, &x) in block.iter().enumerate() {
                let (mut less, mut equal) = (0usize, 0usize);
                for &y in block {
                    less += usize::from(y < x);
                    equal += usize::from(y == x);
                }
                rank_sums[j] += (2 * less + equal + 1) as f64 / 2.0;
                ties += (equal * equal - 1) as f64;
            }
        }
    } else {
        for block in values.chunks(k) {
            let r = average_ranks(block)?;
            for (s, v) in rank_sums.iter_mut().zip(&r) {
                *s += v;
            }
            ties += tie_term(&r);
        }
    }
    let centre = nf * (kf + 1.0) / 2.0;
    let ss: f64 = rank_sums.iter().map(|r| (r - centre) * (r - centre)).sum();
    let denom = nf * kf * (kf + 1.0) - ties / (kf - 1.0);
    if denom.is_nan() || denom <= 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: every block is tied") });
    }
    let chisq = 12.0 * ss / denom;
    let df = kf - 1.0;
    let kendall_w = chisq / (nf * (kf - 1.0));
    let (df1, df2) = (kf - 1.0, (nf - 1.0) * (kf - 1.0));
    let rest = nf * (kf - 1.0) - chisq;
    let (f, f_p) = if rest <= 0.0 {
        (f64::INFINITY, 0.0)
    } else {
        let f = (nf - 1.0) * chisq / rest;
        (f, f_sf(f, df1, df2)?)
    };
    Ok(Friedman {
        statistic: chisq,
        df,
        p: chisq_sf(chisq, df)?,
        kendall_w,
        iman_davenport_f: f,
        iman_davenport_df1: df1,
        iman_davenport_df2: df2,
        iman_davenport_p: f_p,
        rank_sums,
        method: TestMethod::Asymptotic,
        n,
        k,
    })
}

/// Two-sided Wilcoxon signed-rank tests (R's defaults: zeros dropped, exact
/// below 50 pairs without ties or zeros, continuity correction) between all
/// pairs of treatments, in the order (0,1), (0,2), …, (1,2), …, with p adjusted
/// by `method` (R: `pairwise.wilcox.test(y, g, paired = TRUE,
/// p.adjust.method = ...)`). `levels[j]` holds treatment j of every block.
///
/// Errors: fewer than 2 treatments, treatments of different lengths, and the
/// errors of [`wilcoxon_paired`] (a pair whose differences are all zero), as
/// `InvalidArgument` naming the pair.
pub fn pairwise_wilcoxon_paired(levels: &[&[f64]], method: PAdjust) -> StatsResult<Vec<PairwiseRank>> {
    let opts = RankTestOptions { conf_level: None, ..RankTestOptions::default() };
    all_pairs(levels.len(), method, "pairwise Wilcoxon tests", |a, b| {
        let r = wilcoxon_paired(levels[a], levels[b], ZeroMethod::Wilcox, &opts)?;
        Ok((r.w_plus, r.p, r.method, Some(r.rank_biserial)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_example() {
        // R: friedman.test(matrix(c(1, 2, 3,  1, 3, 2,  1, 2, 3,  2, 1, 3), 4, byrow = TRUE))
        // Friedman chi-squared = 4.5, df = 2, p-value = 0.1054
        let r = friedman(&[1.0, 2.0, 3.0, 1.0, 3.0, 2.0, 1.0, 2.0, 3.0, 2.0, 1.0, 3.0], 4, 3).unwrap();
        assert!((r.statistic - 4.5).abs() < 1e-12);
        assert!((r.p - (-2.25f64).exp()).abs() < 1e-14);
        assert_eq!(r.rank_sums, vec![5.0, 8.0, 11.0]);
    }

    #[test]
    fn errors() {
        assert!(matches!(friedman(&[1.0; 6], 3, 3), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(friedman(&[1.0; 6], 3, 2), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(friedman(&[1.0, 2.0], 1, 2), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(friedman(&[1.0, 2.0, 3.0], 3, 1), Err(StatsError::TooFewGroups { .. })));
        assert!(friedman(&[1.0, f64::NAN, 2.0, 3.0], 2, 2).is_err());
        // perfect concordance: W = 1, F infinite
        let r = friedman(&[1.0, 2.0, 3.0, 1.0, 2.0, 3.0], 2, 3).unwrap();
        assert_eq!(r.kendall_w, 1.0);
        assert_eq!((r.iman_davenport_f, r.iman_davenport_p), (f64::INFINITY, 0.0));
        assert!(pairwise_wilcoxon_paired(&[&[1.0, 2.0]], PAdjust::Holm).is_err());
    }
}
