//! Output folders that appear whole or not at all.
//!
//! A run writes into a hidden staging folder beside the destination,
//! `.NAME.partial-PID`, and renames it into place at the end, so a failed or
//! interrupted run (an error, a full disk, Ctrl-C, a kill) never leaves a
//! half-written report at the destination and never destroys the previous
//! one. On Linux the new report replaces the previous one in one atomic
//! step, `renameat2(RENAME_EXCHANGE)`, which swaps the two folders (the
//! previous report then sits at the staging path and is deleted). Where
//! that call is not available (another system, an old kernel, a file system
//! without it), replacing takes two renames: the old report moves aside to
//! `.NAME.previous-PID`, the new one moves in, the old one is deleted.
//!
//! A process killed before it could tidy up leaves its staging folder (the
//! previous report, after an exchange; with two renames, if killed between
//! them, the previous report aside). The next run for the same destination
//! cleans up after runs whose process is gone: it deletes their staging
//! folders and, when the destination is missing, puts the previous report
//! back first. Folders of runs still alive are left alone.
//!
//! Errors while writing into the staging folder name the path the user
//! asked for ([`StagedDir::fill`], [`StagedDir::in_destination`]): a failed
//! write of `.out.partial-PID/results.json` is reported as one of
//! `out/results.json`.
//!
//! What may be replaced follows the ownership rule ([`crate::report::ownership`]):
//! the staging folder's marker lists the files written there; entries of
//! the previous report that `study` did not write are carried into the new
//! one before the swap, which happens under the folder's lock; a folder that
//! exists and was not written by `study` (it lacks the marker file) is not
//! replaced unless the user forces it, and never when it holds an input.

use std::fs;
use std::path::{Path, PathBuf};

use super::ownership::carry::carry;
use super::ownership::manifest::FRESH_MARKER;
use super::ownership::{Claim, FolderLock, Manifest};
use crate::data::error::DataError;
use crate::data::input_file::InputError;
use crate::report::error::{ReportError, ReportResult};

pub use super::ownership::MARKER;

/// Name part between `.NAME` and the process id of a staging folder.
const PARTIAL: &str = ".partial-";
/// Name part between `.NAME` and the process id of a previous report moved aside.
const PREVIOUS: &str = ".previous-";

/// An error whose paths and messages can name a report's destination
/// instead of its staging folder ([`StagedDir::in_destination`]).
pub trait Relocate {
    /// `self` with the staging folder of `staged` replaced by its destination.
    fn relocate(self, staged: &StagedDir) -> Self;
}

impl Relocate for DataError {
    fn relocate(self, staged: &StagedDir) -> Self {
        match self {
            DataError::Io { path, source } => DataError::Io { path: staged.moved_path(path), source },
            DataError::Input(e) => DataError::Input(InputError { path: staged.moved_path(e.path), ..e }),
            DataError::Data { path, message } => {
                DataError::Data { path: staged.moved_path(path), message: staged.moved_text(message) }
            }
            DataError::Invalid(message) => DataError::Invalid(staged.moved_text(message)),
        }
    }
}

impl Relocate for ReportError {
    fn relocate(self, staged: &StagedDir) -> Self {
        match self {
            ReportError::Data(e) => ReportError::Data(e.relocate(staged)),
            ReportError::Output(message) => ReportError::Output(staged.moved_text(message)),
            ReportError::Invalid(message) => ReportError::Invalid(staged.moved_text(message)),
            other => other,
        }
    }
}

/// A staging folder that becomes `destination` on [`StagedDir::commit`] and is
/// removed if dropped uncommitted.
pub struct StagedDir {
    staging: PathBuf,
    destination: PathBuf,
    committed: bool,
    force: bool,
    inputs: Vec<PathBuf>,
}

impl StagedDir {
    /// Prepares a staging folder for `destination`, after cleaning up what
    /// killed runs for the same destination left behind. Fails at once if
    /// `destination` exists, is not a previous report and `force` is off.
    pub fn new(destination: &Path, force: bool) -> ReportResult<StagedDir> {
        StagedDir::with_inputs(destination, force, &[])
    }

    /// [`StagedDir::new`] for a command that reads `inputs`: fails at once
    /// if the ownership rule forbids replacing `destination` ([`Claim::of`]).
    pub fn with_inputs(destination: &Path, force: bool, inputs: &[PathBuf]) -> ReportResult<StagedDir> {
        let name = destination.file_name().map(|n| n.to_string_lossy().into_owned()).ok_or_else(|| {
            ReportError::Invalid(format!(
                "{} names the working folder, a folder above it or the root, which study never replaces; \
                     give the report a folder of its own (e.g. reports/NAME)",
                destination.display()
            ))
        })?;
        let parent = parent_of(destination);
        if parent.is_dir() {
            recover(&parent, &name, destination)?;
        }
        Claim::of(destination, force, inputs)?;
        fs::create_dir_all(&parent).map_err(|e| ReportError::io(&parent, e))?;
        let staging = parent.join(format!(".{name}{PARTIAL}{}", std::process::id()));
        if staging.symlink_metadata().is_ok() {
            remove_any(&staging).map_err(|e| ReportError::io(&staging, e))?;
        }
        fs::create_dir(&staging).map_err(|e| ReportError::io(destination, e))?;
        let staged = StagedDir {
            staging,
            destination: destination.to_path_buf(),
            committed: false,
            force,
            inputs: inputs.to_vec(),
        };
        staged.fill(|dir| {
            let marker = dir.join(MARKER);
            fs::write(&marker, FRESH_MARKER).map_err(|e| ReportError::io(&marker, e))
        })?;
        Ok(staged)
    }

    /// Runs `write` on the staging folder; its errors name the destination
    /// instead of the staging folder ([`StagedDir::in_destination`]).
    pub fn fill<T, E: Relocate>(&self, write: impl FnOnce(&Path) -> Result<T, E>) -> Result<T, E> {
        write(&self.staging).map_err(|e| self.in_destination(e))
    }

    /// `error` with the staging folder replaced by the destination wherever
    /// it names it (the path of an I/O or data error, the text of a
    /// message): what is written there is written to the destination, as far
    /// as the user is concerned.
    pub fn in_destination<E: Relocate>(&self, error: E) -> E {
        error.relocate(self)
    }

    /// `path` with the staging folder replaced by the destination.
    pub fn moved_path(&self, path: PathBuf) -> PathBuf {
        match path.strip_prefix(&self.staging) {
            Ok(rest) if rest.as_os_str().is_empty() => self.destination.clone(),
            Ok(rest) => self.destination.join(rest),
            Err(_) => path,
        }
    }

    /// `message` with the staging folder replaced by the destination.
    pub fn moved_text(&self, message: String) -> String {
        message.replace(&self.staging.display().to_string(), &self.destination.display().to_string())
    }

    /// Where to write the report's files now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The final location.
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// Moves the finished report into place, replacing the previous one:
    /// atomically where the system can exchange two folders, else by two
    /// renames. On failure the previous report is kept or put back.
    pub fn commit(self) -> ReportResult<PathBuf> {
        self.commit_locked(None)
    }

    /// [`StagedDir::commit`] under `lock`, the destination's lock taken
    /// earlier (by `study report`, before it read the folder); without one
    /// the lock is taken here. Under the lock, the marker gets the list of
    /// the files written, the rule is applied again to the destination as
    /// it is now, and the entries of a previous report that `study` did not
    /// write are carried into the new one; then the two are swapped.
    pub fn commit_locked(mut self, lock: Option<FolderLock>) -> ReportResult<PathBuf> {
        self.fill(|dir| {
            let marker = dir.join(MARKER);
            fs::write(&marker, Manifest::of_folder(dir)?.text()).map_err(|e| ReportError::io(&marker, e))
        })?;
        let lock = match lock {
            Some(lock) if !lock.holds(&self.destination) => {
                return Err(ReportError::Output(format!(
                    "{} was replaced while study worked on it; nothing was changed: run again",
                    self.destination.display()
                )))
            }
            Some(lock) => Some(lock),
            None => FolderLock::acquire(&self.destination)?,
        };
        let claim = Claim::of(&self.destination, self.force, &self.inputs)?;
        let previous_manifest = match claim {
            Claim::Report(m) => {
                for rel in m.foreign_entries(&self.destination)? {
                    carry(&self.destination, &self.staging, &rel, &self.destination)?;
                }
                Some(m)
            }
            Claim::New | Claim::Whole => None,
        };
        if self.destination.symlink_metadata().is_ok() {
            match exchange(&self.staging, &self.destination) {
                Ok(()) => {
                    // The new report is in place and the previous one at the
                    // staging path; one that cannot be deleted now is deleted
                    // by the next run for this destination.
                    self.committed = true;
                    drop(lock);
                    self.remove_previous(&self.staging, previous_manifest.as_ref());
                    return Ok(self.destination.clone());
                }
                Err(e) if !exchange_unsupported(&e) => return Err(ReportError::io(&self.destination, e)),
                Err(_) => {}
            }
        }
        let name = self.destination.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let previous = parent_of(&self.destination).join(format!(".{name}{PREVIOUS}{}", std::process::id()));
        if previous.symlink_metadata().is_ok() {
            remove_any(&previous).map_err(|e| ReportError::io(&previous, e))?;
        }
        let had_previous = self.destination.symlink_metadata().is_ok();
        if had_previous {
            fs::rename(&self.destination, &previous).map_err(|e| ReportError::io(&self.destination, e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.destination) {
            // Put the previous report back so nothing is lost.
            if had_previous {
                let _ = fs::rename(&previous, &self.destination);
            }
            return Err(ReportError::io(&self.destination, e));
        }
        self.committed = true;
        drop(lock);
        if had_previous {
            // The new report is in place; a previous one that cannot be
            // deleted now is deleted by the next run for this destination.
            self.remove_previous(&previous, previous_manifest.as_ref());
        }
        Ok(self.destination.clone())
    }

    /// Deletes the previous report, now at `old`, after moving into the new
    /// report any entry of the user's that appeared after the others were
    /// carried (one written by a program that does not take the lock).
    fn remove_previous(&self, old: &Path, manifest: Option<&Manifest>) {
        if let Some(manifest) = manifest {
            for rel in manifest.foreign_entries(old).unwrap_or_default() {
                let target = self.destination.join(&rel);
                if target.symlink_metadata().is_err() {
                    let _ = fs::rename(old.join(&rel), &target);
                }
            }
        }
        let _ = remove_any(old);
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Swaps the entries at `a` and `b` (both exist) in one atomic step:
/// Linux's `renameat2(a, b, RENAME_EXCHANGE)` (since Linux 3.15; ext4,
/// xfs, btrfs, tmpfs and most local file systems support it).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let a = CString::new(a.as_os_str().as_bytes())?;
    let b = CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: both arguments are NUL-terminated strings that live until the
    // call returns; renameat2 only reads them.
    let rc = unsafe { libc::renameat2(libc::AT_FDCWD, a.as_ptr(), libc::AT_FDCWD, b.as_ptr(), libc::RENAME_EXCHANGE) };
    if rc == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// No atomic exchange on this system: [`StagedDir::commit`] renames twice.
#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// Whether [`exchange`] failed because the system or the file system cannot
/// exchange (no such call: `ENOSYS`; a file system without it: `EINVAL`,
/// `EOPNOTSUPP`), not because of the folders.
fn exchange_unsupported(e: &std::io::Error) -> bool {
    #[cfg(target_os = "linux")]
    if matches!(e.raw_os_error(), Some(libc::ENOSYS | libc::EINVAL | libc::EOPNOTSUPP)) {
        return true;
    }
    e.kind() == std::io::ErrorKind::Unsupported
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
    path.join(MARKER).symlink_metadata().is_ok_and(|m| m.is_file())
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
fn recover(parent: &Path, name: &str, destination: &Path) -> ReportResult<()> {
    let entries = fs::read_dir(parent).map_err(|e| ReportError::io(parent, e))?;
    let mut found: Vec<(PathBuf, Leftover)> = Vec::new();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(kind) = file_name.to_str().and_then(|f| leftover(f, name)) else { continue };
        let path = entry.path();
        let pid = match kind {
            Leftover::Partial(p) | Leftover::Previous(p) => p,
        };
        let ours =
            path.is_dir() && (is_report(&path) || fs::read_dir(&path).map(|mut d| d.next().is_none()).unwrap_or(false));
        if ours && !maybe_running(pid) {
            found.push((path, kind));
        }
    }
    // Previous reports first: one of them goes back if the destination is gone.
    found.sort_by_key(|(_, kind)| matches!(kind, Leftover::Partial(_)));
    for (path, kind) in found {
        if matches!(kind, Leftover::Previous(_)) && destination.symlink_metadata().is_err() {
            fs::rename(&path, destination).map_err(|e| ReportError::io(&path, e))?;
            continue;
        }
        remove_any(&path).map_err(|e| ReportError::io(&path, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_in_the_staging_folder_name_the_destination() {
        let tmp = tempfile::tempdir().unwrap();
        let destination = tmp.path().join("out");
        let staged = StagedDir::new(&destination, false).unwrap();
        let inside = staged.path().join("data/runs.csv");
        let missing = std::io::Error::from(std::io::ErrorKind::NotFound);
        let e = staged.fill(|_| -> ReportResult<()> { Err(ReportError::io(&inside, missing)) }).unwrap_err();
        assert!(
            matches!(&e, ReportError::Data(DataError::Io { path, .. }) if path == &destination.join("data/runs.csv")),
            "{e}"
        );
        let message = format!("{}: File too large", staged.path().join("figures/a.png").display());
        let e = staged.in_destination(ReportError::Output(message));
        assert_eq!(e.to_string(), format!("{}: File too large", destination.join("figures/a.png").display()));
        let e = staged.in_destination(ReportError::data(staged.path(), "x"));
        assert!(matches!(&e, ReportError::Data(DataError::Data { path, .. }) if path == &destination), "{e}");
        // other paths stay as they are
        let elsewhere = tmp.path().join("input.csv");
        let e = staged.in_destination(ReportError::data(&elsewhere, "bad"));
        assert!(matches!(&e, ReportError::Data(DataError::Data { path, .. }) if path == &elsewhere), "{e}");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn exchange_swaps_two_folders_or_says_it_cannot() {
        let tmp = tempfile::tempdir().unwrap();
        let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
        fs::create_dir(&a).unwrap();
        fs::create_dir(&b).unwrap();
        fs::write(a.join("new.txt"), "new").unwrap();
        fs::write(b.join("old.txt"), "old").unwrap();
        match exchange(&a, &b) {
            Ok(()) => {
                assert!(b.join("new.txt").is_file() && !b.join("old.txt").exists());
                assert!(a.join("old.txt").is_file() && !a.join("new.txt").exists());
            }
            Err(e) => assert!(exchange_unsupported(&e), "{e}"),
        }
        let e = exchange(&tmp.path().join("missing"), &b).unwrap_err();
        assert!(!exchange_unsupported(&e), "a missing folder is an error, not a reason to fall back: {e}");
    }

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
