//! The dose–response of misattribution over the teachers' latency
//! (`[kitchen.latency_sweep]`; the study's spec, section 6: "misattributed_share
//! rises with the teachers' median latency … and correlates positively with
//! actions_to_first_goal"). The paper (Thomaz, Hoffman & Breazeal 2005,
//! §What does the Interactive Reward Pertain To?) states only the direction:
//! "delayed rewards" make a credit-assignment problem.
//!
//! For each value v_j of `medians` (j = 0, 1, …) the study's population gets
//! `latency.median = v_j` (every other trait distribution unchanged) and a
//! cohort of `teachers` teachers is simulated exactly as `study run`
//! simulates its teachers (permuted blocks over the cells, one session each),
//! with the cohort seed s_j = `stream_key(seed, j, LATENCY_SWEEP_STREAM)`: teacher p
//! of value j draws from the streams `(s_j, p, ·)` only, so the rows depend on
//! the seed, the value's index and the teacher, not on the thread count.
//!
//! The summary (`tables/latency_sweep.csv`), per value × cell × metric, over
//! the cell's teachers: for a yes/no metric the share with its Wilson score
//! interval (Wilson 1927; R `prop.test(x, n, correct = FALSE)$conf.int`),
//! for the others the mean with its t interval x̄ ± t₍₁₊c₎/₂,ₙ₋₁ · s/√n (R
//! `t.test(x, conf.level = c)$conf.int`; none under two teachers).

use serde::{Deserialize, Serialize};

use super::config::{OutputConfig, QTables};
use super::teacher::Population;
use super::{simulate_teacher, KitchenStudy};
use crate::sim::engine::{run_cohort, stream_key};
use crate::sim::SimError;
use crate::stats::descriptive::describe;
use crate::stats::proportion::wilson_interval;

/// The stream id of the sweep's cohort seeds (distinct from the teachers',
/// the engine's and the reference agent's).
pub const LATENCY_SWEEP_STREAM: u64 = u64::MAX - 17;

/// The most latency values a sweep may have.
pub const MAX_SWEEP_VALUES: usize = 100;
/// The most teachers per latency value.
pub const MAX_SWEEP_TEACHERS: usize = 10_000;

/// `[kitchen.latency_sweep]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LatencySweepConfig {
    /// The teachers' median latencies (s), increasing: each replaces
    /// `population.latency.median` for one cohort.
    pub medians: Vec<f64>,
    /// Teachers per value, allocated to the cells as the study's teachers are.
    pub teachers: usize,
    /// Whether the sweep's teachers may quit (default: as `population.motivation.quitting`).
    #[serde(default)]
    pub quitting: Option<bool>,
}

/// One teacher of the sweep (`data/latency_sweep_teachers.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    /// The sweep's value: the population's median latency (s).
    pub latency: f64,
    /// Teacher index within the value's cohort.
    pub participant: usize,
    /// The cell.
    pub condition: String,
    /// `off`/`on`.
    pub gaze: &'static str,
    /// `off`/`on`.
    pub undo: &'static str,
    /// The teacher's own median latency (s), drawn around `latency`.
    pub latency_median: f64,
    /// Actions executed.
    pub actions: usize,
    /// Human rewards sent.
    pub rewards_given: usize,
    /// Share of rewards credited to another step than the one judged.
    pub misattributed_share: f64,
    /// 1 if the agent reached a goal.
    pub first_goal_reached: u8,
    /// Actions up to and including the first goal (`actions + 1` if none: censored).
    pub actions_to_first_goal: usize,
    /// Goals reached.
    pub goals: usize,
    /// 1 if the final greedy policy reaches the goal within 2 × the optimum.
    pub learned: u8,
    /// 1 if the teacher quit.
    pub quit: u8,
}

/// One value × cell × metric of the summary (`tables/latency_sweep.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSummaryRow {
    /// The population's median latency (s).
    pub latency: f64,
    /// The cell.
    pub condition: String,
    /// The metric (a column of the sweep's rows).
    pub metric: &'static str,
    /// Teachers of the cell at this value.
    pub teachers: usize,
    /// Mean (a share for yes/no metrics).
    pub mean: f64,
    /// Lower confidence limit (empty under two teachers for a t interval).
    pub ci_low: Option<f64>,
    /// Upper confidence limit.
    pub ci_high: Option<f64>,
    /// `wilson` (yes/no metrics) or `t`.
    pub interval: &'static str,
}

/// A metric of the summary: its name, whether it is yes/no, and its value.
type SweepMetric = (&'static str, bool, fn(&SweepRow) -> f64);

/// The metrics the summary reports: misattribution and the learning outcomes.
pub const SWEEP_METRICS: [SweepMetric; 5] = [
    ("misattributed_share", false, |r| r.misattributed_share),
    ("first_goal_reached", true, |r| f64::from(r.first_goal_reached)),
    ("actions_to_first_goal", false, |r| r.actions_to_first_goal as f64),
    ("goals", false, |r| r.goals as f64),
    ("learned", true, |r| f64::from(r.learned)),
];

/// The cohort seed of value `j` of a sweep of a study seeded with `seed`.
pub fn value_seed(seed: u64, j: usize) -> u64 {
    stream_key(seed, j as u64, LATENCY_SWEEP_STREAM)
}

/// The rows of the sweep `sweep` of `study` seeded with `seed` on `threads`
/// threads (the rows do not depend on them), value by value, teachers in order.
pub fn run_sweep(
    study: &KitchenStudy,
    sweep: &LatencySweepConfig,
    seed: u64,
    threads: Option<usize>,
) -> Result<Vec<SweepRow>, SimError> {
    let mut rows = Vec::with_capacity(sweep.medians.len() * sweep.teachers);
    for (j, &latency) in sweep.medians.iter().enumerate() {
        // the study with this latency (the world is the same: no rebuild)
        let mut at = study.clone();
        at.model.population.latency.median = latency;
        if let Some(q) = sweep.quitting {
            at.model.population.motivation.quitting = q;
        }
        at.model.output =
            OutputConfig { steps: false, rewards: false, episodes: false, qtables: QTables::None, reference: false };
        at.model.latency_sweep = None;
        at.population = Population::new(&at.model.population)?;
        let s = value_seed(seed, j);
        let part = run_cohort(sweep.teachers, threads, |p| {
            let out = simulate_teacher(&at, s, p);
            let (Some(r), Some(t)) = (out.sessions.into_iter().next(), out.participants.first()) else {
                return Err(SimError::InvalidArgument(format!("teacher {p} of the latency sweep has no session")));
            };
            Ok(SweepRow {
                latency,
                participant: p,
                condition: r.condition,
                gaze: r.gaze,
                undo: r.undo,
                latency_median: t.latency_median,
                actions: r.actions,
                rewards_given: r.rewards_given,
                misattributed_share: r.misattributed_share,
                first_goal_reached: r.first_goal_reached,
                actions_to_first_goal: r.actions_to_first_goal,
                goals: r.goals,
                learned: r.learned,
                quit: r.quit,
            })
        })?;
        rows.extend(part);
    }
    Ok(rows)
}

/// The summary of sweep rows `rows` per value (in order of first
/// appearance) × cell (`levels`, in order) × metric at confidence `conf`.
pub fn summarise(rows: &[SweepRow], levels: &[String], conf: f64) -> Result<Vec<SweepSummaryRow>, SimError> {
    let mut values: Vec<f64> = Vec::new();
    for r in rows {
        if !values.contains(&r.latency) {
            values.push(r.latency);
        }
    }
    let stats = |e: crate::stats::StatsError| SimError::InvalidArgument(format!("latency sweep summary: {e}"));
    let mut out = Vec::new();
    for &v in &values {
        for level in levels {
            let cell: Vec<&SweepRow> = rows.iter().filter(|r| r.latency == v && &r.condition == level).collect();
            if cell.is_empty() {
                continue;
            }
            for &(metric, binary, f) in &SWEEP_METRICS {
                let xs: Vec<f64> = cell.iter().map(|r| f(r)).collect();
                let n = xs.len();
                let mean = xs.iter().sum::<f64>() / n as f64;
                let (mean, ci, interval) = if binary {
                    let yes = xs.iter().filter(|&&x| x > 0.5).count();
                    let (lo, hi) = wilson_interval(yes as u64, n as u64, conf).map_err(stats)?;
                    (yes as f64 / n as f64, Some((lo, hi)), "wilson")
                } else if n >= 2 {
                    let d = describe(&xs, conf).map_err(stats)?;
                    (d.mean, Some((d.ci_low, d.ci_high)), "t")
                } else {
                    (mean, None, "t")
                };
                out.push(SweepSummaryRow {
                    latency: v,
                    condition: level.clone(),
                    metric,
                    teachers: n,
                    mean,
                    ci_low: ci.map(|c| c.0),
                    ci_high: ci.map(|c| c.1),
                    interval,
                });
            }
        }
    }
    Ok(out)
}

/// The sweep's rows read back from its data table (the columns the summary uses).
pub fn rows_from_table(table: &crate::data::Table) -> crate::data::error::DataResult<Vec<SweepRow>> {
    let num = |c: &str| table.numeric_column(c);
    let (latency, part, lat_t) = (num("latency")?, num("participant")?, num("latency_median")?);
    let (actions, given, mis) = (num("actions")?, num("rewards_given")?, num("misattributed_share")?);
    let (fg, at, goals) = (num("first_goal_reached")?, num("actions_to_first_goal")?, num("goals")?);
    let (learned, quit) = (num("learned")?, num("quit")?);
    let cond = table.text_column("condition")?;
    let on_off = |v: String| if v == "on" { "on" } else { "off" };
    let (gaze, undo) = (table.text_column("gaze")?, table.text_column("undo")?);
    Ok((0..latency.len())
        .map(|i| SweepRow {
            latency: latency[i],
            participant: part[i] as usize,
            condition: cond[i].clone(),
            gaze: on_off(gaze[i].clone()),
            undo: on_off(undo[i].clone()),
            latency_median: lat_t[i],
            actions: actions[i] as usize,
            rewards_given: given[i] as usize,
            misattributed_share: mis[i],
            first_goal_reached: u8::from(fg[i] > 0.5),
            actions_to_first_goal: at[i] as usize,
            goals: goals[i] as usize,
            learned: u8::from(learned[i] > 0.5),
            quit: u8::from(quit[i] > 0.5),
        })
        .collect())
}
