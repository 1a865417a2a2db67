//! Metrics of Q-table snapshots (Dolfin 2025, section IV-C4).
//!
//! - entropy: `H(s) = −Σ_a p(a|s) ln p(a|s)` with `p(a|s) = exp(Q(s,a)/T) /
//!   Σ_b exp(Q(s,b)/T)`, averaged over the states (nats);
//! - Q-gap: `max_a Q(s,a) − max_{a ≠ argmax} Q(s,a)`, averaged;
//! - convergence: `d_L1 = Σ_s Σ_a |Q⁽ⁱ⁾(s,a) − Q⁽ⁱ⁺¹⁾(s,a)|` over all entries;
//! - action consistency: the share of the states whose best action is the
//!   same in two consecutive snapshots.
//!
//! Which states and actions the sums range over is a [`MetricScope`]. The
//! paper's formulas range over every state S and every action b
//! ([`MetricScope::AllActions`]): the entries of actions that are invalid in
//! a state are part of the table (fixed at 0), so a state whose valid values
//! are all negative has its softmax mass, its gap and its argmax on the
//! invalid zeros. [`MetricScope::ChoiceStates`] restricts every sum to the
//! valid actions of the states with at least two valid actions (the only
//! states with a choice), and takes the best action as the one the robot's
//! ε-greedy policy exploits ([`QTable::policy_greedy`]).

use serde::{Deserialize, Serialize};

use super::learner::QTable;

/// The states and actions the snapshot metrics range over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MetricScope {
    /// Section IV-C4 as written: every state, every action (invalid entries
    /// count with their value 0); the best action is `argmax_a Q(s, a)`
    /// over all actions, the lowest index among ties.
    #[default]
    AllActions,
    /// The valid actions of the states with at least two valid actions.
    ChoiceStates,
}

/// The per-snapshot metrics of one episode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SnapshotMetrics {
    /// Mean softmax entropy.
    pub entropy: f64,
    /// Mean gap between the best and second-best action.
    pub qgap: f64,
    /// L1 distance to the previous snapshot.
    pub convergence: f64,
    /// Share of states whose best action did not change.
    pub action_consistency: f64,
}

/// The states a scope averages over.
fn scope_states(q: &QTable, scope: MetricScope) -> impl Iterator<Item = usize> + '_ {
    (0..q.n_states()).filter(move |&s| scope == MetricScope::AllActions || q.valid_actions(s).len() >= 2)
}

/// The values of state `s` a scope ranges over: the whole row, or the valid
/// entries (empty for a state with fewer than two valid actions under
/// [`MetricScope::ChoiceStates`], whose entropy and gap are 0).
fn scoped_values(q: &QTable, s: usize, scope: MetricScope) -> impl Iterator<Item = f64> + '_ {
    let choice = q.valid_actions(s).len() >= 2;
    (0..q.n_actions())
        .filter(move |&a| match scope {
            MetricScope::AllActions => true,
            MetricScope::ChoiceStates => choice && q.is_valid(s, a),
        })
        .map(move |a| q.get(s, a))
}

/// Softmax entropy (nats) at temperature `t` (> 0) of values `x`, computed
/// with the max subtracted for stability: `H = −Σ p ln p` with
/// `ln p = x/t − m − ln z`, `m = max x/t`, `z = Σ exp(x/t − m)`.
/// 0 for fewer than two values.
fn softmax_entropy(x: &[f64], t: f64) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    let m = x.iter().map(|&v| v / t).fold(f64::NEG_INFINITY, f64::max);
    let z: f64 = x.iter().map(|&v| (v / t - m).exp()).sum();
    let log_z = z.ln();
    x.iter()
        .map(|&v| {
            let lp = v / t - m - log_z;
            -lp.exp() * lp
        })
        .sum()
}

/// Best minus second-best of `x` (0 with fewer than two values).
fn top_gap(x: impl Iterator<Item = f64>) -> f64 {
    let mut best = f64::NEG_INFINITY;
    let mut second = f64::NEG_INFINITY;
    for v in x {
        if v > best {
            second = best;
            best = v;
        } else if v > second {
            second = v;
        }
    }
    if second.is_finite() {
        best - second
    } else {
        0.0
    }
}

/// Softmax entropy (nats) of state `s` at temperature `t` (> 0) under `scope`.
pub fn state_entropy(q: &QTable, s: usize, t: f64, scope: MetricScope) -> f64 {
    let x: Vec<f64> = scoped_values(q, s, scope).collect();
    softmax_entropy(&x, t)
}

/// Best minus second-best value of state `s` under `scope`.
pub fn state_gap(q: &QTable, s: usize, scope: MetricScope) -> f64 {
    top_gap(scoped_values(q, s, scope))
}

/// The best action of state `s` under `scope`.
fn best_action(q: &QTable, s: usize, scope: MetricScope) -> Option<usize> {
    match scope {
        MetricScope::AllActions => q.argmax_all(s),
        MetricScope::ChoiceStates => q.policy_greedy(s),
    }
}

/// Mean softmax entropy over the scope's states.
pub fn mean_entropy(q: &QTable, temperature: f64, scope: MetricScope) -> f64 {
    mean(scope_states(q, scope).map(|s| state_entropy(q, s, temperature, scope)))
}

/// Mean Q-gap over the scope's states.
pub fn mean_gap(q: &QTable, scope: MetricScope) -> f64 {
    mean(scope_states(q, scope).map(|s| state_gap(q, s, scope)))
}

/// L1 distance between two tables of the same shape (∞ if shapes differ).
/// Invalid entries are 0 in both, so the scope does not matter.
pub fn l1_distance(a: &QTable, b: &QTable) -> f64 {
    if a.values().len() != b.values().len() {
        return f64::INFINITY;
    }
    a.values().iter().zip(b.values()).map(|(x, y)| (x - y).abs()).sum()
}

/// Share of the scope's states whose best action is the same in `prev` and `cur`.
pub fn action_consistency(prev: &QTable, cur: &QTable, scope: MetricScope) -> f64 {
    mean(scope_states(cur, scope).map(|s| {
        if best_action(prev, s, scope) == best_action(cur, s, scope) {
            1.0
        } else {
            0.0
        }
    }))
}

/// All four metrics of snapshot `cur` after snapshot `prev`.
pub fn snapshot_metrics(prev: &QTable, cur: &QTable, temperature: f64, scope: MetricScope) -> SnapshotMetrics {
    SnapshotMetrics {
        entropy: mean_entropy(cur, temperature, scope),
        qgap: mean_gap(cur, scope),
        convergence: l1_distance(prev, cur),
        action_consistency: action_consistency(prev, cur, scope),
    }
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}
