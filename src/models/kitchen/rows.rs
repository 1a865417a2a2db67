//! The tidy output tables of the kitchen study (section 7 of its spec):
//! `sessions` (one row per teacher, the unit of analysis), `participants`
//! (the teacher's traits), `episodes`, `rewards` (every human reward),
//! `steps` and `qtables` (optional) and `reference_runs` (the
//! environment-only agent, one row per episode).

use std::sync::Arc;

use serde::{Serialize, Serializer};

/// A cell's name as the many rows of one session (episodes, rewards, steps)
/// hold it: one shared string per session instead of a copy per row,
/// written as the text it holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Level(pub Arc<str>);

impl Level {
    /// The name.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Serialize for Level {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.0)
    }
}

/// One teacher's session: the metrics of section 4 of the spec.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SessionRow {
    /// Teacher index (0-based).
    pub participant: usize,
    /// The cell: `plain`, `gaze`, `undo`, `gaze_undo` (the study level).
    pub condition: String,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// Allocation block.
    pub block: usize,
    /// Actions executed.
    pub actions: usize,
    /// Episodes begun.
    pub episodes: usize,
    /// Goals reached.
    pub goals: usize,
    /// Disasters.
    pub disasters: usize,
    /// 1 if any episode reached the goal.
    pub first_goal_reached: u8,
    /// Actions up to and including the first goal; `actions + 1` if none (censored).
    pub actions_to_first_goal: usize,
    /// 1 if the final greedy policy reaches the goal from S0 within 2 × the optimum.
    pub learned: u8,
    /// Its length, or 2 × the optimum + 1.
    pub greedy_length: usize,
    /// Human rewards sent.
    pub rewards_given: usize,
    /// Rewards per action.
    pub feedback_rate: f64,
    /// Feedback rate of the last third minus the first third of the actions.
    pub habituation: f64,
    /// Mean human reward (0 without any).
    pub mean_reward: f64,
    /// Share of rewards > 0.
    pub positive_share: f64,
    /// Share of rewards sent on a gaze.
    pub anticipatory_share: f64,
    /// Share of rewards credited to another announcement than the one judged.
    pub misattributed_share: f64,
    /// Undo actions.
    pub undos: usize,
    /// Vetoed announcements.
    pub vetoes: u32,
    /// Requests for encouragement.
    pub asks: u32,
    /// 1 if the teacher quit.
    pub quit: u8,
    /// The session's length (s).
    pub session_seconds: f64,
}

/// One teacher's traits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParticipantRow {
    /// Teacher index.
    pub participant: usize,
    /// The cell.
    pub condition: String,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// p0.
    pub answer_p0: f64,
    /// Median latency (s).
    pub latency_median: f64,
    /// Anticipation propensity (0 without gaze).
    pub anticipation: f64,
    /// Patience (s).
    pub patience: f64,
    /// `action` or `goal_coach`.
    pub style: &'static str,
    /// sd per minute of the reward bias's random walk.
    pub drift_sd: f64,
}

/// One episode of a session.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeRow {
    /// Teacher index.
    pub participant: usize,
    /// The cell.
    pub condition: Level,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// Episode (0-based).
    pub episode: u32,
    /// Its first step (0-based).
    pub first_step: usize,
    /// Its last step.
    pub last_step: usize,
    /// Actions.
    pub actions: usize,
    /// `goal`, `disaster` or `open`.
    pub outcome: &'static str,
    /// Human rewards credited to its steps.
    pub human_rewards: u32,
    /// Σ of the environment rewards.
    pub env_return: f64,
    /// Σ of the credited human rewards.
    pub human_return: f64,
}

/// One human reward.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RewardRow {
    /// Teacher index.
    pub participant: usize,
    /// The cell.
    pub condition: Level,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// Reward index within the session.
    pub reward: usize,
    /// When the teacher decided (s).
    pub t_decided: f64,
    /// When it arrived (s).
    pub t_arrived: f64,
    /// Its value.
    pub value: f64,
    /// `feedback` or `anticipatory`.
    pub kind: &'static str,
    /// `good`, `useless`, `bad`.
    pub appraisal: &'static str,
    /// What the judged action acts on.
    pub about: &'static str,
    /// The step it was about.
    pub meant_step: u32,
    /// The step it was credited to (empty: none).
    pub credited_step: Option<u32>,
    /// 1 if credited to another announcement than the one judged.
    pub misattributed: u8,
}

/// One action (optional table).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepRow {
    /// Teacher index.
    pub participant: usize,
    /// The cell.
    pub condition: Level,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// Step (0-based).
    pub step: usize,
    /// Gaze onset (s).
    pub t: f64,
    /// Episode.
    pub episode: u32,
    /// `agent|Flour,Eggs,Spoon,Bowl,Tray|bowl|tray`.
    pub state: String,
    /// The action.
    pub action: String,
    /// The gaze target (empty without gaze).
    pub gaze_target: &'static str,
    /// `policy`, `explore`, `undo`, `veto_rechoice`.
    pub kind: &'static str,
    /// The state entered (before a reset).
    pub next_state: String,
    /// The environment's reward.
    pub env_reward: f64,
    /// `step`, `goal`, `disaster`.
    pub outcome: &'static str,
    /// d(s) before the action.
    pub distance_to_goal: u16,
}

/// One Q-value (optional table).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QRow {
    /// Teacher index.
    pub participant: usize,
    /// The state.
    pub state: String,
    /// The action.
    pub action: String,
    /// Q.
    pub q: f64,
}

/// One episode of the environment-only reference agent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceRow {
    /// Reference seed (0-based).
    pub seed: usize,
    /// Episode (1-based).
    pub episode: usize,
    /// Actions in the episode.
    pub actions: u64,
    /// Actions up to the end of this episode.
    pub cumulative_actions: u64,
    /// `goal`, `disaster` or `open` (cut).
    pub outcome: &'static str,
    /// 1 if the greedy policy after this episode reaches the goal within 2 × the optimum.
    pub greedy_success: u8,
}

/// A cohort's (or a slice's) rows.
#[derive(Debug, Clone, Default)]
pub struct KitchenOutput {
    /// One per teacher.
    pub sessions: Vec<SessionRow>,
    /// One per teacher.
    pub participants: Vec<ParticipantRow>,
    /// One per episode.
    pub episodes: Vec<EpisodeRow>,
    /// One per human reward.
    pub rewards: Vec<RewardRow>,
    /// One per action.
    pub steps: Vec<StepRow>,
    /// One per visited pair.
    pub qtables: Vec<QRow>,
    /// One per reference episode.
    pub reference: Vec<ReferenceRow>,
    /// One per teacher of the latency sweep.
    pub sweep: Vec<super::sweep::SweepRow>,
}
