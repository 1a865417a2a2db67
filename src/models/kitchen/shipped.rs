//! The shipped kitchen study (`studies/kitchen.toml`), embedded in the
//! library so an installed binary runs it from any folder.

use crate::config::shipped::Shipped;

/// The model's shipped studies, found by name from any folder.
pub static SHIPPED: &[Shipped] = &[Shipped { name: super::NAME, text: include_str!("../../../studies/kitchen.toml") }];
