//! Single files inside a report folder, opened without following links or
//! blocking on FIFOs (they are written whole or not at all by
//! [`crate::shared::atomic_file::write_atomic`]).

use std::fs::File;
use std::io::Read;
use std::path::Path;

use crate::report::error::{ReportError, ReportResult};

/// Opens the regular file at `path` for reading without following a
/// symbolic link at its last component and without blocking on a FIFO;
/// anything but a regular file is an error saying what it is.
pub fn open_own_file(path: &Path) -> std::io::Result<File> {
    let file = open_no_follow(path)?;
    let kind = file.metadata()?.file_type();
    if !kind.is_file() {
        return Err(std::io::Error::other(format!("{}, not a regular file", kind_name(&kind))));
    }
    Ok(file)
}

/// Opens `path` for reading with `O_NOFOLLOW | O_NONBLOCK`: a link at the
/// last component is an error, a FIFO opens at once.
#[cfg(target_os = "linux")]
fn open_no_follow(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(|e| match e.raw_os_error() {
            Some(libc::ELOOP) => {
                std::io::Error::other("a symbolic link, not a file study wrote (links are not followed)")
            }
            _ => e,
        })
}

/// Elsewhere: the entry is looked at first (a small window remains).
#[cfg(not(target_os = "linux"))]
fn open_no_follow(path: &Path) -> std::io::Result<File> {
    let kind = path.symlink_metadata()?.file_type();
    if !kind.is_file() {
        return Err(std::io::Error::other(format!("{}, not a regular file", kind_name(&kind))));
    }
    File::open(path)
}

/// What an entry that is not a regular file is, in words.
pub fn kind_name(kind: &std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a folder";
    }
    if kind.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_block_device() || kind.is_char_device() {
            return "a device";
        }
    }
    "a file"
}

/// Copies the regular file `from` to the new file `to`, not following a
/// link at `from` and not blocking on a FIFO ([`open_own_file`]).
pub fn copy_own_file(from: &Path, to: &Path) -> ReportResult<()> {
    let mut source = open_own_file(from).map_err(|e| ReportError::io(from, e))?;
    let mut target = File::create(to).map_err(|e| ReportError::io(to, e))?;
    std::io::copy(&mut source, &mut target).map_err(|e| ReportError::io(to, e))?;
    Ok(())
}

/// The first `limit` bytes of the regular file `path`, read without
/// following a link or blocking ([`open_own_file`]).
pub fn read_own_file(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    open_own_file(path)?.take(limit).read_to_end(&mut bytes)?;
    Ok(bytes)
}
