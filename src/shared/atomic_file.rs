//! Files written whole or not at all: a hidden file beside the target and
//! a rename.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a hidden file beside it
/// (`.NAME.partial-PID`) and a rename, so a reader, a failed write (a full
/// disk) or a kill never leaves a half-written file: `path` holds the
/// previous bytes or the new ones. The one way `study` replaces a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let staging = staging_path(path);
    let written = (|| {
        let _ = std::fs::remove_file(&staging);
        let mut file = std::fs::OpenOptions::new().write(true).create_new(true).open(&staging)?;
        file.write_all(bytes)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&staging);
        return Err(e);
    }
    std::fs::rename(&staging, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&staging);
    })
}

/// The hidden file [`write_atomic`] stages `path` in.
fn staging_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "file".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_staging_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        std::fs::write(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // a folder in the way: an error, and nothing is left behind
        let blocked = dir.path().join("sub");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("x"), b"x").unwrap();
        assert!(write_atomic(&blocked, b"new").is_err());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }
}
