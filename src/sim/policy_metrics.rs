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
//!
//! **Cost.** A learner calls [`snapshot_metrics`] once per episode, and an
//! episode updates only the few states it visits. [`snapshot_metrics`]
//! therefore skips what an unchanged row cannot change, with the same
//! floating-point operations in the same order as the one-metric functions
//! (so the same bits; the tests compare both paths):
//!
//! - a finite row whose values are bit for bit those of the previous snapshot
//!   adds nothing to the L1 distance (each of its terms is +0, and adding +0
//!   to the non-negative running sum leaves it as it is) and keeps its greedy
//!   action;
//! - the entropy, Q-gap and greedy action of every state are remembered per
//!   thread with the row they were computed from (they depend on the row's
//!   values, the layout, the action filter and T only), and reused while the
//!   row stays the same: when the remembered row is bit for bit `prev`'s and
//!   `prev`'s is `cur`'s. For a learner `prev` is the snapshot of the
//!   previous call, so only the rows the episode changed are recomputed (about
//!   5 of the handover table's 17 states per episode). The scope is part of
//!   what the memo remembers.

use std::cell::RefCell;

use serde::{Deserialize, Serialize};

use super::learner::QTable;
/// The states and actions the snapshot metrics of Q-tables range over
/// (a study file's `metrics.scope`, e.g. `[handover.metrics] scope`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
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

/// Action indices 0, 1, …: the entries [`MetricScope::AllActions`] reads of
/// a row (rows wider than this are read through [`scoped`]'s fallback).
const ALL_ACTIONS: [usize; 32] = {
    let mut a = [0usize; 32];
    let mut i = 0;
    while i < 32 {
        a[i] = i;
        i += 1;
    }
    a
};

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

/// The entries of state `s` a scope reads: every action, or the valid
/// actions of a state with a choice (none for a state without one, whose
/// entropy and gap are then 0). `None` for a table wider than
/// [`ALL_ACTIONS`] under [`MetricScope::AllActions`].
fn scoped(q: &QTable, s: usize, scope: MetricScope) -> Option<&[usize]> {
    match scope {
        MetricScope::AllActions => ALL_ACTIONS.get(..q.n_actions()),
        MetricScope::ChoiceStates => Some(if q.valid_actions(s).len() >= 2 { q.valid_actions(s) } else { &[] }),
    }
}

/// The states a scope averages over.
fn scope_states(q: &QTable, scope: MetricScope) -> impl Iterator<Item = usize> + '_ {
    let (all, choice): (std::ops::Range<usize>, &[usize]) = match scope {
        MetricScope::AllActions => (0..q.n_states(), &[]),
        MetricScope::ChoiceStates => (0..0, q.choice_states()),
    };
    all.chain(choice.iter().copied())
}

/// The best action of state `s` under `scope`.
fn best_action(q: &QTable, s: usize, scope: MetricScope) -> Option<usize> {
    match scope {
        MetricScope::AllActions => q.argmax_all(s),
        MetricScope::ChoiceStates => q.policy_greedy(s),
    }
}

/// Softmax entropy (nats) of state `s` at temperature `t` (> 0) under `scope`.
pub fn state_entropy(q: &QTable, s: usize, t: f64, scope: MetricScope) -> f64 {
    match scoped(q, s, scope) {
        Some(acts) => row_entropy(q.row(s), acts, t),
        None => {
            let acts: Vec<usize> = (0..q.n_actions()).collect();
            row_entropy(q.row(s), &acts, t)
        }
    }
}

/// [`state_entropy`] of the entries `acts` of `row`:
/// `x_a = row[a] / t`, `m = max_a x_a`, `ln z = ln Σ_a exp(x_a − m)`, and
/// `H = −Σ_a p_a ln p_a` with `ln p_a = x_a − m − ln z`.
fn row_entropy(row: &[f64], acts: &[usize], t: f64) -> f64 {
    if acts.len() < 2 {
        return 0.0;
    }
    let x = |a: usize| row.get(a).copied().unwrap_or(0.0) / t;
    let m = acts.iter().map(|&a| x(a)).fold(f64::NEG_INFINITY, f64::max);
    let z: f64 = acts.iter().map(|&a| (x(a) - m).exp()).sum();
    let log_z = z.ln();
    acts.iter()
        .map(|&a| {
            let lp = x(a) - m - log_z;
            -lp.exp() * lp
        })
        .sum()
}

/// Best minus second-best value of state `s` under `scope` (0 with fewer
/// than two values).
pub fn state_gap(q: &QTable, s: usize, scope: MetricScope) -> f64 {
    match scoped(q, s, scope) {
        Some(acts) => row_gap(q.row(s), acts),
        None => {
            let acts: Vec<usize> = (0..q.n_actions()).collect();
            row_gap(q.row(s), &acts)
        }
    }
}

/// [`state_gap`] of the entries `acts` of `row`.
fn row_gap(row: &[f64], acts: &[usize]) -> f64 {
    let mut best = f64::NEG_INFINITY;
    let mut second = f64::NEG_INFINITY;
    for &a in acts {
        let v = row.get(a).copied().unwrap_or(0.0);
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

/// What the Q-gap and the convergence of a snapshot are computed on.
///
/// Section IV-C4 writes both on the Q-values: `gap(s) = max_a Q(s,a) −
/// max_{a ≠ argmax} Q(s,a)` and `d_L1 = Σ_s Σ_a |Q⁽ⁱ⁾(s,a) − Q⁽ⁱ⁺¹⁾(s,a)|`
/// ([`MetricBasis::QValues`]). [`MetricBasis::Policy`] computes them on the
/// softmax policy `p(a|s)` of the entropy instead (the gap between the two
/// most probable actions, the L1 distance between consecutive policies), a
/// reading of "confidence in the policy" and "a more stable (converged)
/// policy" that does not grow with the scale of the values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MetricBasis {
    /// The Q-values, as section IV-C4's formulas.
    #[default]
    QValues,
    /// The softmax probabilities at the entropy's temperature.
    Policy,
}

/// The softmax probabilities `p(a|s) ∝ exp(Q(s,a)/t)` of the entries `acts`
/// of `row`, in the order of `acts` (empty for fewer than two entries, whose
/// gap and distance are then 0 as for the Q-values).
fn row_policy(row: &[f64], acts: &[usize], t: f64) -> Vec<f64> {
    if acts.len() < 2 {
        return Vec::new();
    }
    let x = |a: usize| row.get(a).copied().unwrap_or(0.0) / t;
    let m = acts.iter().map(|&a| x(a)).fold(f64::NEG_INFINITY, f64::max);
    let e: Vec<f64> = acts.iter().map(|&a| (x(a) - m).exp()).collect();
    let z: f64 = e.iter().sum();
    e.into_iter().map(|v| v / z).collect()
}

/// The entries of state `s` under `scope` (every action when a table is
/// wider than [`ALL_ACTIONS`]).
fn scoped_or_all(q: &QTable, s: usize, scope: MetricScope) -> Vec<usize> {
    scoped(q, s, scope).map_or_else(|| (0..q.n_actions()).collect(), <[usize]>::to_vec)
}

/// Mean over the scope's states of the gap between the two most probable
/// actions of the softmax policy at temperature `t`.
pub fn mean_policy_gap(q: &QTable, t: f64, scope: MetricScope) -> f64 {
    mean(scope_states(q, scope).map(|s| {
        let p = row_policy(q.row(s), &scoped_or_all(q, s, scope), t);
        let idx: Vec<usize> = (0..p.len()).collect();
        row_gap(&p, &idx)
    }))
}

/// `Σ_s Σ_a |p_prev(a|s) − p_cur(a|s)|` over the scope's states and entries:
/// the L1 distance between two softmax policies at temperature `t` (∞ if the
/// tables' shapes differ).
pub fn policy_l1_distance(prev: &QTable, cur: &QTable, t: f64, scope: MetricScope) -> f64 {
    if prev.values().len() != cur.values().len() {
        return f64::INFINITY;
    }
    scope_states(cur, scope)
        .map(|s| {
            let acts = scoped_or_all(cur, s, scope);
            let a = row_policy(prev.row(s), &acts, t);
            let b = row_policy(cur.row(s), &acts, t);
            a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum::<f64>()
        })
        .sum()
}

/// [`snapshot_metrics`] with the Q-gap and convergence on `basis`.
pub fn snapshot_metrics_on(
    prev: &QTable,
    cur: &QTable,
    temperature: f64,
    scope: MetricScope,
    basis: MetricBasis,
) -> SnapshotMetrics {
    let sm = snapshot_metrics(prev, cur, temperature, scope);
    match basis {
        MetricBasis::QValues => sm,
        MetricBasis::Policy => SnapshotMetrics {
            qgap: mean_policy_gap(cur, temperature, scope),
            convergence: policy_l1_distance(prev, cur, temperature, scope),
            ..sm
        },
    }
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

/// All four metrics of snapshot `cur` after snapshot `prev`: the values of
/// [`mean_entropy`], [`mean_gap`], [`l1_distance`] and
/// [`action_consistency`], bit for bit, computed as the module docs describe.
pub fn snapshot_metrics(prev: &QTable, cur: &QTable, temperature: f64, scope: MetricScope) -> SnapshotMetrics {
    // The shortcuts need both tables on one layout and one action filter; an
    // empty table would make the L1 sum's starting value visible.
    if !prev.same_layout(cur)
        || prev.filter() != cur.filter()
        || cur.values().is_empty()
        || (scope == MetricScope::AllActions && cur.n_actions() > ALL_ACTIONS.len())
    {
        return snapshot_metrics_direct(prev, cur, temperature, scope);
    }
    RECENT
        .with(|memo| memo.try_borrow_mut().map(|mut memo| incremental(&mut memo, prev, cur, temperature, scope)).ok())
        .unwrap_or_else(|| snapshot_metrics_direct(prev, cur, temperature, scope))
}

/// [`snapshot_metrics`] as the composition of the one-metric functions.
fn snapshot_metrics_direct(prev: &QTable, cur: &QTable, temperature: f64, scope: MetricScope) -> SnapshotMetrics {
    SnapshotMetrics {
        entropy: mean_entropy(cur, temperature, scope),
        qgap: mean_gap(cur, scope),
        convergence: l1_distance(prev, cur),
        action_consistency: action_consistency(prev, cur, scope),
    }
}

/// What is remembered per thread of the last table seen (see the module
/// docs): its rows and, per state, the metrics computed from them.
#[derive(Default)]
struct StateMemo {
    /// A table of the layout and action filter the entries belong to (its
    /// values are not used; holding it keeps the layout alive, so that a later
    /// layout cannot be mistaken for it).
    shape: Option<QTable>,
    /// `T` as bits.
    temperature: u64,
    /// The scope the entries were computed under.
    scope: MetricScope,
    /// The remembered rows, row-major as [`QTable::values`].
    rows: Vec<f64>,
    /// Per state.
    states: Vec<StateEntry>,
}

/// The remembered metrics of one state, and the comparisons of its rows made
/// by the current call.
#[derive(Debug, Clone, Copy, Default)]
struct StateEntry {
    /// Whether `entropy`, `gap` and `greedy` are those of the remembered row.
    known: bool,
    /// [`state_entropy`] of the remembered row.
    entropy: f64,
    /// [`state_gap`] of the remembered row.
    gap: f64,
    /// The best action of the remembered row under the memo's scope.
    greedy: Option<usize>,
    /// This call: `prev`'s row is `cur`'s, bit for bit.
    unchanged: bool,
    /// This call: the remembered row was `prev`'s.
    remembered_prev: bool,
}

impl StateMemo {
    /// Forgets everything unless it belongs to `cur`'s layout and filter, to
    /// temperature `t` and to `scope`.
    fn adopt(&mut self, cur: &QTable, t: f64, scope: MetricScope) {
        let same = self.shape.as_ref().is_some_and(|m| m.same_layout(cur) && m.filter() == cur.filter());
        if same && self.temperature == t.to_bits() && self.scope == scope {
            return;
        }
        self.shape = Some(cur.clone());
        self.temperature = t.to_bits();
        self.scope = scope;
        self.rows.clear();
        self.rows.extend_from_slice(cur.values());
        self.states.clear();
        self.states.resize(cur.n_states(), StateEntry::default());
    }
}

thread_local! {
    static RECENT: RefCell<StateMemo> = RefCell::new(StateMemo::default());
}

/// [`snapshot_metrics`] for two tables of one layout and filter, reusing
/// `memo` for unchanged rows (see the module docs).
fn incremental(
    memo: &mut StateMemo,
    prev: &QTable,
    cur: &QTable,
    temperature: f64,
    scope: MetricScope,
) -> SnapshotMetrics {
    memo.adopt(cur, temperature, scope);
    let convergence = match cur.n_actions() {
        // the handover table's width
        8 => scan_rows::<8>(prev.values(), cur.values(), &mut memo.rows, &mut memo.states),
        n => scan_rows_any(prev.values(), cur.values(), &mut memo.rows, &mut memo.states, n),
    };
    let Some(convergence) = convergence else {
        return snapshot_metrics_direct(prev, cur, temperature, scope);
    };

    let (mut entropy, mut gap, mut consistent, mut count) = (0.0, 0.0, 0.0, 0usize);
    for s in scope_states(cur, scope) {
        let (Some(e), Some(acts)) = (memo.states.get_mut(s), scoped(cur, s, scope)) else {
            return snapshot_metrics_direct(prev, cur, temperature, scope);
        };
        // prev's best action, if the remembered row was prev's
        let prev_best = if e.unchanged || !(e.known && e.remembered_prev) { None } else { Some(e.greedy) };
        // the remembered row is cur's if it is prev's and prev's is cur's (a
        // row remembered from another table than prev counts as unknown)
        if !(e.known && e.remembered_prev && e.unchanged) {
            let row = cur.row(s);
            *e = StateEntry {
                known: true,
                entropy: row_entropy(row, acts, temperature),
                gap: row_gap(row, acts),
                greedy: best_action(cur, s, scope),
                ..*e
            };
        }
        entropy += e.entropy;
        gap += e.gap;
        let same_best = e.unchanged || prev_best.unwrap_or_else(|| best_action(prev, s, scope)) == e.greedy;
        consistent += if same_best { 1.0 } else { 0.0 };
        count += 1;
    }
    let share = |sum: f64| if count == 0 { 0.0 } else { sum / count as f64 };
    SnapshotMetrics { entropy: share(entropy), qgap: share(gap), convergence, action_consistency: share(consistent) }
}

/// One row of the scan: compares `p` (prev) with `c` (cur) and `m` (the
/// remembered row) with `p`, bit for bit, into `e`; adds the row's L1 terms
/// `|p − c|` to `l1` unless the row is unchanged and finite; remembers `c`
/// in `m`.
#[inline(always)]
fn scan_row(p: &[f64], c: &[f64], m: &mut [f64], e: &mut StateEntry, l1: &mut f64) {
    // one pass, no early exit
    let (mut since_prev, mut prev_memo, mut finite) = (0u64, 0u64, true);
    for ((x, y), z) in p.iter().zip(c).zip(m.iter()) {
        since_prev |= x.to_bits() ^ y.to_bits();
        prev_memo |= z.to_bits() ^ x.to_bits();
        finite &= y.is_finite();
    }
    (e.unchanged, e.remembered_prev) = (since_prev == 0, prev_memo == 0);
    if !(e.unchanged && finite) {
        for (x, y) in p.iter().zip(c) {
            *l1 += (x - y).abs();
        }
    }
    if !(e.unchanged && e.remembered_prev) {
        m.copy_from_slice(c);
    }
}

/// The scan of every row ([`scan_row`]), returning the L1 distance
/// `Σ |prev − cur|` in row-major order (skipped rows add +0, which leaves the
/// non-negative sum as it is); `None` if the shapes differ. Rows of `W`
/// actions, a width known at compile time, for which the row loops unroll.
fn scan_rows<const W: usize>(prev: &[f64], cur: &[f64], memo: &mut [f64], states: &mut [StateEntry]) -> Option<f64> {
    let ((p, []), (c, []), (m, [])) = (prev.as_chunks::<W>(), cur.as_chunks::<W>(), memo.as_chunks_mut::<W>()) else {
        return None;
    };
    if p.len() != c.len() || m.len() != c.len() || states.len() != c.len() {
        return None;
    }
    let mut l1 = 0.0;
    for (((p, c), m), e) in p.iter().zip(c).zip(m).zip(states) {
        scan_row(p, c, m, e, &mut l1);
    }
    Some(l1)
}

/// [`scan_rows`] for rows of any width `n` ≥ 1.
fn scan_rows_any(prev: &[f64], cur: &[f64], memo: &mut [f64], states: &mut [StateEntry], n: usize) -> Option<f64> {
    if n == 0 || prev.len() != cur.len() || memo.len() != cur.len() || states.len() * n != cur.len() {
        return None;
    }
    let mut l1 = 0.0;
    let rows = prev.chunks_exact(n).zip(cur.chunks_exact(n)).zip(memo.chunks_exact_mut(n));
    for (((p, c), m), e) in rows.zip(states) {
        scan_row(p, c, m, e, &mut l1);
    }
    Some(l1)
}

/// The plain mean Σx / n of a run's per-episode metrics, 0 for no value
/// (a single-episode run has no pair of snapshots). The simulators' one
/// mean; it sums in one pass, as the committed cohorts were simulated, where
/// [`crate::stats::descriptive::mean`] refines the sum and rejects no value.
pub(crate) fn mean(values: impl IntoIterator<Item = f64>) -> f64 {
    let (sum, n) = values.into_iter().fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

#[cfg(test)]
mod tests {
    use rand::RngExt;

    use super::*;
    use crate::sim::engine::stream_rng;
    use crate::sim::learner::{ActionFilter, PhaseSpace};

    /// 17 states × 8 actions with phases of 1, 2, 2 and 3 actions (the
    /// handover layout).
    fn wide() -> PhaseSpace {
        let mut phase_of_state = vec![0, 1, 1, 1, 1];
        phase_of_state.extend([2; 6]);
        phase_of_state.extend([3; 6]);
        PhaseSpace {
            phase_of_state,
            actions_of_phase: vec![vec![0], vec![1, 2], vec![3, 4], vec![5, 6, 7]],
            n_actions: 8,
        }
    }

    /// 4 states × 3 actions, one state without a choice.
    fn narrow() -> PhaseSpace {
        PhaseSpace { phase_of_state: vec![0, 1, 1, 0], actions_of_phase: vec![vec![2], vec![0, 1, 2]], n_actions: 3 }
    }

    fn bits(m: SnapshotMetrics) -> [u64; 4] {
        [m.entropy, m.qgap, m.convergence, m.action_consistency].map(f64::to_bits)
    }

    /// A value for a Q-table entry: mostly ordinary, sometimes a tie, a signed
    /// zero or a non-finite value.
    fn value(rng: &mut impl RngExt) -> f64 {
        match rng.random_range(0..40) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => -0.0,
            4..=7 => 0.5,
            _ => rng.random::<f64>() * 4.0 - 2.0,
        }
    }

    /// A learner's sequence of snapshots: a few entries change per episode.
    struct Learner {
        prev: QTable,
        cur: QTable,
    }

    impl Learner {
        fn new(space: &PhaseSpace, filter: ActionFilter, rng: &mut impl RngExt) -> Learner {
            let mut q = QTable::zeros(space).with_filter(filter);
            q.init_uniform(0.01, rng);
            Learner { prev: q.clone(), cur: q }
        }

        fn episode(&mut self, rng: &mut impl RngExt, special: bool) {
            self.prev.clone_from(&self.cur);
            for _ in 0..rng.random_range(0..5) {
                let s = rng.random_range(0..self.cur.n_states());
                let a = rng.random_range(0..self.cur.n_actions());
                let v = if special { value(rng) } else { rng.random::<f64>() };
                self.cur.set(s, a, v);
            }
        }
    }

    #[test]
    fn snapshot_metrics_are_the_one_metric_functions_bit_for_bit() {
        let mut rng = stream_rng(42, 0, 0);
        let spaces = [wide(), narrow()];
        let filters = [ActionFilter::RejectInvalid, ActionFilter::ValidOnly];
        let mut learners: Vec<Learner> =
            (0..6).map(|i| Learner::new(&spaces[i % 2], filters[(i / 2) % 2], &mut rng)).collect();
        let mut checked = 0;
        for step in 0..4000 {
            // mostly one learner for a while (the memo's case), sometimes another
            let i = if rng.random_range(0..10) == 0 { rng.random_range(0..learners.len()) } else { (step / 200) % 6 };
            let t = if step % 700 < 650 { 1.0 } else { 0.3 };
            let l = &mut learners[i];
            l.episode(&mut rng, step % 3 == 0);
            // mostly one scope, sometimes the other (the memo forgets on a change)
            let scope = if step % 500 < 450 { MetricScope::AllActions } else { MetricScope::ChoiceStates };
            let got = snapshot_metrics(&l.prev, &l.cur, t, scope);
            let want = snapshot_metrics_direct(&l.prev, &l.cur, t, scope);
            assert_eq!(bits(got), bits(want), "step {step}, learner {i}, {scope:?}: {got:?} vs {want:?}");
            checked += 1;
        }
        // unrelated tables of one layout, and of two layouts
        for _ in 0..200 {
            let a = &learners[rng.random_range(0..learners.len())].cur;
            let b = &learners[rng.random_range(0..learners.len())].cur;
            for scope in [MetricScope::AllActions, MetricScope::ChoiceStates] {
                assert_eq!(bits(snapshot_metrics(a, b, 1.0, scope)), bits(snapshot_metrics_direct(a, b, 1.0, scope)));
            }
            checked += 1;
        }
        assert_eq!(checked, 4200);
    }

    #[test]
    fn an_unchanged_table_has_no_distance_and_keeps_its_actions() {
        let mut rng = stream_rng(7, 0, 0);
        let l = Learner::new(&wide(), ActionFilter::RejectInvalid, &mut rng);
        let m = snapshot_metrics(&l.cur, &l.cur, 1.0, MetricScope::ChoiceStates);
        assert_eq!(m.convergence.to_bits(), 0f64.to_bits());
        assert_eq!(m.action_consistency, 1.0);
        // near-uniform values: the entropy is close to ln 2 / ln 3 per state
        let h = (10.0 * 2f64.ln() + 6.0 * 3f64.ln()) / 16.0;
        assert!((m.entropy - h).abs() < 1e-3, "{}", m.entropy);
        // over all 8 actions of all 17 states: close to ln 8
        let m = snapshot_metrics(&l.cur, &l.cur, 1.0, MetricScope::AllActions);
        assert_eq!((m.convergence, m.action_consistency), (0.0, 1.0));
        assert!((m.entropy - 8f64.ln()).abs() < 1e-3, "{}", m.entropy);
    }
}
