//! The virtual participant of the transparency study: traits, the secret
//! code, the feedback they give and the switch of strategy.
//!
//! Traits (drawn once per participant from `[transparency.population]`, in
//! this order, from the traits stream):
//! - latent empathic concern EC ~ N(mean, sd²) on the EC item scale, and its
//!   position u = (EC − min) / (max − min) clamped to [0, 1];
//! - response style (acquiescence, extremity; [`ResponseStyle::draw`]);
//! - positivity bias b ~ N(positivity_mean, positivity_sd²);
//! - avoidance of the extremes v ~ Beta(mean, concentration);
//! - switching propensity λ ~ LogNormal(ln median, log_sd²);
//! - the secret code: with probability `code_repeat_share` two balls of one
//!   colour (uniform), otherwise two of the three colours (uniform pair);
//! - age from [`AgeModel`] (a truncated log-normal excess over the minimum
//!   with the declared mean and sd), in whole years; gender ~
//!   Bernoulli(male_share); experience with robots ~
//!   Bernoulli(robot_experience_share); latent fear of machines ~ N(mean, sd²).
//!
//! Feedback for a guess with c right balls, before the switch:
//! r* = grade(c) + b + gain · u · d + ε, ε ~ N(0, noise²), where d is the
//! emotional display just seen ([`display`]); after the switch
//! r* = grade(c) + retained_bias · b + ε, with grade(c) the entry c of
//! `rewarding.grade`. r = round(r*) clamped to the feedback range, and an
//! extreme value is moved one step inwards with probability v.

use rand::{Rng, RngExt};
use rand_distr::{Beta, Distribution};

use super::decoder::{state_of, COLOURS, STATES};
use crate::sim::emotions::{Emotion, Family};
use crate::models::transparency::config::{Empathy, Population, Switching};
use crate::sim::likert::{ResponseStyle, Scale};
use crate::sim::random::{bernoulli, beta_mean_concentration, lognormal_median, normal, uniform};
use crate::sim::SimError;
use crate::stats::distributions::normal_cdf;

/// The population with its Beta distribution built.
#[derive(Debug, Clone)]
pub struct PopulationModel {
    /// The declared population.
    pub config: Population,
    /// The fitted age distribution.
    pub age: AgeModel,
    avoidance: Beta<f64>,
}

impl PopulationModel {
    /// Builds the distributions of `config` (validated by the study file).
    pub fn new(config: &Population) -> Result<Self, SimError> {
        let r = &config.rewarding;
        let avoidance = beta_mean_concentration(r.avoidance_mean, r.avoidance_concentration).ok_or_else(|| {
            SimError::Parameter {
                field: "transparency.population.rewarding.avoidance_mean".into(),
                message: format!(
                    "no Beta distribution with mean {} and concentration {}",
                    r.avoidance_mean, r.avoidance_concentration
                ),
            }
        })?;
        let d = &config.demographics;
        let age = AgeModel::fit(d.age_mean, d.age_sd, d.age_min, d.age_max).ok_or_else(|| SimError::Parameter {
            field: "transparency.population.demographics.age_sd".into(),
            message: format!(
                "no right-skewed age distribution on [{}, {}] has mean {} and sd {}",
                d.age_min, d.age_max, d.age_mean, d.age_sd
            ),
        })?;
        Ok(PopulationModel { config: config.clone(), age, avoidance })
    }
}

/// One participant's traits.
#[derive(Debug, Clone, PartialEq)]
pub struct Traits {
    /// Latent empathic concern (EC scale points).
    pub empathic_concern: f64,
    /// Its position on the EC scale, in [0, 1].
    pub empathy_share: f64,
    /// Questionnaire response style.
    pub style: ResponseStyle,
    /// Positivity bias of the feedback (feedback points).
    pub positivity: f64,
    /// P(an extreme feedback is moved one step inwards).
    pub avoidance: f64,
    /// Switching propensity λ.
    pub propensity: f64,
    /// The secret code (a terminal state of the decoder).
    pub code: usize,
    /// Age in years.
    pub age: u32,
    /// Gender: true for men.
    pub male: bool,
    /// Previous experience with robots.
    pub robot_experience: bool,
    /// Latent fear that machines get out of control (scale points).
    pub fear_of_machines: f64,
}

impl Traits {
    /// Draws a participant (see the module docs); `ec_scale` is the scale of
    /// the EC items.
    pub fn draw<R: Rng + ?Sized>(pop: &PopulationModel, ec_scale: Scale, rng: &mut R) -> Self {
        let c = &pop.config;
        let empathic_concern = normal(rng, c.empathic_concern.mean, c.empathic_concern.sd);
        let width = (ec_scale.max - ec_scale.min) as f64;
        let empathy_share =
            if width > 0.0 { ((empathic_concern - ec_scale.min as f64) / width).clamp(0.0, 1.0) } else { 0.5 };
        let rs = &c.response_style;
        let style = ResponseStyle::draw(rng, rs.acquiescence_sd, rs.extremity_mean, rs.extremity_sd);
        let r = &c.rewarding;
        let positivity = normal(rng, r.positivity_mean, r.positivity_sd);
        let avoidance = pop.avoidance.sample(rng);
        let s = &c.switching;
        let propensity = lognormal_median(rng, s.propensity_median, s.propensity_log_sd);
        let code = draw_code(rng, c.code_repeat_share);
        let d = &c.demographics;
        let age = pop.age.draw(rng);
        let male = bernoulli(rng, d.male_share);
        let robot_experience = bernoulli(rng, d.robot_experience_share);
        let fear_of_machines = normal(rng, d.fear_of_machines.mean, d.fear_of_machines.sd);
        Traits {
            empathic_concern,
            empathy_share,
            style,
            positivity,
            avoidance,
            propensity,
            code,
            age,
            male,
            robot_experience,
            fear_of_machines,
        }
    }
}

/// A secret code: two balls of one colour with probability `repeat_share`,
/// otherwise one of the three pairs of different colours.
pub fn draw_code<R: Rng + ?Sized>(rng: &mut R, repeat_share: f64) -> usize {
    let mut counts = [0u8; COLOURS];
    if bernoulli(rng, repeat_share) {
        counts[rng.random_range(0..COLOURS)] = 2;
    } else {
        let left_out = rng.random_range(0..COLOURS);
        for (i, c) in counts.iter_mut().enumerate() {
            *c = u8::from(i != left_out);
        }
    }
    // Every such count vector is one of the ten states.
    state_of(counts).unwrap_or(0)
}

/// The age distribution: `min` plus a log-normal excess X = exp(μ + σZ)
/// truncated at `max − min`, with μ and σ fitted so that the truncated
/// excess has the declared mean − min and sd. A sample bounded below at 18
/// with mean 28 and sd 9 is right-skewed (a normal truncated at 18 cannot
/// have that mean and sd); for 18–60 the fit is μ = 2.03, σ = 1.13.
///
/// Moments of the truncated excess (c = max − min; Johnson, Kotz &
/// Balakrishnan, *Continuous Univariate Distributions* 1, 2nd ed., §14.5):
/// E[X^k | X ≤ c] = exp(kμ + k²σ²/2) · Φ((ln c − μ − kσ²)/σ) / Φ((ln c − μ)/σ).
/// For a given σ the mean increases with μ, and with the mean held the sd
/// increases with σ: both are found by bisection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgeModel {
    /// Youngest age.
    pub min: f64,
    /// Oldest age.
    pub max: f64,
    /// μ of the log excess.
    pub mu: f64,
    /// σ of the log excess.
    pub sigma: f64,
}

impl AgeModel {
    /// Fits μ and σ; `None` when no truncated log-normal on (0, max − min]
    /// has that mean and sd (e.g. mean ≤ min, or an sd too large for the range).
    pub fn fit(mean: f64, sd: f64, min: f64, max: f64) -> Option<Self> {
        let (m, c) = (mean - min, max - min);
        if !(m > 0.0 && m < c && sd > 0.0 && c.is_finite() && sd.is_finite()) {
            return None;
        }
        let lc = c.ln();
        let moment = |mu: f64, s: f64, k: f64| {
            let den = normal_cdf((lc - mu) / s);
            (k * mu + 0.5 * k * k * s * s).exp() * normal_cdf((lc - mu - k * s * s) / s) / den
        };
        let mu_for = |s: f64| {
            let (mut lo, mut hi) = (m.ln() - 10.0 * (1.0 + s * s), lc + 3.0 * s);
            if moment(hi, s, 1.0) < m || moment(hi, s, 1.0).is_nan() {
                return None;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if moment(mid, s, 1.0) < m {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Some(0.5 * (lo + hi))
        };
        let sd_for = |s: f64| mu_for(s).map(|mu| (moment(mu, s, 2.0) - m * m).max(0.0).sqrt());
        let (mut lo, mut hi) = (1e-4, 4.0);
        let top = sd_for(hi)?;
        if top < sd || top.is_nan() || sd_for(lo)? > sd {
            return None;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if sd_for(mid)? < sd {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let sigma = 0.5 * (lo + hi);
        let mu = mu_for(sigma)?;
        (mu.is_finite() && sigma.is_finite()).then_some(AgeModel { min, max, mu, sigma })
    }

    /// An age in whole years: excesses above `max − min` are redrawn (at most
    /// 1000 draws, then the last one is clamped).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> u32 {
        let mut x = self.min;
        for _ in 0..1000 {
            x = self.min + normal(rng, self.mu, self.sigma).exp();
            if x <= self.max {
                break;
            }
        }
        let x = x.clamp(self.min, self.max.max(self.min)).round();
        if x.is_finite() && x >= 0.0 {
            x as u32
        } else {
            0
        }
    }
}

/// The emotional display d of a set of expressed emotions: Σ family weight ×
/// intensity weight (see [`Empathy`]).
pub fn display(emotions: &[Emotion], e: &Empathy) -> f64 {
    emotions
        .iter()
        .map(|em| {
            let w = match em.family {
                Family::Fear => e.fear,
                Family::Hope => e.hope,
                Family::Sadness => e.sadness,
                Family::Joy => e.joy,
            };
            w * e.intensity[em.intensity.index()]
        })
        .sum()
}

/// Whether pointing `ball` after `pointed` (the balls pointed before it in
/// the attempt) points a ball that is not (or no longer) in `code`.
pub fn wrong_ball(code: usize, pointed: &[usize], ball: usize) -> bool {
    let have = STATES.get(code).and_then(|c| c.get(ball)).map_or(0, |&k| usize::from(k));
    let used = pointed.iter().filter(|&&b| b == ball).count();
    used >= have
}

/// The evidence that a positive feedback misled the robot (see
/// [`Switching`]): 0 unless the previous feedback `prev_reward` was positive
/// and for a wrong guess; otherwise `(prev_reward / max_reward) · (repeat ·
/// [repeated] + hope · wrong_hopes)`.
pub fn switch_evidence(
    prev_reward: i64,
    max_reward: i64,
    prev_wrong: bool,
    repeated: bool,
    wrong_hopes: usize,
    s: &Switching,
) -> f64 {
    if prev_reward <= 0 || !prev_wrong || max_reward <= 0 {
        return 0.0;
    }
    let seen = if repeated { s.repeat_evidence } else { 0.0 } + s.hope_evidence * wrong_hopes as f64;
    prev_reward as f64 / max_reward as f64 * seen
}

/// Draws whether the participant switches on evidence `e` with propensity
/// λ: P = 1 − exp(−λ e) (one uniform draw, also when e = 0).
pub fn draws_switch<R: Rng + ?Sized>(rng: &mut R, propensity: f64, evidence: f64) -> bool {
    let p = 1.0 - (-(propensity * evidence).max(0.0)).exp();
    uniform(rng) < p
}

/// The feedback-giving rule of the module docs.
#[derive(Debug, Clone, Copy)]
pub struct Rewarder<'a> {
    /// `[transparency.population]`.
    pub population: &'a Population,
    /// The feedback range.
    pub range: [i64; 2],
}

impl Rewarder<'_> {
    /// The latent feedback r* (before noise, rounding and avoidance) for a
    /// guess with `correct` right balls after display `d`.
    pub fn latent(&self, traits: &Traits, switched: bool, correct: u8, d: f64) -> f64 {
        let p = self.population;
        let grade = p.rewarding.grade[usize::from(correct).min(2)];
        if switched {
            grade + p.switching.retained_bias * traits.positivity
        } else {
            grade + traits.positivity + p.empathy.gain * traits.empathy_share * d
        }
    }

    /// The integer feedback (one normal and at most one uniform draw).
    pub fn feedback<R: Rng + ?Sized>(&self, traits: &Traits, switched: bool, correct: u8, d: f64, rng: &mut R) -> i64 {
        let x = self.latent(traits, switched, correct, d) + normal(rng, 0.0, self.population.rewarding.noise);
        self.discretise(x, traits.avoidance, rng)
    }

    /// round(x) clamped to the range; an extreme moved one step inwards with
    /// probability `avoidance` (one uniform draw when the value is extreme).
    pub fn discretise<R: Rng + ?Sized>(&self, x: f64, avoidance: f64, rng: &mut R) -> i64 {
        let [lo, hi] = self.range;
        let r = if x.is_finite() { (x.round().clamp(lo as f64, hi as f64)) as i64 } else { 0 };
        if (r == hi || r == lo) && hi - lo >= 2 && bernoulli(rng, avoidance) {
            if r == hi {
                hi - 1
            } else {
                lo + 1
            }
        } else {
            r
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;
    use crate::models::transparency::decoder::is_terminal;

    #[test]
    fn codes_are_terminal_states_and_repeat_as_declared() {
        let mut rng = stream_rng(3, 0, 0);
        let mut repeats = 0;
        for _ in 0..3000 {
            let c = draw_code(&mut rng, 0.3);
            assert!(is_terminal(c));
            repeats += usize::from(STATES[c].contains(&2));
        }
        assert!((repeats as f64 / 3000.0 - 0.3).abs() < 0.03, "{repeats}");
    }

    #[test]
    fn age_model_fits_the_declared_moments() {
        let m = AgeModel::fit(28.0, 9.0, 18.0, 60.0).expect("a fit");
        assert!((m.mu - 2.0295).abs() < 1e-3 && (m.sigma - 1.1315).abs() < 1e-3, "{m:?}");
        let mut rng = stream_rng(4, 0, 0);
        let ages: Vec<f64> = (0..20000).map(|_| f64::from(m.draw(&mut rng))).collect();
        assert!(ages.iter().all(|a| (18.0..=60.0).contains(a)));
        let mean = ages.iter().sum::<f64>() / ages.len() as f64;
        let sd = (ages.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / (ages.len() - 1) as f64).sqrt();
        assert!((mean - 28.0).abs() < 0.2 && (sd - 9.0).abs() < 0.2, "{mean} {sd}");
        assert!(AgeModel::fit(17.0, 9.0, 18.0, 60.0).is_none());
        assert!(AgeModel::fit(28.0, 40.0, 18.0, 60.0).is_none());
    }

    #[test]
    fn wrong_balls_respect_multiplicity() {
        let code = state_of([2, 0, 0]).unwrap_or(0);
        assert!(!wrong_ball(code, &[], 0));
        assert!(!wrong_ball(code, &[0], 0));
        assert!(wrong_ball(code, &[], 1));
        let code = state_of([1, 1, 0]).unwrap_or(0);
        assert!(wrong_ball(code, &[0], 0));
        assert!(!wrong_ball(code, &[0], 1));
    }
}
