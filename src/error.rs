//! The crate's top-level error: everything a command can fail with, each
//! variant carrying what a user needs to fix the input.

use std::path::PathBuf;

use crate::stats::StatsError;

/// An error of a `study` command. The binary prints it and exits with
/// [`StudyError::exit_code`].
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// An input file cannot be read: missing, not a regular file, too
    /// large, or not text.
    #[error(transparent)]
    Input(#[from] crate::data::input_file::InputError),
    /// A CSV file is malformed or its contents do not fit the analysis.
    #[error("{path}: {message}")]
    Data { path: PathBuf, message: String },
    /// The command line asks for something inconsistent.
    #[error("{0}")]
    Usage(String),
    /// A statistic could not be computed for the named analysis.
    #[error("{context}: {source}")]
    Stats { context: String, source: StatsError },
    /// The study file is invalid.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// The simulation could not run.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// A thread count that cannot be used, or a pool that could not be built.
    #[error(transparent)]
    Pool(#[from] crate::shared::pool::PoolError),
    /// A figure could not be drawn.
    #[error("figure: {0}")]
    Plot(#[from] crate::report::plots::PlotError),
    /// Any other failure while producing outputs.
    #[error("{0}")]
    Output(String),
}

impl StudyError {
    /// The process exit code for this error: 2 for bad input or usage, which is
    /// every error a user can cause (exit code 1 is reserved for checks that
    /// found a difference).
    pub fn exit_code(&self) -> i32 {
        2
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Io { path: path.into(), source }
    }

    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        StudyError::Data { path: path.into(), message: message.into() }
    }

    /// Wraps a statistics error with the analysis it happened in.
    pub fn stats(context: impl Into<String>, source: StatsError) -> Self {
        StudyError::Stats { context: context.into(), source }
    }
}

/// Result type of the crate's commands.
pub type StudyResult<T> = Result<T, StudyError>;
