//! The pool of worker threads: the one check of a requested thread count and
//! the one place a rayon pool is built, for the cohort runner, the power
//! sweep and `check --seeds`.

/// Worker threads per core that may be asked for: more threads than cores
/// only add switching (the work is CPU-bound), and thousands of them
/// overload the machine.
pub const THREADS_PER_CORE: usize = 4;

/// What is wrong with zero threads.
pub const ZERO_THREADS: &str = "--threads must be at least 1";

/// A requested thread count that cannot be used, or a pool that could not
/// be built.
#[derive(Debug, thiserror::Error)]
pub enum PoolError {
    /// Zero threads.
    #[error("invalid argument: {}", ZERO_THREADS)]
    Zero,
    /// More than [`max_threads`].
    #[error(
        "--threads {requested} is more than this machine can use: at most {max} ({THREADS_PER_CORE} × its {cores} cores)"
    )]
    TooMany {
        /// The threads asked for.
        requested: usize,
        /// [`max_threads`].
        max: usize,
        /// [`available_cores`].
        cores: usize,
    },
    /// The local thread pool could not be built.
    #[error("cannot build a thread pool: {0}")]
    Build(String),
}

/// The cores this process may use (`std::thread::available_parallelism`,
/// 1 when unknown).
pub fn available_cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// The most worker threads a command accepts:
/// [`THREADS_PER_CORE`] × [`available_cores`].
pub fn max_threads() -> usize {
    THREADS_PER_CORE.saturating_mul(available_cores())
}

/// Checks a requested number of worker threads: `None` (the current pool)
/// or 1 ..= [`max_threads`]. The one check every command that takes a
/// thread count makes.
pub fn check_threads(threads: Option<usize>) -> Result<(), PoolError> {
    match threads {
        None => Ok(()),
        Some(0) => Err(PoolError::Zero),
        Some(k) if k > max_threads() => {
            Err(PoolError::TooMany { requested: k, max: max_threads(), cores: available_cores() })
        }
        Some(_) => Ok(()),
    }
}

/// Runs `work` on a local rayon pool of `threads` threads (checked by
/// [`check_threads`]; the global pool is left alone), or on the current pool
/// for `None`.
pub fn with_threads<R, W>(threads: Option<usize>, work: W) -> Result<R, PoolError>
where
    R: Send,
    W: FnOnce() -> R + Send,
{
    check_threads(threads)?;
    match threads {
        None => Ok(work()),
        Some(k) => {
            let pool =
                rayon::ThreadPoolBuilder::new().num_threads(k).build().map_err(|e| PoolError::Build(e.to_string()))?;
            Ok(pool.install(work))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_counts_are_checked() {
        assert!(check_threads(None).is_ok());
        assert!(check_threads(Some(1)).is_ok());
        assert!(matches!(check_threads(Some(0)), Err(PoolError::Zero)));
        assert!(matches!(check_threads(Some(max_threads() + 1)), Err(PoolError::TooMany { .. })));
        assert_eq!(with_threads(Some(2), rayon::current_num_threads).ok(), Some(2));
    }
}
