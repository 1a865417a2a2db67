//! The handover robot: the phase-based Q-learner of Dolfin (2025), section
//! III-C, with the states of table VII, the actions of table VI, the reward
//! function of section III-C5 and the end-of-episode replay of section III-C4.
//!
//! **Phases and valid actions.** Φ(0) = 0, Φ(1–4) = 1, Φ(5–10) = 2,
//! Φ(11–16) = 3; `A_0 = {0}`, `A_1 = {1, 2}`, `A_2 = {3, 4}`,
//! `A_3 = {5, 6, 7}`; phase 4 is the evaluation at the end of an episode.
//! That leaves 1·1 + 4·2 + 6·2 + 6·3 = 39 learnable values of 17 × 8 = 136.
//!
//! **How the table's states are visited** (the paper lists the states but
//! not the transitions; this is the reading implemented): a state of phase
//! p describes what the robot observes when it takes a phase-p decision.
//! - Phase 1 (when to start): the first decision is taken when the human
//!   starts draining (states 1/2: "start immediately" opportunity, hand in
//!   the workspace or not); choosing "wait for a state change" (2) defers the
//!   decision to the next observable change (draining finished, hand enters
//!   the workspace), where the robot decides again in state 3/4.
//! - Phase 2 (orientation): the state pairs the human's hand orientation as
//!   seen (serve, drop, or unknown when the hand is not in the workspace)
//!   with the orientation the robot's hand is in when it leaves home with the
//!   item (`robot.home_orientation`: the item is always picked up the same
//!   way, so only the three states with that robot clause are decision
//!   states; the other three are learnable but not visited).
//! - Phase 3 (release): a loop, one decision per hand movement, in the state
//!   (human input detected?, hand open / partially open / closed); the hand
//!   is closed on arrival. Opening ends the episode; a forceful take or the
//!   time limit can end it at any time.

use rand::Rng;

use crate::models::handover::config::{ActionSelection, Orientation, PersonalityConfig, ReplayShare, RewardConfig};
use crate::sim::learner::{
    epsilon_greedy, replay_final_reward, ActionFilter, EpsilonSchedule, Experience, PhaseSpace, QTable,
};

/// Number of states (table VII).
pub const N_STATES: usize = 17;
/// Number of actions (table VI).
pub const N_ACTIONS: usize = 8;
/// Φ(s) for every state (table VII).
pub const PHASE_OF_STATE: [usize; N_STATES] = [0, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3];

/// Action 0: move to the home position (and pick up the item).
pub const MOVE_HOME: usize = 0;
/// Action 1: initiate the handover immediately.
pub const INITIATE: usize = 1;
/// Action 2: wait for a state change.
pub const WAIT: usize = 2;
/// Action 3: go to the 'serve' orientation.
pub const GO_SERVE: usize = 3;
/// Action 4: go to the 'drop' orientation.
pub const GO_DROP: usize = 4;
/// Action 5: open the hand.
pub const OPEN: usize = 5;
/// Action 6: open the hand partially.
pub const OPEN_PARTIAL: usize = 6;
/// Action 7: close the hand.
pub const CLOSE: usize = 7;

/// State 0: home.
pub const HOME: usize = 0;

/// The phase decomposition of tables VI and VII.
pub fn phase_space() -> PhaseSpace {
    PhaseSpace {
        phase_of_state: PHASE_OF_STATE.to_vec(),
        actions_of_phase: vec![
            vec![MOVE_HOME],
            vec![INITIATE, WAIT],
            vec![GO_SERVE, GO_DROP],
            vec![OPEN, OPEN_PARTIAL, CLOSE],
        ],
        n_actions: N_ACTIONS,
    }
}

/// The state of the robot's hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hand {
    /// Fully open.
    Open,
    /// Partially open.
    Partial,
    /// Closed (holding the item).
    Closed,
}

/// Phase-1 state: the first decision (states 1, 2) or a later one after
/// waiting (3, 4), with the human's hand in the workspace (1, 3) or not.
pub fn phase1_state(first_decision: bool, hand_in_workspace: bool) -> usize {
    match (first_decision, hand_in_workspace) {
        (true, true) => 1,
        (true, false) => 2,
        (false, true) => 3,
        (false, false) => 4,
    }
}

/// Phase-2 state: human orientation (serve, drop, unknown) × robot
/// orientation (serve, drop) → 5–10 in table VII's order.
pub fn phase2_state(human: Option<Orientation>, robot: Orientation) -> usize {
    let h = match human {
        Some(Orientation::Serve) => 0,
        Some(Orientation::Drop) => 1,
        None => 2,
    };
    let r = match robot {
        Orientation::Serve => 0,
        Orientation::Drop => 1,
    };
    5 + 2 * h + r
}

/// Phase-3 state: human input detected (11–13) or not (14–16) × hand open,
/// partially open, closed.
pub fn phase3_state(input: bool, hand: Hand) -> usize {
    let h = match hand {
        Hand::Open => 0,
        Hand::Partial => 1,
        Hand::Closed => 2,
    };
    11 + if input { 0 } else { 3 } + h
}

/// The orientation an orientation action goes to.
pub fn orientation_of(action: usize) -> Orientation {
    if action == GO_DROP {
        Orientation::Drop
    } else {
        Orientation::Serve
    }
}

/// The reward function of section III-C5.
#[derive(Debug, Clone, PartialEq)]
pub struct Rewards {
    phases: u32,
    success_per_phase: f64,
    failure_per_phase: f64,
    unused_second: f64,
    closing_penalty: f64,
    per_valid_step: bool,
}

impl Rewards {
    /// From the study file's `[handover.reward]`.
    pub fn new(c: &RewardConfig) -> Self {
        Rewards {
            phases: c.phases,
            success_per_phase: c.success_per_phase,
            failure_per_phase: c.failure_per_phase,
            unused_second: c.unused_second,
            closing_penalty: c.closing_penalty,
            per_valid_step: c.replay_share == ReplayShare::PerValidStep,
        }
    }

    /// Final reward of an episode: on success `phases · success_per_phase +
    /// unused_second · max(0, time_limit − duration)`, on failure
    /// `phases · failure_per_phase`.
    pub fn final_reward(&self, success: bool, duration: f64, time_limit: f64) -> f64 {
        let phases = f64::from(self.phases);
        if success {
            phases * self.success_per_phase + self.unused_second * (time_limit - duration).max(0.0)
        } else {
            phases * self.failure_per_phase
        }
    }

    /// Immediate reward of hand action `action` with the hand in `hand`: the
    /// closing penalty when closing a closed or partially open hand.
    pub fn hand_reward(&self, hand: Hand, action: usize) -> f64 {
        if action == CLOSE && hand != Hand::Open {
            self.closing_penalty
        } else {
            0.0
        }
    }
}

/// The learning and motion parameters of one personality.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotParams {
    /// ε schedule.
    pub schedule: EpsilonSchedule,
    /// Learning rate α.
    pub alpha: f64,
    /// Discount γ.
    pub gamma: f64,
    /// Immediate reward for choosing 'serve'.
    pub serve_bonus: f64,
    /// Seconds per arm movement.
    pub move_time: f64,
    /// Seconds per hand movement.
    pub hand_time: f64,
    /// Relative joint stiffness.
    pub stiffness: f64,
}

impl RobotParams {
    /// From a `[handover.personalities.NAME]` table.
    pub fn new(c: &PersonalityConfig) -> Self {
        RobotParams {
            schedule: EpsilonSchedule { start: c.epsilon0, decay: c.epsilon_decay, floor: c.epsilon_floor },
            alpha: c.alpha,
            gamma: c.gamma,
            serve_bonus: c.serve_bonus,
            move_time: c.move_time,
            hand_time: c.hand_time,
            stiffness: c.stiffness,
        }
    }
}

/// A robot during one run: its Q-table (fresh for every run), its current ε,
/// its home orientation and the experience buffer of the episode.
#[derive(Debug, Clone)]
pub struct Robot {
    q: QTable,
    params: RobotParams,
    rewards: Rewards,
    epsilon: f64,
    home: Orientation,
    trajectory: Vec<Experience>,
}

impl Robot {
    /// A robot with Q initialised to `q_init_scale · U(0, 1)` on valid pairs.
    pub fn new<R: Rng + ?Sized>(
        params: RobotParams,
        rewards: Rewards,
        q_init_scale: f64,
        home: Orientation,
        selection: ActionSelection,
        rng: &mut R,
    ) -> Self {
        let filter = match selection {
            ActionSelection::RejectInvalid => ActionFilter::RejectInvalid,
            ActionSelection::ValidOnly => ActionFilter::ValidOnly,
        };
        let mut q = QTable::zeros(&phase_space()).with_filter(filter);
        q.init_uniform(q_init_scale, rng);
        Robot::with_table(q, params, rewards, home)
    }

    /// A robot with a given Q-table (for tests and replays of recorded runs).
    pub fn with_table(q: QTable, params: RobotParams, rewards: Rewards, home: Orientation) -> Self {
        let epsilon = params.schedule.first();
        Robot { q, params, rewards, epsilon, home, trajectory: Vec::with_capacity(32) }
    }

    /// The action the robot's policy prefers in `s` before it chooses: the
    /// action its ε-greedy choice exploits ([`QTable::policy_greedy`]), or
    /// `None` when it has no preferred valid action (under algorithm 2's
    /// selection: every valid value of `s` is below the invalid entries' 0,
    /// so every valid action is as likely).
    pub fn preferred(&self, s: usize) -> Option<u8> {
        self.q.policy_greedy(s).filter(|&a| self.q.is_valid(s, a)).and_then(|a| u8::try_from(a).ok())
    }

    /// The Q-table.
    pub fn q(&self) -> &QTable {
        &self.q
    }

    /// The parameters.
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The reward function.
    pub fn rewards(&self) -> &Rewards {
        &self.rewards
    }

    /// ε of the current episode.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The orientation of the hand when it leaves home with the item.
    pub fn home_orientation(&self) -> Orientation {
        self.home
    }

    /// The experiences stored so far in this episode.
    pub fn trajectory(&self) -> &[Experience] {
        &self.trajectory
    }

    /// ε-greedy choice of a valid action of `s` with the current ε (see
    /// [`epsilon_greedy`]; rejected invalid attempts of algorithm 2 are not
    /// stored: they are never learnt from). Every state of table VII has a
    /// valid action; an unknown state falls back to action 0.
    pub fn choose<R: Rng + ?Sized>(&self, s: usize, rng: &mut R) -> usize {
        epsilon_greedy(&self.q, s, self.epsilon, rng).unwrap_or(MOVE_HOME)
    }

    /// Stores the step `(s, a, s', r)`; a non-zero immediate reward is learnt
    /// at once (algorithm 2: "if a valid action yields a reward, the Q-table
    /// is immediately updated").
    pub fn record(&mut self, state: usize, action: usize, next: Option<usize>, reward: f64) {
        let phase = PHASE_OF_STATE.get(state).copied().unwrap_or(0);
        let valid = self.q.is_valid(state, action);
        if valid && reward != 0.0 {
            self.q.td_update(state, action, reward, next, self.params.alpha, self.params.gamma);
        }
        self.trajectory.push(Experience { state, action, next, reward, phase, valid });
    }

    /// Ends the episode: replays the final reward over the valid steps
    /// (section III-C4), clears the buffer and decays ε. Returns the share.
    pub fn end_episode(&mut self, final_reward: f64) -> f64 {
        let share = replay_final_reward(
            &mut self.q,
            &self.trajectory,
            final_reward,
            self.rewards.per_valid_step,
            self.rewards.phases,
            self.params.alpha,
            self.params.gamma,
        );
        self.trajectory.clear();
        self.epsilon = self.params.schedule.next(self.epsilon);
        share
    }
}
