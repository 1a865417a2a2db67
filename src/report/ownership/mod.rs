//! What `study` may replace: the ownership rule for every folder and file
//! it writes.
//!
//! - **It replaces only what it wrote.** A report folder carries the marker
//!   [`MARKER`] with the list of the files `study` wrote there
//!   ([`Manifest`]). A rerun replaces those files; every other entry (a
//!   user's `notes.txt`, `.notes`, a `.git`, a FIFO, a link) is carried into
//!   the new report unchanged ([`carry`]), never opened or followed. One
//!   whose name the new report writes too is left alone and the run refused.
//! - **It never deletes or overwrites its own inputs.** An input (the data
//!   file, the study file, the `.part` files merged, a baseline) that is one
//!   of the files `study` wrote in the folder it replaces refuses the run
//!   ([`Claim::of`]); an input it did not write is carried like any entry of
//!   the user's.
//! - **An empty folder takes a report** as if it were an empty report
//!   folder: nothing of the user's is at stake (but the working folder).
//! - **`--force` replaces a folder or file that `study` did not write**, but
//!   never one that is or holds an input, the working folder or an ancestor
//!   of it, the home folder or an ancestor of it, or a folder with `.git`.
//! - **Shards of one sweep share a folder**: each adds its own file under the
//!   folder's lock ([`add_file`]).
//! - **Files outside report folders** (baselines, `seeds.csv`) are written
//!   whole through a rename ([`write_atomic`]) and replace only a file that
//!   is what `study` writes there ([`replace_file`]).
//! - **Commands for one folder take turns** ([`FolderLock`]): the swap of a
//!   new report, and all of `study report`, happen under the folder's lock.

pub mod carry;
pub mod file;
pub mod lock;
pub mod manifest;

use std::path::{Path, PathBuf};

use crate::report::error::{ReportError, ReportResult};
use crate::shared::atomic_file::write_atomic;
pub use file::{copy_own_file, read_own_file};
pub use lock::FolderLock;
pub use manifest::{Manifest, MARKER};

/// What a command may do with its destination, decided before it writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Claim {
    /// Nothing is there yet.
    New,
    /// A report of `study`: its own files are replaced, the rest carried.
    Report(Manifest),
    /// Something `study` did not write, replaced whole (`--force` only).
    Whole,
}

impl Claim {
    /// What writing to `destination` may replace, given the command's
    /// `inputs` and whether the user forces it; an error (a usage error with
    /// the reason and what to do) when the rule forbids it.
    pub fn of(destination: &Path, force: bool, inputs: &[PathBuf]) -> ReportResult<Claim> {
        if destination.symlink_metadata().is_err() {
            return Ok(Claim::New);
        }
        if let Some(manifest) = Manifest::read(destination)? {
            refuse_own_inputs(destination, &manifest, inputs)?;
            return Ok(Claim::Report(manifest));
        }
        // An empty folder (the usual `mkdir out && study run … --out out`)
        // holds nothing of the user's: it takes the report like a report
        // folder with no files, unless it is the working folder.
        if is_empty_folder(destination) && why_never_replaced(destination, inputs).is_none() {
            return Ok(Claim::Report(Manifest::empty()));
        }
        if !force {
            return Err(ReportError::Invalid(format!(
                "{} exists and is not a report written by study; choose another --out or pass --force to replace it",
                destination.display()
            )));
        }
        if let Some(why) = why_never_replaced(destination, inputs) {
            return Err(ReportError::Invalid(format!(
                "--force would delete {}, which {why}; study never deletes that: choose another --out",
                destination.display()
            )));
        }
        Ok(Claim::Whole)
    }
}

/// Refuses when an input is one of the files `study` wrote in the report
/// folder `destination`, which the new report would replace.
fn refuse_own_inputs(destination: &Path, manifest: &Manifest, inputs: &[PathBuf]) -> ReportResult<()> {
    let Ok(folder) = destination.canonicalize() else { return Ok(()) };
    for input in inputs {
        let Ok(path) = input.canonicalize() else { continue };
        let Ok(rel) = path.strip_prefix(&folder) else { continue };
        if manifest.is_ours(rel) {
            return Err(ReportError::Invalid(format!(
                "{} is an input of this command and one of the files study wrote in {}, which this run would replace; \
                 write to another --out, or move the input out of the folder first",
                input.display(),
                destination.display()
            )));
        }
    }
    Ok(())
}

/// Whether `path` is a folder (not a link to one) with no entries.
fn is_empty_folder(path: &Path) -> bool {
    path.symlink_metadata().is_ok_and(|m| m.is_dir())
        && std::fs::read_dir(path).is_ok_and(|mut entries| entries.next().is_none())
}

/// Why `--force` may not delete `path`, if it may not: it is or holds an
/// input, the working folder, the home folder or a repository.
fn why_never_replaced(path: &Path, inputs: &[PathBuf]) -> Option<String> {
    let target = path.canonicalize().ok()?;
    for input in inputs {
        if same_file(input, path) {
            return Some("is an input of this command".into());
        }
        if input.canonicalize().is_ok_and(|p| p.starts_with(&target)) {
            return Some(format!("holds {}, an input of this command", input.display()));
        }
    }
    if std::env::current_dir().ok().and_then(|d| d.canonicalize().ok()).is_some_and(|d| d.starts_with(&target)) {
        return Some("is the working folder or holds it".into());
    }
    let home = std::env::var_os("HOME").map(PathBuf::from).and_then(|h| h.canonicalize().ok());
    if home.is_some_and(|h| h.starts_with(&target)) {
        return Some("is the home folder or holds it".into());
    }
    if path.join(".git").symlink_metadata().is_ok() {
        return Some("holds a .git repository".into());
    }
    None
}

/// Whether `a` and `b` name the same file (device and inode; links followed).
#[cfg(unix)]
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// Whether `a` and `b` name the same file (the same canonical path).
#[cfg(not(unix))]
pub fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// Writes the file `name` with `bytes` into the folder `dir` shared with
/// other runs (the shards of one sweep): creates `dir` as a report folder
/// if needed and, under the folder's lock, replaces `dir/name` atomically
/// and adds it to the manifest. Other files in `dir` are not touched. A
/// folder `study` did not write takes the file with `force` only; an entry
/// `name` that `study` did not write is never replaced.
pub fn add_file(dir: &Path, name: &str, bytes: &[u8], force: bool) -> ReportResult<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    // Decided under the lock: the other shards add their file and the
    // marker together while they hold it.
    let _lock = FolderLock::acquire(dir)?;
    let manifest = Manifest::read(dir)?;
    let empty = std::fs::read_dir(dir).map_err(|e| ReportError::io(dir, e))?.next().is_none();
    if manifest.is_none() && !empty && !force {
        return Err(ReportError::Invalid(format!(
            "{} exists and is not a report written by study; choose another --out or pass --force to write into it",
            dir.display()
        )));
    }
    let path = dir.join(name);
    let ours = manifest.as_ref().is_some_and(|m| m.is_ours(Path::new(name)));
    if path.symlink_metadata().is_ok() && !ours {
        return Err(ReportError::Invalid(format!(
            "{} was not written by study; it is left as it is: move it away or choose another --out",
            path.display()
        )));
    }
    write_atomic(&path, bytes).map_err(|e| ReportError::io(&path, e))?;
    let manifest = manifest.unwrap_or_else(Manifest::empty);
    let marker = dir.join(MARKER);
    write_atomic(&marker, manifest.with(name).text().as_bytes()).map_err(|e| ReportError::io(&marker, e))?;
    Ok(path)
}

/// Writes `bytes` to `path`, a file outside a report folder (a baseline,
/// `seeds.csv`), atomically ([`write_atomic`]). A file already at `path`
/// is replaced only if it is a regular file that is not one of `inputs`
/// and that `is_ours` accepts (it is `what`, as `study` writes it);
/// otherwise it is left as it is and the error says why.
pub fn replace_file(
    path: &Path,
    bytes: &[u8],
    what: &str,
    inputs: &[PathBuf],
    is_ours: impl Fn(&[u8]) -> Result<(), String>,
) -> ReportResult<()> {
    if path.symlink_metadata().is_ok() {
        refuse_foreign_file(path, what, inputs, is_ours)?;
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
    }
    write_atomic(path, bytes).map_err(|e| ReportError::io(path, e))
}

/// The error [`replace_file`] gives for the existing file at `path`, if it
/// may not be replaced.
pub fn refuse_foreign_file(
    path: &Path,
    what: &str,
    inputs: &[PathBuf],
    is_ours: impl Fn(&[u8]) -> Result<(), String>,
) -> ReportResult<()> {
    let why = if let Some(input) = inputs.iter().find(|i| same_file(i, path)) {
        Some(format!("it is {}, an input of this command", input.display()))
    } else {
        match read_own_file(path, 256 << 20) {
            Ok(bytes) => is_ours(&bytes).err(),
            Err(e) => Some(format!("it cannot be read: {e}")),
        }
    };
    match why {
        None => Ok(()),
        Some(why) => Err(ReportError::Invalid(format!(
            "{} exists and is not {what} written by study ({why}); it is left as it is: \
             choose another path, or move the file away first",
            path.display()
        ))),
    }
}
