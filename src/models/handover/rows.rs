//! The output rows of the handover simulation (tidy tables: one row per
//! observation). Participants are numbered from 0 in cohort order; `order` is
//! the position of a run in the participant's sequence (0 = baseline).

use serde::Serialize;

/// One episode (handover).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Position of the run in the participant's sequence (0 = baseline).
    pub order: usize,
    /// Robot personality of the run.
    pub personality: String,
    /// Episode within the run (0-based).
    pub episode: usize,
    /// ε the robot explored with.
    pub epsilon: f64,
    /// Human phase-1 strategy: H1, H2 or H3.
    pub human_phase1: &'static str,
    /// Human phase-2 strategy: H4 or H5.
    pub human_phase2: &'static str,
    /// Human phase-3 strategy: H6 or H7.
    pub human_phase3: &'static str,
    /// Robot's first phase-1 action (1 initiate, 2 wait).
    pub robot_phase1: Option<u8>,
    /// Robot's phase-2 action (3 serve, 4 drop).
    pub robot_phase2: Option<u8>,
    /// How far the robot's hand opened in phase 3 (5 open, 6 partially, 7 never).
    pub robot_phase3: Option<u8>,
    /// The phase-1 action the robot's policy preferred at its first decision
    /// (empty: no preferred action).
    pub robot_policy_phase1: Option<u8>,
    /// The orientation the robot's policy preferred.
    pub robot_policy_phase2: Option<u8>,
    /// The action the robot's policy preferred at its first phase-3 decision
    /// (5 open, 6 open partially, 7 close).
    pub robot_policy_phase3: Option<u8>,
    /// Joint strategy id, e.g. `H2-H4-H7/2-3-5`.
    pub joint_strategy: String,
    /// Whether the joint strategy differs from the previous episode's.
    pub strategy_changed: bool,
    /// Whether the handover succeeded.
    pub success: bool,
    /// Reward of the episode (final + immediate rewards).
    pub reward: f64,
    /// Final reward alone.
    pub final_reward: f64,
    /// Duration (s).
    pub duration: f64,
    /// Why the episode failed (`dropped_early`, `misaligned`, `slipped`,
    /// `force_drop`, `timeout`; empty on success).
    pub failure: &'static str,
    /// Observed events, `;`-joined snake_case names.
    pub events: String,
}

/// One run (participant × personality): the eleven metrics of table III.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Position of the run in the participant's sequence (0 = baseline).
    pub order: usize,
    /// Robot personality.
    pub personality: String,
    /// Successful episodes, % (section IV-C1).
    pub performance_rate: f64,
    /// Sum of the episodes' rewards.
    pub cumulative_reward: f64,
    /// Episodes whose joint strategy differs from the previous one.
    pub total_strategy_changes: usize,
    /// 1 − changes / (episodes − 1).
    pub stability: f64,
    /// Mean of the 15 fluency items after reverse scoring (1–7).
    pub fluency_score: f64,
    /// 1 = very patient … 7 = very impatient.
    pub patient_impatient_score: f64,
    /// 1 = strong follower … 7 = strong leader.
    pub leader_follower_score: f64,
    /// Mean softmax entropy over the run's snapshots.
    pub avg_entropy: f64,
    /// Mean Q-gap.
    pub avg_qgap: f64,
    /// Mean L1 distance between consecutive snapshots.
    pub avg_convergence: f64,
    /// Mean action consistency.
    pub avg_action_consistency: f64,
}

/// One questionnaire answer, raw (before reverse scoring).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ItemRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Robot personality of the run.
    pub personality: String,
    /// Questionnaire name.
    pub questionnaire: String,
    /// Item id.
    pub item: String,
    /// Answer on the scale.
    pub value: i64,
}

/// One questionnaire score (composite, category, single rating).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScoreRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Robot personality of the run.
    pub personality: String,
    /// Questionnaire name.
    pub questionnaire: String,
    /// Score name (composite, category or item id).
    pub score: String,
    /// Value on the scale.
    pub value: f64,
}

/// Q-table metrics of the snapshot after one episode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EpisodeMetricRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Robot personality of the run.
    pub personality: String,
    /// Episode (0-based); its snapshot is taken after the episode.
    pub episode: usize,
    /// Mean softmax entropy.
    pub entropy: f64,
    /// Mean Q-gap.
    pub qgap: f64,
    /// L1 distance to the previous episode's snapshot (none for episode 0:
    /// the metrics compare consecutive snapshots taken after episodes).
    pub convergence: Option<f64>,
    /// Share of states whose best action is unchanged since the previous
    /// episode's snapshot (none for episode 0).
    pub action_consistency: Option<f64>,
}

/// One entry of a Q-table snapshot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QTableRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Robot personality of the run.
    pub personality: String,
    /// The snapshot is taken after this episode (0-based).
    pub episode: usize,
    /// State (table VII).
    pub state: usize,
    /// Action (table VI).
    pub action: usize,
    /// Q(state, action).
    pub q: f64,
}

/// The traits of one participant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParticipantRow {
    /// Participant (0-based).
    pub participant: usize,
    /// Personalities in the order met, `;`-joined.
    pub sequence: String,
    /// Secondary-task skill z.
    pub skill: f64,
    /// Mean insertion time (s).
    pub insertion_mean: f64,
    /// Mean draining time (s).
    pub drain_mean: f64,
    /// Patience (s).
    pub patience: f64,
    /// Strategy switcher.
    pub switcher: bool,
    /// P(shift | failure).
    pub adaptability: f64,
    /// Acquiescence (scale points).
    pub acquiescence: f64,
    /// Extremity.
    pub extremity: f64,
    /// Attitude towards the robot (fluency latent shift).
    pub attitude: f64,
    /// The first strategy, e.g. `H1-H4-H6`.
    pub first_strategy: String,
}

/// Everything a simulated cohort produces, each table in deterministic order
/// (participant, then run order, then episode / item).
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct HandoverOutput {
    /// One row per participant.
    pub participants: Vec<ParticipantRow>,
    /// One row per episode (if `output.episodes`).
    pub episodes: Vec<EpisodeRow>,
    /// One row per run.
    pub runs: Vec<RunRow>,
    /// One row per questionnaire answer (if `output.items`).
    pub items: Vec<ItemRow>,
    /// One row per questionnaire score (if `output.items`).
    pub scores: Vec<ScoreRow>,
    /// One row per episode snapshot (if `output.episode_metrics`).
    pub episode_metrics: Vec<EpisodeMetricRow>,
    /// Q-table snapshot entries (as `output.qtables` and `output.qtable_entries` say).
    pub qtables: Vec<QTableRow>,
}
