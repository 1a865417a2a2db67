//! The error type shared by all figure functions.

use plotters::backend::{BitMapBackend, DrawingBackend};
use plotters::drawing::DrawingAreaErrorKind;
use plotters_backend::DrawingErrorKind;

/// The PNG backend's error type (not exported by name).
type BitMapError = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// An input that must hold at least one element was empty.
    #[error("{what} is empty")]
    Empty {
        /// Which input (e.g. `"series"`, `"values of condition patient"`).
        what: String,
    },
    /// An input value was NaN or infinite.
    #[error("{what} holds a non-finite value at index {index}")]
    NonFinite {
        /// Which input.
        what: String,
        /// Position of the first offending value.
        index: usize,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what}: expected length {expected}, found {found}")]
    LengthMismatch {
        /// Which input.
        what: String,
        /// The length required.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A condition is not in the style's ordered list of conditions, so it has
    /// no colour.
    #[error("condition {0:?} is not in the figure style's list of conditions")]
    UnknownCondition(String),
    /// An argument is out of its domain (e.g. a share above 100 %, a CI whose
    /// lower bound exceeds its upper bound, a figure smaller than the minimum).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// Writing the file failed.
    #[error("cannot write the figure: {0}")]
    Io(#[from] std::io::Error),
    /// The embedded font could not be registered.
    #[error("font error: {0}")]
    Font(String),
    /// The drawing backend reported an error (including PNG encoding).
    #[error("drawing error: {0}")]
    Drawing(String),
}

impl<E: std::error::Error + Send + Sync + 'static> From<DrawingAreaErrorKind<E>> for PlotError {
    /// A failure to write the PNG becomes [`PlotError::Io`] with the operating system's
    /// reason (the backend's own message is a nested debug dump of its error types).
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        if let DrawingAreaErrorKind::BackendError(DrawingErrorKind::DrawingError(inner)) = &e {
            if let Some(bitmap) = (inner as &dyn std::any::Any).downcast_ref::<BitMapError>() {
                return match bitmap {
                    BitMapError::IOError(io) => PlotError::Io(std::io::Error::new(io.kind(), io.to_string())),
                    BitMapError::ImageError(image) => {
                        match std::error::Error::source(image).and_then(|s| s.downcast_ref::<std::io::Error>()) {
                            Some(io) => PlotError::Io(std::io::Error::new(io.kind(), io.to_string())),
                            None => PlotError::Drawing(image.to_string()),
                        }
                    }
                    BitMapError::InvalidBuffer => PlotError::Drawing("invalid pixel buffer".into()),
                };
            }
        }
        PlotError::Drawing(e.to_string())
    }
}

/// Fails with [`PlotError::Empty`] when `len == 0`.
pub(crate) fn check_non_empty(len: usize, what: impl FnOnce() -> String) -> Result<(), PlotError> {
    if len == 0 {
        Err(PlotError::Empty { what: what() })
    } else {
        Ok(())
    }
}

/// Fails with [`PlotError::NonFinite`] at the first NaN or infinity.
pub(crate) fn check_finite(values: &[f64], what: impl FnOnce() -> String) -> Result<(), PlotError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite { what: what(), index }),
        None => Ok(()),
    }
}

/// Fails with [`PlotError::LengthMismatch`] when `found != expected`.
pub(crate) fn check_len(expected: usize, found: usize, what: impl FnOnce() -> String) -> Result<(), PlotError> {
    if expected != found {
        Err(PlotError::LengthMismatch { what: what(), expected, found })
    } else {
        Ok(())
    }
}
