//! The standard normal quantile exactly as R's `qnorm(p, lower.tail)`
//! evaluates it, for the targets ±z₁₋α/₂ of the Wilcoxon interval roots:
//! `uniroot` on a step function follows the last bit of its target, so the
//! intervals reproduce R's only from R's own quantile.
//!
//! Algorithm AS 241 (PPND16) of Wichura (1988), *The percentage points of the
//! normal distribution*, Applied Statistics 37, 477–484: with p′ the lower-tail
//! probability (1/2 − p + 1/2 for the upper tail, as R forms it) and q = p′ − 1/2,
//! a rational function of r = 0.180625 − q² for |q| ≤ 0.425, else of
//! r = √(−ln min(p′, 1 − p′)) − 1.6 for r ≤ 5 (tail areas down to e⁻²⁵ ≈ 1.4e-11).
//! Smaller tail areas, far beyond any confidence level, use
//! [`crate::stats::distributions::normal_quantile`].

use crate::stats::distributions::normal_quantile;

#[allow(clippy::excessive_precision)] // the published coefficients, as published
const A: [f64; 8] = [
    3.387132872796366608,
    133.14166789178437745,
    1971.5909503065514427,
    13731.693765509461125,
    45921.953931549871457,
    67265.770927008700853,
    33430.575583588128105,
    2509.0809287301226727,
];
#[allow(clippy::excessive_precision)]
const B: [f64; 8] = [
    1.0,
    42.313330701600911252,
    687.1870074920579083,
    5394.1960214247511077,
    21213.794301586595867,
    39307.89580009271061,
    28729.085735721942674,
    5226.495278852854561,
];
#[allow(clippy::excessive_precision)]
const C: [f64; 8] = [
    1.42343711074968357734,
    4.6303378461565452959,
    5.7694972214606914055,
    3.64784832476320460504,
    1.27045825245236838258,
    0.24178072517745061177,
    0.0227238449892691845833,
    7.7454501427834140764e-4,
];
#[allow(clippy::excessive_precision)]
const D: [f64; 8] = [
    1.0,
    2.05319162663775882187,
    1.6763848301838038494,
    0.68976733498510000455,
    0.14810397642748007459,
    0.0151986665636164571966,
    5.475938084995344946e-4,
    1.05075007164441684324e-9,
];

/// Horner evaluation from the highest coefficient down, in R's order of operations.
fn horner(c: &[f64; 8], r: f64) -> f64 {
    c.iter().rev().skip(1).fold(c[7], |acc, &k| acc * r + k)
}

/// R's `qnorm(p, lower.tail = lower_tail)` for p in [0, 1]: ±∞ at the ends,
/// NaN outside.
pub fn qnorm(p: f64, lower_tail: bool) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    let (at_low, at_high) = if lower_tail { (0.0, 1.0) } else { (1.0, 0.0) };
    if p == at_low {
        return f64::NEG_INFINITY;
    }
    if p == at_high {
        return f64::INFINITY;
    }
    let p_lower = if lower_tail { p } else { 0.5 - p + 0.5 };
    let q = p_lower - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * horner(&A, r) / horner(&B, r);
    }
    // the smaller tail area, as R forms it
    let tail = if q > 0.0 {
        if lower_tail {
            0.5 - p + 0.5
        } else {
            p
        }
    } else {
        p_lower
    };
    let r = (-tail.ln()).sqrt();
    let val = if r <= 5.0 {
        let r = r - 1.6;
        horner(&C, r) / horner(&D, r)
    } else {
        return match normal_quantile(tail) {
            Ok(z) if q < 0.0 => z,
            Ok(z) => -z,
            Err(_) => f64::NAN,
        };
    };
    if q < 0.0 {
        -val
    } else {
        val
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // reference values as R prints them (17 digits)
mod tests {
    use super::*;

    #[test]
    fn bits_of_r() {
        // R: sprintf("%.17e", qnorm(c(0.05, 0.1, 0.2, 0.0125))), and with lower.tail = FALSE
        assert_eq!(qnorm(0.05, true), -1.64485362695147264e+00);
        assert_eq!(qnorm(0.05, false), 1.64485362695147264e+00);
        assert_eq!(qnorm(0.1, true), -1.28155156554460081e+00);
        assert_eq!(qnorm(0.2, true), -8.41621233572914185e-01);
        assert_eq!(qnorm(0.2, false), 8.41621233572914407e-01);
        assert_eq!(qnorm(0.0125, true), -2.24140272760494463e+00);
        assert_eq!(qnorm(0.0125, false), 2.24140272760494463e+00);
        assert_eq!(qnorm(0.0, true), f64::NEG_INFINITY);
        assert!(qnorm(1.5, true).is_nan());
        assert!((qnorm(1e-12, true) + 7.034483825301131).abs() < 1e-12);
    }
}
