//! The virtual participant of the handover study: secondary-task timing,
//! the strategies of table II chosen per phase, patience, adaptation between
//! episodes (win-stay / lose-shift) and carry-over between runs.
//!
//! Traits (drawn once per participant from `[handover.population]`):
//! - skill z ~ N(0, 1); mean insertion time `insertion_mean +
//!   insertion_skill_sd · z`, mean draining time `drain_mean + drain_skill_sd · z`
//!   (both scaled in each run by the run's pace factor, below);
//! - patience ~ LogNormal(ln median, log_sd²) seconds;
//! - strategy switcher ~ Bernoulli(switcher_share); adaptability (P(shift |
//!   failure)) ~ Beta with mean `adaptability_mean` (switchers:
//!   `switcher_adaptability_mean`) and concentration `adaptability_concentration`;
//! - preference weights per phase ~ Dirichlet(concentration · w / Σw) around
//!   the population weights w; the first strategy is drawn from them.
//!
//! Adaptation after every episode: a success adds `reinforcement` to the
//! weight of each option used; then the participant shifts with probability
//! adaptability (failure), `shift_after_force_take` (a success that needed a
//! forceful take), `switcher_shift_after_success` or `shift_after_success`
//! (other successes). A shift changes one phase: with probability
//! `attribution` the phase the participant blames for the outcome, otherwise a
//! random one; the new option is drawn among the other options of that phase
//! in proportion to the weights. At the start of each later run every phase
//! keeps its last option with probability `carry_over` and is otherwise
//! redrawn from the weights (strategy knowledge carries over; the robot's
//! does not).
//!
//! Pace: at the start of every run (the baseline run included) a factor k ~
//! LogNormal(0, `run_pace_log_sd`²) scales both mean secondary-task times for
//! that run: a participant is quicker in one run and slower in another
//! (practice, fatigue, attention to the screen), so runs of one participant
//! differ by more than the episode-to-episode noise.

use rand::{Rng, RngExt};
use rand_distr::{Beta, Distribution};

use super::interaction::{EpisodeOutcome, Failure};
use crate::models::handover::config::{Orientation, Population};
use crate::sim::likert::ResponseStyle;
use crate::sim::random::{
    bernoulli, beta_mean_concentration, categorical, dirichlet, lognormal_median, normal, normal_at_least,
};
use crate::sim::SimError;

/// Phase 1 of table II: when the human asks for the item.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ask {
    /// H1: as soon as draining starts.
    Early,
    /// H2: after draining finishes.
    AfterDraining,
    /// H3: does not ask.
    Never,
}

/// Phase 3 of table II: how the human takes the item.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Release {
    /// H6: signals by pulling on the end-effector.
    Pull,
    /// H7: waits for the robot to release.
    Wait,
}

/// A human strategy: one option per phase (table II).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Strategy {
    /// H1/H2/H3.
    pub ask: Ask,
    /// H4 ('serve') / H5 ('drop').
    pub orientation: Orientation,
    /// H6/H7.
    pub release: Release,
}

/// Number of options of each human phase (ask, orientation, release).
pub const OPTIONS: [usize; 3] = [3, 2, 2];

impl Strategy {
    /// The option index of each phase: ask 0–2, orientation 0–1, release 0–1.
    pub fn indices(&self) -> [usize; 3] {
        [
            match self.ask {
                Ask::Early => 0,
                Ask::AfterDraining => 1,
                Ask::Never => 2,
            },
            match self.orientation {
                Orientation::Serve => 0,
                Orientation::Drop => 1,
            },
            match self.release {
                Release::Pull => 0,
                Release::Wait => 1,
            },
        ]
    }

    /// The strategy with the given option indices (out-of-range indices map
    /// to the last option).
    pub fn from_indices(i: [usize; 3]) -> Self {
        Strategy {
            ask: match i[0] {
                0 => Ask::Early,
                1 => Ask::AfterDraining,
                _ => Ask::Never,
            },
            orientation: if i[1] == 0 { Orientation::Serve } else { Orientation::Drop },
            release: if i[2] == 0 { Release::Pull } else { Release::Wait },
        }
    }

    /// Table II labels of the three phases, e.g. `["H2", "H4", "H7"]`.
    pub fn labels(&self) -> [&'static str; 3] {
        let i = self.indices();
        [["H1", "H2", "H3"][i[0]], ["H4", "H5"][i[1]], ["H6", "H7"][i[2]]]
    }
}

/// The population of `[handover.population]` with its Beta distributions built.
#[derive(Debug, Clone)]
pub struct PopulationModel {
    /// The declared population.
    pub config: Population,
    adaptability: Beta<f64>,
    switcher_adaptability: Beta<f64>,
}

impl PopulationModel {
    /// Builds the distributions; fails only for parameters the study-file
    /// validation would have rejected.
    pub fn new(config: &Population) -> Result<Self, SimError> {
        let a = &config.adaptation;
        let beta = |field: &str, mean: f64| {
            beta_mean_concentration(mean, a.adaptability_concentration).ok_or_else(|| SimError::Parameter {
                field: format!("handover.population.adaptation.{field}"),
                message: format!(
                    "no Beta distribution with mean {mean} and concentration {}",
                    a.adaptability_concentration
                ),
            })
        };
        Ok(PopulationModel {
            adaptability: beta("adaptability_mean", a.adaptability_mean)?,
            switcher_adaptability: beta("switcher_adaptability_mean", a.switcher_adaptability_mean)?,
            config: config.clone(),
        })
    }
}

/// What a participant is, drawn once.
#[derive(Debug, Clone, PartialEq)]
pub struct Traits {
    /// Secondary-task skill z (higher: slower, a positive z lengthens both times).
    pub skill: f64,
    /// Mean insertion time (s).
    pub insertion_mean: f64,
    /// Mean draining time (s).
    pub drain_mean: f64,
    /// Patience (s).
    pub patience: f64,
    /// Strategy switcher.
    pub switcher: bool,
    /// P(shift | failure).
    pub adaptability: f64,
    /// Questionnaire response style.
    pub style: ResponseStyle,
    /// General attitude towards the robot (fluency latent shift).
    pub attitude: f64,
}

/// A participant: traits, learned preference weights and current strategy.
#[derive(Debug, Clone)]
pub struct Participant {
    /// Traits.
    pub traits: Traits,
    /// Preference weights per phase (unused entries 0).
    pub weights: [[f64; 3]; 3],
    /// Strategy of the next episode.
    pub strategy: Strategy,
    /// Pace factor of the current run (scales both mean secondary-task times).
    pub pace: f64,
}

/// The human side of one episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodePlan {
    /// The strategy used.
    pub strategy: Strategy,
    /// When draining starts (s from the episode start).
    pub drain_start: f64,
    /// When draining ends and the hand is free.
    pub free_at: f64,
    /// Patience (s).
    pub patience: f64,
    /// Whether a hand raised while draining touches the robot's hand.
    pub busy_touch: bool,
}

fn normalised<const K: usize>(w: &[f64]) -> [f64; K] {
    let mut out = [0.0; K];
    let sum: f64 = w.iter().take(K).sum();
    for (o, v) in out.iter_mut().zip(w) {
        *o = if sum > 0.0 { v / sum } else { 1.0 / K as f64 };
    }
    out
}

impl Participant {
    /// Draws a participant from `pop` (fixed draw order: skill, patience,
    /// switcher, adaptability, preferences, first strategy, response style,
    /// attitude).
    pub fn draw<R: Rng + ?Sized>(pop: &PopulationModel, attitude_sd: f64, rng: &mut R) -> Self {
        let c = &pop.config;
        let st = &c.secondary_task;
        let skill = normal(rng, 0.0, 1.0);
        let insertion_mean = (st.insertion_mean + st.insertion_skill_sd * skill).max(st.min_time);
        let drain_mean = (st.drain_mean + st.drain_skill_sd * skill).max(st.min_time);
        let patience = lognormal_median(rng, c.patience.median, c.patience.log_sd);
        let switcher = bernoulli(rng, c.adaptation.switcher_share);
        let adaptability = if switcher { pop.switcher_adaptability.sample(rng) } else { pop.adaptability.sample(rng) };
        let conc = c.strategies.concentration;
        let ask: [f64; 3] = normalised(&c.strategies.ask);
        let ori: [f64; 2] = normalised(&c.strategies.orientation);
        let rel: [f64; 2] = normalised(&c.strategies.release);
        let ask = dirichlet(rng, &ask.map(|w| w * conc));
        let ori = dirichlet(rng, &ori.map(|w| w * conc));
        let rel = dirichlet(rng, &rel.map(|w| w * conc));
        let weights = [ask, [ori[0], ori[1], 0.0], [rel[0], rel[1], 0.0]];
        let mut first = [0usize; 3];
        for (phase, f) in first.iter_mut().enumerate() {
            *f = categorical(rng, &weights[phase][..OPTIONS[phase]], None).unwrap_or(0);
        }
        let rs = &c.response_style;
        let style = ResponseStyle::draw(rng, rs.acquiescence_sd, rs.extremity_mean, rs.extremity_sd);
        let attitude = normal(rng, 0.0, attitude_sd);
        Participant {
            traits: Traits { skill, insertion_mean, drain_mean, patience, switcher, adaptability, style, attitude },
            weights,
            strategy: Strategy::from_indices(first),
            pace: 1.0,
        }
    }

    /// Start of run `order` (0 = the first run): draws the run's pace factor
    /// k ~ LogNormal(0, `pace_log_sd`²); from the second run on, each phase
    /// then keeps its option with probability `carry_over`, else is redrawn
    /// from the weights.
    pub fn start_run<R: Rng + ?Sized>(&mut self, order: usize, carry_over: f64, pace_log_sd: f64, rng: &mut R) {
        self.pace = lognormal_median(rng, 1.0, pace_log_sd);
        if order == 0 {
            return;
        }
        let mut idx = self.strategy.indices();
        for (phase, i) in idx.iter_mut().enumerate() {
            if !bernoulli(rng, carry_over) {
                *i = categorical(rng, &self.weights[phase][..OPTIONS[phase]], None).unwrap_or(*i);
            }
        }
        self.strategy = Strategy::from_indices(idx);
    }

    /// Draws the secondary-task times of one episode: insertion ~
    /// N(k · insertion_mean_i, insertion_sd²), draining ~ N(k · drain_mean_i,
    /// drain_sd²), both at least `min_time`, with k the run's pace factor.
    pub fn plan_episode<R: Rng + ?Sized>(&self, pop: &PopulationModel, busy_touch: f64, rng: &mut R) -> EpisodePlan {
        let st = &pop.config.secondary_task;
        let drain_start = normal_at_least(rng, self.pace * self.traits.insertion_mean, st.insertion_sd, st.min_time);
        let drain = normal_at_least(rng, self.pace * self.traits.drain_mean, st.drain_sd, st.min_time);
        let busy_touch = bernoulli(rng, busy_touch);
        EpisodePlan {
            strategy: self.strategy,
            drain_start,
            free_at: drain_start + drain,
            patience: self.traits.patience,
            busy_touch,
        }
    }

    /// The phase (0 ask, 1 orientation, 2 release) a participant blames for
    /// an outcome, if any.
    pub fn blamed_phase(&self, outcome: &EpisodeOutcome) -> Option<usize> {
        let s = self.strategy;
        match outcome.failure {
            Some(Failure::DroppedEarly) => {
                // Released before the participant was free: ask later if they
                // asked early, else signal by pulling, else ask differently.
                if s.ask == Ask::Early {
                    Some(0)
                } else if s.release == Release::Wait {
                    Some(2)
                } else {
                    Some(0)
                }
            }
            Some(Failure::Misaligned) => Some(1),
            Some(Failure::ForceDrop) | Some(Failure::Slipped) => Some(2),
            Some(Failure::Timeout) => Some(0),
            None if outcome.forced => Some(if s.release == Release::Wait { 2 } else { 0 }),
            None => None,
        }
    }

    /// Win-stay / lose-shift after an episode (see the module docs).
    pub fn adapt<R: Rng + ?Sized>(&mut self, outcome: &EpisodeOutcome, pop: &PopulationModel, rng: &mut R) {
        let a = &pop.config.adaptation;
        let idx = self.strategy.indices();
        let success = outcome.failure.is_none();
        if success {
            for (phase, &i) in idx.iter().enumerate() {
                self.weights[phase][i] += a.reinforcement;
            }
        }
        let p_shift = if !success {
            self.traits.adaptability
        } else if outcome.forced {
            a.shift_after_force_take
        } else if self.traits.switcher {
            a.switcher_shift_after_success
        } else {
            a.shift_after_success
        };
        if !bernoulli(rng, p_shift) {
            return;
        }
        let blamed = self.blamed_phase(outcome);
        let phase = match blamed {
            Some(p) if bernoulli(rng, a.attribution) => p,
            _ => rng.random_range(0..3),
        };
        let mut new = idx;
        if let Some(i) = categorical(rng, &self.weights[phase][..OPTIONS[phase]], Some(idx[phase])) {
            new[phase] = i;
        }
        self.strategy = Strategy::from_indices(new);
    }
}
