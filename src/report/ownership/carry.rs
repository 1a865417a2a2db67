//! Carrying the entries `study` did not write from a report folder into the
//! report that replaces it.
//!
//! Files, links, FIFOs and the like are hard-linked (the same bytes, the
//! same inode: nothing is copied, opened or followed), folders are made
//! anew with the same permissions and filled the same way. Where the file
//! system cannot link, a regular file is copied and a symbolic link made
//! again; anything else is an error, and nothing is replaced.

use std::path::Path;

use super::file::{copy_own_file, kind_name};
use crate::report::error::{ReportError, ReportResult};

/// Carries the entry `rel` of the folder `from` to the same place in the
/// folder `to`, which must not have a file there already (its folders are
/// merged). `shown` is the folder the user knows `from` as, for messages.
pub fn carry(from: &Path, to: &Path, rel: &Path, shown: &Path) -> ReportResult<()> {
    let source = from.join(rel);
    let target = to.join(rel);
    let meta = source.symlink_metadata().map_err(|e| ReportError::io(shown.join(rel), e))?;
    let existing = target.symlink_metadata().ok();
    if meta.is_dir() {
        match existing {
            Some(m) if m.is_dir() => {}
            Some(_) => return Err(clash(shown, rel)),
            None => {
                std::fs::create_dir(&target).map_err(|e| ReportError::io(shown.join(rel), e))?;
                let _ = std::fs::set_permissions(&target, meta.permissions());
            }
        }
        let mut children: Vec<_> = std::fs::read_dir(&source)
            .map_err(|e| ReportError::io(shown.join(rel), e))?
            .map(|e| e.map(|e| e.file_name()))
            .collect::<Result<_, _>>()
            .map_err(|e| ReportError::io(shown.join(rel), e))?;
        children.sort();
        for child in children {
            carry(from, to, &rel.join(child), shown)?;
        }
        return Ok(());
    }
    if existing.is_some() {
        return Err(clash(shown, rel));
    }
    if let Some(parent) = target.parent() {
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(shown.join(rel), e))?;
    }
    match std::fs::hard_link(&source, &target) {
        Ok(()) => Ok(()),
        Err(link_error) => {
            if meta.file_type().is_symlink() {
                let points_to = std::fs::read_link(&source).map_err(|e| ReportError::io(shown.join(rel), e))?;
                symlink(&points_to, &target).map_err(|e| ReportError::io(shown.join(rel), e))
            } else if meta.is_file() {
                copy_own_file(&source, &target).map_err(|_| ReportError::io(shown.join(rel), link_error))
            } else {
                Err(ReportError::Output(format!(
                    "{}: cannot keep {} in the new report ({link_error}); move it out of the folder and run again",
                    shown.join(rel).display(),
                    kind_name(&meta.file_type())
                )))
            }
        }
    }
}

/// The error for an entry of the user's that the new report would replace.
fn clash(shown: &Path, rel: &Path) -> ReportError {
    ReportError::Invalid(format!(
        "{} was not written by study, and the new report writes a file of that name; \
         it is left as it is: move or rename it, then run again",
        shown.join(rel).display()
    ))
}

#[cfg(unix)]
fn symlink(points_to: &Path, at: &Path) -> std::io::Result<()> {
    std::os::unix::fs::symlink(points_to, at)
}

#[cfg(not(unix))]
fn symlink(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}
