//! The `[emotion]` table: everything specific to study 3, a Khepera-like
//! robot whose emotions decide when its behaviour-based Q-learner re-decides
//! (Gadanho & Hallam, *Emotion-triggered Learning in Autonomous Robot
//! Control*, "the paper" below; appendix eqs 1–9).
//!
//! Every number the paper fixes is a value in `studies/emotion.toml` (γ, ξ,
//! the tolerance, the 10 000-step limit, the 35-step interval, the protocol);
//! the paper gives none of the emotion constants, sensor, arena or energy
//! values, so those are declared there too, each marked "not in the paper"
//! with its reason.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::config::{Checker, ConfigError, Design, ModelTable, StudyFile};

/// Metric columns of the trials table (means over the summary periods and
/// the mechanism measures): what `[analysis] metrics` may name.
pub const TRIAL_METRICS: [&str; 10] = [
    "reinforcement",
    "event_reinforcement",
    "energy",
    "collisions_pct",
    "events_pct",
    "still_share",
    "sources_used",
    "steps_per_event",
    "converged_period",
    "total_steps",
];

/// The most steps a trial may last (a bound on run time: 10⁹ steps are
/// about 15 CPU-minutes for one trial).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// The most walls or lamps an arena may have.
pub const MAX_OBJECTS: usize = 10_000;

/// `[emotion]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmotionModel {
    /// Trial length and evaluation periods (*Results*).
    pub protocol: Protocol,
    /// The robot's body and sensors (Khepera Simulator conventions).
    pub robot: RobotConfig,
    /// The arena (figure 2 or figure 7), as data.
    pub arena: ArenaConfig,
    /// Energy use and food sources (*Experiments*).
    pub energy: EnergyConfig,
    /// How sensations arise from the body and the sensors (*The Emotion System*).
    pub sensations: SensationConfig,
    /// The emotion model's constants (appendix eqs 4–9).
    pub emotions: EmotionsConfig,
    /// The motor laws of the three behaviours (*The Adaptive Controller*).
    pub behaviours: BehaviourConfig,
    /// The Q-learner (*The Adaptive Controller*).
    pub learner: LearnerConfig,
    /// The hand-crafted controller's rules (not in the paper).
    pub hand_crafted: HandCraftedConfig,
    /// Each controller (study level): when it triggers and how it selects.
    pub controllers: BTreeMap<String, ControllerConfig>,
    /// The planned contrast of two controllers (the paper's question).
    #[serde(default)]
    pub contrast: Option<ContrastConfig>,
    /// Which tables are written.
    #[serde(default)]
    pub output: OutputConfig,
}

/// `[emotion.contrast]`: the planned comparison of two controllers, with
/// Welch's t, Hedges' g, Holm's correction over the metrics and a TOST
/// equivalence test where a margin is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContrastConfig {
    /// The first controller (the difference is a − b).
    pub a: String,
    /// The second controller.
    pub b: String,
    /// The metrics compared, in order.
    pub metrics: Vec<String>,
    /// Equivalence margins ±Δ by metric (TOST); metrics without one get no TOST.
    #[serde(default)]
    pub equivalence: BTreeMap<String, f64>,
}

/// What ends a trial and cuts it into periods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Unit {
    /// Steps: a trial of `steps` steps in periods of `period` steps (fig. 5).
    Steps,
    /// Events: a trial of `events` triggers in intervals of `period_events`
    /// (fig. 6, table 2).
    Events,
}

/// `[emotion.protocol]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Protocol {
    /// The experiment's name in the tables (`main`, `events`, `demanding`).
    #[serde(default = "main_experiment")]
    pub experiment: String,
    /// Which experiment: periods of steps or intervals of events.
    #[serde(default = "steps_unit")]
    pub unit: Unit,
    /// Steps per trial ("three million learning steps"); with `unit =
    /// "events"` the most steps a trial may take.
    pub steps: u64,
    /// Steps per evaluation period ("periods of fifty thousand steps").
    pub period: u64,
    /// Events per trial (`unit = "events"`: "sixty intervals of five hundred events").
    #[serde(default)]
    pub events: u64,
    /// Events per interval (`unit = "events"`).
    #[serde(default)]
    pub period_events: u64,
    /// First and last period (1-based) of the trial summary (table 1: "the
    /// last half of the trials").
    pub summary_periods: [usize; 2],
    /// Energy at the start ("a new fully recharged robot").
    pub initial_energy: f64,
    /// The least distance (mm) from the robot's rim to any obstacle at the
    /// start ("a randomly selected starting position").
    pub start_clearance_mm: f64,
    /// The length of a normal trial, for table 2's "relative to normal"
    /// (default: `steps`).
    #[serde(default)]
    pub normal_steps: Option<u64>,
    /// Trial `i` of every controller starts from the same pose.
    #[serde(default)]
    pub common_start: bool,
    /// Convergence: the first period after which the running mean of the
    /// reinforcement stays within this of the trial's final level.
    pub convergence_band: f64,
}

fn main_experiment() -> String {
    "main".to_string()
}

fn steps_unit() -> Unit {
    Unit::Steps
}

/// `[emotion.robot]` (Khepera Simulator, `robot.h`; not in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Body radius (mm).
    pub radius_mm: f64,
    /// Wheel base (mm).
    pub wheel_base_mm: f64,
    /// Wheel displacement per step at full speed (mm).
    pub speed_mm_per_step: f64,
    /// Multiplicative motion noise per wheel: × (1 + U(−a, a)).
    pub motion_noise: f64,
    /// The 8 sensors: `[position angle, facing angle]` in degrees
    /// (counter-clockwise, 0 = ahead), the order of the Khepera's.
    pub sensors_deg: Vec<[f64; 2]>,
    /// Indices of the rear light sensors (eating).
    pub rear_sensors: [usize; 2],
    /// Infrared range (mm).
    pub ir_range_mm: f64,
    /// The apex of a sensor's fan lies this far behind it along its facing
    /// (0: at the sensor).
    pub ir_apex_mm: f64,
    /// Angles of the three rays of an infrared sensor (degrees off its facing).
    pub ir_rays_deg: [f64; 3],
    /// Readings below this are replaced by uniform noise in [0, floor).
    pub ir_floor: f64,
    /// Multiplicative infrared noise × (1 + U(−a, a)).
    pub ir_noise: f64,
    /// Light range (mm).
    pub light_range_mm: f64,
    /// Half-angle of a light sensor's cone (degrees).
    pub light_half_angle_deg: f64,
    /// Multiplicative light noise × (1 + U(−a, a)).
    pub light_noise: f64,
    /// A step moving the robot less than this (mm) counts as standing still.
    pub still_mm: f64,
}

/// `[emotion.arena]`: walls, lamps and their brick rings (figure 2 or 7;
/// the layout is not in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ArenaConfig {
    /// Width and height (mm); the outer wall is added.
    pub size_mm: [f64; 2],
    /// Inner walls `[x1, y1, x2, y2]` (mm).
    pub walls: Vec<[f64; 4]>,
    /// Lamp centres (mm).
    pub lamps: Vec<[f64; 2]>,
    /// Radius of the brick ring around each lamp (mm), a solid disc.
    pub ring_radius_mm: f64,
    /// A bump whose contact point is within this of a lamp bumps its food source.
    pub food_bump_mm: f64,
}

/// `[emotion.energy]` (all not in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EnergyConfig {
    /// Consumption per step at rest (`motor_dependent = true`).
    pub idle: f64,
    /// Extra consumption per step at full demanded speed.
    pub motor: f64,
    /// Whether consumption depends on the demanded speed; when false every
    /// step costs `constant` (the demanding setting).
    #[serde(default = "yes")]
    pub motor_dependent: bool,
    /// Consumption per step when `motor_dependent = false`.
    #[serde(default)]
    pub constant: f64,
    /// Steps a bump keeps a source's energy available.
    pub window_steps: u32,
    /// Most energy gained per step with both rear sensors at full light.
    pub gain_max: f64,
    /// Eating starts above this rear light level: a step gains
    /// `gain_max · Th[0,1]((level − eat_from)/(1 − eat_from))` (the spec's
    /// proposal is 0.5).
    pub eat_from: f64,
    /// Energy a full source holds.
    pub source_capacity: f64,
    /// Steps an empty source needs to refill (linearly).
    pub source_recovery_steps: u64,
    /// An empty source's light comes back on at this share of its capacity.
    pub light_on_at: f64,
}

fn yes() -> bool {
    true
}

/// `[emotion.sensations]` (formulas of the spec, constants not in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensationConfig {
    /// Pain: 1 on a bump, otherwise this × the previous value.
    pub pain_decay: f64,
    /// Restlessness change per step (up when still, down when moving).
    pub restlessness_rate: f64,
    /// Temperature T ← T + rate·(u − T).
    pub temperature_rate: f64,
    /// Exponential smoothing of warmth and proximity: s ← a·s + (1 − a)·x.
    pub smoothing: f64,
    /// Whether a behaviour selection also resets the restlessness hormone.
    #[serde(default)]
    pub reset_restlessness_hormone: bool,
    /// Whether a behaviour selection resets the restlessness sensation (the
    /// paper's fix; switch off to see the detector saturate).
    #[serde(default = "yes")]
    pub reset_restlessness: bool,
}

/// One emotion's bias and couplings (eq. 4), in the feelings' order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmotionConstants {
    /// Whether the emotion is positive (only happiness).
    pub positive: bool,
    /// B_e.
    pub bias: f64,
    /// C_ef for hunger, pain, restlessness, temperature, eating, smell, warmth, proximity.
    pub coupling: [f64; 8],
}

/// `[emotion.emotions]` (appendix eqs 4–9; no value is in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EmotionsConfig {
    /// C_h of eq. 5.
    pub hormone_coefficient: f64,
    /// Weight of the new input when |A| > |H| (eqs 6, 8 as 1 − α).
    pub attack_gain: f64,
    /// Weight of the new input otherwise.
    pub decay_gain: f64,
    /// I_th_a of eq. 7.
    pub activation_threshold: f64,
    /// I_th_s of eq. 9.
    pub selection_threshold: f64,
    /// Happiness.
    pub happiness: EmotionConstants,
    /// Sadness.
    pub sadness: EmotionConstants,
    /// Fear.
    pub fear: EmotionConstants,
    /// Anger.
    pub anger: EmotionConstants,
}

/// `[emotion.behaviours]`: the motor laws (not in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BehaviourConfig {
    /// An infrared reading above this is an obstacle.
    pub obstacle_ir: f64,
    /// A warmth above this is a light seen.
    pub light_seen: f64,
    /// Seek-light steering gain k of `v = v_max (1 ∓ k·bearing)`.
    pub seek_gain: f64,
    /// Wall-follow: the side reading kept.
    pub wall_target: f64,
    /// Wall-follow: turn away when a front reading exceeds this.
    pub wall_front: f64,
    /// Wall-follow: proportional gain per reading unit.
    pub wall_gain: f64,
    /// Wall-follow: forward speed share while following.
    pub wall_speed: f64,
    /// Avoid-obstacles: turning speed share.
    pub avoid_turn: f64,
    /// Avoid-obstacles drives off once the escape bearing (away from the
    /// obstacle) is within ± this many degrees of ahead; otherwise it turns.
    pub avoid_escape_deg: f64,
}

/// `[emotion.learner]` (*The Adaptive Controller*; Lin 1992).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LearnerConfig {
    /// γ ("set to 0.9").
    pub gamma: f64,
    /// Hidden units per network (not in the paper).
    pub hidden: usize,
    /// Back-propagation learning rate (not in the paper).
    pub learning_rate: f64,
    /// Boltzmann temperature T (not in the paper).
    pub temperature: f64,
    /// Initial weights U(−a, a) (not in the paper).
    pub init_weight: f64,
}

/// `[emotion.hand_crafted]`: thresholds of the hand-crafted rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HandCraftedConfig {
    /// Avoid when proximity exceeds this.
    pub proximity: f64,
    /// Seek light when hunger exceeds this and a light is seen.
    pub hunger: f64,
    /// Avoid (to eat) when the smell feeling exceeds this.
    pub smell: f64,
    /// Avoid (to keep eating) when the eating feeling exceeds this.
    pub eating: f64,
}

/// When a controller triggers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TriggerKind {
    /// Emotion events (dominant change, ξ-sd test, step limit).
    Emotion,
    /// Every `interval` steps.
    Interval,
    /// Every step.
    EveryStep,
}

/// How a controller selects a behaviour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PolicyKind {
    /// Q-networks and Boltzmann selection, learning at every trigger.
    Learned,
    /// The hand-crafted rules.
    Rules,
    /// Uniformly at random.
    Uniform,
}

/// `[emotion.controllers.NAME]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// When it triggers.
    pub trigger: TriggerKind,
    /// How it selects.
    pub policy: PolicyKind,
    /// ξ of the statistical test (`trigger = "emotion"`).
    #[serde(default)]
    pub xi: f64,
    /// The tolerance of the statistical test (`trigger = "emotion"`).
    #[serde(default)]
    pub tolerance: f64,
    /// Steps after which an event is forced (`trigger = "emotion"`).
    #[serde(default)]
    pub max_steps: u64,
    /// Steps between triggers (`trigger = "interval"`).
    #[serde(default)]
    pub interval: u64,
}

/// `[emotion.output]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Write `data/periods.csv`.
    #[serde(default = "yes")]
    pub periods: bool,
    /// Triggers written per trial to `data/triggers.csv` (0: none).
    #[serde(default)]
    pub triggers_per_trial: usize,
    /// Write a trace of trial 0 every `trace_every` steps (0: none) to `data/trace.csv`.
    #[serde(default)]
    pub trace_every: u64,
    /// The most trace rows.
    #[serde(default = "default_trace_rows")]
    pub trace_rows: usize,
}

fn default_trace_rows() -> usize {
    20_000
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig { periods: true, triggers_per_trial: 0, trace_every: 0, trace_rows: default_trace_rows() }
    }
}

/// The most trigger rows a trial may write.
pub const MAX_TRIGGER_ROWS: usize = 100_000;

impl ModelTable for EmotionModel {
    fn validate(&self, ck: &Checker<'_>, file: &StudyFile) -> Result<(), ConfigError> {
        let s = &file.study;
        if s.design != Design::Between {
            return Err(ck.err(
                "study.design",
                "the emotion study compares controllers between trials (`design = \"between\"`)",
            ));
        }
        if s.episodes != 1 {
            return Err(ck.err(
                "study.episodes",
                "one trial per robot (`episodes = 1`); its length is `emotion.protocol.steps`",
            ));
        }
        for level in &s.conditions.levels {
            if !self.controllers.contains_key(level) {
                return Err(ck.err(
                    "emotion.controllers",
                    format!("no controller \"{level}\" for the study level of that name"),
                ));
            }
        }
        self.validate_protocol(ck)?;
        self.validate_robot(ck)?;
        self.validate_arena(ck)?;
        self.validate_energy(ck)?;
        self.validate_affect(ck)?;
        self.validate_control(ck)?;
        if let Some(c) = &self.contrast {
            for (field, level) in [("a", &c.a), ("b", &c.b)] {
                if !s.conditions.levels.contains(level) {
                    return Err(ck.err(
                        format!("emotion.contrast.{field}"),
                        format!("\"{level}\" is not a controller of the study"),
                    ));
                }
            }
            if c.a == c.b {
                return Err(ck.err("emotion.contrast.b", "compare two different controllers"));
            }
            for (i, m) in c.metrics.iter().enumerate() {
                if !TRIAL_METRICS.contains(&m.as_str()) {
                    return Err(ck.err(
                        format!("emotion.contrast.metrics[{i}]"),
                        format!("unknown metric \"{m}\"; the trials table has: {}", TRIAL_METRICS.join(", ")),
                    ));
                }
            }
            for (m, d) in &c.equivalence {
                if !c.metrics.contains(m) {
                    return Err(ck.err(
                        format!("emotion.contrast.equivalence.{m}"),
                        "a margin for a metric the contrast does not compare",
                    ));
                }
                ck.positive(&format!("emotion.contrast.equivalence.{m}"), *d)?;
            }
        }
        let o = &self.output;
        if o.triggers_per_trial > MAX_TRIGGER_ROWS {
            return Err(ck.err("emotion.output.triggers_per_trial", format!("at most {MAX_TRIGGER_ROWS}")));
        }
        if o.trace_rows > 1_000_000 {
            return Err(ck.err("emotion.output.trace_rows", "at most 1000000"));
        }
        Ok(())
    }
}

impl EmotionModel {
    /// The number of periods (or event intervals) of a trial.
    pub fn periods(&self) -> usize {
        let p = &self.protocol;
        match p.unit {
            Unit::Steps => p.steps.div_ceil(p.period.max(1)) as usize,
            Unit::Events => p.events.div_ceil(p.period_events.max(1)) as usize,
        }
    }

    fn validate_protocol(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let p = &self.protocol;
        if p.steps == 0 || p.steps > MAX_STEPS {
            return Err(ck.err("emotion.protocol.steps", format!("must be in [1, {MAX_STEPS}], got {}", p.steps)));
        }
        match p.unit {
            Unit::Steps => {
                if p.period == 0 || p.period > p.steps || !p.steps.is_multiple_of(p.period) {
                    return Err(ck.err(
                        "emotion.protocol.period",
                        format!("must divide the trial's {} steps, got {}", p.steps, p.period),
                    ));
                }
            }
            Unit::Events => {
                if p.period == 0 {
                    return Err(ck.err("emotion.protocol.period", "must be at least 1"));
                }
                if p.period_events == 0 || p.events == 0 || !p.events.is_multiple_of(p.period_events) {
                    return Err(ck.err(
                        "emotion.protocol.period_events",
                        format!("must divide the trial's {} events and be ≥ 1, got {}", p.events, p.period_events),
                    ));
                }
                if p.events > p.steps {
                    return Err(ck.err("emotion.protocol.events", "at most one event per step: events ≤ steps"));
                }
            }
        }
        let periods = self.periods();
        let [a, b] = p.summary_periods;
        if a < 1 || a > b || b > periods {
            return Err(ck.err(
                "emotion.protocol.summary_periods",
                format!("needs 1 ≤ first ≤ last ≤ {periods} (the periods of a trial), got [{a}, {b}]"),
            ));
        }
        ck.probability("emotion.protocol.initial_energy", p.initial_energy)?;
        ck.closed("emotion.protocol.start_clearance_mm", p.start_clearance_mm, 0.0, 1e4)?;
        ck.closed("emotion.protocol.convergence_band", p.convergence_band, 0.0, 2.0)
    }

    fn validate_robot(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let r = &self.robot;
        ck.closed("emotion.robot.radius_mm", r.radius_mm, 1.0, 1e3)?;
        ck.closed("emotion.robot.wheel_base_mm", r.wheel_base_mm, 1.0, 1e3)?;
        ck.closed("emotion.robot.speed_mm_per_step", r.speed_mm_per_step, 0.01, r.radius_mm)?;
        ck.closed("emotion.robot.motion_noise", r.motion_noise, 0.0, 0.5)?;
        if r.sensors_deg.len() != 8 {
            return Err(
                ck.err("emotion.robot.sensors_deg", format!("needs the 8 sensors, got {}", r.sensors_deg.len()))
            );
        }
        for (i, s) in r.sensors_deg.iter().enumerate() {
            for (j, v) in s.iter().enumerate() {
                ck.closed(&format!("emotion.robot.sensors_deg[{i}][{j}]"), *v, -360.0, 360.0)?;
            }
        }
        for (i, &k) in r.rear_sensors.iter().enumerate() {
            if k >= 8 {
                return Err(ck.err(format!("emotion.robot.rear_sensors[{i}]"), format!("a sensor index 0–7, got {k}")));
            }
        }
        ck.closed("emotion.robot.ir_range_mm", r.ir_range_mm, 1.0, 1e3)?;
        ck.closed("emotion.robot.ir_apex_mm", r.ir_apex_mm, 0.0, 1e3)?;
        for (i, v) in r.ir_rays_deg.iter().enumerate() {
            ck.closed(&format!("emotion.robot.ir_rays_deg[{i}]"), *v, -90.0, 90.0)?;
        }
        ck.closed("emotion.robot.ir_floor", r.ir_floor, 0.0, 1023.0)?;
        ck.closed("emotion.robot.ir_noise", r.ir_noise, 0.0, 0.5)?;
        ck.closed("emotion.robot.light_range_mm", r.light_range_mm, 1.0, 1e4)?;
        ck.closed("emotion.robot.light_half_angle_deg", r.light_half_angle_deg, 1.0, 90.0)?;
        ck.closed("emotion.robot.light_noise", r.light_noise, 0.0, 0.5)?;
        ck.closed("emotion.robot.still_mm", r.still_mm, 0.0, r.speed_mm_per_step)
    }

    fn validate_arena(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let a = &self.arena;
        let [w, h] = a.size_mm;
        ck.closed("emotion.arena.size_mm[0]", w, 100.0, 1e5)?;
        ck.closed("emotion.arena.size_mm[1]", h, 100.0, 1e5)?;
        if a.walls.len() > MAX_OBJECTS || a.lamps.len() > MAX_OBJECTS {
            return Err(ck.err("emotion.arena", format!("at most {MAX_OBJECTS} walls and lamps")));
        }
        let inside = |field: String, x: f64, y: f64| -> Result<(), ConfigError> {
            if x.is_finite() && y.is_finite() && (0.0..=w).contains(&x) && (0.0..=h).contains(&y) {
                Ok(())
            } else {
                Err(ck.err(field, format!("({x}, {y}) is outside the {w} × {h} mm arena")))
            }
        };
        for (i, s) in a.walls.iter().enumerate() {
            inside(format!("emotion.arena.walls[{i}]"), s[0], s[1])?;
            inside(format!("emotion.arena.walls[{i}]"), s[2], s[3])?;
        }
        if a.lamps.is_empty() {
            return Err(ck.err("emotion.arena.lamps", "at least one lamp (food source) is needed"));
        }
        for (i, l) in a.lamps.iter().enumerate() {
            inside(format!("emotion.arena.lamps[{i}]"), l[0], l[1])?;
        }
        ck.closed("emotion.arena.ring_radius_mm", a.ring_radius_mm, 0.0, 1e4)?;
        ck.closed("emotion.arena.food_bump_mm", a.food_bump_mm, 0.0, 1e4)
    }

    fn validate_energy(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let e = &self.energy;
        ck.closed("emotion.energy.idle", e.idle, 0.0, 1.0)?;
        ck.closed("emotion.energy.motor", e.motor, 0.0, 1.0)?;
        ck.closed("emotion.energy.constant", e.constant, 0.0, 1.0)?;
        if e.window_steps == 0 {
            return Err(ck.err("emotion.energy.window_steps", "must be at least 1"));
        }
        ck.closed("emotion.energy.gain_max", e.gain_max, 0.0, 1.0)?;
        ck.closed("emotion.energy.eat_from", e.eat_from, 0.0, 0.99)?;
        ck.closed("emotion.energy.source_capacity", e.source_capacity, 0.0, 1e3)?;
        if e.source_recovery_steps == 0 {
            return Err(ck.err("emotion.energy.source_recovery_steps", "must be at least 1"));
        }
        ck.probability("emotion.energy.light_on_at", e.light_on_at)
    }

    fn validate_affect(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let s = &self.sensations;
        ck.probability("emotion.sensations.pain_decay", s.pain_decay)?;
        ck.probability("emotion.sensations.restlessness_rate", s.restlessness_rate)?;
        ck.probability("emotion.sensations.temperature_rate", s.temperature_rate)?;
        ck.half_open("emotion.sensations.smoothing", s.smoothing, 0.0, 1.0)?;
        let e = &self.emotions;
        ck.closed("emotion.emotions.hormone_coefficient", e.hormone_coefficient, 0.0, 10.0)?;
        ck.probability("emotion.emotions.attack_gain", e.attack_gain)?;
        ck.probability("emotion.emotions.decay_gain", e.decay_gain)?;
        ck.probability("emotion.emotions.activation_threshold", e.activation_threshold)?;
        ck.probability("emotion.emotions.selection_threshold", e.selection_threshold)?;
        for (name, c) in [("happiness", &e.happiness), ("sadness", &e.sadness), ("fear", &e.fear), ("anger", &e.anger)]
        {
            ck.closed(&format!("emotion.emotions.{name}.bias"), c.bias, -10.0, 10.0)?;
            for (i, v) in c.coupling.iter().enumerate() {
                ck.closed(&format!("emotion.emotions.{name}.coupling[{i}]"), *v, -10.0, 10.0)?;
            }
        }
        if !e.happiness.positive || e.sadness.positive || e.fear.positive || e.anger.positive {
            return Err(ck.err("emotion.emotions", "happiness is the one positive emotion (*Emotion Model*)"));
        }
        Ok(())
    }

    fn validate_control(&self, ck: &Checker<'_>) -> Result<(), ConfigError> {
        let b = &self.behaviours;
        ck.closed("emotion.behaviours.obstacle_ir", b.obstacle_ir, 0.0, 1023.0)?;
        ck.probability("emotion.behaviours.light_seen", b.light_seen)?;
        ck.closed("emotion.behaviours.seek_gain", b.seek_gain, 0.0, 10.0)?;
        ck.closed("emotion.behaviours.wall_target", b.wall_target, 0.0, 1023.0)?;
        ck.closed("emotion.behaviours.wall_front", b.wall_front, 0.0, 1023.0)?;
        ck.closed("emotion.behaviours.wall_gain", b.wall_gain, 0.0, 1.0)?;
        ck.probability("emotion.behaviours.wall_speed", b.wall_speed)?;
        ck.probability("emotion.behaviours.avoid_turn", b.avoid_turn)?;
        ck.closed("emotion.behaviours.avoid_escape_deg", b.avoid_escape_deg, 0.0, 180.0)?;
        let l = &self.learner;
        ck.half_open("emotion.learner.gamma", l.gamma, 0.0, 1.0)?;
        if l.hidden == 0 || l.hidden > 1000 {
            return Err(ck.err("emotion.learner.hidden", format!("must be in [1, 1000], got {}", l.hidden)));
        }
        ck.closed("emotion.learner.learning_rate", l.learning_rate, 0.0, 10.0)?;
        ck.closed("emotion.learner.temperature", l.temperature, 1e-6, 1e3)?;
        ck.closed("emotion.learner.init_weight", l.init_weight, 0.0, 10.0)?;
        ck.probability("emotion.hand_crafted.proximity", self.hand_crafted.proximity)?;
        ck.probability("emotion.hand_crafted.hunger", self.hand_crafted.hunger)?;
        ck.probability("emotion.hand_crafted.smell", self.hand_crafted.smell)?;
        ck.probability("emotion.hand_crafted.eating", self.hand_crafted.eating)?;
        for (name, c) in &self.controllers {
            let f = |k: &str| format!("emotion.controllers.{name}.{k}");
            match c.trigger {
                TriggerKind::Emotion => {
                    ck.closed(&f("xi"), c.xi, 0.0, 1e3)?;
                    ck.closed(&f("tolerance"), c.tolerance, 0.0, 1.0)?;
                    if c.max_steps == 0 {
                        return Err(ck.err(f("max_steps"), "an emotion trigger needs a step limit ≥ 1"));
                    }
                }
                TriggerKind::Interval => {
                    if c.interval == 0 {
                        return Err(ck.err(f("interval"), "an interval trigger needs an interval ≥ 1"));
                    }
                }
                TriggerKind::EveryStep => {}
            }
        }
        Ok(())
    }
}
