//! Study 3, `emotion`: a simulated Khepera robot whose emotions decide when
//! its behaviour-based Q-learner re-evaluates what it is doing
//! (Gadanho & Hallam, *Emotion-triggered Learning in Autonomous Robot
//! Control*). The "participants" are robot
//! trials, between trials: trial i runs controller `levels[i mod k]`.
//!
//! - [`robot`]: the arena as data, the 8 infrared and light sensors and the
//!   move with collision undo, on the shared [`crate::sim::world2d`];
//! - [`affect`]: sensations and the emotion model of the appendix (eqs 1–9);
//! - [`detector`]: the emotion-dependent event detector;
//! - [`behaviours`]: avoid-obstacles, seek-light, wall-follow and the
//!   hand-crafted rules;
//! - [`controller`]: triggers and policies (the Q-learner on
//!   [`crate::sim::qnet`]);
//! - [`trial`]: the per-step loop and the period statistics;
//! - [`rows`]: the output tables; [`tables`]: table 1 beside the paper's
//!   values and the event-vs-interval contrast; [`labels`]: the measures'
//!   labels, units and scales (the report's and the figures');
//! - [`config`]: the `[emotion]` table; [`model`]: the model as the rest of
//!   the program sees it.
//!
//! Random streams: trial i draws everything (network weights, sensor and
//! motion noise, Boltzmann and rule coins) from stream `(seed, i, 0)` and its
//! start pose from `(seed, i, 1)` (with `common_start`, `(seed, ⌊i/k⌋, 1)`),
//! so a trial's rows do not depend on the thread count or on other trials.

pub mod affect;
pub mod behaviours;
pub mod config;
pub mod controller;
pub mod detector;
pub mod figures;
pub mod labels;
pub mod model;
pub mod robot;
pub mod rows;
pub mod shipped;
pub mod tables;
pub mod trial;

use crate::config::StudyFile;
use crate::sim::engine::{self, CohortModel};
use crate::sim::footprint::Footprint;
use crate::sim::SimError;
use config::{ControllerConfig, EmotionModel};
use rows::EmotionOutput;

/// The model's name: `[study] model = "emotion"` selects it, `[emotion]` is its table.
pub const NAME: &str = "emotion";

/// An emotion study resolved for simulation.
#[derive(Debug, Clone)]
pub struct EmotionStudy {
    /// The `[emotion]` table.
    pub model: EmotionModel,
    /// The controllers (study levels), in order.
    pub levels: Vec<String>,
    /// Their settings, in the same order.
    pub controllers: Vec<ControllerConfig>,
    /// The arena.
    pub arena: robot::Arena,
    /// The robot.
    pub body: robot::Body,
    /// The emotion constants.
    pub affect: affect::AffectParams,
}

impl EmotionStudy {
    /// Resolves a study file whose model is `emotion` (validating it again).
    pub fn from_file(file: &StudyFile) -> Result<Self, SimError> {
        if file.study.model != NAME {
            return Err(SimError::WrongModel { expected: NAME, found: file.study.model.clone() });
        }
        file.validate()?;
        let model = file
            .model_table::<EmotionModel>()
            .cloned()
            .ok_or_else(|| SimError::Parameter { field: NAME.into(), message: "missing".into() })?;
        Self::new(model, file.study.conditions.levels.clone())
    }

    /// The study of `model` with controller levels `levels` (each must be a
    /// key of `model.controllers`).
    pub fn new(model: EmotionModel, levels: Vec<String>) -> Result<Self, SimError> {
        let controllers = levels
            .iter()
            .map(|l| {
                model.controllers.get(l).cloned().ok_or_else(|| SimError::Parameter {
                    field: format!("emotion.controllers.{l}"),
                    message: "missing".into(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let arena = robot::Arena::new(&model.arena);
        let body = robot::Body::new(&model.robot);
        let clear = model.protocol.start_clearance_mm;
        let probe = crate::sim::engine::stream_rng(0, 0, 0);
        if body.random_start(&arena, clear, &mut probe.clone()).is_none() {
            return Err(SimError::Parameter {
                field: "emotion.protocol.start_clearance_mm".into(),
                message: format!("no start position {clear} mm clear of every obstacle was found in the arena"),
            });
        }
        Ok(EmotionStudy { affect: affect::AffectParams::new(&model.emotions), levels, controllers, arena, body, model })
    }

    /// The level (controller index) of trial `i`.
    pub fn level_of(&self, i: usize) -> usize {
        i % self.levels.len().max(1)
    }

    /// The cells of output one trial writes.
    pub fn footprint(&self) -> Footprint {
        let o = &self.model.output;
        let periods = if o.periods { self.model.periods() as u64 * 26 } else { 0 };
        let triggers = o.triggers_per_trial as u64 * 15;
        let trace = if o.trace_every > 0 { o.trace_rows as u64 * 16 } else { 0 };
        Footprint {
            fixed_cells: 18 + periods + triggers + trace,
            cells_per_episode: 0,
            episodes: 1,
            per_episode_note: "",
        }
    }
}

impl CohortModel for EmotionStudy {
    type Participant = trial::TrialOutput;

    fn simulate_participant(&self, seed: u64, index: usize) -> Result<trial::TrialOutput, SimError> {
        Ok(trial::run_trial(self, seed, index, self.level_of(index)))
    }
}

/// Simulates `n` trials of `study` with `seed` on `threads` threads (the
/// output does not depend on them).
pub fn simulate(study: &EmotionStudy, seed: u64, n: usize, threads: Option<usize>) -> Result<EmotionOutput, SimError> {
    if n == 0 {
        return Err(SimError::InvalidArgument("n must be at least 1".into()));
    }
    simulate_range(study, seed, 0..n, threads)
}

/// Simulates the trials `range` of the cohort seeded with `seed`: their rows
/// exactly as in the whole cohort (a trial draws only from its own streams;
/// the trace is trial 0's, so it goes with the slice that holds trial 0),
/// so stacked consecutive slices are the whole tables (`study run --shard`).
pub fn simulate_range(
    study: &EmotionStudy,
    seed: u64,
    range: std::ops::Range<usize>,
    threads: Option<usize>,
) -> Result<EmotionOutput, SimError> {
    let parts = engine::simulate_cohort_range(study, seed, range, threads)?;
    let mut out = EmotionOutput::default();
    for p in parts {
        out.trials.push(p.trial);
        out.periods.extend(p.periods);
        out.triggers.extend(p.triggers);
        out.trace.extend(p.trace);
    }
    Ok(out)
}
