//! The kitchen study's own tables beside the generic report (`tables/`) and
//! its figures (`figures/kitchen/`):
//!
//! - `reference_seeds.csv`: per reference seed, the episode and the actions
//!   of the first goal and of the first greedy success (the greedy policy
//!   reaching the goal within 2 × the optimum), and the disasters before it;
//! - `reference_summary.csv`: per quantity, the median and the quartiles
//!   over the seeds (type-7 quantiles: linear between order statistics,
//!   Hyndman & Fan 1996, R's default), with the seeds that never got there;
//! - `condition_summary.csv`: per cell, the teachers, first goals, learned
//!   and quit counts and the means of the mechanism measures;
//! - `rewards_per_minute.csv`: per cell and session minute, the rewards sent
//!   per teacher still in session (the habituation curve);
//! - `latency_sweep.csv`: the latency sweep's summary per latency × cell ×
//!   metric with its confidence interval ([`super::sweep`]).

use std::path::Path;

use serde::Serialize;

use crate::config::StudyFile;
use crate::data::Table;
use crate::error::StudyResult;
use crate::models::SimulatedTables;
use crate::report::frame::write_csv;
use crate::report::rows::rows_to_frame;
use crate::stats::descriptive::{mean_unchecked, quantile_type7_unchecked};

/// One reference seed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceSeedRow {
    /// Reference seed.
    pub seed: usize,
    /// Episodes run.
    pub episodes: usize,
    /// Episode of the first goal (empty: none).
    pub first_goal_episode: Option<usize>,
    /// Actions up to and including the first goal.
    pub first_goal_actions: Option<f64>,
    /// Episode after which the greedy policy first succeeds.
    pub greedy_success_episode: Option<usize>,
    /// Actions up to then.
    pub greedy_success_actions: Option<f64>,
    /// Disasters before then (or in all episodes, without success).
    pub disasters_before_success: usize,
}

/// One quantity over the reference seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReferenceSummaryRow {
    /// The quantity (a column of `reference_seeds.csv`).
    pub quantity: &'static str,
    /// Seeds that got there.
    pub n: usize,
    /// Seeds that did not within their episodes.
    pub never: usize,
    /// Median.
    pub median: Option<f64>,
    /// First quartile.
    pub q25: Option<f64>,
    /// Third quartile.
    pub q75: Option<f64>,
}

/// One cell of the design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionRow {
    /// The cell.
    pub condition: String,
    /// Teachers.
    pub n: usize,
    /// Teachers whose agent reached a first goal.
    pub first_goals: usize,
    /// Teachers whose agent's final greedy policy succeeds.
    pub learned: usize,
    /// Teachers who quit.
    pub quit: usize,
    /// Mean goals.
    pub goals: f64,
    /// Mean disasters.
    pub disasters: f64,
    /// Mean feedback rate.
    pub feedback_rate: f64,
    /// Mean misattributed share.
    pub misattributed_share: f64,
    /// Mean anticipatory share.
    pub anticipatory_share: f64,
    /// Mean habituation.
    pub habituation: f64,
    /// Mean undos.
    pub undos: f64,
    /// Mean vetoes.
    pub vetoes: f64,
}

/// Rewards per teacher-minute.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MinuteRow {
    /// The cell.
    pub condition: String,
    /// Session minute (1-based).
    pub minute: usize,
    /// Teachers still in session at its start.
    pub teachers: usize,
    /// Rewards sent in it per such teacher.
    pub rewards_per_teacher: f64,
}

/// The type-7 quantile `p` of sorted `xs` (R's default; the crate's one
/// implementation, [`quantile_type7_unchecked`]); `None` when `xs` is empty.
pub fn quantile7(xs: &[f64], p: f64) -> Option<f64> {
    (!xs.is_empty()).then(|| quantile_type7_unchecked(xs, p))
}

/// The per-seed summary of the reference runs.
pub fn reference_seeds(table: &Table) -> StudyResult<Vec<ReferenceSeedRow>> {
    let seed = table.numeric_column("seed")?;
    let episode = table.numeric_column("episode")?;
    let cumulative = table.numeric_column("cumulative_actions")?;
    let outcome = table.text_column("outcome")?;
    let greedy = table.numeric_column("greedy_success")?;
    let mut rows: Vec<ReferenceSeedRow> = Vec::new();
    for i in 0..seed.len() {
        let s = seed[i] as usize;
        if rows.last().is_none_or(|r| r.seed != s) {
            rows.push(ReferenceSeedRow {
                seed: s,
                episodes: 0,
                first_goal_episode: None,
                first_goal_actions: None,
                greedy_success_episode: None,
                greedy_success_actions: None,
                disasters_before_success: 0,
            });
        }
        let Some(r) = rows.last_mut() else { continue };
        r.episodes += 1;
        let e = episode[i] as usize;
        if outcome[i] == "goal" && r.first_goal_episode.is_none() {
            r.first_goal_episode = Some(e);
            r.first_goal_actions = Some(cumulative[i]);
        }
        if r.greedy_success_episode.is_none() {
            if outcome[i] == "disaster" {
                r.disasters_before_success += 1;
            }
            if greedy[i] > 0.5 {
                r.greedy_success_episode = Some(e);
                r.greedy_success_actions = Some(cumulative[i]);
            }
        }
    }
    Ok(rows)
}

/// A quantity of a reference seed's row.
type SeedQuantity = fn(&ReferenceSeedRow) -> Option<f64>;

/// Median and quartiles over the seeds.
pub fn reference_summary(seeds: &[ReferenceSeedRow]) -> Vec<ReferenceSummaryRow> {
    let q: [(&'static str, SeedQuantity); 4] = [
        ("first_goal_episode", |r| r.first_goal_episode.map(|e| e as f64)),
        ("first_goal_actions", |r| r.first_goal_actions),
        ("greedy_success_episode", |r| r.greedy_success_episode.map(|e| e as f64)),
        ("greedy_success_actions", |r| r.greedy_success_actions),
    ];
    q.iter()
        .map(|(name, f)| {
            let mut xs: Vec<f64> = seeds.iter().filter_map(f).collect();
            xs.sort_by(f64::total_cmp);
            ReferenceSummaryRow {
                quantity: name,
                n: xs.len(),
                never: seeds.len() - xs.len(),
                median: quantile7(&xs, 0.5),
                q25: quantile7(&xs, 0.25),
                q75: quantile7(&xs, 0.75),
            }
        })
        .collect()
}

/// The mean of a cell's values (the crate's one mean); NaN for a cell
/// without teachers.
fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        f64::NAN
    } else {
        mean_unchecked(xs)
    }
}

/// The per-cell summary of the sessions table.
pub fn condition_summary(sessions: &Table, levels: &[String]) -> StudyResult<Vec<ConditionRow>> {
    let cond = sessions.text_column("condition")?;
    let col = |name: &str| sessions.numeric_column(name);
    let (fg, learned, quit) = (col("first_goal_reached")?, col("learned")?, col("quit")?);
    let cols: Vec<Vec<f64>> =
        ["goals", "disasters", "feedback_rate", "misattributed_share", "anticipatory_share", "habituation", "undos", "vetoes"]
            .iter()
            .map(|c| col(c))
            .collect::<Result<_, _>>()?;
    Ok(levels
        .iter()
        .map(|level| {
            let idx: Vec<usize> = (0..cond.len()).filter(|&i| &cond[i] == level).collect();
            let m = |k: usize| mean(&idx.iter().map(|&i| cols[k][i]).collect::<Vec<_>>());
            let count = |c: &[f64]| idx.iter().filter(|&&i| c[i] > 0.5).count();
            ConditionRow {
                condition: level.clone(),
                n: idx.len(),
                first_goals: count(&fg),
                learned: count(&learned),
                quit: count(&quit),
                goals: m(0),
                disasters: m(1),
                feedback_rate: m(2),
                misattributed_share: m(3),
                anticipatory_share: m(4),
                habituation: m(5),
                undos: m(6),
                vetoes: m(7),
            }
        })
        .collect())
}

/// Rewards per teacher-minute by cell.
pub fn rewards_per_minute(sessions: &Table, rewards: &Table, levels: &[String]) -> StudyResult<Vec<MinuteRow>> {
    let s_part = sessions.numeric_column("participant")?;
    let s_cond = sessions.text_column("condition")?;
    let seconds = sessions.numeric_column("session_seconds")?;
    let r_part = rewards.numeric_column("participant")?;
    let decided = rewards.numeric_column("t_decided")?;
    let minutes = seconds.iter().fold(0.0f64, |m, &s| m.max(s)) / 60.0;
    let minutes = minutes.ceil().max(1.0) as usize;
    let mut by_participant: std::collections::BTreeMap<u64, usize> = std::collections::BTreeMap::new();
    for (i, &p) in s_part.iter().enumerate() {
        by_participant.insert(p as u64, i);
    }
    let mut counts = vec![vec![0usize; minutes]; levels.len()];
    for (&p, &t) in r_part.iter().zip(&decided) {
        let Some(&i) = by_participant.get(&(p as u64)) else { continue };
        let Some(l) = levels.iter().position(|l| *l == s_cond[i]) else { continue };
        let m = ((t / 60.0) as usize).min(minutes - 1);
        counts[l][m] += 1;
    }
    let mut rows = Vec::new();
    for (level, per_minute) in levels.iter().zip(&counts) {
        for (m, &sent) in per_minute.iter().enumerate() {
            let teachers = (0..s_cond.len()).filter(|&i| s_cond[i] == *level && seconds[i] > m as f64 * 60.0).count();
            if teachers == 0 {
                continue;
            }
            rows.push(MinuteRow {
                condition: level.clone(),
                minute: m + 1,
                teachers,
                rewards_per_teacher: sent as f64 / teachers as f64,
            });
        }
    }
    Ok(rows)
}

fn write<T: Serialize>(rows: &[T], path: &Path) -> StudyResult<()> {
    if let Some(mut frame) = rows_to_frame(rows)? {
        write_csv(&mut frame, path)?;
    }
    Ok(())
}

/// Writes the model's tables into `dir/tables` and its figures into `dir/figures/kitchen`.
pub fn write_extras(file: &StudyFile, simulated: &SimulatedTables, dir: &Path) -> StudyResult<()> {
    let levels = &file.study.conditions.levels;
    let tables = dir.join("tables");
    std::fs::create_dir_all(&tables).map_err(|e| crate::error::StudyError::io(&tables, e))?;
    let figures = dir.join("figures").join(super::NAME);
    let mut plots = super::figures::Figures::default();
    if let Some(reference) = simulated.table("reference_runs") {
        let seeds = reference_seeds(&reference)?;
        write(&seeds, &tables.join("reference_seeds.csv"))?;
        write(&reference_summary(&seeds), &tables.join("reference_summary.csv"))?;
        plots.reference = Some(reference);
    }
    if let Some(sessions) = simulated.table("sessions") {
        let summary = condition_summary(&sessions, levels)?;
        write(&summary, &tables.join("condition_summary.csv"))?;
        if let Some(rewards) = simulated.table("rewards") {
            let minutes = rewards_per_minute(&sessions, &rewards, levels)?;
            write(&minutes, &tables.join("rewards_per_minute.csv"))?;
            plots.minutes = minutes;
            plots.rewards = Some(rewards);
        }
        plots.conditions = summary;
        plots.sessions = Some(sessions);
    }
    super::figures::draw(&plots, levels, &figures)?;
    if let Some(table) = simulated.table("latency_sweep_teachers") {
        let rows = super::sweep::rows_from_table(&table)?;
        if !rows.is_empty() {
            let conf = file.analysis.conf_level;
            let summary = super::sweep::summarise(&rows, levels, conf)?;
            write(&summary, &tables.join("latency_sweep.csv"))?;
            super::sweep_figure::draw(&summary, levels, conf, &figures.join("latency_sweep.png"))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantile7_matches_r() {
        // R: quantile(c(1, 2, 4, 10), c(.25, .5, .75)) = 1.75 3.00 5.50
        let xs = [1.0, 2.0, 4.0, 10.0];
        for (p, v) in [(0.25, 1.75), (0.5, 3.0), (0.75, 5.5)] {
            assert!((quantile7(&xs, p).unwrap_or(f64::NAN) - v).abs() < 1e-12);
        }
        assert_eq!(quantile7(&[], 0.5), None);
    }
}
