//! The `[handover]` table: everything specific to study 1, the co-learning
//! handover with four robot personalities (Dolfin, *Co-Learning in Hybrid
//! Teams with Varying Robot Personalities*, TU Delft, 2025; the "seed paper").
//!
//! Every number the paper fixes is a value in `studies/handover.toml`; what the
//! paper leaves open (the virtual participant, the interaction model, the time
//! limit) is declared there too, with the reasoning in the file's comments.
//! The field docs below say which paper section a field comes from.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::config::{Checker, ConfigError, ModelTable, ResponseKind, StudyFile};
pub use crate::sim::likert::ResponseStyleConfig;
pub use crate::sim::policy_metrics::{MetricBasis, MetricScope};

/// Metric columns of the handover runs table, in the paper's order
/// (table III): what `[analysis] metrics` may name.
pub const RUN_METRICS: [&str; 11] = [
    "performance_rate",
    "cumulative_reward",
    "total_strategy_changes",
    "stability",
    "fluency_score",
    "patient_impatient_score",
    "leader_follower_score",
    "avg_entropy",
    "avg_qgap",
    "avg_convergence",
    "avg_action_consistency",
];

/// Name of the fluency questionnaire (appendix C) the model answers.
pub const FLUENCY_QUESTIONNAIRE: &str = "fluency";
/// Name of the perceived-personality questionnaire (section IV-C5).
pub const PERCEPTION_QUESTIONNAIRE: &str = "perception";
/// Item of [`PERCEPTION_QUESTIONNAIRE`]: 1 = very patient … 7 = very impatient.
pub const PATIENT_IMPATIENT_ITEM: &str = "patient_impatient";
/// Item of [`PERCEPTION_QUESTIONNAIRE`]: 1 = strong follower … 7 = strong leader.
pub const LEADER_FOLLOWER_ITEM: &str = "leader_follower";

/// `[handover]`: the robot, the task, the participants and the outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HandoverModel {
    /// Learner settings shared by all personalities (section III-C).
    pub robot: RobotConfig,
    /// The reward function (section III-C5).
    pub reward: RewardConfig,
    /// Timing rules of the task.
    pub task: TaskConfig,
    /// One entry per personality, including the baseline (section III-D).
    pub personalities: BTreeMap<String, PersonalityConfig>,
    /// Distributions of the virtual participants' traits.
    pub population: Population,
    /// How the two partners' behaviours combine into outcomes and events.
    pub interaction: InteractionConfig,
    /// How perceived personality scores arise.
    pub perception: PerceptionConfig,
    /// How the fluency questionnaire answers arise.
    pub fluency: FluencyConfig,
    /// Settings of the Q-table metrics (section IV-C4).
    pub metrics: MetricsConfig,
    /// Which tables the simulation produces.
    #[serde(default)]
    pub output: OutputConfig,
}

/// `[handover.robot]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Q(s, a) ~ `q_init_scale` · U(0, 1) on valid pairs (algorithm 2: 0.01).
    pub q_init_scale: f64,
    /// Orientation of the robot's hand when it leaves home with the item
    /// (the robot-orientation clause of its phase-2 decision state).
    pub home_orientation: Orientation,
    /// How invalid actions are handled by the ε-greedy choice and the
    /// bootstrap max.
    pub action_selection: ActionSelection,
    /// Whether the robot's Q-table starts afresh for every run or carries
    /// over the participant's runs (default: afresh).
    #[serde(default)]
    pub q_table: QTableLifetime,
}

/// How long one Q-table lives. Section IV-B runs the baseline and then the
/// four personalities with each participant and takes Q-table snapshots "to
/// see how the robot strategies evolved over the episodes"; whether a
/// personality's run starts from a fresh table (algorithm 2's initialisation)
/// or from the table the participant's previous run left is not said.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum QTableLifetime {
    /// Every run starts from algorithm 2's `0.01 · U(0, 1)` initialisation.
    #[default]
    PerRun,
    /// The first run (the baseline) starts fresh; every later run of the
    /// participant starts from the table the previous run left, learning with
    /// the new personality's ε schedule, α and rewards.
    PerParticipant,
}

/// How the learner treats actions invalid in the current phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ActionSelection {
    /// Algorithm 2: ε-greedy over all actions, an invalid choice is recorded
    /// and the choice repeated; `max_{a'} Q(s', a')` over all actions.
    RejectInvalid,
    /// ε-greedy and the bootstrap max over the valid actions only.
    ValidOnly,
}

/// A hand orientation (table II, table VII).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Orientation {
    /// Palm facing up.
    Serve,
    /// Palm facing down.
    Drop,
}

/// How the final reward is spread over the trajectory by the experience
/// replay (section III-C4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ReplayShare {
    /// Every valid step gets `R / (number of valid steps)`, so the shares add
    /// up to the final reward.
    PerValidStep,
    /// Every valid step gets `R / phases`.
    PerPhase,
}

/// `[handover.reward]` (section III-C5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// Number of phases a handover completes (phases 0–3).
    pub phases: u32,
    /// Reward per phase of a successful handover (+10).
    pub success_per_phase: f64,
    /// Reward per phase of a failed handover (−10).
    pub failure_per_phase: f64,
    /// Reward per unused second of the time limit on success (+2).
    pub unused_second: f64,
    /// Immediate reward for closing a closed or partially open hand (−2).
    pub closing_penalty: f64,
    /// How the replay spreads the final reward.
    pub replay_share: ReplayShare,
}

/// `[handover.task]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// Seconds from the episode start within which the handover must be
    /// complete (section III-C5; the paper gives no value).
    pub time_limit: f64,
    /// Seconds the human must hold the item for a success (section III-B: one second).
    pub hold_time: f64,
    /// Seconds the human needs to bring the hand to the robot's hand after
    /// the robot has stopped.
    pub reach_time: f64,
}

/// `[handover.personalities.NAME]` (section III-D).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PersonalityConfig {
    /// Exploration rate of the first episode.
    pub epsilon0: f64,
    /// Relative decay of ε after each episode: ε ← max(floor, ε·(1 − decay)).
    pub epsilon_decay: f64,
    /// Lowest ε.
    pub epsilon_floor: f64,
    /// Learning rate α.
    pub alpha: f64,
    /// Discount factor γ.
    pub gamma: f64,
    /// Immediate reward when choosing the 'serve' orientation while the
    /// human's hand is in view (section III-C5: "when appropriate"; leader: +10).
    pub serve_bonus: f64,
    /// Seconds per arm movement (baseline 5).
    pub move_time: f64,
    /// Seconds per hand movement (baseline 2).
    pub hand_time: f64,
    /// Joint stiffness relative to the baseline (impatient stiffer, patient softer).
    pub stiffness: f64,
}

/// `[handover.population]`: trait distributions of the virtual participants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Population {
    /// The secondary task (section III-A).
    pub secondary_task: SecondaryTask,
    /// Initial strategy preferences (table II).
    pub strategies: StrategyPreferences,
    /// Adaptation between episodes and runs.
    pub adaptation: Adaptation,
    /// Waiting before a forceful take.
    pub patience: Patience,
    /// Noise of the perception of the robot.
    pub perception: PerceptionNoise,
    /// Questionnaire response styles.
    pub response_style: ResponseStyleConfig,
}

/// `[handover.population.secondary_task]`: times in seconds. Per participant
/// a skill z ~ N(0, 1) shifts both means: mean_i = mean + skill_sd · z. Per
/// run a pace factor k ~ LogNormal(0, run_pace_log_sd²) scales both:
/// mean_ir = k · mean_i. Per episode a time ~ N(mean_ir, sd), truncated below
/// at `min_time`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SecondaryTask {
    /// Mean time to push the needle to the epidural space.
    pub insertion_mean: f64,
    /// Episode-to-episode sd of the insertion time.
    pub insertion_sd: f64,
    /// Between-participant sd of the mean insertion time.
    pub insertion_skill_sd: f64,
    /// Mean draining time.
    pub drain_mean: f64,
    /// Episode-to-episode sd of the draining time.
    pub drain_sd: f64,
    /// Between-participant sd of the mean draining time.
    pub drain_skill_sd: f64,
    /// Run-to-run sd of the log pace factor that scales both means (0: a
    /// participant keeps the same pace in every run).
    pub run_pace_log_sd: f64,
    /// Lower truncation of every time.
    pub min_time: f64,
}

/// `[handover.population.strategies]`: population preference weights over
/// the options of each phase; a participant's own preferences are a
/// Dirichlet draw centred on them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StrategyPreferences {
    /// H1 (ask as soon as draining starts), H2 (ask after draining), H3 (do not ask).
    pub ask: Vec<f64>,
    /// H4 (serve orientation), H5 (drop orientation).
    pub orientation: Vec<f64>,
    /// H6 (pull on the end-effector), H7 (wait for the robot to release).
    pub release: Vec<f64>,
    /// Dirichlet concentration of individual preferences (higher: closer to the population).
    pub concentration: f64,
}

/// `[handover.population.adaptation]`: win-stay / lose-shift with a
/// per-participant adaptability, strategy switchers and carry-over.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Adaptation {
    /// Mean of the Beta distribution of P(shift | failed episode).
    pub adaptability_mean: f64,
    /// Concentration (a + b) of that Beta distribution.
    pub adaptability_concentration: f64,
    /// Share of participants who are strategy switchers.
    pub switcher_share: f64,
    /// Mean adaptability of a switcher (same concentration).
    pub switcher_adaptability_mean: f64,
    /// P(shift | successful episode) of a non-switcher.
    pub shift_after_success: f64,
    /// P(shift | successful episode) of a switcher.
    pub switcher_shift_after_success: f64,
    /// P(shift | successful episode that needed a forceful take).
    pub shift_after_force_take: f64,
    /// P(the shift changes the phase the failure is attributed to) rather than a random phase.
    pub attribution: f64,
    /// Increase of the preference weight of each option used in a success.
    pub reinforcement: f64,
    /// P(a participant starts a new run with the strategy of the end of the previous run), per phase.
    pub carry_over: f64,
}

/// `[handover.population.patience]`: seconds a free participant waits at the
/// robot's hand before taking the object with force; log-normal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Patience {
    /// Median patience (s).
    pub median: f64,
    /// sd of log patience.
    pub log_sd: f64,
    /// Share of the time spent waiting for the robot to arrive that counts
    /// against patience once it is there.
    pub arrival_wait_weight: f64,
}

/// `[handover.population.perception]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PerceptionNoise {
    /// sd (scale points) of a participant's perception of a robot in one run.
    pub noise: f64,
}

/// `[handover.interaction]`: probabilities and delays of the interaction model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct InteractionConfig {
    /// P(a participant still draining catches an object released into their raised hand).
    pub catch_while_busy: f64,
    /// P(per episode) that a participant who raised a hand while draining touches the robot's hand.
    pub busy_touch: f64,
    /// P(the participant turns the hand to the robot's orientation when they differ).
    pub orientation_follow: f64,
    /// P(a release with misaligned hands drops the object).
    pub misalignment_drop: f64,
    /// Extra seconds a misaligned handover takes when it succeeds.
    pub misalignment_delay: f64,
    /// P(the object slips from a partially open hand nobody pulls on), per hand movement.
    pub partial_slip: f64,
    /// P(a forceful take drops the object).
    pub force_take_drop: f64,
}

/// `[handover.perception]`: latent perceived scores on the 1–7 scales.
///
/// Patient_Impatient latent = midpoint + `patience_bias` +
/// `speed_weight`·ln(ref_move / move) + `hand_weight`·ln(ref_hand / hand) +
/// `stiffness_weight`·ln(stiffness / ref_stiffness) + noise, where `ref_*`
/// are the values of the `reference` personality (log ratios: the
/// Weber–Fechner law of perceived magnitude).
///
/// Leader_Follower latent = midpoint + `leader_bias` + `lead_weight`·(2ℓ − 1)
/// + noise, where ℓ is the share of observed leading acts of the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PerceptionConfig {
    /// The personality the participant compares with (the first one they met).
    pub reference: String,
    /// Shift of the patient–impatient latent.
    pub patience_bias: f64,
    /// Weight of the log movement-speed ratio.
    pub speed_weight: f64,
    /// Weight of the log hand-speed ratio.
    pub hand_weight: f64,
    /// Weight of the log stiffness ratio.
    pub stiffness_weight: f64,
    /// Shift of the leader–follower latent.
    pub leader_bias: f64,
    /// Weight of the observed leading share.
    pub lead_weight: f64,
}

/// `[handover.fluency]`: latent fluency F of a run (scale points around the
/// midpoint) = `bias` + `performance_weight`·(2·success share − 1) +
/// `drop_weight`·drop share + `force_weight`·forceful-take share +
/// `misalignment_weight`·misalignment share + attitude_i + noise; items of
/// the improvement category add `improvement_weight`·(success share of the
/// second half − first half).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FluencyConfig {
    /// Overall shift.
    pub bias: f64,
    /// Weight of the run's success.
    pub performance_weight: f64,
    /// Weight of the share of episodes with a drop.
    pub drop_weight: f64,
    /// Weight of the share of episodes with a forceful take.
    pub force_weight: f64,
    /// Weight of the share of episodes with a misalignment.
    pub misalignment_weight: f64,
    /// Weight of the improvement within the run (improvement items).
    pub improvement_weight: f64,
    /// Category whose items get the improvement term.
    pub improvement_category: String,
    /// sd of a participant's general attitude towards the robot.
    pub attitude_sd: f64,
    /// sd of the run-to-run variation of F.
    pub run_noise: f64,
}

/// `[handover.metrics]` (section IV-C).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Temperature T of the softmax p(a|s) ∝ exp(Q(s,a)/T) (the paper: 1).
    pub softmax_temperature: f64,
    /// Performance rate = successes / episodes × `performance_scale` (100: percent).
    pub performance_scale: f64,
    /// States and actions the Q-table metrics range over (default: every
    /// state and action, as section IV-C4 writes them).
    #[serde(default)]
    pub scope: MetricScope,
    /// What the robot's part of a joint strategy is (default: the actions
    /// its policy prefers).
    #[serde(default)]
    pub robot_strategy: RobotStrategy,
    /// What the Q-gap and convergence are computed on (default: the
    /// Q-values, as section IV-C4's formulas).
    #[serde(default)]
    pub measured_on: MetricBasis,
    /// Whether the table a run starts from counts as its first snapshot, so
    /// that convergence and consistency also compare it with the table after
    /// the first episode (default: it does not; the snapshots are those taken
    /// after the episodes).
    #[serde(default)]
    pub first_snapshot: FirstSnapshot,
}

/// The first Q-table snapshot of a run (section IV-B: "snapshots of the
/// Q-table are taken to see how the robot strategies evolved over the
/// episodes"; when is not said).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FirstSnapshot {
    /// The table after the first episode: 11 snapshots, 10 consecutive pairs.
    #[default]
    AfterFirstEpisode,
    /// The table the run starts from: 12 snapshots, 11 pairs (entropy and
    /// Q-gap still average the 11 tables after the episodes).
    RunStart,
}

/// The robot's part of a joint strategy (section IV-C3: "the robot's chosen
/// strategy, linked to its action space"), per phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RobotStrategy {
    /// The action the robot's policy prefers at each decision (its greedy
    /// action, or none when it has no preferred action): exploratory choices
    /// are deviations from the strategy, not changes of it.
    #[default]
    Policy,
    /// The action the robot took, exploratory or not.
    Actions,
}

/// Which Q-table snapshots the qtables output holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum QTableSnapshots {
    /// None.
    None,
    /// The snapshot after the last episode of each run.
    #[default]
    Final,
    /// The snapshot after every episode.
    EveryEpisode,
}

/// Which Q-table entries a snapshot holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum QTableEntries {
    /// The learnable (valid) state–action pairs only.
    #[default]
    Valid,
    /// All 17 × 8 pairs.
    All,
}

/// `[handover.output]`: what the simulation produces besides the runs table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Produce the episodes table.
    #[serde(default = "yes")]
    pub episodes: bool,
    /// Produce the items and scores tables.
    #[serde(default = "yes")]
    pub items: bool,
    /// Produce the per-episode Q-metrics table.
    #[serde(default = "yes")]
    pub episode_metrics: bool,
    /// Which Q-table snapshots to produce.
    #[serde(default)]
    pub qtables: QTableSnapshots,
    /// Which entries of each snapshot.
    #[serde(default)]
    pub qtable_entries: QTableEntries,
}

fn yes() -> bool {
    true
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            episodes: true,
            items: true,
            episode_metrics: true,
            qtables: QTableSnapshots::Final,
            qtable_entries: QTableEntries::Valid,
        }
    }
}

impl ModelTable for HandoverModel {
    /// Checks ranges and references against the rest of `file`.
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        let r = &self.robot;
        ck.non_negative("handover.robot.q_init_scale", r.q_init_scale)?;
        ck.magnitude("handover.robot.q_init_scale", r.q_init_scale)?;

        let w = &self.reward;
        if w.phases < 1 {
            return Err(ck.err("handover.reward.phases", "must be at least 1"));
        }
        ck.magnitude("handover.reward.success_per_phase", w.success_per_phase)?;
        ck.magnitude("handover.reward.failure_per_phase", w.failure_per_phase)?;
        ck.magnitude("handover.reward.unused_second", w.unused_second)?;
        ck.magnitude("handover.reward.closing_penalty", w.closing_penalty)?;

        let t = &self.task;
        ck.positive("handover.task.time_limit", t.time_limit)?;
        ck.non_negative("handover.task.hold_time", t.hold_time)?;
        ck.non_negative("handover.task.reach_time", t.reach_time)?;
        for (key, value) in [("time_limit", t.time_limit), ("hold_time", t.hold_time), ("reach_time", t.reach_time)] {
            ck.magnitude(&format!("handover.task.{key}"), value)?;
        }

        let c = &file.study.conditions;
        let needed = c.levels.iter().chain(c.baseline.iter());
        for level in needed {
            if !self.personalities.contains_key(level) {
                return Err(ck.err(
                    "handover.personalities",
                    format!("no [handover.personalities.{level}] for the level \"{level}\" of the study"),
                ));
            }
        }
        for (name, p) in &self.personalities {
            let f = |k: &str| format!("handover.personalities.{name}.{k}");
            ck.closed(&f("epsilon0"), p.epsilon0, 0.0, 1.0)?;
            ck.half_open(&f("epsilon_decay"), p.epsilon_decay, 0.0, 1.0)?;
            ck.closed(&f("epsilon_floor"), p.epsilon_floor, 0.0, 1.0)?;
            if p.epsilon_floor > p.epsilon0 {
                return Err(ck.err(
                    f("epsilon_floor"),
                    format!("the lowest ε ({}) is above the first ε (epsilon0 = {})", p.epsilon_floor, p.epsilon0),
                ));
            }
            if p.alpha.is_nan() || p.alpha <= 0.0 || p.alpha > 1.0 {
                return Err(ck.err(f("alpha"), format!("the learning rate must be in (0, 1], got {}", p.alpha)));
            }
            ck.closed(&f("gamma"), p.gamma, 0.0, 1.0)?;
            ck.finite(&f("serve_bonus"), p.serve_bonus)?;
            ck.positive(&f("move_time"), p.move_time)?;
            ck.positive(&f("hand_time"), p.hand_time)?;
            ck.positive(&f("stiffness"), p.stiffness)?;
        }

        let pop = &self.population;
        let s = &pop.secondary_task;
        let b = "handover.population.secondary_task";
        ck.positive(&format!("{b}.insertion_mean"), s.insertion_mean)?;
        ck.non_negative(&format!("{b}.insertion_sd"), s.insertion_sd)?;
        ck.non_negative(&format!("{b}.insertion_skill_sd"), s.insertion_skill_sd)?;
        ck.positive(&format!("{b}.drain_mean"), s.drain_mean)?;
        ck.non_negative(&format!("{b}.drain_sd"), s.drain_sd)?;
        ck.non_negative(&format!("{b}.drain_skill_sd"), s.drain_skill_sd)?;
        ck.non_negative(&format!("{b}.run_pace_log_sd"), s.run_pace_log_sd)?;
        ck.positive(&format!("{b}.min_time"), s.min_time)?;

        let st = &pop.strategies;
        let b = "handover.population.strategies";
        ck.weights(&format!("{b}.ask"), &st.ask, 3)?;
        ck.weights(&format!("{b}.orientation"), &st.orientation, 2)?;
        ck.weights(&format!("{b}.release"), &st.release, 2)?;
        ck.positive(&format!("{b}.concentration"), st.concentration)?;

        let a = &pop.adaptation;
        let b = "handover.population.adaptation";
        ck.open_unit(&format!("{b}.adaptability_mean"), a.adaptability_mean)?;
        ck.positive(&format!("{b}.adaptability_concentration"), a.adaptability_concentration)?;
        ck.probability(&format!("{b}.switcher_share"), a.switcher_share)?;
        ck.open_unit(&format!("{b}.switcher_adaptability_mean"), a.switcher_adaptability_mean)?;
        ck.probability(&format!("{b}.shift_after_success"), a.shift_after_success)?;
        ck.probability(&format!("{b}.switcher_shift_after_success"), a.switcher_shift_after_success)?;
        ck.probability(&format!("{b}.shift_after_force_take"), a.shift_after_force_take)?;
        ck.probability(&format!("{b}.attribution"), a.attribution)?;
        ck.non_negative(&format!("{b}.reinforcement"), a.reinforcement)?;
        ck.probability(&format!("{b}.carry_over"), a.carry_over)?;

        let p = &pop.patience;
        let b = "handover.population.patience";
        ck.positive(&format!("{b}.median"), p.median)?;
        ck.non_negative(&format!("{b}.log_sd"), p.log_sd)?;
        ck.closed(&format!("{b}.arrival_wait_weight"), p.arrival_wait_weight, 0.0, 1.0)?;

        ck.non_negative("handover.population.perception.noise", pop.perception.noise)?;

        let rs = &pop.response_style;
        let b = "handover.population.response_style";
        ck.non_negative(&format!("{b}.acquiescence_sd"), rs.acquiescence_sd)?;
        ck.positive(&format!("{b}.extremity_mean"), rs.extremity_mean)?;
        ck.non_negative(&format!("{b}.extremity_sd"), rs.extremity_sd)?;
        ck.non_negative(&format!("{b}.item_noise"), rs.item_noise)?;

        let i = &self.interaction;
        let b = "handover.interaction";
        ck.probability(&format!("{b}.catch_while_busy"), i.catch_while_busy)?;
        ck.probability(&format!("{b}.busy_touch"), i.busy_touch)?;
        ck.probability(&format!("{b}.orientation_follow"), i.orientation_follow)?;
        ck.probability(&format!("{b}.misalignment_drop"), i.misalignment_drop)?;
        ck.non_negative(&format!("{b}.misalignment_delay"), i.misalignment_delay)?;
        ck.probability(&format!("{b}.partial_slip"), i.partial_slip)?;
        ck.probability(&format!("{b}.force_take_drop"), i.force_take_drop)?;

        let pc = &self.perception;
        let b = "handover.perception";
        if !self.personalities.contains_key(&pc.reference) {
            return Err(ck.err(format!("{b}.reference"), format!("\"{}\" is not a personality", pc.reference)));
        }
        for (k, v) in [
            ("patience_bias", pc.patience_bias),
            ("speed_weight", pc.speed_weight),
            ("hand_weight", pc.hand_weight),
            ("stiffness_weight", pc.stiffness_weight),
            ("leader_bias", pc.leader_bias),
            ("lead_weight", pc.lead_weight),
        ] {
            ck.finite(&format!("{b}.{k}"), v)?;
        }

        let fl = &self.fluency;
        let b = "handover.fluency";
        for (k, v) in [
            ("bias", fl.bias),
            ("performance_weight", fl.performance_weight),
            ("drop_weight", fl.drop_weight),
            ("force_weight", fl.force_weight),
            ("misalignment_weight", fl.misalignment_weight),
            ("improvement_weight", fl.improvement_weight),
        ] {
            ck.finite(&format!("{b}.{k}"), v)?;
        }
        ck.non_negative(&format!("{b}.attitude_sd"), fl.attitude_sd)?;
        ck.non_negative(&format!("{b}.run_noise"), fl.run_noise)?;

        ck.positive("handover.metrics.softmax_temperature", self.metrics.softmax_temperature)?;
        ck.positive("handover.metrics.performance_scale", self.metrics.performance_scale)?;

        // `[analysis] items` are numeric columns of the runs table.
        for (i, item) in file.analysis.items.iter().enumerate() {
            if !RUN_METRICS.contains(&item.as_str()) {
                return Err(ck.err(
                    format!("analysis.items[{i}]"),
                    format!("\"{item}\" is not a numeric column of the runs table ({})", RUN_METRICS.join(", ")),
                ));
            }
        }

        // The questionnaires the model answers.
        let Some(fq) = file.questionnaires.get(FLUENCY_QUESTIONNAIRE) else {
            return Err(
                ck.err("questionnaires", format!("the handover model needs [questionnaires.{FLUENCY_QUESTIONNAIRE}]"))
            );
        };
        if !fq.categories.iter().any(|c| c.name == fl.improvement_category) {
            return Err(ck.err(
                format!("{b}.improvement_category"),
                format!("no category \"{}\" in [questionnaires.{FLUENCY_QUESTIONNAIRE}]", fl.improvement_category),
            ));
        }
        let Some(pq) = file.questionnaires.get(PERCEPTION_QUESTIONNAIRE) else {
            return Err(ck.err(
                "questionnaires",
                format!("the handover model needs [questionnaires.{PERCEPTION_QUESTIONNAIRE}]"),
            ));
        };
        if pq.kind != ResponseKind::Bipolar {
            return Err(ck.err(
                format!("questionnaires.{PERCEPTION_QUESTIONNAIRE}.kind"),
                "perceived-personality ratings are `bipolar`",
            ));
        }
        for id in [PATIENT_IMPATIENT_ITEM, LEADER_FOLLOWER_ITEM] {
            if !pq.items.iter().any(|it| it.id == id) {
                return Err(ck.err(
                    format!("questionnaires.{PERCEPTION_QUESTIONNAIRE}.items"),
                    format!("the handover model needs an item with id \"{id}\""),
                ));
            }
        }
        Ok(())
    }
}
