//! The rendered report of a run: every figure as PNG (`figures/*.png`), and
//! the report as Markdown (`report.md`) and as one self-contained HTML file
//! (`index.html`).
//!
//! The renderer reads only the report folder's own files: `results.json`
//! (as [`serde_json::Value`]) and the tidy tables under `data/`. So a folder
//! written by `study run` or `study analyze` can be rendered again at any
//! time (`study report DIR`) without simulating or analysing again, and the
//! same files always give the same bytes. The commands that write a folder
//! hand the renderer the tables they hold in memory ([`InMemory`]) instead
//! of letting it read their files back, which gives the same bytes too.
//!
//! - [`results`]: reading and checking `results.json`;
//! - [`data`]: the CSV tables, read tolerantly;
//! - [`labels`]: names and units of measures (as the run's model declares
//!   them), levels and patterns;
//! - [`model`]: what a study model tells the report (plain data: the figures
//!   its runs should have, its paper's figure numbers, its data files);
//! - [`figures`]: which figures a run gets, drawn with [`crate::report::plots`];
//! - [`sections`]: the report's content as a [`document::Document`];
//! - [`markdown`], [`html`]: the document written as Markdown and as HTML.

pub(crate) mod data;
pub(crate) mod document;
mod factorial_figures;
pub(crate) mod figures;
pub(crate) mod html;
pub(crate) mod labels;
pub(crate) mod markdown;
pub(crate) mod model;
pub(crate) mod results;
pub(crate) mod sections;

use std::path::{Path, PathBuf};

use crate::report::error::{ReportError, ReportResult};
use crate::shared::atomic_file::write_atomic;
pub use data::InMemory;
pub use figures::{RenderedFigure, FIGURES_DIR};
pub use labels::{Measure, MeasureLabel, Measures};
pub use model::{Expected, ModelReport, ModelReports};

/// File name of the Markdown report inside a report folder.
pub const MARKDOWN_FILE: &str = "report.md";
/// File name of the HTML report inside a report folder.
pub const HTML_FILE: &str = "index.html";

/// What [`render_report`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedReport {
    /// The figures, in report order.
    pub figures: Vec<RenderedFigure>,
    /// Figures that could not be drawn, one sentence each saying why.
    pub skipped: Vec<String>,
    /// Path of `report.md`.
    pub markdown: PathBuf,
    /// Path of `index.html`.
    pub html: PathBuf,
}

/// Renders the report of the folder `dir` from its `results.json` and
/// `data/*.csv`: writes `dir/figures/*.png` (removing figures of an earlier
/// rendering that are no longer drawn), `dir/report.md` and `dir/index.html`.
///
/// Errors: `dir/results.json` missing (usage error: not a report folder),
/// not JSON or lacking a required field (data error), or a file that cannot
/// be written. A figure whose data are missing is skipped and listed in the
/// report instead. `models` are the study models a run may name
/// ([`ModelReport`]; the run's own one is picked by its name).
pub fn render_report(dir: &Path, models: ModelReports<'_>) -> ReportResult<RenderedReport> {
    render_with(dir, &InMemory::new(), models)
}

/// [`render_report`], taking the tables held in `memory` from there instead
/// of reading their files.
fn render_with(dir: &Path, memory: &InMemory, models: ModelReports<'_>) -> ReportResult<RenderedReport> {
    render_choosing(dir, memory, models, true)
}

/// [`render_with`], drawing the figures only when `draw` is set (`study
/// analyze --no-figures` writes the reports without them).
fn render_choosing(
    dir: &Path,
    memory: &InMemory,
    models: ModelReports<'_>,
    draw: bool,
) -> ReportResult<RenderedReport> {
    let results = results::Results::load(dir)?;
    let model = model::run_model(&results, models);
    let figures = if draw {
        figures::draw_figures(dir, &results, memory, model)?
    } else {
        figures::FigureSet { figures: Vec::new(), skipped: vec!["Figures: not drawn (--no-figures).".into()] }
    };
    remove_stale_figures(dir, &figures.figures)?;
    let markdown = dir.join(MARKDOWN_FILE);
    let html = dir.join(HTML_FILE);
    // the report files are listed too; they exist once this function returns
    let files = folder_files(dir, models);
    let measures = Measures::of(model);
    let mut doc = sections::build(&results, &figures, &files, measures);
    write_atomic(&markdown, markdown::to_markdown(&doc).as_bytes()).map_err(|e| ReportError::io(&markdown, e))?;
    // index.html is self-contained, the figures embedded, unless they are
    // too large for a browser to open comfortably: then it links them
    let figure_bytes: u64 =
        figures.figures.iter().filter_map(|f| std::fs::metadata(dir.join(&f.file)).ok()).map(|m| m.len()).sum();
    let text = if figure_bytes <= EMBED_LIMIT {
        let read = |file: &str| std::fs::read(dir.join(file)).ok();
        html::to_html_embedding(&doc, &read)
    } else {
        let note = format!(
            "The {} figures ({:.0} MB) are linked from {FIGURES_DIR}/, not embedded (above {} MB a page is slow to \
             open): keep this file in its folder.",
            figures.figures.len(),
            figure_bytes as f64 / 1e6,
            EMBED_LIMIT / 1_000_000
        );
        let at = doc.blocks.iter().position(|b| matches!(b, document::Block::Heading { .. })).map_or(0, |i| i + 1);
        doc.blocks.insert(at, document::Block::Paragraph(note));
        html::to_html(&doc)
    };
    write_atomic(&html, text.as_bytes()).map_err(|e| ReportError::io(&html, e))?;
    Ok(RenderedReport { figures: figures.figures, skipped: figures.skipped, markdown, html })
}

/// The most bytes of figures `index.html` embeds (as Base64, a third more).
const EMBED_LIMIT: u64 = 25_000_000;

/// [`render_report`] for the commands that write a report: called on the
/// staging folder before it is committed, so figures and reports appear
/// together with the results or not at all. `memory` holds the tables the
/// command has in memory (the same bytes result as from the files).
pub fn render_into(dir: &Path, memory: &InMemory, models: ModelReports<'_>) -> ReportResult<()> {
    render_with(dir, memory, models).map(|_| ())
}

/// [`render_into`] without figures: `report.md` and `index.html` only.
pub fn render_into_without_figures(dir: &Path, models: ModelReports<'_>) -> ReportResult<()> {
    render_choosing(dir, &InMemory::new(), models, false).map(|_| ())
}

/// Removes PNG files in `dir/figures/` that this rendering did not write.
fn remove_stale_figures(dir: &Path, figures: &[RenderedFigure]) -> ReportResult<()> {
    let folder = dir.join(FIGURES_DIR);
    let entries = match std::fs::read_dir(&folder) {
        Ok(e) => e,
        Err(_) => return Ok(()),
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let rel = format!("{FIGURES_DIR}/{name}");
        if name.ends_with(".png") && !figures.iter().any(|f| f.file == rel) {
            std::fs::remove_file(entry.path()).map_err(|e| ReportError::io(entry.path(), e))?;
        }
    }
    Ok(())
}

/// The folder's result and data files with a description each, in a fixed
/// order: results.json, the reports, then `data/` and `tables/` sorted by
/// name.
fn folder_files(dir: &Path, models: ModelReports<'_>) -> Vec<(String, String)> {
    let mut files = vec![
        ("results.json".to_string(), "every result with its statistics, machine-readable".to_string()),
        (MARKDOWN_FILE.to_string(), "this report as Markdown".to_string()),
        (HTML_FILE.to_string(), "this report as HTML".to_string()),
    ];
    for sub in ["data", "tables"] {
        let mut names: Vec<String> = std::fs::read_dir(dir.join(sub))
            .map(|rd| {
                rd.flatten()
                    .filter(|e| e.path().is_file())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.ends_with(".csv") && !n.starts_with('.'))
                    .collect()
            })
            .unwrap_or_default();
        names.sort();
        for n in names {
            let what = describe_file(sub, &n, models);
            files.push((format!("{sub}/{n}"), what));
        }
    }
    files
}

/// What a data or result table holds: a data file as the first of `models`
/// that writes it describes it.
fn describe_file(sub: &str, name: &str, models: ModelReports<'_>) -> String {
    if sub == "data" {
        if let Some(what) = models.iter().find_map(|m| m.data_file(name)) {
            return what.to_string();
        }
    }
    let known = match (sub, name) {
        ("data", "input.csv") => "the analysed data as given to study analyze",
        ("tables", "table3.csv") => "repeated-measures ANOVA in the layout of table III",
        ("tables", "rm_anova.csv") => "repeated-measures ANOVA with all corrections",
        ("tables", "tukey.csv") => "Tukey-adjusted pairwise comparisons",
        ("tables", "ttests.csv") => "t-tests",
        ("tables", "anova.csv") => "one-way ANOVA and Welch ANOVA",
        ("tables", "correlations.csv") => "correlations",
        ("tables", "descriptives.csv") => "descriptive statistics per level",
        ("tables", "reliability.csv") => "Cronbach's α",
        ("tables", "interaction_patterns.csv") => "interaction-pattern counts",
        ("tables", "factorial_anova.csv") => "factorial ANOVA: every effect with its sphericity corrections",
        ("tables", "emmeans.csv") => "estimated marginal means",
        ("tables", "emmeans_contrasts.csv") => "pairwise contrasts of the marginal means",
        ("data", _) => "data table",
        _ => "result table",
    };
    known.to_string()
}
