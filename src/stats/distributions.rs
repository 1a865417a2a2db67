//! Distribution functions of the test statistics: Student's t, F, χ² and
//! the standard normal.
//!
//! Accuracy target: agreement with R (`pt`, `pf`, `pchisq`, `pnorm` with
//! `lower.tail = FALSE` for upper tails; `qt`, `qf`, `qnorm`) to a relative
//! error of 1e-12 for tail probabilities down to 1e-300 and for quantiles.
//! `tests/it/stats_distributions.rs` checks this against an R fixture and, where
//! R is itself approximate (df > 4e5 in `pt`, `qt` for df < 1, a few TOMS 708
//! points), against 40-digit mpmath values.
//!
//! Upper tails are computed directly, never as `1 - cdf`, so tiny p-values
//! keep their relative accuracy. The kernels:
//!
//! * regularized incomplete beta `I_x(a, b)` (t and F):
//!   - the continued fraction of Numerical Recipes §6.4 (modified Lentz
//!     method) on the side of the mean where it converges fast;
//!   - for one parameter ≥ 100 and the other ≤ 30, Temme's expansion in
//!     incomplete gamma functions (as DiDonato & Morris' "bgrat"), because
//!     the continued fraction loses up to 1e-11 there; for the other
//!     parameter in (30, 1000] the same expansion after reducing it with the
//!     recurrence in b, whose terms are all positive;
//!   - the prefactor `x^a y^b / B(a, b)` avoids cancelling large log-gamma
//!     terms by Stirling's series in the form of DiDonato & Morris (1992,
//!     ACM TOMS 18, 360–373, "brcomp") and takes logarithms of `x` and `y`,
//!     so that extreme arguments do not underflow;
//! * regularized upper incomplete gamma `Q(a, x)` (χ²): series for `P` below
//!   `x = a + 1`, continued fraction for `Q` above (Numerical Recipes §6.2),
//!   with the prefactor `x^a e^-x / Γ(a)` written as
//!   `√(a/2π) exp(-a(e - ln(1+e)) - ω(a))`, `e = (x - a)/a`;
//! * standard normal: Taylor series near 0 and the continued fraction of the
//!   upper incomplete gamma function (Mills' ratio) in the tails, with
//!   `exp(-x²/2)` evaluated from an exactly squared split of `x` (the trick of
//!   Cody 1969 used by R's `pnorm`);
//! * quantiles: safeguarded Newton iteration on `ln(tail probability)` against
//!   `ln(x)`, where the tails are close to linear, with bisection whenever a
//!   step leaves the bracket; statrs' normal quantile only provides a start.
//!
//! The attainable accuracy in the far tails is bounded by the rounding of
//! the exponent: a p-value near 1e-300 is exp(−690), and one ulp of 690 is a
//! relative error of 1.1e-13.

use super::{StatsError, StatsResult};
use statrs::distribution::{ContinuousCDF, Normal};

const LN_SQRT_2PI: f64 = 0.918_938_533_204_672_8; // ln √(2π)
const INV_SQRT_2PI: f64 = 0.398_942_280_401_432_7; // 1/√(2π)
const EPS: f64 = f64::EPSILON;
/// Lentz's guard against division by zero.
const TINY: f64 = 1e-300;
/// Iteration cap of the series and continued fractions; convergence needs
/// O(√max(a, b)) terms, far below this for the parameters that occur.
const MAX_ITER: usize = 100_000;

fn check_df(df: f64, what: &str) -> StatsResult<()> {
    if df.is_nan() || df <= 0.0 {
        return Err(StatsError::InvalidArgument(format!("{what}: degrees of freedom must be > 0, got {df}")));
    }
    Ok(())
}

fn check_finite_df(df: f64, what: &str) -> StatsResult<()> {
    check_df(df, what)?;
    if df.is_infinite() {
        return Err(StatsError::InvalidArgument(format!("{what}: degrees of freedom must be finite")));
    }
    Ok(())
}

/// Largest χ² df supported: beyond, the series and continued fraction need
/// more than `MAX_ITER` terms near the mean (checked to 6e-14 against R at
/// df = 1e8).
const CHISQ_MAX_DF: f64 = 1e8;
/// F distributions with both df above this are not supported: the continued
/// fraction near the mean loses accuracy (1.9e-13 at df1 = df2 = 1e6,
/// 5e-12 at 1e7, against R).
const F_MAX_MIN_DF: f64 = 2e6;

fn check_f_df(df1: f64, df2: f64) -> StatsResult<()> {
    check_finite_df(df1, "F distribution")?;
    check_finite_df(df2, "F distribution")?;
    if df1.min(df2) > F_MAX_MIN_DF {
        return Err(StatsError::InvalidArgument(format!(
            "F distribution: df ({df1}, {df2}) not supported when both exceed {F_MAX_MIN_DF:e}"
        )));
    }
    Ok(())
}

fn check_arg(x: f64, what: &str) -> StatsResult<()> {
    if x.is_nan() {
        return Err(StatsError::InvalidArgument(format!("{what}: argument is NaN")));
    }
    Ok(())
}

fn check_prob(p: f64) -> StatsResult<()> {
    if !(p > 0.0 && p < 1.0) {
        return Err(StatsError::InvalidArgument(format!("probability must be in (0, 1), got {p}")));
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Student's t
// ---------------------------------------------------------------------------

/// P(T ≤ t) for Student's t with `df` degrees of freedom (df may be fractional or infinite).
///
/// `P(T ≤ t) = I_x(df/2, 1/2) / 2` for t < 0, with `x = df / (df + t²)`
/// (Abramowitz & Stegun 26.7.1); infinite df gives the standard normal. As R's `pt`.
pub fn t_cdf(t: f64, df: f64) -> StatsResult<f64> {
    t_sf(-t, df)
}

/// P(T > t) for Student's t with `df` degrees of freedom; see [`t_cdf`].
/// As R's `pt(t, df, lower.tail = FALSE)`.
pub fn t_sf(t: f64, df: f64) -> StatsResult<f64> {
    check_df(df, "t distribution")?;
    check_arg(t, "t distribution")?;
    if df.is_infinite() {
        return Ok(normal_cdf(-t));
    }
    let tail = t_tail(t.abs(), df).0;
    Ok(if t > 0.0 { tail } else { 1.0 - tail })
}

/// For s ≥ 0: (P(T > s), s·f(s)) where f is the t density.
fn t_tail(s: f64, df: f64) -> (f64, f64) {
    if s == 0.0 {
        return (0.5, 0.0);
    }
    if s.is_infinite() {
        return (0.0, 0.0);
    }
    // x = df / (df + s²) has odds x / (1 - x) = df / s².
    let odds = (df / s) / s;
    let ln_odds = if odds > 1e-300 && odds < 1e300 { odds.ln() } else { df.ln() - 2.0 * s.ln() };
    let arg = BetaArg::from_odds(odds, ln_odds);
    let (lower, _, pref) = beta_inc(0.5 * df, 0.5, &arg);
    (0.5 * lower, pref)
}

/// The quantile t such that P(T ≤ t) = p (R's `qt`). Solved by safeguarded
/// Newton iteration on ln P(T > |t|) against ln |t|, started from the
/// Cornish–Fisher expansion (Abramowitz & Stegun 26.7.5) and bracketed by the
/// normal quantile and the tail bound P(T > s) ≤ K s^-df.
pub fn t_quantile(p: f64, df: f64) -> StatsResult<f64> {
    check_prob(p)?;
    check_df(df, "t distribution")?;
    if df.is_infinite() {
        return normal_quantile(p);
    }
    if p == 0.5 {
        return Ok(0.0);
    }
    // Upper-tail probability of |t|; 1 - p is exact for p ≥ 0.5.
    let pp = if p < 0.5 { p } else { 1.0 - p };
    let z = -normal_quantile(pp)?;
    // P(T > s) ≤ K s^-df with K = df^(df/2) / (df B(df/2, 1/2)); the root lies in [z, s_hi].
    let ln_k = (0.5 * df - 1.0) * df.ln() - ln_beta(0.5 * df, 0.5);
    let ln_hi = ((ln_k - pp.ln()) / df).min(f64::MAX.ln());
    let ln_lo = z.ln().min(ln_hi);
    let z2 = z * z;
    let g1 = (z2 + 1.0) * z / 4.0;
    let g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    let g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    let g4 = ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
    let cf = z + (g1 + (g2 + (g3 + g4 / df) / df) / df) / df;
    // max/min rather than clamp, which would panic on a NaN bound.
    let guess = if cf.is_finite() && cf > 0.0 { cf.ln().max(ln_lo).min(ln_hi) } else { 0.5 * (ln_lo + ln_hi) };
    let eval = |s: f64| {
        let (tail, sf_density) = t_tail(s, df);
        (tail, -sf_density / tail)
    };
    let s = solve_tail(eval, pp, guess, Some((ln_lo, ln_hi)), true);
    Ok(if p < 0.5 { -s } else { s })
}

// ---------------------------------------------------------------------------
// F
// ---------------------------------------------------------------------------

/// Argument of the incomplete beta function for the F distribution:
/// x = df1 f / (df1 f + df2).
fn f_arg(f: f64, df1: f64, df2: f64) -> BetaArg {
    let ratio = df1 / df2;
    let odds = ratio * f;
    let ln_odds = if odds > 1e-300 && odds < 1e300 { odds.ln() } else { ratio.ln() + f.ln() };
    BetaArg::from_odds(odds, ln_odds)
}

/// P(F ≤ f) for the F distribution with (df1, df2) degrees of freedom:
/// `I_x(df1/2, df2/2)` with `x = df1 f / (df1 f + df2)` (Abramowitz & Stegun
/// 26.6.2). As R's `pf`. Both df must be finite, and not both above 2e6.
pub fn f_cdf(f: f64, df1: f64, df2: f64) -> StatsResult<f64> {
    check_f_df(df1, df2)?;
    check_arg(f, "F distribution")?;
    if f <= 0.0 {
        return Ok(0.0);
    }
    if f.is_infinite() {
        return Ok(1.0);
    }
    Ok(beta_inc(0.5 * df1, 0.5 * df2, &f_arg(f, df1, df2)).0)
}

/// P(F > f) for the F distribution with (df1, df2) degrees of freedom; see
/// [`f_cdf`]. As R's `pf(f, df1, df2, lower.tail = FALSE)`.
pub fn f_sf(f: f64, df1: f64, df2: f64) -> StatsResult<f64> {
    check_f_df(df1, df2)?;
    check_arg(f, "F distribution")?;
    if f <= 0.0 {
        return Ok(1.0);
    }
    if f.is_infinite() {
        return Ok(0.0);
    }
    Ok(beta_inc(0.5 * df1, 0.5 * df2, &f_arg(f, df1, df2)).1)
}

/// The quantile f such that P(F ≤ f) = p for the F distribution with (df1, df2)
/// degrees of freedom (R's `qf`). Solved by safeguarded Newton iteration on
/// ln P(F ≤ f) (p ≤ 1/2) or ln P(F > f) (p > 1/2) against ln f.
pub fn f_quantile(p: f64, df1: f64, df2: f64) -> StatsResult<f64> {
    check_prob(p)?;
    check_f_df(df1, df2)?;
    let (a, b) = (0.5 * df1, 0.5 * df2);
    let upper = p > 0.5;
    let target = if upper { 1.0 - p } else { p };
    let eval = |f: f64| {
        let (lower, up, pref) = beta_inc(a, b, &f_arg(f, df1, df2));
        if upper {
            (up, -pref / up)
        } else {
            (lower, pref / lower)
        }
    };
    Ok(solve_tail(eval, target, 0.0, None, upper))
}

// ---------------------------------------------------------------------------
// χ²
// ---------------------------------------------------------------------------

/// P(X > x) for the χ² distribution with `df` degrees of freedom:
/// `Q(df/2, x/2)`, the regularized upper incomplete gamma function. As R's
/// `pchisq(x, df, lower.tail = FALSE)`. df must be finite and at most 1e8.
pub fn chisq_sf(x: f64, df: f64) -> StatsResult<f64> {
    check_finite_df(df, "chi-squared distribution")?;
    if df > CHISQ_MAX_DF {
        return Err(StatsError::InvalidArgument(format!(
            "chi-squared distribution: df above {CHISQ_MAX_DF:e} not supported, got {df}"
        )));
    }
    check_arg(x, "chi-squared distribution")?;
    if x <= 0.0 {
        return Ok(1.0);
    }
    if x.is_infinite() {
        return Ok(0.0);
    }
    Ok(gamma_inc(0.5 * df, 0.5 * x).1)
}

// ---------------------------------------------------------------------------
// Standard normal
// ---------------------------------------------------------------------------

/// Φ(x), the standard normal CDF (R's `pnorm`); NaN for NaN. The one Φ of
/// the crate.
///
/// Φ(x) = erfc(y*) / 2 with y* = −x/√2, by [`erfc`]. y* is not a double: y =
/// fl(−x/√2) is off by e = y* − y (computed exactly by Dekker's product and
/// the rounding error of the constant 1/√2), and erfc(y + e) = erfc(y) −
/// e (2/√π) e^(−y²) to first order restores the relative accuracy the
/// rounding of y would cost in the tails (a relative error of 2y·e, ~1e-13 at
/// x = −36). Relative error below 1e-15 for |x| ≤ 38 against mpmath
/// (`tests/reference/normal_mpmath.py`), down to Φ(−38) ≈ 2.9e-316.
///
/// ```
/// use study::stats::distributions::normal_cdf;
/// assert!((normal_cdf(1.959963984540054) - 0.975).abs() < 1e-15);
/// assert_eq!(normal_cdf(0.0), 0.5);
/// ```
pub fn normal_cdf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x.abs() > 40.0 {
        // Φ(−40) ≈ 3.7e-350 is below the least subnormal
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    // 1/√2 − fl(1/√2)
    const FRAC_1_SQRT_2_LO: f64 = -4.833_646_656_726_457e-17;
    let c = std::f64::consts::FRAC_1_SQRT_2;
    let y = -x * c;
    let e = product_error(-x, c, y) + (-x) * FRAC_1_SQRT_2_LO;
    let (r, gauss) = cody_erfc(y);
    0.5 * (r - e * std::f64::consts::FRAC_2_SQRT_PI * gauss)
}

/// a·b − p exactly, for p = fl(a·b) (Dekker's product with Veltkamp's
/// splitting, 1971; no overflow for the |a·b| < 1e300 used here).
#[inline]
fn product_error(a: f64, b: f64, p: f64) -> f64 {
    const SPLIT: f64 = 134_217_729.0; // 2^27 + 1
    let (ca, cb) = (SPLIT * a, SPLIT * b);
    let (ah, bh) = (ca - (ca - a), cb - (cb - b));
    let (al, bl) = (a - ah, b - bh);
    ((ah * bh - p) + ah * bl + al * bh) + al * bl
}

/// erfc(x) by W. J. Cody's rational Chebyshev approximations ("Rational
/// Chebyshev approximations for the error function", Math. Comp. 23 (1969)
/// 631–637; coefficients as in his public-domain SPECFUN routine CALERF):
/// erf(x) = x P(x²)/Q(x²) for |x| ≤ 0.46875, erfc(y) = e^(−y²) P(y)/Q(y) for
/// y ≤ 4, and erfc(y) = e^(−y²)/y (1/√π − R(1/y²)) beyond. Relative error
/// ~1e-16 (statrs 0.19's erfc is off by up to ~5e-11, too much here).
///
/// ```
/// use study::stats::distributions::erfc;
/// assert!((erfc(1.0) - 0.157_299_207_050_285_13).abs() < 1e-16);
/// ```
pub fn erfc(x: f64) -> f64 {
    cody_erfc(x).0
}

/// (erfc(x), e^(−x²)) by [`erfc`]'s approximations: the Gaussian factor each
/// range computes anyway, which [`normal_cdf`]'s correction needs.
#[allow(clippy::excessive_precision)] // the published coefficients, as published
#[inline]
fn cody_erfc(x: f64) -> (f64, f64) {
    const A: [f64; 5] = [
        3.161_123_743_870_565_6,
        113.864_154_151_050_156,
        377.485_237_685_302_021,
        3_209.377_589_138_469_47,
        0.185_777_706_184_603_153,
    ];
    const B: [f64; 4] =
        [23.601_290_952_344_120_9, 244.024_637_934_444_173, 1_282.616_526_077_372_28, 2_844.236_833_439_170_62];
    const C: [f64; 9] = [
        0.564_188_496_988_670_089,
        8.883_149_794_388_375_94,
        66.119_190_637_141_629_5,
        298.635_138_197_400_131,
        881.952_221_241_769_09,
        1_712.047_612_634_070_58,
        2_051.078_377_826_071_47,
        1_230.339_354_797_997_25,
        2.153_115_354_744_038_46e-8,
    ];
    const D: [f64; 8] = [
        15.744_926_110_709_834_7,
        117.693_950_891_312_499,
        537.181_101_862_009_858,
        1_621.389_574_566_690_19,
        3_290.799_235_733_459_63,
        4_362.619_090_143_247_16,
        3_439.367_674_143_721_64,
        1_230.339_354_803_749_42,
    ];
    const P: [f64; 6] = [
        0.305_326_634_961_232_344,
        0.360_344_899_949_804_439,
        0.125_781_726_111_229_246,
        0.016_083_785_148_742_276_6,
        6.587_491_615_298_378_03e-4,
        0.016_315_387_137_302_097_8,
    ];
    const Q: [f64; 5] = [
        2.568_520_192_289_822_42,
        1.872_952_849_923_460_47,
        0.527_905_102_951_428_412,
        0.060_518_341_312_441_319_1,
        0.002_335_204_976_268_691_85,
    ];
    const FRAC_1_SQRT_PI: f64 = 0.564_189_583_547_756_286_95;
    let y = x.abs();
    if y <= 0.468_75 {
        let ysq = y * y;
        let mut num = A[4] * ysq;
        let mut den = ysq;
        for i in 0..3 {
            num = (num + A[i]) * ysq;
            den = (den + B[i]) * ysq;
        }
        return (1.0 - x * (num + A[3]) / (den + B[3]), (-ysq).exp());
    }
    let (r, gauss) = if y <= 4.0 {
        let mut num = C[8] * y;
        let mut den = y;
        for i in 0..7 {
            num = (num + C[i]) * y;
            den = (den + D[i]) * y;
        }
        let gauss = (-y * y).exp();
        ((num + C[7]) / (den + D[7]) * gauss, gauss)
    } else if y < 27.5 {
        let ysq = 1.0 / (y * y);
        let mut num = P[5] * ysq;
        let mut den = ysq;
        for i in 0..4 {
            num = (num + P[i]) * ysq;
            den = (den + Q[i]) * ysq;
        }
        let r = ysq * (num + P[4]) / (den + Q[4]);
        // e^(−y²) split as e^(−t²) e^(−(y−t)(y+t)) with t = y rounded to 1/16, for relative accuracy
        // (erfc underflows to 0 beyond y ≈ 27.3; Cody stops at 26.543, before the subnormals)
        let t = (y * 16.0).trunc() / 16.0;
        let gauss = (-t * t).exp() * (-(y - t) * (y + t)).exp();
        ((FRAC_1_SQRT_PI - r) / y * gauss, gauss)
    } else {
        (0.0, 0.0)
    };
    if x < 0.0 {
        (2.0 - r, gauss)
    } else {
        (r, gauss)
    }
}

/// φ(z) for z ≥ 0 with exp(-z²/2) evaluated as exp(-h²/2) exp(-(z-h)(z+h)/2),
/// where h carries the leading 21 bits of z so that h² is exact.
fn normal_pdf_abs(z: f64) -> f64 {
    let h = (z * 1048576.0).trunc() / 1048576.0;
    let d = (z - h) * (z + h);
    INV_SQRT_2PI * (-0.5 * h * h).exp() * (-0.5 * d).exp()
}

/// Φ⁻¹(p), the standard normal quantile (R's `qnorm`): statrs' inverse-erfc
/// approximation refined by Halley steps on [`normal_cdf`] in the lower tail.
pub fn normal_quantile(p: f64) -> StatsResult<f64> {
    check_prob(p)?;
    if p == 0.5 {
        return Ok(0.0);
    }
    if p > 0.5 {
        // 1 - p is exact for p ≥ 0.5.
        return Ok(-normal_quantile(1.0 - p)?);
    }
    // Normal::new(0, 1) cannot fail: the parameters are constants.
    let n = Normal::new(0.0, 1.0).map_err(|e| StatsError::InvalidArgument(e.to_string()))?;
    let mut q = n.inverse_cdf(p);
    for _ in 0..3 {
        let dens = normal_pdf_abs(q.abs());
        if !(q.is_finite() && dens > 0.0) {
            break;
        }
        let r = (normal_cdf(q) - p) / dens;
        let step = r / (1.0 + 0.5 * q * r);
        q -= step;
        if step.abs() <= 1e-16 * q.abs() {
            break;
        }
    }
    Ok(q)
}

// ---------------------------------------------------------------------------
// Quantile solver
// ---------------------------------------------------------------------------

/// Solves tail(s) = target for s > 0, where `eval(s)` gives (tail probability,
/// d ln tail / d ln s) and the tail is decreasing in s when `decreasing`
/// (increasing otherwise). Newton steps on g(u) = ln(tail / target) in
/// u = ln s, applied as s ← s·exp(−g/g′) so that s keeps its full relative
/// precision; a step that leaves the current bracket in u is replaced by
/// bisection. Without a bracket, one is found by doubling steps from `guess`.
fn solve_tail(
    eval: impl Fn(f64) -> (f64, f64),
    target: f64,
    guess: f64,
    bracket: Option<(f64, f64)>,
    decreasing: bool,
) -> f64 {
    let ln_target = target.ln();
    // h(tail) > 0 means the root lies to the right.
    let h = |tail: f64| {
        let g = if (tail - target).abs() < 0.5 * target {
            ((tail - target) / target).ln_1p()
        } else {
            tail.ln() - ln_target
        };
        if decreasing {
            g
        } else {
            -g
        }
    };
    let u_max = f64::MAX.ln();
    let u_min = f64::MIN_POSITIVE.ln();
    let (mut lo, mut hi) = match bracket {
        Some(b) => b,
        None => {
            let dir = if h(eval(guess.exp()).0) > 0.0 { 1.0 } else { -1.0 };
            let mut step = 1.0;
            let mut near = guess;
            let mut far = guess + dir * step;
            loop {
                if far >= u_max {
                    far = u_max;
                    break;
                }
                if far <= u_min {
                    far = u_min;
                    break;
                }
                if (h(eval(far.exp()).0) > 0.0) != (dir > 0.0) {
                    break;
                }
                near = far;
                step *= 2.0;
                far = guess + dir * step;
            }
            if dir > 0.0 {
                (near, far)
            } else {
                (far, near)
            }
        }
    };
    // Quantiles beyond the range of f64.
    if hi >= u_max && h(eval(u_max.exp()).0) > 0.0 {
        return f64::INFINITY;
    }
    if lo <= u_min && h(eval(u_min.exp()).0) < 0.0 {
        return 0.0;
    }
    let mut u = guess.max(lo).min(hi);
    let mut s = u.exp();
    for _ in 0..400 {
        let (tail, slope) = eval(s);
        let hu = h(tail);
        if hu == 0.0 || hu.is_nan() {
            break;
        }
        if hu > 0.0 {
            lo = lo.max(u);
        } else {
            hi = hi.min(u);
        }
        let dh = if decreasing { slope } else { -slope };
        let delta = -hu / dh;
        let slack = 4.0 * EPS * u.abs().max(1.0);
        if delta.is_finite() && u + delta > lo - slack && u + delta < hi + slack {
            s *= delta.exp();
            u += delta;
            if delta.abs() <= 4.0 * EPS {
                break;
            }
        } else {
            u = 0.5 * (lo + hi);
            s = u.exp();
        }
    }
    s
}

// ---------------------------------------------------------------------------
// Special functions
// ---------------------------------------------------------------------------

/// Stirling remainder ω(x) = ln Γ(x) − [(x − 1/2) ln x − x + ln √(2π)] for
/// x ≥ 8: Σ B₂ₖ / (2k(2k−1) x^(2k−1)), k = 1..10 (truncation error < 2e-18).
fn stirling_remainder(x: f64) -> f64 {
    const C: [f64; 10] = [
        1.0 / 12.0,
        -1.0 / 360.0,
        1.0 / 1260.0,
        -1.0 / 1680.0,
        1.0 / 1188.0,
        -691.0 / 360360.0,
        1.0 / 156.0,
        -3617.0 / 122400.0,
        43867.0 / 244188.0,
        -174611.0 / 125400.0,
    ];
    let r = 1.0 / (x * x);
    let mut s = 0.0;
    for c in C.iter().rev() {
        s = s * r + c;
    }
    s / x
}

/// δ(x) = ln Γ(x) − [(x − ½) ln x − x + ln √(2π)] for x > 0: the Stirling
/// remainder for x ≥ 8, else from [`ln_gamma`].
pub(crate) fn stirling_delta(x: f64) -> f64 {
    if x >= 8.0 {
        stirling_remainder(x)
    } else {
        ln_gamma(x) - ((x - 0.5) * x.ln() - x + LN_SQRT_2PI)
    }
}

/// ln Γ(x) for x > 0: Stirling's series for x ≥ 8, shifted up by the
/// recurrence Γ(x) = Γ(x + n) / (x (x+1) … (x+n−1)) below. Absolute error
/// about 1e-15, which is what the callers (exponents) need.
pub(crate) fn ln_gamma(x: f64) -> f64 {
    if x >= 8.0 {
        return (x - 0.5) * x.ln() - x + LN_SQRT_2PI + stirling_remainder(x);
    }
    let mut prod = 1.0;
    let mut z = x;
    while z < 8.0 {
        prod *= z;
        z += 1.0;
    }
    (z - 0.5) * z.ln() - z + LN_SQRT_2PI + stirling_remainder(z) - prod.ln()
}

/// ln Γ(l) − ln Γ(l + s) for l ≥ 8 without cancelling the two large terms:
/// −s ln l − (l + s − 1/2) ln(1 + s/l) + s + ω(l) − ω(l + s).
fn ln_gamma_ratio(s: f64, l: f64) -> f64 {
    -s * l.ln() - (l + s - 0.5) * (s / l).ln_1p() + s + (stirling_remainder(l) - stirling_remainder(l + s))
}

/// ln B(a, b).
fn ln_beta(a: f64, b: f64) -> f64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    if hi >= 8.0 {
        if lo >= 8.0 {
            // (a − 1/2) ln(a/(a+b)) + b ln(b/(a+b)) − ln b / 2 + ln √(2π) + ω(a) + ω(b) − ω(a+b)
            let (ln_x0, ln_y0) = ln_ratio_pair(a, b);
            return (a - 0.5) * ln_x0 + b * ln_y0 - 0.5 * b.ln()
                + LN_SQRT_2PI
                + stirling_remainder(a)
                + stirling_remainder(b)
                - stirling_remainder(a + b);
        }
        return ln_gamma(lo) + ln_gamma_ratio(lo, hi);
    }
    ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b)
}

/// (ln(a/(a+b)), ln(b/(a+b))), each from the smaller of the two ratios so
/// that neither suffers the cancellation in 1 − b/(a+b).
fn ln_ratio_pair(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    if a <= b {
        ((a / s).ln(), (-a / s).ln_1p())
    } else {
        ((-b / s).ln_1p(), (b / s).ln())
    }
}

/// φ(e) = e − ln(1 + e) ≥ 0, given `ln1pe` = ln(1 + e) computed accurately by
/// the caller. Near 0 a series in u = e/(2+e) avoids the cancellation:
/// φ = u e − 2 Σ_{k≥1} u^(2k+1) / (2k+1).
fn log1pmx(e: f64, ln1pe: f64) -> f64 {
    if e > -0.71 && e < 2.44 {
        let u = e / (2.0 + e);
        let u2 = u * u;
        let mut term = u * u2;
        let mut sum = 0.0;
        let mut k = 3.0;
        loop {
            let add = term / k;
            sum += add;
            if add.abs() <= EPS * 0.25 * sum.abs() {
                break;
            }
            term *= u2;
            k += 2.0;
        }
        u * e - 2.0 * sum
    } else {
        e - ln1pe
    }
}

/// Argument of the incomplete beta function with its complement and their
/// logarithms, each accurate on its own.
struct BetaArg {
    x: f64,
    y: f64,
    ln_x: f64,
    ln_y: f64,
}

impl BetaArg {
    /// From the odds r = x / y and ln r (which may be finite where r over- or underflows).
    fn from_odds(r: f64, ln_r: f64) -> BetaArg {
        if r > 1.0 {
            let inv = 1.0 / r;
            BetaArg { x: 1.0 / (1.0 + inv), y: inv / (1.0 + inv), ln_x: -inv.ln_1p(), ln_y: -ln_r - inv.ln_1p() }
        } else {
            BetaArg { x: r / (1.0 + r), y: 1.0 / (1.0 + r), ln_x: ln_r - r.ln_1p(), ln_y: -r.ln_1p() }
        }
    }

    fn swapped(&self) -> BetaArg {
        BetaArg { x: self.y, y: self.x, ln_x: self.ln_y, ln_y: self.ln_x }
    }
}

/// x^a y^b / B(a, b) (DiDonato & Morris 1992, "brcomp").
///
/// For a, b ≥ 8 with x₀ = a/(a+b), λ = a y − b x:
/// √(a b / (2π (a+b))) · exp(−a φ(−λ/a) − b φ(λ/b) − ω(a) − ω(b) + ω(a+b)).
/// Otherwise the exponent a ln x + b ln y − ln B(a, b), with ln B for one
/// large parameter taken from [`ln_gamma_ratio`].
fn beta_prefactor(a: f64, b: f64, arg: &BetaArg) -> f64 {
    if arg.ln_x == f64::NEG_INFINITY || arg.ln_y == f64::NEG_INFINITY {
        return 0.0;
    }
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    if lo >= 8.0 {
        let s = a + b;
        let lambda = a * arg.y - b * arg.x;
        let e1 = -lambda / a; // x/x₀ − 1
        let e2 = lambda / b; // y/y₀ − 1
        let (ln_x0, ln_y0) = ln_ratio_pair(a, b);
        let z = a * log1pmx(e1, arg.ln_x - ln_x0) + b * log1pmx(e2, arg.ln_y - ln_y0);
        let corr = stirling_remainder(a) + stirling_remainder(b) - stirling_remainder(s);
        return (a * (b / s) / (2.0 * std::f64::consts::PI)).sqrt() * (-(z + corr)).exp();
    }
    let ln_b = if hi >= 8.0 { ln_gamma(lo) + ln_gamma_ratio(lo, hi) } else { ln_beta(a, b) };
    (a * arg.ln_x + b * arg.ln_y - ln_b).exp()
}

/// Regularized incomplete beta function: returns (I_x(a, b), 1 − I_x(a, b),
/// x^a y^b / B(a, b)), each of the two probabilities with full relative
/// accuracy.
///
/// * One parameter L ≥ 100 and the other s ≤ 1000: I at the argument of L
///   from [`beta_large`]; when that value exceeds 1/2 its complement comes
///   from the continued fraction with s first (which converges quickly
///   there), or from the expansion itself for s ≤ 30.
/// * Otherwise the continued fraction [`beta_cf`] for whichever of
///   I_x(a, b) and I_y(b, a) lies on the fast side of the mean,
///   x < (a + 1) / (a + b + 2); the other value is its complement.
///
/// With a large first parameter and x near 1 the continued fraction loses up
/// to 1e-11 (its odd coefficients approach −1), hence the first branch.
fn beta_inc(a: f64, b: f64, arg: &BetaArg) -> (f64, f64, f64) {
    if arg.x <= 0.0 && arg.ln_x == f64::NEG_INFINITY {
        return (0.0, 1.0, 0.0);
    }
    if arg.y <= 0.0 && arg.ln_y == f64::NEG_INFINITY {
        return (1.0, 0.0, 0.0);
    }
    let pref = beta_prefactor(a, b, arg);
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    if hi >= 100.0 && lo <= 1000.0 {
        // (w, w1) = (I at the large parameter's argument, its complement)
        let swapped = arg.swapped();
        let (big, small, big_arg, small_arg) = if a >= b { (a, b, arg, &swapped) } else { (b, a, &swapped, arg) };
        if let Some((w, w1)) = beta_large(big, small, big_arg) {
            let (w, w1) = if w > 0.5 && small > 30.0 {
                let c = beta_prefactor(small, big, small_arg) * beta_cf(small, big, small_arg.x) / small;
                (1.0 - c, c)
            } else {
                (w, w1)
            };
            return if a >= b { (w, w1, pref) } else { (w1, w, pref) };
        }
    }
    // x < (a + 1)/(a + b + 2), tested on y = 1 − x when x is near 1 (where x
    // itself may have rounded to 1).
    let direct = if arg.x <= 0.5 { arg.x < (a + 1.0) / (a + b + 2.0) } else { arg.y > (b + 1.0) / (a + b + 2.0) };
    if direct {
        let w = pref * beta_cf(a, b, arg.x) / a;
        (w, 1.0 - w, pref)
    } else {
        let w1 = pref * beta_cf(b, a, arg.y) / b;
        (1.0 - w1, w1, pref)
    }
}

/// (I_x(L, s), 1 − I_x(L, s)) for a large first parameter L: by
/// [`beta_large_a`] for s ≤ 30; above, from I_x(L, s₀) with s₀ = s − k ≤ 30
/// and the recurrence I_x(a, b + 1) = I_x(a, b) + x^a y^b / (b B(a, b))
/// (DLMF 8.17.21), whose added terms are all positive:
/// I_x(L, s) = I_x(L, s₀) + Σ_{m = s₀, s₀+1, …, s−1} x^L y^m / (m B(L, m)).
/// Only the first value is accurate when it exceeds 1/2.
fn beta_large(big: f64, small: f64, arg: &BetaArg) -> Option<(f64, f64)> {
    if !(big >= 100.0 && small <= big) {
        return None;
    }
    if small <= 30.0 {
        return beta_large_a(big, small, arg);
    }
    let k = (small - 30.0).ceil();
    let s0 = small - k;
    let (base, _) = beta_large_a(big, s0, arg)?;
    // term(m) = x^L y^m / (m B(L, m)); term(m+1) / term(m) = y (L + m) / (m + 1)
    // falls with m, so the terms are unimodal. Summed outwards from the
    // largest, where each direction decreases (an underflow to 0 then only
    // drops negligible terms), re-anchored on a direct evaluation every 32
    // steps so that rounding does not accumulate.
    let y = arg.y;
    let ratio = |m: f64| y * (big + m) / (m + 1.0);
    let steps = k as usize;
    let peak = ((y * big - 1.0) / (1.0 - y)).floor() + 1.0 - s0;
    let top = if peak.is_finite() { peak.max(0.0).min((steps - 1) as f64) as usize } else { 0 };
    let mut sum = 0.0;
    let mut term = 0.0;
    for (i, j) in (top..steps).enumerate() {
        let m = s0 + j as f64;
        term = if i % 32 == 0 { beta_prefactor(big, m, arg) / m } else { term * ratio(m - 1.0) };
        sum += term;
    }
    for (i, j) in (0..top).rev().enumerate() {
        let m = s0 + j as f64;
        term = if i % 32 == 0 { beta_prefactor(big, m, arg) / m } else { term / ratio(m) };
        sum += term;
    }
    let w = base + sum;
    Some((w, 1.0 - w))
}

/// Coefficients d₀..d₄₀ of g(w) = (sinh(w/2) / (w/2))^(b−1) = Σ dₙ w²ⁿ, from
/// ln(sinh(v)/v) = Σ_{k≥1} (−1)^(k+1) ζ(2k) / (k π^(2k)) v^(2k) (so the
/// coefficient of w^(2k) is B₂ₖ / (2k (2k)!)) and the recurrence
/// n dₙ = (b−1) Σ_{k=1..n} k lₖ dₙ₋ₖ for the exponential of a series.
fn sinhc_power_coefficients(b: f64) -> [f64; 41] {
    // B₂ₖ for k = 1..10; beyond, B₂ₖ / (2k)! = (−1)^(k+1) 2 ζ(2k) / (2π)^(2k).
    const B2K: [f64; 10] = [
        1.0 / 6.0,
        -1.0 / 30.0,
        1.0 / 42.0,
        -1.0 / 30.0,
        5.0 / 66.0,
        -691.0 / 2730.0,
        7.0 / 6.0,
        -3617.0 / 510.0,
        43867.0 / 798.0,
        -174611.0 / 330.0,
    ];
    let mut l = [0.0; 41];
    let mut fact = 1.0; // (2k)!
    let two_pi_sq = 4.0 * std::f64::consts::PI * std::f64::consts::PI;
    for k in 1..=40usize {
        let kf = k as f64;
        fact *= (2.0 * kf - 1.0) * (2.0 * kf);
        l[k] = if k <= 10 {
            B2K[k - 1] / (2.0 * kf * fact)
        } else {
            let zeta = 1.0 + 2f64.powi(-2 * k as i32) + 3f64.powi(-2 * k as i32) + 4f64.powi(-2 * k as i32);
            let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
            sign * zeta / (kf * two_pi_sq.powi(k as i32))
        };
    }
    let mut d = [0.0; 41];
    d[0] = 1.0;
    for n in 1..=40usize {
        let mut s = 0.0;
        for k in 1..=n {
            s += k as f64 * l[k] * d[n - k];
        }
        d[n] = (b - 1.0) * s / n as f64;
    }
    d
}

/// (I_x(a, b), 1 − I_x(a, b)) for large a by Temme's expansion in powers of
/// 1/ν², ν = a + (b − 1)/2 (cf. DiDonato & Morris 1992, "bgrat"): with
/// t = e^(−w), w₀ = −ln x and z = ν w₀,
///
///   I_x(a, b)     = Γ(a+b) / (Γ(a) ν^b) Σₙ dₙ Γ(b + 2n, z) / (Γ(b) ν²ⁿ),
///   1 − I_x(a, b) = Γ(a+b) / (Γ(a) ν^b) Σₙ dₙ γ(b + 2n, z) / (Γ(b) ν²ⁿ),
///
/// where dₙ are the coefficients of [`sinhc_power_coefficients`]. The first
/// is an asymptotic series, the second converges for w₀ < 2π. The smaller of
/// the two is summed, the other is its complement. Returns None when the
/// terms do not fall below the rounding level.
fn beta_large_a(a: f64, b: f64, arg: &BetaArg) -> Option<(f64, f64)> {
    let nu = a + 0.5 * (b - 1.0);
    let w0 = -arg.ln_x;
    let z = nu * w0;
    if !(a >= 8.0 && w0 > 0.0 && w0 < 1.0 && z.is_finite()) {
        return None;
    }
    let pre = (-ln_gamma_ratio(b, a) - b * nu.ln()).exp();
    let d = sinhc_power_coefficients(b);
    let (p0, q0) = gamma_inc(b, z);
    let r = gamma_prefactor(b, z); // z^b e^-z / Γ(b)
    let nu2 = nu * nu;
    let w2 = w0 * w0;
    let upper_form = q0 <= 0.5;
    let mut sum = if upper_form { q0 } else { p0 };
    let mut h = sum; // Γ(b+2n, z)/(Γ(b) ν²ⁿ) or γ(b+2n, z)/(Γ(b) ν²ⁿ)
    let mut w2n = 1.0; // w₀²ⁿ
    let mut converged = false;
    for n in 0..40usize {
        let s = b + 2.0 * n as f64;
        if upper_form {
            h = ((s + 1.0) * s * h + r * w2n * (s + 1.0 + z)) / nu2;
        } else {
            // γ(s+2, z) / Γ(b) = r z^(2n+2) Σ_k z^k / ((s+2)(s+3)…(s+2+k))
            let s2 = s + 2.0;
            let mut term = 1.0 / s2;
            let mut series = term;
            let mut k = 1.0;
            while term > series * EPS * 0.25 && k < 1e5 {
                term *= z / (s2 + k);
                series += term;
                k += 1.0;
            }
            h = r * w2n * w2 * series;
        }
        w2n *= w2;
        let add = d[n + 1] * h;
        sum += add;
        if add.abs() <= EPS * 0.25 * sum.abs() {
            converged = true;
            break;
        }
    }
    // sum = 0 is a legitimate underflow of the upper form (the tail is below
    // the smallest double); negative or NaN sums mean the expansion failed.
    if !converged || sum.is_nan() || sum < 0.0 {
        return None;
    }
    let v = pre * sum;
    Some(if upper_form { (v, 1.0 - v) } else { (1.0 - v, v) })
}

/// The continued fraction of I_x(a, b) · a B(a, b) / (x^a y^b)
/// (Numerical Recipes §6.4, eq. 6.4.5), by the modified Lentz method.
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        // Coefficients as products of ratios so that huge a or b cannot overflow.
        let aa = (m / (qam + m2)) * ((b - m) / (a + m2)) * x;
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -((a + m) / (a + m2)) * ((qab + m) / (qap + m2)) * x;
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() <= EPS {
            break;
        }
    }
    h
}

/// x^a e^-x / Γ(a).
fn gamma_prefactor(a: f64, x: f64) -> f64 {
    if a >= 8.0 {
        let e = (x - a) / a;
        let phi = log1pmx(e, (x / a).ln());
        return (a / (2.0 * std::f64::consts::PI)).sqrt() * (-(a * phi) - stirling_remainder(a)).exp();
    }
    (a * x.ln() - x - ln_gamma(a)).exp()
}

/// Regularized incomplete gamma functions (P(a, x), Q(a, x)) for x > 0.
fn gamma_inc(a: f64, x: f64) -> (f64, f64) {
    let pref = gamma_prefactor(a, x);
    if x < a + 1.0 {
        // P = x^a e^-x / Γ(a+1) · Σ x^n / ((a+1)…(a+n))   (NR 6.2.5)
        let mut term = 1.0;
        let mut sum = 1.0;
        let mut n = 1.0;
        for _ in 0..MAX_ITER {
            term *= x / (a + n);
            sum += term;
            if term <= sum * EPS * 0.25 {
                break;
            }
            n += 1.0;
        }
        let p = pref * sum / a;
        (p, 1.0 - p)
    } else {
        let q = pref * gamma_cf(a, x);
        (1.0 - q, q)
    }
}

/// The continued fraction of Q(a, x) Γ(a) / (x^a e^-x)
/// = 1/(x+1−a− 1(1−a)/(x+3−a− 2(2−a)/(x+5−a− …))) (NR 6.2.7), modified Lentz.
fn gamma_cf(a: f64, x: f64) -> f64 {
    let mut b = (x - a) + 1.0;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..MAX_ITER {
        let i = i as f64;
        let an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() <= EPS {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::excessive_precision)] // reference digits as printed by mpmath
    fn erfc_matches_reference_values() {
        // mpmath.erfc at 30 digits
        let cases = [
            (-2.0, 1.995_322_265_018_952_7),
            (-0.5, 1.520_499_877_813_046_5),
            (0.1, 0.887_537_083_981_715_05),
            (0.3, 0.671_373_240_540_872_55),
            (0.5, 0.479_500_122_186_953_48),
            (1.0, 0.157_299_207_050_285_13),
            (2.0, 0.004_677_734_981_047_266_2),
            (3.0, 2.209_049_699_858_544_1e-5),
            (5.0, 1.537_459_794_428_034_8e-12),
            (10.0, 2.088_487_583_762_544_8e-45),
        ];
        for (x, e) in cases {
            let got = erfc(x);
            assert!((got - e).abs() <= 4e-16 * e, "erfc({x}) = {got:e}, expected {e:e}");
        }
    }

    #[test]
    fn ln_gamma_known_values() {
        // ln Γ(n) = ln((n−1)!), ln Γ(1/2) = ln √π
        let mut fact: f64 = 1.0;
        for n in 1..30 {
            let want = fact.ln();
            assert!((ln_gamma(n as f64) - want).abs() < 4e-15 * want.abs().max(1.0), "n = {n}");
            fact *= n as f64;
        }
        let e = (ln_gamma(0.5) - 0.5 * std::f64::consts::PI.ln()).abs();
        assert!(e < 4e-15, "{e:e}");
    }

    #[test]
    fn ln_beta_forms_agree() {
        for &(a, b) in &[(8.0, 9.5), (20.0, 300.0), (0.5, 40.0), (3.0, 4.0)] {
            let direct = ln_gamma(a) + ln_gamma(b) - ln_gamma(a + b);
            assert!((ln_beta(a, b) - direct).abs() < 1e-12, "{a} {b}");
        }
    }

    #[test]
    fn log1pmx_matches_direct_where_well_conditioned() {
        for &e in &[-0.7_f64, -0.3, 0.5, 1.0, 2.4, 3.0] {
            let direct = e - e.ln_1p();
            let series = log1pmx(e, e.ln_1p());
            assert!((series - direct).abs() <= 1e-14 * direct, "{e}");
        }
        // e = 1e-5: e²/2 − e³/3 + e⁴/4
        let e = 1e-5_f64;
        let want = e * e / 2.0 - e * e * e / 3.0 + e.powi(4) / 4.0;
        assert!((log1pmx(e, e.ln_1p()) - want).abs() <= 1e-15 * want);
    }
}
