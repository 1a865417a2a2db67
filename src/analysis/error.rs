//! The analysis layer's error: the data do not fit the plan, or a statistic
//! cannot be computed.

use std::path::PathBuf;

use crate::data::error::DataError;
use crate::stats::StatsError;

/// An error of an analysis plan run over a table.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The table cannot be read or does not fit the plan.
    #[error(transparent)]
    Data(#[from] DataError),
    /// A statistic could not be computed for the named analysis.
    #[error("{context}: {source}")]
    Stats { context: String, source: StatsError },
    /// The plan asks for something inconsistent.
    #[error("{0}")]
    Invalid(String),
}

impl AnalysisError {
    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        AnalysisError::Data(DataError::data(path, message))
    }

    /// Wraps a statistics error with the analysis it happened in.
    pub fn stats(context: impl Into<String>, source: StatsError) -> Self {
        AnalysisError::Stats { context: context.into(), source }
    }
}

/// Result type of the analysis layer.
pub type AnalysisResult<T> = Result<T, AnalysisError>;
