//! The reference agent: the same Q-learner with the environment's reward
//! alone (ρ, goal, disaster), no teacher and no clock — the paper's
//! "standard Q-Learning agent" whose "vast number of trials" it expects to
//! make interactive training impractical (§Initial Observations).
//!
//! Seed r runs `reference_episodes` episodes from S0 on stream
//! `(seed, r, REFERENCE_STREAM)`; after each episode the greedy policy
//! (ties: the first legal action) is rolled out from S0 to see whether it
//! reaches the goal within 2 × the optimum.

use super::learner::QTable;
use super::rows::ReferenceRow;
use super::world::Outcome;
use super::KitchenStudy;
use crate::sim::engine::stream_rng;

/// The stream id of the reference agent (distinct from the teachers' 0 and
/// the engine's traits and allocation streams).
pub const REFERENCE_STREAM: u64 = u64::MAX - 16;

/// The rows of reference seed `r` of a study seeded with `seed`.
pub fn run_reference(study: &KitchenStudy, seed: u64, r: usize) -> Vec<ReferenceRow> {
    let world = &study.world;
    let (agent, reward, timing) = (&study.model.agent, &study.model.reward, &study.model.timing);
    let limit = 2 * world.shortest_from_start() as usize;
    let mut rng = stream_rng(seed, r as u64, REFERENCE_STREAM);
    let mut q = QTable::new(world, agent.q_init);
    let mut rows = Vec::with_capacity(timing.reference_episodes);
    let mut total = 0u64;
    for episode in 1..=timing.reference_episodes {
        let mut s = 0u32;
        let mut actions = 0u64;
        let outcome = loop {
            if actions >= timing.reference_episode_cap {
                break "open";
            }
            let Some((p, _)) = q.choose(world, s, agent.epsilon, &[], &mut rng) else { break "open" };
            actions += 1;
            let pair = world.pairs[p];
            match pair.outcome {
                Outcome::Step => {
                    q.update(world, p, reward.step, Some(pair.next), agent.alpha, agent.gamma);
                    s = pair.next;
                }
                Outcome::Goal => {
                    q.update(world, p, reward.goal, None, agent.alpha, agent.gamma);
                    break "goal";
                }
                Outcome::Disaster => {
                    q.update(world, p, reward.disaster, None, agent.alpha, agent.gamma);
                    break "disaster";
                }
            }
        };
        total += actions;
        let greedy_success = u8::from(q.greedy_length(world, limit).is_some());
        rows.push(ReferenceRow { seed: r, episode, actions, cumulative_actions: total, outcome, greedy_success });
    }
    rows
}
