//! The cohort runner and the seeding of random streams.
//!
//! Determinism: every random draw of participant `p` in run `r` comes from one
//! ChaCha8 stream whose 256-bit key is derived from `(seed, p, r)` by
//! [`stream_seed`]; nothing is shared between participants, so the output is
//! byte-identical whatever the number of threads, and results are collected
//! in participant order. Memory grows with `n` only through what the
//! per-participant closure returns.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::SimError;
use crate::shared::pool::with_threads;

/// The stream id of a participant's traits (drawn once, before any run).
/// Runs use stream ids `0, 1, 2, …` in the order the participant does them.
pub const TRAITS_STREAM: u64 = u64::MAX;

/// The stream id of the allocation of a between-participants design: block
/// `b` of [`permuted_block`] is shuffled by stream `(seed, b, ALLOCATION_STREAM)`.
pub const ALLOCATION_STREAM: u64 = u64::MAX - 1;

const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function applied to `state + γ`, i.e. the first output
/// of a SplitMix64 generator seeded with `state` (Steele, Lea & Flood, "Fast
/// splittable pseudorandom number generators", OOPSLA 2014; the constants of
/// Vigna's `splitmix64.c`):
///
/// z = state + 0x9E3779B97F4A7C15;
/// z = (z ⊕ (z ≫ 30)) · 0xBF58476D1CE4E5B9;
/// z = (z ⊕ (z ≫ 27)) · 0x94D049BB133111EB;
/// return z ⊕ (z ≫ 31)   (arithmetic mod 2⁶⁴).
pub fn splitmix64(state: u64) -> u64 {
    let mut z = state.wrapping_add(GOLDEN_GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit key of stream `(seed, participant, stream)`:
/// `k = splitmix64(splitmix64(splitmix64(seed) ⊕ participant) ⊕ stream)`.
/// Each step is a bijection of its input, so distinct participants (or runs)
/// of one seed give distinct keys.
pub fn stream_key(seed: u64, participant: u64, stream: u64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ participant) ^ stream)
}

/// The 32-byte ChaCha8 seed of stream `(seed, participant, stream)`: the first
/// four outputs of a SplitMix64 generator started at [`stream_key`], each
/// written little-endian.
pub fn stream_seed(seed: u64, participant: u64, stream: u64) -> [u8; 32] {
    let mut state = stream_key(seed, participant, stream);
    let mut bytes = [0u8; 32];
    for chunk in bytes.chunks_exact_mut(8) {
        chunk.copy_from_slice(&splitmix64(state).to_le_bytes());
        state = state.wrapping_add(GOLDEN_GAMMA);
    }
    bytes
}

/// The random stream of `(seed, participant, stream)` (see [`stream_seed`]).
pub fn stream_rng(seed: u64, participant: u64, stream: u64) -> ChaCha8Rng {
    ChaCha8Rng::from_seed(stream_seed(seed, participant, stream))
}

/// Runs `per_participant(i)` for `i = 0..n` in parallel and returns the
/// results in participant order. With `threads = Some(k)` the work runs on a
/// local rayon pool of `k` threads (the global pool is left alone); with
/// `None` on the current pool. The first error (in participant order) is
/// returned.
pub fn run_cohort<T, F>(n: usize, threads: Option<usize>, per_participant: F) -> Result<Vec<T>, SimError>
where
    T: Send,
    F: Fn(usize) -> Result<T, SimError> + Sync + Send,
{
    let work = || (0..n).into_par_iter().map(&per_participant).collect::<Result<Vec<T>, SimError>>();
    with_threads(threads, work)?
}

/// The group (0-based, `< groups`) of participant `participant` under
/// permuted-block randomisation with blocks of `block_size` (Schulz & Grimes,
/// "Generation of allocation sequences in randomised trials", Lancet 359,
/// 2002): participants `b·k … b·k + k − 1` form block b, which holds every
/// group `k / groups` times in an order shuffled by a Fisher–Yates shuffle
/// (Knuth, *TAOCP* vol. 2, §3.4.2, algorithm P) of stream
/// `(seed, b, ALLOCATION_STREAM)`. A participant's group depends on the seed
/// and their index only, so a cohort of any size keeps the groups of a
/// smaller one, and every complete block is balanced. `None` when `groups`
/// is 0 or `block_size` is not a positive multiple of it.
pub fn permuted_block(seed: u64, participant: usize, groups: usize, block_size: usize) -> Option<usize> {
    if groups == 0 || block_size == 0 || !block_size.is_multiple_of(groups) {
        return None;
    }
    let block = participant / block_size;
    let mut order: Vec<usize> = (0..block_size).map(|i| i % groups).collect();
    let mut rng = stream_rng(seed, block as u64, ALLOCATION_STREAM);
    for i in (1..block_size).rev() {
        let j = rng.random_range(0..=i);
        order.swap(i, j);
    }
    Some(order[participant % block_size])
}

/// A study model the engine can run: one call per participant, each drawing
/// only from streams derived from `(seed, participant, ·)`.
pub trait CohortModel: Sync {
    /// Everything one participant produces (typically their output rows).
    type Participant: Send;

    /// Simulates participant `index` (0-based) of a cohort seeded with `seed`.
    fn simulate_participant(&self, seed: u64, index: usize) -> Result<Self::Participant, SimError>;
}

/// Runs `per_participant(i)` for the participants `range` of a cohort, in
/// parallel, returning the results in participant order ([`run_cohort`]
/// over a slice of the cohort: a shard of `study run --shard`).
pub fn run_cohort_range<T, F>(
    range: std::ops::Range<usize>,
    threads: Option<usize>,
    per_participant: F,
) -> Result<Vec<T>, SimError>
where
    T: Send,
    F: Fn(usize) -> Result<T, SimError> + Sync + Send,
{
    let work = || range.clone().into_par_iter().map(&per_participant).collect::<Result<Vec<T>, SimError>>();
    with_threads(threads, work)?
}

/// Simulates the participants `range` of `model`'s cohort seeded with
/// `seed` ([`run_cohort_range`]): exactly what those participants are in
/// a cohort of any size, as nothing is shared between participants.
pub fn simulate_cohort_range<M: CohortModel>(
    model: &M,
    seed: u64,
    range: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<Vec<M::Participant>, SimError> {
    run_cohort_range(range, threads, |i| model.simulate_participant(seed, i))
}

/// Simulates `n` participants of `model` (see [`run_cohort`]).
pub fn simulate_cohort<M: CohortModel>(
    model: &M,
    seed: u64,
    n: usize,
    threads: Option<usize>,
) -> Result<Vec<M::Participant>, SimError> {
    run_cohort(n, threads, |i| model.simulate_participant(seed, i))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // splitmix64.c seeded with 1234567: first outputs.
        let mut state: u64 = 1234567;
        let mut next = || {
            let out = splitmix64(state);
            state = state.wrapping_add(GOLDEN_GAMMA);
            out
        };
        assert_eq!(next(), 6457827717110365317);
        assert_eq!(next(), 3203168211198807973);
        assert_eq!(next(), 9817491932198370423);
    }

    #[test]
    fn streams_differ_and_repeat() {
        let a: u64 = stream_rng(1, 2, 3).next_u64();
        assert_eq!(a, stream_rng(1, 2, 3).next_u64());
        assert_ne!(a, stream_rng(1, 3, 2).next_u64());
        assert_ne!(a, stream_rng(2, 2, 3).next_u64());
    }

    #[test]
    fn order_does_not_depend_on_threads() {
        let f = |i: usize| Ok(stream_rng(9, i as u64, 0).next_u64());
        let one = run_cohort(100, Some(1), f).expect("runs");
        let two = run_cohort(100, Some(2), f).expect("runs");
        assert_eq!(one, two);
        assert!(run_cohort(3, Some(0), f).is_err());
    }

    #[test]
    fn permuted_blocks_are_balanced() {
        for seed in 0..20 {
            let groups: Vec<usize> = (0..28).map(|p| permuted_block(seed, p, 2, 4).expect("valid block")).collect();
            for block in groups.chunks(4) {
                assert_eq!(block.iter().filter(|&&g| g == 0).count(), 2);
            }
        }
        let a: Vec<_> = (0..40).map(|p| permuted_block(1, p, 2, 4)).collect();
        let b: Vec<_> = (0..40).map(|p| permuted_block(2, p, 2, 4)).collect();
        assert_ne!(a, b);
        assert_eq!(permuted_block(1, 0, 2, 3), None);
        assert_eq!(permuted_block(1, 0, 0, 4), None);
    }
}
