//! The `[kitchen]` table: everything specific to study 4, Sophie's Kitchen,
//! a tabular Q-learner taught by real-time human reward (Thomaz, Hoffman &
//! Breazeal, "Real-Time Interactive Reinforcement Learning for Robots",
//! 2005, "the paper" below).
//!
//! The paper fixes the world, the step reward ρ = −0.04 and the human reward
//! range [−1, 1]; it is a position paper without participants, so every other
//! value (the learner's, the timing, the virtual teacher's) is a field here,
//! marked "not in the paper" with its reason in `studies/kitchen.toml`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::sweep::{LatencySweepConfig, MAX_SWEEP_TEACHERS, MAX_SWEEP_VALUES};
use super::world::{Topology, UseLocation, WorldOptions, OBJECTS, TRAY};
use crate::config::{Checker, ConfigError, Design, ModelTable, StudyFile};

/// Metric columns of the sessions table: what `[analysis] metrics` may name.
pub const SESSION_METRICS: [&str; 20] = [
    "actions",
    "episodes",
    "goals",
    "disasters",
    "first_goal_reached",
    "actions_to_first_goal",
    "learned",
    "greedy_length",
    "rewards_given",
    "feedback_rate",
    "habituation",
    "mean_reward",
    "positive_share",
    "anticipatory_share",
    "misattributed_share",
    "undos",
    "vetoes",
    "asks",
    "quit",
    "session_seconds",
];

/// The largest permuted block `[kitchen.allocation] block_size` may ask for.
pub const MAX_BLOCK_SIZE: usize = 10_000;
/// The longest session (s): 24 hours.
pub const MAX_SESSION_S: f64 = 86_400.0;
/// The most reference episodes per seed.
pub const MAX_REFERENCE_EPISODES: usize = 1_000_000;
/// The most reference seeds.
pub const MAX_REFERENCE_SEEDS: usize = 10_000;
/// The most actions one reference episode may take before it is cut (`open`).
pub const MAX_EPISODE_ACTIONS: u64 = 100_000_000;

/// `[kitchen]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct KitchenModel {
    /// Permuted-block allocation of the teachers to the conditions.
    pub allocation: Allocation,
    /// The world's open choices (spec E1–E6).
    #[serde(default)]
    pub world: WorldConfig,
    /// Rewards: ρ, goal, disaster, the human range and how they combine.
    pub reward: RewardConfig,
    /// The Q-learner.
    pub agent: AgentConfig,
    /// The real-time clock and the reference agent's length.
    pub timing: TimingConfig,
    /// What each condition (study level) shows and does.
    pub conditions: BTreeMap<String, ConditionConfig>,
    /// The virtual teachers.
    pub population: PopulationConfig,
    /// Which tables are written.
    #[serde(default)]
    pub output: OutputConfig,
    /// The dose–response of misattribution over the teachers' latency (none: not run).
    #[serde(default)]
    pub latency_sweep: Option<LatencySweepConfig>,
}

/// `[kitchen.allocation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Allocation {
    /// Block size of the permuted blocks (a multiple of the number of conditions).
    pub block_size: usize,
}

/// `topology`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum TopologyName {
    /// "arranged in a ring".
    #[default]
    Ring,
    /// Shelf – Table – Oven.
    Line,
}

/// `use_location`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum UseLocationName {
    /// USE works only at the Table.
    #[default]
    Table,
    /// USE works everywhere.
    Anywhere,
}

/// `bowl_after_pour`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum BowlAfterPour {
    /// The batter moved to the Tray.
    #[default]
    Empty,
    /// The Bowl stays `stirred`.
    Stirred,
}

/// `empty_tray_in_oven`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum EmptyTray {
    /// Harmless.
    #[default]
    Allowed,
    /// A disaster.
    Disaster,
}

/// `[kitchen.world]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldConfig {
    /// E1.
    #[serde(default)]
    pub topology: TopologyName,
    /// E2.
    #[serde(default)]
    pub use_location: UseLocationName,
    /// E4.
    #[serde(default)]
    pub bowl_after_pour: BowlAfterPour,
    /// E6: an empty Tray in the Oven.
    #[serde(default)]
    pub empty_tray_in_oven: EmptyTray,
    /// E6: objects whose PUT-DOWN in the Oven is a disaster (Flour, Eggs, Spoon, Bowl).
    #[serde(default = "default_disasters")]
    pub disasters: Vec<String>,
}

fn default_disasters() -> Vec<String> {
    ["Flour", "Eggs", "Spoon", "Bowl"].iter().map(|s| s.to_string()).collect()
}

impl Default for WorldConfig {
    fn default() -> Self {
        WorldConfig {
            topology: TopologyName::Ring,
            use_location: UseLocationName::Table,
            bowl_after_pour: BowlAfterPour::Empty,
            empty_tray_in_oven: EmptyTray::Allowed,
            disasters: default_disasters(),
        }
    }
}

impl WorldConfig {
    /// The options of [`super::world::World::new`] (names validated).
    pub fn options(&self) -> WorldOptions {
        WorldOptions {
            topology: match self.topology {
                TopologyName::Ring => Topology::Ring,
                TopologyName::Line => Topology::Line,
            },
            use_location: match self.use_location {
                UseLocationName::Table => UseLocation::Table,
                UseLocationName::Anywhere => UseLocation::Anywhere,
            },
            bowl_stays_stirred: self.bowl_after_pour == BowlAfterPour::Stirred,
            empty_tray_disaster: self.empty_tray_in_oven == EmptyTray::Disaster,
            disasters: self
                .disasters
                .iter()
                .filter_map(|d| OBJECTS.iter().position(|o| o == d).map(|i| i as u8))
                .collect(),
        }
    }
}

/// How human and environment reward combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Integration {
    /// A step with human reward gets clamp(Σ r_h) instead of ρ.
    Replace,
    /// r_env + Σ r_h.
    Sum,
}

/// `[kitchen.reward]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// ρ, the reward of every non-terminal state.
    pub step: f64,
    /// The goal's reward.
    pub goal: f64,
    /// A disaster's reward.
    pub disaster: f64,
    /// The slider's range [lo, hi].
    pub human_range: [f64; 2],
    /// `replace` or `sum`.
    pub integration: Integration,
}

/// The credit-assignment rule of a human reward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Credit {
    /// The last action whose execution had begun when the reward arrived.
    Latest,
    /// During a gaze, the announced action; else as `latest`.
    GazeAware,
}

/// What a step without human reward gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Silence {
    /// The environment's reward.
    Environment,
    /// After the first goal, `silence_reward` ("no feedback is good feedback").
    Good,
}

/// `[kitchen.agent]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AgentConfig {
    /// Learning rate α.
    pub alpha: f64,
    /// Discount γ.
    pub gamma: f64,
    /// ε of ε-greedy.
    pub epsilon: f64,
    /// Q0 of every legal pair.
    pub q_init: f64,
    /// `latest` or `gaze_aware`.
    pub credit: Credit,
    /// A negative reward during a gaze cancels the announced action (needs `gaze_aware`).
    #[serde(default)]
    pub veto: bool,
    /// α × this for a step whose credited human sum is negative (1: off).
    #[serde(default = "one")]
    pub negative_alpha_scale: f64,
    /// `environment` or `good`.
    #[serde(default = "silence_environment")]
    pub silence: Silence,
    /// The reward of a silent step with `silence = "good"`.
    #[serde(default)]
    pub silence_reward: f64,
    /// Seconds without human reward after which the agent asks for
    /// encouragement (0: never).
    #[serde(default)]
    pub ask_after_s: f64,
}

fn one() -> f64 {
    1.0
}

fn silence_environment() -> Silence {
    Silence::Environment
}

/// The pace of the actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Pace {
    /// One action every `step_s`.
    Fixed,
    /// `known_step_s` in states visited `known_visits` times, else `unknown_step_s`.
    Adaptive,
}

fn pace_fixed() -> Pace {
    Pace::Fixed
}

/// `[kitchen.timing]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TimingConfig {
    /// Seconds per action (gaze or pause, then execution).
    pub step_s: f64,
    /// The gaze (or the equal pause) at the start of each step.
    pub gaze_s: f64,
    /// The longest session.
    pub session_s: f64,
    /// `fixed` or `adaptive`.
    #[serde(default = "pace_fixed")]
    pub pace: Pace,
    /// `pace = "adaptive"`: seconds per step in known states.
    #[serde(default)]
    pub known_step_s: f64,
    /// `pace = "adaptive"`: seconds per step in the others.
    #[serde(default)]
    pub unknown_step_s: f64,
    /// `pace = "adaptive"`: visits that make a state known.
    #[serde(default)]
    pub known_visits: u32,
    /// Episodes of the environment-only reference agent per seed.
    pub reference_episodes: usize,
    /// Seeds of the reference agent.
    pub reference_seeds: usize,
    /// A reference episode longer than this is cut (`outcome = "open"`).
    #[serde(default = "default_episode_cap")]
    pub reference_episode_cap: u64,
}

fn default_episode_cap() -> u64 {
    10_000_000
}

/// What the agent shows before each action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GazeMode {
    /// A pause of `gaze_s`.
    None,
    /// A gaze at the target of the chosen action.
    Intent,
}

/// `[kitchen.conditions.NAME]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConditionConfig {
    /// `none` or `intent`.
    pub gaze: GazeMode,
    /// Whether the agent undoes a step its teacher punished.
    pub undo: bool,
}

/// A Beta distribution by mean and concentration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BetaConfig {
    /// Mean in (0, 1).
    pub mean: f64,
    /// a + b.
    pub concentration: f64,
}

/// Latency of the rewards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LatencyConfig {
    /// Median over teachers (s).
    pub median: f64,
    /// Log-sd of the teachers' medians.
    pub between_log_sd: f64,
    /// Log-sd of one teacher's rewards.
    pub within_log_sd: f64,
}

/// Habituation of the answers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HabituationConfig {
    /// κ: goals seen for the answer probability to fall by 1/e of its way to the floor (0: off).
    pub goals: f64,
    /// The floor for good actions.
    pub floor_good: f64,
    /// The floor for bad and useless actions.
    pub floor_bad: f64,
    /// Attention fatigue: × e^(−t / attention_s) (0: off).
    pub attention_s: f64,
}

/// Motivation and quitting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotivationConfig {
    /// Median patience (s): motivation falls by 1/patience per second.
    pub patience_median: f64,
    /// Its log-sd over teachers.
    pub patience_log_sd: f64,
    /// Gain when the agent advances the recipe (a new Bowl or Tray state in the episode).
    pub advance: f64,
    /// Gain at a goal.
    pub goal: f64,
    /// Whether a teacher at motivation 0 quits (false: sensitivity run).
    #[serde(default = "yes")]
    pub quitting: bool,
}

fn yes() -> bool {
    true
}

/// The teacher's expectation of an undo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RepeatConfig {
    /// Answer probability for a repeated punished (s, a).
    pub answer: f64,
    /// Magnitude factor.
    pub scale: f64,
    /// Motivation change.
    pub motivation: f64,
}

/// `[kitchen.population]`: the virtual teachers (none of it in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PopulationConfig {
    /// p0 ~ Beta: the per-action answer probability.
    pub answer: BetaConfig,
    /// Useless actions are answered at this × p0.
    pub useless_rate: f64,
    /// |reward| ~ U(lo, hi) for good and bad actions.
    pub magnitude: [f64; 2],
    /// The value for a useless action.
    pub useless_value: f64,
    /// N(0, noise²) on every reward.
    pub noise: f64,
    /// Probability that an appraisal is replaced by a random one.
    pub appraisal_error: f64,
    /// b(0): the bias of every reward.
    pub positivity: f64,
    /// sd per minute of the random walk of the bias.
    pub drift_per_minute: f64,
    /// Latency.
    pub latency: LatencyConfig,
    /// Share of answers given on the gaze (gaze conditions).
    pub anticipation: BetaConfig,
    /// Habituation.
    pub habituation: HabituationConfig,
    /// Motivation and quitting.
    pub motivation: MotivationConfig,
    /// After a negative reward, a repeat of the same (s, a) in the episode.
    pub repeat_after_negative: RepeatConfig,
    /// Share of "goal coaches" who answer recipe advances and goals (0.9) far
    /// more than other actions (0.1).
    #[serde(default)]
    pub goal_coach_share: f64,
}

/// Which Q-values are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(rename_all = "snake_case")]
pub enum QTables {
    /// None.
    #[default]
    None,
    /// Every teacher's final table, non-zero visited pairs only.
    Final,
}

/// `[kitchen.output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// `data/steps.csv`: one row per action.
    #[serde(default)]
    pub steps: bool,
    /// `data/rewards.csv`: one row per human reward.
    #[serde(default = "yes")]
    pub rewards: bool,
    /// `data/episodes.csv`.
    #[serde(default = "yes")]
    pub episodes: bool,
    /// `data/qtables.csv`.
    #[serde(default)]
    pub qtables: QTables,
    /// `data/reference_runs.csv` (the environment-only agent).
    #[serde(default = "yes")]
    pub reference: bool,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig { steps: false, rewards: true, episodes: true, qtables: QTables::None, reference: true }
    }
}

impl ModelTable for KitchenModel {
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        let s = &file.study;
        if s.design != Design::Between {
            return Err(ck.err("study.design", "the kitchen study compares teachers between conditions (`design = \"between\"`)"));
        }
        if s.episodes != 1 {
            return Err(ck.err(
                "study.episodes",
                "one teaching session per teacher (`episodes = 1`); its length is `kitchen.timing.session_s`",
            ));
        }
        let levels = &s.conditions.levels;
        let k = self.allocation.block_size;
        if k == 0 || k > MAX_BLOCK_SIZE || !k.is_multiple_of(levels.len()) {
            return Err(ck.err(
                "kitchen.allocation.block_size",
                format!(
                    "must be a positive multiple of the number of levels ({}) and at most {MAX_BLOCK_SIZE}, got {k}",
                    levels.len()
                ),
            ));
        }
        for level in levels {
            if !self.conditions.contains_key(level) {
                return Err(ck.err(
                    "kitchen.conditions",
                    format!("no `{level} = {{ gaze = …, undo = … }}` for the level \"{level}\" of the study"),
                ));
            }
        }
        for name in self.conditions.keys() {
            if !levels.contains(name) {
                return Err(
                    ck.err(format!("kitchen.conditions.{name}"), format!("\"{name}\" is not a level of the study"))
                );
            }
        }
        self.validate_world(ck)?;
        self.validate_agent(ck)?;
        self.validate_timing(ck)?;
        self.validate_population(ck)?;
        self.validate_sweep(ck)
    }
}

impl KitchenModel {
    fn validate_world(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        for (i, d) in self.world.disasters.iter().enumerate() {
            match OBJECTS.iter().position(|o| o == d) {
                Some(o) if o as u8 != TRAY => {}
                _ => {
                    return Err(ck.err(
                        format!("kitchen.world.disasters[{i}]"),
                        format!(
                            "\"{d}\" is not one of Flour, Eggs, Spoon, Bowl (an empty Tray in the Oven is `empty_tray_in_oven`)"
                        ),
                    ))
                }
            }
        }
        let r = &self.reward;
        ck.closed("kitchen.reward.step", r.step, -1e3, 1e3)?;
        ck.closed("kitchen.reward.goal", r.goal, -1e3, 1e3)?;
        ck.closed("kitchen.reward.disaster", r.disaster, -1e3, 1e3)?;
        let [lo, hi] = r.human_range;
        ck.closed("kitchen.reward.human_range[0]", lo, -1e3, 1e3)?;
        ck.closed("kitchen.reward.human_range[1]", hi, -1e3, 1e3)?;
        if lo >= hi {
            return Err(ck.err("kitchen.reward.human_range", format!("needs lo < hi, got [{lo}, {hi}]")));
        }
        Ok(())
    }

    fn validate_agent(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let a = &self.agent;
        ck.closed("kitchen.agent.alpha", a.alpha, 1e-9, 1.0)?;
        ck.half_open("kitchen.agent.gamma", a.gamma, 0.0, 1.0)?;
        ck.probability("kitchen.agent.epsilon", a.epsilon)?;
        ck.closed("kitchen.agent.q_init", a.q_init, -1e3, 1e3)?;
        ck.closed("kitchen.agent.negative_alpha_scale", a.negative_alpha_scale, 0.0, 100.0)?;
        ck.closed("kitchen.agent.silence_reward", a.silence_reward, -1e3, 1e3)?;
        ck.closed("kitchen.agent.ask_after_s", a.ask_after_s, 0.0, MAX_SESSION_S)?;
        if a.veto && a.credit != Credit::GazeAware {
            return Err(ck.err(
                "kitchen.agent.veto",
                "a veto acts on a reward that arrives during the gaze: it needs `credit = \"gaze_aware\"`",
            ));
        }
        Ok(())
    }

    fn validate_timing(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let t = &self.timing;
        ck.closed("kitchen.timing.step_s", t.step_s, 0.01, 3600.0)?;
        ck.closed("kitchen.timing.gaze_s", t.gaze_s, 0.0, 3600.0)?;
        if t.gaze_s >= t.step_s {
            return Err(ck.err(
                "kitchen.timing.gaze_s",
                format!("the gaze is part of a step: needs gaze_s < step_s ({}), got {}", t.step_s, t.gaze_s),
            ));
        }
        ck.closed("kitchen.timing.session_s", t.session_s, t.step_s, MAX_SESSION_S)?;
        if t.pace == Pace::Adaptive {
            for (f, v) in [("known_step_s", t.known_step_s), ("unknown_step_s", t.unknown_step_s)] {
                if !(v.is_finite() && v > t.gaze_s && v <= 3600.0) {
                    return Err(ck.err(
                        format!("kitchen.timing.{f}"),
                        format!("with `pace = \"adaptive\"` it must exceed gaze_s ({}) and be ≤ 3600, got {v}", t.gaze_s),
                    ));
                }
            }
            if t.known_visits == 0 {
                return Err(ck.err("kitchen.timing.known_visits", "with `pace = \"adaptive\"` it must be at least 1"));
            }
        }
        if t.reference_episodes > MAX_REFERENCE_EPISODES {
            return Err(ck.err("kitchen.timing.reference_episodes", format!("at most {MAX_REFERENCE_EPISODES}")));
        }
        if t.reference_seeds > MAX_REFERENCE_SEEDS {
            return Err(ck.err("kitchen.timing.reference_seeds", format!("at most {MAX_REFERENCE_SEEDS}")));
        }
        if t.reference_episode_cap == 0 || t.reference_episode_cap > MAX_EPISODE_ACTIONS {
            return Err(ck.err("kitchen.timing.reference_episode_cap", format!("must be in [1, {MAX_EPISODE_ACTIONS}]")));
        }
        Ok(())
    }

    fn validate_sweep(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let Some(sw) = &self.latency_sweep else { return Ok(()) };
        if sw.medians.is_empty() || sw.medians.len() > MAX_SWEEP_VALUES {
            return Err(ck.err(
                "kitchen.latency_sweep.medians",
                format!("needs 1 to {MAX_SWEEP_VALUES} latencies (s), got {}", sw.medians.len()),
            ));
        }
        for (i, &v) in sw.medians.iter().enumerate() {
            ck.closed(&format!("kitchen.latency_sweep.medians[{i}]"), v, 1e-3, 600.0)?;
            if i > 0 && v <= sw.medians[i - 1] {
                return Err(ck.err(
                    format!("kitchen.latency_sweep.medians[{i}]"),
                    format!("the latencies must increase, got {} after {}", v, sw.medians[i - 1]),
                ));
            }
        }
        if sw.teachers < 2 || sw.teachers > MAX_SWEEP_TEACHERS {
            return Err(ck.err(
                "kitchen.latency_sweep.teachers",
                format!("must be in [2, {MAX_SWEEP_TEACHERS}] (teachers per latency), got {}", sw.teachers),
            ));
        }
        Ok(())
    }

    fn validate_population(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let p = &self.population;
        let f = |k: &str| format!("kitchen.population.{k}");
        ck.open_unit(&f("answer.mean"), p.answer.mean)?;
        ck.closed(&f("answer.concentration"), p.answer.concentration, 1e-3, 1e6)?;
        ck.probability(&f("useless_rate"), p.useless_rate)?;
        let [lo, hi] = p.magnitude;
        ck.closed(&f("magnitude[0]"), lo, 0.0, 1e3)?;
        ck.closed(&f("magnitude[1]"), hi, lo, 1e3)?;
        ck.closed(&f("useless_value"), p.useless_value, -1e3, 1e3)?;
        ck.closed(&f("noise"), p.noise, 0.0, 1e3)?;
        ck.probability(&f("appraisal_error"), p.appraisal_error)?;
        ck.closed(&f("positivity"), p.positivity, -1e3, 1e3)?;
        ck.closed(&f("drift_per_minute"), p.drift_per_minute, 0.0, 1e3)?;
        ck.closed(&f("latency.median"), p.latency.median, 1e-3, 600.0)?;
        ck.closed(&f("latency.between_log_sd"), p.latency.between_log_sd, 0.0, 5.0)?;
        ck.closed(&f("latency.within_log_sd"), p.latency.within_log_sd, 0.0, 5.0)?;
        ck.open_unit(&f("anticipation.mean"), p.anticipation.mean)?;
        ck.closed(&f("anticipation.concentration"), p.anticipation.concentration, 1e-3, 1e6)?;
        let h = &p.habituation;
        ck.closed(&f("habituation.goals"), h.goals, 0.0, 1e6)?;
        ck.probability(&f("habituation.floor_good"), h.floor_good)?;
        ck.probability(&f("habituation.floor_bad"), h.floor_bad)?;
        ck.closed(&f("habituation.attention_s"), h.attention_s, 0.0, 1e9)?;
        let m = &p.motivation;
        ck.closed(&f("motivation.patience_median"), m.patience_median, 1.0, 1e9)?;
        ck.closed(&f("motivation.patience_log_sd"), m.patience_log_sd, 0.0, 5.0)?;
        ck.closed(&f("motivation.advance"), m.advance, 0.0, 1.0)?;
        ck.closed(&f("motivation.goal"), m.goal, 0.0, 1.0)?;
        let r = &p.repeat_after_negative;
        ck.probability(&f("repeat_after_negative.answer"), r.answer)?;
        ck.closed(&f("repeat_after_negative.scale"), r.scale, 0.0, 100.0)?;
        ck.closed(&f("repeat_after_negative.motivation"), r.motivation, -1.0, 1.0)?;
        ck.probability(&f("goal_coach_share"), p.goal_coach_share)
    }
}
