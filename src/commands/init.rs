//! `study init NAME [FILE]`: writes a shipped study file to edit. It never
//! replaces anything: an existing FILE is refused.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::config::shipped;
use crate::error::{StudyError, StudyResult};
use crate::models::registry::{self, CATALOG};

/// Writes the shipped study `name` to `file` (default `NAME.toml` in the
/// working folder), created new; returns the path written.
pub fn init(name: &str, file: Option<&Path>) -> StudyResult<PathBuf> {
    let study = shipped::by_name(name, &CATALOG).ok_or_else(|| {
        StudyError::Usage(format!(
            "no shipped study \"{name}\"{}; shipped studies: {}",
            crate::config::did_you_mean(name, registry::shipped().iter().map(|s| s.name)),
            shipped::names(&CATALOG)
        ))
    })?;
    let path = file.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(format!("{name}.toml")));
    let mut out = std::fs::OpenOptions::new().write(true).create_new(true).open(&path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            StudyError::Usage(format!("{} exists; it is left as it is: name another file", path.display()))
        } else {
            StudyError::Output(format!("{}: cannot create the study file: {e}", path.display()))
        }
    })?;
    if let Err(e) = out.write_all(study.text.as_bytes()).and_then(|()| out.sync_all()) {
        drop(out);
        let _ = std::fs::remove_file(&path);
        return Err(StudyError::Output(format!("{}: cannot write the study file: {e}", path.display())));
    }
    Ok(path)
}
