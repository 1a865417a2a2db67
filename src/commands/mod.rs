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

/// Refuses a `--n` below [`crate::config::StudySection::min_participants`]
/// of `file` (two in every between group, two for a within design): no
/// comparison is defined then, and the run would fail only after simulating.
pub(crate) fn too_few_for_groups(file: &crate::config::StudyFile, ns: &[usize]) -> crate::error::StudyResult<()> {
    let least = file.study.min_participants();
    match ns.iter().copied().filter(|&n| n < least).min() {
        None => Ok(()),
        Some(n) => Err(crate::error::StudyError::Usage(format!(
            "--n {n}: {}: give --n {least} or more",
            file.study.min_participants_reason()
        ))),
    }
}
