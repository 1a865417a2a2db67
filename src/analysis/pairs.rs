//! The `correlate` list of an analysis plan read from a study file: each entry must
//! be exactly two columns, `[X, Y]` (serde reads a longer array into a pair by
//! dropping the rest, which would silently skip a correlation).

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;

/// One `[X, Y]` entry; any other length is an error at the entry.
struct Pair(String, String);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Pair, D::Error> {
        struct PairVisitor;
        impl<'de> Visitor<'de> for PairVisitor {
            type Value = Pair;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("two columns, [X, Y]")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Pair, A::Error> {
                let x: String = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let y: String = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(1, &self))?;
                let mut len = 2;
                while seq.next_element::<de::IgnoredAny>()?.is_some() {
                    len += 1;
                }
                if len > 2 {
                    return Err(de::Error::invalid_length(len, &self));
                }
                Ok(Pair(x, y))
            }
        }
        deserializer.deserialize_seq(PairVisitor)
    }
}

/// Reads `[[X, Y], …]`, rejecting an entry that is not two columns.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<(String, String)>, D::Error> {
    let pairs = Vec::<Pair>::deserialize(deserializer)?;
    Ok(pairs.into_iter().map(|Pair(x, y)| (x, y)).collect())
}
