//! Simple linear regression y = β₀ + β₁·x + ε by ordinary least squares, with the
//! standard errors of the coefficients and the confidence band of the mean response.
//!
//! All sums are taken about the (refined) means in a second pass, and the residual
//! sum of squares is accumulated from the residuals themselves rather than as
//! Syy − β₁·Sxy, which would cancel catastrophically when R² is close to 1. On the
//! NIST StRD `Norris` data this reproduces the certified values to ≥ 12 digits.

use super::descriptive::mean_unchecked as mean;
use super::distributions::t_quantile;
use super::{check_finite, check_len, scaled, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// An ordinary least-squares line fitted to (x, y) pairs; see [`linear_fit`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearFit {
    /// β̂₀ = ȳ − β̂₁·x̄.
    pub intercept: f64,
    /// β̂₁ = Sxy / Sxx.
    pub slope: f64,
    /// SE(β̂₀) = s·√(1/n + x̄²/Sxx).
    pub intercept_se: f64,
    /// SE(β̂₁) = s / √Sxx.
    pub slope_se: f64,
    /// s = √(SSE / df), the residual standard deviation (R's `sigma`).
    pub residual_sd: f64,
    /// R² = SSR / (SSR + SSE) with SSR = β̂₁²·Sxx (R's `summary.lm` form).
    pub r_squared: f64,
    /// Residual degrees of freedom, n − 2.
    pub df: f64,
    /// Number of (x, y) pairs.
    pub n: usize,
    /// x̄, the mean of the predictor.
    pub x_mean: f64,
    /// ȳ, the mean of the response (the fitted line passes through (x̄, ȳ)).
    pub y_mean: f64,
    /// Sxx = Σ(xᵢ − x̄)².
    pub sxx: f64,
}

/// One point of a confidence band; see [`LinearFit::band_over`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandPoint {
    /// Predictor value.
    pub x: f64,
    /// Fitted mean response β̂₀ + β̂₁·x.
    pub fit: f64,
    /// Lower confidence limit of the mean response.
    pub lower: f64,
    /// Upper confidence limit of the mean response.
    pub upper: f64,
}

/// Fits y = β₀ + β₁·x by least squares, as R's `lm(y ~ x)` with `summary()`:
///
/// - β̂₁ = Sxy/Sxx, β̂₀ = ȳ − β̂₁x̄ (centred sums, two passes);
/// - SSE = Σ((yᵢ − ȳ) − β̂₁(xᵢ − x̄))², s = √(SSE/(n − 2));
/// - SE(β̂₁) = s/√Sxx, SE(β̂₀) = s·√(1/n + x̄²/Sxx);
/// - R² = β̂₁²Sxx / (β̂₁²Sxx + SSE).
///
/// A perfect fit is allowed (s = 0, both SEs 0, R² = 1).
///
/// Errors: `LengthMismatch`, `NonFinite`, `TooFewObservations` (n < 3: with two points
/// there are no residual degrees of freedom), `ZeroVariance` when x is constant (the
/// slope is undefined) or y is constant (R² is undefined).
pub fn linear_fit(x: &[f64], y: &[f64]) -> StatsResult<LinearFit> {
    let what = "linear_fit";
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch { what: what.to_string(), a: x.len(), b: y.len() });
    }
    check_finite(x, "linear_fit: x")?;
    check_finite(y, "linear_fit: y")?;
    check_len(x, 3, what)?;
    let n = x.len();
    // Fitted to x and y each multiplied by a power of two (exact, see `unit_scale`) so
    // that no sum over- or underflows; the coefficients are scaled back at the end.
    let (sx, sy) = (unit_scale(x), unit_scale(y));
    let (xs, ys) = (scaled(x, sx), scaled(y, sy));
    let (x, y) = (xs.as_slice(), ys.as_slice());
    let (mx, my) = (mean(x), mean(y));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a - mx, b - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    if x.iter().all(|&v| v == x[0]) || sxx == 0.0 {
        return Err(StatsError::ZeroVariance { what: "linear_fit: x".to_string() });
    }
    if y.iter().all(|&v| v == y[0]) || syy == 0.0 {
        return Err(StatsError::ZeroVariance { what: "linear_fit: y".to_string() });
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| {
            let e = (b - my) - slope * (a - mx);
            e * e
        })
        .sum();
    let df = (n - 2) as f64;
    let s = (sse / df).sqrt();
    let ssr = slope * slope * sxx;
    let r_squared = ssr / (ssr + sse);
    // Back to the data's units: y-values divided by sy, x-values by sx, slopes times sx/sy.
    let (ix, iy) = (1.0 / sx, 1.0 / sy);
    Ok(LinearFit {
        intercept: intercept * iy,
        slope: slope * sx * iy,
        intercept_se: s * (1.0 / n as f64 + mx * mx / sxx).sqrt() * iy,
        slope_se: s / sxx.sqrt() * sx * iy,
        residual_sd: s * iy,
        r_squared,
        df,
        n,
        x_mean: mx * ix,
        y_mean: my * iy,
        sxx: sxx * ix * ix,
    })
}

impl LinearFit {
    /// The fitted mean response at x0, β̂₀ + β̂₁·x0, evaluated as ȳ + β̂₁·(x0 − x̄):
    /// the same line, but without the cancellation between a large intercept and a
    /// large β̂₁·x0 when the predictor has a big offset.
    pub fn predict(&self, x0: f64) -> f64 {
        self.y_mean + self.slope * (x0 - self.x_mean)
    }

    /// Standard error of the mean response at x0:
    /// s·√(1/n + (x0 − x̄)²/Sxx).
    fn se_fit(&self, x0: f64) -> f64 {
        let d = x0 - self.x_mean;
        self.residual_sd * (1.0 / self.n as f64 + d * d / self.sxx).sqrt()
    }

    fn t_crit(&self, conf_level: f64) -> StatsResult<f64> {
        if !(conf_level > 0.0 && conf_level < 1.0) {
            return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf_level}")));
        }
        t_quantile((1.0 + conf_level) / 2.0, self.df)
    }

    /// `(fit, lower, upper)`: the `conf_level` confidence interval of the mean response
    /// at x0, ŷ ± t_{df,(1+c)/2}·s·√(1/n + (x0 − x̄)²/Sxx), as R's
    /// `predict(lm(y ~ x), data.frame(x = x0), interval = "confidence", level = c)`.
    ///
    /// Errors: `NonFinite` (x0), `InvalidArgument` (conf_level outside (0, 1)).
    pub fn confidence_band(&self, x0: f64, conf_level: f64) -> StatsResult<(f64, f64, f64)> {
        check_finite(&[x0], "confidence_band: x0")?;
        let tq = self.t_crit(conf_level)?;
        let fit = self.predict(x0);
        let h = tq * self.se_fit(x0);
        Ok((fit, fit - h, fit + h))
    }

    /// [`confidence_band`](Self::confidence_band) at every value of `xs`, in order, for
    /// plotting the band (e.g. over an evenly spaced grid of the observed x range).
    ///
    /// Errors: as `confidence_band` (a non-finite grid value is reported by index).
    pub fn band_over(&self, xs: &[f64], conf_level: f64) -> StatsResult<Vec<BandPoint>> {
        check_finite(xs, "band_over: xs")?;
        let tq = self.t_crit(conf_level)?;
        Ok(xs
            .iter()
            .map(|&x| {
                let fit = self.predict(x);
                let h = tq * self.se_fit(x);
                BandPoint { x, fit, lower: fit - h, upper: fit + h }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_line_has_zero_width_band() {
        let fit = linear_fit(&[1.0, 2.0, 3.0, 4.0], &[3.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(fit.slope, 2.0);
        assert_eq!(fit.intercept, 1.0);
        assert_eq!(fit.residual_sd, 0.0);
        assert_eq!(fit.r_squared, 1.0);
        assert_eq!(fit.confidence_band(10.0, 0.95).unwrap(), (21.0, 21.0, 21.0));
    }

    #[test]
    fn errors() {
        assert!(matches!(linear_fit(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(linear_fit(&[1.0, 2.0, 3.0], &[2.0, 2.0, 2.0]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(linear_fit(&[1.0, 2.0], &[1.0, 2.0]), Err(StatsError::TooFewObservations { .. })));
        let fit = linear_fit(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0]).unwrap();
        assert!(fit.confidence_band(1.0, 0.0).is_err());
        assert!(fit.band_over(&[1.0, f64::INFINITY], 0.9).is_err());
    }
}
