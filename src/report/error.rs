//! The report layer's error: an output folder or file that cannot be
//! written or replaced, a figure that cannot be drawn, or a lower layer's
//! error on the way.

use std::path::PathBuf;

use crate::analysis::error::AnalysisError;
use crate::data::error::DataError;
use crate::data::input_file::InputError;

/// An error writing or re-rendering a report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read or written, or its contents do not fit.
    #[error(transparent)]
    Data(#[from] DataError),
    /// The analysis of a table failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// A figure could not be drawn.
    #[error("figure: {0}")]
    Plot(#[from] super::plots::PlotError),
    /// The caller asks for something the report folder does not allow.
    #[error("{0}")]
    Invalid(String),
    /// An invariant of the program does not hold: a bug, not bad input.
    #[error("internal error (a bug in study): {0}")]
    Internal(String),
    /// Any other failure while producing outputs.
    #[error("{0}")]
    Output(String),
}

impl ReportError {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        ReportError::Data(DataError::io(path, source))
    }

    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        ReportError::Data(DataError::data(path, message))
    }
}

impl From<InputError> for ReportError {
    fn from(e: InputError) -> Self {
        ReportError::Data(DataError::Input(e))
    }
}

/// Result type of the report layer.
pub type ReportResult<T> = Result<T, ReportError>;
