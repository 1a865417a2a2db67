//! Errors of the study file. Each one names the file, the field (as a dotted
//! path such as `handover.personalities.leader.epsilon0`) and, when the field
//! is in the text, its line and column, so a user knows exactly what to fix.

use std::fmt;
use std::path::{Path, PathBuf};

use super::locate;

/// A position in a study file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, counted in characters.
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Formats `path[:line:column]`.
fn at(path: &Path, location: &Option<Location>) -> String {
    match location {
        Some(l) => format!("{}:{l}", path.display()),
        None => path.display().to_string(),
    }
}

/// Formats `` `field`: `` or nothing.
fn field_prefix(field: &Option<String>) -> String {
    match field {
        Some(f) => format!("`{f}`: "),
        None => String::new(),
    }
}

/// Everything that can be wrong with a study file.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read: missing, not a regular file (a folder,
    /// a FIFO, a device), too large, compressed or not UTF-8 text.
    #[error(transparent)]
    Io(crate::data::input_file::InputError),
    /// Nothing is at the path and it names no shipped study.
    #[error("{}: {message}", path.display())]
    NotFound {
        /// The path as given.
        path: PathBuf,
        /// What was looked for and the shipped studies.
        message: String,
    },
    /// The text is not valid TOML or does not have the study file's shape
    /// (unknown key, missing key, wrong type).
    #[error("{}: {}{message}", at(path, location), field_prefix(field))]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where the problem is, when the parser could tell.
        location: Option<Location>,
        /// The field concerned, as a dotted path, when known.
        field: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A value is well-formed but not acceptable (out of range, inconsistent
    /// with another field).
    #[error("{}: `{field}`: {message}", at(path, location))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Where the field is, when it is in the text.
        location: Option<Location>,
        /// The field concerned, as a dotted path.
        field: String,
        /// What is wrong and what is accepted.
        message: String,
    },
}

impl ConfigError {
    /// The dotted path of the field concerned, when known.
    pub fn field(&self) -> Option<&str> {
        match self {
            ConfigError::Io { .. } | ConfigError::NotFound { .. } => None,
            ConfigError::Parse { field, .. } => field.as_deref(),
            ConfigError::Invalid { field, .. } => Some(field),
        }
    }

    /// The line and column concerned, when known.
    pub fn location(&self) -> Option<Location> {
        match self {
            ConfigError::Io { .. } | ConfigError::NotFound { .. } => None,
            ConfigError::Parse { location, .. } | ConfigError::Invalid { location, .. } => *location,
        }
    }

    /// The line concerned, when known.
    pub fn line(&self) -> Option<usize> {
        self.location().map(|l| l.line)
    }

    /// Converts a `toml` deserialisation error: its byte span becomes a
    /// line and column, and the key at that span becomes the field.
    pub(crate) fn from_toml(path: &Path, text: &str, err: &toml::de::Error) -> Self {
        Self::parse_error(path, text, err.span(), err.message().trim().to_string())
    }

    /// A parse error with `message` (one line, in serde's wording) about the
    /// text at byte `span`, as [`ConfigError::from_toml`] makes one.
    pub(crate) fn parse_at(path: &Path, text: &str, span: std::ops::Range<usize>, message: String) -> Self {
        Self::parse_error(path, text, Some(span), message)
    }

    fn parse_error(path: &Path, text: &str, span: Option<std::ops::Range<usize>>, message: String) -> Self {
        let (location, field) = match &span {
            Some(span) => {
                let (line, column) = locate::line_column(text, span.start);
                (Some(Location { line, column }), locate::path_at(text, span.start))
            }
            None => (None, None),
        };
        // The toml message is one line; keep only that (its Display adds a
        // source excerpt we replace by line:column).
        let mut message = with_suggestion(message);
        if message == "duplicate key" {
            // Name the key: the span covers it.
            let key = span.and_then(|span| text.get(span)).map(str::trim).filter(|k| !k.is_empty() && k.len() < 200);
            if let Some(key) = key.filter(|k| !k.contains('\n')) {
                message = format!("duplicate key `{key}`");
            }
        }
        // serde names the field of "unknown field `x`" and "missing field
        // `x`" messages; other messages quote tokens, not fields.
        let names_field = message.starts_with("unknown field") || message.starts_with("missing field");
        let field = field.or_else(|| names_field.then(|| backticked(&message)).flatten());
        ConfigError::Parse { path: path.to_path_buf(), location, field, message }
    }

    /// A semantic error about `field`, located in `text` when the field is there.
    pub(crate) fn invalid(path: &Path, text: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        let field = field.into();
        let location = locate::span_of(text, &field).map(|span| {
            let (line, column) = locate::line_column(text, span.start);
            Location { line, column }
        });
        ConfigError::Invalid { path: path.to_path_buf(), location, field, message: message.into() }
    }
}

/// Adds "; did you mean `NAME`?" to serde's "unknown field `X`, expected one
/// of `a`, `b`, …" and "unknown variant `X`, expected …" messages, choosing
/// among the expected names the one closest to `X`.
fn with_suggestion(message: String) -> String {
    if !(message.starts_with("unknown field") || message.starts_with("unknown variant")) {
        return message;
    }
    let words = all_backticked(&message);
    let Some((word, expected)) = words.split_first() else { return message };
    match crate::data::suggest::closest(word, expected.iter().copied()) {
        Some(close) => format!("{message}; did you mean `{close}`?"),
        None => message,
    }
}

/// Every `` `word` `` of a message, in order.
fn all_backticked(message: &str) -> Vec<&str> {
    message.split('`').skip(1).step_by(2).collect()
}

/// The first `` `word` `` of a message (serde names the offending field that way).
fn backticked(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}
