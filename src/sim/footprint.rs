//! How much memory a simulation will hold, estimated before it runs, so
//! that a cohort too large for the machine is refused with what would fit
//! instead of aborting part-way.
//!
//! A simulation keeps every row of every table it writes until the report
//! is written (as row structs, then as a table, then as CSV text), so its
//! memory is about [`BYTES_PER_CELL`] per cell (row × column) of its
//! output plus [`BASE_BYTES`]; measured at 38–56 bytes per cell for the
//! shipped models, every-episode Q-tables included. A model says how many
//! cells one participant writes: a fixed part and a part per episode
//! ([`Footprint`]). The budget is three quarters of the machine's memory
//! (`MemTotal` of `/proc/meminfo`; a fixed share, so that the same study
//! file is accepted or refused alike by `study validate` and `study run`
//! whatever else is running), or three quarters of the process's
//! address-space limit if that is lower. On a 24 GB machine that is 18 GB:
//! about 100 000 participants of the shipped handover study.

use super::SimError;

/// Bytes a simulation holds per cell of its output tables (an upper end of
/// what was measured).
pub const BYTES_PER_CELL: u64 = 48;
/// Bytes a run holds whatever its size (the program, the analysis, the
/// figures).
pub const BASE_BYTES: u64 = 64 << 20;
/// The budget where the system does not say how much memory it has.
pub const DEFAULT_BUDGET: u64 = 4 << 30;
/// The share of the machine's memory (or of an address-space limit) a
/// simulation may take, as a fraction `BUDGET_SHARE.0 / BUDGET_SHARE.1`.
pub const BUDGET_SHARE: (u64, u64) = (3, 4);

/// The cells (row × column) of output one participant produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Footprint {
    /// Cells that do not depend on the number of episodes.
    pub fixed_cells: u64,
    /// Cells per episode of a run, over all the participant's runs.
    pub cells_per_episode: u64,
    /// Episodes per run.
    pub episodes: u64,
    /// What makes the per-episode part large, for the message, which then
    /// also says how many episodes would fit; empty when nothing is.
    pub per_episode_note: &'static str,
}

impl Footprint {
    /// Bytes one participant's rows take.
    pub fn bytes_per_participant(&self) -> u64 {
        self.fixed_cells
            .saturating_add(self.cells_per_episode.saturating_mul(self.episodes))
            .saturating_mul(BYTES_PER_CELL)
    }

    /// Bytes `n` participants (simulated `concurrent` cohorts at a time) take.
    pub fn bytes(&self, n: usize, concurrent: usize) -> u64 {
        self.bytes_per_participant()
            .saturating_mul(n as u64)
            .saturating_mul(concurrent.max(1) as u64)
            .saturating_add(BASE_BYTES)
    }
}

/// The memory a simulation may use: [`BUDGET_SHARE`] of `MemTotal` (or
/// [`DEFAULT_BUDGET`] where it cannot be read), and at most that share of
/// the process's address-space limit if it has one.
pub fn memory_budget() -> u64 {
    let share = |bytes: u64| bytes / BUDGET_SHARE.1 * BUDGET_SHARE.0;
    let total = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
            let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(share(kib.saturating_mul(1024)))
        })
        .unwrap_or(DEFAULT_BUDGET);
    match address_space_limit() {
        Some(limit) => total.min(share(limit)),
        None => total,
    }
}

/// The soft `RLIMIT_AS` of the process, if any.
fn address_space_limit() -> Option<u64> {
    #[cfg(unix)]
    {
        let mut limit = libc::rlimit { rlim_cur: 0, rlim_max: 0 };
        // SAFETY: getrlimit writes the struct it is given and nothing else.
        let ok = unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut limit) } == 0;
        // rlim_t is u64 on Linux, not on every Unix
        #[allow(clippy::unnecessary_cast)]
        (ok && limit.rlim_cur != libc::RLIM_INFINITY).then_some(limit.rlim_cur as u64)
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// `bytes` for a message: `1.6 GB`, `350 MB`, `12 KB`.
pub fn human_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} KB", (b / 1e3).max(1.0))
    }
}

/// Checks that `n` participants of `footprint` (`concurrent` cohorts at a
/// time) fit in `budget` bytes; the error gives the estimate and the
/// largest n, and the most episodes, that fit.
pub fn check_memory(footprint: &Footprint, n: usize, concurrent: usize, budget: u64) -> Result<(), SimError> {
    let need = footprint.bytes(n, concurrent);
    if need <= budget {
        return Ok(());
    }
    let concurrent = concurrent.max(1) as u64;
    let per = footprint.bytes_per_participant().max(1);
    let room = budget.saturating_sub(BASE_BYTES) / concurrent;
    let max_n = room / per;
    let cohorts = if concurrent > 1 { format!(", {concurrent} cohorts at a time") } else { String::new() };
    let mut message = format!(
        "the simulation would hold about {} in memory ({n} participants × {} of output tables{cohorts}), more than the {} a run may use (3/4 of the memory)",
        human_bytes(need),
        human_bytes(per),
        human_bytes(budget)
    );
    if max_n >= 1 {
        message.push_str(&format!("; at most {max_n} participants fit"));
    }
    // fewer episodes are suggested where the output per episode is what is large
    if !footprint.per_episode_note.is_empty() && footprint.cells_per_episode > 0 {
        let per_n = room / n.max(1) as u64 / BYTES_PER_CELL;
        let max_episodes = per_n.saturating_sub(footprint.fixed_cells) / footprint.cells_per_episode;
        let or = if max_n >= 1 { ", or" } else { ";" };
        if max_episodes >= 1 {
            message.push_str(&format!("{or} at most {max_episodes} episodes per run with {n} participants"));
        }
        message.push_str(&format!(" ({})", footprint.per_episode_note));
    } else if max_n == 0 {
        message.push_str("; even one participant does not fit");
    }
    Err(SimError::Memory(message))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn handover_like(episodes: u64) -> Footprint {
        Footprint { fixed_cells: 1000, cells_per_episode: 5 * 29, episodes, per_episode_note: "" }
    }

    #[test]
    fn a_cohort_that_fits_passes_and_one_that_does_not_says_what_fits() {
        let f = handover_like(11);
        assert!(check_memory(&f, 15, 1, 1 << 30).is_ok());
        let e = check_memory(&f, 1_000_000, 1, 1 << 30).unwrap_err().to_string();
        let per = f.bytes_per_participant();
        let max_n = ((1u64 << 30) - BASE_BYTES) / per;
        assert!(e.contains(&format!("at most {max_n} participants fit")), "{e}");
        assert!(f.bytes(max_n as usize, 1) <= 1 << 30 && f.bytes(max_n as usize + 1, 1) > 1 << 30);
        assert!(!e.contains("episodes per run"), "{e}");
        let every = Footprint { per_episode_note: "a snapshot per episode", ..f };
        let e = check_memory(&every, 10_000, 1, 1 << 30).unwrap_err().to_string();
        assert!(e.contains("or at most 7 episodes per run with 10000 participants (a snapshot per episode)"), "{e}");
    }

    #[test]
    fn concurrent_cohorts_count_each() {
        let f = handover_like(11);
        assert_eq!(f.bytes(10, 4) - BASE_BYTES, 4 * (f.bytes(10, 1) - BASE_BYTES));
        assert!(check_memory(&f, 1_000_000, 1, u64::MAX).is_ok());
        assert!(check_memory(&Footprint { episodes: u64::MAX, ..f }, usize::MAX, usize::MAX, u64::MAX - 1).is_err());
    }

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(human_bytes(175_000_000_000), "175.0 GB");
        assert_eq!(human_bytes(350_000_000), "350 MB");
        assert_eq!(human_bytes(12_000), "12 KB");
    }
}
