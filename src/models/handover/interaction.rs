//! One handover episode: the robot's finite-state machine (phases 0–4)
//! meets the participant's strategy and timing, in continuous time.
//!
//! Timeline (seconds from the episode start):
//! 1. Phase 0: the robot moves home and picks up the item (`move_time`); the
//!    participant inserts the needle and starts draining at `drain_start`,
//!    and is free at `free_at`.
//! 2. Phase 1: the first decision at max(home reached, draining start). The
//!    participant's hand enters the workspace at `drain_start` (H1),
//!    `free_at` (H2) or, for H3 (never asks), when the robot arrives or, if it
//!    has not started by `free_at + patience`, then (the participant reaches
//!    out). "Wait" defers the decision to the next of these changes; a free
//!    participant whose hand is in the workspace signals again (moves the
//!    hand) every `patience` seconds, which is a change too.
//! 3. Phase 2: the robot picks an orientation and moves to the hand
//!    (`move_time`). A hand already in the workspace is followed (robot moves
//!    towards human); a hand entering during the motion meets it in the middle;
//!    a hand entering later comes to the robot (`reach_time`). If the
//!    orientations differ the participant turns their hand with probability
//!    `orientation_follow`, else the hands are misaligned.
//! 4. Phase 3: one decision per hand movement (`hand_time`), hand closed on
//!    arrival. The participant is ready once free and at the robot's hand;
//!    a pulling participant (H6) is the "human input" the robot senses (as is
//!    a touch of a raised hand while draining, with probability
//!    `busy_touch`). Opening releases the item: a ready participant takes it
//!    (misaligned hands drop it with probability `misalignment_drop`), a
//!    participant still draining catches it with probability
//!    `catch_while_busy`, anyone else lets it fall. A partial opening lets a
//!    pulling participant slide the item out, and otherwise lets it slip with
//!    probability `partial_slip` (a ready participant catches it). Once the
//!    participant has waited at the robot's hand for longer than their
//!    patience (less `arrival_wait_weight` × the time they waited for the
//!    robot to arrive), a hand that stays closed, or only partly opens for a
//!    participant who does not pull, is forced: the participant takes the
//!    item with force (it falls with probability `force_take_drop`).
//! 5. Phase 4: success when the participant has held the item for
//!    `hold_time` and the episode ends within `time_limit`; the final reward
//!    is replayed over the trajectory.
//!
//! Events (tables IV, V, VIII): *robot moves towards human* — the robot
//! starts towards a hand already in the workspace; *meet in the middle* — the
//! hand enters the workspace while the robot moves; *human moves towards
//! robot* — the hand comes after the robot has stopped, or a participant who
//! does not ask reaches out to a robot still at home; *human holds item until
//! the robot releases* — a pulling participant gets the item from an opening
//! hand; *human waits for robot to open hand* — a participant who does not
//! pull gets it; *misalignment* — the hands meet with different
//! orientations; *human takes object with force*; *human touches hand
//! unnecessarily* — the touch of a draining participant's raised hand;
//! *robot drops object* — the item falls from an opening or partly open hand;
//! *robot moves away* — the robot keeps its hand closed against a
//! participant's pull; plus *time limit exceeded*.

use rand::Rng;

use super::participant::{Ask, EpisodePlan, Release};
use super::robot::{
    orientation_of, phase1_state, phase2_state, phase3_state, Hand, Robot, CLOSE, GO_SERVE, HOME, INITIATE, OPEN,
    OPEN_PARTIAL,
};
use crate::models::handover::config::{InteractionConfig, TaskConfig};
use crate::sim::random::bernoulli;

/// The observable events of tables IV, V and VIII, plus the time limit.
/// Names are the snake_case forms used in output rows.
pub const EVENT_NAMES: [&str; 11] = [
    "robot_moves_towards_human",
    "meet_in_the_middle",
    "human_moves_towards_robot",
    "human_holds_item_until_robot_releases",
    "human_waits_for_robot_to_open_hand",
    "misalignment",
    "human_takes_object_with_force",
    "human_touches_hand_unnecessarily",
    "robot_drops_object",
    "robot_moves_away",
    "time_limit_exceeded",
];

/// Bit of each event in [`Events`] (index into [`EVENT_NAMES`]).
#[allow(missing_docs)]
pub mod event {
    pub const ROBOT_MOVES_TOWARDS_HUMAN: u16 = 1 << 0;
    pub const MEET_IN_THE_MIDDLE: u16 = 1 << 1;
    pub const HUMAN_MOVES_TOWARDS_ROBOT: u16 = 1 << 2;
    pub const HUMAN_HOLDS_ITEM_UNTIL_ROBOT_RELEASES: u16 = 1 << 3;
    pub const HUMAN_WAITS_FOR_ROBOT_TO_OPEN_HAND: u16 = 1 << 4;
    pub const MISALIGNMENT: u16 = 1 << 5;
    pub const HUMAN_TAKES_OBJECT_WITH_FORCE: u16 = 1 << 6;
    pub const HUMAN_TOUCHES_HAND_UNNECESSARILY: u16 = 1 << 7;
    pub const ROBOT_DROPS_OBJECT: u16 = 1 << 8;
    pub const ROBOT_MOVES_AWAY: u16 = 1 << 9;
    pub const TIME_LIMIT_EXCEEDED: u16 = 1 << 10;
}

/// A set of events (bit `i` = [`EVENT_NAMES`]`[i]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Events(pub u16);

impl Events {
    /// Whether event bit `bit` is set.
    pub fn has(&self, bit: u16) -> bool {
        self.0 & bit != 0
    }

    /// The names of the events, in [`EVENT_NAMES`] order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        EVENT_NAMES.iter().enumerate().filter(|(i, _)| self.0 & (1 << i) != 0).map(|(_, n)| *n)
    }

    /// The names joined by `;` (empty when no event).
    pub fn joined(&self) -> String {
        let mut s = String::new();
        for n in self.names() {
            if !s.is_empty() {
                s.push(';');
            }
            s.push_str(n);
        }
        s
    }
}

/// Why an episode failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The robot released the item before the participant could take it.
    DroppedEarly,
    /// The item fell during a handover with misaligned hands.
    Misaligned,
    /// The item slipped from a partially open hand with nobody to catch it.
    Slipped,
    /// The item fell during a forceful take.
    ForceDrop,
    /// The handover was not complete within the time limit.
    Timeout,
}

impl Failure {
    /// snake_case name used in output rows.
    pub fn name(&self) -> &'static str {
        match self {
            Failure::DroppedEarly => "dropped_early",
            Failure::Misaligned => "misaligned",
            Failure::Slipped => "slipped",
            Failure::ForceDrop => "force_drop",
            Failure::Timeout => "timeout",
        }
    }
}

/// What happened in an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodeOutcome {
    /// `None` on success.
    pub failure: Option<Failure>,
    /// Seconds from the start to the end of the episode.
    pub duration: f64,
    /// The final reward (replayed over the trajectory).
    pub final_reward: f64,
    /// Sum of the immediate rewards (closing penalties, serve bonus).
    pub immediate_reward: f64,
    /// The robot's action per phase: first phase-1 decision, orientation,
    /// and how far the hand opened in phase 3 (5 open, 6 partially, 7 never
    /// opened) (`None` if the phase was not reached).
    pub robot_actions: [Option<u8>; 3],
    /// The robot's strategy per phase: the action its policy preferred at
    /// the same three decisions (the first phase-1 decision, the orientation,
    /// the first phase-3 decision) before it chose, `None` where it had no
    /// preferred action or the phase was not reached. Differs from
    /// `robot_actions` where the robot explored.
    pub robot_policy: [Option<u8>; 3],
    /// Observed events.
    pub events: Events,
    /// Whether the participant took the item with force (successfully or not).
    pub forced: bool,
    /// Robot acts the participant can read as leading, and the opportunities.
    pub leads: (u8, u8),
    /// Seconds the participant waited at the robot's hand once free.
    pub waited: f64,
}

impl EpisodeOutcome {
    /// Whether the handover succeeded.
    pub fn success(&self) -> bool {
        self.failure.is_none()
    }

    /// The episode's reward: final plus immediate rewards.
    pub fn reward(&self) -> f64 {
        self.final_reward + self.immediate_reward
    }
}

/// Parameters of an episode that do not change within a run.
#[derive(Debug, Clone, Copy)]
pub struct EpisodeContext<'a> {
    /// `[handover.task]`.
    pub task: &'a TaskConfig,
    /// `[handover.interaction]`.
    pub interaction: &'a InteractionConfig,
    /// `[handover.population.patience] arrival_wait_weight`: share of the
    /// time spent waiting for the robot to arrive that counts against patience.
    pub arrival_wait_weight: f64,
}

/// What an episode has recorded so far: the robot's actions and preferred
/// actions per phase, the events, the immediate rewards and the leading acts.
#[derive(Debug, Clone, Copy, Default)]
struct Trace {
    actions: [Option<u8>; 3],
    policy: [Option<u8>; 3],
    ev: Events,
    immediate: f64,
    leads: (u8, u8),
}

/// Upper bound on phase-3 decisions of one episode (the time limit binds
/// long before for any validated hand time).
const MAX_HAND_STEPS: usize = 10_000;

/// Simulates one episode; the robot learns from it (immediate updates and the
/// final replay, then ε decays).
pub fn run_episode<R: Rng + ?Sized>(
    robot: &mut Robot,
    plan: &EpisodePlan,
    ctx: EpisodeContext<'_>,
    rng: &mut R,
) -> EpisodeOutcome {
    let task = ctx.task;
    let ix = ctx.interaction;
    let limit = task.time_limit;
    let move_time = robot.params().move_time;
    let hand_time = robot.params().hand_time;
    let serve_bonus = robot.params().serve_bonus;
    let strategy = plan.strategy;
    let free = plan.free_at;

    let mut tr = Trace::default();

    // Hand-in-workspace time while the robot is still at home.
    let hand_phase1 = match strategy.ask {
        Ask::Early => plan.drain_start,
        Ask::AfterDraining => free,
        Ask::Never => free + plan.patience,
    };

    // Phase 0.
    let a0 = robot.choose(HOME, rng);
    let mut t = move_time.max(plan.drain_start);
    let mut first = true;
    let mut s = phase1_state(true, t >= hand_phase1);
    robot.record(HOME, a0, Some(s), 0.0);

    // Phase 1.
    let t2 = loop {
        if first {
            tr.policy[0] = robot.preferred(s);
        }
        let a = robot.choose(s, rng);
        if first {
            tr.actions[0] = Some(a as u8);
            tr.leads.1 += 1;
            if a == INITIATE && t < hand_phase1 {
                tr.leads.0 += 1;
            }
        }
        if a == INITIATE {
            break t;
        }
        let next_change = next_state_change(t, free, hand_phase1, plan.patience);
        if next_change.is_nan() || next_change > limit {
            robot.record(s, a, None, 0.0);
            tr.ev.0 |= event::TIME_LIMIT_EXCEEDED;
            if strategy.ask == Ask::Never && hand_phase1 <= limit {
                tr.ev.0 |= event::HUMAN_MOVES_TOWARDS_ROBOT;
            }
            return finish(robot, limit, limit, &tr, 0.0, Some(Failure::Timeout));
        }
        t = next_change;
        first = false;
        let next = phase1_state(false, t >= hand_phase1);
        robot.record(s, a, Some(next), 0.0);
        s = next;
    };
    let s1 = s;

    // Phase 2.
    let visible = t2 >= hand_phase1;
    let human_seen = if visible { Some(strategy.orientation) } else { None };
    let s2 = phase2_state(human_seen, robot.home_orientation());
    robot.record(s1, INITIATE, Some(s2), 0.0);
    tr.policy[1] = robot.preferred(s2);
    let a2 = robot.choose(s2, rng);
    tr.actions[1] = Some(a2 as u8);
    // The leader's bonus "when appropriate": serving to a hand whose
    // orientation the robot can see (states 5–8).
    let r2 = if a2 == GO_SERVE && visible { serve_bonus } else { 0.0 };
    tr.immediate += r2;
    let robot_orientation = orientation_of(a2);
    if visible {
        tr.leads.1 += 1;
        if robot_orientation != strategy.orientation {
            tr.leads.0 += 1;
        }
    }
    let t3 = t2 + move_time;
    let hand_in = if visible {
        hand_phase1
    } else {
        match strategy.ask {
            Ask::Early => plan.drain_start,
            Ask::AfterDraining => free,
            Ask::Never => free.max(t3),
        }
    };
    if visible {
        tr.ev.0 |= event::ROBOT_MOVES_TOWARDS_HUMAN;
        if strategy.ask == Ask::Never {
            tr.ev.0 |= event::HUMAN_MOVES_TOWARDS_ROBOT;
        }
    } else if hand_in < t3 {
        tr.ev.0 |= event::MEET_IN_THE_MIDDLE;
    } else {
        tr.ev.0 |= event::HUMAN_MOVES_TOWARDS_ROBOT;
    }
    let at_hand = if hand_in < t3 { t3 } else { hand_in + task.reach_time };
    let misaligned = robot_orientation != strategy.orientation && !bernoulli(rng, ix.orientation_follow);

    // Phase 3.
    let ready = at_hand.max(free);
    let waited_for_arrival = (t3 - free).max(0.0);
    let force_at = ready + (plan.patience - ctx.arrival_wait_weight * waited_for_arrival).max(0.0);
    let busy_touch = plan.busy_touch && strategy.ask == Ask::Early && at_hand < free;
    let pulls = strategy.release == Release::Pull;
    let input_at = |time: f64| (pulls && time >= ready) || (busy_touch && time >= at_hand && time < free);
    if busy_touch {
        tr.ev.0 |= event::HUMAN_TOUCHES_HAND_UNNECESSARILY;
    }

    let mut hand = Hand::Closed;
    let mut release_mode = CLOSE;
    let mut t = t3;
    let mut s = phase3_state(input_at(t), hand);
    robot.record(s2, a2, Some(s), r2);
    tr.policy[2] = robot.preferred(s);
    for _ in 0..MAX_HAND_STEPS {
        let a = robot.choose(s, rng);
        // The phase-3 action of the joint strategy: how far the hand opened.
        release_mode = match (a, release_mode) {
            (OPEN, _) => OPEN,
            (OPEN_PARTIAL, CLOSE) => OPEN_PARTIAL,
            (_, m) => m,
        };
        tr.actions[2] = Some(release_mode as u8);
        let r = robot.rewards().hand_reward(hand, a);
        tr.immediate += r;
        let done = t + hand_time;
        // A forceful take while the hand stays closed or only partly opens
        // for a participant who does not pull (an opening hand is waited for,
        // a partly opening one lets a puller slide the item out).
        let holds = a == CLOSE || (a == OPEN_PARTIAL && !input_at(done));
        if holds && force_at < done {
            let tf = force_at.max(t);
            robot.record(s, a, None, r);
            tr.ev.0 |= event::HUMAN_TAKES_OBJECT_WITH_FORCE;
            if misaligned {
                tr.ev.0 |= event::MISALIGNMENT;
            }
            let failure = if bernoulli(rng, ix.force_take_drop) { Some(Failure::ForceDrop) } else { None };
            let end = if failure.is_none() { tf + task.hold_time } else { tf };
            return finish(robot, end, limit, &tr, tf - ready, failure);
        }
        match a {
            OPEN => {
                robot.record(s, a, None, r);
                tr.leads.1 += 1;
                if !input_at(t) {
                    tr.leads.0 += 1;
                }
                let (failure, end) =
                    release(done, ready, at_hand, free, misaligned, input_at(done), ix, task, &mut tr.ev, rng);
                return finish(robot, end, limit, &tr, (done - ready).max(0.0), failure);
            }
            OPEN_PARTIAL => {
                hand = Hand::Partial;
                if input_at(done) && done >= ready {
                    // The pulling participant slides the item out.
                    robot.record(s, a, None, r);
                    tr.leads.1 += 1;
                    tr.ev.0 |= event::HUMAN_HOLDS_ITEM_UNTIL_ROBOT_RELEASES;
                    if misaligned {
                        tr.ev.0 |= event::MISALIGNMENT;
                    }
                    let end = done + task.hold_time + if misaligned { ix.misalignment_delay } else { 0.0 };
                    return finish(robot, end, limit, &tr, done - ready, None);
                }
                if bernoulli(rng, ix.partial_slip) {
                    robot.record(s, a, None, r);
                    let (failure, end) = release(done, ready, at_hand, free, false, false, ix, task, &mut tr.ev, rng);
                    let failure = failure.map(|_| Failure::Slipped);
                    return finish(robot, end, limit, &tr, (done - ready).max(0.0), failure);
                }
            }
            CLOSE => {
                if pulls && t >= ready {
                    tr.ev.0 |= event::ROBOT_MOVES_AWAY;
                }
                hand = Hand::Closed;
            }
            _ => {}
        }
        t = done;
        if t > limit {
            robot.record(s, a, None, r);
            tr.ev.0 |= event::TIME_LIMIT_EXCEEDED;
            return finish(robot, limit, limit, &tr, (limit - ready).max(0.0), Some(Failure::Timeout));
        }
        let next = phase3_state(input_at(t), hand);
        robot.record(s, a, Some(next), r);
        s = next;
    }
    tr.ev.0 |= event::TIME_LIMIT_EXCEEDED;
    finish(robot, limit, limit, &tr, 0.0, Some(Failure::Timeout))
}

/// The first observable change after `t` while the robot waits at home:
/// draining finishes (`free`), the hand enters the workspace (`hand_in`), or
/// — once the participant is free with the hand in the workspace — the
/// participant signals again by moving the hand, every `patience` seconds
/// (at least every `MIN_SIGNAL_INTERVAL`).
fn next_state_change(t: f64, free: f64, hand_in: f64, patience: f64) -> f64 {
    let mut next = f64::INFINITY;
    for c in [free, hand_in] {
        if c > t {
            next = next.min(c);
        }
    }
    let start = free.max(hand_in);
    let every = patience.max(MIN_SIGNAL_INTERVAL);
    // Smallest start + k·every > t with k ≥ 1.
    let k = if t < start + every { 1.0 } else { ((t - start) / every).floor() + 1.0 };
    let mut signal = start + k * every;
    if signal <= t {
        signal += every;
    }
    next.min(signal)
}

/// Shortest interval between two hand signals of a waiting participant (s).
const MIN_SIGNAL_INTERVAL: f64 = 0.5;

/// The outcome of the item leaving the robot's hand at `time`.
#[allow(clippy::too_many_arguments)]
fn release<R: Rng + ?Sized>(
    time: f64,
    ready: f64,
    at_hand: f64,
    free: f64,
    misaligned: bool,
    pulling: bool,
    ix: &InteractionConfig,
    task: &TaskConfig,
    ev: &mut Events,
    rng: &mut R,
) -> (Option<Failure>, f64) {
    if time >= ready {
        if misaligned {
            ev.0 |= event::MISALIGNMENT;
            if bernoulli(rng, ix.misalignment_drop) {
                ev.0 |= event::ROBOT_DROPS_OBJECT;
                return (Some(Failure::Misaligned), time);
            }
        }
        ev.0 |= if pulling {
            event::HUMAN_HOLDS_ITEM_UNTIL_ROBOT_RELEASES
        } else {
            event::HUMAN_WAITS_FOR_ROBOT_TO_OPEN_HAND
        };
        let delay = if misaligned { ix.misalignment_delay } else { 0.0 };
        (None, time + task.hold_time + delay)
    } else if time >= at_hand && time < free && bernoulli(rng, ix.catch_while_busy) {
        // Caught by a raised hand while still draining; held until free.
        ev.0 |= event::HUMAN_WAITS_FOR_ROBOT_TO_OPEN_HAND;
        (None, time.max(free) + task.hold_time)
    } else {
        ev.0 |= event::ROBOT_DROPS_OBJECT;
        (Some(Failure::DroppedEarly), time)
    }
}

/// Closes the episode: applies the time limit, computes the final reward,
/// replays it and decays ε.
fn finish(
    robot: &mut Robot,
    end: f64,
    limit: f64,
    tr: &Trace,
    waited: f64,
    mut failure: Option<Failure>,
) -> EpisodeOutcome {
    let mut ev = tr.ev;
    let mut duration = end;
    if end > limit {
        // The limit passed before the outcome: a handover completed after it
        // and an item falling after it are both a timeout at the limit (the
        // item had not fallen when the episode ended).
        if failure.is_some_and(|f| f != Failure::Timeout) {
            ev.0 &= !event::ROBOT_DROPS_OBJECT;
        }
        failure = Some(Failure::Timeout);
        ev.0 |= event::TIME_LIMIT_EXCEEDED;
        duration = limit;
    }
    let final_reward = robot.rewards().final_reward(failure.is_none(), duration, limit);
    robot.end_episode(final_reward);
    EpisodeOutcome {
        failure,
        duration,
        final_reward,
        immediate_reward: tr.immediate,
        robot_actions: tr.actions,
        robot_policy: tr.policy,
        events: ev,
        forced: ev.has(event::HUMAN_TAKES_OBJECT_WITH_FORCE),
        leads: tr.leads,
        waited,
    }
}
