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

/// A session's reusable buffers.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    /// The Q-table.
    pub q: QWork,
    /// The punished pairs.
    pub marks: Marks,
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

/// Runs `f` with this thread's workspace prepared for `pairs` pairs at `q0`
/// (a fresh one if it is in use, e.g. by a session that called back here).
pub fn with_workspace<T>(pairs: usize, q0: f64, f: impl FnOnce(&mut Workspace) -> T) -> T {
    WORKSPACE.with(|cell| match cell.try_borrow_mut() {
        Ok(mut ws) => {
            ws.prepare(pairs, q0);
            f(&mut ws)
        }
        Err(_) => {
            let mut ws = Workspace::default();
            ws.prepare(pairs, q0);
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
}
