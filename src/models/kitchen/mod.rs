//! Study 4, `kitchen`: Sophie's Kitchen, a tabular Q-learner taught by
//! simulated human teachers who send rewards in real time (Thomaz, Hoffman &
//! Breazeal, "Real-Time Interactive Reinforcement Learning for Robots",
//! 2005). Between teachers: the cells plain, gaze, undo and gaze + undo of
//! the two mechanisms the paper proposes, plus a reference agent learning
//! from the environment's reward alone.
//!
//! - [`world`]: the Kitchen MDP, its reachable graph and d(s);
//! - [`facts`]: what a session looks up per state–action pair, once per world;
//! - [`learner`]: Q-learning over the legal pairs;
//! - [`teacher`]: the virtual teacher's traits, appraisal and answers;
//! - [`session`]: one session on the real-time clock (gaze, latency,
//!   credit rules, veto, undo, habituation, quitting);
//! - [`reference`]: the environment-only agent;
//! - [`rows`]: the output tables; [`metrics`]: a session's row of metrics;
//! - [`extras`] and [`figures`]: the model's own tables and figures;
//! - [`config`]: the `[kitchen]` table; [`model`]: the model as the rest of
//!   the program sees it.
//!
//! Random streams: teacher p's cell comes from the permuted-block allocation
//! ([`permuted_block`]), their traits from stream `(seed, p, TRAITS_STREAM)`,
//! their session (exploration, answers, values, latencies, drift) from
//! `(seed, p, 0)`; reference seed r from `(seed, r, REFERENCE_STREAM)`. No
//! draw is shared, so the rows do not depend on the thread count, the cohort
//! size or the shard.

pub mod config;
pub mod extras;
pub mod facts;
pub mod figures;
pub mod labels;
pub mod learner;
pub mod metrics;
pub mod model;
pub mod reference;
pub mod rows;
pub mod session;
pub mod shipped;
pub mod sweep;
pub mod sweep_figure;
pub mod teacher;
pub mod workspace;
pub mod world;

use config::{ConditionConfig, GazeMode, KitchenModel};
use facts::Facts;
use rows::KitchenOutput;
use teacher::Population;
use world::World;

use crate::config::StudyFile;
use crate::sim::engine::{self, permuted_block, stream_rng, CohortModel, TRAITS_STREAM};
use crate::sim::footprint::Footprint;
use crate::sim::SimError;

/// The model's name: `[study] model = "kitchen"` selects it, `[kitchen]` is its table.
pub const NAME: &str = "kitchen";

/// A kitchen study resolved for simulation.
#[derive(Debug, Clone)]
pub struct KitchenStudy {
    /// The `[kitchen]` table.
    pub model: KitchenModel,
    /// The cells (study levels), in allocation-group order.
    pub levels: Vec<String>,
    /// Their settings, in the same order.
    pub conditions: Vec<ConditionConfig>,
    /// The world's reachable graph.
    pub world: World,
    /// What a session looks up per pair of the world.
    pub facts: Facts,
    /// The teachers' distributions.
    pub population: Population,
}

impl KitchenStudy {
    /// Resolves a study file whose model is `kitchen` (validating it again);
    /// an error names the field and its line.
    pub fn from_file(file: &StudyFile) -> Result<Self, SimError> {
        Self::resolve(file).map_err(|e| crate::sim::located(file, e))
    }

    fn resolve(file: &StudyFile) -> Result<Self, SimError> {
        if file.study.model != NAME {
            return Err(SimError::WrongModel { expected: NAME, found: file.study.model.clone() });
        }
        file.validate()?;
        let missing = |what: &str| SimError::Parameter { field: what.to_string(), message: "missing".into() };
        let model = file.model_table::<KitchenModel>().cloned().ok_or_else(|| missing(NAME))?;
        Self::new(model, file.study.conditions.levels.clone())
    }

    /// The study of `model` with cells `levels` (each a key of `model.conditions`).
    pub fn new(model: KitchenModel, levels: Vec<String>) -> Result<Self, SimError> {
        let conditions = levels
            .iter()
            .map(|l| {
                model.conditions.get(l).copied().ok_or_else(|| SimError::Parameter {
                    field: format!("kitchen.conditions.{l}"),
                    message: "missing".into(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let world = World::new(model.world.options());
        let population = Population::new(&model.population)?;
        let facts = Facts::new(&world);
        Ok(KitchenStudy { model, levels, conditions, world, facts, population })
    }

    /// The cell of teacher `p` in a cohort seeded with `seed`.
    pub fn condition_of(&self, seed: u64, p: usize) -> usize {
        // block_size was validated as a positive multiple of the number of cells
        permuted_block(seed, p, self.levels.len(), self.model.allocation.block_size)
            .unwrap_or(p % self.levels.len().max(1))
    }

    /// The most actions a session can have.
    pub fn max_actions(&self) -> u64 {
        let t = &self.model.timing;
        let shortest = match t.pace {
            config::Pace::Fixed => t.step_s,
            config::Pace::Adaptive => t.known_step_s.min(t.unknown_step_s),
        };
        (t.session_s / shortest).ceil() as u64 + 1
    }

    /// The cells of output one teacher writes (a bound).
    pub fn footprint(&self) -> Footprint {
        let o = &self.model.output;
        let a = self.max_actions();
        let mut fixed = 25 + 10;
        if o.rewards {
            fixed += a * 14;
        }
        if o.episodes {
            fixed += a * 12;
        }
        if o.steps {
            fixed += a * 15;
        }
        if o.qtables == config::QTables::Final {
            fixed += self.world.pairs.len() as u64 * 4;
        }
        if let Some(sw) = &self.model.latency_sweep {
            // the sweep's rows go with the first teacher's slice: 14 cells a teacher
            fixed += (sw.medians.len() * sw.teachers) as u64 * 14;
        }
        Footprint { fixed_cells: fixed, cells_per_episode: 0, episodes: 1, per_episode_note: "" }
    }
}

/// One teacher's rows.
#[derive(Debug, Clone)]
pub struct TeacherOutput {
    /// The teacher's rows of every table.
    pub rows: KitchenOutput,
}

impl CohortModel for KitchenStudy {
    type Participant = TeacherOutput;

    fn simulate_participant(&self, seed: u64, index: usize) -> Result<TeacherOutput, SimError> {
        Ok(TeacherOutput { rows: simulate_teacher(self, seed, index) })
    }
}

/// Simulates teacher `p` of the cohort seeded with `seed` (see the module
/// docs for the streams).
pub fn simulate_teacher(study: &KitchenStudy, seed: u64, p: usize) -> KitchenOutput {
    let ci = study.condition_of(seed, p);
    let cond = study.conditions.get(ci).copied().unwrap_or(ConditionConfig { gaze: GazeMode::None, undo: false });
    let traits = study.population.draw(&mut stream_rng(seed, p as u64, TRAITS_STREAM));
    let gaze = cond.gaze == GazeMode::Intent;
    let mut rng = stream_rng(seed, p as u64, 0);
    let result = session::run_session(study, &traits, gaze, cond.undo, &mut rng);
    let level = study.levels.get(ci).cloned().unwrap_or_default();
    metrics::rows(study, p, &level, gaze, cond.undo, &traits, &result)
}

/// Simulates `n` teachers of `study` seeded with `seed` on `threads`
/// threads (the output does not depend on them), with the reference runs
/// and the latency sweep.
pub fn simulate(study: &KitchenStudy, seed: u64, n: usize, threads: Option<usize>) -> Result<KitchenOutput, SimError> {
    if n == 0 {
        return Err(SimError::InvalidArgument("n must be at least 1".into()));
    }
    simulate_range(study, seed, 0..n, threads)
}

/// Simulates the teachers `range` of the cohort seeded with `seed`: their
/// rows exactly as in the whole cohort; the reference runs and the latency
/// sweep go with the slice that starts at teacher 0 (so stacked slices are
/// the whole tables).
pub fn simulate_range(
    study: &KitchenStudy,
    seed: u64,
    range: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<KitchenOutput, SimError> {
    let first = range.start == 0;
    let with_reference = first && study.model.output.reference;
    let parts = engine::simulate_cohort_range(study, seed, range, threads)?;
    let mut out = KitchenOutput::default();
    for p in parts {
        let r = p.rows;
        out.sessions.extend(r.sessions);
        out.participants.extend(r.participants);
        out.episodes.extend(r.episodes);
        out.rewards.extend(r.rewards);
        out.steps.extend(r.steps);
        out.qtables.extend(r.qtables);
    }
    if with_reference {
        let seeds = study.model.timing.reference_seeds;
        let runs = engine::run_cohort(seeds, threads, |r| Ok(reference::run_reference(study, seed, r)))?;
        out.reference = runs.into_iter().flatten().collect();
    }
    if let (true, Some(sweep)) = (first, &study.model.latency_sweep) {
        out.sweep = sweep::run_sweep(study, sweep, seed, threads)?;
    }
    Ok(out)
}
