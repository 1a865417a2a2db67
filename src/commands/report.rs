//! `study report DIR`: renders the figures, `report.md` and `index.html` of
//! an existing report folder again from the folder's own files
//! (`results.json`, `data/*.csv`), without simulating or analysing again.
//!
//! The folder is replaced as a whole: the files are copied into a staging
//! folder, rendered there and renamed into place, so an error leaves the
//! folder exactly as it was.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{StudyError, StudyResult};
use crate::report::output_dir::MARKER;
use crate::report::render::{self, results::Results, RenderedReport, FIGURES_DIR, HTML_FILE, MARKDOWN_FILE};
use crate::report::StagedDir;

/// What `study report` produced.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// The report folder.
    pub dir: PathBuf,
    /// The figures and report files written (paths inside `dir`).
    pub rendered: RenderedReport,
    /// The summary to print.
    pub summary: String,
}

/// Renders the report folder `dir` again.
///
/// Errors (all with exit code 2, the folder untouched): `dir` does not
/// exist, is not a folder, was not written by `study` (no marker file) or
/// has no readable `results.json`; `results.json` is not valid JSON or
/// lacks a required field; a file cannot be written.
pub fn report(dir: &Path) -> StudyResult<ReportOutcome> {
    if !dir.exists() {
        return Err(StudyError::Usage(format!("{}: no such folder", dir.display())));
    }
    if !dir.is_dir() {
        return Err(StudyError::Usage(format!(
            "{} is not a folder; give a report folder written by study run or study analyze",
            dir.display()
        )));
    }
    if !dir.join(MARKER).is_file() {
        return Err(StudyError::Usage(format!(
            "{} is not a report folder written by study (it has no {MARKER} file); give a folder written by study run or study analyze",
            dir.display()
        )));
    }
    // check results.json before anything is copied
    Results::load(dir)?;
    let destination = folder_path(dir)?;
    let staged = StagedDir::new(&destination, false)?;
    let rendered = staged.fill(|dir| {
        copy_inputs(&destination, dir)?;
        render::render_report(dir)
    })?;
    let out = staged.commit()?;
    let rendered = RenderedReport { markdown: out.join(MARKDOWN_FILE), html: out.join(HTML_FILE), ..rendered };
    let mut summary = format!(
        "Rendered {} figure(s), {MARKDOWN_FILE} and {HTML_FILE} in {}\n",
        rendered.figures.len(),
        out.display()
    );
    for s in &rendered.skipped {
        summary.push_str(&format!("  - {s}\n"));
    }
    Ok(ReportOutcome { dir: out, rendered, summary })
}

/// `dir` with a final name component (`.` and `..` resolved), as the
/// staging folder needs one.
fn folder_path(dir: &Path) -> StudyResult<PathBuf> {
    let plain = matches!(dir.components().next_back(), Some(std::path::Component::Normal(_)));
    if plain {
        Ok(dir.to_path_buf())
    } else {
        fs::canonicalize(dir).map_err(|e| StudyError::io(dir, e))
    }
}

/// Copies the folder's files into `to`, except what rendering replaces
/// (`figures/`, the two reports) and hidden files (the marker is already
/// there).
fn copy_inputs(from: &Path, to: &Path) -> StudyResult<()> {
    for entry in fs::read_dir(from).map_err(|e| StudyError::io(from, e))? {
        let entry = entry.map_err(|e| StudyError::io(from, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') || name == FIGURES_DIR || name == MARKDOWN_FILE || name == HTML_FILE {
            continue;
        }
        copy_tree(&entry.path(), &to.join(&name))?;
    }
    Ok(())
}

fn copy_tree(from: &Path, to: &Path) -> StudyResult<()> {
    if from.is_dir() {
        fs::create_dir_all(to).map_err(|e| StudyError::io(to, e))?;
        for entry in fs::read_dir(from).map_err(|e| StudyError::io(from, e))? {
            let entry = entry.map_err(|e| StudyError::io(from, e))?;
            copy_tree(&entry.path(), &to.join(entry.file_name()))?;
        }
        Ok(())
    } else {
        fs::copy(from, to).map(|_| ()).map_err(|e| StudyError::io(from, e))
    }
}
