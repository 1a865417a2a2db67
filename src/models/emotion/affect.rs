//! The emotion model of the paper's appendix (eqs 1–9) and the sensations
//! that feed it (*The Emotion System*).
//!
//! E = {happiness, sadness, fear, anger} (eq. 1); F = {hunger, pain,
//! restlessness, temperature, eating, smell, warmth, proximity} (eq. 2 and
//! L100–115). Th[b−, b+] clamps (eq. 3). At step n:
//!
//! - eq. 7 with a one-step lag (the equations are simultaneous; broken as a
//!   recurrent network does): `A_f = Σ_{e: I_e,n−1 > I_th_a} C_ef · I_e,n−1`;
//! - eqs 6 and 8 with the gains on the new input (the printed eq. 6 has
//!   H_f,n on both sides, and the prose has "attack ≫ decay" make new
//!   emotions emerge fast): `H_f,n = (1 − g)·H_f,n−1 + g·A_f` with
//!   g = attack gain when |A_f| > |H_f,n−1|, decay gain otherwise — eq. 6
//!   with α_n = 1 − g; H_f,1 = 0;
//! - eq. 5: `I_f,n = Th[0,1](C_h·H_f,n + S_f,n)`;
//! - eq. 4: `I_e,n = Th[0,1](B_e + Σ_f C_ef·I_f,n)`;
//! - eq. 9: the emotion with the highest intensity is dominant when it is
//!   ≥ I_th_s (ties go to the first in E's order), otherwise the state is
//!   neutral;
//! - reinforcement (*Emotions and Adaptive Control*): `+I_dom` for
//!   happiness, `−I_dom` for a negative emotion, 0 when neutral.

use super::config::{EmotionsConfig, SensationConfig};

/// Feeling indices.
pub const HUNGER: usize = 0;
/// Pain.
pub const PAIN: usize = 1;
/// Restlessness.
pub const RESTLESSNESS: usize = 2;
/// Temperature.
pub const TEMPERATURE: usize = 3;
/// Eating.
pub const EATING: usize = 4;
/// Smell.
pub const SMELL: usize = 5;
/// Warmth.
pub const WARMTH: usize = 6;
/// Proximity.
pub const PROXIMITY: usize = 7;

/// Emotion indices, in E's order.
pub const HAPPINESS: usize = 0;
/// Sadness.
pub const SADNESS: usize = 1;
/// Fear.
pub const FEAR: usize = 2;
/// Anger.
pub const ANGER: usize = 3;

/// The emotions' names, in E's order.
pub const EMOTIONS: [&str; 4] = ["happiness", "sadness", "fear", "anger"];

/// The emotion model's constants.
#[derive(Debug, Clone, PartialEq)]
pub struct AffectParams {
    /// B_e.
    pub bias: [f64; 4],
    /// C_ef.
    pub coupling: [[f64; 8]; 4],
    /// Whether e is positive.
    pub positive: [bool; 4],
    /// C_h.
    pub hormone: f64,
    /// Attack gain.
    pub attack: f64,
    /// Decay gain.
    pub decay: f64,
    /// I_th_a.
    pub activation: f64,
    /// I_th_s.
    pub selection: f64,
}

impl AffectParams {
    /// The constants of `[emotion.emotions]`.
    pub fn new(c: &EmotionsConfig) -> AffectParams {
        let e = [&c.happiness, &c.sadness, &c.fear, &c.anger];
        AffectParams {
            bias: e.map(|x| x.bias),
            coupling: e.map(|x| x.coupling),
            positive: e.map(|x| x.positive),
            hormone: c.hormone_coefficient,
            attack: c.attack_gain,
            decay: c.decay_gain,
            activation: c.activation_threshold,
            selection: c.selection_threshold,
        }
    }
}

/// The emotional state: hormones, feelings and emotion intensities.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Affect {
    /// H_f.
    pub hormones: [f64; 8],
    /// I_f.
    pub feelings: [f64; 8],
    /// I_e.
    pub intensities: [f64; 4],
    started: bool,
}

impl Affect {
    /// One step of eqs 7, 6/8, 5, 4 with sensations `s`.
    pub fn step(&mut self, p: &AffectParams, s: &[f64; 8]) {
        if self.started {
            for f in 0..8 {
                let mut a = 0.0;
                for e in 0..4 {
                    if self.intensities[e] > p.activation {
                        a += p.coupling[e][f] * self.intensities[e];
                    }
                }
                let h = self.hormones[f];
                let g = if a.abs() > h.abs() { p.attack } else { p.decay };
                self.hormones[f] = (1.0 - g) * h + g * a;
            }
        }
        self.started = true;
        self.evaluate(p, s);
    }

    /// Eqs 5 and 4 with the current hormones (the re-evaluation at a trigger).
    pub fn evaluate(&mut self, p: &AffectParams, s: &[f64; 8]) {
        for ((i, h), s) in self.feelings.iter_mut().zip(&self.hormones).zip(s) {
            *i = (p.hormone * h + s).clamp(0.0, 1.0);
        }
        for e in 0..4 {
            let z = p.bias[e] + p.coupling[e].iter().zip(&self.feelings).map(|(c, i)| c * i).sum::<f64>();
            self.intensities[e] = z.clamp(0.0, 1.0);
        }
    }

    /// Eq. 9: the dominant emotion, `None` when neutral.
    pub fn dominant(&self, p: &AffectParams) -> Option<usize> {
        let mut best: Option<usize> = None;
        for e in 0..4 {
            if self.intensities[e] >= p.selection && best.is_none_or(|b| self.intensities[e] > self.intensities[b]) {
                best = Some(e);
            }
        }
        best
    }

    /// The dominant emotion's intensity (0 when neutral).
    pub fn dominant_intensity(&self, p: &AffectParams) -> f64 {
        self.dominant(p).map_or(0.0, |e| self.intensities[e])
    }

    /// The reinforcement: ±I_dom by the dominant emotion's valence, 0 when neutral.
    pub fn reward(&self, p: &AffectParams) -> f64 {
        match self.dominant(p) {
            Some(e) if p.positive[e] => self.intensities[e],
            Some(e) => -self.intensities[e],
            None => 0.0,
        }
    }
}

/// What the body did last step, for the sensations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyState {
    /// Energy e ∈ [0, 1].
    pub energy: f64,
    /// The last move was undone by a collision.
    pub bump: bool,
    /// How far the robot moved last step (mm).
    pub moved: f64,
    /// Demanded speed u ∈ [0, 1] last step.
    pub demanded: f64,
    /// Energy gained last step.
    pub gained: f64,
    /// A food window is open.
    pub smell: bool,
    /// The brightest light level of the 8 sensors, in [0, 1].
    pub warmth: f64,
    /// The largest distance reading / 1023.
    pub proximity: f64,
}

/// The sensations S_f and their memory (pain, restlessness, temperature,
/// the smoothed warmth and proximity).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sensations {
    /// S_f.
    pub s: [f64; 8],
    started: bool,
}

impl Sensations {
    /// Updates S from the body:
    /// hunger = 1 − e; pain = 1 on a bump, else decay × pain; restlessness
    /// ± rate when still (moved < `still`) / moving, in [0, 1]; temperature
    /// T ← T + rate·(u − T); eating = gained / g_max; smell = window open;
    /// warmth and proximity smoothed `s ← a·s + (1 − a)·x` (the first step
    /// unsmoothed).
    pub fn update(&mut self, c: &SensationConfig, b: &BodyState, gain_max: f64, still: f64) {
        let s = &mut self.s;
        s[HUNGER] = (1.0 - b.energy).clamp(0.0, 1.0);
        s[PAIN] = if b.bump { 1.0 } else { c.pain_decay * s[PAIN] };
        let dr = if b.moved < still { c.restlessness_rate } else { -c.restlessness_rate };
        s[RESTLESSNESS] = (s[RESTLESSNESS] + dr).clamp(0.0, 1.0);
        s[TEMPERATURE] += c.temperature_rate * (b.demanded - s[TEMPERATURE]);
        s[EATING] = if gain_max > 0.0 { (b.gained / gain_max).clamp(0.0, 1.0) } else { 0.0 };
        s[SMELL] = if b.smell { 1.0 } else { 0.0 };
        let a = if self.started { c.smoothing } else { 0.0 };
        s[WARMTH] = a * s[WARMTH] + (1.0 - a) * b.warmth;
        s[PROXIMITY] = a * s[PROXIMITY] + (1.0 - a) * b.proximity;
        self.started = true;
    }
}

#[cfg(test)]
pub(crate) mod tests {
    //! The qualitative rules of *The Emotion System* (L117–123) as scenarios:
    //! any parameter set of a study file must pass them.
    use super::*;
    use crate::models::emotion::config::EmotionConstants;

    pub(crate) fn emotions_config() -> EmotionsConfig {
        EmotionsConfig {
            hormone_coefficient: 0.25,
            attack_gain: 0.5,
            decay_gain: 0.01,
            activation_threshold: 0.5,
            selection_threshold: 0.3,
            happiness: EmotionConstants {
                positive: true,
                bias: 0.5,
                coupling: [-0.6, -1.0, -0.6, 0.4, 0.6, 0.3, 0.0, 0.0],
            },
            sadness: EmotionConstants {
                positive: false,
                bias: -0.4,
                coupling: [1.0, 0.0, 0.0, 0.0, -1.0, -0.3, -0.4, 0.0],
            },
            fear: EmotionConstants { positive: false, bias: 0.0, coupling: [-0.3, 1.0, -0.3, 0.0, 0.0, 0.0, 0.0, 0.0] },
            anger: EmotionConstants { positive: false, bias: 0.0, coupling: [0.3, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0] },
        }
    }

    pub(crate) fn sensation_config() -> SensationConfig {
        SensationConfig {
            pain_decay: 0.9,
            restlessness_rate: 1.0 / 300.0,
            temperature_rate: 0.02,
            smoothing: 0.8,
            reset_restlessness_hormone: false,
            reset_restlessness: true,
        }
    }

    /// A scenario driver: a body state per step, sensations and affect.
    pub(crate) struct Scenario {
        pub p: AffectParams,
        pub c: SensationConfig,
        pub sens: Sensations,
        pub affect: Affect,
    }

    impl Scenario {
        pub(crate) fn new(p: AffectParams, c: SensationConfig) -> Scenario {
            Scenario { p, c, sens: Sensations::default(), affect: Affect::default() }
        }

        pub(crate) fn run(&mut self, b: BodyState, steps: usize) -> Option<usize> {
            for _ in 0..steps {
                self.sens.update(&self.c, &b, 0.002, 0.5);
                self.affect.step(&self.p, &self.sens.s);
            }
            self.affect.dominant(&self.p)
        }
    }

    /// Cruising at full energy, moving at full speed, no light.
    pub(crate) fn cruising(energy: f64) -> BodyState {
        BodyState { energy, moved: 5.0, demanded: 1.0, ..BodyState::default() }
    }

    /// Runs every qualitative scenario against `p`, `c`; panics with the
    /// failing one.
    pub(crate) fn assert_scenarios(p: &AffectParams, c: &SensationConfig) {
        let fresh = || Scenario::new(p.clone(), c.clone());
        // cruising at hunger 0: happy
        let mut sc = fresh();
        assert_eq!(sc.run(cruising(1.0), 500), Some(HAPPINESS), "cruising with full energy is happy");
        assert!(sc.affect.intensities[HAPPINESS] > 0.8, "{:?}", sc.affect.intensities);
        assert!(sc.affect.reward(p) > 0.8);
        // a bump gives fear, even under the happy hormones, and it passes
        let bump = BodyState { bump: true, moved: 0.0, demanded: 1.0, energy: 1.0, ..BodyState::default() };
        assert_eq!(sc.run(bump, 1), Some(FEAR), "a bump gives fear: {:?}", sc.affect.intensities);
        assert!(sc.affect.reward(p) < -0.5);
        assert_eq!(sc.run(cruising(1.0), 200), Some(HAPPINESS), "fear passes when cruising again");
        // standing still gives anger after a while
        let still = BodyState { energy: 1.0, ..BodyState::default() };
        let mut sc = fresh();
        sc.run(cruising(1.0), 300);
        let mut angry_after = None;
        for t in 1..=600 {
            if sc.run(still, 1) == Some(ANGER) {
                angry_after = Some(t);
                break;
            }
        }
        let t = angry_after.expect("standing still gives anger");
        assert!((20..=400).contains(&t), "anger after {t} steps");
        // very low energy, no light, not eating: sad
        let mut sc = fresh();
        assert_eq!(sc.run(cruising(0.05), 400), Some(SADNESS), "{:?}", sc.affect.intensities);
        // eating (with the smell of food) makes a hungry robot happy
        let eating = BodyState { energy: 0.3, gained: 0.0018, smell: true, warmth: 0.8, ..BodyState::default() };
        let mut sc = fresh();
        sc.run(cruising(0.3), 300);
        assert_eq!(sc.run(eating, 50), Some(HAPPINESS), "eating gives happiness: {:?}", sc.affect.intensities);
        // sadness is less when light is seen: light appearing lowers it
        let mut sc = fresh();
        sc.run(cruising(0.1), 400);
        let dark = sc.affect.intensities[SADNESS];
        sc.run(BodyState { warmth: 1.0, ..cruising(0.1) }, 100);
        assert!(sc.affect.intensities[SADNESS] < dark - 0.1, "light lowers sadness");
        // a hungry robot is less fearful of a bump
        let mut full = fresh();
        let mut hungry = fresh();
        full.run(cruising(1.0), 100);
        hungry.run(cruising(0.5), 100);
        full.run(bump, 1);
        hungry.run(BodyState { energy: 0.5, ..bump }, 1);
        assert!(hungry.affect.intensities[FEAR] < full.affect.intensities[FEAR]);
    }

    #[test]
    fn the_proposed_constants_pass_the_qualitative_scenarios() {
        assert_scenarios(&AffectParams::new(&emotions_config()), &sensation_config());
    }

    #[test]
    fn hormones_attack_fast_and_decay_slowly() {
        let p = AffectParams::new(&emotions_config());
        let mut a = Affect::default();
        let mut s = [0.0; 8];
        s[PAIN] = 1.0;
        a.step(&p, &s);
        assert_eq!(a.hormones, [0.0; 8], "H = 0 at the first step (eq. 6)");
        a.step(&p, &s);
        // fear = 1.0 > I_th_a: A_pain = C_fear,pain · 1 = 1, attack 0.5
        assert!((a.hormones[PAIN] - 0.5).abs() < 1e-12, "{:?}", a.hormones);
        let fear_before = a.intensities[FEAR];
        assert_eq!(fear_before, 1.0);
        // once the pain is gone fear falls below the threshold and the hormone decays at 1 %
        let s0 = [0.0; 8];
        a.step(&p, &s0);
        let h = a.hormones[PAIN];
        a.step(&p, &s0);
        assert!(a.hormones[PAIN] > 0.0);
        assert!(h - a.hormones[PAIN] <= 0.5 * h, "slow decay");
        assert_eq!(Affect::default().dominant(&p), None, "all zero is neutral");
        assert_eq!(Affect::default().reward(&p), 0.0);
    }

    #[test]
    fn ties_go_to_the_first_emotion_and_thresholds_are_inclusive() {
        let p = AffectParams::new(&emotions_config());
        let a = Affect { intensities: [0.3, 0.3, 0.1, 0.0], ..Affect::default() };
        assert_eq!(a.dominant(&p), Some(HAPPINESS));
        let b = Affect { intensities: [0.29, 0.299, 0.1, 0.0], ..Affect::default() };
        assert_eq!(b.dominant(&p), None);
        let c = Affect { intensities: [0.2, 0.6, 0.7, 0.0], ..Affect::default() };
        assert_eq!(c.dominant(&p), Some(FEAR));
        assert!((c.reward(&p) + 0.7).abs() < 1e-12);
    }
}
