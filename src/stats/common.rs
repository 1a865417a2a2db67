//! Types shared by every kernel: the error type and input checks.

use serde::Serialize;

/// Why a statistic could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    /// Fewer observations than the statistic needs.
    #[error("{what}: needs at least {needed} observations, got {got}")]
    TooFewObservations { what: String, needed: usize, got: usize },
    /// Fewer groups (levels, items, variables) than the statistic needs.
    #[error("{what}: needs at least {needed} groups, got {got}")]
    TooFewGroups { what: String, needed: usize, got: usize },
    /// A value is NaN or infinite.
    #[error("{what}: value {index} is not a finite number")]
    NonFinite { what: String, index: usize },
    /// Inputs that must have the same length do not.
    #[error("{what}: lengths differ ({a} vs {b})")]
    LengthMismatch { what: String, a: usize, b: usize },
    /// All values are equal (or the error term is zero), so the statistic is undefined.
    #[error("{what}: zero variance, the statistic is undefined")]
    ZeroVariance { what: String },
    /// Any other invalid argument (a probability outside (0, 1), df <= 0, ...).
    #[error("{0}")]
    InvalidArgument(String),
    /// A result in the data's units (a mean, a difference, a sum of squares) is
    /// beyond the largest double, about 1.8e308: the values are too large to report.
    #[error("{what}: values too large (a result in the data's units exceeds the largest floating-point number, about 1.8e308); divide the column by a power of ten")]
    TooLarge { what: String },
}

/// Result type of every kernel.
pub type StatsResult<T> = Result<T, StatsError>;

/// Direction of the alternative hypothesis of a test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Alternative {
    /// H1: the parameter differs from its null value (the default).
    #[default]
    TwoSided,
    /// H1: the parameter is smaller than its null value.
    Less,
    /// H1: the parameter is greater than its null value.
    Greater,
}

/// Reads an optional number written by serde_json, where `None` and NaN
/// both are `null`, as `None` for `null` and NaN
/// (`#[serde(default, deserialize_with = "…::nan_as_none")]` on an
/// `Option<f64>` field of a result a record flattens: read back through a
/// buffer, its `null` arrives as NaN).
pub fn nan_as_none<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Option<f64>, D::Error> {
    let x: Option<f64> = serde::Deserialize::deserialize(deserializer)?;
    Ok(x.filter(|x| !x.is_nan()))
}

/// Checks that every value of `xs` is finite; `what` names the input in the error.
pub fn check_finite(xs: &[f64], what: &str) -> StatsResult<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(StatsError::NonFinite { what: what.to_string(), index }),
        None => Ok(()),
    }
}

/// Checks that `xs` holds at least `needed` values.
pub fn check_len(xs: &[f64], needed: usize, what: &str) -> StatsResult<()> {
    if xs.len() < needed {
        Err(StatsError::TooFewObservations { what: what.to_string(), needed, got: xs.len() })
    } else {
        Ok(())
    }
}

/// The power of two s = 2^−e that brings the largest |x| of `xs` to [0.5, 1)
/// (1 when every value is 0), for kernels that compute on `x · s` so that no sum of
/// squares or cross-product over- or underflows: multiplying by a power of two is
/// exact, so on data whose squares fit in a double the scaled computation gives
/// bit-identical scale-free results (t, F, p, r, ε, α), and on data × 1e±300 the
/// same results as on the unscaled data. `e` is clamped to ±1021 so that s and 1/s
/// are normal numbers: values beyond 2^1021 ≈ 2.2e307 scale to below 8, subnormal ones
/// to at least 2^-53.
/// The values must be finite.
pub fn unit_scale<'a>(xs: impl IntoIterator<Item = &'a f64>) -> f64 {
    let max = xs.into_iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if max == 0.0 || !max.is_finite() {
        return 1.0;
    }
    let e = (max.log2().floor() as i64 + 1).clamp(-1021, 1021);
    f64::from_bits(((1023 - e) as u64) << 52)
}

/// `xs` multiplied by `s` (a scale from [`unit_scale`]).
pub(crate) fn scaled(xs: &[f64], s: f64) -> Vec<f64> {
    xs.iter().map(|x| x * s).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_scale_is_a_power_of_two_that_brings_the_largest_value_below_one() {
        for xs in [vec![3.0, -7.5], vec![1e-300, 2e-301], vec![-1.7e308], vec![5e-324], vec![0.5]] {
            let s = unit_scale(&xs);
            assert_eq!(s.to_bits() & ((1u64 << 52) - 1), 0, "{s} is not a power of two");
            let top = xs.iter().fold(0.0_f64, |m, x| m.max((x * s).abs()));
            assert!(top < 8.0 && top >= 2f64.powi(-53), "{xs:?}: largest scaled value {top}");
            assert!((1.0 / s).is_normal());
        }
        assert_eq!(unit_scale(&[0.0, -0.0]), 1.0);
        assert_eq!(unit_scale(&[0.5]), 1.0);
        assert_eq!(unit_scale(&[1.0]), 0.5);
    }
}
