//! Normal Q–Q plot of one sample (e.g. a metric's residuals at one level),
//! for the Shapiro–Wilk checks: the standardized sample quantiles
//! z₍ᵢ₎ = (x₍ᵢ₎ − x̄)/s against the normal quantiles Φ⁻¹(pᵢ) at R's plotting
//! positions `ppoints(n)`, pᵢ = (i − a)/(n + 1 − 2a) with a = 3/8 for n ≤ 10
//! and 1/2 above (as `qqnorm`), with the identity line and its pointwise 95 %
//! envelope Φ⁻¹(pᵢ) ± 1.96 √(pᵢ(1 − pᵢ)/n) / φ(Φ⁻¹(pᵢ)) (the asymptotic
//! standard error of an order statistic, as `car::qqPlot`'s normal envelope).
//! The annotation (e.g. the test result) goes in the emptiest corner.
//!
//! Drawn by [`super::scatter_plot`]: the points in the condition's colour,
//! the line and envelope as its band.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{check_finite, PlotError};
use super::scatter::{scatter_plot, BandSample, ScatterPlot, ScatterPoint};
use super::style::FigureStyle;
use super::Labels;
use crate::stats::nonparametric::qnorm::qnorm;

/// Input of [`qq_plot`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QqPlot {
    /// Title and axis labels.
    pub labels: Labels,
    /// The condition the sample belongs to (sets the colour).
    pub condition: String,
    /// The sample (any order), at least 3 values that are not all equal.
    pub values: Vec<f64>,
    /// Text for a corner of the plot (e.g. `"W = 0.93, p = .210"`).
    pub annotation: String,
}

/// R's `ppoints(n)`.
pub fn ppoints(n: usize) -> Vec<f64> {
    let a = if n <= 10 { 0.375 } else { 0.5 };
    (1..=n).map(|i| (i as f64 - a) / (n as f64 + 1.0 - 2.0 * a)).collect()
}

/// Writes the Q–Q plot (see the module documentation).
pub fn qq_plot(path: &Path, style: &FigureStyle, fig: &QqPlot) -> Result<(), PlotError> {
    check_finite(&fig.values, || "values".into())?;
    let n = fig.values.len();
    if n < 3 {
        return Err(PlotError::InvalidArgument(format!("a Q–Q plot needs at least 3 values, got {n}")));
    }
    let mean = fig.values.iter().sum::<f64>() / n as f64;
    let sd = (fig.values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    if !(sd > 0.0 && sd.is_finite()) {
        return Err(PlotError::InvalidArgument("a Q–Q plot needs values that are not all equal".into()));
    }
    let mut sorted = fig.values.clone();
    sorted.sort_by(f64::total_cmp);
    let p = ppoints(n);
    let z: Vec<f64> = p.iter().map(|&p| qnorm(p, true)).collect();
    let points = sorted
        .iter()
        .zip(&z)
        .map(|(x, q)| ScatterPoint { condition: fig.condition.clone(), x: *q, y: (x - mean) / sd })
        .collect();
    let density = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let band = p
        .iter()
        .zip(&z)
        .map(|(&p, &q)| {
            let se = (p * (1.0 - p) / n as f64).sqrt() / density(q);
            BandSample { x: q, fit: q, lower: q - 1.96 * se, upper: q + 1.96 * se }
        })
        .collect();
    let scatter = ScatterPlot {
        labels: fig.labels.clone(),
        points,
        band,
        annotation: fig.annotation.clone(),
        fit_label: "Normal line, 95 % envelope".into(),
    };
    scatter_plot(path, style, &scatter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plotting_positions_as_r() {
        // R: ppoints(4) = 0.1470588 0.3823529 0.6176471 0.8529412; ppoints(12)[1] = 1/24
        let p = ppoints(4);
        assert!((p[0] - 0.625 / 4.25).abs() < 1e-15 && (p[3] - 3.625 / 4.25).abs() < 1e-15);
        assert!((ppoints(12)[0] - 0.5 / 12.0).abs() < 1e-15);
    }

    #[test]
    fn bad_samples_are_errors() {
        let style = FigureStyle::new(&["a".to_string()]).unwrap();
        let fig = |values: Vec<f64>| QqPlot {
            labels: Labels::new("t", "x", "y"),
            condition: "a".into(),
            values,
            annotation: String::new(),
        };
        let path = std::env::temp_dir().join("study-qq-never-written.png");
        assert!(qq_plot(&path, &style, &fig(vec![1.0, 2.0])).is_err());
        assert!(qq_plot(&path, &style, &fig(vec![1.0; 5])).is_err());
        assert!(qq_plot(&path, &style, &fig(vec![1.0, f64::NAN, 2.0])).is_err());
    }
}
