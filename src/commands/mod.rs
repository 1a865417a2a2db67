//! The subcommands, as library functions the binary calls. Each takes plain
//! options (no clap types) and returns what the binary prints.

pub mod analyze;
pub mod check;
pub mod init;
pub mod list;
pub mod merge;
pub mod power;
pub(crate) mod power_outcomes;
pub(crate) mod power_ranks;
pub mod report;
pub mod run;
pub(crate) mod run_shard;
pub(crate) mod seeds_shard;
pub mod shard;
pub mod validate;
