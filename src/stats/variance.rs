//! Tests of equal variances across groups: Levene's test (deviations from
//! the group means) and the Brown–Forsythe test (deviations from the group
//! medians).
//!
//! With zᵢⱼ = |yᵢⱼ − cᵢ| for the centre cᵢ of group i (mean or median), the
//! statistic is the one-way ANOVA F of the zᵢⱼ:
//!
//! ```text
//! F = [Σᵢ nᵢ (z̄ᵢ − z̄)² / (k − 1)] / [Σᵢ Σⱼ (zᵢⱼ − z̄ᵢ)² / (N − k)],  df = (k − 1, N − k)
//! ```
//!
//! p = P(F(k − 1, N − k) > F). Same values as R `car::leveneTest(y ~ g,
//! center = mean | median)` and SciPy `scipy.stats.levene(..., center = "mean" |
//! "median")`; car's default centre is the median, SciPy's too.
//!
//! References: Levene (1960), in *Contributions to Probability and Statistics*,
//! 278–292; Brown & Forsythe (1974), JASA 69, 364–367.

use super::anova::one_way_anova;
use super::descriptive::mean_unchecked;
use super::nonparametric::median_sorted;
use super::{check_finite, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// The centre the absolute deviations are taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LeveneCenter {
    /// Group means (Levene 1960).
    Mean,
    /// Group medians (Brown & Forsythe 1974; the default of car and SciPy).
    #[default]
    Median,
}

/// Result of [`levene`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Levene {
    /// The F statistic of the absolute deviations.
    pub statistic: f64,
    /// k − 1.
    pub df1: f64,
    /// N − k.
    pub df2: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
    /// The centre used.
    pub center: LeveneCenter,
    /// Total number of values N.
    pub n: usize,
    /// Number of groups k.
    pub k: usize,
}

/// Levene's (`Mean`) or the Brown–Forsythe (`Median`) test of equal variances.
///
/// Errors: fewer than 2 groups, an empty group, no within-group degrees of
/// freedom (N ≤ k), non-finite values, `ZeroVariance` when the absolute
/// deviations do not vary within the groups (every group of size ≤ 2 with the
/// median, constant groups).
pub fn levene(groups: &[&[f64]], center: LeveneCenter) -> StatsResult<Levene> {
    let what = match center {
        LeveneCenter::Mean => "Levene's test",
        LeveneCenter::Median => "Brown–Forsythe test",
    };
    if groups.len() < 2 {
        return Err(StatsError::TooFewGroups { what: what.into(), needed: 2, got: groups.len() });
    }
    let mut deviations = Vec::with_capacity(groups.len());
    for g in groups {
        if g.is_empty() {
            return Err(StatsError::TooFewObservations { what: format!("{what} (a group)"), needed: 1, got: 0 });
        }
        check_finite(g, what)?;
        let c = match center {
            LeveneCenter::Mean => mean_unchecked(g),
            LeveneCenter::Median => {
                let mut s = g.to_vec();
                s.sort_by(f64::total_cmp);
                median_sorted(&s)
            }
        };
        let z: Vec<f64> = g.iter().map(|y| (y - c).abs()).collect();
        if z.iter().any(|v| !v.is_finite()) {
            return Err(StatsError::TooLarge { what: format!("{what}: deviations from the centre") });
        }
        deviations.push(z);
    }
    let refs: Vec<&[f64]> = deviations.iter().map(Vec::as_slice).collect();
    let a = one_way_anova(&refs).map_err(|e| match e {
        StatsError::ZeroVariance { .. } => {
            StatsError::ZeroVariance { what: format!("{what}: the deviations do not vary within the groups") }
        }
        other => other,
    })?;
    Ok(Levene { statistic: a.f, df1: a.df1, df2: a.df2, p: a.p, center, n: a.n, k: a.k })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_example() {
        // deviations from the medians: {1, 0, 1} and {2, 0, 2}; F = 1.5 / (8/3 / 4) ... computed by hand
        let r = levene(&[&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.0]], LeveneCenter::Median).unwrap();
        // z̄ = (2/3, 4/3), SSb = 3·(1/3)²·2 = 2/3, SSw = 2/3 + 8/3 = 10/3, F = (2/3) / (10/3 / 4) = 0.8
        assert!((r.statistic - 0.8).abs() < 1e-12);
        assert_eq!((r.df1, r.df2), (1.0, 4.0));
    }

    #[test]
    fn errors() {
        assert!(matches!(levene(&[&[1.0, 2.0]], LeveneCenter::Mean), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(levene(&[&[1.0, 2.0], &[]], LeveneCenter::Mean), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(
            levene(&[&[1.0, 3.0], &[2.0, 6.0]], LeveneCenter::Median),
            Err(StatsError::ZeroVariance { .. })
        ));
        assert!(levene(&[&[1.0, f64::NAN], &[1.0, 2.0]], LeveneCenter::Mean).is_err());
    }
}
