//! Repeated-measures correlation (Bakdash & Marusich 2017, Frontiers in Psychology
//! 8:456): the common within-subject association of two measures taken several times
//! on each subject, from the ANCOVA y ~ subject + x with parallel slopes.
//!
//! With the data centred on each subject's own means (x̃ = x − x̄_s, ỹ = y − ȳ_s),
//! Sxx = Σx̃², Syy = Σỹ², Sxy = Σx̃ỹ over all N rows of the n subjects:
//!
//! - r_rm = sign(β)·√(SS_x / (SS_x + SS_error)) = Sxy / √(Sxx·Syy), with the common
//!   slope β = Sxy / Sxx, SS_x = Sxy²/Sxx the covariate's sum of squares and
//!   SS_error = Syy − SS_x;
//! - df = N − n − 1, t = r_rm·√(df / (1 − r_rm²)) (= √F of the covariate on (1, df)),
//!   two-sided p = 2·P(T_df > |t|);
//! - CI (as pingouin's `rm_corr`, which passes n' = df + 2 to its Fisher-z interval):
//!   tanh(atanh r_rm ∓ z_{(1+c)/2} / √(df − 1)).
//!
//! Reference implementation: pingouin `rm_corr` (itself checked against the R package
//! `rmcorr`).

use super::descriptive::mean_unchecked as mean;
use super::distributions::{normal_quantile, t_sf};
use super::{check_finite, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Result of [`rm_corr`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RmCorr {
    /// Repeated-measures correlation r_rm = Sxy / √(Sxx·Syy) of the subject-centred data.
    pub r: f64,
    /// Degrees of freedom, N − n − 1.
    pub df: f64,
    /// t = r·√(df / (1 − r²)); ±∞ when |r| = 1 (JSON `null`).
    pub t: f64,
    /// Two-sided p of H0: ρ_rm = 0 (0 when |r| = 1).
    pub p: f64,
    /// Lower confidence limit (df ≥ 2 always holds: n ≥ 3 subjects of ≥ 2 rows each).
    pub ci_low: f64,
    /// Upper confidence limit.
    pub ci_high: f64,
    /// Common within-subject slope of y on x, β = Sxy / Sxx, in units of y per unit of x.
    pub slope: f64,
    /// Number of subjects n.
    pub n_subjects: usize,
    /// Number of rows N (observations over all subjects).
    pub n: usize,
    /// Confidence level of the interval.
    pub conf_level: f64,
}

/// Group index of every row, numbering subjects in order of first appearance, and the
/// number of subjects.
fn group_index<S: Ord>(subjects: &[S]) -> (Vec<usize>, usize) {
    let mut ids: BTreeMap<&S, usize> = BTreeMap::new();
    let idx = subjects
        .iter()
        .map(|s| {
            let next = ids.len();
            *ids.entry(s).or_insert(next)
        })
        .collect();
    (idx, ids.len())
}

/// Repeated-measures correlation between `x` and `y`, each row belonging to the subject
/// `subjects[i]` (any ordered label type; rows of one subject need not be adjacent), with a
/// `conf_level` confidence interval. See the module documentation for the formulas.
///
/// Each subject's mean is taken about its first value and refined once, and x and y are
/// multiplied by exact powers of two ([`unit_scale`]), so large offsets (1e6 ± 1) and
/// extreme units keep their digits.
///
/// Errors: `LengthMismatch` (subjects, x and y differ in length), `NonFinite`,
/// `TooFewGroups` (fewer than 3 subjects, as pingouin), `TooFewObservations` (a subject
/// with a single row), `InvalidArgument` (conf_level outside (0, 1)), `ZeroVariance`
/// (x, or y, constant within every subject).
pub fn rm_corr<S: Ord>(subjects: &[S], x: &[f64], y: &[f64], conf_level: f64) -> StatsResult<RmCorr> {
    let what = "rm_corr";
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch { what: format!("{what}: x vs y"), a: x.len(), b: y.len() });
    }
    if subjects.len() != x.len() {
        return Err(StatsError::LengthMismatch {
            what: format!("{what}: subjects vs x"),
            a: subjects.len(),
            b: x.len(),
        });
    }
    check_finite(x, &format!("{what}: x"))?;
    check_finite(y, &format!("{what}: y"))?;
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf_level}")));
    }
    let (idx, n_subjects) = group_index(subjects);
    if n_subjects < 3 {
        return Err(StatsError::TooFewGroups { what: format!("{what}: subjects"), needed: 3, got: n_subjects });
    }
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n_subjects];
    for (i, &g) in idx.iter().enumerate() {
        rows[g].push(i);
    }
    if let Some(g) = rows.iter().position(|r| r.len() < 2) {
        return Err(StatsError::TooFewObservations {
            what: format!("{what}: subject {} (in order of first appearance)", g + 1),
            needed: 2,
            got: rows[g].len(),
        });
    }
    let n = x.len();
    // N ≥ 2n and n ≥ 3, so df ≥ n − 1 ≥ 2: the interval below is always defined.
    let df = n as f64 - n_subjects as f64 - 1.0;
    let varies = |v: &[f64]| rows.iter().any(|r| r.iter().any(|&i| v[i] != v[r[0]]));
    if !varies(x) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: x within subjects") });
    }
    if !varies(y) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: y within subjects") });
    }

    let (sx, sy) = (unit_scale(x), unit_scale(y));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    let mut dx = Vec::new();
    let mut dy = Vec::new();
    for r in &rows {
        // Deviations from the subject's first value, then from their refined mean.
        let (x0, y0) = (x[r[0]] * sx, y[r[0]] * sy);
        dx.clear();
        dy.clear();
        dx.extend(r.iter().map(|&i| x[i] * sx - x0));
        dy.extend(r.iter().map(|&i| y[i] * sy - y0));
        let (mx, my) = (refined_mean(&dx), refined_mean(&dy));
        for (a, b) in dx.iter().zip(&dy) {
            let (u, v) = (a - mx, b - my);
            sxx += u * u;
            syy += v * v;
            sxy += u * v;
        }
    }
    if sxx == 0.0 || syy == 0.0 {
        return Err(StatsError::ZeroVariance { what: what.to_string() });
    }
    let prod = sxx * syy;
    let denom = if prod.is_finite() && prod > 0.0 { prod.sqrt() } else { sxx.sqrt() * syy.sqrt() };
    let r = (sxy / denom).clamp(-1.0, 1.0);
    let slope = sxy / sxx * (sx / sy);
    let one_minus_r2 = (1.0 - r) * (1.0 + r);
    let (t, p) = if one_minus_r2 == 0.0 {
        (r.signum() * f64::INFINITY, 0.0)
    } else {
        let t = r * (df / one_minus_r2).sqrt();
        (t, (2.0 * t_sf(t.abs(), df)?).min(1.0))
    };
    let (ci_low, ci_high) = if r.abs() == 1.0 {
        (r, r)
    } else {
        let h = normal_quantile((1.0 + conf_level) / 2.0)? / (df - 1.0).sqrt();
        let z = r.atanh();
        ((z - h).tanh(), (z + h).tanh())
    };
    Ok(RmCorr { r, df, t, p, ci_low, ci_high, slope, n_subjects, n, conf_level })
}

/// Mean with one refinement pass, m + Σ(xᵢ − m)/n (see `anova::shifted_mean`).
fn refined_mean(xs: &[f64]) -> f64 {
    let m = mean(xs);
    m + xs.iter().map(|v| v - m).sum::<f64>() / xs.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_lines_give_r_one() {
        // Every subject: y = 2x + offset.
        let s = [1, 1, 1, 2, 2, 2, 3, 3, 3];
        let x = [1.0, 2.0, 3.0, 5.0, 6.0, 7.0, 0.0, 1.0, 2.0];
        let y: Vec<f64> = x.iter().zip(&s).map(|(v, &g)| 2.0 * v + 10.0 * g as f64).collect();
        let res = rm_corr(&s, &x, &y, 0.95).unwrap();
        assert_eq!(res.r, 1.0);
        assert_eq!(res.p, 0.0);
        assert_eq!(res.df, 5.0);
        assert!((res.slope - 2.0).abs() < 1e-15);
        assert_eq!((res.ci_low, res.ci_high), (1.0, 1.0));
    }

    #[test]
    fn errors() {
        let s = ["a", "a", "b", "b", "c", "c", "c"];
        let x = [1.0, 2.0, 1.0, 3.0, 2.0, 4.0, 5.0];
        let y = [2.0, 1.0, 1.0, 3.0, 2.0, 5.0, 4.0];
        assert!(rm_corr(&s, &x, &y, 0.95).is_ok());
        assert!(matches!(rm_corr(&s[..6], &x, &y, 0.95), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(rm_corr(&s, &x, &y[..6], 0.95), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(rm_corr(&s, &x, &y, 1.0), Err(StatsError::InvalidArgument(_))));
        let mut bad = x;
        bad[3] = f64::NAN;
        assert!(matches!(rm_corr(&s, &bad, &y, 0.95), Err(StatsError::NonFinite { .. })));
        let two = ["a", "a", "a", "b", "b", "b", "b"];
        assert!(matches!(rm_corr(&two, &x, &y, 0.95), Err(StatsError::TooFewGroups { .. })));
        let single = ["a", "a", "b", "b", "c", "c", "d"];
        assert!(matches!(rm_corr(&single, &x, &y, 0.95), Err(StatsError::TooFewObservations { .. })));
        // Three subjects of two rows each: df = 2, the smallest possible.
        let pairs = ["a", "a", "b", "b", "c", "c"];
        assert!(rm_corr(&pairs, &x[..6], &y[..6], 0.95).is_ok());
        let flat = [1.0, 1.0, 2.0, 2.0, 3.0, 3.0, 3.0];
        assert!(matches!(rm_corr(&s, &flat, &y, 0.95), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(rm_corr(&s, &x, &flat, 0.95), Err(StatsError::ZeroVariance { .. })));
    }
}
