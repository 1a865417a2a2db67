//! The crate's top-level error: everything a command can fail with. Each
//! layer below has its own error type ([`DataError`], [`AnalysisError`],
//! [`crate::config::ConfigError`], [`crate::sim::SimError`], [`ReportError`],
//! [`PowerError`]); this one wraps them, so a command's error keeps the
//! message its layer wrote, and the binary maps it to an exit code.

use std::path::PathBuf;

use crate::analysis::error::AnalysisError;
use crate::data::error::DataError;
use crate::data::input_file::InputError;
use crate::power::error::PowerError;
use crate::report::error::ReportError;
use crate::report::output_dir::{Relocate, StagedDir};
use crate::stats::StatsError;

/// An error of a `study` command. The binary prints it and exits with
/// [`StudyError::exit_code`].
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A file could not be read or written, or a table does not fit.
    #[error(transparent)]
    Data(#[from] DataError),
    /// The analysis plan could not run on the data.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// The command line asks for something inconsistent.
    #[error("{0}")]
    Usage(String),
    /// The study file is invalid.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// The simulation could not run.
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    /// A report could not be written or re-rendered.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A power sweep could not run or merge.
    #[error(transparent)]
    Power(#[from] PowerError),
    /// A thread count that cannot be used, or a pool that could not be built.
    #[error(transparent)]
    Pool(#[from] crate::shared::pool::PoolError),
    /// An invariant of the program does not hold: a bug, not bad input.
    #[error("internal error (a bug in study): {0}")]
    Internal(String),
    /// Any other failure while producing outputs.
    #[error("{0}")]
    Output(String),
}

impl StudyError {
    /// The process exit code for this error: 3 for an internal error (an
    /// invariant of the program that does not hold, whichever layer found
    /// it), 2 for bad input or usage, which is every error a user can cause
    /// (exit code 1 is reserved for checks that found a difference).
    pub fn exit_code(&self) -> i32 {
        if self.is_internal() {
            3
        } else {
            2
        }
    }

    /// Whether this is an internal error rather than one the input caused.
    pub fn is_internal(&self) -> bool {
        matches!(
            self,
            StudyError::Internal(_)
                | StudyError::Report(ReportError::Internal(_))
                | StudyError::Power(PowerError::Internal(_))
        )
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        StudyError::Data(DataError::io(path, source))
    }

    /// A data error about the file at `path`.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        StudyError::Data(DataError::data(path, message))
    }

    /// Wraps a statistics error with the analysis it happened in.
    pub fn stats(context: impl Into<String>, source: StatsError) -> Self {
        StudyError::Analysis(AnalysisError::stats(context, source))
    }
}

impl From<InputError> for StudyError {
    fn from(e: InputError) -> Self {
        StudyError::Data(DataError::Input(e))
    }
}

impl From<crate::report::plots::PlotError> for StudyError {
    fn from(e: crate::report::plots::PlotError) -> Self {
        StudyError::Report(ReportError::Plot(e))
    }
}

impl Relocate for StudyError {
    fn relocate(self, staged: &StagedDir) -> Self {
        match self {
            StudyError::Data(e) => StudyError::Data(e.relocate(staged)),
            StudyError::Analysis(AnalysisError::Data(e)) => {
                StudyError::Analysis(AnalysisError::Data(e.relocate(staged)))
            }
            StudyError::Report(e) => StudyError::Report(e.relocate(staged)),
            StudyError::Power(PowerError::Data(e)) => StudyError::Power(PowerError::Data(e.relocate(staged))),
            StudyError::Power(PowerError::Output(m)) => StudyError::Power(PowerError::Output(staged.moved_text(m))),
            StudyError::Power(PowerError::Invalid(m)) => StudyError::Power(PowerError::Invalid(staged.moved_text(m))),
            StudyError::Output(message) => StudyError::Output(staged.moved_text(message)),
            StudyError::Usage(message) => StudyError::Usage(staged.moved_text(message)),
            other => other,
        }
    }
}

/// Result type of the crate's commands.
pub type StudyResult<T> = Result<T, StudyError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_errors_are_not_bad_input() {
        for e in [
            StudyError::Internal("x".into()),
            StudyError::Report(ReportError::Internal("building a table: x".into())),
            StudyError::Power(PowerError::Internal("x".into())),
        ] {
            assert_eq!(e.exit_code(), 3, "{e}");
            assert!(e.to_string().starts_with("internal error (a bug in study): "), "{e}");
        }
        for e in [
            StudyError::Usage("x".into()),
            StudyError::data("a.csv", "x"),
            StudyError::Report(ReportError::Invalid("x".into())),
            StudyError::Power(PowerError::Output("x".into())),
        ] {
            assert_eq!(e.exit_code(), 2, "{e}");
        }
        // a lower layer's message reaches the user unchanged
        assert_eq!(StudyError::from(DataError::data("a.csv", "no rows")).to_string(), "a.csv: no rows");
    }
}
