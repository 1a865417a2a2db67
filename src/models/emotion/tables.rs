//! The emotion study's own tables beside the generic report (`tables/`):
//!
//! - `table1.csv`: per controller and metric the mean over trials of the
//!   per-trial summary means, with two readings of the paper's undefined ±:
//!   (A) `half_width_trials`, the t half-width `t₀.₉₇₅,ₙ₋₁ · sd/√n` of the
//!   per-trial means; (B) `half_width_periods`, the mean over the summary
//!   periods of the per-period t half-widths across trials (figure 5's
//!   error bars); beside them the paper's mean and ± (`data/papers/emotion_table1.csv`);
//! - `table2.csv` (events experiment): the steps a trial needed, in
//!   millions, with its t half-width, and relative to a normal trial, beside
//!   the paper's table 2;
//! - `contrast.csv`: the planned contrast a − b per metric: Welch's t with
//!   the CI of the difference, Hedges' g, Holm's step-down adjustment over
//!   the metrics (Holm 1979, *Scand. J. Statist.* 6, 65–70:
//!   p₍ᵢ₎ ← max_{j ≤ i} min(1, (m − j + 1) p₍ⱼ₎)) and, where a margin Δ is
//!   given, TOST (Schuirmann 1987, *J. Pharmacokin. Biopharm.* 15, 657–680):
//!   p = max(P(T ≥ (d + Δ)/se), P(T ≤ (d − Δ)/se)) with Welch's se and df;
//! - `learning_curves.csv`: per controller, period (or event interval) and
//!   metric the mean over trials with its 95 % t interval (figures 5, 6, 8).

use std::path::Path;

use polars::prelude::{DataFrame, DataType};
use serde::Serialize;

use super::config::{EmotionModel, Unit};
use crate::config::StudyFile;
use crate::error::{StudyError, StudyResult};
use crate::models::SimulatedTables;
use crate::report::frame::write_csv;
use crate::report::rows::rows_to_frame;
use crate::stats::distributions::{t_cdf, t_quantile, t_sf};
use crate::stats::ttest::welch_t;
use crate::stats::Alternative;

/// The paper's table 1 (`data/papers/emotion_table1.csv`).
const PAPER_TABLE1: &str = include_str!("../../../data/papers/emotion_table1.csv");
/// The paper's table 2 (`data/papers/emotion_table2.csv`).
const PAPER_TABLE2: &str = include_str!("../../../data/papers/emotion_table2.csv");

/// Table 1's metrics, in the paper's column order.
pub const TABLE1_METRICS: [&str; 5] =
    ["reinforcement", "event_reinforcement", "energy", "collisions_pct", "events_pct"];

/// One cell of table 1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table1Row {
    /// Controller.
    pub controller: String,
    /// Metric.
    pub metric: String,
    /// Trials with a value.
    pub n: usize,
    /// Mean of the per-trial means.
    pub mean: f64,
    /// Their sd.
    pub sd: f64,
    /// Reading (A): t half-width over the per-trial means.
    pub half_width_trials: Option<f64>,
    /// Reading (B): mean per-period t half-width over the summary periods.
    pub half_width_periods: Option<f64>,
    /// mean − (A).
    pub ci_low: Option<f64>,
    /// mean + (A).
    pub ci_high: Option<f64>,
    /// The paper's mean.
    pub paper_mean: Option<f64>,
    /// The paper's ±.
    pub paper_half_width: Option<f64>,
}

/// One metric of the planned contrast.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContrastRow {
    /// Metric.
    pub metric: String,
    /// First controller.
    pub a: String,
    /// Second controller.
    pub b: String,
    /// mean_a − mean_b.
    pub diff: f64,
    /// 95 % CI of the difference (Welch).
    pub ci_low: f64,
    /// Upper end.
    pub ci_high: f64,
    /// Welch's t.
    pub t: f64,
    /// Welch–Satterthwaite df.
    pub df: f64,
    /// Two-sided p.
    pub p: f64,
    /// Holm-adjusted p over the contrast's metrics.
    pub p_holm: f64,
    /// Hedges' g.
    pub hedges_g: f64,
    /// Equivalence margin Δ.
    pub margin: Option<f64>,
    /// TOST p (equivalent within ±Δ when below α).
    pub tost_p: Option<f64>,
}

/// One point of a learning curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurveRow {
    /// Controller.
    pub controller: String,
    /// `period` (steps) or `event_interval` (events).
    pub x_kind: &'static str,
    /// Period or interval (1-based).
    pub x: usize,
    /// Metric.
    pub metric: String,
    /// Mean over trials.
    pub mean: f64,
    /// 95 % t interval.
    pub ci_low: f64,
    /// Upper end.
    pub ci_high: f64,
    /// Trials with a value.
    pub n: usize,
}

/// One row of table 2.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table2Row {
    /// Controller.
    pub controller: String,
    /// Mean steps per trial, millions.
    pub total_steps_millions: f64,
    /// t half-width, millions.
    pub half_width: Option<f64>,
    /// Mean steps relative to a normal trial, %.
    pub relative_to_normal_pct: f64,
    /// The paper's value, millions.
    pub paper_millions: Option<f64>,
    /// The paper's relative value, %.
    pub paper_relative_pct: Option<f64>,
}

fn column(frame: &DataFrame, name: &str) -> StudyResult<Vec<Option<f64>>> {
    let c = frame
        .column(name)
        .and_then(|c| c.cast(&DataType::Float64))
        .map_err(|e| StudyError::Internal(format!("column {name}: {e}")))?;
    let values = c.f64().map_err(|e| StudyError::Internal(format!("column {name}: {e}")))?;
    Ok(values.iter().map(|v| v.filter(|x| x.is_finite())).collect())
}

fn text(frame: &DataFrame, name: &str) -> StudyResult<Vec<String>> {
    let c = frame.column(name).map_err(|e| StudyError::Internal(format!("column {name}: {e}")))?;
    let s = c.str().map_err(|e| StudyError::Internal(format!("column {name}: {e}")))?;
    Ok(s.iter().map(|v| v.unwrap_or("").to_string()).collect())
}

/// Mean, sd (n − 1) and t half-width at 95 % of `xs` (half-width `None` for n < 2).
pub fn mean_ci(xs: &[f64]) -> (f64, f64, Option<f64>) {
    let n = xs.len();
    if n == 0 {
        return (f64::NAN, f64::NAN, None);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, 0.0, None);
    }
    let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    let half = t_quantile(0.975, (n - 1) as f64).ok().map(|t| t * sd / (n as f64).sqrt());
    (mean, sd, half)
}

/// Holm's step-down adjustment of `p` (in the input order), as R's
/// `p.adjust(p, "holm")` ([`crate::stats::pairwise::p_adjust`]).
pub fn holm(p: &[f64]) -> Vec<f64> {
    crate::stats::pairwise::p_adjust(p, crate::stats::pairwise::PAdjust::Holm)
}

/// TOST p-value of a difference `diff` with standard error `se` and `df`
/// against the margin ±`margin`.
pub fn tost_p(diff: f64, se: f64, df: f64, margin: f64) -> Option<f64> {
    if se.is_nan() || se <= 0.0 {
        return None;
    }
    let lower = t_sf((diff + margin) / se, df).ok()?;
    let upper = t_cdf((diff - margin) / se, df).ok()?;
    Some(lower.max(upper))
}

fn paper(text: &str, controller: &str, key: &str) -> Option<Vec<f64>> {
    text.lines().skip(1).find_map(|line| {
        let cells: Vec<&str> = line.split(',').collect();
        let matches = cells.first() == Some(&controller) && (key.is_empty() || cells.get(1) == Some(&key));
        matches.then(|| cells.iter().skip(if key.is_empty() { 1 } else { 2 }).filter_map(|c| c.parse().ok()).collect())
    })
}

/// The values of `metric` of the trials of `controller`.
fn by_controller(controllers: &[String], values: &[Option<f64>], controller: &str) -> Vec<f64> {
    controllers.iter().zip(values).filter(|(c, _)| *c == controller).filter_map(|(_, v)| *v).collect()
}

/// The table of the learning curves' rows and its index column: `periods`
/// and `period` in the experiments of steps (fig. 5, fig. 8);
/// `event_intervals` and `interval` in the events experiment (fig. 6).
pub fn curve_table(unit: Unit) -> (&'static str, &'static str) {
    match unit {
        Unit::Steps => ("periods", "period"),
        Unit::Events => ("event_intervals", "interval"),
    }
}

/// Table 1 from the trials and periods frames.
pub fn table1(
    model: &EmotionModel,
    levels: &[String],
    trials: &DataFrame,
    periods: Option<&DataFrame>,
) -> StudyResult<Vec<Table1Row>> {
    let controllers = text(trials, "controller")?;
    let [a, b] = model.protocol.summary_periods;
    let mut rows = Vec::new();
    let period_cols = match periods {
        Some(p) => Some((text(p, "controller")?, column(p, curve_table(model.protocol.unit).1)?)),
        None => None,
    };
    for level in levels {
        for metric in TABLE1_METRICS {
            let xs = by_controller(&controllers, &column(trials, metric)?, level);
            let (mean, sd, half) = mean_ci(&xs);
            let half_periods = match (periods, &period_cols) {
                (Some(p), Some((pc, pp))) => {
                    let values = column(p, metric)?;
                    let mut halves = Vec::new();
                    for k in a..=b {
                        let at: Vec<f64> = pc
                            .iter()
                            .zip(pp)
                            .zip(&values)
                            .filter(|((c, q), _)| *c == level && **q == Some(k as f64))
                            .filter_map(|(_, v)| *v)
                            .collect();
                        if let (_, _, Some(h)) = mean_ci(&at) {
                            halves.push(h);
                        }
                    }
                    (!halves.is_empty()).then(|| halves.iter().sum::<f64>() / halves.len() as f64)
                }
                _ => None,
            };
            let paper = paper(PAPER_TABLE1, level, metric);
            rows.push(Table1Row {
                controller: level.clone(),
                metric: metric.to_string(),
                n: xs.len(),
                mean,
                sd,
                half_width_trials: half,
                half_width_periods: half_periods,
                ci_low: half.map(|h| mean - h),
                ci_high: half.map(|h| mean + h),
                paper_mean: paper.as_ref().and_then(|v| v.first().copied()),
                paper_half_width: paper.as_ref().and_then(|v| v.get(1).copied()),
            });
        }
    }
    Ok(rows)
}

/// The planned contrast of `[emotion.contrast]`.
pub fn contrast(model: &EmotionModel, trials: &DataFrame) -> StudyResult<Vec<ContrastRow>> {
    let Some(c) = &model.contrast else { return Ok(Vec::new()) };
    let controllers = text(trials, "controller")?;
    let mut rows = Vec::new();
    for metric in &c.metrics {
        let values = column(trials, metric)?;
        let xa = by_controller(&controllers, &values, &c.a);
        let xb = by_controller(&controllers, &values, &c.b);
        let Ok(t) = welch_t(&xa, &xb, Alternative::TwoSided, 0.95) else { continue };
        if !t.t.is_finite() {
            continue;
        }
        let margin = c.equivalence.get(metric).copied();
        rows.push(ContrastRow {
            metric: metric.clone(),
            a: c.a.clone(),
            b: c.b.clone(),
            diff: t.diff,
            ci_low: t.ci_low,
            ci_high: t.ci_high,
            t: t.t,
            df: t.df,
            p: t.p,
            p_holm: t.p,
            hedges_g: t.hedges_g,
            margin,
            tost_p: margin.and_then(|m| tost_p(t.diff, t.se, t.df, m)),
        });
    }
    let adjusted = holm(&rows.iter().map(|r| r.p).collect::<Vec<_>>());
    for (r, p) in rows.iter_mut().zip(adjusted) {
        r.p_holm = p;
    }
    Ok(rows)
}

/// The learning curves of the periods frame.
pub fn curves(model: &EmotionModel, levels: &[String], periods: &DataFrame) -> StudyResult<Vec<CurveRow>> {
    let controllers = text(periods, "controller")?;
    let index = column(periods, curve_table(model.protocol.unit).1)?;
    let x_kind = match model.protocol.unit {
        Unit::Steps => "period",
        Unit::Events => "event_interval",
    };
    let count = index.iter().flatten().fold(0.0f64, |m, &v| m.max(v)) as usize;
    let mut rows = Vec::new();
    for level in levels {
        for metric in TABLE1_METRICS {
            let values = column(periods, metric)?;
            let mut at: Vec<Vec<f64>> = vec![Vec::new(); count];
            for ((c, k), v) in controllers.iter().zip(&index).zip(&values) {
                if let (true, Some(k), Some(v)) = (c == level, k, v) {
                    if let Some(slot) = at.get_mut((*k as usize).saturating_sub(1)) {
                        slot.push(*v);
                    }
                }
            }
            for (k, xs) in at.iter().enumerate() {
                if xs.is_empty() {
                    continue;
                }
                let (mean, _, half) = mean_ci(xs);
                let h = half.unwrap_or(0.0);
                rows.push(CurveRow {
                    controller: level.clone(),
                    x_kind,
                    x: k + 1,
                    metric: metric.to_string(),
                    mean,
                    ci_low: mean - h,
                    ci_high: mean + h,
                    n: xs.len(),
                });
            }
        }
    }
    Ok(rows)
}

/// Table 2 (events experiment): the steps a trial needed.
pub fn table2(model: &EmotionModel, levels: &[String], trials: &DataFrame) -> StudyResult<Vec<Table2Row>> {
    let controllers = text(trials, "controller")?;
    let steps = column(trials, "total_steps")?;
    let normal = model.protocol.normal_steps.unwrap_or(model.protocol.steps) as f64;
    Ok(levels
        .iter()
        .map(|level| {
            let xs: Vec<f64> = by_controller(&controllers, &steps, level).iter().map(|s| s / 1e6).collect();
            let (mean, _, half) = mean_ci(&xs);
            let paper = paper(PAPER_TABLE2, level, "");
            Table2Row {
                controller: level.clone(),
                total_steps_millions: mean,
                half_width: half,
                relative_to_normal_pct: 100.0 * mean * 1e6 / normal,
                paper_millions: paper.as_ref().and_then(|v| v.first().copied()),
                paper_relative_pct: paper.as_ref().and_then(|v| v.get(2).copied()),
            }
        })
        .collect())
}

fn write<T: Serialize>(rows: &[T], path: &Path) -> StudyResult<()> {
    if let Some(mut frame) = rows_to_frame(rows)? {
        write_csv(&mut frame, path)?;
    }
    Ok(())
}

/// Writes the model's tables into `dir/tables` and its figures into
/// `dir/figures/emotion`.
pub fn write_extras(file: &StudyFile, simulated: &SimulatedTables, dir: &Path) -> StudyResult<()> {
    let Some(model) = file.model_table::<EmotionModel>() else { return Ok(()) };
    let levels = &file.study.conditions.levels;
    let frame = |name: &str| simulated.tables.iter().find(|(n, _)| *n == name).map(|(_, f)| f);
    let Some(trials) = frame("trials") else { return Ok(()) };
    let periods = frame(curve_table(model.protocol.unit).0);
    let tables = dir.join("tables");
    std::fs::create_dir_all(&tables).map_err(|e| StudyError::io(&tables, e))?;
    write(&table1(model, levels, trials, periods)?, &tables.join("table1.csv"))?;
    write(&contrast(model, trials)?, &tables.join("contrast.csv"))?;
    if model.protocol.unit == Unit::Events {
        write(&table2(model, levels, trials)?, &tables.join("table2.csv"))?;
    }
    if let Some(p) = periods {
        let curves = curves(model, levels, p)?;
        write(&curves, &tables.join("learning_curves.csv"))?;
        super::figures::draw(model, levels, &curves, frame("trace"), &dir.join("figures").join("emotion"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn holm_matches_r_p_adjust() {
        // R: p.adjust(c(0.01, 0.04, 0.03, 0.2), "holm") = 0.04 0.09 0.09 0.20
        let p = holm(&[0.01, 0.04, 0.03, 0.2]);
        for (x, y) in p.iter().zip([0.04, 0.09, 0.09, 0.20]) {
            assert!((x - y).abs() < 1e-12, "{p:?}");
        }
    }

    #[test]
    fn the_paper_tables_are_read() {
        assert_eq!(paper(PAPER_TABLE1, "event_triggered", "energy"), Some(vec![0.63, 0.01]));
        assert_eq!(paper(PAPER_TABLE2, "interval_triggered", ""), Some(vec![1.05, 0.0, 35.0]));
        assert_eq!(paper(PAPER_TABLE1, "hand_crafted_xi2", "energy"), None);
    }
}
