//! `report.md`: the [`Document`] as CommonMark with pipe tables (GitHub
//! flavour), readable as plain text too.

use super::document::{Align, Block, Document, TableBlock};

/// The Markdown text of `doc`.
pub fn to_markdown(doc: &Document) -> String {
    let mut out = String::new();
    for block in &doc.blocks {
        match block {
            Block::Heading { level, text, .. } => {
                let hashes = "#".repeat((*level).clamp(1, 6) as usize);
                out.push_str(&format!("{hashes} {}\n\n", escape(text)));
            }
            Block::Paragraph(text) => out.push_str(&format!("{}\n\n", escape(text))),
            Block::List(items) => {
                for item in items {
                    out.push_str(&format!("- {}\n", escape(item)));
                }
                out.push('\n');
            }
            Block::Table(t) => table(&mut out, t),
            Block::Figure { number, file, title, caption, .. } => {
                out.push_str(&format!("![{}]({})\n\n", escape(title), file));
                out.push_str(&format!("*Figure {number}.* {}\n\n", escape(caption)));
            }
            Block::Files(files) => {
                for (file, what) in files {
                    out.push_str(&format!("- [{file}]({file}): {}\n", escape(what)));
                }
                out.push('\n');
            }
        }
    }
    while out.ends_with("\n\n") {
        out.pop();
    }
    out
}

fn table(out: &mut String, t: &TableBlock) {
    if !t.caption.is_empty() {
        out.push_str(&format!("**{}**\n\n", escape(&t.caption)));
    }
    let cells = |row: &[String]| row.iter().map(|c| escape_cell(c)).collect::<Vec<_>>().join(" | ");
    out.push_str(&format!("| {} |\n", cells(&t.header)));
    let rule: Vec<&str> = (0..t.header.len())
        .map(|i| match t.align.get(i) {
            Some(Align::Right) => "---:",
            _ => "---",
        })
        .collect();
    out.push_str(&format!("| {} |\n", rule.join(" | ")));
    for row in &t.rows {
        out.push_str(&format!("| {} |\n", cells(row)));
    }
    out.push('\n');
    if !t.note.is_empty() {
        out.push_str(&format!("*Note.* {}\n\n", escape(&t.note)));
    }
}

/// Escapes what Markdown would read as markup, and nothing else, so the
/// raw file stays readable: a run of `*` or `_` only where it could open
/// emphasis (followed by a non-space; for `_` also not inside a word), `<`
/// before a letter, `/`, `!` or `?` (an HTML tag), `]` before `(` (a link),
/// `#` at the start, and every backslash and backtick. Star ratings such as
/// `0.92***` and "p < .001" are left as they are.
pub fn escape(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c == '*' || c == '_' {
            let mut j = i;
            while j < chars.len() && chars[j] == c {
                j += 1;
            }
            let before = i.checked_sub(1).map(|k| chars[k]);
            let after = chars.get(j).copied();
            let opens = after.is_some_and(|a| !a.is_whitespace());
            let in_word = before.is_some_and(char::is_alphanumeric) && after.is_some_and(char::is_alphanumeric);
            let escape_run =
                if c == '*' { opens } else { opens && !in_word && !before.is_some_and(char::is_alphanumeric) };
            for _ in i..j {
                if escape_run {
                    out.push('\\');
                }
                out.push(c);
            }
            i = j;
            continue;
        }
        let next = chars.get(i + 1).copied();
        let needs = match c {
            '\\' | '`' => true,
            '<' => next.is_some_and(|n| n.is_ascii_alphabetic() || matches!(n, '/' | '!' | '?')),
            ']' => next == Some('('),
            '#' => i == 0,
            _ => false,
        };
        if needs {
            out.push('\\');
        }
        out.push(c);
        i += 1;
    }
    out
}

/// A table cell: escaped, with `|` escaped and line breaks as spaces.
fn escape_cell(text: &str) -> String {
    escape(text).replace('|', "\\|").replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped_but_identifiers_stay_readable() {
        assert_eq!(escape("p < .001 ***"), "p < .001 ***");
        assert_eq!(escape("0.92*** and *bold*"), "0.92*** and \\*bold*");
        assert_eq!(escape("performance_rate"), "performance_rate");
        assert_eq!(escape("_x_"), "\\_x_");
        assert_eq!(escape("<b> [a](b)"), "\\<b> [a\\](b)");
        assert_eq!(escape("[0.1, 0.2]"), "[0.1, 0.2]");
        assert_eq!(escape_cell("a|b"), "a\\|b");
    }

    #[test]
    fn tables_have_a_rule_per_column() {
        let mut doc = Document::default();
        doc.table(TableBlock {
            tests: vec![],
            caption: "T".into(),
            header: vec!["a".into(), "b".into()],
            align: vec![Align::Left, Align::Right],
            rows: vec![vec!["x".into(), "1".into()]],
            note: String::new(),
        });
        let md = to_markdown(&doc);
        assert!(md.contains("| a | b |\n| --- | ---: |\n| x | 1 |"), "{md}");
    }
}
