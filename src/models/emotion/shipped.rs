//! The shipped emotion studies (`studies/emotion*.toml`), embedded in the
//! library so an installed binary runs them from any folder.

use crate::config::shipped::Shipped;

/// The model's shipped studies, found by name from any folder.
pub static SHIPPED: &[Shipped] = &[
    Shipped { name: super::NAME, text: include_str!("../../../studies/emotion.toml") },
    Shipped { name: "emotion_events", text: include_str!("../../../studies/emotion/emotion_events.toml") },
    Shipped { name: "emotion_demanding", text: include_str!("../../../studies/emotion/emotion_demanding.toml") },
    Shipped { name: "emotion_ablations", text: include_str!("../../../studies/emotion/emotion_ablations.toml") },
];
