//! Tabular Q-learning with phase-restricted action sets (Dolfin 2025,
//! section III-C; Watkins & Dayan, "Q-learning", Machine Learning 8, 1992).
//!
//! The state space is split into phases; phase `p` has a set of valid
//! actions `A_p`. Q(s, a) is learnt only for `a ∈ A_{Φ(s)}`; every other
//! entry is 0 and never updated. The number of learnable values is
//! `Σ_p |A_p|·|S_p|` (section III-C2).

use std::cell::RefCell;
use std::sync::Arc;

use rand::{Rng, RngExt};

/// How the learner treats the actions that are invalid in a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ActionFilter {
    /// Greedy choice and the bootstrap `max_{a'} Q(s', a')` range over the
    /// valid actions only.
    #[default]
    ValidOnly,
    /// As algorithm 2 of Dolfin (2025): the ε-greedy choice ranges over all
    /// actions (invalid entries are 0), an invalid choice is rejected and the
    /// choice repeated until a valid action comes up; the bootstrap max
    /// ranges over all actions of s' (so it is never below 0).
    RejectInvalid,
}

/// A Q-table over `n_states × n_actions` with the valid pairs of a phase
/// decomposition. Values are stored row-major (`q[s · n_actions + a]`).
///
/// The layout (which pairs are valid) never changes after [`QTable::zeros`]
/// and is shared by the table's clones, so a clone copies the values only and
/// [`Clone::clone_from`] reuses the target's buffer (a learner's snapshot per
/// episode costs one copy of the values and no allocation).
#[derive(Debug, PartialEq)]
pub struct QTable {
    layout: Arc<Layout>,
    q: Vec<f64>,
    filter: ActionFilter,
}

/// The fixed structure of a [`QTable`]: its shape and valid pairs.
#[derive(Debug, PartialEq, Eq)]
struct Layout {
    n_states: usize,
    n_actions: usize,
    /// `valid[s · n_actions + a]`: whether `a` is valid in `s`.
    valid: Vec<bool>,
    /// Valid actions of each state, ascending.
    actions: Vec<Vec<usize>>,
    /// The states with at least two valid actions, ascending.
    choice_states: Vec<usize>,
}

impl Layout {
    /// The layout of `space` (actions out of range are ignored).
    fn new(space: &PhaseSpace) -> Layout {
        let n_states = space.phase_of_state.len();
        let n_actions = space.n_actions;
        let mut valid = vec![false; n_states * n_actions];
        let mut actions = Vec::with_capacity(n_states);
        for (s, &p) in space.phase_of_state.iter().enumerate() {
            let mut acts: Vec<usize> = space
                .actions_of_phase
                .get(p)
                .map(|a| a.iter().copied().filter(|&x| x < n_actions).collect())
                .unwrap_or_default();
            acts.sort_unstable();
            acts.dedup();
            for &a in &acts {
                valid[s * n_actions + a] = true;
            }
            actions.push(acts);
        }
        let choice_states = (0..n_states).filter(|&s| actions[s].len() >= 2).collect();
        Layout { n_states, n_actions, valid, actions, choice_states }
    }
}

impl Clone for QTable {
    fn clone(&self) -> Self {
        QTable { layout: Arc::clone(&self.layout), q: self.q.clone(), filter: self.filter }
    }

    /// Copies `source` into `self`, reusing `self`'s value buffer.
    fn clone_from(&mut self, source: &Self) {
        if !Arc::ptr_eq(&self.layout, &source.layout) {
            self.layout = Arc::clone(&source.layout);
        }
        self.q.clone_from(&source.q);
        self.filter = source.filter;
    }
}

/// A phase decomposition: the phase of every state and the valid actions of
/// every phase (action indices must be `< n_actions`).
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseSpace {
    /// `phase_of_state[s]` = Φ(s).
    pub phase_of_state: Vec<usize>,
    /// `actions_of_phase[p]` = A_p.
    pub actions_of_phase: Vec<Vec<usize>>,
    /// Total number of actions.
    pub n_actions: usize,
}

impl PhaseSpace {
    /// `Σ_p |A_p|·|S_p|`: the number of learnable Q-values (section III-C2).
    pub fn learnable_count(&self) -> usize {
        self.phase_of_state
            .iter()
            .map(|&p| self.actions_of_phase.get(p).map_or(0, |a| a.iter().filter(|&&x| x < self.n_actions).count()))
            .sum()
    }
}

impl QTable {
    /// A table of zeros over `space`. Actions out of range are ignored.
    ///
    /// A learner builds a fresh table for every run, almost always over the
    /// same phase space: the layout of the last space seen is kept per thread
    /// and shared instead of being rebuilt.
    pub fn zeros(space: &PhaseSpace) -> Self {
        thread_local! {
            static LAST: RefCell<Option<(PhaseSpace, Arc<Layout>)>> = const { RefCell::new(None) };
        }
        let cached = LAST.with(|last| {
            last.try_borrow().ok().and_then(|l| l.as_ref().filter(|(s, _)| s == space).map(|(_, l)| Arc::clone(l)))
        });
        let layout = cached.unwrap_or_else(|| {
            let layout = Arc::new(Layout::new(space));
            LAST.with(|last| {
                if let Ok(mut last) = last.try_borrow_mut() {
                    *last = Some((space.clone(), Arc::clone(&layout)));
                }
            });
            layout
        });
        let q = vec![0.0; layout.n_states * layout.n_actions];
        QTable { layout, q, filter: ActionFilter::ValidOnly }
    }

    /// Whether `other` has the same states, actions and valid pairs.
    pub fn same_layout(&self, other: &QTable) -> bool {
        Arc::ptr_eq(&self.layout, &other.layout) || self.layout == other.layout
    }

    /// The same table with `filter`.
    pub fn with_filter(mut self, filter: ActionFilter) -> Self {
        self.filter = filter;
        self
    }

    /// The action filter.
    pub fn filter(&self) -> ActionFilter {
        self.filter
    }

    /// Sets every valid entry to `scale · U(0, 1)` (state-major, actions
    /// ascending; algorithm 2: `Q(s, a) ~ 0.01 · Uniform(0, 1)`) and every
    /// invalid entry to 0.
    pub fn init_uniform<R: Rng + ?Sized>(&mut self, scale: f64, rng: &mut R) {
        for (v, &ok) in self.q.iter_mut().zip(&self.layout.valid) {
            *v = if ok { scale * rng.random::<f64>() } else { 0.0 };
        }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.layout.n_states
    }

    /// Number of actions.
    pub fn n_actions(&self) -> usize {
        self.layout.n_actions
    }

    /// All values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.q
    }

    /// The values of state `s`, `Q(s, 0) … Q(s, n_actions − 1)` (empty for an
    /// unknown state).
    pub fn row(&self, s: usize) -> &[f64] {
        let n = self.layout.n_actions;
        if s < self.layout.n_states {
            &self.q[s * n..(s + 1) * n]
        } else {
            &[]
        }
    }

    /// The states with at least two valid actions (the states with a choice),
    /// ascending.
    pub fn choice_states(&self) -> &[usize] {
        &self.layout.choice_states
    }

    /// Q(s, a) (0 for invalid or out-of-range pairs).
    pub fn get(&self, s: usize, a: usize) -> f64 {
        if s < self.layout.n_states && a < self.layout.n_actions {
            self.q[s * self.layout.n_actions + a]
        } else {
            0.0
        }
    }

    /// Sets Q(s, a) if the pair is valid; returns whether it was.
    pub fn set(&mut self, s: usize, a: usize, value: f64) -> bool {
        if self.is_valid(s, a) {
            self.q[s * self.layout.n_actions + a] = value;
            true
        } else {
            false
        }
    }

    /// Whether `a` is valid in `s`.
    pub fn is_valid(&self, s: usize, a: usize) -> bool {
        let l = &*self.layout;
        s < l.n_states && a < l.n_actions && l.valid[s * l.n_actions + a]
    }

    /// Valid actions of `s`, ascending (empty for an unknown state).
    pub fn valid_actions(&self, s: usize) -> &[usize] {
        self.layout.actions.get(s).map_or(&[], Vec::as_slice)
    }

    /// Number of learnable (valid) entries.
    pub fn learnable_count(&self) -> usize {
        self.layout.valid.iter().filter(|&&v| v).count()
    }

    /// `max_{a ∈ A_{Φ(s)}} Q(s, a)`, or 0 when `s` has no valid action.
    pub fn max_valid(&self, s: usize) -> f64 {
        let row = self.row(s);
        let mut values = self.valid_actions(s).iter().map(|&a| entry(row, a));
        match values.next() {
            Some(first) => values.fold(first, f64::max),
            None => 0.0,
        }
    }

    /// `max_a Q(s, a)` over all actions (invalid entries count as their 0).
    pub fn max_all(&self, s: usize) -> f64 {
        if s >= self.n_states() {
            return 0.0;
        }
        self.row(s).iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// `argmax_a Q(s, a)` over all actions, the lowest index among ties.
    pub fn argmax_all(&self, s: usize) -> Option<usize> {
        let row = self.row(s);
        let (mut best, mut best_value) = (0, *row.first()?);
        for (a, &v) in row.iter().enumerate().skip(1) {
            if v > best_value {
                best = a;
                best_value = v;
            }
        }
        Some(best)
    }

    /// The bootstrap value of `s'` under the table's filter: the max over the
    /// valid actions, or over all actions for [`ActionFilter::RejectInvalid`].
    pub fn bootstrap(&self, s: usize) -> f64 {
        match self.filter {
            ActionFilter::ValidOnly => self.max_valid(s),
            ActionFilter::RejectInvalid => self.max_all(s),
        }
    }

    /// The action the ε-greedy policy exploits in `s`: the greedy valid
    /// action for [`ActionFilter::ValidOnly`], `argmax_a Q(s, a)` over all
    /// actions for [`ActionFilter::RejectInvalid`] (an invalid argmax means
    /// the policy has no preferred valid action: every valid value is < 0).
    pub fn policy_greedy(&self, s: usize) -> Option<usize> {
        match self.filter {
            ActionFilter::ValidOnly => self.greedy(s),
            ActionFilter::RejectInvalid => self.argmax_all(s),
        }
    }

    /// The greedy valid action of `s` (the lowest index among ties), or
    /// `None` when `s` has no valid action.
    pub fn greedy(&self, s: usize) -> Option<usize> {
        let row = self.row(s);
        let (&first, rest) = self.valid_actions(s).split_first()?;
        let (mut best, mut best_value) = (first, entry(row, first));
        for &a in rest {
            let v = entry(row, a);
            if v > best_value {
                best = a;
                best_value = v;
            }
        }
        Some(best)
    }

    /// The temporal-difference update of section III-C3:
    /// `δ = r + γ · max_{a'} Q(s', a') − Q(s, a)`, `Q(s, a) ← Q(s, a) + α δ`,
    /// where the max is [`QTable::bootstrap`] and is 0 when the transition is
    /// terminal (`next = None`). Invalid pairs are not updated (δ is returned
    /// as 0).
    pub fn td_update(&mut self, s: usize, a: usize, r: f64, next: Option<usize>, alpha: f64, gamma: f64) -> f64 {
        if !self.is_valid(s, a) {
            return 0.0;
        }
        let bootstrap = next.map_or(0.0, |n| self.bootstrap(n));
        let i = s * self.n_actions() + a;
        let delta = r + gamma * bootstrap - self.q[i];
        self.q[i] += alpha * delta;
        delta
    }
}

/// `row[a]`, or 0 past the row's end (as [`QTable::get`]; valid actions are
/// always inside the row).
#[inline]
fn entry(row: &[f64], a: usize) -> f64 {
    row.get(a).copied().unwrap_or(0.0)
}

/// ε-greedy choice of a valid action of `s` (Sutton & Barto, *Reinforcement
/// Learning*, 2nd ed., §2.2), under the table's [`ActionFilter`]:
///
/// - `ValidOnly`: with probability ε a uniformly random valid action,
///   otherwise the greedy valid one (one or two uniform draws);
/// - `RejectInvalid` (algorithm 2): each attempt takes a uniformly random
///   action of all `n` with probability ε and `g = argmax_a Q(s, a)` over all
///   actions otherwise, and is repeated while the action is invalid. The
///   accepted action therefore has probability
///   `P(a) ∝ (1 − ε)·[a = g] + ε / n` over the valid actions; it is drawn
///   from that distribution directly (one uniform draw). With ε = 0 and an
///   invalid `g` the retries would never end; the greedy valid action is
///   taken instead.
///
/// Returns `None` when `s` has no valid action.
pub fn epsilon_greedy<R: Rng + ?Sized>(q: &QTable, s: usize, epsilon: f64, rng: &mut R) -> Option<usize> {
    let acts = q.valid_actions(s);
    if acts.is_empty() {
        return None;
    }
    match q.filter() {
        ActionFilter::ValidOnly => {
            if rng.random::<f64>() < epsilon {
                Some(acts[rng.random_range(0..acts.len())])
            } else {
                q.greedy(s)
            }
        }
        ActionFilter::RejectInvalid => {
            let g = q.argmax_all(s);
            let explore = epsilon / q.n_actions() as f64;
            let weight = |a: usize| explore + if Some(a) == g { 1.0 - epsilon } else { 0.0 };
            let total: f64 = acts.iter().map(|&a| weight(a)).sum();
            if total.is_nan() || total <= 0.0 {
                return q.greedy(s);
            }
            let mut u = rng.random::<f64>() * total;
            for &a in acts {
                let w = weight(a);
                if u < w {
                    return Some(a);
                }
                u -= w;
            }
            acts.last().copied()
        }
    }
}

/// A multiplicative ε schedule with a floor: ε₀ = `start`, and after every
/// episode ε ← max(`floor`, ε · (1 − `decay`)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpsilonSchedule {
    /// ε of the first episode.
    pub start: f64,
    /// Relative decay per episode (0.05 = "decays by 5 % per episode").
    pub decay: f64,
    /// Lowest ε.
    pub floor: f64,
}

impl EpsilonSchedule {
    /// ε of episode 0.
    pub fn first(&self) -> f64 {
        self.start
    }

    /// ε of the episode after one with `epsilon`.
    pub fn next(&self, epsilon: f64) -> f64 {
        (epsilon * (1.0 - self.decay)).max(self.floor)
    }

    /// ε of episodes `0..episodes`.
    pub fn sequence(&self, episodes: usize) -> Vec<f64> {
        let mut out = Vec::with_capacity(episodes);
        let mut e = self.first();
        for _ in 0..episodes {
            out.push(e);
            e = self.next(e);
        }
        out
    }
}

/// One stored step of an episode, `(s, a, s', r, φ, valid)` (section III-C4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experience {
    /// State.
    pub state: usize,
    /// Action.
    pub action: usize,
    /// Next state, `None` when the step ended the episode.
    pub next: Option<usize>,
    /// Immediate reward of the step (already learnt from when it was given).
    pub reward: f64,
    /// Phase Φ(s).
    pub phase: usize,
    /// Whether the action was valid in the phase.
    pub valid: bool,
}

/// The end-of-episode experience replay (section III-C4, algorithm 2): for
/// every valid stored step, in order, a TD update with reward `share(R)`,
/// where R is the episode's final reward; immediate rewards are not
/// replayed (they were learnt when given). `per_valid_step = true` gives
/// every valid step R / (number of valid steps) (the shares add up to R);
/// `false` gives every valid step R / `phases`.
/// Returns the share used (0 when no step is valid).
pub fn replay_final_reward(
    q: &mut QTable,
    trajectory: &[Experience],
    final_reward: f64,
    per_valid_step: bool,
    phases: u32,
    alpha: f64,
    gamma: f64,
) -> f64 {
    let n_valid = trajectory.iter().filter(|e| e.valid).count();
    if n_valid == 0 {
        return 0.0;
    }
    let share = if per_valid_step { final_reward / n_valid as f64 } else { final_reward / f64::from(phases.max(1)) };
    for e in trajectory.iter().filter(|e| e.valid) {
        q.td_update(e.state, e.action, share, e.next, alpha, gamma);
    }
    share
}
