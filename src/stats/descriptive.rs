//! Descriptive statistics of one sample: mean, SD, standard error, quartiles,
//! range and the t-based confidence interval of the mean.
//!
//! The helpers [`mean`], [`variance`] and [`quantile_type7`] validate their
//! input; the crate-internal `*_unchecked` variants serve kernels that
//! already have.

use super::distributions::t_quantile;
use super::{check_finite, check_len, scaled, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// Summary of one sample (R: `mean`, `sd`, `median`, `quantile(type = 7)`,
/// `range`, and the interval of `t.test(x, conf.level = conf_level)`).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Descriptives {
    /// Number of observations.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation, denominator n − 1.
    pub sd: f64,
    /// Standard error of the mean, sd / √n.
    pub se: f64,
    /// Median (type-7 quantile at 0.5).
    pub median: f64,
    /// First quartile, R's `quantile(x, 0.25, type = 7)`.
    pub q1: f64,
    /// Third quartile, R's `quantile(x, 0.75, type = 7)`.
    pub q3: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Lower limit of the CI of the mean: mean − t₍₁₊c₎/₂,ₙ₋₁ · se.
    pub ci_low: f64,
    /// Upper limit of the CI of the mean: mean + t₍₁₊c₎/₂,ₙ₋₁ · se.
    pub ci_high: f64,
    /// Confidence level c of the interval.
    pub conf_level: f64,
}

/// Describes `xs` (see [`Descriptives`]).
///
/// Needs n ≥ 2 (the SD, SE and CI are undefined for one observation):
/// `TooFewObservations` otherwise; `NonFinite` for NaN/∞ values;
/// `InvalidArgument` unless 0 < `conf_level` < 1. A constant sample is
/// described (sd = se = 0, CI of zero width).
///
/// ```
/// use study::stats::descriptive::describe;
/// // R: x <- c(4.17, 5.58, …); mean(x); sd(x); t.test(x)$conf.int; quantile(x, type = 7)
/// let x = [4.17, 5.58, 5.18, 6.11, 4.50, 4.61, 5.17, 4.53, 5.33, 5.14];
/// let d = describe(&x, 0.95).unwrap();
/// assert!((d.mean - 5.032).abs() < 1e-12 && (d.sd - 0.583_091_378_392_406).abs() < 1e-12);
/// assert!((d.ci_low - 4.614_881_555_655_039).abs() < 1e-10 && (d.ci_high - 5.449_118_444_344_961).abs() < 1e-10);
/// assert!((d.q1 - 4.55).abs() < 1e-12 && (d.median - 5.155).abs() < 1e-12 && (d.q3 - 5.2925).abs() < 1e-12);
/// ```
pub fn describe(xs: &[f64], conf_level: f64) -> StatsResult<Descriptives> {
    check_len(xs, 2, "describe")?;
    check_finite(xs, "describe")?;
    check_conf_level(conf_level)?;
    let n = xs.len();
    // Mean and SD of the data scaled by a power of two (exact, see `unit_scale`), so
    // that neither the sum nor the sum of squares over- or underflows.
    let sc = unit_scale(xs);
    let inv = 1.0 / sc;
    let xs_scaled = scaled(xs, sc);
    let mean_s = mean_unchecked(&xs_scaled);
    let sd_s = variance_unchecked(&xs_scaled, mean_s).sqrt();
    let se_s = sd_s / (n as f64).sqrt();
    let (mean, sd, se) = (mean_s * inv, sd_s * inv, se_s * inv);
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let q = t_quantile(0.5 + 0.5 * conf_level, (n - 1) as f64)?;
    Ok(Descriptives {
        n,
        mean,
        sd,
        se,
        median: quantile_type7_unchecked(&sorted, 0.5),
        q1: quantile_type7_unchecked(&sorted, 0.25),
        q3: quantile_type7_unchecked(&sorted, 0.75),
        min: sorted[0],
        max: sorted[n - 1],
        ci_low: (mean_s - q * se_s) * inv,
        ci_high: (mean_s + q * se_s) * inv,
        conf_level,
    })
}

/// Arithmetic mean Σx / n, refined by a second pass that adds the mean of
/// the residuals (as R's `mean`). Needs n ≥ 1 and finite values.
pub fn mean(xs: &[f64]) -> StatsResult<f64> {
    check_len(xs, 1, "mean")?;
    check_finite(xs, "mean")?;
    Ok(mean_unchecked(xs))
}

/// Sample variance Σ(x − x̄)² / (n − 1) by the corrected two-pass algorithm
/// (Chan, Golub & LeVeque 1983): the centred sum of squares minus
/// (Σ(x − x̄))² / n, which removes the rounding error of x̄. Needs n ≥ 2 and
/// finite values.
pub fn variance(xs: &[f64]) -> StatsResult<f64> {
    check_len(xs, 2, "variance")?;
    check_finite(xs, "variance")?;
    Ok(variance_unchecked(xs, mean_unchecked(xs)))
}

/// Quantile of type 7 (R's default, Hyndman & Fan 1996): with h = (n − 1) p
/// and j = ⌊h⌋, (1 − (h − j)) x₍ⱼ₊₁₎ + (h − j) x₍ⱼ₊₂₎ on the 1-based order
/// statistics. `sorted` must be sorted ascending (checked), non-empty and
/// finite; 0 ≤ p ≤ 1.
pub fn quantile_type7(sorted: &[f64], p: f64) -> StatsResult<f64> {
    check_len(sorted, 1, "quantile")?;
    check_finite(sorted, "quantile")?;
    if !(0.0..=1.0).contains(&p) {
        return Err(StatsError::InvalidArgument(format!("quantile: p must be in [0, 1], got {p}")));
    }
    if sorted.windows(2).any(|w| w[1] < w[0]) {
        return Err(StatsError::InvalidArgument("quantile: values must be sorted ascending".into()));
    }
    Ok(quantile_type7_unchecked(sorted, p))
}

/// [`mean`] without input checks; `xs` must be non-empty (NaN for none).
/// The one mean of the crate: every other mean calls [`mean`] or this.
pub(crate) fn mean_unchecked(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let m = xs.iter().sum::<f64>() / n;
    m + xs.iter().map(|x| x - m).sum::<f64>() / n
}

/// [`variance`] without input checks, around the given mean `m` of `xs`;
/// `xs` must hold at least two values.
pub(super) fn variance_unchecked(xs: &[f64], m: f64) -> f64 {
    let n = xs.len() as f64;
    let (ss, s) = xs.iter().fold((0.0, 0.0), |(ss, s), x| {
        let d = x - m;
        (ss + d * d, s + d)
    });
    ((ss - s * s / n) / (n - 1.0)).max(0.0)
}

/// [`quantile_type7`] without input checks; `sorted` must be sorted and
/// non-empty, 0 ≤ p ≤ 1.
pub(crate) fn quantile_type7_unchecked(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    let h = (n - 1) as f64 * p;
    let j = (h.floor() as usize).min(n - 1);
    let frac = h - j as f64;
    let lo = sorted[j];
    if frac > 0.0 && j + 1 < n && sorted[j + 1] != lo {
        (1.0 - frac) * lo + frac * sorted[j + 1]
    } else {
        lo
    }
}

/// Checks 0 < `conf_level` < 1.
pub(super) fn check_conf_level(conf_level: f64) -> StatsResult<()> {
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("conf_level must be in (0, 1), got {conf_level}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_quantiles_of_small_samples() {
        // R: quantile(c(1, 2, 4, 7), c(0, .25, .5, .75, 1)) = 1, 1.75, 3, 4.75, 7
        let x = [1.0, 2.0, 4.0, 7.0];
        let want = [(0.0, 1.0), (0.25, 1.75), (0.5, 3.0), (0.75, 4.75), (1.0, 7.0)];
        for (p, q) in want {
            assert_eq!(quantile_type7(&x, p).unwrap(), q, "p = {p}");
        }
        assert_eq!(quantile_type7(&[5.0], 0.3).unwrap(), 5.0);
        assert!(quantile_type7(&[2.0, 1.0], 0.5).is_err());
        assert!(quantile_type7(&[1.0, 2.0], 1.5).is_err());
        assert!(quantile_type7(&[], 0.5).is_err());
    }

    #[test]
    fn variance_is_shift_stable() {
        // Var(1e9 + {4, 7, 13, 16}) = 30 exactly; a one-pass formula loses it.
        let x = [1e9 + 4.0, 1e9 + 7.0, 1e9 + 13.0, 1e9 + 16.0];
        assert_eq!(variance(&x).unwrap(), 30.0);
        assert_eq!(mean(&x).unwrap(), 1e9 + 10.0);
    }

    #[test]
    fn describe_rejects_bad_input() {
        assert!(matches!(describe(&[1.0], 0.95), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(describe(&[1.0, f64::NAN], 0.95), Err(StatsError::NonFinite { .. })));
        assert!(describe(&[1.0, 2.0], 1.0).is_err());
        assert!(describe(&[1.0, 2.0], 0.0).is_err());
        let d = describe(&[3.0, 3.0, 3.0], 0.95).unwrap();
        assert_eq!((d.sd, d.se, d.ci_low, d.ci_high), (0.0, 0.0, 3.0, 3.0));
    }
}
