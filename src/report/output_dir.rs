//! Output folders that appear whole or not at all.
//!
//! A run writes into a hidden staging folder beside the destination and
//! renames it into place at the end, so a failed or interrupted run never
//! leaves a half-written report and never destroys the previous one. A folder
//! that exists and was not written by `study` (it lacks the marker file) is
//! not replaced unless the user forces it.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{StudyError, StudyResult};

/// The file that marks a folder as a report written by `study`.
pub const MARKER: &str = ".study-report";

/// A staging folder that becomes `destination` on [`StagedDir::commit`] and is
/// removed if dropped uncommitted.
pub struct StagedDir {
    staging: PathBuf,
    destination: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Prepares a staging folder for `destination`. Fails at once if
    /// `destination` exists, is not a previous report and `force` is off.
    pub fn new(destination: &Path, force: bool) -> StudyResult<StagedDir> {
        if destination.exists() && !force && !destination.join(MARKER).is_file() {
            return Err(StudyError::Usage(format!(
                "{} exists and is not a report written by study; choose another --out or pass --force to replace it",
                destination.display()
            )));
        }
        let parent = match destination.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&parent).map_err(|e| StudyError::io(&parent, e))?;
        let name = destination
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| StudyError::Usage(format!("{} is not a folder name", destination.display())))?;
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(|e| StudyError::io(&staging, e))?;
        }
        fs::create_dir_all(&staging).map_err(|e| StudyError::io(&staging, e))?;
        fs::write(staging.join(MARKER), "written by study\n").map_err(|e| StudyError::io(&staging, e))?;
        Ok(StagedDir { staging, destination: destination.to_path_buf(), committed: false })
    }

    /// Where to write the report's files now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The final location.
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// Moves the finished report into place, replacing the previous one.
    pub fn commit(mut self) -> StudyResult<PathBuf> {
        let previous = self.staging.with_extension("previous");
        if self.destination.exists() {
            fs::rename(&self.destination, &previous).map_err(|e| StudyError::io(&self.destination, e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.destination) {
            // Put the previous report back so nothing is lost.
            let _ = fs::rename(&previous, &self.destination);
            return Err(StudyError::io(&self.destination, e));
        }
        self.committed = true;
        if previous.exists() {
            fs::remove_dir_all(&previous).map_err(|e| StudyError::io(&previous, e))?;
        }
        Ok(self.destination.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
