//! `index.html`: the [`Document`] as one self-contained HTML file (inline
//! CSS, no scripts, no external resources); figures are `<img>` elements
//! holding the PNG as a `data:` URI (RFC 2397), with the file inside the
//! report folder named in `data-file` (a figure whose file cannot be read
//! links it by its relative path instead).

use super::document::{Align, Block, Document, TableBlock};

const CSS: &str = "\
body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#1a1a1a;max-width:1200px;margin:2em auto;padding:0 1.5em;line-height:1.45}
h1{font-size:1.8em;border-bottom:2px solid #333;padding-bottom:.2em}
h2{font-size:1.4em;margin-top:2em;border-bottom:1px solid #bbb;padding-bottom:.15em}
h3{font-size:1.15em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0 .3em;font-size:.9em}
caption{text-align:left;font-weight:bold;padding-bottom:.4em}
th,td{padding:.25em .7em;border-bottom:1px solid #ddd;vertical-align:top}
thead th{border-top:2px solid #333;border-bottom:1px solid #333;text-align:left}
tbody tr:last-child td{border-bottom:2px solid #333}
td.num,th.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
p.note{font-size:.85em;color:#444;margin-top:.2em}
figure{margin:1.5em 0 2.2em}
figure img{width:100%;max-width:1100px;height:auto;border:1px solid #ddd}
figcaption{font-size:.9em;max-width:1100px;margin-top:.4em}
section.notes{background:#fff8e5;border-left:4px solid #e69f00;padding:.2em 1em .6em;margin:1em 0}
code{font-size:.95em}
nav ul{columns:2;font-size:.9em}
";

/// The HTML text of `doc`, figures linked by their relative paths.
pub fn to_html(doc: &Document) -> String {
    to_html_embedding(doc, &|_| None)
}

/// The HTML text of `doc`, each figure embedded with the bytes `read` gives
/// for its file (linked by its path when `read` gives none).
pub fn to_html_embedding(doc: &Document, read: &dyn Fn(&str) -> Option<Vec<u8>>) -> String {
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str(&format!("<title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n", escape(&doc.title)));
    // a table of contents from the level-2 headings
    let sections: Vec<(&str, &str)> = doc
        .blocks
        .iter()
        .filter_map(|b| match b {
            Block::Heading { level: 2, text, id } => Some((text.as_str(), id.as_str())),
            _ => None,
        })
        .collect();
    let mut toc_written = false;
    let mut in_notes = false;
    for block in &doc.blocks {
        if let Block::Heading { level, .. } = block {
            if in_notes && *level <= 2 {
                out.push_str("</section>\n");
                in_notes = false;
            }
        }
        match block {
            Block::Heading { level, text, id } => {
                let l = (*level).clamp(1, 6);
                if l == 2 && !toc_written && !sections.is_empty() {
                    out.push_str("<nav><ul>\n");
                    for (t, i) in &sections {
                        out.push_str(&format!("<li><a href=\"#{i}\">{}</a></li>\n", escape(t)));
                    }
                    out.push_str("</ul></nav>\n");
                    toc_written = true;
                }
                if l == 2 && id == "notes" {
                    out.push_str("<section class=\"notes\">\n");
                    in_notes = true;
                }
                out.push_str(&format!("<h{l} id=\"{id}\">{}</h{l}>\n", escape(text)));
            }
            Block::Paragraph(text) => out.push_str(&format!("<p>{}</p>\n", escape(text))),
            Block::List(items) => {
                out.push_str("<ul>\n");
                for item in items {
                    out.push_str(&format!("<li>{}</li>\n", escape(item)));
                }
                out.push_str("</ul>\n");
            }
            Block::Table(t) => table(&mut out, t),
            Block::Figure { number, file, title, caption, width, height } => {
                let source = match read(file) {
                    Some(bytes) => format!(
                        "data:image/png;base64,{}\" data-file=\"{}",
                        crate::shared::base64::encode(&bytes),
                        escape(file)
                    ),
                    None => escape(file),
                };
                out.push_str(&format!(
                    "<figure id=\"figure-{number}\">\n<img src=\"{}\" alt=\"{}\" width=\"{width}\" height=\"{height}\">\n\
                     <figcaption><b>Figure {number}.</b> {}</figcaption>\n</figure>\n",
                    source,
                    escape(title),
                    escape(caption)
                ));
            }
            Block::Files(files) => {
                out.push_str("<ul>\n");
                for (file, what) in files {
                    out.push_str(&format!(
                        "<li><a href=\"{}\"><code>{}</code></a>: {}</li>\n",
                        escape(file),
                        escape(file),
                        escape(what)
                    ));
                }
                out.push_str("</ul>\n");
            }
        }
    }
    if in_notes {
        out.push_str("</section>\n");
    }
    out.push_str("</body>\n</html>\n");
    out
}

fn table(out: &mut String, t: &TableBlock) {
    let tests = t.tests.join(" ");
    if tests.is_empty() {
        out.push_str("<table>\n");
    } else {
        out.push_str(&format!("<table data-tests=\"{}\">\n", escape(&tests)));
    }
    if !t.caption.is_empty() {
        out.push_str(&format!("<caption>{}</caption>\n", escape(&t.caption)));
    }
    let class = |i: usize| match t.align.get(i) {
        Some(Align::Right) => " class=\"num\"",
        _ => "",
    };
    out.push_str("<thead><tr>");
    for (i, h) in t.header.iter().enumerate() {
        out.push_str(&format!("<th{}>{}</th>", class(i), escape(h)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        out.push_str("<tr>");
        for (i, c) in row.iter().enumerate() {
            out.push_str(&format!("<td{}>{}</td>", class(i), escape(c)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
    if !t.note.is_empty() {
        out.push_str(&format!("<p class=\"note\"><i>Note.</i> {}</p>\n", escape(&t.note)));
    }
}

/// Escapes `&`, `<`, `>` and `"` for text and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("p < .001 & \"x\""), "p &lt; .001 &amp; &quot;x&quot;");
    }

    #[test]
    fn tables_are_marked_with_their_tests() {
        let mut doc = Document::default();
        doc.heading(2, "Notes");
        doc.paragraph("n");
        doc.table(TableBlock {
            tests: vec!["pearson".into(), "spearman".into()],
            caption: "c".into(),
            header: vec!["a".into()],
            align: vec![],
            rows: vec![vec!["<1>".into()]],
            note: String::new(),
        });
        let html = to_html(&doc);
        assert!(html.contains("data-tests=\"pearson spearman\""));
        assert!(html.contains("<td>&lt;1&gt;</td>"));
        assert!(html.contains("<section class=\"notes\">") && html.contains("</section>"));
    }
}
