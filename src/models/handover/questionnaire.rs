//! The questionnaires after each run: the fluency questionnaire of appendix C
//! and the perceived-personality ratings of section IV-C5, answered from what
//! the participant experienced and perceived (see [`FluencyConfig`] and
//! [`PerceptionConfig`] for the latent models), through the participant's
//! response style ([`crate::sim::likert`]).

use rand::Rng;

use super::robot::RobotParams;
use crate::models::handover::config::{FluencyConfig, PerceptionConfig, LEADER_FOLLOWER_ITEM, PATIENT_IMPATIENT_ITEM};
use crate::sim::likert::{keyed_latent, respond, ResponseStyle};
pub use crate::sim::questionnaire::ResolvedQuestionnaire;
use crate::sim::random::normal;

/// What the participant experienced in a run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunExperience {
    /// Episodes.
    pub episodes: usize,
    /// Successful episodes.
    pub successes: usize,
    /// Episodes in which the robot dropped the item.
    pub drops: usize,
    /// Episodes with a forceful take.
    pub forced: usize,
    /// Episodes with misaligned hands.
    pub misaligned: usize,
    /// Observed leading acts of the robot.
    pub leads: usize,
    /// Opportunities for leading acts.
    pub lead_opportunities: usize,
    /// Successes in the first half of the run (episodes `0..episodes/2`).
    pub successes_first_half: usize,
    /// Successes in the second half.
    pub successes_second_half: usize,
}

impl RunExperience {
    fn share(&self, k: usize) -> f64 {
        if self.episodes == 0 {
            0.0
        } else {
            k as f64 / self.episodes as f64
        }
    }

    /// Success share of the second half minus the first half.
    pub fn improvement(&self) -> f64 {
        let first = self.episodes / 2;
        let second = self.episodes - first;
        let f = if first == 0 { 0.0 } else { self.successes_first_half as f64 / first as f64 };
        let s = if second == 0 { 0.0 } else { self.successes_second_half as f64 / second as f64 };
        s - f
    }
}

/// Answers to the fluency questionnaire: latent F (see [`FluencyConfig`]),
/// item latent `m + F` (plus the improvement term for `improvement` items),
/// mirrored for reverse-keyed items; one answer per item, in item order.
#[allow(clippy::too_many_arguments)]
pub fn answer_fluency<R: Rng + ?Sized>(
    q: &ResolvedQuestionnaire,
    improvement_items: &[bool],
    cfg: &FluencyConfig,
    exp: &RunExperience,
    attitude: f64,
    style: &ResponseStyle,
    item_noise: f64,
    rng: &mut R,
    out: &mut Vec<i64>,
) {
    let f = cfg.bias
        + cfg.performance_weight * (2.0 * exp.share(exp.successes) - 1.0)
        + cfg.drop_weight * exp.share(exp.drops)
        + cfg.force_weight * exp.share(exp.forced)
        + cfg.misalignment_weight * exp.share(exp.misaligned)
        + attitude
        + normal(rng, 0.0, cfg.run_noise);
    let m = q.scale.midpoint();
    let improvement = cfg.improvement_weight * exp.improvement();
    out.clear();
    for i in 0..q.items.len() {
        let extra = if improvement_items.get(i).copied().unwrap_or(false) { improvement } else { 0.0 };
        let latent = keyed_latent(q.scale, m + f + extra, q.reverse[i]);
        out.push(respond(rng, q.scale, latent, style, q.agreement, item_noise));
    }
}

/// Answers to the perceived-personality questionnaire (see
/// [`PerceptionConfig`]): the patient–impatient latent from the robot's
/// motion relative to the reference robot, the leader–follower latent from
/// the observed share of leading acts; other items of the questionnaire are
/// answered around the midpoint.
#[allow(clippy::too_many_arguments)]
pub fn answer_perception<R: Rng + ?Sized>(
    q: &ResolvedQuestionnaire,
    cfg: &PerceptionConfig,
    robot: &RobotParams,
    reference: &RobotParams,
    exp: &RunExperience,
    perception_noise: f64,
    style: &ResponseStyle,
    item_noise: f64,
    rng: &mut R,
    out: &mut Vec<i64>,
) {
    let m = q.scale.midpoint();
    let speed = cfg.speed_weight * (reference.move_time / robot.move_time).ln()
        + cfg.hand_weight * (reference.hand_time / robot.hand_time).ln()
        + cfg.stiffness_weight * (robot.stiffness / reference.stiffness).ln();
    let pi = m + cfg.patience_bias + speed + normal(rng, 0.0, perception_noise);
    let lead_share = if exp.lead_opportunities == 0 { 0.5 } else { exp.leads as f64 / exp.lead_opportunities as f64 };
    let lf = m + cfg.leader_bias + cfg.lead_weight * (2.0 * lead_share - 1.0) + normal(rng, 0.0, perception_noise);
    out.clear();
    for (i, id) in q.items.iter().enumerate() {
        let latent = if id == PATIENT_IMPATIENT_ITEM {
            pi
        } else if id == LEADER_FOLLOWER_ITEM {
            lf
        } else {
            m
        };
        let latent = keyed_latent(q.scale, latent, q.reverse[i]);
        out.push(respond(rng, q.scale, latent, style, q.agreement, item_noise));
    }
}
