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
