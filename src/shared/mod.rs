//! Primitives that every layer may use and that belong to none of them: the
//! pool of worker threads ([`pool`]) and files written whole or not at all
//! ([`atomic_file`]), Base64 text ([`base64`]). The lowest layer: it imports nothing from the crate.

pub(crate) mod atomic_file;
pub mod base64;
pub mod pool;
