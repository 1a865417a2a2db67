//! One robot trial, step by step, and its statistics per period.
//!
//! The per-step loop (the spec's section 3):
//!
//! 1. sense at the current pose (8 distance and 8 light readings with noise);
//! 2. sensations from the body's last step, then the emotion model (eqs 4–9):
//!    dominant emotion and reinforcement r_n;
//! 3. on the first step only select a behaviour; afterwards, when the
//!    controller triggers: R = r_n (before the reset), reset restlessness,
//!    re-evaluate the emotions without a hormone update (eqs 5, 4, 9), y = the
//!    re-evaluated feelings, learn and select, restart the detector with the
//!    re-evaluated state;
//! 4. the running behaviour's motor commands; energy falls by
//!    `idle + motor·u` (u the demanded speed share) or by the constant;
//! 5. move with noise; a collision undoes the move (a bump step); a bump of a
//!    brick ring within reach of its lamp opens that source's window when it
//!    has energy;
//! 6. with a window open, eating: `gain_max · rear` with rear the brighter
//!    rear sensor's light level above `eat_from`, scaled to [0, 1],
//!    taken from the source; sources refill linearly; an empty source's light
//!    goes off and comes back on at `light_on_at` of its capacity.
//!
//! A period's statistics: mean r over its steps, mean R over its triggers,
//! mean energy, bump steps and triggers as % of its steps (L197–209).

use rand_chacha::ChaCha8Rng;

use super::affect::{Affect, BodyState, Sensations, EMOTIONS, RESTLESSNESS};
use super::behaviours::{motors, BEHAVIOURS};
use super::config::Unit;
use super::controller::{Policy, Trigger};
use super::robot::IR_MAX;
use super::rows::{PeriodRow, TraceRow, TrialRow, TriggerRow};
use super::EmotionStudy;
use crate::sim::engine::stream_rng;
use crate::sim::world2d::{distance, Pose};

/// The random stream of a trial's start pose (the trial's own stream is 0).
const START_STREAM: u64 = 1;

/// What one trial wrote.
#[derive(Debug, Clone)]
pub struct TrialOutput {
    /// The trial's row.
    pub trial: TrialRow,
    /// Its periods.
    pub periods: Vec<PeriodRow>,
    /// Its first triggers (capped).
    pub triggers: Vec<TriggerRow>,
    /// Its trace (trial 0 only, when asked for).
    pub trace: Vec<TraceRow>,
}

/// Sums over one period.
#[derive(Debug, Clone, Default)]
struct Period {
    from: u64,
    steps: u64,
    reward: f64,
    event_reward: f64,
    events: u64,
    energy: f64,
    bumps: u64,
    onsets: u64,
    food_bumps: u64,
    gained: f64,
    dominant: [u64; 5],
    behaviour: [u64; 3],
    still: u64,
    sources: Vec<bool>,
}

impl Period {
    fn new(from: u64, lamps: usize) -> Period {
        Period { from, sources: vec![false; lamps], ..Period::default() }
    }

    fn row(&self, study: &EmotionStudy, controller: &str, trial: usize, index: usize) -> PeriodRow {
        let n = self.steps.max(1) as f64;
        let share = |c: u64| c as f64 / n;
        PeriodRow {
            experiment: study.model.protocol.experiment.clone(),
            controller: controller.to_string(),
            trial,
            period: index,
            step_from: self.from,
            step_to: self.from + self.steps - 1,
            reinforcement: self.reward / n,
            event_reinforcement: (self.events > 0).then(|| self.event_reward / self.events as f64),
            energy: self.energy / n,
            collisions: self.bumps,
            collisions_pct: 100.0 * share(self.bumps),
            bump_onsets: self.onsets,
            food_bumps: self.food_bumps,
            events: self.events,
            events_pct: 100.0 * share(self.events),
            energy_gained: self.gained,
            share_happiness: share(self.dominant[0]),
            share_sadness: share(self.dominant[1]),
            share_fear: share(self.dominant[2]),
            share_anger: share(self.dominant[3]),
            share_neutral: share(self.dominant[4]),
            share_avoid: share(self.behaviour[0]),
            share_seek: share(self.behaviour[1]),
            share_wall: share(self.behaviour[2]),
            still_share: share(self.still),
            sources_used: self.sources.iter().filter(|&&s| s).count() as u64,
        }
    }
}

/// A food source.
#[derive(Debug, Clone)]
struct Source {
    level: f64,
    window: u32,
    lit: bool,
}

fn emotion_name(e: Option<usize>) -> &'static str {
    e.map_or("neutral", |e| EMOTIONS[e])
}

/// Simulates trial `index` of controller level `level` with `seed`.
pub fn run_trial(study: &EmotionStudy, seed: u64, index: usize, level: usize) -> TrialOutput {
    let m = &study.model;
    let p = &m.protocol;
    let name = study.levels[level].as_str();
    let cfg = &study.controllers[level];
    let mut rng: ChaCha8Rng = stream_rng(seed, index as u64, 0);
    let start_id = if p.common_start { index / study.levels.len() } else { index };
    let mut start_rng = stream_rng(seed, start_id as u64, START_STREAM);
    let body = &study.body;
    let arena = &study.arena;
    let start = body.random_start(arena, p.start_clearance_mm, &mut start_rng).unwrap_or(Pose {
        x: 0.5 * arena.size[0],
        y: 0.5 * arena.size[1],
        heading: 0.0,
    });
    let mut trigger = Trigger::new(cfg);
    let mut policy = Policy::new(cfg, &m.learner, &m.hand_crafted, m.behaviours.light_seen, &mut rng);
    let e = &m.energy;
    let lamps = arena.lamps.len();
    let mut sources: Vec<Source> =
        (0..lamps).map(|_| Source { level: e.source_capacity, window: 0, lit: e.source_capacity > 0.0 }).collect();
    let mut lit: Vec<bool> = sources.iter().map(|s| s.lit).collect();
    let refill = e.source_capacity / e.source_recovery_steps as f64;
    let mut sens = Sensations::default();
    let mut affect = Affect::default();
    let mut pose = start;
    let mut state = BodyState { energy: p.initial_energy, ..BodyState::default() };
    let mut current = 0usize;
    let mut since = 0u64;
    let mut near = Vec::with_capacity(16);
    let (mut periods, mut triggers, mut trace) = (Vec::new(), Vec::new(), Vec::new());
    let mut period = Period::new(1, lamps);
    let mut total_events = 0u64;
    let mut prev_bump = false;
    let trace_every = if index == 0 { m.output.trace_every } else { 0 };
    let max_periods = m.periods();
    let mut step = 0u64;
    while step < p.steps && periods.len() < max_periods {
        step += 1;
        body.near(arena, &pose, &mut near);
        let readings = body.sense(arena, &pose, &lit, &near, &mut rng);
        state.warmth = (0..8).map(|i| readings.light_level(i)).fold(0.0, f64::max);
        state.proximity = readings.ir.iter().copied().fold(0.0, f64::max) / IR_MAX;
        sens.update(&m.sensations, &state, e.gain_max, m.robot.still_mm);
        affect.step(&study.affect, &sens.s);
        let dominant = affect.dominant(&study.affect);
        let intensity = affect.dominant_intensity(&study.affect);
        let reward = affect.reward(&study.affect);
        period.dominant[dominant.unwrap_or(4)] += 1;
        period.reward += reward;
        if step == 1 {
            current = policy.decide(0.0, &affect.feelings, dominant, current, &mut rng).behaviour;
            trigger.seed(dominant, intensity);
        } else {
            since += 1;
            if let Some(rule) = trigger.check(since, dominant, intensity) {
                if m.sensations.reset_restlessness {
                    sens.s[RESTLESSNESS] = 0.0;
                }
                if m.sensations.reset_restlessness_hormone {
                    affect.hormones[RESTLESSNESS] = 0.0;
                }
                affect.evaluate(&study.affect, &sens.s);
                let after = affect.dominant(&study.affect);
                let y = affect.feelings;
                let decision = policy.decide(reward, &y, after, current, &mut rng);
                if triggers.len() < m.output.triggers_per_trial {
                    triggers.push(TriggerRow {
                        controller: name.to_string(),
                        trial: index,
                        step,
                        rule: rule.name(),
                        dominant_before: emotion_name(dominant),
                        dominant_after: emotion_name(after),
                        intensity,
                        reward,
                        behaviour_prev: BEHAVIOURS[current],
                        behaviour_new: BEHAVIOURS[decision.behaviour],
                        util_avoid: decision.utilities[0],
                        util_seek: decision.utilities[1],
                        util_wall: decision.utilities[2],
                        td_error: decision.td_error,
                    });
                }
                current = decision.behaviour;
                trigger.seed(after, affect.dominant_intensity(&study.affect));
                since = 0;
                period.events += 1;
                period.event_reward += reward;
                total_events += 1;
            }
        }
        period.behaviour[current] += 1;

        let (left, right) = motors(current, body, &m.behaviours, &readings, state.bump);
        let demanded = 0.5 * (left.abs() + right.abs());
        let cost = if e.motor_dependent { e.idle + e.motor * demanded } else { e.constant };
        let mut energy = (state.energy - cost).max(0.0);
        let (next, contact) = body.drive(arena, &pose, left, right, &near, &mut rng);
        let moved = distance(pose.position(), next.position());
        pose = next;
        let bump = contact.is_some();
        if let Some(c) = contact {
            if let Some(s) = arena.food_bumped(&c) {
                period.food_bumps += 1;
                if sources[s].level > 0.0 {
                    sources[s].window = e.window_steps;
                }
            }
        }
        let rear = body.rear.iter().map(|&i| readings.light_level(i)).fold(0.0, f64::max);
        let rear = ((rear - e.eat_from) / (1.0 - e.eat_from)).clamp(0.0, 1.0);
        let mut gained = 0.0;
        if let Some(s) = sources.iter().position(|s| s.window > 0) {
            let g = (e.gain_max * rear).min(sources[s].level).min(1.0 - energy).max(0.0);
            sources[s].level -= g;
            energy += g;
            gained = g;
            if g > 0.0 {
                period.sources[s] = true;
            }
        }
        let mut smell = false;
        for (s, l) in sources.iter_mut().zip(lit.iter_mut()) {
            if s.window > 0 {
                s.window -= 1;
                smell |= s.window > 0;
            }
            if s.level <= 1e-12 {
                s.level = 0.0;
                s.lit = false;
                s.window = 0;
            }
            s.level = (s.level + refill).min(e.source_capacity);
            if !s.lit && s.level >= e.light_on_at * e.source_capacity {
                s.lit = true;
            }
            *l = s.lit;
        }
        state = BodyState { energy, bump, moved, demanded, gained, smell, ..state };
        period.steps += 1;
        period.energy += energy;
        period.bumps += u64::from(bump);
        period.onsets += u64::from(bump && !prev_bump);
        period.gained += gained;
        period.still += u64::from(moved < m.robot.still_mm);
        prev_bump = bump;
        if trace_every > 0 && step.is_multiple_of(trace_every) && trace.len() < m.output.trace_rows {
            trace.push(TraceRow {
                controller: name.to_string(),
                trial: index,
                step,
                x: pose.x,
                y: pose.y,
                heading: pose.heading,
                energy,
                happiness: affect.intensities[0],
                sadness: affect.intensities[1],
                fear: affect.intensities[2],
                anger: affect.intensities[3],
                dominant: emotion_name(dominant),
                reward,
                behaviour: BEHAVIOURS[current],
                bump,
            });
        }
        let closes = match p.unit {
            Unit::Steps => period.steps >= p.period,
            Unit::Events => period.events >= p.period_events,
        };
        if closes || step == p.steps {
            periods.push(period.row(study, name, index, periods.len() + 1));
            period = Period::new(step + 1, lamps);
        }
    }
    let trial = summarise(study, name, index, &start, step, total_events, &periods);
    TrialOutput { trial, periods: if m.output.periods { periods } else { Vec::new() }, triggers, trace }
}

/// The mean of `f` over `rows` (NaN-free: the rows are never empty here).
fn mean(rows: &[PeriodRow], f: impl Fn(&PeriodRow) -> f64) -> f64 {
    rows.iter().map(&f).sum::<f64>() / rows.len().max(1) as f64
}

/// The trial's row: means over the summary periods (those of them that ran).
fn summarise(
    study: &EmotionStudy,
    controller: &str,
    index: usize,
    start: &Pose,
    steps: u64,
    events: u64,
    periods: &[PeriodRow],
) -> TrialRow {
    let p = &study.model.protocol;
    let [a, b] = p.summary_periods;
    let last = b.min(periods.len());
    let first = (a - 1).min(last.saturating_sub(1));
    let rows = &periods[first..last];
    let with_events: Vec<f64> = rows.iter().filter_map(|r| r.event_reinforcement).collect();
    let steps_in: u64 = rows.iter().map(|r| r.step_to + 1 - r.step_from).sum();
    let events_in: u64 = rows.iter().map(|r| r.events).sum();
    let level = mean(rows, |r| r.reinforcement);
    TrialRow {
        experiment: p.experiment.clone(),
        controller: controller.to_string(),
        trial: index,
        start_x: start.x,
        start_y: start.y,
        start_heading: start.heading,
        total_steps: steps,
        events,
        reinforcement: level,
        event_reinforcement: (!with_events.is_empty())
            .then(|| with_events.iter().sum::<f64>() / with_events.len() as f64),
        energy: mean(rows, |r| r.energy),
        collisions_pct: mean(rows, |r| r.collisions_pct),
        events_pct: mean(rows, |r| r.events_pct),
        still_share: mean(rows, |r| r.still_share),
        sources_used: mean(rows, |r| r.sources_used as f64),
        steps_per_event: (events_in > 0).then(|| steps_in as f64 / events_in as f64),
        converged_period: converged(periods, level, p.convergence_band),
    }
}

/// The first period (1-based) from which the trailing mean of the period
/// reinforcement over w = max(1, periods / 12) periods stays within `band`
/// of `level` to the end of the trial (the number of periods when it never
/// settles before the last).
pub fn converged(periods: &[PeriodRow], level: f64, band: f64) -> usize {
    let n = periods.len();
    if n == 0 {
        return 0;
    }
    let w = (n / 12).max(1);
    let trailing = |i: usize| {
        let lo = (i + 1).saturating_sub(w);
        mean(&periods[lo..=i], |r| r.reinforcement)
    };
    let mut first = n;
    for i in (0..n).rev() {
        if (trailing(i) - level).abs() <= band {
            first = i + 1;
        } else {
            break;
        }
    }
    first
}
