//! The figures of a report, drawn from the folder's own files: the records
//! of `results.json` and the tidy tables under `data/` (or the same tables
//! as the command writing the folder holds them in memory, [`InMemory`]).
//! Box and scatter plots of many observations draw a fixed subsample of the
//! points ([`sample`]); their captions say so, and everything they compute
//! uses all the data.
//!
//! Generic figures follow the design: for a within design one box plot per
//! metric with the participants' values at each level, the scatter of the
//! first correlated pair with its least-squares line and 95 % band, and the
//! heat map of the metrics' correlation matrix; for a between design box
//! plots per condition, grouped bars of the answer shares of categorical
//! answer columns (`*_answer`) and bars of the means with their 95 % CI.
//!
//! Model figures are added when the tables they need exist: metrics over
//! episodes (`data/episode_metrics.csv`, `data/episodes.csv`), the positive
//! and negative reward split and the entropy–Q-gap scatter, the perceived-
//! personality map (`patient_impatient_score`, `leader_follower_score`), the
//! interaction-pattern counts (`interaction_pattern` records) and the
//! distribution of feedback per condition (`data/attempts.csv`). When a
//! figure the run's model should have cannot be drawn, the report says why.
//!
//! Every figure uses one [`FigureStyle`] whose condition list is the
//! analysed levels followed by any described-only level, so a condition has
//! the same colour in every figure of the run.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::data::{Coded, DataTable, InMemory};
use super::labels::{self, MeasureLabel, Measures};
use super::model::{Expected, ModelReport};
use super::results::Results;
use crate::analysis::kinds::anova::{AnovaRecord, RmAnovaRecord};
use crate::analysis::kinds::correlation::{MatrixRecord, PearsonRecord, SpearmanRecord};
use crate::analysis::kinds::describe::{DescriptivesRecord, PatternRecord};
use crate::analysis::kinds::posthoc::TukeyRecord;
use crate::analysis::kinds::survival::KAPLAN_MEIER;
use crate::analysis::kinds::ttest::WelchTRecord;
use crate::analysis::kinds::typed::KindRecord;
use crate::report::error::{ReportError, ReportResult};
use crate::report::plots::box_plot::CategorySeries;
use crate::report::plots::{
    box_plot, correlation_heatmap, episode_plot, grouped_box_plot, mean_bars, pattern_counts, personality_plot,
    scatter_plot, share_bars, BandSample, BoxPlot, CorrelationHeatmap, EpisodePlot, EpisodePoint, EpisodeSeries,
    FigureStyle, GroupedBoxPlot, Labels, MeanBars, MeanCi, MeanCiSeries, PatternCounts, PersonalityPlot,
    PersonalityPoint, PlotError, ScatterPlot, ScatterPoint, Series, ShareBars,
};
use crate::report::plots::{heatmap, sample};
use crate::stats::apa::{apa_p, fmt_fixed};
use crate::stats::{correlation, descriptive, proportion, regression};

mod km;
mod qq;

/// A figure written to `figures/`.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedFigure {
    /// Path relative to the report folder, e.g. `figures/box_stability.png`.
    pub file: String,
    /// Short title (also drawn above the plot).
    pub title: String,
    /// What the figure shows, for the report's caption.
    pub caption: String,
    /// Width of the PNG in pixels.
    pub width: u32,
    /// Height of the PNG in pixels.
    pub height: u32,
}

/// The figures of a report and the figures that could not be drawn.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FigureSet {
    /// Figures in report order.
    pub figures: Vec<RenderedFigure>,
    /// One sentence per figure not drawn, saying why.
    pub skipped: Vec<String>,
}

/// Name of the figures folder inside a report.
pub const FIGURES_DIR: &str = "figures";

/// Draws every figure of the report in `dir` into `dir/figures/` (created),
/// taking the tables held in `memory` from there and reading the others.
/// `model` is the run's model (none for `study analyze`): it says which
/// figures the run should have, their references in its paper and the
/// labels of its measures.
///
/// A figure whose data are missing or unfit (no rows, a missing column,
/// non-finite values) is skipped with a note in [`FigureSet::skipped`]; a
/// failure to write a file is an error.
pub fn draw_figures(
    dir: &Path,
    results: &Results,
    memory: &InMemory,
    model: Option<&'static ModelReport>,
) -> ReportResult<FigureSet> {
    let out = dir.join(FIGURES_DIR);
    std::fs::create_dir_all(&out).map_err(|e| ReportError::io(&out, e))?;
    let measures = Measures::of(model);
    if results.is_factorial() {
        let mut set = super::factorial_figures::draw(&out, results, &measures)?;
        if results.records(KAPLAN_MEIER.name).next().is_some() {
            // the Kaplan–Meier figures name their own groups' colours
            let mut ctx = Ctx {
                out: out.clone(),
                results,
                style: FigureStyle::new(&["all participants"])?,
                pending: Vec::new(),
                model,
                measures,
                factor: String::new(),
                used: set
                    .figures
                    .iter()
                    .map(|f| f.file.trim_start_matches("figures/").trim_end_matches(".png").to_string())
                    .collect(),
            };
            km::km_figures(&mut ctx)?;
            let km = ctx.draw_all()?;
            set.figures.extend(km.figures);
            set.skipped.extend(km.skipped);
        }
        return Ok(set);
    }
    let mut conditions = results.levels.clone();
    conditions.extend(results.extra_levels());
    let style = FigureStyle::new(&conditions)?;
    let mut ctx = Ctx {
        out,
        results,
        style,
        pending: Vec::new(),
        model,
        measures,
        factor: labels::prettify(&results.factor),
        used: BTreeSet::new(),
    };
    let tables = Tables::load(dir, memory, results, &mut ctx);
    let analysed = tables.analysed.as_ref().and_then(|t| match Rows::new(t, results) {
        Ok(rows) => Some(rows),
        Err(why) => {
            ctx.skip("Figures from the analysed table", why);
            None
        }
    });
    if results.is_within() {
        scatter_first_pair(&mut ctx, analysed.as_ref())?;
        heatmap(&mut ctx)?;
        personality(&mut ctx, analysed.as_ref())?;
        box_plots(&mut ctx, analysed.as_ref())?;
        qq::qq_plots(&mut ctx, analysed.as_ref())?;
        binary_means(&mut ctx, analysed.as_ref())?;
        reward_split(&mut ctx, &tables)?;
        episode_figures(&mut ctx, &tables)?;
        entropy_qgap(&mut ctx, &tables)?;
        patterns(&mut ctx)?;
        answer_shares(&mut ctx, &tables)?;
        attempt_rewards(&mut ctx, &tables)?;
    } else {
        answer_shares(&mut ctx, &tables)?;
        km::km_figures(&mut ctx)?;
        between_means(&mut ctx, analysed.as_ref())?;
        attempt_rewards(&mut ctx, &tables)?;
        box_plots(&mut ctx, analysed.as_ref())?;
        qq::qq_plots(&mut ctx, analysed.as_ref())?;
        scatter_first_pair(&mut ctx, analysed.as_ref())?;
        heatmap(&mut ctx)?;
        personality(&mut ctx, analysed.as_ref())?;
        reward_split(&mut ctx, &tables)?;
        episode_figures(&mut ctx, &tables)?;
        entropy_qgap(&mut ctx, &tables)?;
        patterns(&mut ctx)?;
    }
    ctx.draw_all()
}

/// A figure's drawing, deferred until every figure of the report is known.
type DrawJob<'a> = Box<dyn FnOnce(&Path, &FigureStyle) -> Result<(), PlotError> + Send + 'a>;

/// What the report says about one figure, in report order: a figure to
/// draw, or why one is not drawn.
enum Pending<'a> {
    Skip(String),
    Figure { stem: String, title: String, caption: String, style: FigureStyle, draw: DrawJob<'a> },
}

/// A queued entry after drawing.
enum Drawn {
    Skip(String),
    Figure(RenderedFigure, Result<(), PlotError>),
}

/// State shared by the figure functions.
struct Ctx<'a> {
    out: PathBuf,
    results: &'a Results,
    style: FigureStyle,
    pending: Vec<Pending<'a>>,
    /// What the report knows of the run's model (none for `study analyze`).
    model: Option<&'static ModelReport>,
    /// The labels of the measures (the run's model's declarations).
    measures: Measures,
    /// The factor's display name, e.g. "Personality".
    factor: String,
    used: BTreeSet<String>,
}

impl<'a> Ctx<'a> {
    /// Queues one figure as `figures/NAME.png` at the default size.
    fn emit(
        &mut self,
        name: &str,
        title: &str,
        caption: String,
        draw: impl FnOnce(&Path, &FigureStyle) -> Result<(), PlotError> + Send + 'a,
    ) -> ReportResult<()> {
        let style = self.style.clone();
        self.emit_with(name, title, caption, &style, draw)
    }

    /// Queues one figure with `style` (e.g. a taller one). The file name is
    /// the name's stem, with `_2`, `_3`, … when an earlier figure has it.
    fn emit_with(
        &mut self,
        name: &str,
        title: &str,
        caption: String,
        style: &FigureStyle,
        draw: impl FnOnce(&Path, &FigureStyle) -> Result<(), PlotError> + Send + 'a,
    ) -> ReportResult<()> {
        let mut stem = file_stem(name);
        if self.used.contains(&stem) {
            let mut k = 2;
            while self.used.contains(&format!("{stem}_{k}")) {
                k += 1;
            }
            stem = format!("{stem}_{k}");
        }
        self.used.insert(stem.clone());
        self.pending.push(Pending::Figure {
            stem,
            title: title.into(),
            caption,
            style: style.clone(),
            draw: Box::new(draw),
        });
        Ok(())
    }

    /// Draws the queued figures in parallel (each is its own file, so the
    /// bytes do not depend on the threads) and lists them in report order.
    /// A figure its data do not allow is removed and said so; any other
    /// drawing error ends the report with the first one in report order.
    fn draw_all(self) -> ReportResult<FigureSet> {
        use rayon::prelude::*;
        let out = self.out;
        let drawn: Vec<Drawn> = self
            .pending
            .into_par_iter()
            .map(|pending| match pending {
                Pending::Skip(line) => Drawn::Skip(line),
                Pending::Figure { stem, title, caption, style, draw } => {
                    let result = draw(&out.join(format!("{stem}.png")), &style);
                    let figure = RenderedFigure {
                        file: format!("{FIGURES_DIR}/{stem}.png"),
                        title,
                        caption,
                        width: style.width(),
                        height: style.height(),
                    };
                    Drawn::Figure(figure, result)
                }
            })
            .collect();
        let mut set = FigureSet::default();
        for drawn in drawn {
            match drawn {
                Drawn::Skip(line) => set.skipped.push(line),
                Drawn::Figure(figure, Ok(())) => set.figures.push(figure),
                Drawn::Figure(figure, Err(e)) => {
                    let path = out.join(figure.file.trim_start_matches(&format!("{FIGURES_DIR}/")));
                    if !is_data_error(&e) {
                        return Err(ReportError::Output(format!("{}: {e}", path.display())));
                    }
                    let _ = std::fs::remove_file(&path);
                    set.skipped.push(skip_line(&figure.title, format!("the data do not allow it ({e})")));
                }
            }
        }
        Ok(set)
    }

    fn skip(&mut self, what: &str, why: impl Into<String>) {
        self.pending.push(Pending::Skip(skip_line(what, why.into())));
    }

    /// " It stands for fig. N of the paper." when the model's paper has one.
    fn paper(&self, key: &str) -> String {
        match self.model.and_then(|m| m.paper_figure(key)) {
            Some(f) => format!(" It stands for {f} of the paper."),
            None => String::new(),
        }
    }

    /// Whether the run's model should have `figure` (so its absence is explained).
    fn expects(&self, figure: Expected) -> bool {
        self.model.is_some_and(|m| m.expects(figure))
    }

    /// The `*_answer` columns whose answer shares the run's model should have.
    fn expected_answers(&self) -> Vec<&'static str> {
        let expected = self.model.map_or(&[][..], |m| m.expected);
        expected.iter().filter_map(|e| if let Expected::Answers(c) = e { Some(*c) } else { None }).collect()
    }

    /// "n = 15 participants" / "n = 14 and 14 per condition".
    fn level_list(&self) -> String {
        self.results.levels.join(", ")
    }
}

/// "WHAT: not drawn, WHY."
fn skip_line(what: &str, why: String) -> String {
    format!("{what}: not drawn, {}.", why.trim_end_matches('.'))
}

/// Plot errors that come from the data (skip the figure) rather than from
/// writing the file (fail the report).
fn is_data_error(e: &PlotError) -> bool {
    matches!(
        e,
        PlotError::Empty { .. }
            | PlotError::NonFinite { .. }
            | PlotError::LengthMismatch { .. }
            | PlotError::UnknownCondition(_)
            | PlotError::InvalidArgument(_)
    )
}

/// The longest figure file stem: file names stay well below the 255 bytes most file
/// systems allow, whatever the metric's name (a column name can be of any length).
const MAX_STEM: usize = 64;

/// A file stem of lowercase ASCII letters, digits and `_`, at most [`MAX_STEM`]
/// characters: a longer one is cut and ends in `_` and 8 hex digits of the SHA-256 of
/// `name`, so that names sharing a long prefix still get different files (the report
/// names the metric in full).
pub(super) fn file_stem(name: &str) -> String {
    let mut s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    while s.contains("__") {
        s = s.replace("__", "_");
    }
    let s = s.trim_matches('_').to_string();
    if s.is_empty() {
        "figure".into()
    } else if s.len() > MAX_STEM {
        let hash = crate::data::digest::sha256_hex(name.as_bytes());
        format!("{}_{}", s[..MAX_STEM - 9].trim_end_matches('_'), &hash[..8])
    } else {
        s
    }
}

// ---------------------------------------------------------------------------
// Tables and rows

/// The tidy tables the figures read.
struct Tables {
    analysed: Option<DataTable>,
    episode_metrics: Option<DataTable>,
    episodes: Option<DataTable>,
    attempts: Option<DataTable>,
    participants: Option<DataTable>,
}

impl Tables {
    fn load(dir: &Path, memory: &InMemory, results: &Results, ctx: &mut Ctx) -> Tables {
        let read = |rel: &str, ctx: &mut Ctx| match memory.get(rel) {
            Some(t) => Some(t.clone()),
            None => match DataTable::load(dir, rel) {
                Ok(t) => t,
                Err(e) => {
                    ctx.skip(&format!("Figures from {rel}"), format!("the file cannot be read ({e})"));
                    None
                }
            },
        };
        let analysed = match &results.table {
            Some(rel) if is_inside(rel) => {
                let t = read(rel, ctx);
                if t.is_none() && !dir.join(rel).is_file() {
                    ctx.skip("Figures from the analysed table", format!("{rel} named in results.json is missing"));
                }
                t
            }
            Some(rel) => {
                ctx.skip("Figures from the analysed table", format!("its path {rel} is not inside the report folder"));
                None
            }
            None => {
                ctx.skip("Figures from the analysed table", "results.json names no analysed table");
                None
            }
        };
        let same = |rel: &str| results.table.as_deref() == Some(rel);
        let other = |rel: &str, ctx: &mut Ctx| if same(rel) { None } else { read(rel, ctx) };
        Tables {
            analysed,
            episode_metrics: other("data/episode_metrics.csv", ctx),
            episodes: other("data/episodes.csv", ctx),
            attempts: other("data/attempts.csv", ctx),
            participants: other("data/participants.csv", ctx),
        }
    }
}

/// A relative path without `..` (so it stays inside the report folder).
fn is_inside(rel: &str) -> bool {
    let p = Path::new(rel);
    p.is_relative() && p.components().all(|c| matches!(c, std::path::Component::Normal(_)))
}

/// The rows of a table at the analysed levels; for a within design only
/// participants with a row at every level (the listwise deletion of the
/// analysis).
struct Rows<'t> {
    table: &'t DataTable,
    levels: &'t [String],
    /// Per row, the index of its analysed level; `None` for a row left out.
    level: Vec<Option<u32>>,
    subject: Coded,
}

/// The values of one column per analysed level: (level, values), in level order.
type LevelValues = Vec<(String, Vec<f64>)>;

impl<'t> Rows<'t> {
    fn new(table: &'t DataTable, results: &'t Results) -> Result<Rows<'t>, String> {
        let col = |name: &str| {
            table.coded(name).ok_or_else(|| {
                format!("{} has no column '{name}' (its columns: {})", table.file, table.columns().join(", "))
            })
        };
        let cells = col(&results.factor)?;
        let subject = col(&results.subject)?;
        let levels = &results.levels;
        // the analysed level of each distinct cell of the factor column
        let position: std::collections::HashMap<&str, u32> =
            levels.iter().enumerate().map(|(k, l)| (l.as_str(), k as u32)).collect();
        let analysed: Vec<Option<u32>> = cells.values.iter().map(|v| position.get(v.as_str()).copied()).collect();
        let mut level: Vec<Option<u32>> =
            cells.codes.iter().zip(&subject.codes).map(|(l, s)| s.and(l.and_then(|l| analysed[l as usize]))).collect();
        if results.is_within() {
            // (participant, level) pairs present, then levels per participant
            let mut seen: Vec<(u32, u32)> =
                level.iter().zip(&subject.codes).filter_map(|(l, s)| Some(((*s)?, (*l)?))).collect();
            seen.sort_unstable();
            seen.dedup();
            let mut count = vec![0usize; subject.values.len()];
            for (s, _) in seen {
                count[s as usize] += 1;
            }
            for (l, s) in level.iter_mut().zip(&subject.codes) {
                if s.is_some_and(|s| count[s as usize] != levels.len()) {
                    *l = None;
                }
            }
        }
        Ok(Rows { table, levels, level, subject })
    }

    /// Index of the analysed level of row `i`, if the row is kept.
    fn level_index(&self, i: usize) -> Option<usize> {
        self.level[i].map(|k| k as usize)
    }

    /// Values of `column` per analysed level (levels without values left out).
    fn by_level(&self, column: &str) -> Option<LevelValues> {
        let values = self.table.numbers(column)?;
        let mut groups: Vec<Vec<f64>> = vec![Vec::new(); self.levels.len()];
        for (i, v) in values.iter().enumerate() {
            if let (Some(k), Some(v)) = (self.level_index(i), v) {
                groups[k].push(*v);
            }
        }
        Some(self.levels.iter().cloned().zip(groups).filter(|(_, v)| !v.is_empty()).collect())
    }

    /// Whether the values [`Rows::by_level`] gives for `column` are aligned:
    /// every level with values holds the same participants, once each, in
    /// the same order, so value i of each level is one participant's.
    fn aligned(&self, column: &str) -> bool {
        let Some(values) = self.table.numbers(column) else { return false };
        let mut order: Vec<Vec<u32>> = vec![Vec::new(); self.levels.len()];
        for (i, v) in values.iter().enumerate() {
            if let (Some(k), Some(_), Some(s)) = (self.level_index(i), v, self.subject.codes[i]) {
                order[k].push(s);
            }
        }
        let mut filled = order.iter().filter(|o| !o.is_empty());
        let Some(first) = filled.next() else { return false };
        let mut distinct = first.clone();
        distinct.sort_unstable();
        distinct.dedup();
        distinct.len() == first.len() && filled.all(|o| o == first)
    }

    /// `(level index, x, y)` of every kept row with both values.
    fn pairs(&self, x: &str, y: &str) -> Option<Vec<(usize, f64, f64)>> {
        let (xs, ys) = (self.table.numbers(x)?, self.table.numbers(y)?);
        let mut out = Vec::new();
        for i in 0..xs.len() {
            if let (Some(k), Some(a), Some(b)) = (self.level_index(i), xs[i], ys[i]) {
                out.push((k, a, b));
            }
        }
        Some(out)
    }

    /// Per kept (level, participant): the values of `column` in row order.
    fn per_run(&self, column: &str) -> Option<BTreeMap<(usize, &str), Vec<f64>>> {
        let values = self.table.numbers(column)?;
        let mut runs: BTreeMap<(usize, &str), Vec<f64>> = BTreeMap::new();
        for (i, v) in values.iter().enumerate() {
            if let (Some(k), Some(s), Some(v)) = (self.level_index(i), self.subject.get(i), v) {
                runs.entry((k, s)).or_default().push(*v);
            }
        }
        Some(runs)
    }

    /// Number of participants kept.
    fn subjects(&self) -> usize {
        let mut kept = vec![false; self.subject.values.len()];
        for (l, s) in self.level.iter().zip(&self.subject.codes) {
            if let (Some(_), Some(s)) = (l, s) {
                kept[*s as usize] = true;
            }
        }
        kept.iter().filter(|k| **k).count()
    }
}

/// Number of distinct values over all groups.
fn distinct_values(groups: &[(String, Vec<f64>)]) -> usize {
    let mut v: Vec<u64> = groups.iter().flat_map(|g| g.1.iter().map(|x| x.to_bits())).collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

/// Whether every value is 0 or 1 (a yes/no measure).
fn is_binary(groups: &[(String, Vec<f64>)]) -> bool {
    groups.iter().flat_map(|g| &g.1).all(|&v| v == 0.0 || v == 1.0)
}

// ---------------------------------------------------------------------------
// Test results for captions

/// The omnibus test of `metric` as an APA string, e.g. "repeated-measures
/// ANOVA, F(2.52, 35.29) = 8.74, p < .001 (Greenhouse–Geisser corrected)".
fn omnibus(results: &Results, metric: &str) -> Option<String> {
    if let Some(r) = results.read_metric::<RmAnovaRecord>(metric) {
        return Some(format!("repeated-measures ANOVA, {} (Greenhouse–Geisser corrected)", apa_of(&r)));
    }
    if let Some(r) = results.read_metric::<WelchTRecord>(metric) {
        return Some(format!("Welch's t-test {} vs {}, {}", r.a, r.b, apa_of(&r)));
    }
    if let Some(r) = results.read_metric::<AnovaRecord>(metric) {
        return Some(format!("one-way ANOVA, {}", apa_of(&r)));
    }
    None
}

/// A record's result as its kind's APA string.
fn apa_of<T: KindRecord>(record: &T) -> String {
    T::KIND.summary_of(record).apa().unwrap_or_default()
}

/// "Tukey-adjusted pairs with p < .05: a − b (p = …), …" or "".
fn tukey_summary(results: &Results, metric: &str) -> String {
    let pairs: Vec<String> = results
        .read::<TukeyRecord>()
        .filter(|r| r.metric == metric && r.p_adj < 0.05)
        .map(|r| format!("{} − {} = {} ({})", r.a, r.b, fmt_fixed(r.diff, decimals_for(r.diff)), apa_p(r.p_adj)))
        .collect();
    if pairs.is_empty() {
        String::new()
    } else {
        format!(" Tukey-adjusted pairs with p < .05: {}.", pairs.join("; "))
    }
}

/// Decimals that show `x` with about three significant digits (at least 2).
fn decimals_for(x: f64) -> usize {
    let a = x.abs();
    if !a.is_finite() || a >= 1.0 || a == 0.0 {
        2
    } else {
        ((-a.log10()).floor() as usize + 3).clamp(2, 6)
    }
}

/// "Pearson r = 0.38 [0.14, 0.58], p = .003" from a record.
fn pearson_text(r: &PearsonRecord) -> String {
    let ci = match (r.result.ci_low, r.result.ci_high) {
        (Some(lo), Some(hi)) => format!(" [{}, {}]", fmt_fixed(lo, 2), fmt_fixed(hi, 2)),
        _ => String::new(),
    };
    format!("Pearson r = {}{ci}, {}", fmt_fixed(r.result.r, 2), apa_p(r.result.p))
}

// ---------------------------------------------------------------------------
// Generic figures

/// Scatter of the first correlated pair (`pearson` record), coloured by
/// level, with the least-squares line and its 95 % confidence band.
fn scatter_first_pair(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let results = ctx.results;
    let Some(pearson) = results.read::<PearsonRecord>().next() else { return Ok(()) };
    let (x, y) = (pearson.x.clone(), pearson.y.clone());
    let title = format!("{} vs {}", ctx.measures.measure(&y).short, decap(&ctx.measures.measure(&x).short));
    let Some(rows) = rows else {
        ctx.skip(&title, "the analysed table is not available");
        return Ok(());
    };
    let Some(pairs) = rows.pairs(&x, &y) else {
        ctx.skip(&title, format!("{} lacks column '{x}' or '{y}'", rows.table.file));
        return Ok(());
    };
    let spearman = results.find::<SpearmanRecord>(&[("x", &x), ("y", &y)]);
    let mut annotation = pearson_text(&pearson);
    if let Some(s) = spearman {
        annotation.push_str(&format!("\nSpearman ρ = {}, {}", fmt_fixed(s.result.rho, 2), apa_p(s.result.p)));
    }
    annotation.push_str(&format!("\nn = {}", pairs.len()));
    let (band, fit_note) = band_for(&pairs);
    let (points, jitter_note) = spread_coincident(&pairs, rows.levels);
    let shown = scatter_subsample_caption(&pairs, rows.levels.len());
    let unit = if results.is_within() { "participant × level" } else { "participant" };
    let caption = format!(
        "{} against {}, one point per {unit} (n = {}), coloured by {}.{shown}{jitter_note} Dashed line: least-squares fit; shaded: its 95 % confidence band. {}.{}{}",
        ctx.measures.measure(&y).short,
        decap(&ctx.measures.measure(&x).short),
        pairs.len(),
        ctx.factor.to_lowercase(),
        annotation.replace('\n', "; "),
        fit_note,
        ctx.paper("scatter")
    );
    let fig = ScatterPlot {
        labels: Labels::new(&title, ctx.measures.measure(&x).axis(), ctx.measures.measure(&y).axis()),
        points,
        band,
        annotation,
        fit_label: "Least-squares fit, 95 % CI".into(),
    };
    ctx.emit(&format!("scatter_{x}_{y}"), &title, caption, move |p, s| scatter_plot(p, s, &fig))
}

/// `s` with its first letter in lower case, unless the word is an
/// abbreviation or symbol ("Stability" → "stability", "Q-gap" stays).
fn decap(s: &str) -> String {
    let mut chars = s.chars();
    match (chars.next(), chars.next()) {
        (Some(a), Some(b)) if a.is_uppercase() && b.is_lowercase() => {
            a.to_lowercase().chain(s.chars().skip(1)).collect()
        }
        _ => s.to_string(),
    }
}

/// A deterministic pseudo-random number in [−1, 1] for point `i`
/// (SplitMix64 of the index).
fn unit_noise(i: u64, stream: u64) -> f64 {
    let mut z = i.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(stream.wrapping_mul(0xBF58_476D_1CE4_E5B9));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// An observation of a scatter plot: the index of its level, x and y.
type Pair = (usize, f64, f64);

/// The sentence of a caption saying that a figure draws a subsample of its
/// points (groups of the sizes given, see [`sample`]), "" when it draws
/// them all. `uses` names what is computed from every value.
fn subsample_caption(sizes: &[usize], per: &str, uses: &str) -> String {
    match sample::note(sizes, per) {
        Some(note) => format!(" Only {note}, a fixed random subsample; {uses} use every value."),
        None => String::new(),
    }
}

/// [`subsample_caption`] of a box plot whose boxes hold `sizes` values.
fn box_subsample_caption(sizes: impl IntoIterator<Item = usize>) -> String {
    let sizes: Vec<usize> = sizes.into_iter().collect();
    subsample_caption(&sizes, "box", "boxes, whiskers and axes")
}

/// [`subsample_caption`] of a scatter plot of `pairs` at `levels` levels:
/// the scatter plot subsamples each condition that has points.
fn scatter_subsample_caption(pairs: &[Pair], levels: usize) -> String {
    let mut sizes = vec![0usize; levels];
    for p in pairs {
        sizes[p.0] += 1;
    }
    sizes.retain(|&n| n > 0);
    subsample_caption(&sizes, "condition", "axes, fit, band and coefficients")
}

/// The scatter points (level `k` of a pair named `levels[k]`); when two or
/// more observations coincide, every point is shifted by at most 1.5 % of
/// each axis range (deterministically), so that coincident values stay
/// visible. Returns the points and a sentence for the caption ("" when
/// nothing was shifted).
fn spread_coincident(pairs: &[Pair], levels: &[String]) -> (Vec<ScatterPoint>, String) {
    let mut keys: Vec<(u64, u64)> = pairs.iter().map(|p| (p.1.to_bits(), p.2.to_bits())).collect();
    keys.sort_unstable();
    let coincident = keys.windows(2).any(|w| w[0] == w[1]);
    let range = |f: fn(&Pair) -> f64| {
        let (lo, hi) = pairs.iter().map(f).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        if hi > lo {
            hi - lo
        } else {
            1.0
        }
    };
    let (rx, ry) = (range(|p| p.1), range(|p| p.2));
    let points = pairs
        .iter()
        .enumerate()
        .map(|(i, &(k, x, y))| {
            let (dx, dy) = if coincident {
                (0.015 * rx * unit_noise(i as u64, 1), 0.015 * ry * unit_noise(i as u64, 2))
            } else {
                (0.0, 0.0)
            };
            ScatterPoint { condition: levels[k].clone(), x: x + dx, y: y + dy }
        })
        .collect();
    let note = if coincident {
        " Several observations coincide, so each point is shifted by at most 1.5 % of the axis range to keep them visible; fit, band and coefficients use the exact values."
    } else {
        ""
    };
    (points, note.to_string())
}

/// The fitted line and 95 % band over the observed x range, or none (with
/// the reason for the caption) when the fit is undefined.
fn band_for(pairs: &[Pair]) -> (Vec<BandSample>, String) {
    let xs: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    let ys: Vec<f64> = pairs.iter().map(|p| p.2).collect();
    let fit = match regression::linear_fit(&xs, &ys) {
        Ok(f) => f,
        Err(e) => return (Vec::new(), format!(" No fit is drawn ({e})")),
    };
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let grid: Vec<f64> = (0..=100).map(|k| lo + (hi - lo) * k as f64 / 100.0).collect();
    match fit.band_over(&grid, 0.95) {
        Ok(band) => (
            band.into_iter().map(|b| BandSample { x: b.x, fit: b.fit, lower: b.lower, upper: b.upper }).collect(),
            format!(
                " Fit: y = {} {} {} x, R² = {}.",
                fmt_fixed(fit.intercept, decimals_for(fit.intercept)),
                if fit.slope < 0.0 { "−" } else { "+" },
                fmt_fixed(fit.slope.abs(), decimals_for(fit.slope)),
                fmt_fixed(fit.r_squared, 2)
            ),
        ),
        Err(e) => (Vec::new(), format!(" No band is drawn ({e})")),
    }
}

/// `holm` → `Holm`.
fn capitalise(word: &str) -> String {
    let mut chars = word.chars();
    chars.next().map(|c| c.to_uppercase().chain(chars).collect()).unwrap_or_default()
}

/// The most metrics the heat map shows in their own order; above it they are
/// ordered by clustering.
const CLUSTER_ABOVE: usize = 30;

/// Heat map of the `correlation_matrix` record.
fn heatmap(ctx: &mut Ctx) -> ReportResult<()> {
    if ctx.results.records(MatrixRecord::KIND.name).next().is_none() {
        return Ok(());
    }
    let title = "Correlation matrix of the metrics";
    // a matrix with an undefined r (null) is not drawn; one with an undefined p has no stars
    let defined = |m: &Vec<Vec<f64>>| m.iter().flatten().all(|v| !v.is_nan()).then(|| m.clone());
    let first = ctx.results.read::<MatrixRecord>().next();
    let Some((rec, mut r)) = first.as_ref().and_then(|rec| Some((rec, defined(&rec.r)?))) else {
        ctx.skip(title, "the correlation_matrix record lacks its variables or r");
        return Ok(());
    };
    let mut vars = rec.variables.clone();
    // the stars use the adjusted p when the analysis adjusted them
    let adjust = rec
        .adjust
        .map(|a| serde_json::to_value(a).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default());
    let mut p = if adjust.is_some() { rec.p_adjusted.as_ref().and_then(defined) } else { defined(&rec.p) };
    let count = vars.len();
    let mut arrangement = String::new();
    if count > CLUSTER_ABOVE && r.iter().all(|row| row.len() == count && row.iter().all(|v| v.is_finite())) {
        let distance: Vec<f64> = r.iter().flat_map(|row| row.iter().map(|v| 1.0 - v)).collect();
        if let Ok(order) = crate::stats::cluster::average_linkage_order(&distance, count) {
            let permute = |m: &[Vec<f64>]| -> Vec<Vec<f64>> {
                order.iter().map(|&i| order.iter().map(|&j| m[i][j]).collect()).collect()
            };
            r = permute(&r);
            p = p.filter(|m| m.len() == count && m.iter().all(|row| row.len() == count)).map(|m| permute(&m));
            vars = order.iter().map(|&i| vars[i].clone()).collect();
            arrangement = format!(
                " Above {CLUSTER_ABOVE} metrics the rows and columns are ordered by average-linkage clustering on 1 − r (R's hclust(as.dist(1 − r), \"average\") order), so correlated metrics sit together."
            );
        }
    }
    if count > heatmap::ANNOTATE_MAX {
        arrangement.push_str(&format!(" Above {} metrics the cells are not annotated", heatmap::ANNOTATE_MAX));
        let step = heatmap::label_step(count);
        arrangement.push_str(&if step > 1 { format!("; one metric in {step} is labelled.") } else { ".".into() });
    }
    let n = format!(", n = {}", rec.n);
    let full_title = format!("Correlation matrix of the metrics (Pearson r{n})");
    let unit = if ctx.results.is_within() { " over participant × level rows" } else { "" };
    let stars = if count > heatmap::ANNOTATE_MAX {
        String::new()
    } else {
        match &adjust {
            Some(method) => {
                format!("; stars: * p < .05, ** p < .01, *** p < .001 ({}-adjusted over the pairs)", capitalise(method))
            }
            None => "; stars: * p < .05, ** p < .01, *** p < .001 (uncorrected)".into(),
        }
    };
    let caption = format!(
        "Pearson correlations of the metrics{unit}{n}; colour from −1 (blue) to +1 (red){stars}. Rows and columns: {}.{arrangement}{}",
        vars.iter().map(|v| ctx.measures.measure(v).short).collect::<Vec<_>>().join(", "),
        ctx.paper("heatmap")
    );
    let fig = CorrelationHeatmap {
        title: full_title,
        variables: vars.iter().map(|v| ctx.measures.measure(v).short).collect(),
        r,
        p,
        scale_label: "Pearson r".into(),
    };
    // roughly square cells: the rotated column labels take the bottom third
    let height = if fig.variables.len() > heatmap::ANNOTATE_MAX {
        1800
    } else {
        (480 + 90 * fig.variables.len()).clamp(FigureStyle::MIN_HEIGHT as usize, 2400) as u32
    };
    let style = ctx.style.clone().with_size(FigureStyle::MIN_WIDTH, height)?;
    ctx.emit_with("correlation_heatmap", title, caption, &style, move |p, s| correlation_heatmap(p, s, &fig))
}

/// One box plot per metric (yes/no metrics are shown as bars of shares
/// instead, see [`binary_means`] and [`between_means`]).
fn box_plots(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let results = ctx.results;
    let Some(rows) = rows else { return Ok(()) };
    for metric in &results.metrics {
        let label = ctx.measures.measure(metric);
        let title = format!("{} by {}", label.short, ctx.factor.to_lowercase());
        let Some(groups) = rows.by_level(metric) else {
            ctx.skip(&title, format!("{} has no column '{metric}'", rows.table.file));
            continue;
        };
        // yes/no and three-valued codes are shown as bars of means (between
        // design) or shares, not as boxes
        if !groups.is_empty() && (is_binary(&groups) || (!results.is_within() && distinct_values(&groups) <= 3)) {
            continue;
        }
        let profiles = results.is_within() && rows.aligned(metric);
        let joined = if profiles { "; grey lines join each participant's points across the levels" } else { "" };
        let per = if results.is_within() {
            format!("one per participant at each level (n = {})", rows.subjects())
        } else {
            "one per participant".to_string()
        };
        let test = omnibus(results, metric).map(|t| format!(" Test: {t}.")).unwrap_or_default()
            + &qq::rank_caption(results, metric);
        let shown = box_subsample_caption(groups.iter().map(|g| g.1.len()));
        let caption = format!(
            "{} per {} ({}). Box: first quartile, median, third quartile; whiskers: the most extreme values within 1.5 × IQR of the box; points: {per}, spread sideways so they do not overlap{joined}.{shown}{test}{}{}",
            with_unit(&label),
            ctx.factor.to_lowercase(),
            ctx.level_list(),
            tukey_summary(results, metric),
            ctx.paper(&format!("box:{metric}"))
        );
        let fig = BoxPlot {
            labels: Labels::new(&title, qq::axis_with_rank_test(&ctx.factor, results, metric), label.axis()),
            series: groups.into_iter().map(|(l, v)| Series::new(l, v)).collect(),
            profiles,
        };
        ctx.emit(&format!("box_{metric}"), &title, caption, move |p, s| box_plot(p, s, &fig))?;
    }
    Ok(())
}

/// "Short (unit; anchors)", or the short name alone when nothing is known.
fn with_unit(label: &MeasureLabel) -> String {
    match label.unit_long() {
        u if u.is_empty() => label.short.clone(),
        u => format!("{} ({u})", label.short),
    }
}

/// Mean and CI of `metric` at `level`: the descriptives record, else
/// computed from `values`.
fn mean_ci(results: &Results, metric: &str, level: &str, values: Option<&[f64]>) -> Option<MeanCi> {
    if let Some(DescriptivesRecord { result: d, .. }) = results.find(&[("metric", metric), ("level", level)]) {
        let m = MeanCi { mean: d.mean, ci_low: d.ci_low, ci_high: d.ci_high };
        if m.mean.is_finite() && m.ci_low.is_finite() && m.ci_high.is_finite() {
            return Some(m);
        }
    }
    let d = descriptive::describe(values?, 0.95).ok()?;
    Some(MeanCi { mean: d.mean, ci_low: d.ci_low, ci_high: d.ci_high })
}

/// Bar baseline of a scale: 0 when the scale contains it, else its bottom.
fn baseline(label: &MeasureLabel) -> f64 {
    match label.scale {
        Some((lo, hi)) if lo > 0.0 || hi < 0.0 => lo,
        _ => 0.0,
    }
}

/// Between design: bars of the mean ± 95 % CI per condition, metrics on a
/// common scale sharing one figure.
fn between_means(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let results = ctx.results;
    // group the metrics by scale, in plan order
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for m in &results.metrics {
        let key = match ctx.measures.measure(m).scale {
            Some((lo, hi)) => format!("{lo}_{hi}"),
            None => format!("metric_{m}"),
        };
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(m.clone()),
            None => groups.push((key, vec![m.clone()])),
        }
    }
    for (_, metrics) in groups {
        mean_bar_figure(ctx, rows, &metrics)?;
    }
    Ok(())
}

/// Within design: yes/no metrics (no box plot) as bars of the mean share.
fn binary_means(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let Some(rows) = rows else { return Ok(()) };
    let results = ctx.results;
    for m in &results.metrics {
        if let Some(groups) = rows.by_level(m) {
            if !groups.is_empty() && is_binary(&groups) {
                mean_bar_figure(ctx, Some(rows), std::slice::from_ref(m))?;
            }
        }
    }
    Ok(())
}

/// One figure of mean ± CI bars: `metrics` along the x axis, one bar per
/// condition.
fn mean_bar_figure(ctx: &mut Ctx, rows: Option<&Rows>, metrics: &[String]) -> ReportResult<()> {
    let results = ctx.results;
    let first = ctx.measures.measure(&metrics[0]);
    let (title, y_label) = if metrics.len() == 1 {
        (format!("{}: mean per {}", first.short, ctx.factor.to_lowercase()), first.axis())
    } else {
        let scale = first.scale.map(|(lo, hi)| format!(" ({}–{})", fmt_num(lo), fmt_num(hi))).unwrap_or_default();
        let on = first.scale.map(|(lo, hi)| format!(" ({}–{} scale)", fmt_num(lo), fmt_num(hi))).unwrap_or_default();
        (format!("Means per {}{on}", ctx.factor.to_lowercase()), format!("Mean{scale}"))
    };
    let data: Vec<Option<LevelValues>> = metrics.iter().map(|m| rows.and_then(|r| r.by_level(m))).collect();
    let binary: Vec<bool> = data.iter().map(|d| d.as_ref().is_some_and(|d| !d.is_empty() && is_binary(d))).collect();
    // per metric, the values of each level by name (a map: there may be many levels)
    let by_name: Vec<Option<std::collections::HashMap<&str, &[f64]>>> =
        data.iter().map(|d| d.as_ref().map(|d| d.iter().map(|g| (g.0.as_str(), g.1.as_slice())).collect())).collect();
    let mut series = Vec::new();
    for level in &results.levels {
        let mut values = Vec::new();
        for ((m, d), &bin) in metrics.iter().zip(&by_name).zip(&binary) {
            let vals = d.as_ref().and_then(|d| d.get(level.as_str()).copied());
            let estimate = match vals {
                Some(v) if bin && !v.is_empty() => {
                    let p = descriptive::mean_unchecked(v);
                    let (lo, hi) = wilson(p, v.len());
                    Some(MeanCi { mean: p, ci_low: lo, ci_high: hi })
                }
                _ => mean_ci(results, m, level, vals).map(|e| match ctx.measures.measure(m).scale {
                    Some((lo, hi)) => MeanCi { ci_low: e.ci_low.max(lo), ci_high: e.ci_high.min(hi), ..e },
                    None => e,
                }),
            };
            match estimate {
                Some(v) => values.push(v),
                None => {
                    ctx.skip(&title, format!("no mean of {m} at level {level}"));
                    return Ok(());
                }
            }
        }
        series.push(MeanCiSeries { label: level.clone(), values });
    }
    let tests: Vec<String> = metrics
        .iter()
        .filter_map(|m| omnibus(results, m).map(|t| format!("{}: {t}", ctx.measures.measure(m).short)))
        .collect();
    let scales: Vec<String> = metrics.iter().map(|m| with_unit(&ctx.measures.measure(m))).collect();
    let interval = match (binary.iter().all(|b| *b), binary.iter().any(|b| *b)) {
        (true, _) => "share of 1s with its 95 % Wilson score interval".to_string(),
        (false, true) => format!(
            "mean with its 95 % interval (Wilson score interval for the 0/1 measures {}, t-interval otherwise, clipped to the scale)",
            metrics.iter().zip(&binary).filter(|(_, b)| **b).map(|(m, _)| ctx.measures.measure(m).short).collect::<Vec<_>>().join(", ")
        ),
        (false, false) => "mean with its 95 % t-confidence interval (clipped to the scale's range where it has one)".to_string(),
    };
    let caption = format!(
        "Per {} ({}), the {interval}, of {}. Bars start at {}.{}{}",
        ctx.factor.to_lowercase(),
        ctx.level_list(),
        scales.join("; "),
        fmt_num(baseline(&first)),
        if tests.is_empty() { String::new() } else { format!(" Tests: {}.", tests.join("; ")) },
        metrics.iter().map(|m| ctx.paper(&format!("means:{m}"))).collect::<String>()
    );
    let fig = MeanBars {
        labels: Labels::new(&title, "", y_label),
        categories: metrics.iter().map(|m| ctx.measures.measure(m).short).collect(),
        series,
        error_label: "Error bars: 95 % CI".into(),
        baseline: baseline(&first),
    };
    let name =
        if metrics.len() == 1 { format!("means_{}", metrics[0]) } else { format!("means_{}", metrics.join("_")) };
    ctx.emit(&name, &title, caption, move |p, s| mean_bars(p, s, &fig))
}

/// A number without trailing zeros ("1", "0.5", "−3").
fn fmt_num(x: f64) -> String {
    if x.fract() == 0.0 {
        fmt_fixed(x, 0)
    } else {
        fmt_fixed(x, 2).trim_end_matches('0').to_string()
    }
}

/// Grouped bars of the answer shares of every `*_answer` column (the
/// analysed table first, then `data/participants.csv`).
fn answer_shares(ctx: &mut Ctx, tables: &Tables) -> ReportResult<()> {
    let results = ctx.results;
    let mut done: BTreeSet<String> = BTreeSet::new();
    for table in [&tables.analysed, &tables.participants].into_iter().flatten() {
        let answer_cols: Vec<String> =
            table.columns().iter().filter(|c| c.ends_with("_answer") && !done.contains(*c)).cloned().collect();
        if answer_cols.is_empty() {
            continue;
        }
        let rows = match Rows::new(table, results) {
            Ok(r) => r,
            Err(why) => {
                ctx.skip("Answer shares", why);
                continue;
            }
        };
        for col in answer_cols {
            done.insert(col.clone());
            answer_figure(ctx, &rows, &col)?;
        }
    }
    for col in ctx.expected_answers() {
        if !done.contains(col) {
            ctx.skip(&labels::answer(col).question, format!("no table has the column '{col}'"));
        }
    }
    Ok(())
}

fn answer_figure(ctx: &mut Ctx, rows: &Rows, col: &str) -> ReportResult<()> {
    let label = labels::answer(col);
    let Some(cells) = rows.table.coded(col) else { return Ok(()) };
    // answers in the label's order, then unknown answers by first appearance
    let mut answers: Vec<(String, String)> = Vec::new();
    let mut counts: Vec<Vec<usize>> = vec![Vec::new(); rows.levels.len()];
    let present: Vec<(usize, &str)> =
        (0..cells.codes.len()).filter_map(|i| Some((rows.level_index(i)?, cells.get(i)?))).collect();
    for (code, wording) in &label.answers {
        if present.iter().any(|p| p.1 == code) {
            answers.push((code.clone(), wording.clone()));
        }
    }
    for (_, a) in &present {
        if !answers.iter().any(|x| x.0 == *a) {
            answers.push((a.to_string(), labels::capitalise(&a.replace('_', " "))));
        }
    }
    for c in counts.iter_mut() {
        *c = vec![0; answers.len()];
    }
    for (k, a) in &present {
        if let Some(j) = answers.iter().position(|x| x.0 == *a) {
            counts[*k][j] += 1;
        }
    }
    let mut series = Vec::new();
    let mut ns = Vec::new();
    for (k, level) in rows.levels.iter().enumerate() {
        let total: usize = counts[k].iter().sum();
        if total == 0 {
            continue;
        }
        ns.push(format!("{level}: n = {total}"));
        series.push(Series::new(level.clone(), counts[k].iter().map(|&c| 100.0 * c as f64 / total as f64).collect()));
    }
    let title = label.question.clone();
    let caption = format!(
        "Share of participants per {} giving each answer to \"{}\" (column {col}; {}). Each condition's bars add up to 100 %.{}",
        ctx.factor.to_lowercase(),
        label.question,
        ns.join(", "),
        ctx.paper(&format!("answers:{col}"))
    );
    let fig = ShareBars {
        labels: Labels::new(&title, "Answer", "Share of participants (%)"),
        categories: answers.iter().map(|a| a.1.clone()).collect(),
        series,
    };
    ctx.emit(&format!("answers_{col}"), &title, caption, move |p, s| share_bars(p, s, &fig))
}

// ---------------------------------------------------------------------------
// Model figures

/// The scale of the two perceived-personality ratings when the run's model
/// declares none.
const RATING_SCALE: (f64, f64) = (1.0, 7.0);

/// Perceived-personality map: per level the mean ± SE of the two perceived
/// personality ratings, centred at the scale's neutral point.
fn personality(ctx: &mut Ctx, rows: Option<&Rows>) -> ReportResult<()> {
    let (xc, yc) = ("patient_impatient_score", "leader_follower_score");
    let title = "Perceived personality";
    let Some(rows) = rows else { return Ok(()) };
    let (Some(xs), Some(ys)) = (rows.by_level(xc), rows.by_level(yc)) else {
        if ctx.expects(Expected::Personality) {
            ctx.skip(title, format!("{} lacks '{xc}' or '{yc}'", rows.table.file));
        }
        return Ok(());
    };
    // the ratings' scale as the run's model declares it, else the 1–7 scale
    // the caption describes (a `study analyze` run declares none)
    let measures = ctx.measures;
    let scale = |name: &str| measures.measure(name).scale.unwrap_or(RATING_SCALE);
    let centre = |name: &str| {
        let (lo, hi) = scale(name);
        (lo + hi) / 2.0
    };
    let (cx, cy) = (centre(xc), centre(yc));
    let mut points = Vec::new();
    for ((level, x), (_, y)) in xs.iter().zip(&ys) {
        let (Ok(dx), Ok(dy)) = (descriptive::describe(x, 0.95), descriptive::describe(y, 0.95)) else { continue };
        points.push(PersonalityPoint {
            condition: level.clone(),
            x: dx.mean - cx,
            y: dy.mean - cy,
            x_half_width: dx.se,
            y_half_width: dy.se,
        });
    }
    let half = |name: &str| {
        let (lo, hi) = scale(name);
        Some(((lo - hi) / 2.0, (hi - lo) / 2.0))
    };
    let caption = format!(
        "Mean perceived personality per level of {} with ± 1 standard error on both axes (n = {} participants). The 1–7 ratings are centred at the neutral 4: x from −3 (very patient) to +3 (very impatient), y from −3 (strong follower) to +3 (strong leader); dashed lines mark the neutral point. Tests: patient–impatient {}; leader–follower {}.{}",
        ctx.factor.to_lowercase(),
        rows.subjects(),
        omnibus(ctx.results, xc).unwrap_or_else(|| "not tested".into()),
        omnibus(ctx.results, yc).unwrap_or_else(|| "not tested".into()),
        ctx.paper("personality")
    );
    let fig = PersonalityPlot {
        labels: Labels::new(
            title,
            "Perceived: patient (−3) … impatient (+3)",
            "Perceived: follower (−3) … leader (+3)",
        ),
        points,
        x_range: half(xc),
        y_range: half(yc),
        error_label: "Error bars: ± 1 SE".into(),
    };
    ctx.emit("perceived_personality", title, caption, move |p, s| personality_plot(p, s, &fig))
}

/// Cumulative reward per run split into the sum of its positive and of its
/// negative episode rewards, per level.
fn reward_split(ctx: &mut Ctx, tables: &Tables) -> ReportResult<()> {
    let title = "Cumulative reward: positive and negative rewards";
    let Some(table) = tables.episodes.as_ref() else {
        if ctx.expects(Expected::RewardSplit) {
            ctx.skip(title, "the folder has no data/episodes.csv");
        }
        return Ok(());
    };
    let rows = match Rows::new(table, ctx.results) {
        Ok(r) => r,
        Err(why) => {
            ctx.skip(title, why);
            return Ok(());
        }
    };
    let Some(runs) = rows.per_run("reward") else {
        ctx.skip(title, "data/episodes.csv has no 'reward' column");
        return Ok(());
    };
    let mut series: Vec<CategorySeries> =
        rows.levels.iter().map(|l| CategorySeries { label: l.clone(), values: vec![Vec::new(), Vec::new()] }).collect();
    for ((k, _), rewards) in &runs {
        series[*k].values[0].push(rewards.iter().filter(|&&r| r > 0.0).sum());
        series[*k].values[1].push(rewards.iter().filter(|&&r| r < 0.0).sum());
    }
    series.retain(|s| s.values.iter().any(|v| !v.is_empty()));
    let shown = box_subsample_caption(series.iter().flat_map(|s| s.values.iter().map(Vec::len).filter(|&n| n > 0)));
    let caption = format!(
        "Per run (participant × {}), the sum of the positive episode rewards and the sum of the negative ones; their total is the run's cumulative reward. Boxes as in the box plots above, points one per run (n = {} participants).{shown}{}",
        ctx.factor.to_lowercase(),
        rows.subjects(),
        ctx.paper("reward_split")
    );
    let fig = GroupedBoxPlot {
        labels: Labels::new(title, "", "Sum of episode rewards per run (points)"),
        categories: vec!["Positive rewards".into(), "Negative rewards".into()],
        series,
    };
    ctx.emit("cumulative_reward_split", title, caption, move |p, s| grouped_box_plot(p, s, &fig))
}

/// The Wilson 95 % interval of the share `p` of `n` 0/1 values
/// ([`proportion::wilson_interval`] of the p·n ones).
fn wilson(p: f64, n: usize) -> (f64, f64) {
    let successes = (p * n as f64).round() as u64;
    proportion::wilson_interval(successes, n as u64, 0.95).unwrap_or((f64::NAN, f64::NAN))
}

/// How the interval of an episode's values is formed.
#[derive(Clone, Copy, PartialEq)]
enum Interval {
    /// t-interval of the mean, clipped to the scale's range when it has one.
    T(Option<(f64, f64)>),
    /// Wilson interval of a share of 0/1 values.
    Wilson,
}

/// Per level and episode: mean and 95 % interval of `column` across
/// participants, values multiplied by `scale`.
fn episode_series(rows: &Rows, column: &str, scale: f64, interval: Interval) -> Option<Vec<EpisodeSeries>> {
    let episodes = rows.table.numbers("episode")?;
    let values = rows.table.numbers(column)?;
    let mut per: Vec<Vec<(f64, f64)>> = vec![Vec::new(); rows.levels.len()];
    for i in 0..values.len() {
        if let (Some(k), Some(e), Some(v)) = (rows.level_index(i), episodes[i], values[i]) {
            per[k].push((e, v));
        }
    }
    let mut out = Vec::new();
    for (k, mut obs) in per.into_iter().enumerate() {
        if obs.is_empty() {
            continue;
        }
        obs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut points = Vec::new();
        let mut start = 0;
        while start < obs.len() {
            let e = obs[start].0;
            let end = obs[start..].iter().position(|o| o.0 != e).map(|p| start + p).unwrap_or(obs.len());
            let vals: Vec<f64> = obs[start..end].iter().map(|o| o.1).collect();
            let point = match interval {
                Interval::Wilson => {
                    let p = descriptive::mean_unchecked(&vals);
                    let (lo, hi) = wilson(p, vals.len());
                    EpisodePoint { episode: e, mean: p * scale, ci_low: lo * scale, ci_high: hi * scale }
                }
                Interval::T(range) => {
                    let clip = |v: f64| range.map(|(lo, hi)| v.clamp(lo, hi)).unwrap_or(v);
                    match descriptive::describe(&vals, 0.95) {
                        Ok(d) => EpisodePoint {
                            episode: e,
                            mean: d.mean * scale,
                            ci_low: clip(d.ci_low) * scale,
                            ci_high: clip(d.ci_high) * scale,
                        },
                        Err(_) => EpisodePoint {
                            episode: e,
                            mean: vals[0] * scale,
                            ci_low: vals[0] * scale,
                            ci_high: vals[0] * scale,
                        },
                    }
                }
            };
            points.push(point);
            start = end;
        }
        out.push(EpisodeSeries { label: rows.levels[k].clone(), points });
    }
    Some(out)
}

/// Metrics over episodes: every numeric column of
/// `data/episode_metrics.csv`, and success rate and reward from
/// `data/episodes.csv`.
fn episode_figures(ctx: &mut Ctx, tables: &Tables) -> ReportResult<()> {
    let results = ctx.results;
    let mut specs: Vec<(&DataTable, String, MeasureLabel, f64)> = Vec::new();
    match &tables.episode_metrics {
        Some(t) => {
            let skip = [results.subject.as_str(), results.factor.as_str(), "episode", "order"];
            for c in t.columns() {
                if !skip.contains(&c.as_str()) && t.is_numeric(c) {
                    specs.push((t, c.clone(), ctx.measures.measure(c), 1.0));
                }
            }
        }
        None if ctx.expects(Expected::EpisodeMetrics) => {
            ctx.skip("Metrics over episodes", "the folder has no data/episode_metrics.csv")
        }
        None => {}
    }
    if let Some(t) = &tables.episodes {
        if t.has("success") {
            let l = MeasureLabel {
                short: "Success rate".into(),
                unit: "% of participants".into(),
                scale: Some((0.0, 100.0)),
                anchors: String::new(),
            };
            specs.push((t, "success".into(), l, 100.0));
        }
        if t.has("reward") {
            let l = MeasureLabel {
                short: "Reward".into(),
                unit: "points per episode".into(),
                scale: None,
                anchors: String::new(),
            };
            specs.push((t, "reward".into(), l, 1.0));
        }
    } else if ctx.expects(Expected::EpisodeOutcomes) {
        ctx.skip("Success rate and reward over episodes", "the folder has no data/episodes.csv");
    }
    for (table, column, label, scale) in specs {
        let title = format!("{} over episodes", label.short);
        if !table.has("episode") {
            ctx.skip(&title, format!("{} has no 'episode' column", table.file));
            continue;
        }
        let rows = match Rows::new(table, results) {
            Ok(r) => r,
            Err(why) => {
                ctx.skip(&title, why);
                continue;
            }
        };
        let binary = rows.table.numbers(&column).is_some_and(|v| v.iter().flatten().all(|&x| x == 0.0 || x == 1.0));
        let interval =
            if binary { Interval::Wilson } else { Interval::T(label.scale.map(|(lo, hi)| (lo / scale, hi / scale))) };
        let Some(series) = episode_series(&rows, &column, scale, interval) else { continue };
        let what = match interval {
            Interval::Wilson => "share with its 95 % Wilson score interval (ribbon)".to_string(),
            Interval::T(Some((lo, hi))) => format!(
                "mean with its 95 % t-confidence interval (ribbon, clipped to the scale's range {}–{})",
                fmt_num(lo * scale),
                fmt_num(hi * scale)
            ),
            Interval::T(None) => "mean with its 95 % t-confidence interval (ribbon)".to_string(),
        };
        let caption = format!(
            "{} per episode and {} across participants (n = {}): {what}. Episodes are numbered from 0 as in {}.{}",
            with_unit(&label),
            ctx.factor.to_lowercase(),
            rows.subjects(),
            table.file,
            ctx.paper(&format!("episodes:{column}"))
        );
        let fig = EpisodePlot { labels: Labels::new(&title, "Episode", label.axis()), series };
        ctx.emit(&format!("episodes_{column}"), &title, caption, move |p, s| episode_plot(p, s, &fig))?;
    }
    Ok(())
}

/// Entropy against Q-gap, one point per run (means over its episodes).
fn entropy_qgap(ctx: &mut Ctx, tables: &Tables) -> ReportResult<()> {
    let title = "Policy entropy vs Q-gap";
    let Some(table) = &tables.episode_metrics else { return Ok(()) };
    let rows = match Rows::new(table, ctx.results) {
        Ok(r) => r,
        Err(why) => {
            ctx.skip(title, why);
            return Ok(());
        }
    };
    let (Some(ent), Some(gap)) = (rows.per_run("entropy"), rows.per_run("qgap")) else {
        if ctx.expects(Expected::EntropyQgap) {
            ctx.skip(title, "data/episode_metrics.csv lacks 'entropy' or 'qgap'");
        }
        return Ok(());
    };
    let mut pairs = Vec::new();
    for (key, e) in &ent {
        if let Some(g) = gap.get(key) {
            if !e.is_empty() && !g.is_empty() {
                pairs.push((key.0, descriptive::mean_unchecked(g), descriptive::mean_unchecked(e)));
            }
        }
    }
    let xs: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    let ys: Vec<f64> = pairs.iter().map(|p| p.2).collect();
    let mut annotation = match correlation::pearson(&xs, &ys, 0.95) {
        Ok(p) => {
            let ci = match (p.ci_low, p.ci_high) {
                (Some(lo), Some(hi)) => format!(" [{}, {}]", fmt_fixed(lo, 2), fmt_fixed(hi, 2)),
                _ => String::new(),
            };
            format!("Pearson r = {}{ci}, {}", fmt_fixed(p.r, 2), apa_p(p.p))
        }
        Err(_) => String::new(),
    };
    if let Ok(s) = correlation::spearman(&xs, &ys) {
        annotation.push_str(&format!("\nSpearman ρ = {}, {}", fmt_fixed(s.rho, 2), apa_p(s.p)));
    }
    annotation.push_str(&format!("\nn = {}", pairs.len()));
    let (band, fit_note) = band_for(&pairs);
    let shown = scatter_subsample_caption(&pairs, rows.levels.len());
    let caption = format!(
        "Mean policy entropy against mean Q-gap, one point per run (participant × {}, means over the run's episodes from data/episode_metrics.csv), coloured by {}.{shown} Dashed line: least-squares fit; shaded: its 95 % confidence band. {}.{fit_note}{}",
        ctx.factor.to_lowercase(),
        ctx.factor.to_lowercase(),
        annotation.replace('\n', "; "),
        ctx.paper("entropy_qgap")
    );
    let fig = ScatterPlot {
        labels: Labels::new(title, ctx.measures.measure("avg_qgap").axis(), ctx.measures.measure("avg_entropy").axis()),
        points: pairs.iter().map(|&(k, x, y)| ScatterPoint { condition: rows.levels[k].clone(), x, y }).collect(),
        band,
        annotation,
        fit_label: "Least-squares fit, 95 % CI".into(),
    };
    ctx.emit("scatter_entropy_qgap", title, caption, move |p, s| scatter_plot(p, s, &fig))
}

/// Interaction-pattern counts per analysed level, from the
/// `interaction_pattern` records.
fn patterns(ctx: &mut Ctx) -> ReportResult<()> {
    let results = ctx.results;
    let title = format!("Interaction patterns per {}", ctx.factor.to_lowercase());
    let records: Vec<PatternRecord> = results.read().collect();
    if records.is_empty() {
        if ctx.expects(Expected::Patterns) {
            ctx.skip(&title, "results.json has no interaction_pattern records");
        }
        return Ok(());
    }
    // the counts by (level, pattern) in one pass: there may be many of both
    let mut codes: Vec<String> = Vec::new();
    let mut seen: std::collections::HashSet<&str> = std::collections::HashSet::new();
    let mut sums: std::collections::HashMap<(&str, &str), f64> = std::collections::HashMap::new();
    for r in &records {
        let c = r.pattern.as_str();
        if seen.insert(c) {
            codes.push(c.to_string());
        }
        *sums.entry((r.level.as_str(), c)).or_insert(0.0) += r.count as f64;
    }
    let mut series = Vec::new();
    for level in &results.levels {
        let counts: Vec<f64> =
            codes.iter().map(|c| sums.get(&(level.as_str(), c.as_str())).copied().unwrap_or(0.0)).collect();
        series.push(Series::new(level.clone(), counts));
    }
    let extra = results.extra_levels();
    let left_out = if extra.is_empty() {
        String::new()
    } else {
        format!(" Levels outside the comparison ({}) are in the table of counts, not in the chart.", extra.join(", "))
    };
    let caption = format!(
        "How often each interaction pattern occurred with each {} ({}), counted over all episodes of all participants.{left_out}{}",
        ctx.factor.to_lowercase(),
        ctx.level_list(),
        ctx.paper("patterns")
    );
    let fig = PatternCounts {
        labels: Labels::new(&title, "Occurrences (count)", ""),
        patterns: codes.iter().map(|c| labels::pattern(c)).collect(),
        series,
    };
    let rows = codes.len() * results.levels.len();
    let height = (FigureStyle::MIN_HEIGHT as usize).max(260 + rows * 30).min(FigureStyle::MAX_SIDE as usize) as u32;
    let style = ctx.style.clone().with_size(FigureStyle::MIN_WIDTH, height)?;
    ctx.emit_with("interaction_patterns", &title, caption, &style, move |p, s| pattern_counts(p, s, &fig))
}

/// Distribution of the feedback per condition (`data/attempts.csv`,
/// `reward` per attempt): share of attempts at each feedback value.
fn attempt_rewards(ctx: &mut Ctx, tables: &Tables) -> ReportResult<()> {
    let title = format!("Feedback per {}", ctx.factor.to_lowercase());
    let Some(table) = &tables.attempts else {
        if ctx.expects(Expected::Feedback) {
            ctx.skip(&title, "the folder has no data/attempts.csv");
        }
        return Ok(());
    };
    let rows = match Rows::new(table, ctx.results) {
        Ok(r) => r,
        Err(why) => {
            ctx.skip(&title, why);
            return Ok(());
        }
    };
    let Some(groups) = rows.by_level("reward") else {
        ctx.skip(&title, "data/attempts.csv has no 'reward' column");
        return Ok(());
    };
    let mut values: Vec<f64> = groups.iter().flat_map(|g| g.1.iter().copied()).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    let means: Vec<String> = groups
        .iter()
        .map(|(l, v)| format!("{l}: M = {} over {} attempts", fmt_fixed(descriptive::mean_unchecked(v), 2), v.len()))
        .collect();
    let caption_tail = format!("{}.{}", means.join(", "), ctx.paper("reward"));
    if values.iter().all(|v| v.fract() == 0.0) && values.len() <= 11 {
        let series = groups
            .iter()
            .map(|(l, v)| {
                Series::new(
                    l.clone(),
                    values
                        .iter()
                        .map(|x| 100.0 * v.iter().filter(|y| *y == x).count() as f64 / v.len() as f64)
                        .collect(),
                )
            })
            .collect();
        let caption = format!(
            "Share of the robot's attempts that received each feedback value, per {} (feedback scale −3 … 3; each condition's bars add up to 100 %). {caption_tail}",
            ctx.factor.to_lowercase()
        );
        let fig = ShareBars {
            labels: Labels::new(&title, "Feedback given to the attempt", "Share of attempts (%)"),
            categories: values.iter().map(|v| fmt_fixed(*v, 0)).collect(),
            series,
        };
        ctx.emit("feedback_per_condition", &title, caption, move |p, s| share_bars(p, s, &fig))
    } else {
        let shown = box_subsample_caption(groups.iter().map(|g| g.1.len()));
        let caption = format!(
            "Feedback per attempt and {}; boxes as in the box plots above, points one per attempt.{shown} {caption_tail}",
            ctx.factor.to_lowercase()
        );
        let fig = BoxPlot {
            labels: Labels::new(&title, &ctx.factor, "Feedback per attempt"),
            series: groups.into_iter().map(|(l, v)| Series::new(l, v)).collect(),
            profiles: false,
        };
        ctx.emit("feedback_per_condition", &title, caption, move |p, s| box_plot(p, s, &fig))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stems_are_safe() {
        assert_eq!(file_stem("box_Avg Entropy/../x"), "box_avg_entropy_x");
        assert_eq!(file_stem("***"), "figure");
        let long = format!("box_{}", "y".repeat(300));
        let stem = file_stem(&long);
        assert!(stem.len() <= MAX_STEM && stem.starts_with("box_yyy"), "{stem}");
        assert_ne!(stem, file_stem(&format!("{long}z")));
    }

    #[test]
    fn decimals_follow_magnitude() {
        assert_eq!(decimals_for(12.3), 2);
        assert_eq!(decimals_for(0.5), 3);
        assert_eq!(decimals_for(0.0031), 5);
        assert_eq!(decimals_for(f64::NAN), 2);
    }

    #[test]
    fn only_plain_relative_paths_are_inside() {
        assert!(is_inside("data/runs.csv"));
        assert!(!is_inside("../runs.csv"));
        assert!(!is_inside("/etc/passwd"));
    }

    #[test]
    fn coincident_points_are_spread_within_bounds() {
        let levels = ["a".to_string()];
        let pairs: Vec<Pair> = (0..20).map(|i| (0, (i % 3) as f64, 1.0)).collect();
        let (points, note) = spread_coincident(&pairs, &levels);
        assert!(!note.is_empty());
        for (p, q) in points.iter().zip(&pairs) {
            assert!((p.x - q.1).abs() <= 0.015 * 2.0 + 1e-12 && (p.y - q.2).abs() <= 0.015 + 1e-12);
        }
        let distinct: Vec<Pair> = (0..5).map(|i| (0, i as f64, i as f64)).collect();
        let (points, note) = spread_coincident(&distinct, &levels);
        assert!(note.is_empty());
        assert!(points.iter().zip(&distinct).all(|(p, q)| p.x == q.1 && p.y == q.2));
    }

    #[test]
    fn decapitalising_keeps_abbreviations() {
        assert_eq!(decap("Stability"), "stability");
        assert_eq!(decap("Q-gap"), "Q-gap");
    }

    #[test]
    fn binary_detection() {
        assert!(is_binary(&[("a".into(), vec![0.0, 1.0])]));
        assert!(!is_binary(&[("a".into(), vec![0.0, 0.5])]));
    }
}
