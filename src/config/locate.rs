//! Where things are in a study file: byte offsets to `line:column`, dotted
//! field paths to byte spans and back.
//!
//! Paths are written as in error messages: table keys joined by `.`, array
//! elements as `[i]`, e.g. `study.conditions.latin_square[2]` or
//! `handover.personalities.leader.epsilon0`. The lookup re-parses the text
//! with `toml::de::DeTable`, which keeps the span of every key and value.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One step of a field path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Segment {
    Key(String),
    Index(usize),
}

/// Splits a path such as `a.b[2].c` into its segments.
pub(crate) fn parse_path(path: &str) -> Vec<Segment> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(open) = rest.find('[') {
            let key = &rest[..open];
            if !key.is_empty() {
                out.push(Segment::Key(key.to_string()));
            }
            rest = &rest[open..];
            while let Some(stripped) = rest.strip_prefix('[') {
                match stripped.find(']') {
                    Some(close) => {
                        if let Ok(i) = stripped[..close].parse::<usize>() {
                            out.push(Segment::Index(i));
                        }
                        rest = &stripped[close + 1..];
                    }
                    None => break,
                }
            }
        } else if !rest.is_empty() {
            out.push(Segment::Key(rest.to_string()));
        }
    }
    out
}

/// 1-based line and column (in characters) of byte `offset` in `text`.
/// Offsets past the end map to the position just after the last character.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    // Step back to a char boundary so slicing cannot fail.
    let mut at = offset;
    while at > 0 && !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

/// The span of the key that names the field at `path` (the span of its value
/// for array elements), or `None` when the path is not in the text.
pub(crate) fn span_of(text: &str, path: &str) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let segments = parse_path(path);
    let mut table: &DeTable<'_> = doc.get_ref();
    let mut value: Option<&DeValue<'_>> = None;
    let mut span: Option<Range<usize>> = None;
    for seg in &segments {
        match seg {
            Segment::Key(k) => {
                let t = match value {
                    None => table,
                    Some(DeValue::Table(t)) => t,
                    Some(_) => return span,
                };
                let (key, v) = t.iter().find(|(key, _)| key.get_ref().as_ref() == k.as_str())?;
                let key_span = key.span();
                // Tables created by a header have no useful key span of their own
                // in some cases: fall back to the value span.
                span = Some(if key_span.is_empty() { v.span() } else { key_span });
                table = t;
                value = Some(v.get_ref());
            }
            Segment::Index(i) => match value {
                Some(DeValue::Array(items)) => {
                    let item = items.get(*i)?;
                    span = Some(item.span());
                    value = Some(item.get_ref());
                }
                _ => return span,
            },
        }
    }
    span
}

/// The dotted path of the innermost key or value whose span contains byte
/// `offset`, or `None` when no key does (e.g. the error is in a comment).
pub(crate) fn path_at(text: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut path = String::new();
    if descend_table(doc.get_ref(), offset, &mut path) {
        Some(path)
    } else {
        None
    }
}

fn contains(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

fn push_key(path: &mut String, key: &str) {
    if !path.is_empty() {
        path.push('.');
    }
    path.push_str(key);
}

fn descend_table(table: &DeTable<'_>, offset: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        let len = path.len();
        push_key(path, key.get_ref());
        if contains(&key.span(), offset) {
            return true;
        }
        if descend_value(value.get_ref(), offset, path) || contains(&value.span(), offset) {
            return true;
        }
        path.truncate(len);
    }
    false
}

fn descend_value(value: &DeValue<'_>, offset: usize, path: &mut String) -> bool {
    match value {
        DeValue::Table(t) => descend_table(t, offset, path),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                if descend_value(item.get_ref(), offset, path) || contains(&item.span(), offset) {
                    return true;
                }
                path.truncate(len);
            }
            false
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "[a]\nx = 1\n[a.b]\ny = [10, 20]\n";

    #[test]
    fn lines_and_columns_are_one_based() {
        assert_eq!(line_column(DOC, 0), (1, 1));
        assert_eq!(line_column(DOC, 4), (2, 1));
        assert_eq!(line_column(DOC, 6), (2, 3));
    }

    #[test]
    fn paths_round_trip_to_lines() {
        let span = span_of(DOC, "a.x").expect("a.x is in the document");
        assert_eq!(line_column(DOC, span.start).0, 2);
        let span = span_of(DOC, "a.b.y[1]").expect("a.b.y[1] is in the document");
        assert_eq!(&DOC[span.clone()], "20");
        assert_eq!(path_at(DOC, span.start).as_deref(), Some("a.b.y[1]"));
        assert!(span_of(DOC, "a.z").is_none());
    }

    #[test]
    fn path_parsing() {
        assert_eq!(
            parse_path("s.l[2][0].k"),
            vec![
                Segment::Key("s".into()),
                Segment::Key("l".into()),
                Segment::Index(2),
                Segment::Index(0),
                Segment::Key("k".into())
            ]
        );
    }
}
