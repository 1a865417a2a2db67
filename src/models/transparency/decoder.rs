//! The Mastermind decoder of section 3.4: a tabular Q-learner that guesses a
//! secret code of two balls of three colours from the participant's feedback.
//!
//! **States and actions.** Action a = point ball a (a ∈ {0, 1, 2}). A state is
//! the multiset of balls pointed so far, of at most two balls: ∅, {0}, {1},
//! {2}, {0,0}, {0,1}, {0,2}, {1,1}, {1,2}, {2,2} (indices 0–9, [`STATES`]).
//! The six two-ball states are terminal: an attempt is two pointings,
//! ∅ → {a₁} → {a₁, a₂}, and the terminal state is the guess.
//!
//! **Updates** after the feedback r for an attempt that reached the terminal
//! state s₂ (the stored [`QTable`] of [`crate::sim::learner`] does the
//! arithmetic):
//!
//! 1. eq. 7, for every a′: Q(s₂, a′) ← Q(s₂, a′) + α (r − Q(s₂, a′)); the
//!    paper writes Q(s₂, a′) with a free a′, read here as every action of the
//!    terminal state, so a terminal row holds the value of the guess;
//! 2. eq. 6, for every coverage state s_c ∈ C(s₂) (the sub-multisets of s₂,
//!    "all states that can reach s₂") and every a with s_c ∪ {a} ∈ C(s₂):
//!    Q(s_c, a) ← Q(s_c, a) + α (γ max_{a′} Q(s_c ∪ {a}, a′) − Q(s_c, a)),
//!    the reward being 0 since feedback is assignable to terminal states only.
//!    The updates run from the deepest coverage states to ∅ (pairs ordered by
//!    state size, descending, then state and action index), so a feedback
//!    reaches the root in one attempt. For s₂ = {x, y} the pairs are
//!    ({x}, y), ({y}, x), (∅, x), (∅, y): pointing the balls in the other
//!    order leads to the same guess and learns from the same feedback.
//!
//! **Choice** (the paper gives no policy): ε-greedy over the three balls
//! ([`epsilon_greedy`]); Q starts at `q_init_scale · U(0, 1)`, which breaks
//! the ties of an untouched table at random.
//!
//! Every update is also recorded in the pair's [`PairHistory`], from which the
//! pointing emotions of [`crate::sim::emotions`] are read.

use rand::Rng;

use crate::sim::emotions::{Emotion, PairHistory, Thresholds};
use crate::sim::learner::{epsilon_greedy, PhaseSpace, QTable};

/// Number of ball colours.
pub const COLOURS: usize = 3;
/// Number of states (multisets of at most two of three colours).
pub const N_STATES: usize = 10;
/// Number of actions (point ball 0, 1 or 2).
pub const N_ACTIONS: usize = 3;
/// The empty state ∅, where every attempt starts.
pub const ROOT: usize = 0;
/// Ball counts of every state, by colour.
pub const STATES: [[u8; COLOURS]; N_STATES] =
    [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [2, 0, 0], [1, 1, 0], [1, 0, 1], [0, 2, 0], [0, 1, 1], [0, 0, 2]];

/// The state with ball counts `counts`, if it has at most two balls.
pub fn state_of(counts: [u8; COLOURS]) -> Option<usize> {
    STATES.iter().position(|c| *c == counts)
}

/// Number of balls in state `s` (0 for an unknown state).
pub fn size(s: usize) -> usize {
    STATES.get(s).map_or(0, |c| c.iter().map(|&k| usize::from(k)).sum())
}

/// Whether `s` is a terminal (two-ball) state.
pub fn is_terminal(s: usize) -> bool {
    size(s) == 2
}

/// The state after pointing ball `a` in `s` (`None` from a terminal or
/// unknown state, or for an unknown ball).
pub fn next_state(s: usize, a: usize) -> Option<usize> {
    let mut c = *STATES.get(s)?;
    if a >= COLOURS || is_terminal(s) {
        return None;
    }
    c[a] += 1;
    state_of(c)
}

/// The terminal state of the guess "first, then second".
pub fn guess_state(first: usize, second: usize) -> Option<usize> {
    next_state(ROOT, first).and_then(|s| next_state(s, second))
}

/// The balls of `s`, ascending, joined by `-` (e.g. `0-2`; empty for ∅).
pub fn label(s: usize) -> String {
    let mut out = String::new();
    if let Some(c) = STATES.get(s) {
        for (ball, &k) in c.iter().enumerate() {
            for _ in 0..k {
                if !out.is_empty() {
                    out.push('-');
                }
                out.push_str(&ball.to_string());
            }
        }
    }
    out
}

/// How many balls of `guess` are right: the size of the multiset
/// intersection with `code`, Σ_colour min(guess count, code count).
pub fn correct_balls(guess: usize, code: usize) -> u8 {
    match (STATES.get(guess), STATES.get(code)) {
        (Some(g), Some(c)) => g.iter().zip(c).map(|(a, b)| *a.min(b)).sum(),
        _ => 0,
    }
}

/// C(s): the states that can reach s (its sub-multisets, s included), ascending.
pub fn coverage(s: usize) -> Vec<usize> {
    let Some(target) = STATES.get(s) else { return Vec::new() };
    (0..N_STATES).filter(|&t| STATES[t].iter().zip(target).all(|(a, b)| a <= b)).collect()
}

/// The pairs (s_c, a) updated by eq. 6 after an attempt ending in `s`: s_c ∈
/// C(s) non-terminal and s_c ∪ {a} ∈ C(s); deepest states first, then by
/// state and action index.
pub fn coverage_pairs(s: usize) -> Vec<(usize, usize)> {
    let cov = coverage(s);
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for &sc in &cov {
        for a in 0..N_ACTIONS {
            if next_state(sc, a).is_some_and(|n| cov.contains(&n)) {
                pairs.push((sc, a));
            }
        }
    }
    pairs.sort_by_key(|&(sc, a)| (std::cmp::Reverse(size(sc)), sc, a));
    pairs
}

/// The table's layout for [`QTable`]: phase 0 = non-terminal states, phase 1
/// = terminal states, every action valid in both (eq. 7 updates Q(s₂, a′)).
pub fn phase_space() -> PhaseSpace {
    PhaseSpace {
        phase_of_state: (0..N_STATES).map(|s| usize::from(is_terminal(s))).collect(),
        actions_of_phase: vec![(0..N_ACTIONS).collect(), (0..N_ACTIONS).collect()],
        n_actions: N_ACTIONS,
    }
}

/// Learning and exploration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecoderParams {
    /// Learning rate α.
    pub alpha: f64,
    /// Discount γ.
    pub gamma: f64,
    /// Exploration rate ε.
    pub epsilon: f64,
}

/// One Q update: the pair, its value before and after and the TD error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    /// State.
    pub state: usize,
    /// Action.
    pub action: usize,
    /// Q before.
    pub before: f64,
    /// Q after.
    pub after: f64,
    /// The TD error of eq. 6 or 7.
    pub td: f64,
}

/// The decoder during one session.
#[derive(Debug, Clone)]
pub struct Decoder {
    q: QTable,
    history: Vec<PairHistory>,
    params: DecoderParams,
}

impl Decoder {
    /// A decoder with Q(s, a) ~ `q_init_scale · U(0, 1)`.
    pub fn new<R: Rng + ?Sized>(params: DecoderParams, q_init_scale: f64, rng: &mut R) -> Self {
        let mut q = QTable::zeros(&phase_space());
        q.init_uniform(q_init_scale, rng);
        Decoder::with_table(q, params)
    }

    /// A decoder with a given table (for tests and replays); histories start
    /// at the table's values with no update.
    pub fn with_table(q: QTable, params: DecoderParams) -> Self {
        let history = q.values().iter().map(|&v| PairHistory::new(v)).collect();
        Decoder { q, history, params }
    }

    /// The Q-table.
    pub fn q(&self) -> &QTable {
        &self.q
    }

    /// The parameters.
    pub fn params(&self) -> &DecoderParams {
        &self.params
    }

    /// The learning history of (s, a).
    pub fn history(&self, s: usize, a: usize) -> Option<&PairHistory> {
        if s < self.q.n_states() && a < self.q.n_actions() {
            self.history.get(s * self.q.n_actions() + a)
        } else {
            None
        }
    }

    /// The ball pointed in `s`: ε-greedy (ball 0 for a state without actions,
    /// which the layout does not have).
    pub fn choose<R: Rng + ?Sized>(&self, s: usize, rng: &mut R) -> usize {
        epsilon_greedy(&self.q, s, self.params.epsilon, rng).unwrap_or(0)
    }

    /// The pointing emotion elicited when pointing `a` in `s`.
    pub fn pointing_emotion(&self, s: usize, a: usize, t: &Thresholds) -> Emotion {
        self.history(s, a).copied().unwrap_or_else(|| PairHistory::new(0.0)).pointing_emotion(t)
    }

    fn update(&mut self, s: usize, a: usize, r: f64, next: Option<usize>, out: &mut Vec<Update>) {
        let before = self.q.get(s, a);
        let td = self.q.td_update(s, a, r, next, self.params.alpha, self.params.gamma);
        let after = self.q.get(s, a);
        if let Some(h) = self.history.get_mut(s * self.q.n_actions() + a) {
            h.record(before, after, td);
        }
        out.push(Update { state: s, action: a, before, after, td });
    }

    /// Learns from feedback `r` for an attempt that ended in `terminal`:
    /// eq. 7 for every action of the terminal state, then eq. 6 over
    /// [`coverage_pairs`]. Returns the updates in the order made (none when
    /// `terminal` is not a terminal state).
    pub fn learn(&mut self, terminal: usize, r: f64) -> Vec<Update> {
        let mut out = Vec::with_capacity(N_ACTIONS + 4);
        if !is_terminal(terminal) {
            return out;
        }
        for a in 0..N_ACTIONS {
            self.update(terminal, a, r, None, &mut out);
        }
        for (sc, a) in coverage_pairs(terminal) {
            self.update(sc, a, 0.0, next_state(sc, a), &mut out);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ten_states_six_terminal() {
        assert_eq!((0..N_STATES).filter(|&s| is_terminal(s)).count(), 6);
        assert_eq!(guess_state(1, 0), guess_state(0, 1));
        assert_eq!(guess_state(2, 2).map(label).as_deref(), Some("2-2"));
        assert_eq!(next_state(5, 0), None);
        assert_eq!(correct_balls(state_of([1, 1, 0]).unwrap_or(0), state_of([2, 0, 0]).unwrap_or(0)), 1);
        assert_eq!(coverage(ROOT), vec![ROOT]);
    }
}
