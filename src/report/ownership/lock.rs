//! An exclusive lock on a report folder, held while a command reads the
//! folder and swaps a new one in, so that two commands for one folder
//! (`study run --out out` finishing while `study report out` renders) take
//! turns: neither swaps a folder over one it has not seen.
//!
//! The lock is `flock` on the folder itself (no lock file is left behind).
//! A folder replaced while a command waited is not the folder any more: the
//! lock is taken again on the one now at the path.

use std::fs::File;
use std::path::Path;

use crate::report::error::{ReportError, ReportResult};

/// A held lock on the folder at a path; released when dropped.
#[derive(Debug)]
pub struct FolderLock {
    /// Holds the lock while open.
    _file: File,
    id: (u64, u64),
}

impl FolderLock {
    /// Waits for and takes the lock on the folder at `dir`. `None` when
    /// `dir` is not a folder (missing, a file, a link): nothing to lock.
    pub fn acquire(dir: &Path) -> ReportResult<Option<FolderLock>> {
        loop {
            let Some(id) = identity(dir) else { return Ok(None) };
            let file = match open_folder(dir) {
                Ok(f) => f,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
                Err(e) => return Err(ReportError::io(dir, e)),
            };
            lock(&file).map_err(|e| ReportError::io(dir, e))?;
            let locked = file_identity(&file).map_err(|e| ReportError::io(dir, e))?;
            if locked == id && identity(dir) == Some(id) {
                return Ok(Some(FolderLock { _file: file, id }));
            }
            // replaced while waiting: lock the folder now at the path
        }
    }

    /// Whether the folder at `dir` is still the one locked.
    pub fn holds(&self, dir: &Path) -> bool {
        identity(dir) == Some(self.id)
    }
}

/// Device and inode of the folder at `dir` (not following a link).
#[cfg(unix)]
fn identity(dir: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    let meta = dir.symlink_metadata().ok().filter(|m| m.is_dir())?;
    Some((meta.dev(), meta.ino()))
}

#[cfg(unix)]
fn file_identity(file: &File) -> std::io::Result<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    let meta = file.metadata()?;
    Ok((meta.dev(), meta.ino()))
}

/// Without inodes there is no folder identity: nothing is locked.
#[cfg(not(unix))]
fn identity(_: &Path) -> Option<(u64, u64)> {
    None
}

#[cfg(not(unix))]
fn file_identity(_: &File) -> std::io::Result<(u64, u64)> {
    Err(std::io::ErrorKind::Unsupported.into())
}

#[cfg(target_os = "linux")]
fn open_folder(dir: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new().read(true).custom_flags(libc::O_DIRECTORY | libc::O_NOFOLLOW).open(dir)
}

#[cfg(not(target_os = "linux"))]
fn open_folder(dir: &Path) -> std::io::Result<File> {
    File::open(dir)
}

/// `flock(LOCK_EX)`, retried when a signal interrupts the wait.
#[cfg(target_os = "linux")]
fn lock(file: &File) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    loop {
        // SAFETY: the descriptor is open for the duration of the call.
        if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX) } == 0 {
            return Ok(());
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
}

/// No folder locks on this system: commands for one folder do not wait.
#[cfg(not(target_os = "linux"))]
fn lock(_: &File) -> std::io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lock_is_exclusive_and_follows_a_replaced_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("out");
        std::fs::create_dir(&dir).unwrap();
        let held = FolderLock::acquire(&dir).unwrap().expect("a folder is locked");
        assert!(held.holds(&dir));
        let (tx, rx) = std::sync::mpsc::channel();
        let path = dir.clone();
        let waiter = std::thread::spawn(move || {
            let lock = FolderLock::acquire(&path).unwrap().unwrap();
            tx.send(()).unwrap();
            lock.holds(&path)
        });
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(rx.try_recv().is_err(), "the second lock waits");
        // replace the folder, then release: the waiter locks the new one
        std::fs::rename(&dir, tmp.path().join("old")).unwrap();
        std::fs::create_dir(&dir).unwrap();
        assert!(!held.holds(&dir));
        drop(held);
        assert!(waiter.join().unwrap(), "the waiter holds the folder now at the path");
        assert!(FolderLock::acquire(&tmp.path().join("missing")).unwrap().is_none());
    }
}
