//! The shipped handover study (`studies/handover.toml`), embedded in the
//! library so the defaults live in exactly one place: the TOML file itself.

use crate::config::shipped::Shipped;
use crate::config::{ConfigError, StudyFile};
use crate::models::registry::CATALOG;

/// Text of `studies/handover.toml` (study 1).
pub const HANDOVER_TOML: &str = include_str!("../../../studies/handover.toml");

/// The model's shipped studies, found by name from any folder.
pub static SHIPPED: &[Shipped] = &[Shipped { name: super::NAME, text: HANDOVER_TOML }];

/// The shipped handover study, parsed and validated (messages name
/// `studies/handover.toml`).
pub fn handover() -> Result<StudyFile, ConfigError> {
    SHIPPED[0].parse(&CATALOG)
}
