//! The Shapiro–Wilk test of normality with Royston's (1995) approximation of
//! the coefficients and of the null distribution of W, as R's `shapiro.test`
//! (algorithm AS R94, R's `swilk.c`), for 3 ≤ n ≤ 5000.
//!
//! For the sorted sample x₍₁₎ ≤ … ≤ x₍ₙ₎ and coefficients aᵢ (antisymmetric,
//! aₙ₊₁₋ᵢ = −aᵢ):
//!
//! ```text
//! W = (Σ aᵢ x₍ᵢ₎)² / Σ (xᵢ − x̄)²
//! ```
//!
//! computed as the squared correlation of a and x, through 1 − W to keep its
//! precision near 1. The coefficients start from mᵢ = Φ⁻¹((i − 3/8)/(n + 1/4));
//! the two largest are Royston's polynomials in 1/√n, the rest mᵢ rescaled so
//! that Σ a² = 1 (a₁ = √½ for n = 3).
//!
//! p-value: for n = 3 exactly, p = (6/π)(asin √W − π/3); for 4 ≤ n ≤ 11,
//! with γ = −2.273 + 0.459 n, y = −ln(γ − ln(1 − W)) is normal with mean and log-SD
//! cubic polynomials in n (p = 10⁻⁹⁹ when ln(1 − W) ≥ γ, as R); for n ≥ 12,
//! y = ln(1 − W) is normal with mean cubic and log-SD quadratic in ln n;
//! p = P(Y > y).
//!
//! References: Shapiro & Wilk (1965), Biometrika 52, 591–611; Royston (1992),
//! Statistics and Computing 2, 117–119; Royston (1995), Applied Statistics 44,
//! 547–551 (AS R94); R `shapiro.test`.

use super::distributions::normal_cdf;
use super::nonparametric::qnorm::qnorm;
use super::nonparametric::TestMethod;
use super::{check_finite, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Largest sample size of the approximation (R's limit).
pub const SHAPIRO_MAX_N: usize = 5000;

/// Result of [`shapiro_wilk`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapiroWilk {
    /// The statistic W (in (0, 1]).
    pub statistic: f64,
    /// p-value of H0: the sample is drawn from a normal distribution.
    pub p: f64,
    /// Exact for n = 3, Royston's normal approximation otherwise.
    pub method: TestMethod,
    /// Sample size.
    pub n: usize,
}

/// Horner form of R's `poly` in swilk.c: c₀ + c₁x + … + c_(k−1)x^(k−1).
fn poly(c: &[f64], x: f64) -> f64 {
    let nord = c.len();
    let mut ret = c[0];
    if nord > 1 {
        let mut p = x * c[nord - 1];
        for j in (1..nord - 1).rev() {
            p = (p + c[j]) * x;
        }
        ret += p;
    }
    ret
}

/// Shapiro–Wilk test (R: `shapiro.test(x)`).
///
/// Errors: fewer than 3 or more than 5000 values, non-finite values,
/// `ZeroVariance` when all values are equal.
///
/// # Example
/// R's `shapiro.test` on the first group of the sleep data: W = 0.92581, p = .4079.
/// ```
/// use study::stats::normality::shapiro_wilk;
/// let x = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0];
/// let s = shapiro_wilk(&x).unwrap();
/// assert!((s.statistic - 0.925_806_028_9).abs() < 1e-9);
/// assert!((s.p - 0.407_928_796_4).abs() < 1e-8);
/// ```
pub fn shapiro_wilk(x: &[f64]) -> StatsResult<ShapiroWilk> {
    let what = "Shapiro–Wilk test";
    check_finite(x, what)?;
    let n = x.len();
    if n < 3 {
        return Err(StatsError::TooFewObservations { what: what.into(), needed: 3, got: n });
    }
    if n > SHAPIRO_MAX_N {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: the approximation holds for n up to {SHAPIRO_MAX_N}, got {n}"
        )));
    }
    let mut x = x.to_vec();
    x.sort_by(f64::total_cmp);
    let mut range = x[n - 1] - x[0];
    if range == 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: all values are identical") });
    }
    if !range.is_finite() {
        // The range overflows: halve the sample (exact) first.
        for v in x.iter_mut() {
            *v *= 0.5;
        }
        range = x[n - 1] - x[0];
    }
    if range < 1e-10 {
        // R rescales tiny ranges before calling swilk.
        for v in x.iter_mut() {
            *v /= range;
        }
        range = x[n - 1] - x[0];
    }
    let (w, w1) = statistic(&x, &coefficients(n), range);
    let method = if n == 3 { TestMethod::Exact } else { TestMethod::Asymptotic };
    Ok(ShapiroWilk { statistic: w, p: p_value(w, w1, n), method, n })
}

/// The coefficients a[1..=n/2] (index 0 unused), R's swilk.c.
fn coefficients(n: usize) -> Vec<f64> {
    const C1: [f64; 6] = [0.0, 0.221157, -0.147981, -2.07119, 4.434685, -2.706056];
    const C2: [f64; 6] = [0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633];
    let nn2 = n / 2;
    let mut a = vec![0.0; nn2 + 1];
    let an = n as f64;
    if n == 3 {
        a[1] = std::f64::consts::FRAC_1_SQRT_2;
        return a;
    }
    let an25 = an + 0.25;
    let mut summ2 = 0.0;
    for (i, ai) in a.iter_mut().enumerate().skip(1) {
        *ai = qnorm((i as f64 - 0.375) / an25, true);
        summ2 += *ai * *ai;
    }
    summ2 *= 2.0;
    let ssumm2 = summ2.sqrt();
    let rsn = 1.0 / an.sqrt();
    let a1 = poly(&C1, rsn) - a[1] / ssumm2;
    let (i1, fac) = if n > 5 {
        let a2 = -a[2] / ssumm2 + poly(&C2, rsn);
        let fac =
            ((summ2 - 2.0 * (a[1] * a[1]) - 2.0 * (a[2] * a[2])) / (1.0 - 2.0 * (a1 * a1) - 2.0 * (a2 * a2))).sqrt();
        a[2] = a2;
        (3, fac)
    } else {
        (2, ((summ2 - 2.0 * (a[1] * a[1])) / (1.0 - 2.0 * (a1 * a1))).sqrt())
    };
    a[1] = a1;
    for ai in a.iter_mut().skip(i1) {
        *ai /= -fac;
    }
    a
}

/// sign(i − j) as a double.
fn sign(i: usize, j: usize) -> f64 {
    match i.cmp(&j) {
        std::cmp::Ordering::Less => -1.0,
        std::cmp::Ordering::Equal => 0.0,
        std::cmp::Ordering::Greater => 1.0,
    }
}

/// (W, 1 − W) of the sorted sample x with coefficients a, as swilk.c.
fn statistic(x: &[f64], a: &[f64], range: f64) -> (f64, f64) {
    let n = x.len();
    let mut sx = x[0] / range;
    let mut sa = -a[1];
    let mut j = n - 1;
    let mut i = 1;
    while i < n {
        sx += x[i] / range;
        i += 1;
        if i != j {
            sa += sign(i, j) * a[i.min(j)];
        }
        j -= 1;
    }
    let nf = n as f64;
    sa /= nf;
    sx /= nf;
    let (mut ssa, mut ssx, mut sax) = (0.0, 0.0, 0.0);
    for (i, xi) in x.iter().enumerate() {
        let j = n - 1 - i;
        let asa = if i != j { sign(i, j) * a[1 + i.min(j)] - sa } else { -sa };
        let xsx = xi / range - sx;
        ssa += asa * asa;
        ssx += xsx * xsx;
        sax += asa * xsx;
    }
    let ssassx = (ssa * ssx).sqrt();
    let w1 = (ssassx - sax) * (ssassx + sax) / (ssa * ssx);
    (1.0 - w1, w1)
}

/// Royston's p-value of W (swilk.c).
fn p_value(w: f64, w1: f64, n: usize) -> f64 {
    const G: [f64; 2] = [-2.273, 0.459];
    const C3: [f64; 4] = [0.544, -0.39978, 0.025054, -6.714e-4];
    const C4: [f64; 4] = [1.3822, -0.77857, 0.062767, -0.0020322];
    const C5: [f64; 4] = [-1.5861, -0.31082, -0.083751, 0.0038915];
    const C6: [f64; 3] = [-0.4803, -0.082676, 0.0030302];
    if n == 3 {
        const PI6: f64 = 1.90985931710274; // 6/π, as R writes it
        return (PI6 * (w.sqrt().asin() - std::f64::consts::FRAC_PI_3)).max(0.0);
    }
    let an = n as f64;
    let mut y = w1.ln();
    let xx = an.ln();
    let (m, s) = if n <= 11 {
        let gamma = poly(&G, an);
        if y >= gamma {
            return 1e-99;
        }
        y = -(gamma - y).ln();
        (poly(&C3, an), poly(&C4, an).exp())
    } else {
        (poly(&C5, xx), poly(&C6, xx).exp())
    };
    normal_cdf(-((y - m) / s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_samples() {
        // R: shapiro.test(c(148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236))
        // W = 0.79, p-value = 0.0069 (rounded)
        let r = shapiro_wilk(&[148.0, 154.0, 158.0, 160.0, 161.0, 162.0, 166.0, 170.0, 182.0, 195.0, 236.0]).unwrap();
        assert!((r.statistic - 0.79).abs() < 0.005, "{}", r.statistic);
        assert!(r.p < 0.01 && r.p > 0.005, "{}", r.p);
        // n = 3: exact p; equally spaced values give W = 1, p = 1
        let r = shapiro_wilk(&[1.0, 2.0, 3.0]).unwrap();
        assert!((r.statistic - 1.0).abs() < 1e-12 && (r.p - 1.0).abs() < 1e-9);
    }

    #[test]
    fn errors() {
        assert!(matches!(shapiro_wilk(&[1.0, 2.0]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(shapiro_wilk(&[2.0; 5]), Err(StatsError::ZeroVariance { .. })));
        assert!(shapiro_wilk(&[1.0, 2.0, f64::NAN]).is_err());
        assert!(shapiro_wilk(&vec![1.0; SHAPIRO_MAX_N + 1]).is_err());
        // a huge range is halved, not overflowed
        let r = shapiro_wilk(&[-1.7e308, 0.0, 1.0, 1.7e308]).unwrap();
        assert!(r.statistic.is_finite() && r.p.is_finite());
    }
}
