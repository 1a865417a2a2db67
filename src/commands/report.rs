//! `study report DIR`: renders the figures, `report.md` and `index.html` of
//! an existing report folder again from the folder's own files
//! (`results.json`, `data/*.csv`), without simulating or analysing again.
//!
//! The folder is replaced as a whole: the files `study` wrote there (but
//! the rendered ones) are copied into a staging folder, rendered there and
//! swapped into place, so an error leaves the folder exactly as it was.
//! Everything runs under the folder's lock ([`FolderLock`]), so a run that
//! finishes meanwhile swaps its report in before or after, never between:
//! the folder is never an older report nor a mix of two. Entries `study` did
//! not write are carried over untouched; nothing in the folder is followed
//! (links) or opened unless it is a regular file `study` wrote.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{StudyError, StudyResult};
use crate::report::ownership::{copy_own_file, FolderLock, Manifest, MARKER};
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
    let destination = folder_path(dir)?;
    let lock = FolderLock::acquire(&destination)?;
    let Some(manifest) = Manifest::read(&destination)? else {
        return Err(StudyError::Usage(format!(
            "{} is not a report folder written by study (it has no {MARKER} file); give a folder written by study run or study analyze",
            dir.display()
        )));
    };
    let staged = StagedDir::new(&destination, false)?;
    let rendered = staged.fill(|dir| -> StudyResult<_> {
        copy_inputs(&destination, dir, &manifest)?;
        // checked before anything is drawn
        Results::load(dir)?;
        Ok(render::render_report(dir, &crate::models::registry::reports())?)
    })?;
    let out = staged.commit_locked(lock)?;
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

/// Copies the files `study` wrote in the folder `from` into `to`, except
/// what rendering replaces (`figures/`, the two reports) and the marker:
/// regular files only, opened without following links or blocking
/// ([`copy_own_file`]); any other entry in their place is an error.
fn copy_inputs(from: &Path, to: &Path, manifest: &Manifest) -> StudyResult<()> {
    for rel in manifest.own_files(from)? {
        let derived = rel.starts_with(FIGURES_DIR) || rel == Path::new(MARKDOWN_FILE) || rel == Path::new(HTML_FILE);
        if derived {
            continue;
        }
        let target = to.join(&rel);
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(|e| StudyError::io(parent, e))?;
        }
        copy_own_file(&from.join(&rel), &target)?;
    }
    Ok(())
}
