//! t-tests: Welch's and Student's two-sample tests, the paired test and the
//! one-sample test, with confidence intervals and standardized effect sizes.
//!
//! Statistic, df, p-value and interval follow R's `t.test` exactly:
//! two-sided p = 2 P(T > |t|), `Less` p = P(T ≤ t), `Greater` p = P(T > t);
//! the two-sided interval is estimate ± t₁₋α/₂ · se, the one-sided intervals
//! are (−∞, estimate + t_c · se] for `Less` and [estimate − t_c · se, ∞) for
//! `Greater`, with α = 1 − c and c the confidence level. Infinite limits
//! serialize to JSON `null`.
//!
//! Effect sizes follow pingouin's `compute_effsize`:
//! * two samples (Welch and Student alike): Cohen's d with the pooled SD,
//!   d = (x̄_a − x̄_b) / √(((n_a−1)s_a² + (n_b−1)s_b²) / (n_a+n_b−2));
//! * paired: d_z = mean(a − b) / sd(a − b) (pingouin `eftype="cohen_dz"`);
//! * one sample: d = (x̄ − μ) / s.
//!
//! Hedges' g = d · J with the usual approximation J = 1 − 3 / (4 ν − 1), ν
//! the t-test's df for Student/paired/one-sample (so J = 1 − 3/(4(n_a+n_b) − 9)
//! for two samples and 1 − 3/(4n − 5) for n pairs, as pingouin's
//! `convert_effsize`; for Welch's test ν = n_a + n_b − 2 too, not Welch's df).
//! J is a large-sample approximation (Hedges 1981): it is 0 for n = 2 pairs.
//!
//! [`paired_effect_sizes`] adds, for paired samples, the d_z interval and the
//! d_av / g_av pair of pingouin's paired `compute_effsize` (see there).

use super::descriptive::{check_conf_level, mean_unchecked, variance_unchecked};
use super::distributions::{t_cdf, t_quantile, t_sf};
use super::{check_finite, check_len, scaled, unit_scale, Alternative, StatsError, StatsResult};
use serde::Serialize;

/// Result of a two-sample t-test ([`welch_t`], [`student_t`]).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct TwoSampleT {
    /// t = diff / se.
    pub t: f64,
    /// Degrees of freedom: Welch–Satterthwaite (fractional) or n_a + n_b − 2.
    pub df: f64,
    /// p-value for `alternative`.
    pub p: f64,
    /// Lower limit of the CI of mean_a − mean_b (−∞ for `Less`).
    pub ci_low: f64,
    /// Upper limit of the CI of mean_a − mean_b (+∞ for `Greater`).
    pub ci_high: f64,
    /// Mean of sample a.
    pub mean_a: f64,
    /// Mean of sample b.
    pub mean_b: f64,
    /// SD of sample a (n − 1).
    pub sd_a: f64,
    /// SD of sample b (n − 1).
    pub sd_b: f64,
    /// Size of sample a.
    pub n_a: usize,
    /// Size of sample b.
    pub n_b: usize,
    /// mean_a − mean_b.
    pub diff: f64,
    /// Standard error of diff: √(s_a²/n_a + s_b²/n_b) (Welch) or s_p √(1/n_a + 1/n_b) (Student).
    pub se: f64,
    /// Cohen's d with the pooled SD (see the module documentation).
    pub cohen_d: f64,
    /// Hedges' g = d (1 − 3 / (4 (n_a + n_b) − 9)).
    pub hedges_g: f64,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// Confidence level of the interval.
    pub conf_level: f64,
}

/// Result of a paired t-test ([`paired_t`]); differences are a − b.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairedT {
    /// t = mean_diff / se.
    pub t: f64,
    /// n − 1.
    pub df: f64,
    /// p-value for `alternative`.
    pub p: f64,
    /// Lower limit of the CI of the mean difference (−∞ for `Less`).
    pub ci_low: f64,
    /// Upper limit of the CI of the mean difference (+∞ for `Greater`).
    pub ci_high: f64,
    /// Mean of the differences a − b.
    pub mean_diff: f64,
    /// SD of the differences (n − 1).
    pub sd: f64,
    /// sd / √n.
    pub se: f64,
    /// Number of pairs.
    pub n: usize,
    /// Cohen's d_z = mean_diff / sd.
    pub cohen_d: f64,
    /// Hedges' g = d_z (1 − 3 / (4n − 5)).
    pub hedges_g: f64,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// Confidence level of the interval.
    pub conf_level: f64,
}

/// Result of a one-sample t-test ([`one_sample_t`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OneSampleT {
    /// t = (mean − mu) / se.
    pub t: f64,
    /// n − 1.
    pub df: f64,
    /// p-value for `alternative`.
    pub p: f64,
    /// Lower limit of the CI of the mean (−∞ for `Less`).
    pub ci_low: f64,
    /// Upper limit of the CI of the mean (+∞ for `Greater`).
    pub ci_high: f64,
    /// Sample mean.
    pub mean: f64,
    /// Mean under the null hypothesis.
    pub mu: f64,
    /// Sample SD (n − 1).
    pub sd: f64,
    /// sd / √n.
    pub se: f64,
    /// Number of observations.
    pub n: usize,
    /// Cohen's d = (mean − mu) / sd.
    pub cohen_d: f64,
    /// Hedges' g = d (1 − 3 / (4n − 5)).
    pub hedges_g: f64,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// Confidence level of the interval.
    pub conf_level: f64,
}

/// Welch's two-sample t-test (R: `t.test(a, b, var.equal = FALSE)`):
/// se = √(s_a²/n_a + s_b²/n_b), df = se⁴ / ((s_a²/n_a)²/(n_a−1) + (s_b²/n_b)²/(n_b−1)).
///
/// Errors: fewer than 2 values in either sample, non-finite values, a
/// conf_level outside (0, 1), or `ZeroVariance` when se is zero or below
/// 10 ε max(|x̄_a|, |x̄_b|) (R: "data are essentially constant").
///
/// # Example
/// Student's sleep data, R's `t.test(a, b)`: t = −1.8608, df = 17.776, p = .0794.
/// ```
/// use study::stats::{ttest::welch_t, Alternative};
/// let a = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0];
/// let b = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4];
/// let w = welch_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
/// assert!((w.t - -1.860_813_467_5).abs() < 1e-9);
/// assert!((w.df - 17.776_473_516_2).abs() < 1e-9);
/// assert!((w.p - 0.079_394_140_19).abs() < 1e-10);
/// ```
pub fn welch_t(a: &[f64], b: &[f64], alternative: Alternative, conf_level: f64) -> StatsResult<TwoSampleT> {
    two_sample(a, b, alternative, conf_level, false)
}

/// Student's two-sample t-test with pooled variance (R: `t.test(a, b, var.equal = TRUE)`):
/// s_p² = ((n_a−1)s_a² + (n_b−1)s_b²) / (n_a+n_b−2), se = s_p √(1/n_a + 1/n_b),
/// df = n_a + n_b − 2. Errors as [`welch_t`].
pub fn student_t(a: &[f64], b: &[f64], alternative: Alternative, conf_level: f64) -> StatsResult<TwoSampleT> {
    two_sample(a, b, alternative, conf_level, true)
}

fn two_sample(
    a: &[f64],
    b: &[f64],
    alternative: Alternative,
    conf_level: f64,
    pooled: bool,
) -> StatsResult<TwoSampleT> {
    let what = if pooled { "Student's t-test" } else { "Welch's t-test" };
    check_len(a, 2, what)?;
    check_len(b, 2, what)?;
    check_finite(a, what)?;
    check_finite(b, what)?;
    check_conf_level(conf_level)?;
    // Computed on data scaled by a power of two (exact, see `unit_scale`) so that no
    // variance over- or underflows; the values in the data's units are scaled back.
    let sc = unit_scale(a.iter().chain(b));
    let inv = 1.0 / sc;
    let (a, b) = (scaled(a, sc), scaled(b, sc));
    let (a, b) = (a.as_slice(), b.as_slice());
    let (n_a, n_b) = (a.len(), b.len());
    let (na, nb) = (n_a as f64, n_b as f64);
    let (mean_a, mean_b) = (mean_unchecked(a), mean_unchecked(b));
    let (var_a, var_b) = (variance_unchecked(a, mean_a), variance_unchecked(b, mean_b));
    let pooled_var = ((na - 1.0) * var_a + (nb - 1.0) * var_b) / (na + nb - 2.0);
    let (se, df) = if pooled {
        ((pooled_var * (1.0 / na + 1.0 / nb)).sqrt(), na + nb - 2.0)
    } else {
        let (sa, sb) = (var_a / na, var_b / nb);
        let se2 = sa + sb;
        ((se2).sqrt(), se2 * se2 / (sa * sa / (na - 1.0) + sb * sb / (nb - 1.0)))
    };
    check_se(se, mean_a.abs().max(mean_b.abs()), what)?;
    let diff = mean_a - mean_b;
    let t = diff / se;
    let (ci_low, ci_high) = interval(diff, se, df, alternative, conf_level)?;
    let cohen_d = diff / pooled_var.sqrt();
    Ok(TwoSampleT {
        t,
        df,
        p: p_value(t, df, alternative)?,
        ci_low: ci_low * inv,
        ci_high: ci_high * inv,
        mean_a: mean_a * inv,
        mean_b: mean_b * inv,
        sd_a: var_a.sqrt() * inv,
        sd_b: var_b.sqrt() * inv,
        n_a,
        n_b,
        diff: diff * inv,
        se: se * inv,
        cohen_d,
        hedges_g: cohen_d * hedges_j(na + nb - 2.0),
        alternative,
        conf_level,
    })
}

/// Paired t-test on the differences a − b (R: `t.test(a, b, paired = TRUE)`):
/// t = d̄ / (s_d / √n), df = n − 1.
///
/// Errors: `LengthMismatch` if the samples differ in length, fewer than 2
/// pairs, non-finite values, a conf_level outside (0, 1), `ZeroVariance`
/// when all differences are (essentially) equal.
///
/// # Example
/// The sleep data as pairs, R's `t.test(a, b, paired = TRUE)`: t(9) = −4.0621,
/// p = .00283, 95 % CI [−2.4599, −0.7001].
/// ```
/// use study::stats::{ttest::paired_t, Alternative};
/// let a = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0];
/// let b = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4];
/// let t = paired_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
/// assert!((t.t - -4.062_127_683_4).abs() < 1e-9);
/// assert_eq!(t.df, 9.0);
/// assert!((t.p - 0.002_832_890_197).abs() < 1e-11);
/// assert!((t.ci_low - -2.459_885_763_3).abs() < 1e-9 && (t.ci_high - -0.700_114_236_7).abs() < 1e-9);
/// ```
pub fn paired_t(a: &[f64], b: &[f64], alternative: Alternative, conf_level: f64) -> StatsResult<PairedT> {
    let what = "paired t-test";
    if a.len() != b.len() {
        return Err(StatsError::LengthMismatch { what: what.into(), a: a.len(), b: b.len() });
    }
    check_finite(a, what)?;
    check_finite(b, what)?;
    // Differences of the scaled values (see `two_sample`), so that a − b cannot overflow.
    let sc = unit_scale(a.iter().chain(b));
    let inv = 1.0 / sc;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x * sc - y * sc).collect();
    let r = one_sample_core(&d, 0.0, alternative, conf_level, what)?;
    Ok(PairedT {
        t: r.t,
        df: r.df,
        p: r.p,
        ci_low: r.ci_low * inv,
        ci_high: r.ci_high * inv,
        mean_diff: r.mean * inv,
        sd: r.sd * inv,
        se: r.se * inv,
        n: r.n,
        cohen_d: r.cohen_d,
        hedges_g: r.hedges_g,
        alternative,
        conf_level,
    })
}

/// Standardized effect sizes of a paired comparison ([`paired_effect_sizes`]);
/// differences are a − b.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct PairedEffectSizes {
    /// Number of pairs.
    pub n: usize,
    /// Cohen's d_z = mean(a − b) / sd(a − b) (pingouin `eftype="cohen_dz"`).
    pub d_z: f64,
    /// Lower confidence limit of d_z, d_z − t_{(1+c)/2, n−1}·se (see [`paired_effect_sizes`]).
    pub d_z_ci_low: f64,
    /// Upper confidence limit of d_z, d_z + t_{(1+c)/2, n−1}·se.
    pub d_z_ci_high: f64,
    /// Cohen's d_av = (mean a − mean b) / √((s_a² + s_b²)/2) (Cumming 2012; pingouin's
    /// paired `eftype="cohen"`).
    pub d_av: f64,
    /// Hedges' g_av = d_av·(1 − 3/(4·2n − 9)) (pingouin's paired `eftype="hedges"`).
    pub g_av: f64,
    /// Confidence level of the d_z interval.
    pub conf_level: f64,
}

/// Cohen's d_z with a `conf_level` interval, Cohen's d_av and Hedges' g_av of paired
/// samples `a`, `b` (n ≥ 2 pairs), as pingouin computes them:
///
/// - d_z = d̄ / s_d, d = a − b (Cohen 1988, §2.3.5);
/// - d_av = (ā − b̄) / √((s_a² + s_b²)/2) (Cumming 2012, Understanding the New
///   Statistics, §11; Lakens 2013, Front. Psychol. 4:863, with Cumming's denominator);
/// - g_av = d_av·J, J = 1 − 3/(4(n_a + n_b) − 9) = 1 − 3/(8n − 9) (pingouin's
///   `convert_effsize` with n_a = n_b = n; this J is not the paired-t J of
///   [`paired_t`]'s `hedges_g`);
/// - interval of d_z: d_z ∓ t_{(1+c)/2, n−1}·√(1/n + d_z²/(2n)), the large-sample
///   standard error of Hedges & Olkin (1985, ch. 5) used by pingouin's `compute_esci`
///   for one-sample and paired d (a normal-theory approximation, not the exact
///   noncentral-t interval).
///
/// Computed on the data multiplied by an exact power of two ([`unit_scale`]); ā − b̄
/// is taken as the mean of the differences, so offsets like 1e6 ± 1 keep their digits.
///
/// Errors: `LengthMismatch`, `TooFewObservations` (n < 2), `NonFinite`,
/// `InvalidArgument` (conf_level outside (0, 1)), `ZeroVariance` when the differences
/// are constant (d_z undefined).
pub fn paired_effect_sizes(a: &[f64], b: &[f64], conf_level: f64) -> StatsResult<PairedEffectSizes> {
    let what = "paired effect sizes";
    if a.len() != b.len() {
        return Err(StatsError::LengthMismatch { what: what.into(), a: a.len(), b: b.len() });
    }
    check_len(a, 2, what)?;
    check_finite(a, what)?;
    check_finite(b, what)?;
    check_conf_level(conf_level)?;
    let sc = unit_scale(a.iter().chain(b));
    let (a, b) = (scaled(a, sc), scaled(b, sc));
    let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let n = d.len();
    let nf = n as f64;
    let mean_d = mean_unchecked(&d);
    let sd_d = variance_unchecked(&d, mean_d).sqrt();
    if sd_d <= 0.0 || sd_d < 10.0 * f64::EPSILON * mean_d.abs() {
        return Err(StatsError::ZeroVariance { what: format!("{what}: differences a − b") });
    }
    let var_a = variance_unchecked(&a, mean_unchecked(&a));
    let var_b = variance_unchecked(&b, mean_unchecked(&b));
    // Var(a − b) > 0 implies s_a² + s_b² > 0.
    let d_z = mean_d / sd_d;
    let d_av = mean_d / ((var_a + var_b) / 2.0).sqrt();
    let g_av = d_av * (1.0 - 3.0 / (8.0 * nf - 9.0));
    let se = (1.0 / nf + d_z * d_z / (2.0 * nf)).sqrt();
    let crit = t_quantile((1.0 + conf_level) / 2.0, nf - 1.0)?;
    Ok(PairedEffectSizes { n, d_z, d_z_ci_low: d_z - crit * se, d_z_ci_high: d_z + crit * se, d_av, g_av, conf_level })
}

/// One-sample t-test of H0: E[x] = mu (R: `t.test(x, mu = mu)`):
/// t = (x̄ − μ) / (s / √n), df = n − 1; the interval is for the mean.
///
/// Errors: fewer than 2 values, non-finite values or mu, a conf_level outside
/// (0, 1), `ZeroVariance` for a constant sample.
pub fn one_sample_t(x: &[f64], mu: f64, alternative: Alternative, conf_level: f64) -> StatsResult<OneSampleT> {
    one_sample_core(x, mu, alternative, conf_level, "one-sample t-test")
}

fn one_sample_core(
    x: &[f64],
    mu: f64,
    alternative: Alternative,
    conf_level: f64,
    what: &str,
) -> StatsResult<OneSampleT> {
    check_len(x, 2, what)?;
    check_finite(x, what)?;
    if !mu.is_finite() {
        return Err(StatsError::InvalidArgument(format!("{what}: mu must be finite, got {mu}")));
    }
    check_conf_level(conf_level)?;
    // Scaled by a power of two with mu (see `two_sample`).
    let sc = unit_scale(x.iter().chain([mu].iter()));
    let inv = 1.0 / sc;
    let x = scaled(x, sc);
    let (x, mu_s) = (x.as_slice(), mu * sc);
    let n = x.len();
    let nf = n as f64;
    let mean = mean_unchecked(x);
    let sd = variance_unchecked(x, mean).sqrt();
    let se = sd / nf.sqrt();
    check_se(se, mean.abs(), what)?;
    let df = nf - 1.0;
    let t = (mean - mu_s) / se;
    let (lo, hi) = interval(mean - mu_s, se, df, alternative, conf_level)?;
    let cohen_d = (mean - mu_s) / sd;
    Ok(OneSampleT {
        t,
        df,
        p: p_value(t, df, alternative)?,
        ci_low: (lo + mu_s) * inv,
        ci_high: (hi + mu_s) * inv,
        mean: mean * inv,
        mu,
        sd: sd * inv,
        se: se * inv,
        n,
        cohen_d,
        hedges_g: cohen_d * hedges_j(df),
        alternative,
        conf_level,
    })
}

/// p-value of a t statistic with `df` degrees of freedom: 2 P(T > |t|) for
/// `TwoSided` (at most 1), P(T ≤ t) for `Less`, P(T > t) for `Greater`.
pub fn t_p_value(t: f64, df: f64, alternative: Alternative) -> StatsResult<f64> {
    p_value(t, df, alternative)
}

fn p_value(t: f64, df: f64, alternative: Alternative) -> StatsResult<f64> {
    Ok(match alternative {
        Alternative::TwoSided => (2.0 * t_sf(t.abs(), df)?).min(1.0),
        Alternative::Less => t_cdf(t, df)?,
        Alternative::Greater => t_sf(t, df)?,
    })
}

/// Confidence interval of an estimate with standard error `se` (see the
/// module documentation for the one-sided forms).
fn interval(estimate: f64, se: f64, df: f64, alternative: Alternative, conf_level: f64) -> StatsResult<(f64, f64)> {
    let alpha = 1.0 - conf_level;
    Ok(match alternative {
        Alternative::TwoSided => {
            let q = t_quantile(1.0 - alpha / 2.0, df)?;
            (estimate - q * se, estimate + q * se)
        }
        Alternative::Less => (f64::NEG_INFINITY, estimate + t_quantile(conf_level, df)? * se),
        Alternative::Greater => (estimate - t_quantile(conf_level, df)? * se, f64::INFINITY),
    })
}

/// Hedges' small-sample factor J = 1 − 3 / (4 ν − 1).
fn hedges_j(nu: f64) -> f64 {
    1.0 - 3.0 / (4.0 * nu - 1.0)
}

/// R's test for "data are essentially constant": se < 10 ε · scale (or zero).
fn check_se(se: f64, scale: f64, what: &str) -> StatsResult<()> {
    if se.is_nan() || se <= 0.0 || se < 10.0 * f64::EPSILON * scale {
        return Err(StatsError::ZeroVariance { what: what.to_string() });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_example() {
        // R: t.test(c(1,2,3,4,5), c(2,4,6,8,10))
        // t = -1.8973665961, df = 5.8823529412, p = 0.1075311949, CI (-6.8877416437, 0.8877416437)
        let r = welch_t(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 4.0, 6.0, 8.0, 10.0], Alternative::TwoSided, 0.95).unwrap();
        assert!((r.t + 1.8973665961).abs() < 1e-10);
        assert!((r.df - 5.8823529412).abs() < 1e-10);
        assert!((r.p - 0.1075311949).abs() < 1e-10);
        assert!((r.ci_low + 6.8877416437).abs() < 1e-9 && (r.ci_high - 0.8877416437).abs() < 1e-9);
    }

    #[test]
    fn errors() {
        let a = [1.0, 2.0, 3.0];
        assert!(matches!(welch_t(&a, &[1.0], Alternative::TwoSided, 0.95), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(
            student_t(&[2.0, 2.0], &[2.0, 2.0, 2.0], Alternative::TwoSided, 0.95),
            Err(StatsError::ZeroVariance { .. })
        ));
        assert!(matches!(
            paired_t(&a, &[1.0, 2.0], Alternative::TwoSided, 0.95),
            Err(StatsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            paired_t(&a, &[0.0, 1.0, 2.0], Alternative::TwoSided, 0.95),
            Err(StatsError::ZeroVariance { .. })
        ));
        assert!(matches!(
            one_sample_t(&[1.0, f64::NAN], 0.0, Alternative::Less, 0.9),
            Err(StatsError::NonFinite { .. })
        ));
        assert!(one_sample_t(&a, f64::INFINITY, Alternative::Less, 0.9).is_err());
        assert!(one_sample_t(&a, 0.0, Alternative::Less, 1.0).is_err());
        // One sample of zero variance is fine for Welch's test.
        assert!(welch_t(&[1.0, 1.0, 1.0], &[1.0, 2.0, 4.0], Alternative::TwoSided, 0.95).is_ok());
    }
}
