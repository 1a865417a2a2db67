//! The power sweep: for every cohort size n, `reps` independent simulated
//! cohorts, each analysed with the fast path ([`super::fast`]), kept as a
//! few numbers per test and replication.
//!
//! Seeding: replication r (0-based) of size n is the cohort simulated with
//! seed [`replication_seed`]`(S, n, r)` = `splitmix64(splitmix64(splitmix64(S)
//! ⊕ n) ⊕ r)` ([`crate::sim::engine::stream_key`]), S the study seed or
//! `--seed`. Each replication depends on (S, n, r) only, and results are
//! stored by r, so the output is the same for any number of threads and any
//! split into shards.
//!
//! Memory: per cohort size and test, 8 bytes per replication (effect size
//! and statistic in single precision) plus the counts; the outcomes of at
//! most one block of 1024 replications wait to be tallied; no table of a
//! cohort outlives its replication.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::cohort::PowerCohort;
use super::fast::{evaluate_decisions, tests, Outcome, PowerTest};
use super::outcomes::OutcomeTests;
use crate::analysis::{AnalysisPlan, FactorialPlan};
use crate::data::LongData;
use crate::power::error::{PowerError, PowerResult};
use crate::shared::pool::{check_threads, with_threads};
use crate::sim::engine::stream_key;

/// The seed of replication `r` of cohort size `n` in a sweep seeded with
/// `seed` (see the module docs).
pub fn replication_seed(seed: u64, n: usize, r: usize) -> u64 {
    stream_key(seed, n as u64, r as u64)
}

/// The levels a sweep's cohorts are read at: the plan's `levels`, else the
/// study's conditions.
pub fn sweep_levels(file: &crate::config::StudyFile) -> Vec<String> {
    file.analysis.levels.clone().unwrap_or_else(|| file.study.conditions.levels.clone())
}

/// A slice of the replications: replication r belongs to shard `index` of
/// `count` when r ≡ index (mod count). `Shard { index: 0, count: 1 }` is the
/// whole sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based shard number, `< count`.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (0 ≤ I < N).
    pub fn parse(text: &str) -> PowerResult<Shard> {
        let bad = || {
            PowerError::Invalid(format!(
                "--shard takes I/N with 0 ≤ I < N (shard I of N, numbered from 0), got '{text}'"
            ))
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        let shard = Shard { index, count };
        shard.check().map_err(|_| bad())?;
        Ok(shard)
    }

    /// Checks 0 ≤ index < count.
    pub fn check(&self) -> PowerResult<()> {
        if self.count == 0 || self.index >= self.count {
            return Err(PowerError::Invalid(format!(
                "shard {}/{} does not exist: the index must be below the number of shards",
                self.index, self.count
            )));
        }
        Ok(())
    }

    /// Checks that every shard of the split has a replication of `reps`
    /// (count ≤ reps), before anything is allocated per shard.
    pub fn check_reps(&self, reps: usize) -> PowerResult<()> {
        if self.count > reps {
            return Err(PowerError::Invalid(format!(
                "--shard {}/{}: {} shards for {reps} replications; at most one shard per replication (N ≤ --reps)",
                self.index, self.count, self.count
            )));
        }
        Ok(())
    }

    /// The replications of this shard among `reps`, ascending.
    pub fn replications(&self, reps: usize) -> impl Iterator<Item = usize> {
        (self.index..reps).step_by(self.count.max(1))
    }

    /// How many replications of `reps` this shard runs.
    pub fn len(&self, reps: usize) -> usize {
        if self.index >= reps {
            0
        } else {
            (reps - self.index).div_ceil(self.count.max(1))
        }
    }

    /// Whether this shard runs no replication of `reps`.
    pub fn is_empty(&self, reps: usize) -> bool {
        self.len(reps) == 0
    }
}

/// Replications simulated between two tallying steps.
const BLOCK: usize = 1024;

/// The largest cohort size a sweep accepts.
pub const MAX_N: usize = 1_000_000;
/// The most replications per cohort size a sweep accepts (the tallies keep
/// 8 bytes per replication and test).
pub const MAX_REPS: usize = 1_000_000;

/// What a sweep is asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepConfig {
    /// Cohort sizes, in output order (distinct, each ≥ 2).
    pub ns: Vec<usize>,
    /// Replications per cohort size (≥ 1).
    pub reps: usize,
    /// Significance level: a replication is significant when p < alpha.
    pub alpha: f64,
    /// The sweep's seed S.
    pub seed: u64,
    /// Which replications to run.
    pub shard: Shard,
    /// Worker threads (a local pool); `None`: the current pool.
    pub threads: Option<usize>,
}

impl SweepConfig {
    /// Checks every field; errors name the command-line option.
    pub fn check(&self) -> PowerResult<()> {
        if self.ns.is_empty() {
            return Err(PowerError::Invalid("--n needs at least one cohort size".into()));
        }
        if let Some(&n) = self.ns.iter().find(|&&n| n < 2) {
            return Err(PowerError::Invalid(format!("--n: every cohort size must be at least 2, got {n}")));
        }
        for (i, n) in self.ns.iter().enumerate() {
            if self.ns[..i].contains(n) {
                return Err(PowerError::Invalid(format!("--n lists {n} twice")));
            }
        }
        if let Some(&n) = self.ns.iter().find(|&&n| n > MAX_N) {
            return Err(PowerError::Invalid(format!("--n: a cohort size may be at most {MAX_N}, got {n}")));
        }
        if self.reps == 0 {
            return Err(PowerError::Invalid("--reps must be at least 1".into()));
        }
        if self.reps > MAX_REPS {
            return Err(PowerError::Invalid(format!(
                "--reps may be at most {MAX_REPS}; split larger sweeps into several seeds, got {}",
                self.reps
            )));
        }
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return Err(PowerError::Invalid(format!("--alpha must be in (0, 1), got {}", self.alpha)));
        }
        check_threads(self.threads)?;
        self.shard.check()?;
        self.shard.check_reps(self.reps)
    }
}

/// One test in one replication, compactly: whether p < α (or the test
/// failed), effect size and statistic in single precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact {
    /// 1: p < α; 0: p ≥ α; 2: the test could not be computed.
    pub outcome: u8,
    /// The effect size (NaN if failed).
    pub effect: f32,
    /// The statistic (NaN if failed).
    pub statistic: f32,
}

impl Compact {
    /// Compacts `o` at level `alpha`.
    pub fn new(o: &Outcome, alpha: f64) -> Compact {
        let outcome = if o.p.is_nan() { 2 } else { u8::from(o.p < alpha) };
        Compact { outcome, effect: o.effect as f32, statistic: o.statistic as f32 }
    }
}

/// The raw results of one cohort size over some replications: counts per
/// test, and the effect sizes and statistics per test in replication order
/// (what the medians need). Tallies of disjoint shards add up
/// ([`Tally::absorb`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    /// The cohort size.
    pub n: usize,
    /// Replications tallied.
    pub replications: usize,
    /// Per test: replications with p < α.
    pub significant: Vec<u64>,
    /// Per test: replications where the test could not be computed.
    pub failed: Vec<u64>,
    /// Per test: the effect size of every replication tallied.
    pub effects: Vec<Vec<f32>>,
    /// Per test: the statistic of every replication tallied.
    pub statistics: Vec<Vec<f32>>,
}

impl Tally {
    /// An empty tally of `tests` tests.
    pub fn new(n: usize, tests: usize) -> Tally {
        Tally {
            n,
            replications: 0,
            significant: vec![0; tests],
            failed: vec![0; tests],
            effects: vec![Vec::new(); tests],
            statistics: vec![Vec::new(); tests],
        }
    }

    /// Adds one replication.
    pub fn push(&mut self, row: &[Compact]) {
        self.replications += 1;
        for (t, c) in row.iter().enumerate() {
            match c.outcome {
                1 => self.significant[t] += 1,
                2 => self.failed[t] += 1,
                _ => {}
            }
            self.effects[t].push(c.effect);
            self.statistics[t].push(c.statistic);
        }
    }

    /// Adds another shard's tally of the same n and tests.
    pub fn absorb(&mut self, other: Tally) -> PowerResult<()> {
        if other.n != self.n || other.significant.len() != self.significant.len() {
            return Err(PowerError::Invalid(format!(
                "cannot merge results of n = {} ({} tests) into n = {} ({} tests)",
                other.n,
                other.significant.len(),
                self.n,
                self.significant.len()
            )));
        }
        self.replications += other.replications;
        for t in 0..self.significant.len() {
            self.significant[t] += other.significant[t];
            self.failed[t] += other.failed[t];
        }
        for (mine, theirs) in self.effects.iter_mut().zip(other.effects) {
            mine.extend(theirs);
        }
        for (mine, theirs) in self.statistics.iter_mut().zip(other.statistics) {
            mine.extend(theirs);
        }
        Ok(())
    }
}

/// A sweep's raw results.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The tests tracked, in output order.
    pub tests: Vec<PowerTest>,
    /// One tally per cohort size, in the order of [`SweepConfig::ns`].
    pub tallies: Vec<Tally>,
}

/// Runs the replications of `config.shard` for every n: simulates each
/// cohort with `model`, evaluates `plan` on it (levels in `levels` order;
/// [`evaluate_decisions`] at `config.alpha`, which gives the compacted
/// outcomes of [`super::fast::evaluate`] without the Tukey p-values that q
/// alone decides) and tallies the outcomes. `progress` is called once per finished
/// replication, from the worker threads.
///
/// Errors: an invalid `config`, a thread pool that cannot be built, a
/// simulated table that does not fit the plan. A test that fails on a cohort is not an error: it is
/// counted in [`Tally::failed`] and as not significant.
///
/// With `outcomes` (a plan with `survival` or `binary` entries) each cohort
/// is simulated as its analysed table ([`PowerCohort::table`]), read into
/// long format as `study run` reads it ([`LongData::from_table_with`], at
/// `levels`) for the tests above, and its outcome tests appended
/// ([`OutcomeTests`]; the tests after the plan's, in their order).
pub fn run_sweep(
    model: &PowerCohort,
    plan: &AnalysisPlan,
    levels: &[String],
    outcomes: Option<&OutcomeTests>,
    config: &SweepConfig,
    progress: &(dyn Fn() + Sync),
) -> PowerResult<Sweep> {
    config.check()?;
    let mut tests = tests(plan, levels);
    let Some(outcomes) = outcomes else {
        let reader = model.reader(plan, levels);
        check_paired_binary(model, plan, config, &mut reader.clone())?;
        return replicate(config, tests, progress, &|| reader.clone(), &|reader, seed, n, outcomes| {
            let data = model.long_data(seed, n, reader)?;
            evaluate_decisions(&data, plan, config.alpha, outcomes);
            Ok(())
        });
    };
    let fast = tests.len();
    let extra = outcomes.tests(&first_table(model, config)?)?;
    tests.extend(extra.iter().cloned());
    let columns = super::fast::columns(plan);
    replicate(config, tests, progress, &|| (), &|_, seed, n, out| {
        let table = model.table(seed, n)?;
        out.clear();
        if fast > 0 {
            let (design, subject, factor, missing) = (plan.design, &plan.subject, &plan.factor, plan.choices.missing);
            let read = LongData::from_table_with(&table, design, subject, factor, &columns, Some(levels), missing)?;
            evaluate_decisions(&read.data, plan, config.alpha, out);
        }
        outcomes.evaluate(&table, &extra, out);
        Ok(())
    })
}

/// Checks the binary columns of a within plan on the sweep's first cohort
/// (replication 0 of its first size): a value that is not 0/1 is an error
/// there, as in `study run`, not a test failed on every cohort.
fn check_paired_binary(
    model: &PowerCohort,
    plan: &AnalysisPlan,
    config: &SweepConfig,
    reader: &mut super::rows::RowReader,
) -> PowerResult<()> {
    let columns = crate::analysis::binary_within::columns(plan);
    let Some(&n) = config.ns.first().filter(|_| !columns.is_empty()) else { return Ok(()) };
    let data = model.long_data(replication_seed(config.seed, n, 0), n, reader)?;
    for column in columns {
        crate::analysis::binary_within::compute(&data, column, &mut Vec::new())?;
    }
    Ok(())
}

/// The analysed table of the sweep's first cohort: replication 0 of its
/// first size (the same in every shard).
fn first_table(model: &PowerCohort, config: &SweepConfig) -> PowerResult<crate::data::Table> {
    let n =
        config.ns.first().copied().ok_or_else(|| PowerError::Invalid("--n needs at least one cohort size".into()))?;
    model.table(replication_seed(config.seed, n, 0), n)
}

/// [`run_sweep`] for a plan of several factors: each cohort's analysed
/// table ([`PowerCohort::table`]) laid out by the factorial builder and
/// evaluated by [`super::factorial::evaluate`]; the same seeding, shards
/// and tallies. A cohort that cannot be laid out (a between cell without
/// participants in a small cohort) counts every test as failed, hence not
/// significant; a column the plan names that the table lacks is an error.
///
/// With `outcomes` the outcome tests of each cohort's table follow the
/// effects ([`OutcomeTests`]).
pub fn run_factorial_sweep(
    model: &PowerCohort,
    plan: &FactorialPlan,
    outcomes: Option<&OutcomeTests>,
    config: &SweepConfig,
    progress: &(dyn Fn() + Sync),
) -> PowerResult<Sweep> {
    config.check()?;
    let mut tests = super::factorial::tests(plan);
    let count = tests.len();
    // A column the plan names and the table lacks fails every cohort: an error, found on the first.
    let first = first_table(model, config)?;
    super::factorial::check_columns(&first, plan)?;
    let extra = match outcomes {
        Some(outcomes) => outcomes.tests(&first)?,
        None => Vec::new(),
    };
    drop(first);
    tests.extend(extra.iter().cloned());
    replicate(config, tests, progress, &|| (), &|_, seed, n, out| {
        let table = model.table(seed, n)?;
        match super::factorial::layout(&table, plan) {
            Some(data) => super::factorial::evaluate(&data, plan, out),
            None => {
                out.clear();
                out.resize(count, Outcome::FAILED);
            }
        }
        if let Some(outcomes) = outcomes {
            outcomes.evaluate(&table, &extra, out);
        }
        Ok(())
    })
}

/// One replication: with the thread's state, the seed and n, its outcomes into the vector.
type Replication<'a, S> = dyn Fn(&mut S, u64, usize, &mut Vec<Outcome>) -> PowerResult<()> + Sync + 'a;

/// The replications of `config.shard` for every n, each evaluated by `one`
/// (with the per-thread state `init` makes) into the outcomes of `tests`,
/// tallied in replication order.
fn replicate<S: Send>(
    config: &SweepConfig,
    tests: Vec<PowerTest>,
    progress: &(dyn Fn() + Sync),
    init: &(dyn Fn() -> S + Sync),
    one: &Replication<'_, S>,
) -> PowerResult<Sweep> {
    let work = || -> PowerResult<Vec<Tally>> {
        let mut tallies = Vec::with_capacity(config.ns.len());
        for &n in &config.ns {
            let reps: Vec<usize> = config.shard.replications(config.reps).collect();
            let mut tally = Tally::new(n, tests.len());
            // in blocks, so that only one block's outcomes wait to be tallied
            for block in reps.chunks(BLOCK) {
                let rows: Vec<Vec<Compact>> = block
                    .par_iter()
                    .map_init(
                        || (init(), Vec::with_capacity(tests.len())),
                        |(state, outcomes), &r| {
                            one(state, replication_seed(config.seed, n, r), n, outcomes)?;
                            progress();
                            Ok(outcomes.iter().map(|o| Compact::new(o, config.alpha)).collect())
                        },
                    )
                    .collect::<PowerResult<_>>()?;
                for row in &rows {
                    if row.len() != tests.len() {
                        return Err(PowerError::Internal(format!(
                            "a replication produced {} outcomes for {} tests",
                            row.len(),
                            tests.len()
                        )));
                    }
                    tally.push(row);
                }
            }
            tallies.push(tally);
        }
        Ok(tallies)
    };
    let tallies = with_threads(config.threads, work)??;
    Ok(Sweep { tests, tallies })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_replications() {
        for count in 1..6 {
            let mut all: Vec<usize> = Vec::new();
            for index in 0..count {
                let s = Shard { index, count };
                let r: Vec<usize> = s.replications(17).collect();
                assert_eq!(r.len(), s.len(17));
                all.extend(r);
            }
            all.sort_unstable();
            assert_eq!(all, (0..17).collect::<Vec<_>>());
        }
        assert_eq!(Shard { index: 4, count: 5 }.len(3), 0);
    }

    #[test]
    fn shard_parsing() {
        assert_eq!(Shard::parse("1/4").ok(), Some(Shard { index: 1, count: 4 }));
        for bad in ["3/2", "2/2", "0/0", "x/2", "1", "-1/2", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn seeds_differ_between_sizes_and_replications() {
        let a = replication_seed(7, 15, 0);
        assert_ne!(a, replication_seed(7, 15, 1));
        assert_ne!(a, replication_seed(7, 16, 0));
        assert_ne!(a, replication_seed(8, 15, 0));
        assert_eq!(a, stream_key(7, 15, 0));
    }

    #[test]
    fn compact_outcomes() {
        let c = Compact::new(&Outcome { p: 0.04, effect: 0.5, statistic: 2.0 }, 0.05);
        assert_eq!(c.outcome, 1);
        assert_eq!(Compact::new(&Outcome { p: 0.05, effect: 0.5, statistic: 2.0 }, 0.05).outcome, 0);
        assert_eq!(Compact::new(&Outcome::FAILED, 0.05).outcome, 2);
    }
}
