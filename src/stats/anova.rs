//! One-way between-subjects analysis of variance: the classical F test
//! (equal variances assumed) and Welch's heteroscedastic F test.
//!
//! All sums of squares are computed from centred two-pass sums (group means
//! first, refined by a correction pass, then sums of squared deviations), never
//! from "sum of squares minus square of sum" formulas, and on data shifted by
//! one of its own values (exact by Sterbenz's lemma when the data share a large
//! offset), so the means are never rounded to the offset's precision. Data with a
//! large common offset keep every digit their double representation carries (the
//! NIST StRD SmLs datasets with values like 1000000000000.4 are the reference test).

use super::distributions::f_sf;
use super::{check_finite, scaled, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// Result of the classical one-way ANOVA ([`one_way_anova`]).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct OneWayAnova {
    /// F = MS_between / MS_within.
    #[serde(rename = "F")]
    pub f: f64,
    /// Numerator degrees of freedom, k − 1.
    pub df1: f64,
    /// Denominator degrees of freedom, N − k.
    pub df2: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
    /// SS_between = Σ_i n_i (x̄_i − x̄)².
    pub ss_between: f64,
    /// SS_within = Σ_i Σ_j (x_ij − x̄_i)².
    pub ss_within: f64,
    /// SS_total = SS_between + SS_within (= Σ (x − x̄)²).
    pub ss_total: f64,
    /// MS_between = SS_between / df1.
    pub ms_between: f64,
    /// MS_within = SS_within / df2.
    pub ms_within: f64,
    /// η² = SS_between / SS_total.
    pub eta_sq: f64,
    /// ω² = (SS_between − df1·MS_within) / (SS_total + MS_within); negative when F < 1
    /// (reported as computed, not truncated at 0).
    pub omega_sq: f64,
    /// Number of groups.
    pub k: usize,
    /// Total number of observations.
    pub n: usize,
}

/// Result of Welch's one-way ANOVA ([`welch_anova`]).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct WelchAnova {
    /// Welch's F statistic.
    #[serde(rename = "F")]
    pub f: f64,
    /// Numerator degrees of freedom, k − 1.
    pub df1: f64,
    /// Denominator degrees of freedom (fractional), 1 / (3·A) with A defined in [`welch_anova`].
    pub df2: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
}

/// Mean of x − `shift` over `xs` (non-empty), with one correction pass: m = Σ(x − s)/n,
/// then m += Σ((x − s) − m)/n, which removes most of the rounding error of the first
/// sum (the corrected two-pass algorithm on shifted data: Chan, Golub & LeVeque 1983,
/// The American Statistician 37, 242–247; R's `mean` refines the same way).
pub(crate) fn shifted_mean(xs: &[f64], shift: f64) -> f64 {
    let n = xs.len() as f64;
    let m = xs.iter().map(|x| x - shift).sum::<f64>() / n;
    m + xs.iter().map(|x| (x - shift) - m).sum::<f64>() / n
}

/// Σ ((x − shift) − m)²: squared deviations from the mean `shift + m`.
fn shifted_ss(xs: &[f64], shift: f64, m: f64) -> f64 {
    xs.iter().map(|x| (x - shift) - m).map(|d| d * d).sum()
}

/// Largest |x| over all groups: the scale of the rounding error carried by the data.
fn max_abs(groups: &[&[f64]]) -> f64 {
    groups.iter().flat_map(|g| g.iter()).fold(0.0_f64, |a, x| a.max(x.abs()))
}

/// True when a sum of `count` squared deviations is indistinguishable from zero
/// at the resolution of data of magnitude `scale`: every deviation would be at most
/// 8 ulps of the data (a few roundings of `x − mean`), i.e. ss ≤ count·(8·ε·scale)².
pub(crate) fn ss_is_negligible(ss: f64, count: usize, scale: f64) -> bool {
    let tol = 8.0 * f64::EPSILON * scale;
    ss <= count as f64 * tol * tol
}

/// The groups multiplied by the power of two that brings their largest |x| to
/// [0.5, 1) (exact, see [`unit_scale`]), and that power: sums of squares of the
/// scaled values neither over- nor underflow, whatever the data's units.
fn scaled_groups(groups: &[&[f64]]) -> (Vec<Vec<f64>>, f64) {
    let sc = unit_scale(groups.iter().flat_map(|g| g.iter()));
    (groups.iter().map(|g| scaled(g, sc)).collect(), sc)
}

/// Index of the first group whose values are all equal at the resolution of the
/// data (its sum of squared deviations is negligible, see [`ss_is_negligible`]):
/// the group that makes Welch's ANOVA undefined. The groups must be non-empty and finite.
pub fn first_constant_group(groups: &[&[f64]]) -> Option<usize> {
    let (owned, _) = scaled_groups(groups);
    let groups: Vec<&[f64]> = owned.iter().map(Vec::as_slice).collect();
    let scale = max_abs(&groups);
    let shift = groups.first()?.first().copied()?;
    groups
        .iter()
        .position(|g| !g.is_empty() && ss_is_negligible(shifted_ss(g, shift, shifted_mean(g, shift)), g.len(), scale))
}

fn check_groups(groups: &[&[f64]], what: &str, min_per_group: usize) -> StatsResult<()> {
    if groups.len() < 2 {
        return Err(StatsError::TooFewGroups { what: what.to_string(), needed: 2, got: groups.len() });
    }
    for (i, g) in groups.iter().enumerate() {
        if g.len() < min_per_group {
            return Err(StatsError::TooFewObservations {
                what: format!("{what} group {i}"),
                needed: min_per_group,
                got: g.len(),
            });
        }
        check_finite(g, &format!("{what} group {i}"))?;
    }
    Ok(())
}

/// Classical one-way between-subjects ANOVA (Fisher's F test, equal variances assumed).
///
/// With groups i = 1..k of sizes n_i, N = Σ n_i, group means x̄_i and grand mean
/// x̄ = Σ n_i x̄_i / N:
/// SS_between = Σ n_i (x̄_i − x̄)², SS_within = Σ_i Σ_j (x_ij − x̄_i)²,
/// df1 = k − 1, df2 = N − k, F = (SS_between/df1) / (SS_within/df2),
/// p = P(F(df1, df2) > F). Effect sizes: η² = SS_between / SS_total and
/// ω² = (SS_between − df1·MS_within) / (SS_total + MS_within) (Hays 1963).
/// Same F and p as R `oneway.test(y ~ g, var.equal = TRUE)` and `summary(aov(y ~ g))`.
///
/// Groups of one observation are allowed (they contribute to SS_between only).
///
/// # Errors
/// * [`StatsError::TooFewGroups`] for fewer than 2 groups;
/// * [`StatsError::TooFewObservations`] for an empty group, or when N − k = 0
///   (no within-group degrees of freedom);
/// * [`StatsError::NonFinite`] for a NaN or infinite value;
/// * [`StatsError::ZeroVariance`] when SS_within is zero (at the resolution of the data).
///
/// # Example
/// R's `PlantGrowth`, `summary(aov(weight ~ group))`: F(2, 27) = 4.846, p = .0159.
/// ```
/// use study::stats::anova::one_way_anova;
/// let ctrl = [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14];
/// let trt1 = [4.81, 4.17, 4.41, 3.59, 5.87, 3.83, 6.03, 4.89, 4.32, 4.69];
/// let trt2 = [6.31, 5.12, 5.54, 5.50, 5.37, 5.29, 4.92, 6.15, 5.80, 5.26];
/// let a = one_way_anova(&[&ctrl, &trt1, &trt2]).unwrap();
/// assert!((a.f - 4.846_087_862_4).abs() < 1e-9);
/// assert!((a.p - 0.015_909_958_33).abs() < 1e-10);
/// ```
pub fn one_way_anova(groups: &[&[f64]]) -> StatsResult<OneWayAnova> {
    const WHAT: &str = "one_way_anova";
    check_groups(groups, WHAT, 1)?;
    let k = groups.len();
    let n: usize = groups.iter().map(|g| g.len()).sum();
    if n <= k {
        return Err(StatsError::TooFewObservations {
            what: format!("{WHAT} (N − k within df)"),
            needed: k + 1,
            got: n,
        });
    }
    let (owned, sc) = scaled_groups(groups);
    let groups: Vec<&[f64]> = owned.iter().map(Vec::as_slice).collect();
    let groups = groups.as_slice();
    // All means are of x − shift; check_groups guarantees groups[0] is non-empty.
    let shift = groups[0][0];
    let means: Vec<f64> = groups.iter().map(|g| shifted_mean(g, shift)).collect();
    let nf = n as f64;
    // Grand mean as the weighted mean of the group means, refined like `shifted_mean`.
    let g0 = groups.iter().zip(&means).map(|(g, m)| g.len() as f64 * m).sum::<f64>() / nf;
    let grand = g0 + groups.iter().zip(&means).map(|(g, m)| g.len() as f64 * (m - g0)).sum::<f64>() / nf;

    let ss_between: f64 = groups.iter().zip(&means).map(|(g, m)| g.len() as f64 * (m - grand) * (m - grand)).sum();
    let ss_within: f64 = groups.iter().zip(&means).map(|(g, &m)| shifted_ss(g, shift, m)).sum();
    if ss_is_negligible(ss_within, n, max_abs(groups)) {
        return Err(StatsError::ZeroVariance { what: format!("{WHAT} (within-group sum of squares)") });
    }
    let df1 = (k - 1) as f64;
    let df2 = (n - k) as f64;
    let ss_total = ss_between + ss_within;
    let ms_between = ss_between / df1;
    let ms_within = ss_within / df2;
    let f = ms_between / ms_within;
    let p = f_sf(f, df1, df2)?;
    // Sums of squares back in the data's units (two steps: 1/sc² may not be a double).
    let inv = 1.0 / sc;
    let unscale = |ss: f64| ss * inv * inv;
    Ok(OneWayAnova {
        f,
        df1,
        df2,
        p,
        ss_between: unscale(ss_between),
        ss_within: unscale(ss_within),
        ss_total: unscale(ss_total),
        ms_between: unscale(ms_between),
        ms_within: unscale(ms_within),
        eta_sq: ss_between / ss_total,
        omega_sq: (ss_between - df1 * ms_within) / (ss_total + ms_within),
        k,
        n,
    })
}

/// Welch's (1951) one-way ANOVA for unequal variances.
///
/// With w_i = n_i / s_i², W = Σ w_i, x̃ = Σ w_i x̄_i / W and
/// A = Σ (1 − w_i/W)² / (n_i − 1) / (k² − 1):
/// F = [Σ w_i (x̄_i − x̃)² / (k − 1)] / [1 + 2(k − 2)·A],
/// df1 = k − 1, df2 = 1 / (3A), p = P(F(df1, df2) > F).
/// Reference: Welch, B. L. (1951), Biometrika 38, 330–336; same as R
/// `oneway.test(y ~ g, var.equal = FALSE)`.
///
/// # Errors
/// * [`StatsError::TooFewGroups`] for fewer than 2 groups;
/// * [`StatsError::TooFewObservations`] for a group with fewer than 2 values;
/// * [`StatsError::NonFinite`] for a NaN or infinite value;
/// * [`StatsError::ZeroVariance`] when a group has zero variance (its weight would be infinite).
pub fn welch_anova(groups: &[&[f64]]) -> StatsResult<WelchAnova> {
    const WHAT: &str = "welch_anova";
    check_groups(groups, WHAT, 2)?;
    let k = groups.len();
    let (owned, _) = scaled_groups(groups);
    let groups: Vec<&[f64]> = owned.iter().map(Vec::as_slice).collect();
    let scale = max_abs(&groups);
    // Means are of x − shift (see `one_way_anova`).
    let shift = groups[0][0];
    let mut stats = Vec::with_capacity(k); // (n_i, mean_i − shift, w_i)
    for (i, g) in groups.iter().enumerate() {
        let m = shifted_mean(g, shift);
        let ss = shifted_ss(g, shift, m);
        if ss_is_negligible(ss, g.len(), scale) {
            return Err(StatsError::ZeroVariance { what: format!("{WHAT} group {i}") });
        }
        let ni = g.len() as f64;
        stats.push((ni, m, ni / (ss / (ni - 1.0))));
    }
    let sw: f64 = stats.iter().map(|s| s.2).sum();
    let m0 = stats.iter().map(|s| s.2 * s.1).sum::<f64>() / sw;
    let mw = m0 + stats.iter().map(|s| s.2 * (s.1 - m0)).sum::<f64>() / sw;
    let kf = k as f64;
    let a = stats.iter().map(|&(ni, _, wi)| (1.0 - wi / sw).powi(2) / (ni - 1.0)).sum::<f64>() / (kf * kf - 1.0);
    let num = stats.iter().map(|&(_, mi, wi)| wi * (mi - mw) * (mi - mw)).sum::<f64>() / (kf - 1.0);
    let f = num / (1.0 + 2.0 * (kf - 2.0) * a);
    let df1 = kf - 1.0;
    let df2 = 1.0 / (3.0 * a);
    let p = f_sf(f, df1, df2)?;
    Ok(WelchAnova { f, df1, df2, p })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_example() {
        // Hand computation: means 2, 5, 8; SS_between = 3·(9+0+9) = 54, SS_within = 6.
        let a = [1.0, 2.0, 3.0];
        let b = [4.0, 5.0, 6.0];
        let c = [7.0, 8.0, 9.0];
        let r = one_way_anova(&[&a, &b, &c]).unwrap();
        assert!((r.ss_between - 54.0).abs() < 1e-12);
        assert!((r.ss_within - 6.0).abs() < 1e-12);
        assert!((r.f - 27.0).abs() < 1e-12);
        assert_eq!((r.k, r.n), (3, 9));
    }

    #[test]
    fn errors() {
        let a = [1.0, 2.0];
        assert!(matches!(one_way_anova(&[&a]), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(one_way_anova(&[&a, &[]]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(one_way_anova(&[&[1.0], &[2.0]]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(one_way_anova(&[&a, &[1.0, f64::NAN]]), Err(StatsError::NonFinite { .. })));
        assert!(matches!(one_way_anova(&[&[1.0, 1.0], &[2.0, 2.0]]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(welch_anova(&[&a, &[3.0]]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(welch_anova(&[&a, &[3.0, 3.0]]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(welch_anova(&[&a, &[3.0, f64::INFINITY]]), Err(StatsError::NonFinite { .. })));
    }
}
