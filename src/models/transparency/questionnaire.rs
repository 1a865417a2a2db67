//! The questionnaires of section 4.2, answered through the participant's
//! response style ([`crate::sim::likert`]):
//!
//! - before the session: the seven IRI Empathic Concern items from the latent
//!   empathic concern (reverse-keyed items from its mirror,
//!   [`keyed_latent`]) and the fear-of-machines item from its latent;
//! - after it: the three transparency items from what the participant saw
//!   ([`SessionView`], latent models of [`AnswerModel`]).

use rand::Rng;

use crate::sim::emotions::Family;
use super::session::Session;
use crate::models::transparency::config::AnswerModel;
use crate::sim::questionnaire::ResolvedQuestionnaire;
use crate::sim::likert::{keyed_latent, respond, ResponseStyle};
use crate::sim::random::normal;

/// What a participant saw of a session, the inputs of the post-questionnaire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SessionView {
    /// The robot found the code.
    pub solved: bool,
    /// Attempts made.
    pub attempts: usize,
    /// Share of the robot's next guesses that responded sensibly to the
    /// feedback: after a negative feedback the guess changed, after a
    /// positive one it kept at least as many right balls (feedbacks of 0 and
    /// the last feedback are not counted; ½ when nothing counted).
    pub contingency: f64,
    /// Share of hope among the pointing emotions shown in the second half of
    /// the session minus that share in the first half (0 when no pointing
    /// emotion was shown or the session had one attempt).
    pub progress: f64,
    /// Share of hope among the pointing emotions shown in the second half
    /// (the whole session if it had one attempt; ½ when none was shown).
    pub late_confidence: f64,
    /// Emotions shown per attempt.
    pub expressed_per_attempt: f64,
}

impl SessionView {
    /// Summarises `session` (see the field docs).
    pub fn new(session: &Session) -> Self {
        let a = &session.attempts;
        let n = a.len();
        let (mut sensible, mut counted) = (0usize, 0usize);
        for w in a.windows(2) {
            let (prev, next) = (&w[0], &w[1]);
            if prev.reward < 0 {
                counted += 1;
                sensible += usize::from(next.guess != prev.guess);
            } else if prev.reward > 0 {
                counted += 1;
                sensible += usize::from(next.correct >= prev.correct);
            }
        }
        let contingency = if counted == 0 { 0.5 } else { sensible as f64 / counted as f64 };
        let hope_share = |part: &[super::session::Attempt]| {
            let (mut hope, mut shown) = (0usize, 0usize);
            for e in part.iter().flat_map(|x| x.expressed.iter()).filter(|e| e.is_pointing()) {
                shown += 1;
                hope += usize::from(e.family == Family::Hope);
            }
            if shown == 0 {
                None
            } else {
                Some(hope as f64 / shown as f64)
            }
        };
        let (progress, late_confidence) = if n >= 2 {
            let (first, second) = a.split_at(n / 2);
            match (hope_share(first), hope_share(second)) {
                (Some(f), Some(s)) => (s - f, s),
                _ => (0.0, 0.5),
            }
        } else {
            (0.0, hope_share(a).unwrap_or(0.5))
        };
        let shown: usize = a.iter().map(|x| x.expressed.len()).sum();
        let expressed_per_attempt = if n == 0 { 0.0 } else { shown as f64 / n as f64 };
        SessionView {
            solved: session.solved,
            attempts: n,
            contingency,
            progress,
            late_confidence,
            expressed_per_attempt,
        }
    }

    /// The latent answer of [`AnswerModel`] without its noise, in scale
    /// points from the midpoint; the length term is (attempts − 1) /
    /// (max_attempts − 1), 0 when max_attempts = 1.
    pub fn latent(&self, m: &AnswerModel, max_attempts: usize) -> f64 {
        let length =
            if max_attempts > 1 { self.attempts.saturating_sub(1) as f64 / (max_attempts - 1) as f64 } else { 0.0 };
        m.bias
            + m.solved * if self.solved { 1.0 } else { 0.0 }
            + m.contingency * (2.0 * self.contingency - 1.0)
            + m.progress * self.progress
            + m.confidence * (self.late_confidence - 0.5)
            - m.length * length
            + m.expressiveness * self.expressed_per_attempt
    }
}

/// The answer to the single item of `q` for latent `m + latent + N(0,
/// noise²)` (m the scale midpoint), through the response style.
pub fn answer_single<R: Rng + ?Sized>(
    q: &ResolvedQuestionnaire,
    latent: f64,
    noise: f64,
    style: &ResponseStyle,
    item_noise: f64,
    rng: &mut R,
) -> i64 {
    let x = q.scale.midpoint() + latent + normal(rng, 0.0, noise);
    let reverse = q.reverse.first().copied().unwrap_or(false);
    respond(rng, q.scale, keyed_latent(q.scale, x, reverse), style, q.agreement, item_noise)
}

/// Raw answers to every item of `q` for the latent level `level` (scale
/// points) of what it measures; reverse-keyed items are answered from the
/// mirrored latent, so their raw answers are reversed.
pub fn answer_scale<R: Rng + ?Sized>(
    q: &ResolvedQuestionnaire,
    level: f64,
    style: &ResponseStyle,
    item_noise: f64,
    rng: &mut R,
    out: &mut Vec<i64>,
) {
    out.clear();
    for &reverse in &q.reverse {
        out.push(respond(rng, q.scale, keyed_latent(q.scale, level, reverse), style, q.agreement, item_noise));
    }
}
