//! The buffers of a session that are as large as the world (a Q-value and a
//! "punished in this episode" mark per state–action pair, 16 880 of each in
//! the shipped Kitchen), kept per thread and reused from one session to the
//! next: a new session resets only the entries the previous one wrote,
//! instead of allocating and zeroing 150 kB per teacher. The values a
//! session sees are exactly those of fresh buffers (every Q at Q0, no mark).

use std::cell::RefCell;

use super::learner::QTable;
use super::world::World;

/// The Q-table with the pairs written since the last reset.
#[derive(Debug, Clone, Default)]
pub struct QWork {
    /// The table.
    pub table: QTable,
    q0: f64,
    written: Vec<bool>,
    written_list: Vec<u32>,
}

impl QWork {
    /// Marks pair `p` as written.
    #[inline]
    fn touch(&mut self, p: usize) {
        if !self.written[p] {
            self.written[p] = true;
            self.written_list.push(p as u32);
        }
    }

    /// The Q-learning update of [`QTable::update`], remembered for the reset.
    pub fn update(&mut self, world: &World, p: usize, r: f64, next: Option<u32>, alpha: f64, gamma: f64) {
        self.table.update(world, p, r, next, alpha, gamma);
        self.touch(p);
    }

    /// The Q-learning update of [`QTable::update_over`], remembered for the reset.
    #[inline]
    pub fn update_over(&mut self, p: usize, r: f64, next: Option<std::ops::Range<usize>>, alpha: f64, gamma: f64) {
        self.table.update_over(p, r, next, alpha, gamma);
        self.touch(p);
    }

    /// The Q-learning update of [`QTable::update_with_max`], remembered for the reset.
    #[inline]
    pub fn update_with_max(&mut self, p: usize, r: f64, next_max: Option<f64>, alpha: f64, gamma: f64) {
        self.table.update_with_max(p, r, next_max, alpha, gamma);
        self.touch(p);
    }

    /// Q(p) ← Q(p) + α (target − Q(p)) (a veto's update), remembered for the reset.
    pub fn move_toward(&mut self, p: usize, target: f64, alpha: f64) {
        self.table.q[p] += alpha * (target - self.table.q[p]);
        self.touch(p);
    }
}

/// The pairs punished in the current episode.
#[derive(Debug, Clone, Default)]
pub struct Marks {
    marked: Vec<bool>,
    list: Vec<u32>,
}

impl Marks {
    /// Whether pair `p` is marked.
    pub fn get(&self, p: usize) -> bool {
        self.marked[p]
    }

    /// Marks pair `p`.
    pub fn mark(&mut self, p: usize) {
        if !self.marked[p] {
            self.marked[p] = true;
            self.list.push(p as u32);
        }
    }

    /// Clears every mark.
    pub fn clear(&mut self) {
        for &p in &self.list {
            self.marked[p as usize] = false;
        }
        self.list.clear();
    }
}

/// The teacher's attention term e^(−t/attention_s)
/// ([`super::teacher::Population::fatigue`]) at the step onsets t = k ×
/// step_s, each computed the first time it is asked for and kept while
/// step_s and attention_s stay the same: with a fixed pace every onset but
/// those after a veto is such a multiple, so a session's exponentials are
/// computed once per thread instead of once per step. Any other t is
/// computed directly; either way the value is the same bits.
#[derive(Debug, Clone, Default)]
pub struct FatigueTable {
    step_s: f64,
    attention_s: f64,
    /// The value at k × step_s (NaN: not computed yet).
    values: Vec<f64>,
    /// The onset index after the last one asked for: the next step's onset
    /// when the pace is fixed, tried before dividing.
    next: usize,
}

/// The most onsets a [`FatigueTable`] keeps (a 30-minute session at 3 s has 601).
const FATIGUE_ONSETS: usize = 1 << 16;

impl FatigueTable {
    /// Keeps the values if `step_s` and `attention_s` are those they were computed for, else forgets them.
    fn prepare(&mut self, step_s: f64, attention_s: f64) {
        if self.step_s.to_bits() != step_s.to_bits() || self.attention_s.to_bits() != attention_s.to_bits() {
            *self = FatigueTable { step_s, attention_s, values: Vec::new(), next: 0 };
        }
        self.next = 0;
    }

    /// The k with t = k × step_s exactly, if there is one below [`FATIGUE_ONSETS`].
    #[inline]
    fn onset_index(&self, t: f64) -> Option<usize> {
        let on_grid = |k: usize| (k as f64 * self.step_s).to_bits() == t.to_bits();
        if on_grid(self.next) {
            return Some(self.next);
        }
        let k = (t / self.step_s) as usize;
        (k < FATIGUE_ONSETS && on_grid(k)).then_some(k)
    }

    /// e^(−t/attention_s) as `fatigue(t)` computes it: the kept value at
    /// the next onset or at t's, else [`FatigueTable::compute`].
    #[inline(always)]
    pub fn at(&mut self, t: f64, fatigue: impl Fn(f64) -> f64) -> f64 {
        if let Some(k) = self.onset_index(t) {
            if let Some(&v) = self.values.get(k).filter(|v| !v.is_nan()) {
                self.next = (k + 1).min(FATIGUE_ONSETS - 1);
                return v;
            }
        }
        self.compute(t, fatigue)
    }

    /// `fatigue(t)`, kept if t is an onset k × step_s.
    #[inline(never)]
    fn compute(&mut self, t: f64, fatigue: impl Fn(f64) -> f64) -> f64 {
        let v = fatigue(t);
        if let Some(k) = self.onset_index(t) {
            if k >= self.values.len() {
                self.values.resize(k + 1, f64::NAN);
            }
            self.values[k] = v;
            self.next = (k + 1).min(FATIGUE_ONSETS - 1);
        }
        v
    }
}

/// A session's reusable buffers.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// The Q-table.
    pub q: QWork,
    /// The punished pairs.
    pub marks: Marks,
    /// The attention terms at the step onsets.
    pub fatigue: FatigueTable,
}

impl Workspace {
    /// Makes the buffers those of a fresh session over `pairs` pairs with
    /// every Q at `q0`: resets the written entries, or rebuilds the buffers
    /// when the size or Q0 differs.
    pub fn prepare(&mut self, pairs: usize, q0: f64) {
        if self.q.table.q.len() != pairs || self.q.q0.to_bits() != q0.to_bits() {
            *self = Workspace {
                q: QWork { table: QTable { q: vec![q0; pairs] }, q0, written: vec![false; pairs], written_list: Vec::new() },
                marks: Marks { marked: vec![false; pairs], list: Vec::new() },
                fatigue: std::mem::take(&mut self.fatigue),
            };
            return;
        }
        for &p in &self.q.written_list {
            self.q.table.q[p as usize] = q0;
            self.q.written[p as usize] = false;
        }
        self.q.written_list.clear();
        self.marks.clear();
    }
}

thread_local! {
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// What a session needs of its [`Workspace`]: the pairs and Q0 of its
/// table, the step and attention span of its [`FatigueTable`].
#[derive(Debug, Clone, Copy)]
pub struct WorkspaceFor {
    /// The world's pairs.
    pub pairs: usize,
    /// Q0.
    pub q0: f64,
    /// The pace's step (s).
    pub step_s: f64,
    /// The teacher's attention span (s).
    pub attention_s: f64,
}

/// Runs `f` with this thread's workspace prepared for `needs` (a fresh one
/// if it is in use, e.g. by a session that called back here).
pub fn with_workspace<T>(needs: WorkspaceFor, f: impl FnOnce(&mut Workspace) -> T) -> T {
    let prepare = |ws: &mut Workspace| {
        ws.prepare(needs.pairs, needs.q0);
        ws.fatigue.prepare(needs.step_s, needs.attention_s);
    };
    WORKSPACE.with(|cell| match cell.try_borrow_mut() {
        Ok(mut ws) => {
            prepare(&mut ws);
            f(&mut ws)
        }
        Err(_) => {
            let mut ws = Workspace::default();
            prepare(&mut ws);
            f(&mut ws)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::kitchen::world::WorldOptions;

    #[test]
    fn a_prepared_workspace_is_a_fresh_one() {
        let w = World::new(WorldOptions::default());
        let mut ws = Workspace::default();
        ws.prepare(w.pairs.len(), 0.0);
        let p = w.range(0).start;
        ws.q.update(&w, p, -0.5, Some(w.pairs[p].next), 0.3, 0.95);
        ws.q.move_toward(p + 1, 1.0, 0.3);
        ws.marks.mark(p);
        assert!(ws.q.table.q[p] != 0.0 && ws.marks.get(p));
        ws.prepare(w.pairs.len(), 0.0);
        assert!(ws.q.table.q.iter().all(|&q| q.to_bits() == 0.0f64.to_bits()));
        assert!(!ws.marks.get(p));
        ws.prepare(w.pairs.len(), 0.5);
        assert!(ws.q.table.q.iter().all(|&q| q == 0.5));
    }

    #[test]
    fn the_fatigue_table_gives_the_bits_of_the_exponential() {
        let fatigue = |t: f64| (-t / 3600.0f64).exp();
        let mut table = FatigueTable::default();
        table.prepare(3.0, 3600.0);
        for t in [0.0, 3.0, 6.0, 9.0, 1797.0, 1800.0, 4.2, 3.0, 1e9, 1797.0, 12.0, f64::NAN, 0.0] {
            assert_eq!(table.at(t, fatigue).to_bits(), fatigue(t).to_bits(), "t = {t}");
        }
        assert_eq!(table.values.len(), 601, "onsets up to 600 × 3 s kept, 4.2 s and 10⁹ s not");
        table.prepare(3.0, 60.0);
        assert!(table.values.is_empty(), "another attention span forgets the values");
        let short = |t: f64| (-t / 60.0f64).exp();
        assert_eq!(table.at(30.0, short).to_bits(), short(30.0).to_bits());
    }
}
