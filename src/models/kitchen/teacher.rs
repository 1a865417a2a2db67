//! The virtual teacher (section 3 of the study's spec; one mechanism per
//! observation the paper reports or cites, no number from it):
//!
//! - traits, drawn once per teacher from stream `(seed, p, TRAITS_STREAM)`:
//!   the answer probability p0 ~ Beta(mean, concentration), the median
//!   latency ~ LogNormal(ln median, between_log_sd²), the anticipation
//!   propensity a ~ Beta (used only with gaze), the patience ~
//!   LogNormal(ln patience_median, patience_log_sd²) and the style (a "goal
//!   coach" with probability `goal_coach_share`);
//! - appraisal by the remaining work d(s) (a shortest-path length): good if
//!   d(s′) < d(s) or the goal, bad if d(s′) > d(s) or a disaster, useless if
//!   equal; replaced by a uniformly random class with probability
//!   `appraisal_error`;
//! - the answer probability p0 · [f + (1 − f) e^(−G/κ)] · e^(−t/attention_s)
//!   with G the goals seen, floor f = `floor_good` for good actions and
//!   `floor_bad` otherwise (Isbell et al. 2001 as the paper cites them: feedback
//!   drops off once the agent is good, good behaviour is not rewarded, the
//!   occasional mistake overlooked), times `useless_rate` for useless actions;
//! - the value: good +U(lo, hi), bad −U(lo, hi), useless `useless_value`,
//!   each plus the bias b(t) (a random walk from `positivity`, sd
//!   `drift_per_minute` per minute) and N(0, noise²), clamped to the slider's range.

use rand::Rng;
use rand_distr::{Beta, Distribution};

use super::config::PopulationConfig;
use super::world::{Outcome, Pair, World};
use crate::sim::random::{bernoulli, beta_mean_concentration, lognormal_median, uniform};
use crate::sim::SimError;

/// The teacher's judgement of an action.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Appraisal {
    /// It brings the goal closer.
    Good,
    /// It changes nothing that matters.
    Useless,
    /// It sets the task back (or is a disaster).
    Bad,
}

impl Appraisal {
    /// `good`, `useless`, `bad`.
    pub fn name(self) -> &'static str {
        match self {
            Appraisal::Good => "good",
            Appraisal::Useless => "useless",
            Appraisal::Bad => "bad",
        }
    }

    /// The class of a uniform index 0–2.
    fn of(i: usize) -> Appraisal {
        [Appraisal::Good, Appraisal::Useless, Appraisal::Bad][i.min(2)]
    }
}

/// The true appraisal of pair `pair` taken in state `s`.
pub fn appraise(world: &World, s: u32, pair: &Pair) -> Appraisal {
    match pair.outcome {
        Outcome::Goal => Appraisal::Good,
        Outcome::Disaster => Appraisal::Bad,
        Outcome::Step => {
            let (d, d2) = (world.distance[s as usize], world.distance[pair.next as usize]);
            match d2.cmp(&d) {
                std::cmp::Ordering::Less => Appraisal::Good,
                std::cmp::Ordering::Equal => Appraisal::Useless,
                std::cmp::Ordering::Greater => Appraisal::Bad,
            }
        }
    }
}

/// How a teacher chooses what to answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Answers every action with the habituated p0.
    Action,
    /// Answers recipe advances and goals with 0.9, other actions with 0.1.
    GoalCoach,
}

impl Style {
    /// `action`, `goal_coach`.
    pub fn name(self) -> &'static str {
        match self {
            Style::Action => "action",
            Style::GoalCoach => "goal_coach",
        }
    }
}

/// One teacher's traits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Traits {
    /// p0.
    pub p0: f64,
    /// Median latency (s).
    pub latency_median: f64,
    /// Share of answers given on the gaze (drawn for everyone, used with gaze only).
    pub anticipation: f64,
    /// Patience (s).
    pub patience: f64,
    /// Style.
    pub style: Style,
}

/// The population with its Beta distributions built.
#[derive(Debug, Clone)]
pub struct Population {
    /// The settings.
    pub config: PopulationConfig,
    answer: Beta<f64>,
    anticipation: Beta<f64>,
}

impl Population {
    /// Builds the distributions; a Beta no parameters give is an error naming the field.
    pub fn new(config: &PopulationConfig) -> Result<Population, SimError> {
        let beta = |field: &str, b: super::config::BetaConfig| {
            beta_mean_concentration(b.mean, b.concentration).ok_or_else(|| SimError::Parameter {
                field: format!("kitchen.population.{field}"),
                message: format!("no Beta distribution with mean {} and concentration {}", b.mean, b.concentration),
            })
        };
        Ok(Population {
            answer: beta("answer", config.answer)?,
            anticipation: beta("anticipation", config.anticipation)?,
            config: config.clone(),
        })
    }

    /// Draws one teacher's traits (in this order: p0, latency, anticipation, patience, style).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> Traits {
        let c = &self.config;
        let p0 = self.answer.sample(rng);
        let latency_median = lognormal_median(rng, c.latency.median, c.latency.between_log_sd);
        let anticipation = self.anticipation.sample(rng);
        let patience = lognormal_median(rng, c.motivation.patience_median, c.motivation.patience_log_sd);
        let style = if bernoulli(rng, c.goal_coach_share) { Style::GoalCoach } else { Style::Action };
        Traits { p0, latency_median, anticipation, patience, style }
    }

    /// The judgement the teacher makes of an action whose true class is
    /// `truth` (an appraisal error replaces it by a random class).
    #[inline]
    pub fn judge<R: Rng + ?Sized>(&self, truth: Appraisal, rng: &mut R) -> Appraisal {
        if bernoulli(rng, self.config.appraisal_error) {
            Appraisal::of((uniform(rng) * 3.0) as usize)
        } else {
            truth
        }
    }

    /// The habituation factor [f + (1 − f) e^(−G/κ)] · e^(−t/attention_s)
    /// for an action judged `class`, after `goals_seen` goals, at time `t`:
    /// [`Population::competence`] × [`Population::fatigue`].
    pub fn habituation(&self, class: Appraisal, goals_seen: f64, t: f64) -> f64 {
        self.competence(class, goals_seen) * self.fatigue(t)
    }

    /// The competence term f + (1 − f) e^(−G/κ) (1 with κ = 0), floor f of `class`.
    pub fn competence(&self, class: Appraisal, goals_seen: f64) -> f64 {
        let h = &self.config.habituation;
        let floor = if class == Appraisal::Good { h.floor_good } else { h.floor_bad };
        if h.goals > 0.0 {
            floor + (1.0 - floor) * (-goals_seen / h.goals).exp()
        } else {
            1.0
        }
    }

    /// The attention term e^(−t/attention_s) (1 with attention_s = 0).
    pub fn fatigue(&self, t: f64) -> f64 {
        let h = &self.config.habituation;
        if h.attention_s > 0.0 {
            (-t / h.attention_s).exp()
        } else {
            1.0
        }
    }

    /// The value of a reward for `class` with magnitude factor `scale`,
    /// bias `bias`, clamped to `range`.
    #[inline]
    pub fn value<R: Rng + ?Sized>(&self, class: Appraisal, scale: f64, bias: f64, range: [f64; 2], rng: &mut R) -> f64 {
        let c = &self.config;
        let [lo, hi] = c.magnitude;
        let base = match class {
            Appraisal::Good => scale * (lo + (hi - lo) * uniform(rng)),
            Appraisal::Bad => -scale * (lo + (hi - lo) * uniform(rng)),
            Appraisal::Useless => c.useless_value,
        };
        let noise = crate::sim::random::normal(rng, 0.0, c.noise);
        (base + bias + noise).clamp(range[0], range[1])
    }

    /// One reward's latency (s) for a teacher with median `median`.
    pub fn latency<R: Rng + ?Sized>(&self, median: f64, rng: &mut R) -> f64 {
        lognormal_median(rng, median, self.config.latency.within_log_sd)
    }
}
