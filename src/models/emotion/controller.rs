//! The four controllers: when they trigger (emotion events, a fixed
//! interval, every step) and how they select a behaviour (the Q-learner, the
//! hand-crafted rules, uniformly at random).
//!
//! The Q-learner (*The Adaptive Controller*; Lin 1992): one network per
//! behaviour models `util(x, a) = R + γ·eval(y)` on the 8 feelings; at each
//! trigger the network of the behaviour selected at the previous trigger, in
//! the state x it was selected in, is trained towards
//! `u' = (1 − γ)·R + γ·max_k util'(y, k)`: the paper's target
//! `u = R + γ·max_k util(y, k)` scaled by 1 − γ (`util' = (1 − γ)·util`), so
//! the network's targets stay in about [−1, 1]. Then a behaviour is drawn with
//! the paper's Boltzmann probabilities of the utilities themselves,
//! `P(a) = exp(util(y, a)/T) / Σ_k exp(util(y, k)/T)` with
//! `util = util' / (1 − γ)` (*The Adaptive Controller*): the scaling keeps
//! the order of the utilities but not their differences, and a temperature
//! applied to the scaled outputs would be one of T/(1 − γ) = 10·T on the
//! paper's utilities, a selection close to uniform.

use rand::Rng;

use super::behaviours::hand_crafted;
use super::config::{ControllerConfig, HandCraftedConfig, LearnerConfig, PolicyKind, TriggerKind};
use super::detector::{Detector, Rule};
use crate::sim::qnet::{boltzmann, QNet};
use crate::sim::random::uniform;

/// When the controller is triggered.
#[derive(Debug, Clone)]
pub enum Trigger {
    /// Emotion events.
    Emotion(Detector),
    /// Every `n` steps.
    Interval(u64),
    /// Every step.
    EveryStep,
}

impl Trigger {
    /// The trigger of a controller's settings.
    pub fn new(c: &ControllerConfig) -> Trigger {
        match c.trigger {
            TriggerKind::Emotion => Trigger::Emotion(Detector::new(c.xi, c.tolerance, c.max_steps)),
            TriggerKind::Interval => Trigger::Interval(c.interval),
            TriggerKind::EveryStep => Trigger::EveryStep,
        }
    }

    /// Whether step `since` (steps since the last trigger, ≥ 1) with this
    /// emotional state triggers, and by which rule.
    pub fn check(&mut self, since: u64, dominant: Option<usize>, intensity: f64) -> Option<Rule> {
        match self {
            Trigger::Emotion(d) => d.check(dominant, intensity),
            Trigger::Interval(n) => (since >= *n).then_some(Rule::Interval),
            Trigger::EveryStep => Some(Rule::EveryStep),
        }
    }

    /// Restarts the statistics after a trigger with the re-evaluated state.
    pub fn seed(&mut self, dominant: Option<usize>, intensity: f64) {
        if let Trigger::Emotion(d) = self {
            d.seed(dominant, intensity);
        }
    }
}

/// The Q-learner: a network per behaviour and the last decision.
#[derive(Debug, Clone)]
pub struct Learner {
    nets: Vec<QNet>,
    gamma: f64,
    rate: f64,
    temperature: f64,
    last: Option<(usize, [f64; 8])>,
}

impl Learner {
    /// Fresh networks for 3 behaviours.
    pub fn new<R: Rng + ?Sized>(c: &LearnerConfig, rng: &mut R) -> Learner {
        let nets = (0..3).map(|_| QNet::new(8, c.hidden, c.init_weight, rng)).collect();
        Learner { nets, gamma: c.gamma, rate: c.learning_rate, temperature: c.temperature, last: None }
    }

    /// The networks' outputs in state `x`: the utilities scaled by 1 − γ.
    pub fn utilities(&self, x: &[f64; 8]) -> [f64; 3] {
        [self.nets[0].predict(x), self.nets[1].predict(x), self.nets[2].predict(x)]
    }

    /// Learns from `reward` in the new state `y` (when there was a previous
    /// decision) and selects the next behaviour; returns it, the utilities
    /// in `y` and the TD error of the update (0 without one).
    pub fn decide<R: Rng + ?Sized>(&mut self, reward: f64, y: &[f64; 8], rng: &mut R) -> (usize, [f64; 3], f64) {
        let mut util = self.utilities(y);
        let mut td = 0.0;
        if let Some((a, x)) = self.last {
            let best = util.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let target = (1.0 - self.gamma) * reward + self.gamma * best;
            td = -self.nets[a].train(&x, target, self.rate);
            util[a] = self.nets[a].predict(y);
        }
        let b = boltzmann(&util, self.temperature * (1.0 - self.gamma), rng);
        self.last = Some((b, *y));
        (b, util, td)
    }
}

/// How the controller selects.
#[derive(Debug, Clone)]
pub enum Policy {
    /// The Q-learner.
    Learned(Box<Learner>),
    /// The hand-crafted rules.
    Rules(HandCraftedConfig, f64),
    /// Uniform.
    Uniform,
}

/// What a selection produced, for the triggers table.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Decision {
    /// The new behaviour.
    pub behaviour: usize,
    /// The utilities (learned policy), else zeros.
    pub utilities: [f64; 3],
    /// The TD error of the update (learned policy), else 0.
    pub td_error: f64,
}

impl Policy {
    /// The policy of a controller.
    pub fn new<R: Rng + ?Sized>(
        c: &ControllerConfig,
        learner: &LearnerConfig,
        rules: &HandCraftedConfig,
        light_seen: f64,
        rng: &mut R,
    ) -> Policy {
        match c.policy {
            PolicyKind::Learned => Policy::Learned(Box::new(Learner::new(learner, rng))),
            PolicyKind::Rules => Policy::Rules(rules.clone(), light_seen),
            PolicyKind::Uniform => Policy::Uniform,
        }
    }

    /// Evaluates the previous behaviour with `reward` and selects the next
    /// one in state `y` (feelings) with dominant emotion `dominant`.
    pub fn decide<R: Rng + ?Sized>(
        &mut self,
        reward: f64,
        y: &[f64; 8],
        dominant: Option<usize>,
        current: usize,
        rng: &mut R,
    ) -> Decision {
        match self {
            Policy::Learned(l) => {
                let (behaviour, utilities, td_error) = l.decide(reward, y, rng);
                Decision { behaviour, utilities, td_error }
            }
            Policy::Rules(c, seen) => {
                let coin = uniform(rng);
                Decision { behaviour: hand_crafted(c, *seen, y, dominant, current, coin), ..Decision::default() }
            }
            Policy::Uniform => Decision { behaviour: ((uniform(rng) * 3.0) as usize).min(2), ..Decision::default() },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;

    fn learner_config() -> LearnerConfig {
        LearnerConfig { gamma: 0.9, hidden: 10, learning_rate: 0.1, temperature: 0.1, init_weight: 0.1 }
    }

    #[test]
    fn the_learner_comes_to_prefer_the_rewarded_behaviour() {
        let mut rng = stream_rng(3, 0, 0);
        let mut l = Learner::new(&learner_config(), &mut rng);
        let x = [0.2, 0.0, 0.1, 0.5, 0.0, 0.0, 0.3, 0.1];
        // behaviour 2 is rewarded with +1, the others punished with −1
        let mut b = l.decide(0.0, &x, &mut rng).0;
        let mut late = [0usize; 3];
        for t in 0..6000 {
            let r = if b == 2 { 1.0 } else { -1.0 };
            b = l.decide(r, &x, &mut rng).0;
            if t >= 5000 {
                late[b] += 1;
            }
        }
        // Q'(2) → 1 and Q'(0), Q'(1) → 0.8: the utilities 10 and 8, so at T = 0.1
        // behaviour 2 has P ≈ 1/(1 + 2e^−20)
        assert!(late[2] > 990, "{late:?}");
        let u = l.utilities(&x);
        assert!(u[2] > u[0] && u[2] > u[1], "{u:?}");
    }

    /// A fixed reward table over two states the next state of which is drawn
    /// independently of the behaviour: in state A avoid earns +0.2 and the
    /// others −0.2, in state B wall-follow does. The utilities then differ by
    /// (1 − γ)·0.4 = 0.04 on the scaled outputs and by 0.4 on the paper's
    /// utilities, so at T = 0.1 the better behaviour has P = e⁴/(e⁴ + 2) ≈ 0.96
    /// in its state (with T applied to the scaled outputs it would be
    /// e^0.4/(e^0.4 + 2) ≈ 0.43).
    #[test]
    fn a_learner_on_a_fixed_reward_table_prefers_the_better_behaviour_in_each_state() {
        let mut rng = stream_rng(11, 0, 0);
        let mut l = Learner::new(&learner_config(), &mut rng);
        let states = [[0.9, 0.0, 0.1, 0.2, 0.0, 0.0, 0.8, 0.6], [0.1, 0.0, 0.5, 0.7, 0.0, 0.0, 0.1, 0.0]];
        let best = [0usize, 2];
        let mut s = 0usize;
        let mut b = l.decide(0.0, &states[s], &mut rng).0;
        let mut chosen = [[0usize; 3]; 2];
        for t in 0..40_000 {
            let r = if b == best[s] { 0.2 } else { -0.2 };
            s = usize::from(uniform(&mut rng) < 0.5);
            b = l.decide(r, &states[s], &mut rng).0;
            if t >= 30_000 {
                chosen[s][b] += 1;
            }
        }
        for k in 0..2 {
            let n: usize = chosen[k].iter().sum();
            let share = chosen[k][best[k]] as f64 / n as f64;
            assert!(share > 0.85, "state {k}: {:?}", chosen[k]);
            let u = l.utilities(&states[k]);
            let other = (0..3).filter(|&a| a != best[k]).map(|a| u[a]).fold(f64::NEG_INFINITY, f64::max);
            assert!(u[best[k]] > other, "state {k}: {u:?}");
        }
    }

    #[test]
    fn interval_and_every_step_triggers_fire_on_time() {
        let mut t = Trigger::Interval(35);
        assert_eq!(t.check(34, None, 0.0), None);
        assert_eq!(t.check(35, None, 0.0), Some(Rule::Interval));
        assert_eq!(Trigger::EveryStep.check(1, Some(2), 0.5), Some(Rule::EveryStep));
        let mut rng = stream_rng(1, 1, 1);
        let mut counts = [0usize; 3];
        for _ in 0..3000 {
            counts[Policy::Uniform.decide(0.0, &[0.0; 8], None, 0, &mut rng).behaviour] += 1;
        }
        assert!(counts.iter().all(|&c| (900..1100).contains(&c)), "{counts:?}");
    }
}
