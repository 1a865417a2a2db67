//! `study init NAME [FILE]`: writes a shipped study file to edit. It never
//! replaces anything: an existing FILE is refused.
//!
//! A shipped study that extends another (`extends`, as the emotion
//! sub-studies extend `studies/emotion.toml`) is written with its base
//! beside it, `BASE.toml`, and its `extends` line names that file; a base
//! already there is kept when it is the shipped text, and refused otherwise.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::config::shipped::{self, Shipped};
use crate::config::{extends, StudySource};
use crate::error::{StudyError, StudyResult};
use crate::models::registry::{self, CATALOG};

/// Writes the shipped study `name` to `file` (default `NAME.toml` in the
/// working folder), created new, and the shipped studies it extends beside
/// it; returns the path of the study written.
pub fn init(name: &str, file: Option<&Path>) -> StudyResult<PathBuf> {
    let study = find(name)?;
    let path = file.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from(format!("{name}.toml")));
    let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
    // The study and its bases, each with the text to write and where.
    let mut writes = vec![(path.clone(), study.text.to_string())];
    for base in bases_of(study)? {
        let base_path = folder.join(format!("{}.toml", base.name));
        let last = writes.last_mut().expect("the study is first");
        last.1 = point_at(&last.1, &format!("{}.toml", base.name));
        writes.push((base_path, base.text.to_string()));
    }
    let mut written = Vec::new();
    // Bases first, so a failure leaves no study naming a missing base.
    for (at, text) in writes.iter().rev() {
        let is_study = at == &path;
        match create(at, text) {
            Ok(()) => written.push(at.clone()),
            Err(Exists) if !is_study && std::fs::read_to_string(at).is_ok_and(|t| &t == text) => {}
            Err(e) => {
                for w in &written {
                    let _ = std::fs::remove_file(w);
                }
                return Err(match e {
                    Exists if is_study => {
                        StudyError::Usage(format!("{} exists; it is left as it is: name another file", at.display()))
                    }
                    Exists => StudyError::Usage(format!(
                        "{} exists and is not the shipped study {} extends; it is left as it is: write {} elsewhere",
                        at.display(),
                        name,
                        path.display()
                    )),
                    Failed(message) => StudyError::Output(format!("{}: {message}", at.display())),
                });
            }
        }
    }
    Ok(path)
}

/// The shipped study `name`, or the error listing them.
fn find(name: &str) -> StudyResult<Shipped> {
    shipped::by_name(name, &CATALOG).ok_or_else(|| {
        StudyError::Usage(format!(
            "no shipped study \"{name}\"{}; shipped studies: {}",
            crate::config::did_you_mean(name, registry::shipped().iter().map(|s| s.name)),
            shipped::names(&CATALOG)
        ))
    })
}

/// The shipped studies `study` extends, nearest first (its chain, read once).
fn bases_of(study: Shipped) -> StudyResult<Vec<Shipped>> {
    let own = StudySource { path: study.path(), text: study.text.to_string() };
    let chain = extends::chain(own, extends::Reader::Shipped(&CATALOG))?;
    Ok(chain[1..]
        .iter()
        .map_while(|base| base.path.file_stem()?.to_str().and_then(|n| shipped::by_name(n, &CATALOG)))
        .collect())
}

/// `text` with its `extends = …` line naming `file`.
fn point_at(text: &str, file: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        if line.starts_with(extends::KEY) && line[extends::KEY.len()..].trim_start().starts_with('=') {
            out.push_str(&format!("{} = \"{file}\"   # written beside this file by `study init`\n", extends::KEY));
        } else {
            out.push_str(line);
        }
    }
    out
}

/// Why a file was not created.
enum NotCreated {
    /// Something is at the path.
    Exists,
    /// Creating or writing failed.
    Failed(String),
}
use NotCreated::{Exists, Failed};

/// Creates `path` new with `text` (removed again if writing fails).
fn create(path: &Path, text: &str) -> Result<(), NotCreated> {
    let mut out = std::fs::OpenOptions::new().write(true).create_new(true).open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            Exists
        } else {
            Failed(format!("cannot create the study file: {e}"))
        }
    })?;
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.sync_all()) {
        drop(out);
        let _ = std::fs::remove_file(path);
        return Err(Failed(format!("cannot write the study file: {e}")));
    }
    Ok(())
}
