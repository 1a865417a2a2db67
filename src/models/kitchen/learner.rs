//! Tabular Q-learning over the legal state–action pairs of the Kitchen
//! ("a standard Q-Learning algorithm", the paper's §Learning Algorithms, after
//! Russell & Norvig; Watkins & Dayan, "Q-learning", Machine Learning 8, 1992):
//!
//! Q(s, a) ← Q(s, a) + α (r + γ max_{a′ legal in s′} Q(s′, a′) − Q(s, a)),
//! with target r on a terminal transition (goal or disaster), and ε-greedy
//! choice: with probability ε a uniformly random legal action, otherwise a
//! greedy one, ties broken uniformly at random (both from the seeded stream).
//! The table is one flat vector over [`World::pairs`]; the shared tabular
//! learner of `crate::sim::learner` keys actions by a fixed action set per
//! phase and does not fit a world with 2–7 different legal actions per state.

use rand::Rng;

use super::world::World;
use crate::sim::random::uniform;

/// A Q-table over the pairs of a [`World`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct QTable {
    /// Q per pair, indexed like [`World::pairs`].
    pub q: Vec<f64>,
}

/// How an action was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    /// The greedy action.
    Policy,
    /// A random action (probability ε).
    Explore,
}

/// The largest of `values` (−∞ for none). A plain comparison: the values
/// are finite Q-values (rewards are clamped, α and γ finite), for which it
/// is `f64::max`'s fold up to the sign of a zero maximum, and a zero of
/// either sign adds nothing to the target and compares equal.
fn max_of(values: &[f64]) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for &v in values {
        if v > best {
            best = v;
        }
    }
    best
}

/// The largest of `values` (−∞ for none) and how many are equal to it.
fn best_and_ties(values: impl Iterator<Item = f64>) -> (f64, usize) {
    let mut best = f64::NEG_INFINITY;
    let mut ties = 0usize;
    for v in values {
        if v > best {
            best = v;
            ties = 1;
        } else if v == best {
            ties += 1;
        }
    }
    (best, ties)
}

/// The largest of `values` (not empty), the index of its first occurrence
/// and how many are equal to it, in one pass: [`best_and_ties`] and the
/// first position of the best value, for finite values.
fn first_best_and_ties(values: &[f64]) -> (f64, usize, usize) {
    let mut best = values[0];
    let (mut first, mut ties) = (0usize, 1usize);
    for (i, &v) in values.iter().enumerate().skip(1) {
        // selects rather than branches: which value is larger is a coin flip
        let above = v > best;
        ties = if above { 1 } else { ties + usize::from(v == best) };
        first = if above { i } else { first };
        best = if above { v } else { best };
    }
    (best, first, ties)
}

impl QTable {
    /// Every legal pair at `q0`.
    pub fn new(world: &World, q0: f64) -> QTable {
        QTable { q: vec![q0; world.pairs.len()] }
    }

    /// max_a Q(s, a) over the legal actions of `s`.
    pub fn max(&self, world: &World, s: u32) -> f64 {
        max_of(&self.q[world.range(s)])
    }

    /// One Q-learning update of pair `p` with reward `r` and learning rate
    /// `alpha`; `next` is the state entered, `None` for a terminal transition.
    pub fn update(&mut self, world: &World, p: usize, r: f64, next: Option<u32>, alpha: f64, gamma: f64) {
        self.update_over(p, r, next.map(|s| world.range(s)), alpha, gamma);
    }

    /// [`QTable::update`] with the next state given by its pairs `next`
    /// (`None` for a terminal transition): Q(p) ← Q(p) + α (r + γ max_{a′}
    /// Q(next, a′) − Q(p)).
    #[inline]
    pub fn update_over(&mut self, p: usize, r: f64, next: Option<std::ops::Range<usize>>, alpha: f64, gamma: f64) {
        let max = next.map(|pairs| max_of(&self.q[pairs]));
        self.update_with_max(p, r, max, alpha, gamma);
    }

    /// [`QTable::update`] given the next state's maximum max_{a′} Q(s′, a′)
    /// (`None` for a terminal transition).
    #[inline]
    pub fn update_with_max(&mut self, p: usize, r: f64, next_max: Option<f64>, alpha: f64, gamma: f64) {
        let target = match next_max {
            Some(max) => r + gamma * max,
            None => r,
        };
        self.q[p] += alpha * (target - self.q[p]);
    }

    /// An ε-greedy pair of state `s`, skipping the pairs in `excluded`
    /// (vetoed announcements); `None` if every pair is excluded. The draws:
    /// one uniform for ε; then one for the explored action, or one for the
    /// greedy tie when several pairs share the best value.
    pub fn choose<R: Rng + ?Sized>(
        &self,
        world: &World,
        s: u32,
        epsilon: f64,
        excluded: &[usize],
        rng: &mut R,
    ) -> Option<(usize, Choice)> {
        let range = world.range(s);
        if excluded.is_empty() {
            return self.choose_among(range, epsilon, rng).map(|(p, c, _)| (p, c));
        }
        let allowed = range.len() - excluded.len();
        if allowed == 0 {
            return None;
        }
        let nth = |k: usize| range.clone().filter(|p| !excluded.contains(p)).nth(k);
        if uniform(rng) < epsilon {
            let k = ((uniform(rng) * allowed as f64) as usize).min(allowed - 1);
            return nth(k).map(|p| (p, Choice::Explore));
        }
        let (best, ties) = best_and_ties(range.clone().filter(|p| !excluded.contains(p)).map(|p| self.q[p]));
        let pick = if ties > 1 { ((uniform(rng) * ties as f64) as usize).min(ties - 1) } else { 0 };
        range.filter(|p| !excluded.contains(p) && self.q[*p] == best).nth(pick).map(|p| (p, Choice::Policy))
    }

    /// [`QTable::choose`] with nothing excluded, and with a greedy choice
    /// the state's maximum, max_a Q(s, a) (the [`QTable::max`] of `s`, found
    /// on the way): the same draws and the same pair.
    #[inline(always)]
    pub fn choose_with_max<R: Rng + ?Sized>(
        &self,
        world: &World,
        s: u32,
        epsilon: f64,
        rng: &mut R,
    ) -> Option<(usize, Choice, Option<f64>)> {
        self.choose_among(world.range(s), epsilon, rng)
    }

    /// [`QTable::choose_with_max`] over the pairs `range` of a state.
    #[inline(always)]
    fn choose_among<R: Rng + ?Sized>(
        &self,
        range: std::ops::Range<usize>,
        epsilon: f64,
        rng: &mut R,
    ) -> Option<(usize, Choice, Option<f64>)> {
        let n = range.len();
        if n == 0 {
            return None;
        }
        if uniform(rng) < epsilon {
            let k = ((uniform(rng) * n as f64) as usize).min(n - 1);
            return Some((range.start + k, Choice::Explore, None));
        }
        let qs = &self.q[range.clone()];
        let (best, first, ties) = first_best_and_ties(qs);
        if ties <= 1 {
            // a single best pair: no draw
            return Some((range.start + first, Choice::Policy, Some(best)));
        }
        let pick = ((uniform(rng) * ties as f64) as usize).min(ties - 1);
        let tied = qs[first..].iter().enumerate().filter(|&(_, &v)| v == best);
        tied.map(|(i, _)| (range.start + first + i, Choice::Policy, Some(best))).nth(pick)
    }

    /// The greedy pair of `s` with ties going to the first legal action.
    pub fn greedy_first(&self, world: &World, s: u32) -> usize {
        let range = world.range(s);
        let mut best = range.start;
        for p in range {
            if self.q[p] > self.q[best] {
                best = p;
            }
        }
        best
    }

    /// The length of the greedy policy's path (ties: the first legal
    /// action) from S0 to the goal, if it reaches it within `limit` actions
    /// without a disaster.
    pub fn greedy_length(&self, world: &World, limit: usize) -> Option<usize> {
        let mut s = 0u32;
        for k in 1..=limit {
            let p = self.greedy_first(world, s);
            let pair = world.pairs[p];
            match pair.outcome {
                super::world::Outcome::Goal => return Some(k),
                super::world::Outcome::Disaster => return None,
                super::world::Outcome::Step => s = pair.next,
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::kitchen::world::{example_path, Outcome, WorldOptions};
    use crate::sim::engine::stream_rng;

    #[test]
    fn greedy_choice_follows_the_values_and_breaks_ties_at_random() {
        let w = World::new(WorldOptions::default());
        let mut q = QTable::new(&w, 0.0);
        let mut rng = stream_rng(1, 0, 0);
        let picks: std::collections::BTreeSet<usize> =
            (0..200).filter_map(|_| q.choose(&w, 0, 0.0, &[], &mut rng).map(|c| c.0)).collect();
        assert_eq!(picks.len(), w.range(0).len(), "ties go to every legal action");
        let p = w.range(0).start + 2;
        q.q[p] = 1.0;
        assert_eq!(q.choose(&w, 0, 0.0, &[], &mut rng).map(|c| c.0), Some(p));
        assert_ne!(q.choose(&w, 0, 0.0, &[p], &mut rng).map(|c| c.0), Some(p));
        let all: Vec<usize> = w.range(0).collect();
        assert_eq!(q.choose(&w, 0, 0.0, &all, &mut rng), None);
    }

    #[test]
    fn a_greedy_choice_reports_the_states_maximum() {
        let w = World::new(WorldOptions::default());
        let mut q = QTable::new(&w, 0.0);
        let mut rng = stream_rng(2, 0, 0);
        for (k, p) in w.range(0).enumerate() {
            q.q[p] = [-0.5, 0.25, -0.0, 0.25, 0.1, -1.0, 0.0][k % 7];
        }
        let mut other = rng.clone();
        for _ in 0..100 {
            let (p, c, max) = q.choose_with_max(&w, 0, 0.1, &mut rng).expect("a legal pair");
            assert_eq!(q.choose(&w, 0, 0.1, &[], &mut other), Some((p, c)), "the same draws and pair");
            match c {
                Choice::Policy => {
                    assert_eq!(max.map(f64::to_bits), Some(q.max(&w, 0).to_bits()));
                    assert_eq!(q.q[p], 0.25);
                }
                Choice::Explore => assert_eq!(max, None),
            }
        }
    }

    #[test]
    fn a_taught_example_path_is_the_greedy_policy() {
        let w = World::new(WorldOptions::default());
        let mut q = QTable::new(&w, 0.0);
        let mut s = 0u32;
        for a in example_path() {
            let p = w.find(s, a).expect("legal");
            q.q[p] = 1.0;
            s = w.pairs[p].next;
        }
        assert_eq!(q.greedy_length(&w, 56), Some(28));
        assert_eq!(QTable::new(&w, 0.0).greedy_length(&w, 56), None);
    }

    /// V*(S0) by value iteration with the environment's rewards (ρ, +1, −1).
    fn v_start(w: &World, gamma: f64) -> f64 {
        let mut v = vec![0.0f64; w.n_states()];
        for _ in 0..600 {
            let next: Vec<f64> = (0..w.n_states() as u32)
                .map(|s| {
                    w.range(s)
                        .map(|p| match w.pairs[p].outcome {
                            Outcome::Step => -0.04 + gamma * v[w.pairs[p].next as usize],
                            Outcome::Goal => 1.0,
                            Outcome::Disaster => -1.0,
                        })
                        .fold(f64::NEG_INFINITY, f64::max)
                })
                .collect();
            v = next;
        }
        v[0]
    }

    #[test]
    fn the_goal_stays_visible_from_s0_at_the_shipped_gamma() {
        // the spec's H3: V*(S0) minus the value of never ending, ρ / (1 − γ),
        // is γ²⁷ (1 − ρ / (1 − γ)) for the 28-action optimum: 0.000, 0.081, 0.451
        let w = World::new(WorldOptions::default());
        for (gamma, margin) in [(0.75, 0.000_490), (0.9, 0.081_5), (0.95, 0.450_8)] {
            let m = v_start(&w, gamma) - (-0.04 / (1.0 - gamma));
            let closed = gamma.powi(27) * (1.0 + 0.04 / (1.0 - gamma));
            assert!((m - closed).abs() < 1e-9, "γ = {gamma}: {m} vs {closed}");
            assert!((m - margin).abs() < 5e-4, "γ = {gamma}: margin {m}");
        }
    }

    #[test]
    fn the_update_is_q_learning() {
        let w = World::new(WorldOptions::default());
        let mut q = QTable::new(&w, 0.0);
        let p = w.range(0).start;
        let next = w.pairs[p].next;
        q.q[w.range(next).start] = 2.0;
        q.update(&w, p, -0.04, Some(next), 0.5, 0.9);
        assert!((q.q[p] - 0.5 * (-0.04 + 0.9 * 2.0)).abs() < 1e-15);
        q.update(&w, p, 1.0, None, 0.5, 0.9);
        assert!((q.q[p] - (0.88 + 0.5 * (1.0 - 0.88))).abs() < 1e-12);
    }
}
