//! The kitchen study's figures (`figures/kitchen/`):
//!
//! - `habituation.png`: rewards per teacher-minute over the session, one
//!   line per cell;
//! - `reward_timeline.png`: the rewards of one teacher of a gaze cell
//!   against the step each was meant for (circle) and the step it was
//!   credited to (cross), joined in red when they differ;
//! - `reference_curve.png`: the environment-only agent's actions per episode
//!   (log scale), every seed thin and the median over seeds bold;
//! - `shares.png`: the mean misattributed and anticipatory shares per cell;
//! - `first_goal.png`: the share of teachers whose agent has reached its
//!   first goal after x actions, per cell (a cumulative incidence).

use std::path::Path;

use plotters::prelude::*;

use super::extras::{ConditionRow, MinuteRow};
use crate::data::Table;
use crate::error::{StudyError, StudyResult};
use crate::report::plots::style::{condition_colour, ensure_fonts, FONT_FAMILY};
use crate::report::plots::PlotError;

/// A drawing error as the program's error.
pub(super) fn plot_err<E: std::fmt::Display>(e: E) -> StudyError {
    StudyError::from(PlotError::Drawing(e.to_string()))
}

/// What the figures are drawn from.
#[derive(Default)]
pub struct Figures {
    /// `reference_runs`.
    pub reference: Option<Table>,
    /// `sessions`.
    pub sessions: Option<Table>,
    /// `rewards`.
    pub rewards: Option<Table>,
    /// Rewards per teacher-minute.
    pub minutes: Vec<MinuteRow>,
    /// The per-cell summary.
    pub conditions: Vec<ConditionRow>,
}

/// Draws the figures into `dir` (created).
pub fn draw(f: &Figures, levels: &[String], dir: &Path) -> StudyResult<()> {
    ensure_fonts()?;
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    if !f.minutes.is_empty() {
        habituation(&f.minutes, levels, &dir.join("habituation.png"))?;
    }
    if let (Some(s), Some(r)) = (&f.sessions, &f.rewards) {
        timeline(s, r, &dir.join("reward_timeline.png"))?;
    }
    if let Some(r) = &f.reference {
        reference_curve(r, &dir.join("reference_curve.png"))?;
    }
    if !f.conditions.is_empty() {
        shares(&f.conditions, &dir.join("shares.png"))?;
    }
    if let Some(s) = &f.sessions {
        first_goal(s, levels, &dir.join("first_goal.png"))?;
    }
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(chart: &mut ChartContext<'a, DB, CT>) -> StudyResult<()>
where
    DB::ErrorType: 'static,
{
    legend_at(chart, SeriesLabelPosition::UpperRight)
}

/// The legend of the kitchen's figures, at `position`.
pub(super) fn legend_at<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> StudyResult<()>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(0xBB, 0xBB, 0xBB))
        .label_font((FONT_FAMILY, 15))
        .position(position)
        .draw()
        .map_err(plot_err)
}

fn habituation(rows: &[MinuteRow], levels: &[String], path: &Path) -> StudyResult<()> {
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let x_max = rows.iter().map(|r| r.minute).max().unwrap_or(1) as f64;
    let y_max = rows.iter().map(|r| r.rewards_per_teacher).fold(0.0f64, f64::max).max(1e-3) * 1.1;
    let mut chart = ChartBuilder::on(&root)
        .caption("Rewards per teacher-minute over the session (habituation)", (FONT_FAMILY, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.5..x_max + 0.5, 0.0..y_max)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("session minute")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc("rewards sent per teacher still in session")
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    for (i, level) in levels.iter().enumerate() {
        let colour = condition_colour(i);
        let pts: Vec<(f64, f64)> =
            rows.iter().filter(|r| &r.condition == level).map(|r| (r.minute as f64, r.rewards_per_teacher)).collect();
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(level.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
    }
    legend(&mut chart)?;
    root.present().map_err(plot_err)
}

/// The teacher shown: the first of a gaze cell with a misattributed reward,
/// else the first with any reward.
fn chosen_teacher(sessions: &Table, rewards: &Table) -> StudyResult<Option<(f64, String)>> {
    let part = sessions.numeric_column("participant")?;
    let gaze = sessions.text_column("gaze")?;
    let cond = sessions.text_column("condition")?;
    let r_part = rewards.numeric_column("participant")?;
    let mis = rewards.numeric_column("misattributed")?;
    let has = |p: f64, need_mis: bool| r_part.iter().zip(&mis).any(|(&q, &m)| q == p && (!need_mis || m > 0.5));
    for need_gaze in [true, false] {
        for need_mis in [true, false] {
            for i in 0..part.len() {
                if (!need_gaze || gaze[i] == "on") && has(part[i], need_mis) {
                    return Ok(Some((part[i], cond[i].clone())));
                }
            }
        }
    }
    Ok(None)
}

fn timeline(sessions: &Table, rewards: &Table, path: &Path) -> StudyResult<()> {
    let Some((p, cond)) = chosen_teacher(sessions, rewards)? else { return Ok(()) };
    let part = rewards.numeric_column("participant")?;
    let value = rewards.numeric_column("value")?;
    let meant = rewards.numeric_column("meant_step")?;
    let credited = rewards.optional_numeric_column("credited_step")?;
    let kind = rewards.text_column("kind")?;
    const STEPS: f64 = 80.0;
    let pts: Vec<(f64, Option<f64>, f64, bool)> = (0..part.len())
        .filter(|&i| part[i] == p && meant[i] < STEPS)
        .map(|i| (meant[i], credited[i], value[i], kind[i] == "anticipatory"))
        .collect();
    let root = BitMapBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Teacher {p} ({cond}): rewards by the step meant (o) and the step credited (x), first {STEPS} steps"),
            (FONT_FAMILY, 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(-1.0..STEPS + 1.0, -1.1..1.6)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("step (action index)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc("reward value")
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    let red = RGBColor(0xD6, 0x27, 0x28);
    for &(m, c, v, _) in &pts {
        if let Some(c) = c {
            if c != m {
                chart.draw_series(std::iter::once(PathElement::new(vec![(m, v), (c, v)], red.stroke_width(2)))).map_err(plot_err)?;
            }
        }
    }
    let feedback = condition_colour(0);
    let anticipatory = condition_colour(1);
    chart
        .draw_series(pts.iter().filter(|x| !x.3).map(|&(m, _, v, _)| Circle::new((m, v), 5, feedback.stroke_width(2))))
        .map_err(plot_err)?
        .label("meant step, feedback")
        .legend(move |(x, y)| Circle::new((x + 10, y), 5, feedback.stroke_width(2)));
    chart
        .draw_series(pts.iter().filter(|x| x.3).map(|&(m, _, v, _)| Circle::new((m, v), 5, anticipatory.stroke_width(2))))
        .map_err(plot_err)?
        .label("meant step, anticipatory")
        .legend(move |(x, y)| Circle::new((x + 10, y), 5, anticipatory.stroke_width(2)));
    chart
        .draw_series(pts.iter().filter_map(|&(_, c, v, _)| c.map(|c| Cross::new((c, v), 5, BLACK.stroke_width(2)))))
        .map_err(plot_err)?
        .label("credited step")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
    legend(&mut chart)?;
    root.present().map_err(plot_err)
}

fn reference_curve(reference: &Table, path: &Path) -> StudyResult<()> {
    let seed = reference.numeric_column("seed")?;
    let episode = reference.numeric_column("episode")?;
    let actions = reference.numeric_column("actions")?;
    if seed.is_empty() {
        return Ok(());
    }
    let episodes = episode.iter().fold(0.0f64, |m, &e| m.max(e)) as usize;
    let mut by_episode: Vec<Vec<f64>> = vec![Vec::new(); episodes];
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for i in 0..seed.len() {
        if i == 0 || seed[i] != seed[i - 1] {
            lines.push(Vec::new());
        }
        let y = actions[i].max(1.0).log10();
        if let Some(l) = lines.last_mut() {
            l.push((episode[i], y));
        }
        if let Some(v) = by_episode.get_mut(episode[i] as usize - 1) {
            v.push(actions[i]);
        }
    }
    let median: Vec<(f64, f64)> = by_episode
        .iter_mut()
        .enumerate()
        .filter(|(_, v)| !v.is_empty())
        .map(|(k, v)| {
            v.sort_by(f64::total_cmp);
            ((k + 1) as f64, super::extras::quantile7(v, 0.5).unwrap_or(1.0).max(1.0).log10())
        })
        .collect();
    let y_max = lines.iter().flatten().map(|p| p.1).fold(1.0f64, f64::max).ceil();
    let root = BitMapBackend::new(path, (1100, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Environment reward only: actions per episode (log scale)", (FONT_FAMILY, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..episodes as f64 + 1.0, 0.0..y_max)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("episode")
        .y_desc("actions in the episode")
        .y_labels(y_max as usize + 1)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{:.0}", 10f64.powf(*v)))
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    let grey = RGBColor(0x99, 0x99, 0x99).mix(0.35);
    for l in lines {
        chart.draw_series(LineSeries::new(l, grey.stroke_width(1))).map_err(plot_err)?;
    }
    let c = condition_colour(0);
    chart
        .draw_series(LineSeries::new(median, c.stroke_width(3)))
        .map_err(plot_err)?
        .label("median over seeds")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
    let opt = 28f64.log10();
    chart
        .draw_series(LineSeries::new(vec![(0.0, opt), (episodes as f64 + 1.0, opt)], BLACK.stroke_width(1)))
        .map_err(plot_err)?
        .label("28 actions (the optimum)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
    legend(&mut chart)?;
    root.present().map_err(plot_err)
}

/// The short label of kitchen column `name` ([`super::labels`]).
fn short(name: &str) -> String {
    super::labels::label(name).map_or_else(|| name.to_string(), |l| l.short)
}

fn shares(rows: &[ConditionRow], path: &Path) -> StudyResult<()> {
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let k = rows.len() as f64;
    let y_max = rows.iter().flat_map(|r| [r.misattributed_share, r.anticipatory_share]).fold(0.05f64, f64::max) * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .caption("Misattributed and anticipatory shares of the rewards per cell", (FONT_FAMILY, 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..k, 0.0..y_max)
        .map_err(plot_err)?;
    let names: Vec<String> = rows.iter().map(|r| r.condition.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(rows.len() * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - x.floor() - 0.5).abs() < 0.26 {
                names.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("mean over the cell's teachers (share, 0–1)")
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    let (a, b) = (condition_colour(2), condition_colour(1));
    chart
        .draw_series(rows.iter().enumerate().map(|(i, r)| {
            Rectangle::new([(i as f64 + 0.12, 0.0), (i as f64 + 0.48, r.misattributed_share)], a.filled())
        }))
        .map_err(plot_err)?
        .label(short("misattributed_share"))
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], a.filled()));
    chart
        .draw_series(rows.iter().enumerate().map(|(i, r)| {
            Rectangle::new([(i as f64 + 0.52, 0.0), (i as f64 + 0.88, r.anticipatory_share)], b.filled())
        }))
        .map_err(plot_err)?
        .label(short("anticipatory_share"))
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], b.filled()));
    legend(&mut chart)?;
    root.present().map_err(plot_err)
}

fn first_goal(sessions: &Table, levels: &[String], path: &Path) -> StudyResult<()> {
    let cond = sessions.text_column("condition")?;
    let at = sessions.numeric_column("actions_to_first_goal")?;
    let reached = sessions.numeric_column("first_goal_reached")?;
    let actions = sessions.numeric_column("actions")?;
    let x_max = actions.iter().fold(1.0f64, |m, &a| m.max(a));
    let root = BitMapBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Share of teachers whose agent has reached its first goal", (FONT_FAMILY, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, 0.0..1.0)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("actions into the session")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc("share of the cell's teachers")
        .label_style((FONT_FAMILY, 14))
        .light_line_style(RGBColor(0xEE, 0xEE, 0xEE))
        .draw()
        .map_err(plot_err)?;
    for (i, level) in levels.iter().enumerate() {
        let idx: Vec<usize> = (0..cond.len()).filter(|&j| &cond[j] == level).collect();
        if idx.is_empty() {
            continue;
        }
        let mut times: Vec<f64> = idx.iter().filter(|&&j| reached[j] > 0.5).map(|&j| at[j]).collect();
        times.sort_by(f64::total_cmp);
        let n = idx.len() as f64;
        let mut pts = vec![(0.0, 0.0)];
        for (k, &t) in times.iter().enumerate() {
            pts.push((t, k as f64 / n));
            pts.push((t, (k + 1) as f64 / n));
        }
        pts.push((x_max, times.len() as f64 / n));
        let colour = condition_colour(i);
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
            .map_err(plot_err)?
            .label(level.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
    }
    legend_at(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(plot_err)
}
