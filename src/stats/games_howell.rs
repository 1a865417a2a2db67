//! The Games–Howell post-hoc comparisons of all pairs of k group means,
//! for unequal variances (and sizes): Welch's t for each pair referred to the
//! studentized range distribution.
//!
//! For groups a, b with means x̄, variances s² (n − 1) and sizes n:
//!
//! ```text
//! diff = x̄_a − x̄_b,   se = √(s_a²/n_a + s_b²/n_b),   t = diff / se
//! df   = se⁴ / [(s_a²/n_a)²/(n_a − 1) + (s_b²/n_b)²/(n_b − 1)]     (Welch–Satterthwaite)
//! p    = P(Q_(k, df) > √2 |t|)
//! CI   = diff ± q_(conf; k, df) · se / √2
//! ```
//!
//! with Hedges' g of the pair (pooled SD, J = 1 − 3/(4(n_a + n_b) − 9)) as the
//! effect size. p, t, df and g as pingouin's `pairwise_gameshowell`; the
//! simultaneous interval is that of Games & Howell (1976).
//!
//! References: Games & Howell (1976), J. Educ. Stat. 1, 113–125; pingouin
//! `pairwise_gameshowell`.

use super::descriptive::{check_conf_level, mean_unchecked, variance_unchecked};
use super::studentized_range::{ptukey_sf, qtukey};
use super::{check_finite, scaled, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// One comparison of [`games_howell`], oriented as group a − group b.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GamesHowellPair {
    /// Index of the first group.
    pub a: usize,
    /// Index of the second group (a < b).
    pub b: usize,
    /// mean_a − mean_b.
    pub diff: f64,
    /// Standard error of diff, √(s_a²/n_a + s_b²/n_b).
    pub se: f64,
    /// Welch's t = diff / se, the statistic.
    pub statistic: f64,
    /// Welch–Satterthwaite degrees of freedom.
    pub df: f64,
    /// P(Q_(k, df) > √2 |t|), adjusted for the k(k − 1)/2 comparisons.
    pub p_adj: f64,
    /// Lower limit of the simultaneous interval of diff.
    pub ci_low: f64,
    /// Upper limit of the simultaneous interval of diff.
    pub ci_high: f64,
    /// Hedges' g of the pair.
    pub hedges_g: f64,
}

/// All Games–Howell comparisons.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GamesHowell {
    /// Pairs in the order (0,1), (0,2), …, (0,k−1), (1,2), …
    pub pairs: Vec<GamesHowellPair>,
    /// Number of groups.
    pub k: usize,
    /// Family-wise confidence level of the intervals.
    pub conf_level: f64,
}

/// Games–Howell comparisons of the groups (pingouin `pairwise_gameshowell`).
///
/// Errors: fewer than 2 groups, a group with fewer than 2 values, non-finite
/// values, a conf_level outside (0, 1), `ZeroVariance` when both groups of a
/// pair are constant (se = 0).
pub fn games_howell(groups: &[&[f64]], conf_level: f64) -> StatsResult<GamesHowell> {
    let what = "Games–Howell test";
    let k = groups.len();
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: k });
    }
    for g in groups {
        if g.len() < 2 {
            return Err(StatsError::TooFewObservations { what: format!("{what} (a group)"), needed: 2, got: g.len() });
        }
        check_finite(g, what)?;
    }
    check_conf_level(conf_level)?;
    // Computed on data scaled by a power of two (exact) so that no variance
    // over- or underflows; values in the data's units are scaled back.
    let sc = unit_scale(groups.iter().flat_map(|g| g.iter()));
    let inv = 1.0 / sc;
    let stats: Vec<(f64, f64, f64)> = groups
        .iter()
        .map(|g| {
            let g = scaled(g, sc);
            let m = mean_unchecked(&g);
            (m, variance_unchecked(&g, m), g.len() as f64)
        })
        .collect();
    let mut pairs = Vec::new();
    for a in 0..k {
        for b in a + 1..k {
            let ((ma, va, na), (mb, vb, nb)) = (stats[a], stats[b]);
            let (wa, wb) = (va / na, vb / nb);
            let se = (wa + wb).sqrt();
            if se.is_nan() || se <= 0.0 {
                return Err(StatsError::ZeroVariance { what: format!("{what}: groups {a} and {b} are both constant") });
            }
            let diff = ma - mb;
            let t = diff / se;
            let df = (wa + wb) * (wa + wb) / (wa * wa / (na - 1.0) + wb * wb / (nb - 1.0));
            let p_adj = ptukey_sf(std::f64::consts::SQRT_2 * t.abs(), k, df)?.clamp(0.0, 1.0);
            let half = qtukey(conf_level, k, df)? * se / std::f64::consts::SQRT_2;
            let pooled = ((na - 1.0) * va + (nb - 1.0) * vb) / (na + nb - 2.0);
            let hedges_g = diff / pooled.sqrt() * (1.0 - 3.0 / (4.0 * (na + nb) - 9.0));
            pairs.push(GamesHowellPair {
                a,
                b,
                diff: diff * inv,
                se: se * inv,
                statistic: t,
                df,
                p_adj,
                ci_low: (diff - half) * inv,
                ci_high: (diff + half) * inv,
                hedges_g,
            });
        }
    }
    Ok(GamesHowell { pairs, k, conf_level })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_groups_is_welch_with_the_range_distribution() {
        let (x, y) = ([1.0, 2.0, 3.0, 4.0], [2.0, 4.0, 6.0, 8.0, 10.0]);
        let r = games_howell(&[&x, &y], 0.95).unwrap();
        let p = &r.pairs[0];
        // for k = 2, Q = √2 |T|: Welch's t-test, its p and its interval
        let welch = crate::stats::ttest::welch_t(&x, &y, crate::stats::Alternative::TwoSided, 0.95).unwrap();
        assert!((p.statistic - welch.t).abs() < 1e-12, "{} vs {}", p.statistic, welch.t);
        assert!((p.df - welch.df).abs() < 1e-12);
        assert!((p.hedges_g - welch.hedges_g).abs() < 1e-12);
        assert!((p.p_adj - welch.p).abs() < 1e-9, "{} vs {}", p.p_adj, welch.p);
        assert!((p.ci_low - welch.ci_low).abs() < 1e-8 && (p.ci_high - welch.ci_high).abs() < 1e-8);
    }

    #[test]
    fn errors() {
        assert!(matches!(games_howell(&[&[1.0, 2.0]], 0.95), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(games_howell(&[&[1.0, 2.0], &[1.0]], 0.95), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(games_howell(&[&[1.0, 1.0], &[2.0, 2.0]], 0.95), Err(StatsError::ZeroVariance { .. })));
        assert!(games_howell(&[&[1.0, 2.0], &[1.0, 3.0]], 1.5).is_err());
    }
}
