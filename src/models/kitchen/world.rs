//! The Kitchen of Sophie's World (Thomaz, Hoffman & Breazeal, "Real-Time
//! Interactive Reinforcement Learning for Robots", 2005; §Sophie's MDP, §The
//! Kitchen World) as a deterministic MDP, enumerated once.
//!
//! A state s(l_a, l_o1 … l_o5, ω) is the place the agent faces (Shelf, Table,
//! Oven), the location of each of the five objects (a place or the agent's
//! hands, "at most one thing at a time") and the object configuration ω:
//! the Bowl's state (empty, flour, eggs, unstirred, stirred) and the Tray's
//! (empty, batter, baked). S0: every object on the Shelf, the agent faces it.
//!
//! The legal actions of a state (open point E10 of the study's spec): GO
//! left and GO right; with empty hands PICK-UP o for each o at the place;
//! holding o, PUT-DOWN o and USE o on each object at the place. The
//! transition T is a function; the choices of the spec are options of
//! [`WorldOptions`]:
//!
//! - topology (E1): a ring, right = Shelf → Table → Oven → Shelf, or a line
//!   Shelf – Table – Oven whose end GOs change nothing;
//! - where USE works (E2): at the Table only (the paper's 28-action example
//!   is then a shortest path) or anywhere (15 actions);
//! - USE (E3): Flour or Eggs on an `empty` Bowl puts it in, the other
//!   ingredient on a single-ingredient Bowl makes it `unstirred`, the Spoon
//!   on an `unstirred` Bowl makes it `stirred`, a `stirred` Bowl on an
//!   `empty` Tray fills it with batter (the Bowl becomes `empty`, E4, or
//!   stays `stirred`); anything else is a same-state transition;
//! - the goal (E5): PUT-DOWN of a Tray holding batter in the Oven bakes it;
//! - disasters (E6): PUT-DOWN of a listed object in the Oven (optionally an
//!   empty Tray too). Goal and disasters end the episode; the next state is S0.
//!
//! The reachable graph from S0 is enumerated by breadth-first search and
//! indexed densely (S0 = 0); each state's legal actions are a contiguous
//! slice of [`World::pairs`], so a Q-table is one flat vector over the
//! state–action pairs. d(s), the number of actions on a shortest path from
//! s to the goal (disaster transitions excluded), comes from a backward
//! breadth-first search.

use std::collections::VecDeque;
use std::fmt;

/// The three places the agent can face.
pub const PLACES: [&str; 3] = ["Shelf", "Table", "Oven"];
/// The five objects, in the order of the state's object locations.
pub const OBJECTS: [&str; 5] = ["Flour", "Eggs", "Spoon", "Bowl", "Tray"];
/// The Bowl's object states.
pub const BOWL_STATES: [&str; 5] = ["empty", "flour", "eggs", "unstirred", "stirred"];
/// The Tray's object states.
pub const TRAY_STATES: [&str; 3] = ["empty", "batter", "baked"];

/// Place indices.
pub const SHELF: u8 = 0;
/// The Table.
pub const TABLE: u8 = 1;
/// The Oven.
pub const OVEN: u8 = 2;
/// An object's location when the agent holds it.
pub const HELD: u8 = 3;

/// Object indices.
pub const FLOUR: u8 = 0;
/// Eggs.
pub const EGGS: u8 = 1;
/// The Spoon.
pub const SPOON: u8 = 2;
/// The Bowl.
pub const BOWL: u8 = 3;
/// The Tray.
pub const TRAY: u8 = 4;

const BOWL_EMPTY: u8 = 0;
const BOWL_FLOUR: u8 = 1;
const BOWL_EGGS: u8 = 2;
const BOWL_UNSTIRRED: u8 = 3;
const BOWL_STIRRED: u8 = 4;
const TRAY_EMPTY: u8 = 0;
const TRAY_BATTER: u8 = 1;
const TRAY_BAKED: u8 = 2;

/// Where the Shelf, Table and Oven stand around the agent (E1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Topology {
    /// A ring: right is Shelf → Table → Oven → Shelf.
    #[default]
    Ring,
    /// A line Shelf – Table – Oven: GO left at the Shelf and GO right at
    /// the Oven change nothing.
    Line,
}

/// Where USE has an effect (E2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UseLocation {
    /// Only when the agent faces the Table.
    #[default]
    Table,
    /// At any place.
    Anywhere,
}

/// The world's open choices.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WorldOptions {
    /// E1.
    pub topology: Topology,
    /// E2.
    pub use_location: UseLocation,
    /// E4: the Bowl stays `stirred` after filling the Tray (instead of `empty`).
    pub bowl_stays_stirred: bool,
    /// E6: an empty Tray put down in the Oven is a disaster.
    pub empty_tray_disaster: bool,
    /// E6: the objects whose PUT-DOWN in the Oven is a disaster (indices of [`OBJECTS`], not the Tray).
    pub disasters: Vec<u8>,
}

impl Default for WorldOptions {
    fn default() -> Self {
        WorldOptions {
            topology: Topology::Ring,
            use_location: UseLocation::Table,
            bowl_stays_stirred: false,
            empty_tray_disaster: false,
            disasters: vec![FLOUR, EGGS, SPOON, BOWL],
        }
    }
}

/// A state of the Kitchen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct State {
    /// The place the agent faces.
    pub agent: u8,
    /// Each object's location (a place or [`HELD`]).
    pub loc: [u8; 5],
    /// The Bowl's state.
    pub bowl: u8,
    /// The Tray's state.
    pub tray: u8,
}

impl State {
    /// S0: all objects on the Shelf, the agent faces the Shelf, Bowl and Tray empty.
    pub const START: State = State { agent: SHELF, loc: [SHELF; 5], bowl: BOWL_EMPTY, tray: TRAY_EMPTY };

    /// A 17-bit key: 2 bits agent, 2 bits per object, 3 bits Bowl, 2 bits Tray.
    fn key(&self) -> usize {
        let mut k = self.agent as usize;
        for (i, &l) in self.loc.iter().enumerate() {
            k |= (l as usize) << (2 + 2 * i);
        }
        k | (self.bowl as usize) << 12 | (self.tray as usize) << 15
    }

    /// The object the agent holds.
    pub fn held(&self) -> Option<u8> {
        self.loc.iter().position(|&l| l == HELD).map(|i| i as u8)
    }
}

impl fmt::Display for State {
    /// `Shelf|Shelf,Shelf,Shelf,Shelf,Shelf|empty|empty`: agent, the five
    /// object locations, Bowl, Tray.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = |l: u8| if l == HELD { "Agent" } else { PLACES[l as usize] };
        write!(f, "{}|", place(self.agent))?;
        for (i, &l) in self.loc.iter().enumerate() {
            write!(f, "{}{}", if i > 0 { "," } else { "" }, place(l))?;
        }
        write!(f, "|{}|{}", BOWL_STATES[self.bowl as usize], TRAY_STATES[self.tray as usize])
    }
}

/// An action: GO left/right, PICK-UP o, PUT-DOWN o, USE o on o′.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Action {
    /// GO left.
    Left,
    /// GO right.
    Right,
    /// PICK-UP an object at the place.
    PickUp(u8),
    /// PUT-DOWN the held object.
    PutDown(u8),
    /// USE the held object on an object at the place.
    Use(u8, u8),
}

impl Action {
    /// A dense code 0–36 (Left, Right, 5 PICK-UPs, 5 PUT-DOWNs, 25 USEs).
    pub fn code(self) -> u8 {
        match self {
            Action::Left => 0,
            Action::Right => 1,
            Action::PickUp(o) => 2 + o,
            Action::PutDown(o) => 7 + o,
            Action::Use(o, t) => 12 + 5 * o + t,
        }
    }

    /// The action of a code of [`Action::code`].
    pub fn from_code(c: u8) -> Action {
        match c {
            0 => Action::Left,
            1 => Action::Right,
            2..=6 => Action::PickUp(c - 2),
            7..=11 => Action::PutDown(c - 7),
            _ => Action::Use((c - 12) / 5, (c - 12) % 5),
        }
    }

    /// The action undoing this one, if it has one (GO left ↔ GO right,
    /// PICK-UP o ↔ PUT-DOWN o; USE has none).
    pub fn inverse(self) -> Option<Action> {
        match self {
            Action::Left => Some(Action::Right),
            Action::Right => Some(Action::Left),
            Action::PickUp(o) => Some(Action::PutDown(o)),
            Action::PutDown(o) => Some(Action::PickUp(o)),
            Action::Use(..) => None,
        }
    }

    /// Whether this is a USE.
    pub fn is_use(self) -> bool {
        matches!(self, Action::Use(..))
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Action::Left => write!(f, "GO left"),
            Action::Right => write!(f, "GO right"),
            Action::PickUp(o) => write!(f, "PICK-UP {}", OBJECTS[o as usize]),
            Action::PutDown(o) => write!(f, "PUT-DOWN {}", OBJECTS[o as usize]),
            Action::Use(o, t) => write!(f, "USE {} on {}", OBJECTS[o as usize], OBJECTS[t as usize]),
        }
    }
}

/// How a transition ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// A non-terminal state.
    Step,
    /// The goal: the episode ends, the next state is S0.
    Goal,
    /// A disaster: the episode ends, the next state is S0.
    Disaster,
}

impl Outcome {
    /// `step`, `goal`, `disaster`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Step => "step",
            Outcome::Goal => "goal",
            Outcome::Disaster => "disaster",
        }
    }

    /// Goal or disaster.
    pub fn terminal(self) -> bool {
        self != Outcome::Step
    }
}

/// What a transition does: the outcome and the state it leads to (for a
/// terminal one, the state before the reset to S0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Transition {
    /// Goal, disaster or neither.
    pub outcome: Outcome,
    /// The state entered (before any reset).
    pub state: State,
}

fn go(options: &WorldOptions, place: u8, right: bool) -> u8 {
    match (options.topology, right) {
        (Topology::Ring, true) => (place + 1) % 3,
        (Topology::Ring, false) => (place + 2) % 3,
        (Topology::Line, true) => (place + 1).min(OVEN),
        (Topology::Line, false) => place.saturating_sub(1),
    }
}

/// The legal actions of `s` (E10), in code order.
pub fn legal_actions(s: &State) -> Vec<Action> {
    let mut out = vec![Action::Left, Action::Right];
    let here = |o: usize| s.loc[o] == s.agent;
    match s.held() {
        None => out.extend((0..5).filter(|&o| here(o)).map(|o| Action::PickUp(o as u8))),
        Some(h) => {
            out.push(Action::PutDown(h));
            out.extend((0..5).filter(|&o| here(o)).map(|o| Action::Use(h, o as u8)));
        }
    }
    out.sort_by_key(|a| a.code());
    out
}

/// T(s, a) for a legal `a` (the paper's deterministic transition function).
pub fn transition(options: &WorldOptions, s: &State, a: Action) -> Transition {
    let mut n = *s;
    let step = |n: State| Transition { outcome: Outcome::Step, state: n };
    match a {
        Action::Left | Action::Right => {
            n.agent = go(options, s.agent, a == Action::Right);
            step(n)
        }
        Action::PickUp(o) => {
            n.loc[o as usize] = HELD;
            step(n)
        }
        Action::PutDown(o) => {
            n.loc[o as usize] = s.agent;
            if s.agent != OVEN {
                return step(n);
            }
            let outcome = if o == TRAY {
                match s.tray {
                    TRAY_BATTER => {
                        n.tray = TRAY_BAKED;
                        Outcome::Goal
                    }
                    _ if options.empty_tray_disaster => Outcome::Disaster,
                    _ => Outcome::Step,
                }
            } else if options.disasters.contains(&o) {
                Outcome::Disaster
            } else {
                Outcome::Step
            };
            Transition { outcome, state: n }
        }
        Action::Use(o, t) => {
            if options.use_location == UseLocation::Table && s.agent != TABLE {
                return step(n);
            }
            match (o, t) {
                (FLOUR, BOWL) | (EGGS, BOWL) => {
                    let own = if o == FLOUR { BOWL_FLOUR } else { BOWL_EGGS };
                    let other = if o == FLOUR { BOWL_EGGS } else { BOWL_FLOUR };
                    if s.bowl == BOWL_EMPTY {
                        n.bowl = own;
                    } else if s.bowl == other {
                        n.bowl = BOWL_UNSTIRRED;
                    }
                }
                (SPOON, BOWL) if s.bowl == BOWL_UNSTIRRED => n.bowl = BOWL_STIRRED,
                (BOWL, TRAY) if s.bowl == BOWL_STIRRED && s.tray == TRAY_EMPTY => {
                    n.tray = TRAY_BATTER;
                    if !options.bowl_stays_stirred {
                        n.bowl = BOWL_EMPTY;
                    }
                }
                _ => {}
            }
            step(n)
        }
    }
}

/// One legal state–action pair of the reachable graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pair {
    /// The action.
    pub action: Action,
    /// The index of the next state (S0 = 0 after a goal or a disaster).
    pub next: u32,
    /// Goal, disaster or neither.
    pub outcome: Outcome,
}

/// The reachable graph of the Kitchen under some [`WorldOptions`].
#[derive(Debug, Clone)]
pub struct World {
    /// The options it was built with.
    pub options: WorldOptions,
    /// The reachable non-terminal states; S0 is index 0.
    pub states: Vec<State>,
    /// State i's pairs are `pairs[offsets[i]..offsets[i + 1]]`.
    pub offsets: Vec<u32>,
    /// Every legal pair, grouped by state.
    pub pairs: Vec<Pair>,
    /// d(s): actions on a shortest path to the goal (`u16::MAX` if none).
    pub distance: Vec<u16>,
    /// Distinct goal states (before the reset) entered by some pair.
    pub goal_states: usize,
    /// Distinct disaster states entered by some pair.
    pub disaster_states: usize,
}

/// The number of states a 17-bit [`State::key`] can name.
const KEYS: usize = 1 << 17;

impl World {
    /// Enumerates the states reachable from S0 under `options` (breadth
    /// first, so indices grow with the distance from S0) and d(s).
    pub fn new(options: WorldOptions) -> World {
        let mut index = vec![u32::MAX; KEYS];
        let mut states = vec![State::START];
        index[State::START.key()] = 0;
        let mut offsets = vec![0u32];
        let mut pairs = Vec::new();
        let mut goals = std::collections::BTreeSet::new();
        let mut disasters = std::collections::BTreeSet::new();
        let mut i = 0;
        while i < states.len() {
            let s = states[i];
            for a in legal_actions(&s) {
                let t = transition(&options, &s, a);
                let next = match t.outcome {
                    Outcome::Step => {
                        let k = t.state.key();
                        if index[k] == u32::MAX {
                            index[k] = states.len() as u32;
                            states.push(t.state);
                        }
                        index[k]
                    }
                    Outcome::Goal => {
                        goals.insert(t.state.key());
                        0
                    }
                    Outcome::Disaster => {
                        disasters.insert(t.state.key());
                        0
                    }
                };
                pairs.push(Pair { action: a, next, outcome: t.outcome });
            }
            offsets.push(pairs.len() as u32);
            i += 1;
        }
        let distance = distances(&states, &offsets, &pairs);
        World { options, states, offsets, pairs, distance, goal_states: goals.len(), disaster_states: disasters.len() }
    }

    /// The number of reachable non-terminal states.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }

    /// The pair indices of state `s`.
    pub fn range(&self, s: u32) -> std::ops::Range<usize> {
        self.offsets[s as usize] as usize..self.offsets[s as usize + 1] as usize
    }

    /// The pair index of action `a` in state `s`, if legal.
    pub fn find(&self, s: u32, a: Action) -> Option<usize> {
        self.range(s).find(|&p| self.pairs[p].action == a)
    }

    /// Follows `path` from S0; the index of the action that ended the first
    /// episode and its outcome, or `None` if an action is illegal.
    pub fn walk(&self, path: &[Action]) -> Option<Vec<Outcome>> {
        let mut s = 0u32;
        let mut out = Vec::with_capacity(path.len());
        for &a in path {
            let p = self.find(s, a)?;
            out.push(self.pairs[p].outcome);
            s = self.pairs[p].next;
        }
        Some(out)
    }

    /// The shortest path from S0 to the goal (its length is `distance[0]`).
    pub fn shortest_from_start(&self) -> u16 {
        self.distance[0]
    }
}

/// d(s) by a backward breadth-first search from the pairs that reach the goal.
fn distances(states: &[State], offsets: &[u32], pairs: &[Pair]) -> Vec<u16> {
    let n = states.len();
    let mut reverse: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut d = vec![u16::MAX; n];
    let mut queue = VecDeque::new();
    for s in 0..n {
        for p in &pairs[offsets[s] as usize..offsets[s + 1] as usize] {
            match p.outcome {
                Outcome::Step if p.next as usize != s => reverse[p.next as usize].push(s as u32),
                Outcome::Goal if d[s] == u16::MAX => {
                    d[s] = 1;
                    queue.push_back(s as u32);
                }
                _ => {}
            }
        }
    }
    while let Some(v) = queue.pop_front() {
        let dv = d[v as usize];
        for &u in &reverse[v as usize] {
            if d[u as usize] == u16::MAX {
                d[u as usize] = dv + 1;
                queue.push_back(u);
            }
        }
    }
    d
}

/// The paper's example path (§The Kitchen World), 28 actions.
pub fn example_path() -> Vec<Action> {
    use Action::*;
    vec![
        PickUp(BOWL),
        Right,
        PutDown(BOWL),
        Left,
        PickUp(FLOUR),
        Right,
        Use(FLOUR, BOWL),
        PutDown(FLOUR),
        Left,
        PickUp(EGGS),
        Right,
        Use(EGGS, BOWL),
        PutDown(EGGS),
        Left,
        PickUp(SPOON),
        Right,
        Use(SPOON, BOWL),
        PutDown(SPOON),
        Left,
        PickUp(TRAY),
        Right,
        PutDown(TRAY),
        PickUp(BOWL),
        Use(BOWL, TRAY),
        PutDown(BOWL),
        PickUp(TRAY),
        Right,
        PutDown(TRAY),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(options: WorldOptions) -> (usize, usize, u16) {
        let w = World::new(options);
        (w.n_states(), w.pairs.len(), w.shortest_from_start())
    }

    #[test]
    fn the_shipped_world_has_the_counts_of_the_spec() {
        let w = World::new(WorldOptions::default());
        assert_eq!(w.n_states(), 4_080);
        assert_eq!(w.pairs.len(), 16_880);
        assert_eq!(w.goal_states, 80);
        assert_eq!(w.disaster_states, 800);
        let per_state: Vec<usize> = (0..w.n_states() as u32).map(|s| w.range(s).len()).collect();
        assert_eq!(per_state.iter().min(), Some(&2));
        assert_eq!(per_state.iter().max(), Some(&7));
        assert_eq!(w.shortest_from_start(), 28);
        assert!(w.distance.iter().all(|&d| d != u16::MAX), "the goal is reachable from every state");
    }

    #[test]
    fn the_example_path_is_legal_and_reaches_the_goal_at_its_last_action() {
        let w = World::new(WorldOptions::default());
        let path = example_path();
        assert_eq!(path.len(), 28);
        let outcomes = w.walk(&path).expect("every action of the example is legal");
        assert_eq!(outcomes.last(), Some(&Outcome::Goal));
        assert!(outcomes[..27].iter().all(|&o| o == Outcome::Step));
        // and it is a shortest path: d falls by one per action
        let mut s = 0u32;
        for a in &path[..27] {
            let p = w.find(s, *a).expect("legal");
            assert_eq!(w.distance[w.pairs[p].next as usize] + 1, w.distance[s as usize]);
            s = w.pairs[p].next;
        }
    }

    #[test]
    fn the_options_change_the_counts_as_the_spec_says() {
        let anywhere = WorldOptions { use_location: UseLocation::Anywhere, ..WorldOptions::default() };
        assert_eq!(counts(anywhere).2, 15);
        let line = WorldOptions { topology: Topology::Line, ..WorldOptions::default() };
        assert_eq!(counts(line).2, 28);
        let stirred = WorldOptions { bowl_stays_stirred: true, ..WorldOptions::default() };
        assert_eq!(counts(stirred).0, 2_736);
        let tray = WorldOptions { empty_tray_disaster: true, ..WorldOptions::default() };
        let (n, _, d) = counts(tray);
        assert!(n < 4_080 && d == 28);
    }

    #[test]
    fn eggs_in_the_oven_are_a_disaster_that_resets_to_s0() {
        let w = World::new(WorldOptions::default());
        use Action::*;
        let path = [PickUp(EGGS), Left, PutDown(EGGS)];
        assert_eq!(w.walk(&path), Some(vec![Outcome::Step, Outcome::Step, Outcome::Disaster]));
        let p = w.find(w.pairs[w.find(0, PickUp(EGGS)).unwrap_or(0)].next, Left).expect("legal");
        let q = w.find(w.pairs[p].next, PutDown(EGGS)).expect("legal");
        assert_eq!(w.pairs[q].next, 0, "a disaster resets to S0");
        // USE away from the Table is a same-state transition
        let shelf = w.find(0, PickUp(FLOUR)).expect("legal");
        let s = w.pairs[shelf].next;
        let u = w.find(s, Use(FLOUR, BOWL)).expect("legal");
        assert_eq!(w.pairs[u].next, s);
    }

    #[test]
    fn codes_round_trip_and_inverses_invert() {
        for c in 0..37u8 {
            let a = Action::from_code(c);
            assert_eq!(a.code(), c);
            if let Some(b) = a.inverse() {
                assert_eq!(b.inverse(), Some(a));
            }
        }
    }
}
