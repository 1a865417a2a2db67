//! The study files shipped in `studies/`, embedded in the library so the
//! defaults live in exactly one place: the TOML files themselves.

use std::path::Path;

use super::{parse_study, ConfigError, StudyFile};

/// Text of `studies/handover.toml` (study 1).
pub const HANDOVER_TOML: &str = include_str!("../../studies/handover.toml");

/// The shipped handover study, parsed and validated.
pub fn handover() -> Result<StudyFile, ConfigError> {
    parse_study(HANDOVER_TOML, Path::new("studies/handover.toml"))
}
