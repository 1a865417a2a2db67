//! The tidy output tables of the emotion study (the spec's section 7):
//! `trials` (one row per trial, the unit of analysis), `periods` (trial ×
//! period, or × 500-event interval in the events experiment), `triggers`
//! (capped per trial) and `trace` (one trial, every k-th step).

use serde::Serialize;

/// One trial: the means over the summary periods and the mechanism measures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialRow {
    /// `main`, `events` or `demanding`.
    pub experiment: String,
    /// The controller (study level).
    pub controller: String,
    /// Trial index (0-based, over the whole cohort).
    pub trial: usize,
    /// Start position and heading (mm, rad).
    pub start_x: f64,
    /// Start y.
    pub start_y: f64,
    /// Start heading.
    pub start_heading: f64,
    /// Steps run.
    pub total_steps: u64,
    /// Triggers over the whole trial.
    pub events: u64,
    /// Mean reinforcement per step over the summary periods (mean of the period means).
    pub reinforcement: f64,
    /// Mean reinforcement at the triggers, over the summary periods.
    pub event_reinforcement: Option<f64>,
    /// Mean energy.
    pub energy: f64,
    /// Bump steps, % of steps.
    pub collisions_pct: f64,
    /// Triggers, % of steps.
    pub events_pct: f64,
    /// Share of steps the robot moved less than `robot.still_mm`.
    pub still_share: f64,
    /// Mean number of distinct sources the robot ate from per period.
    pub sources_used: f64,
    /// Steps per trigger over the summary periods.
    pub steps_per_event: Option<f64>,
    /// First period from which the trailing mean reinforcement stays within
    /// the band of the summary level (1-based).
    pub converged_period: usize,
}

/// One trial of the events experiment: the steps it took for its events
/// (`data/durations.csv`, the unit of table 2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DurationRow {
    /// The controller.
    pub controller: String,
    /// Trial index.
    pub trial: usize,
    /// Steps run until the trial's last event.
    pub total_steps: u64,
}

impl DurationRow {
    /// The duration of trial `t`.
    pub fn of(t: &TrialRow) -> DurationRow {
        DurationRow { controller: t.controller.clone(), trial: t.trial, total_steps: t.total_steps }
    }
}

/// One period (or event interval) of one trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeriodRow {
    /// The experiment.
    pub experiment: String,
    /// The controller.
    pub controller: String,
    /// Trial index.
    pub trial: usize,
    /// Period (1-based).
    pub period: usize,
    /// First step (1-based).
    pub step_from: u64,
    /// Last step.
    pub step_to: u64,
    /// Mean reinforcement.
    pub reinforcement: f64,
    /// Mean reinforcement at the triggers (none without triggers).
    pub event_reinforcement: Option<f64>,
    /// Mean energy.
    pub energy: f64,
    /// Bump steps.
    pub collisions: u64,
    /// Bump steps, % of steps.
    pub collisions_pct: f64,
    /// Bumps after a step without one.
    pub bump_onsets: u64,
    /// Bumps of a food source's brick ring.
    pub food_bumps: u64,
    /// Triggers.
    pub events: u64,
    /// Triggers, % of steps.
    pub events_pct: f64,
    /// Energy gained.
    pub energy_gained: f64,
    /// Share of steps with each dominant emotion, and neutral.
    pub share_happiness: f64,
    /// Sadness.
    pub share_sadness: f64,
    /// Fear.
    pub share_fear: f64,
    /// Anger.
    pub share_anger: f64,
    /// Neutral.
    pub share_neutral: f64,
    /// Share of steps running each behaviour.
    pub share_avoid: f64,
    /// Seek-light.
    pub share_seek: f64,
    /// Wall-follow.
    pub share_wall: f64,
    /// Share of steps standing still.
    pub still_share: f64,
    /// Distinct sources eaten from.
    pub sources_used: u64,
}

/// One trigger.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct TriggerRow {
    /// The controller.
    pub controller: String,
    /// Trial index.
    pub trial: usize,
    /// Step (1-based).
    pub step: u64,
    /// `dominant_change`, `statistical`, `limit`, `interval`, `every_step`.
    pub rule: &'static str,
    /// Dominant emotion before the re-evaluation (`neutral` when none).
    pub dominant_before: &'static str,
    /// After it.
    pub dominant_after: &'static str,
    /// Dominant intensity before the re-evaluation.
    pub intensity: f64,
    /// The reinforcement R of the evaluation.
    pub reward: f64,
    /// The behaviour evaluated.
    pub behaviour_prev: &'static str,
    /// The behaviour selected.
    pub behaviour_new: &'static str,
    /// Utilities in the new state (learned policy; 0 otherwise).
    pub util_avoid: f64,
    /// Seek-light.
    pub util_seek: f64,
    /// Wall-follow.
    pub util_wall: f64,
    /// TD error of the update.
    pub td_error: f64,
}

/// One traced step.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct TraceRow {
    /// The controller.
    pub controller: String,
    /// Trial index.
    pub trial: usize,
    /// Step (1-based).
    pub step: u64,
    /// Pose.
    pub x: f64,
    /// y.
    pub y: f64,
    /// Heading.
    pub heading: f64,
    /// Energy.
    pub energy: f64,
    /// Emotion intensities.
    pub happiness: f64,
    /// Sadness.
    pub sadness: f64,
    /// Fear.
    pub fear: f64,
    /// Anger.
    pub anger: f64,
    /// Dominant emotion.
    pub dominant: &'static str,
    /// Reinforcement.
    pub reward: f64,
    /// Behaviour.
    pub behaviour: &'static str,
    /// The move was undone.
    pub bump: bool,
}

/// Everything a cohort wrote.
#[derive(Debug, Clone, Default)]
pub struct EmotionOutput {
    /// Trials.
    pub trials: Vec<TrialRow>,
    /// Periods.
    pub periods: Vec<PeriodRow>,
    /// Triggers.
    pub triggers: Vec<TriggerRow>,
    /// Trace.
    pub trace: Vec<TraceRow>,
}
