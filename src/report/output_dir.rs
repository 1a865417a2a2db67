//! Output folders that appear whole or not at all.
//!
//! A run writes into a hidden staging folder beside the destination,
//! `.NAME.partial-PID`, and renames it into place at the end, so a failed or
//! interrupted run (an error, a full disk, Ctrl-C, a kill) never leaves a
//! half-written report at the destination and never destroys the previous
//! one. Replacing a previous report takes two renames: the old report moves
//! aside to `.NAME.previous-PID`, the new one moves in, the old one is
//! deleted.
//!
//! A process killed before it could tidy up leaves its staging folder (and,
//! if killed between the two renames, the previous report aside). The next
//! run for the same destination cleans up after runs whose process is gone:
//! it deletes their staging folders and, when the destination is missing,
//! puts the previous report back first. Folders of runs still alive are left
//! alone.
//!
//! A folder that exists and was not written by `study` (it lacks the marker
//! file) is not replaced unless the user forces it.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{StudyError, StudyResult};

/// The file that marks a folder as a report written by `study`.
pub const MARKER: &str = ".study-report";

/// Name part between `.NAME` and the process id of a staging folder.
const PARTIAL: &str = ".partial-";
/// Name part between `.NAME` and the process id of a previous report moved aside.
const PREVIOUS: &str = ".previous-";

/// A staging folder that becomes `destination` on [`StagedDir::commit`] and is
/// removed if dropped uncommitted.
pub struct StagedDir {
    staging: PathBuf,
    destination: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Prepares a staging folder for `destination`, after cleaning up what
    /// killed runs for the same destination left behind. Fails at once if
    /// `destination` exists, is not a previous report and `force` is off.
    pub fn new(destination: &Path, force: bool) -> StudyResult<StagedDir> {
        let name = destination
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| StudyError::Usage(format!("{} is not a folder name", destination.display())))?;
        let parent = parent_of(destination);
        if parent.is_dir() {
            recover(&parent, &name, destination)?;
        }
        let exists = destination.symlink_metadata().is_ok();
        if exists && !force && !is_report(destination) {
            return Err(StudyError::Usage(format!(
                "{} exists and is not a report written by study; choose another --out or pass --force to replace it",
                destination.display()
            )));
        }
        fs::create_dir_all(&parent).map_err(|e| StudyError::io(&parent, e))?;
        let staging = parent.join(format!(".{name}{PARTIAL}{}", std::process::id()));
        if staging.symlink_metadata().is_ok() {
            remove_any(&staging).map_err(|e| StudyError::io(&staging, e))?;
        }
        fs::create_dir(&staging).map_err(|e| StudyError::io(&staging, e))?;
        let staged = StagedDir { staging, destination: destination.to_path_buf(), committed: false };
        fs::write(staged.staging.join(MARKER), "written by study\n").map_err(|e| StudyError::io(&staged.staging, e))?;
        Ok(staged)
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
    /// On failure the previous report is put back.
    pub fn commit(mut self) -> StudyResult<PathBuf> {
        let name = self.destination.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let previous = parent_of(&self.destination).join(format!(".{name}{PREVIOUS}{}", std::process::id()));
        if previous.symlink_metadata().is_ok() {
            remove_any(&previous).map_err(|e| StudyError::io(&previous, e))?;
        }
        let had_previous = self.destination.symlink_metadata().is_ok();
        if had_previous {
            fs::rename(&self.destination, &previous).map_err(|e| StudyError::io(&self.destination, e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.destination) {
            // Put the previous report back so nothing is lost.
            if had_previous {
                let _ = fs::rename(&previous, &self.destination);
            }
            return Err(StudyError::io(&self.destination, e));
        }
        self.committed = true;
        if had_previous {
            // The new report is in place; a previous one that cannot be
            // deleted now is deleted by the next run for this destination.
            let _ = remove_any(&previous);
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

/// The folder `destination` is in (`.` for a bare name).
fn parent_of(destination: &Path) -> PathBuf {
    match destination.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Whether `path` is a folder carrying the marker of a report.
fn is_report(path: &Path) -> bool {
    path.join(MARKER).is_file()
}

/// Deletes a file, a symbolic link or a folder with its contents.
fn remove_any(path: &Path) -> std::io::Result<()> {
    match path.symlink_metadata() {
        Ok(meta) if meta.is_dir() => fs::remove_dir_all(path),
        Ok(_) => fs::remove_file(path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// Whether process `pid` may still be running. Where that cannot be told
/// (no `/proc`), every process counts as running, so nothing is deleted.
fn maybe_running(pid: u32) -> bool {
    if pid == std::process::id() {
        // This process has not staged anything for the destination yet: a
        // folder with its id is from an earlier process with the same id.
        return false;
    }
    let proc_fs = Path::new("/proc/self");
    !proc_fs.exists() || Path::new("/proc").join(pid.to_string()).exists()
}

/// A leftover of an earlier run for destination `name`.
#[derive(Debug, PartialEq, Eq)]
enum Leftover {
    /// A staging folder.
    Partial(u32),
    /// A previous report moved aside.
    Previous(u32),
}

/// Classifies the entry `file_name` of the destination's folder.
fn leftover(file_name: &str, name: &str) -> Option<Leftover> {
    let rest = file_name.strip_prefix('.')?.strip_prefix(name)?;
    let pid = |digits: &str| digits.parse::<u32>().ok().filter(|_| digits.bytes().all(|b| b.is_ascii_digit()));
    if let Some(digits) = rest.strip_prefix(PARTIAL) {
        return pid(digits).map(Leftover::Partial);
    }
    if let Some(digits) = rest.strip_prefix(PREVIOUS) {
        return pid(digits).map(Leftover::Previous);
    }
    None
}

/// Cleans up after killed runs for `destination` (called `name`) in
/// `parent`: puts a previous report moved aside back when the destination is
/// missing, deletes the other leftovers. Only folders carrying the report
/// marker (or empty ones: a staging folder killed before its first write)
/// are touched.
fn recover(parent: &Path, name: &str, destination: &Path) -> StudyResult<()> {
    let entries = fs::read_dir(parent).map_err(|e| StudyError::io(parent, e))?;
    let mut found: Vec<(PathBuf, Leftover)> = Vec::new();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(kind) = file_name.to_str().and_then(|f| leftover(f, name)) else { continue };
        let path = entry.path();
        let pid = match kind {
            Leftover::Partial(p) | Leftover::Previous(p) => p,
        };
        let ours = path.is_dir()
            && (is_report(&path) || fs::read_dir(&path).map(|mut d| d.next().is_none()).unwrap_or(false));
        if ours && !maybe_running(pid) {
            found.push((path, kind));
        }
    }
    // Previous reports first: one of them goes back if the destination is gone.
    found.sort_by_key(|(_, kind)| matches!(kind, Leftover::Partial(_)));
    for (path, kind) in found {
        if matches!(kind, Leftover::Previous(_)) && destination.symlink_metadata().is_err() {
            fs::rename(&path, destination).map_err(|e| StudyError::io(&path, e))?;
            continue;
        }
        remove_any(&path).map_err(|e| StudyError::io(&path, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leftover_names() {
        assert_eq!(leftover(".out.partial-123", "out"), Some(Leftover::Partial(123)));
        assert_eq!(leftover(".out.previous-9", "out"), Some(Leftover::Previous(9)));
        assert_eq!(leftover(".out.partial-12x", "out"), None);
        assert_eq!(leftover(".out.partial-+1", "out"), None);
        assert_eq!(leftover(".outer.partial-1", "out"), None);
        assert_eq!(leftover("out.partial-1", "out"), None);
    }
}
