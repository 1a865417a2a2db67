//! The Kruskal–Wallis test of k independent samples, with the effect size ε²,
//! Dunn's post-hoc z tests and pairwise Mann–Whitney tests.
//!
//! With midranks rᵢ of the N pooled values, Rⱼ the rank sum and nⱼ the size of
//! group j, and Σ(t³ − t) the tie term of the pooled sample:
//!
//! ```text
//! H  = [12 / (N(N + 1)) Σⱼ Rⱼ²/nⱼ − 3(N + 1)] / [1 − Σ(t³ − t)/(N³ − N)],  df = k − 1
//! ε² = H (N + 1) / (N² − 1) = H / (N − 1)
//! ```
//!
//! p = P(χ²_(k−1) > H) (R's `kruskal.test`, SciPy's `kruskal`). ε² is the
//! rank-based effect size of Tomczak & Tomczak (2014).
//!
//! Dunn's test (Dunn 1964) compares the mean ranks R̄ⱼ = Rⱼ/nⱼ of each pair:
//!
//! ```text
//! z_ab = (R̄_a − R̄_b) / √([N(N + 1)/12 − Σ(t³ − t)/(12(N − 1))] (1/n_a + 1/n_b)),  p = 2 (1 − Φ(|z|))
//! ```
//!
//! adjusted over the k(k − 1)/2 pairs (scikit-posthocs `posthoc_dunn`).
//!
//! References: Kruskal & Wallis (1952), JASA 47, 583–621; Dunn (1964),
//! Technometrics 6, 241–252; Tomczak & Tomczak (2014), Trends Sport Sci. 21, 19–25.

use super::mann_whitney::mann_whitney;
use super::wilcoxon::normal_p;
use super::{all_pairs, tie_term, PairwiseRank, RankTestOptions, TestMethod};
use crate::stats::distributions::chisq_sf;
use crate::stats::pairwise::PAdjust;
use crate::stats::ranks::average_ranks;
use crate::stats::{check_finite, Alternative, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Result of [`kruskal_wallis`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KruskalWallis {
    /// The tie-corrected statistic H.
    pub statistic: f64,
    /// k − 1.
    pub df: f64,
    /// P(χ²_(k−1) > H).
    pub p: f64,
    /// ε² = H / (N − 1).
    pub epsilon_sq: f64,
    /// Mean rank of each group.
    pub mean_ranks: Vec<f64>,
    /// Always asymptotic (χ² approximation).
    pub method: TestMethod,
    /// Total number of values N.
    pub n: usize,
    /// Number of groups.
    pub k: usize,
}

/// Pooled midranks of the groups, with their checks.
struct Pooled {
    /// Mean rank per group.
    mean_ranks: Vec<f64>,
    sizes: Vec<usize>,
    rank_sums: Vec<f64>,
    ties: f64,
    n: usize,
}

fn pool(groups: &[&[f64]], what: &str) -> StatsResult<Pooled> {
    if groups.len() < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: groups.len() });
    }
    for g in groups {
        if g.is_empty() {
            return Err(StatsError::TooFewObservations { what: format!("{what} (a group)"), needed: 1, got: 0 });
        }
        check_finite(g, what)?;
    }
    let all: Vec<f64> = groups.iter().flat_map(|g| g.iter().copied()).collect();
    let ranks = average_ranks(&all)?;
    let ties = tie_term(&ranks);
    let mut start = 0;
    let (mut rank_sums, mut sizes) = (Vec::new(), Vec::new());
    for g in groups {
        rank_sums.push(ranks[start..start + g.len()].iter().sum::<f64>());
        sizes.push(g.len());
        start += g.len();
    }
    let mean_ranks = rank_sums.iter().zip(&sizes).map(|(r, &m)| r / m as f64).collect();
    Ok(Pooled { mean_ranks, sizes, rank_sums, ties, n: all.len() })
}

/// Kruskal–Wallis test of the groups (R: `kruskal.test(list)`; SciPy: `kruskal`).
///
/// Errors: fewer than 2 groups, an empty group, non-finite values,
/// `ZeroVariance` when all values are equal.
pub fn kruskal_wallis(groups: &[&[f64]]) -> StatsResult<KruskalWallis> {
    let what = "Kruskal–Wallis test";
    let p = pool(groups, what)?;
    let nf = p.n as f64;
    let correction = 1.0 - p.ties / (nf * nf * nf - nf);
    if correction.is_nan() || correction <= 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: all values are tied") });
    }
    let s: f64 = p.rank_sums.iter().zip(&p.sizes).map(|(r, &m)| r * r / m as f64).sum();
    let h = (12.0 * s / (nf * (nf + 1.0)) - 3.0 * (nf + 1.0)) / correction;
    let df = (groups.len() - 1) as f64;
    Ok(KruskalWallis {
        statistic: h,
        df,
        p: chisq_sf(h, df)?,
        epsilon_sq: h / ((nf * nf - 1.0) / (nf + 1.0)),
        mean_ranks: p.mean_ranks,
        method: TestMethod::Asymptotic,
        n: p.n,
        k: groups.len(),
    })
}

/// Dunn's post-hoc test with the tie-corrected variance, all pairs in the order
/// (0,1), (0,2), …, (1,2), …, p adjusted by `method`.
///
/// Errors as [`kruskal_wallis`].
pub fn dunn(groups: &[&[f64]], method: PAdjust) -> StatsResult<Vec<PairwiseRank>> {
    let what = "Dunn's test";
    let p = pool(groups, what)?;
    let nf = p.n as f64;
    let base = nf * (nf + 1.0) / 12.0 - p.ties / (12.0 * (nf - 1.0));
    if base.is_nan() || base <= 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: all values are tied") });
    }
    all_pairs(groups.len(), method, what, |a, b| {
        let se = (base * (1.0 / p.sizes[a] as f64 + 1.0 / p.sizes[b] as f64)).sqrt();
        let z = (p.mean_ranks[a] - p.mean_ranks[b]) / se;
        Ok((z, normal_p(z, Alternative::TwoSided), TestMethod::Asymptotic, None))
    })
}

/// Two-sided Mann–Whitney tests (R's defaults: exact below 50 per group
/// without ties, continuity correction) between all pairs of groups, p
/// adjusted by `method` (R: `pairwise.wilcox.test(y, g, p.adjust.method = ...)`).
///
/// Errors: fewer than 2 groups, and the errors of [`mann_whitney`] (a pair
/// whose values are all tied) as `InvalidArgument` naming the pair.
pub fn pairwise_mann_whitney(groups: &[&[f64]], method: PAdjust) -> StatsResult<Vec<PairwiseRank>> {
    let opts = RankTestOptions { conf_level: None, ..RankTestOptions::default() };
    all_pairs(groups.len(), method, "pairwise Mann–Whitney tests", |a, b| {
        let r = mann_whitney(groups[a], groups[b], &opts)?;
        Ok((r.u1, r.p, r.method, Some(r.rank_biserial)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_example() {
        // R: kruskal.test(list(c(2.9, 3.0, 2.5, 2.6, 3.2), c(3.8, 2.7, 4.0, 2.4), c(2.8, 3.4, 3.7, 2.2, 2.0)))
        // Kruskal-Wallis chi-squared = 0.77143, df = 2, p-value = 0.68
        let g: [&[f64]; 3] = [&[2.9, 3.0, 2.5, 2.6, 3.2], &[3.8, 2.7, 4.0, 2.4], &[2.8, 3.4, 3.7, 2.2, 2.0]];
        let r = kruskal_wallis(&g).unwrap();
        assert!((r.statistic - 0.771_428_571_428_571).abs() < 1e-12, "{}", r.statistic);
        assert_eq!(r.n, 14);
    }

    #[test]
    fn errors() {
        assert!(matches!(kruskal_wallis(&[&[1.0, 2.0]]), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(kruskal_wallis(&[&[1.0, 2.0], &[]]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(kruskal_wallis(&[&[1.0, 1.0], &[1.0]]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(dunn(&[&[1.0, 1.0], &[1.0]], PAdjust::Holm), Err(StatsError::ZeroVariance { .. })));
        assert!(kruskal_wallis(&[&[1.0, f64::NAN], &[1.0]]).is_err());
        assert!(pairwise_mann_whitney(&[&[1.0]], PAdjust::Holm).is_err());
    }
}
