//! Metrics of Q-table snapshots (Dolfin 2025, section IV-C4), computed over
//! the states with at least two valid actions (the only states with a choice)
//! and over their valid actions only.
//!
//! - entropy: `H(s) = −Σ_a p(a|s) ln p(a|s)` with `p(a|s) = exp(Q(s,a)/T) /
//!   Σ_b exp(Q(s,b)/T)`, averaged over the states (nats);
//! - Q-gap: `max_a Q(s,a) − max_{a ≠ argmax} Q(s,a)`, averaged;
//! - convergence: `d_L1 = Σ_s Σ_a |Q⁽ⁱ⁾(s,a) − Q⁽ⁱ⁺¹⁾(s,a)|` over all entries;
//! - action consistency: the share of the states whose greedy action
//!   ([`QTable::policy_greedy`], the action the robot's ε-greedy policy
//!   exploits) is the same in two consecutive snapshots.

use super::learner::QTable;

/// The per-snapshot metrics of one episode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SnapshotMetrics {
    /// Mean softmax entropy.
    pub entropy: f64,
    /// Mean gap between the best and second-best valid action.
    pub qgap: f64,
    /// L1 distance to the previous snapshot.
    pub convergence: f64,
    /// Share of states whose greedy action did not change.
    pub action_consistency: f64,
}

/// States with at least two valid actions.
fn choice_states(q: &QTable) -> impl Iterator<Item = usize> + '_ {
    (0..q.n_states()).filter(move |&s| q.valid_actions(s).len() >= 2)
}

/// Softmax entropy (nats) of the valid actions of state `s` at temperature
/// `t` (> 0), computed with the max subtracted for stability.
pub fn state_entropy(q: &QTable, s: usize, t: f64) -> f64 {
    let acts = q.valid_actions(s);
    if acts.len() < 2 {
        return 0.0;
    }
    let m = acts.iter().map(|&a| q.get(s, a) / t).fold(f64::NEG_INFINITY, f64::max);
    let z: f64 = acts.iter().map(|&a| (q.get(s, a) / t - m).exp()).sum();
    let log_z = z.ln();
    // H = −Σ p ln p with ln p = x − m − ln z.
    acts.iter()
        .map(|&a| {
            let lp = q.get(s, a) / t - m - log_z;
            -lp.exp() * lp
        })
        .sum()
}

/// Best minus second-best valid value of state `s` (0 with fewer than two).
pub fn state_gap(q: &QTable, s: usize) -> f64 {
    let mut best = f64::NEG_INFINITY;
    let mut second = f64::NEG_INFINITY;
    for &a in q.valid_actions(s) {
        let v = q.get(s, a);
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

/// Mean softmax entropy over the choice states.
pub fn mean_entropy(q: &QTable, temperature: f64) -> f64 {
    mean(choice_states(q).map(|s| state_entropy(q, s, temperature)))
}

/// Mean Q-gap over the choice states.
pub fn mean_gap(q: &QTable) -> f64 {
    mean(choice_states(q).map(|s| state_gap(q, s)))
}

/// L1 distance between two tables of the same shape (∞ if shapes differ).
pub fn l1_distance(a: &QTable, b: &QTable) -> f64 {
    if a.values().len() != b.values().len() {
        return f64::INFINITY;
    }
    a.values().iter().zip(b.values()).map(|(x, y)| (x - y).abs()).sum()
}

/// Share of choice states whose greedy action is the same in `prev` and `cur`.
pub fn action_consistency(prev: &QTable, cur: &QTable) -> f64 {
    mean(choice_states(cur).map(|s| if prev.policy_greedy(s) == cur.policy_greedy(s) { 1.0 } else { 0.0 }))
}

/// All four metrics of snapshot `cur` after snapshot `prev`.
pub fn snapshot_metrics(prev: &QTable, cur: &QTable, temperature: f64) -> SnapshotMetrics {
    SnapshotMetrics {
        entropy: mean_entropy(cur, temperature),
        qgap: mean_gap(cur),
        convergence: l1_distance(prev, cur),
        action_consistency: action_consistency(prev, cur),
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
