//! The power layer's error: a sweep that cannot run as asked, or a lower
//! layer's error on the way.

use std::path::PathBuf;

use crate::analysis::error::AnalysisError;
use crate::config::ConfigError;
use crate::data::error::DataError;
use crate::sim::SimError;
use crate::stats::StatsError;

/// An error of a power sweep, its shards or their merge.
#[derive(Debug, thiserror::Error)]
pub enum PowerError {
    /// A file could not be read or written, or its contents do not fit.
    #[error(transparent)]
    Data(#[from] DataError),
    /// The analysis of a cohort failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// The study file is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The simulation could not run.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A thread count that cannot be used, or a pool that could not be built.
    #[error(transparent)]
    Pool(#[from] crate::shared::pool::PoolError),
    /// The sweep asks for something inconsistent.
    #[error("{0}")]
    Invalid(String),
    /// An invariant of the program does not hold: a bug, not bad input.
    #[error("internal error (a bug in study): {0}")]
    Internal(String),
    /// Any other failure while producing outputs.
    #[error("{0}")]
    Output(String),
}

impl PowerError {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        PowerError::Data(DataError::io(path, source))
    }

    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        PowerError::Data(DataError::data(path, message))
    }

    /// Wraps a statistics error with the analysis it happened in.
    pub fn stats(context: impl Into<String>, source: StatsError) -> Self {
        PowerError::Analysis(AnalysisError::stats(context, source))
    }
}

impl From<crate::data::input_file::InputError> for PowerError {
    fn from(e: crate::data::input_file::InputError) -> Self {
        PowerError::Data(DataError::Input(e))
    }
}

/// Result type of the power layer.
pub type PowerResult<T> = Result<T, PowerError>;
