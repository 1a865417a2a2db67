//! What a teaching session looks up about a state–action pair, computed
//! once per world instead of at every step: one [`Fact`] per pair of
//! [`World::pairs`], in the same order.
//!
//! A pair belongs to exactly one state (the states' pairs are contiguous
//! slices), so everything a session derives from "pair p taken in state s"
//! is a function of p alone: the teacher's true appraisal
//! ([`super::teacher::appraise`]: d(s′) against d(s)), what the action acts
//! on ([`super::session::target`]), the Bowl and Tray states entered (for the
//! "new recipe state" of the teacher's motivation and of a goal coach), the
//! slice of the next state's pairs (for the maximum of the Q-learning
//! target) and the pair that undoes it in the next state.

use std::ops::Range;

use super::session::target;
use super::teacher::{appraise, Appraisal};
use super::world::{Outcome, World};

/// No pair (a [`Fact::undo`] of an action without an inverse).
pub const NO_PAIR: u32 = u32::MAX;

/// One pair's facts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fact {
    /// The index of the next state (S0 after a goal or a disaster).
    pub next: u32,
    /// The next state's pairs are `next_start..next_end` (the Q-target's maximum).
    pub next_start: u32,
    /// See `next_start`.
    pub next_end: u32,
    /// The pair of the inverse action in the next state ([`NO_PAIR`]: the
    /// action is a USE or terminal, or its inverse is not legal there).
    pub undo: u32,
    /// Goal, disaster or neither.
    pub outcome: Outcome,
    /// The teacher's true appraisal of the pair ([`super::teacher::appraise`]).
    pub truth: Appraisal,
    /// What the action acts on ([`super::session::target`]: 0–2 a place, 3–7 an object).
    pub about: u8,
    /// `1 << bowl` of the state entered (the next state; S0's after a reset).
    pub bowl_bit: u8,
    /// `1 << tray` of the state entered.
    pub tray_bit: u8,
}

impl Fact {
    /// The next state's pairs.
    #[inline]
    pub fn next_pairs(&self) -> Range<usize> {
        self.next_start as usize..self.next_end as usize
    }
}

/// The [`Fact`] of every pair of a world, indexed like [`World::pairs`].
#[derive(Debug, Clone, Default)]
pub struct Facts {
    /// One per pair.
    pub pairs: Vec<Fact>,
}

impl Facts {
    /// The facts of `world`'s pairs.
    pub fn new(world: &World) -> Facts {
        let mut pairs = Vec::with_capacity(world.pairs.len());
        for s in 0..world.n_states() as u32 {
            for p in world.range(s) {
                let pair = world.pairs[p];
                let next = world.range(pair.next);
                let entered = world.states[pair.next as usize];
                let undo = if pair.outcome.terminal() {
                    None
                } else {
                    pair.action.inverse().and_then(|inv| world.find(pair.next, inv))
                };
                pairs.push(Fact {
                    next: pair.next,
                    next_start: next.start as u32,
                    next_end: next.end as u32,
                    undo: undo.map_or(NO_PAIR, |u| u as u32),
                    outcome: pair.outcome,
                    truth: appraise(world, s, &pair),
                    about: target(world, s, p),
                    bowl_bit: 1u8 << entered.bowl,
                    tray_bit: 1u8 << entered.tray,
                });
            }
        }
        Facts { pairs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::kitchen::world::{example_path, WorldOptions};

    #[test]
    fn the_facts_are_what_the_world_says_of_each_pair() {
        let w = World::new(WorldOptions::default());
        let f = Facts::new(&w);
        assert_eq!(f.pairs.len(), w.pairs.len());
        for s in 0..w.n_states() as u32 {
            for p in w.range(s) {
                let (pair, fact) = (w.pairs[p], f.pairs[p]);
                assert_eq!((fact.next, fact.outcome), (pair.next, pair.outcome));
                assert_eq!(fact.next_pairs(), w.range(pair.next));
                assert_eq!(fact.truth, appraise(&w, s, &pair));
                assert_eq!(fact.about, target(&w, s, p));
                let entered = w.states[pair.next as usize];
                assert_eq!((fact.bowl_bit, fact.tray_bit), (1 << entered.bowl, 1 << entered.tray));
                let undo = (!pair.outcome.terminal()).then(|| pair.action.inverse()).flatten();
                let expected = undo.and_then(|a| w.find(pair.next, a)).map_or(NO_PAIR, |u| u as u32);
                assert_eq!(fact.undo, expected);
            }
        }
    }

    #[test]
    fn an_undo_leads_back_to_the_state_it_left() {
        let w = World::new(WorldOptions::default());
        let f = Facts::new(&w);
        let mut s = 0u32;
        let mut undone = 0;
        for a in example_path() {
            let p = w.find(s, a).expect("legal");
            let u = f.pairs[p].undo;
            if u != NO_PAIR {
                assert_eq!(f.pairs[u as usize].next, s, "{a} undone");
                undone += 1;
            } else {
                assert!(a.is_use() || w.pairs[p].outcome.terminal(), "{a} has an inverse");
            }
            s = w.pairs[p].next;
        }
        assert_eq!(undone, 23, "the example path's actions but its 4 USEs and the final PUT-DOWN");
    }
}
