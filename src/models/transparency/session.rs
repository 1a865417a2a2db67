//! One teaching session (section 4.1): the robot tries to guess the
//! participant's code, the participant rates every attempt, the robot learns
//! and expresses emotions, until the code is found or `max_attempts` is
//! reached.
//!
//! Attempt t:
//! 1. the robot points a₁ in ∅ and a₂ in {a₁} ([`Decoder::choose`]); each
//!    pointing elicits a pointing emotion, expressed when the condition shows
//!    pointing emotions (C2);
//! 2. the participant sees what the robot did with their previous feedback
//!    and may switch strategy ([`switch_evidence`], [`draws_switch`]; one
//!    uniform draw whenever a previous feedback exists and they have not
//!    switched yet);
//! 3. they rate the guess ([`Rewarder::feedback`]) after the display of the
//!    emotions expressed since their previous feedback (its feedback emotion
//!    and this attempt's pointing emotions);
//! 4. the robot learns (eqs 6–7) and elicits the feedback emotion of table 2,
//!    expressed when the condition shows feedback emotions (C1 and C2);
//! 5. a guess with both balls right ends the session. It is rated like every
//!    other attempt: every participant of the paper has a mean reward, so
//!    even a code found at the first attempt was rated; the paper's missing
//!    "final reward" (section 5.2) is a reward after the learning is over,
//!    which the session does not have.

use rand::Rng;

use super::decoder::{correct_balls, next_state, Decoder, DecoderParams, ROOT};
use crate::sim::emotions::{feedback_emotion, Emotion, Family, Thresholds};
use super::participant::{display, draws_switch, switch_evidence, wrong_ball, Rewarder, Traits};
use crate::models::transparency::config::{ConditionConfig, Population, RobotConfig};

/// What does not change within a session.
#[derive(Debug, Clone, Copy)]
pub struct SessionContext<'a> {
    /// `[transparency.robot]`.
    pub robot: &'a RobotConfig,
    /// The emotion thresholds.
    pub thresholds: Thresholds,
    /// The learner's parameters.
    pub decoder: DecoderParams,
    /// What the robot expresses in the participant's condition.
    pub shows: ConditionConfig,
    /// `[transparency.population]`.
    pub population: &'a Population,
}

/// One attempt of a session.
#[derive(Debug, Clone, PartialEq)]
pub struct Attempt {
    /// Ball pointed first.
    pub first: usize,
    /// Ball pointed second.
    pub second: usize,
    /// The guess (a terminal state).
    pub guess: usize,
    /// Right balls of the guess.
    pub correct: u8,
    /// The participant's feedback.
    pub reward: i64,
    /// Whether the participant had switched strategy when rating it.
    pub after_switch: bool,
    /// Pointing emotions elicited at the two pointings (expressed in C2 only).
    pub pointing: [Emotion; 2],
    /// Feedback emotion elicited by the feedback (`None`: indifference).
    pub feedback: Option<Emotion>,
    /// The emotions expressed, in order: pointing emotions (if shown), then
    /// the feedback emotion (if shown and not indifference).
    pub expressed: Vec<Emotion>,
}

/// A whole session.
#[derive(Debug, Clone, PartialEq)]
pub struct Session {
    /// The attempts, in order.
    pub attempts: Vec<Attempt>,
    /// Whether the robot found the code.
    pub solved: bool,
    /// The attempt at which the participant switched strategy, if they did.
    pub switched_at: Option<usize>,
}

impl Session {
    /// Mean feedback over the attempts (0 for none; a session always has one).
    pub fn mean_reward(&self) -> f64 {
        crate::sim::policy_metrics::mean(self.attempts.iter().map(|a| a.reward as f64))
    }
}

/// Runs a session with a fresh decoder (its Q initialisation, the robot's
/// exploration, the participant's feedback noise and switches all come from
/// `rng`).
pub fn run_session<R: Rng + ?Sized>(ctx: &SessionContext<'_>, traits: &Traits, rng: &mut R) -> Session {
    let robot = ctx.robot;
    let th = &ctx.thresholds;
    let rewarder = Rewarder { population: ctx.population, range: robot.reward_range };
    let max_reward = robot.reward_range[1];
    let mut decoder = Decoder::new(ctx.decoder, robot.q_init_scale, rng);
    let mut attempts: Vec<Attempt> = Vec::with_capacity(robot.max_attempts);
    let mut last_feedback_shown: Option<Emotion> = None;
    let mut previous_reward = 0i64;
    let mut switched_at = None;
    let mut solved = false;
    for t in 0..robot.max_attempts {
        let first = decoder.choose(ROOT, rng);
        let e1 = decoder.pointing_emotion(ROOT, first, th);
        let s1 = next_state(ROOT, first).unwrap_or(ROOT);
        let second = decoder.choose(s1, rng);
        let e2 = decoder.pointing_emotion(s1, second, th);
        let guess = next_state(s1, second).unwrap_or(s1);
        let correct = correct_balls(guess, traits.code);

        let mut seen: Vec<Emotion> = Vec::with_capacity(3);
        seen.extend(last_feedback_shown);
        if ctx.shows.pointing_emotions {
            seen.push(e1);
            seen.push(e2);
        }
        if switched_at.is_none() {
            if let Some(prev) = attempts.last() {
                let wrong_hopes = if ctx.shows.pointing_emotions {
                    usize::from(e1.family == Family::Hope && wrong_ball(traits.code, &[], first))
                        + usize::from(e2.family == Family::Hope && wrong_ball(traits.code, &[first], second))
                } else {
                    0
                };
                let evidence = switch_evidence(
                    prev.reward,
                    max_reward,
                    prev.correct < 2,
                    prev.guess == guess,
                    wrong_hopes,
                    &ctx.population.switching,
                );
                if draws_switch(rng, traits.propensity, evidence) {
                    switched_at = Some(t);
                }
            }
        }
        let d = display(&seen, &ctx.population.empathy);
        let reward = rewarder.feedback(traits, switched_at.is_some(), correct, d, rng);
        decoder.learn(guess, reward as f64);
        let feedback = feedback_emotion(reward as f64, previous_reward as f64, th);
        previous_reward = reward;
        let mut expressed = Vec::with_capacity(3);
        if ctx.shows.pointing_emotions {
            expressed.push(e1);
            expressed.push(e2);
        }
        last_feedback_shown = if ctx.shows.feedback_emotions { feedback } else { None };
        expressed.extend(last_feedback_shown);
        attempts.push(Attempt {
            first,
            second,
            guess,
            correct,
            reward,
            after_switch: switched_at.is_some(),
            pointing: [e1, e2],
            feedback,
            expressed,
        });
        if correct >= 2 {
            solved = true;
            break;
        }
    }
    Session { attempts, solved, switched_at }
}
