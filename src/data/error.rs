//! The data layer's error: a file that cannot be read or written, or a table
//! whose contents do not fit what is asked of it.

use std::path::PathBuf;

use super::input_file::InputError;

/// An error reading, checking or writing tidy data.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// An input file cannot be read: missing, not a regular file, too
    /// large, or not text.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A CSV file is malformed or its contents do not fit the analysis.
    #[error("{path}: {message}")]
    Data { path: PathBuf, message: String },
    /// The caller asks for something the data cannot give.
    #[error("{0}")]
    Invalid(String),
}

impl DataError {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        DataError::Io { path: path.into(), source }
    }

    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        DataError::Data { path: path.into(), message: message.into() }
    }
}

/// Result type of the data layer.
pub type DataResult<T> = Result<T, DataError>;
