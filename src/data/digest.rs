//! SHA-256 digests as lowercase hex: what names a study file in results,
//! baselines and power shards, and what keeps long figure names unique.

use sha2::{Digest, Sha256};

/// SHA-256 of `bytes` as lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
