//! Where each value of a study came from: the files of a study (the file
//! itself and the files it extends, [`super::extends`]) and the mapping of
//! a parsed value's byte span back to its file, so an error names the file
//! where the value was written, with its field and line.
//!
//! Every file is parsed on its own, and its spans are then shifted into
//! one address space: the study file at offset 0 (so a study without
//! `extends` keeps its spans exactly), each base after the one before,
//! one byte apart. A span's start then says which file it is in.

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{locate, ConfigError};

/// One file of a study: the path it was read from (as given, or as the
/// `extends` of the file before resolved it) and its exact text.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StudySource {
    /// The path, used in messages and recorded in the results.
    pub path: PathBuf,
    /// The exact text.
    pub text: String,
}

/// The files of one study, the study file first and then its bases
/// (nearest first), with the offset each file's spans are shifted by.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Origin<'a> {
    files: &'a [StudySource],
}

impl<'a> Origin<'a> {
    /// The files `files` (the study file first; at least one).
    pub(crate) fn new(files: &'a [StudySource]) -> Self {
        debug_assert!(!files.is_empty(), "a study has at least its own file");
        Origin { files }
    }

    /// The files, the study file first.
    pub(crate) fn files(&self) -> &'a [StudySource] {
        self.files
    }

    /// The study file itself.
    pub(crate) fn own(&self) -> &'a StudySource {
        &self.files[0]
    }

    /// The offset of file `index`'s spans: the lengths of the files before
    /// it, each plus one byte.
    pub(crate) fn offset(&self, index: usize) -> usize {
        self.files[..index].iter().map(|f| f.text.len() + 1).sum()
    }

    /// The file a shifted offset is in, and the offset inside that file.
    fn file_at(&self, offset: usize) -> (&'a StudySource, usize) {
        let mut start = 0;
        for file in self.files {
            let end = start + file.text.len();
            if offset <= end {
                return (file, offset - start);
            }
            start = end + 1;
        }
        (self.own(), offset)
    }

    /// `span` (shifted) as the file it is in and the span inside it.
    fn local(&self, span: Range<usize>) -> (&'a StudySource, Range<usize>) {
        let (file, start) = self.file_at(span.start);
        let len = span.end.saturating_sub(span.start);
        (file, start..(start + len).min(file.text.len()))
    }

    /// A parse error about the text at (shifted) `span`, in the file it is in.
    pub(crate) fn parse_at(&self, span: Range<usize>, message: String) -> ConfigError {
        let (file, span) = self.local(span);
        ConfigError::parse_at(&file.path, &file.text, span, message)
    }

    /// A deserialisation error of a value of the merged document, in the
    /// file the value was written in.
    pub(crate) fn toml_error(&self, e: &toml::de::Error) -> ConfigError {
        match e.span() {
            Some(span) => self.parse_at(span, e.message().trim().to_string()),
            None => ConfigError::from_toml(&self.own().path, &self.own().text, e),
        }
    }

    /// The file that writes the field at `path` (dotted, as in messages):
    /// the first of the files, the study file first, whose text has it.
    pub(crate) fn writer_of(&self, path: &str) -> Option<&'a StudySource> {
        self.files.iter().find(|f| sets(&f.text, path))
    }

    /// A semantic error about `field`, located in the first file that
    /// writes it (the study file when none does).
    pub(crate) fn invalid(&self, field: impl Into<String>, message: impl Into<String>) -> ConfigError {
        let field = field.into();
        let file = self.writer_of(&field).unwrap_or(self.own());
        ConfigError::invalid(&file.path, &file.text, field, message)
    }
}

/// Whether `text` writes the field at `path` (or a part of it): the key
/// found is the field or inside it, not only a table above it.
pub(crate) fn sets(text: &str, path: &str) -> bool {
    locate::span_of(text, path)
        .and_then(|span| locate::path_at(text, span.start))
        .is_some_and(|at| at.starts_with(path))
}

/// The path a file's `extends` names, resolved against the file's folder.
pub(crate) fn beside(file: &Path, relative: &str) -> PathBuf {
    match file.parent() {
        Some(dir) => dir.join(relative),
        None => PathBuf::from(relative),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files() -> Vec<StudySource> {
        vec![
            StudySource { path: "a.toml".into(), text: "[x]\ny = 1\n".into() },
            StudySource { path: "b.toml".into(), text: "[x]\nz = 2\nw = 3\n".into() },
        ]
    }

    #[test]
    fn shifted_spans_map_back_to_their_file_and_line() {
        let files = files();
        let origin = Origin::new(&files);
        assert_eq!(origin.offset(0), 0);
        assert_eq!(origin.offset(1), files[0].text.len() + 1);
        // `w` is on line 3 of b.toml.
        let at = origin.offset(1) + files[1].text.find('w').expect("w");
        let e = origin.parse_at(at..at + 1, "bad".into());
        assert_eq!(e.line(), Some(3));
        assert!(e.to_string().starts_with("b.toml:3:1"), "{e}");
        // A span in the first file is unchanged.
        let e = origin.parse_at(4..5, "bad".into());
        assert!(e.to_string().starts_with("a.toml:2:1"), "{e}");
    }

    #[test]
    fn a_field_is_located_in_the_first_file_that_writes_it() {
        let files = files();
        let origin = Origin::new(&files);
        let e = origin.invalid("x.z", "no").to_string();
        assert!(e.starts_with("b.toml:2:1: `x.z`"), "{e}");
        let e = origin.invalid("x.y", "no").to_string();
        assert!(e.starts_with("a.toml:2:1: `x.y`"), "{e}");
        let e = origin.invalid("x.q", "no").to_string();
        assert!(e.starts_with("a.toml: `x.q`"), "{e}");
        assert_eq!(beside(Path::new("studies/e/f.toml"), "../g.toml"), Path::new("studies/e/../g.toml"));
        assert_eq!(beside(Path::new("f.toml"), "g.toml"), Path::new("g.toml"));
    }
}
