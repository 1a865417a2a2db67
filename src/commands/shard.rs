//! `--shard I/N` or `--shard slurm`: which slice of a sweep this process
//! runs, given by hand or taken from a Slurm job array.
//!
//! `slurm` reads the array's environment (Slurm sets it in every task of
//! `sbatch --array`): the index is `SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN`
//! (the minimum counts as 0 when unset, so `--array=0-9` and `--array=1-10`
//! both give shards 0 … 9) and the number of shards is
//! `SLURM_ARRAY_TASK_COUNT`. An array with a step (`--array=0-9:2`) or a
//! limit that skips tasks does not number its shards 0 … N−1 and is refused.

use crate::error::{StudyError, StudyResult};
use crate::power::Shard;

/// The word that takes the shard from the Slurm job array.
pub const SLURM: &str = "slurm";

/// Parses `--shard`: `I/N` or [`SLURM`] (from the process environment).
pub fn parse_shard(text: &str) -> StudyResult<Shard> {
    parse_shard_with(text, &|name| std::env::var(name).ok())
}

/// [`parse_shard`] with the environment looked up by `env`.
pub fn parse_shard_with(text: &str, env: &dyn Fn(&str) -> Option<String>) -> StudyResult<Shard> {
    if !text.trim().eq_ignore_ascii_case(SLURM) {
        return Ok(Shard::parse(text)?);
    }
    let number = |name: &str, required: bool| -> StudyResult<Option<usize>> {
        match env(name) {
            None if required => Err(StudyError::Usage(format!(
                "--shard slurm: {name} is not set; run it as a task of a Slurm job array (sbatch --array=0-N), \
                 or give the shard as --shard I/N"
            ))),
            None => Ok(None),
            Some(value) => value.trim().parse::<usize>().map(Some).map_err(|_| {
                StudyError::Usage(format!("--shard slurm: {name} is \"{value}\", not a non-negative integer"))
            }),
        }
    };
    let id = number("SLURM_ARRAY_TASK_ID", true)?.unwrap_or(0);
    let count = number("SLURM_ARRAY_TASK_COUNT", true)?.unwrap_or(0);
    let min = number("SLURM_ARRAY_TASK_MIN", false)?.unwrap_or(0);
    let index = id.checked_sub(min).ok_or_else(|| {
        StudyError::Usage(format!("--shard slurm: SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}"))
    })?;
    let shard = Shard { index, count };
    shard.check().map_err(|_| {
        StudyError::Usage(format!(
            "--shard slurm: task {id} (from {min}) is shard {index} of {count}, which does not exist; \
             number the array's tasks without gaps (sbatch --array=0-{}), without a step",
            count.saturating_sub(1)
        ))
    })?;
    Ok(shard)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| vars.iter().find(|(k, _)| *k == name).map(|(_, v)| v.to_string())
    }

    #[test]
    fn slurm_arrays_number_shards_from_zero() {
        let s = parse_shard_with("slurm", &env(&[("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_COUNT", "3")]));
        assert_eq!(s.unwrap(), Shard { index: 2, count: 3 });
        let vars = [("SLURM_ARRAY_TASK_ID", "10"), ("SLURM_ARRAY_TASK_COUNT", "10"), ("SLURM_ARRAY_TASK_MIN", "1")];
        assert_eq!(parse_shard_with("SLURM", &env(&vars)).unwrap(), Shard { index: 9, count: 10 });
        assert_eq!(parse_shard_with("1/4", &env(&[])).unwrap(), Shard { index: 1, count: 4 });
    }

    #[test]
    fn slurm_without_an_array_or_with_gaps_is_refused() {
        let e = parse_shard_with("slurm", &env(&[])).unwrap_err().to_string();
        assert!(e.contains("SLURM_ARRAY_TASK_ID is not set"), "{e}");
        let gaps = [("SLURM_ARRAY_TASK_ID", "8"), ("SLURM_ARRAY_TASK_COUNT", "5")];
        let e = parse_shard_with("slurm", &env(&gaps)).unwrap_err().to_string();
        assert!(e.contains("does not exist") && e.contains("--array=0-4"), "{e}");
        let bad = [("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_COUNT", "5")];
        assert!(parse_shard_with("slurm", &env(&bad)).unwrap_err().to_string().contains("\"x\""));
        assert!(parse_shard_with("3/3", &env(&[])).is_err());
    }
}
