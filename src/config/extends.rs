//! Study-file inheritance: `extends = "PATH"` at the top of a study file
//! makes it "that file with these changes".
//!
//! ```toml
//! extends = "../emotion.toml"   # relative to this file's folder
//!
//! [study]
//! name = "emotion_events"
//! ```
//!
//! The base may itself extend another file, up to [`MAX_DEPTH`] bases. The
//! files are merged as a profile is merged ([`super::profile`]), the
//! extending file over its base: where both hold a table the merge goes on
//! inside it, any other value (a number, a string, an array, an array of
//! tables) replaces the base's. `[profile.NAME]` tables merge the same way,
//! so an extending file has its base's profiles and may change them or add
//! its own; `--profile NAME` is applied to the merged file. Each value
//! keeps the span of the file it was written in ([`super::origin`]), so an
//! error in it names that file, its field and its line.
//!
//! A shipped study read from the binary (`study run emotion_events` from
//! any folder) extends a shipped study: the one named by the stem of the
//! path (`../emotion.toml` → `emotion`), embedded beside it.
//!
//! Errors: `extends` that is not a string, a base that cannot be read (it
//! names the path as resolved), a base that extends a file of the chain
//! again (a cycle), a chain longer than [`MAX_DEPTH`].

use std::path::{Path, PathBuf};

use toml::de::{DeArray, DeTable, DeValue};
use toml::Spanned;

use super::origin::{beside, Origin, StudySource};
use super::{profile, shipped, ConfigError, ModelCatalog};
use crate::data::input_file;

/// The top-level key naming the file a study file extends.
pub const KEY: &str = "extends";

/// The most bases a study file may have (its base, the base's base, …).
pub const MAX_DEPTH: usize = 8;

/// Where the files a study extends are read from.
#[derive(Clone, Copy)]
pub(crate) enum Reader<'c> {
    /// From disk, relative to the folder of the file that extends them.
    Disk,
    /// The catalog's shipped studies: the one named by the stem of the path.
    Shipped(&'c dyn ModelCatalog),
}

/// The files of the study whose own file is `own`: `own` first, then the
/// file it extends, that file's base, and so on.
pub(crate) fn chain(own: StudySource, reader: Reader<'_>) -> Result<Vec<StudySource>, ConfigError> {
    let mut files = vec![own];
    let mut seen = vec![identity(&files[0].path, reader)];
    loop {
        let last = files.last().expect("the chain has its own file");
        let Some(relative) = extends_of(last)? else { return Ok(files) };
        let here = |message: String| ConfigError::invalid(&last.path, &last.text, KEY, message);
        if files.len() > MAX_DEPTH {
            return Err(here(format!(
                "the chain of files extending one another is too deep: at most {MAX_DEPTH} bases ({})",
                chain_names(&files)
            )));
        }
        let base = match reader {
            Reader::Disk => read_disk(last, &relative).map_err(here)?,
            Reader::Shipped(catalog) => read_shipped(&relative, catalog).map_err(here)?,
        };
        let id = identity(&base.path, reader);
        if seen.contains(&id) {
            let mut names = chain_names(&files);
            names.push_str(&format!(" → {}", base.path.display()));
            return Err(here(format!("the files extend one another in a cycle: {names}")));
        }
        seen.push(id);
        files.push(base);
    }
}

/// The value of `file`'s top-level `extends`, if it has one.
fn extends_of(file: &StudySource) -> Result<Option<String>, ConfigError> {
    let root = DeTable::parse(&file.text).map_err(|e| ConfigError::from_toml(&file.path, &file.text, &e))?;
    let Some((_, value)) = root.get_ref().iter().find(|(k, _)| k.get_ref().as_ref() == KEY) else {
        return Ok(None);
    };
    match value.get_ref() {
        DeValue::String(s) if !s.trim().is_empty() => Ok(Some(s.to_string())),
        _ => Err(ConfigError::parse_at(
            &file.path,
            &file.text,
            value.span(),
            "`extends` names the study file this one extends: a path relative to this file's folder, as a string"
                .into(),
        )),
    }
}

/// The base `relative` names beside `file`, read from disk.
fn read_disk(file: &StudySource, relative: &str) -> Result<StudySource, String> {
    let path = beside(&file.path, relative);
    match input_file::read_text(&path, input_file::STUDY_FILE) {
        Ok(text) => Ok(StudySource { path, text }),
        Err(e) => {
            Err(format!("cannot read the study file it extends, \"{relative}\" ({}): {}", path.display(), e.reason()))
        }
    }
}

/// The shipped study the stem of `relative` names.
fn read_shipped(relative: &str, catalog: &dyn ModelCatalog) -> Result<StudySource, String> {
    let name = Path::new(relative).file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    match shipped::by_name(name, catalog) {
        Some(base) => Ok(StudySource { path: base.path(), text: base.text.to_string() }),
        None => Err(format!(
            "a shipped study extends \"{relative}\", and no shipped study is called \"{name}\"; shipped studies: {}",
            shipped::names(catalog)
        )),
    }
}

/// What makes two files of a chain the same file: the canonical path on
/// disk (the path itself when it has none), the path for shipped studies.
fn identity(path: &Path, reader: Reader<'_>) -> PathBuf {
    match reader {
        Reader::Disk => std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        Reader::Shipped(_) => path.to_path_buf(),
    }
}

/// `a → b → c` for messages.
fn chain_names(files: &[StudySource]) -> String {
    files.iter().map(|f| f.path.display().to_string()).collect::<Vec<_>>().join(" → ")
}

/// The merged document of the study's files, each file's spans shifted as
/// [`Origin`] maps them, with `extends` removed; and the span of the study
/// file's own document.
pub(crate) fn merged<'a>(origin: &Origin<'a>) -> Result<(DeTable<'a>, std::ops::Range<usize>), ConfigError> {
    let mut root: Option<DeTable<'a>> = None;
    let mut own_span = 0..0;
    for (index, file) in origin.files().iter().enumerate().rev() {
        let doc = DeTable::parse(&file.text).map_err(|e| ConfigError::from_toml(&file.path, &file.text, &e))?;
        let by = origin.offset(index);
        if index == 0 {
            let span = doc.span();
            own_span = span.start + by..span.end + by;
        }
        let mut table = shift_table(doc.into_inner(), by);
        if let Some(key) = table.keys().find(|k| k.get_ref().as_ref() == KEY).cloned() {
            table.remove(&key);
        }
        match root.as_mut() {
            None => root = Some(table),
            Some(base) => profile::merge(base, table),
        }
    }
    Ok((root.unwrap_or_default(), own_span))
}

fn shift(span: std::ops::Range<usize>, by: usize) -> std::ops::Range<usize> {
    span.start + by..span.end + by
}

fn shift_table(table: DeTable<'_>, by: usize) -> DeTable<'_> {
    if by == 0 {
        return table;
    }
    let mut out = DeTable::new();
    for (key, value) in table {
        let span = shift(key.span(), by);
        out.insert(Spanned::new(span, key.into_inner()), shift_value(value, by));
    }
    out
}

fn shift_value(value: Spanned<DeValue<'_>>, by: usize) -> Spanned<DeValue<'_>> {
    let span = shift(value.span(), by);
    let inner = match value.into_inner() {
        DeValue::Table(t) => DeValue::Table(shift_table(t, by)),
        DeValue::Array(items) => {
            let mut out = DeArray::new();
            for item in items {
                out.push(shift_value(item, by));
            }
            DeValue::Array(out)
        }
        other => other,
    };
    Spanned::new(span, inner)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("study-extends-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("a temporary folder");
        dir
    }

    fn own(path: &Path) -> StudySource {
        StudySource { path: path.to_path_buf(), text: std::fs::read_to_string(path).expect("written") }
    }

    #[test]
    fn a_chain_is_read_relative_to_each_file_and_merged_key_by_key() {
        let d = dir("chain");
        std::fs::create_dir_all(d.join("sub")).expect("sub");
        std::fs::write(d.join("a.toml"), "[x]\ny = 1\nz = [1, 2]\n[x.t]\nk = 1\n").expect("a");
        std::fs::write(d.join("sub/b.toml"), "extends = \"../a.toml\"\n[x]\nz = [3]\n").expect("b");
        std::fs::write(d.join("sub/c.toml"), "extends = \"b.toml\"\n[x.t]\nm = 2\n").expect("c");
        let files = chain(own(&d.join("sub/c.toml")), Reader::Disk).expect("resolves");
        let paths: Vec<_> = files.iter().map(|f| f.path.clone()).collect();
        assert_eq!(paths, [d.join("sub/c.toml"), d.join("sub/b.toml"), d.join("sub/../a.toml")]);
        let origin = Origin::new(&files);
        let (root, _) = merged(&origin).expect("merges");
        let value: toml::Value = serde::Deserialize::deserialize(toml::de::ValueDeserializer::from(Spanned::new(
            0..1,
            DeValue::Table(root),
        )))
        .expect("a value");
        assert_eq!(value["x"]["y"].as_integer(), Some(1));
        assert_eq!(value["x"]["z"].as_array().map(Vec::len), Some(1));
        assert_eq!(value["x"]["t"]["k"].as_integer(), Some(1));
        assert_eq!(value["x"]["t"]["m"].as_integer(), Some(2));
        assert!(value.get("extends").is_none());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn missing_bases_cycles_and_deep_chains_are_errors_at_the_extends_line() {
        let d = dir("errors");
        std::fs::write(d.join("m.toml"), "# a study\nextends = \"nowhere.toml\"\n").expect("m");
        let e = chain(own(&d.join("m.toml")), Reader::Disk).unwrap_err().to_string();
        assert!(e.contains("m.toml:2:1: `extends`") && e.contains("nowhere.toml") && e.contains("no such file"), "{e}");
        std::fs::write(d.join("p.toml"), "extends = \"q.toml\"\n").expect("p");
        std::fs::write(d.join("q.toml"), "extends = \"./p.toml\"\n").expect("q");
        let e = chain(own(&d.join("p.toml")), Reader::Disk).unwrap_err().to_string();
        assert!(e.contains("q.toml:1:1: `extends`") && e.contains("cycle"), "{e}");
        std::fs::write(d.join("s.toml"), "extends = \"s.toml\"\n").expect("s");
        let e = chain(own(&d.join("s.toml")), Reader::Disk).unwrap_err().to_string();
        assert!(e.contains("cycle"), "{e}");
        for i in 0..=MAX_DEPTH + 1 {
            std::fs::write(d.join(format!("d{i}.toml")), format!("extends = \"d{}.toml\"\n", i + 1)).expect("d");
        }
        std::fs::write(d.join(format!("d{}.toml", MAX_DEPTH + 2)), "[x]\n").expect("end");
        let e = chain(own(&d.join("d0.toml")), Reader::Disk).unwrap_err().to_string();
        assert!(e.contains("too deep") && e.contains(&format!("at most {MAX_DEPTH} bases")), "{e}");
        std::fs::write(d.join("d2.toml"), "[x]\n").expect("end earlier");
        assert_eq!(chain(own(&d.join("d0.toml")), Reader::Disk).expect("short enough").len(), 3);
        std::fs::write(d.join("n.toml"), "extends = 3\n").expect("n");
        let e = chain(own(&d.join("n.toml")), Reader::Disk).unwrap_err().to_string();
        assert!(e.contains("n.toml:1:11") && e.contains("as a string"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
