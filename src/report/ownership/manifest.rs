//! The report marker `.study-report` and the manifest it carries: the list
//! of files `study` wrote in the folder.
//!
//! The marker's first line is `written by study`; the lines after it (but
//! comments, `#`) are the folder's own files, one relative path a line with
//! `/` between components (`%`, line feed and carriage return escaped as
//! `%25`, `%0A`, `%0D`). A rerun replaces these files and keeps every other
//! entry of the folder. A marker without a list (written before the list
//! existed) counts the files `study` has always written as its own: the
//! top-level results and reports and the files under `data/`, `tables/` and
//! `figures/`.

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};

use super::file::open_own_file;
use crate::report::error::{ReportError, ReportResult};

/// The file that marks a folder as a report written by `study`.
pub const MARKER: &str = ".study-report";

/// The marker's first line.
const FIRST_LINE: &str = "written by study";

/// The comment that tells a reader what the list is.
const COMMENT: &str = "# the files below were written by study: a rerun replaces them and keeps everything else here";

/// Top-level files of a report written before the marker listed its files.
const LEGACY_FILES: [&str; 6] =
    ["results.json", "report.md", "index.html", "power.csv", "power.json", "power_curve.png"];
/// Folders whose files a report written before the list counts as its own.
const LEGACY_FOLDERS: [&str; 3] = ["data", "tables", "figures"];

/// The marker's contents as written for a fresh staging folder (no list yet).
pub const FRESH_MARKER: &str = "written by study\n";

/// What `study` wrote in a report folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Manifest {
    /// Relative paths (`/`-separated); `None` for a marker without a list.
    files: Option<BTreeSet<String>>,
}

impl Manifest {
    /// The manifest of the report folder `dir`: `None` when `dir` carries no
    /// marker (a missing one, or one that is not a regular file, which is
    /// never followed or opened if it is a link, a FIFO or a device).
    pub fn read(dir: &Path) -> ReportResult<Option<Manifest>> {
        let path = dir.join(MARKER);
        if !path.symlink_metadata().is_ok_and(|m| m.is_file()) {
            return Ok(None);
        }
        let mut text = String::new();
        let file = open_own_file(&path).map_err(|e| ReportError::io(&path, e))?;
        // a marker lists file names: far below this size
        file.take(64 << 20).read_to_string(&mut text).map_err(|e| ReportError::io(&path, e))?;
        Ok(Some(Manifest::parse(&text)))
    }

    /// A manifest listing no file.
    pub fn empty() -> Manifest {
        Manifest { files: Some(BTreeSet::new()) }
    }

    /// Parses a marker's text.
    fn parse(text: &str) -> Manifest {
        let mut lines = text.lines();
        if lines.next().map(str::trim) != Some(FIRST_LINE) {
            return Manifest { files: None };
        }
        let files: BTreeSet<String> = lines.filter(|l| !l.is_empty() && !l.starts_with('#')).map(unescape).collect();
        // A marker with no list at all is one written before lists existed.
        Manifest { files: if text.lines().count() <= 1 { None } else { Some(files) } }
    }

    /// The manifest of everything in `dir` but the marker (entries found
    /// without following links): what `study` is about to commit.
    pub fn of_folder(dir: &Path) -> ReportResult<Manifest> {
        let mut files = BTreeSet::new();
        let mut stack = vec![PathBuf::new()];
        while let Some(rel) = stack.pop() {
            let here = dir.join(&rel);
            for entry in std::fs::read_dir(&here).map_err(|e| ReportError::io(&here, e))? {
                let entry = entry.map_err(|e| ReportError::io(&here, e))?;
                let child = rel.join(entry.file_name());
                if child.as_os_str() == MARKER {
                    continue;
                }
                let kind = entry.file_type().map_err(|e| ReportError::io(entry.path(), e))?;
                if kind.is_dir() {
                    stack.push(child);
                } else {
                    files.insert(slashed(&child));
                }
            }
        }
        Ok(Manifest { files: Some(files) })
    }

    /// The marker's text.
    pub fn text(&self) -> String {
        let mut out = format!("{FIRST_LINE}\n{COMMENT}\n");
        for f in self.files.iter().flatten() {
            out.push_str(&escape(f));
            out.push('\n');
        }
        out
    }

    /// Whether `study` wrote the file at `rel` (relative to the folder).
    pub fn is_ours(&self, rel: &Path) -> bool {
        let rel = slashed(rel);
        match &self.files {
            Some(files) => files.contains(&rel),
            None => {
                LEGACY_FILES.contains(&rel.as_str())
                    || (rel.ends_with(".part") && !rel.contains('/'))
                    || LEGACY_FOLDERS.iter().any(|d| rel.strip_prefix(d).is_some_and(|r| r.starts_with('/')))
            }
        }
    }

    /// Whether some file of `study` lies below the folder `rel`.
    pub fn holds_below(&self, rel: &Path) -> bool {
        let prefix = format!("{}/", slashed(rel));
        match &self.files {
            Some(files) => files.range(prefix.clone()..).next().is_some_and(|f| f.starts_with(&prefix)),
            None => LEGACY_FOLDERS.iter().any(|d| prefix.starts_with(&format!("{d}/"))),
        }
    }

    /// The manifest with `rel` added.
    pub fn with(&self, rel: &str) -> Manifest {
        let mut files = self.files.clone().unwrap_or_default();
        files.insert(rel.to_string());
        Manifest { files: Some(files) }
    }

    /// The folder's own files under `dir` (regular files, symbolic links and
    /// other entries alike, none followed), as relative paths.
    pub fn own_files(&self, dir: &Path) -> ReportResult<Vec<PathBuf>> {
        let mut out = Vec::new();
        walk(dir, Path::new(""), self, &mut |rel, ours| {
            if ours {
                out.push(rel.to_path_buf());
            }
        })?;
        Ok(out)
    }

    /// The entries of `dir` that `study` did not write: every entry that is
    /// not one of its files and holds none of them (the marker aside).
    pub fn foreign_entries(&self, dir: &Path) -> ReportResult<Vec<PathBuf>> {
        let mut out = Vec::new();
        walk(dir, Path::new(""), self, &mut |rel, ours| {
            if !ours {
                out.push(rel.to_path_buf());
            }
        })?;
        Ok(out)
    }
}

/// Visits the entries of `dir/rel` without following links: descends into
/// the folders that hold files of `manifest` and calls `visit` on every
/// other entry with whether it is one of the manifest's files.
fn walk(dir: &Path, rel: &Path, manifest: &Manifest, visit: &mut dyn FnMut(&Path, bool)) -> ReportResult<()> {
    let here = dir.join(rel);
    let mut entries: Vec<_> = std::fs::read_dir(&here)
        .map_err(|e| ReportError::io(&here, e))?
        .collect::<Result<_, _>>()
        .map_err(|e| ReportError::io(&here, e))?;
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let child = rel.join(entry.file_name());
        if child.as_os_str() == MARKER {
            continue;
        }
        let kind = entry.file_type().map_err(|e| ReportError::io(entry.path(), e))?;
        if kind.is_dir() && manifest.holds_below(&child) {
            walk(dir, &child, manifest, visit)?;
        } else {
            visit(&child, !kind.is_dir() && manifest.is_ours(&child));
        }
    }
    Ok(())
}

/// `rel` with `/` between its components.
fn slashed(rel: &Path) -> String {
    rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/")
}

fn escape(name: &str) -> String {
    name.replace('%', "%25").replace('\n', "%0A").replace('\r', "%0D")
}

fn unescape(line: &str) -> String {
    line.replace("%0A", "\n").replace("%0D", "\r").replace("%25", "%")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_listed_manifest_round_trips_and_knows_its_files() {
        let m = Manifest { files: Some(["results.json", "data/runs.csv", "odd%\nname"].map(String::from).into()) };
        let back = Manifest::parse(&m.text());
        assert_eq!(back, m);
        assert!(back.is_ours(Path::new("data/runs.csv")) && !back.is_ours(Path::new("data/notes.txt")));
        assert!(back.holds_below(Path::new("data")) && !back.holds_below(Path::new("dat")));
        assert!(!back.holds_below(Path::new(".git")));
    }

    #[test]
    fn a_marker_without_a_list_counts_the_files_study_always_wrote() {
        let m = Manifest::parse(FRESH_MARKER);
        assert!(m.is_ours(Path::new("results.json")) && m.is_ours(Path::new("figures/a.png")));
        assert!(m.is_ours(Path::new("power-shard-0-of-2.part")));
        assert!(!m.is_ours(Path::new("notes.txt")) && !m.is_ours(Path::new("data")));
        assert!(m.holds_below(Path::new("data")) && !m.holds_below(Path::new(".git")));
    }
}
