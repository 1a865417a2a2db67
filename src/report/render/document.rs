//! The report as a list of blocks (headings, paragraphs, lists, tables,
//! figures), written once and rendered twice: as Markdown
//! ([`super::markdown`]) and as HTML ([`super::html`]), so both files carry
//! the same content.

pub use crate::analysis::kinds::table::Align;
/// A table of the report: a kind family's table (or the run's), its caption
/// numbered by the report ("Table 1. …"); the HTML marks it with its
/// `tests` in a `data-tests` attribute.
pub use crate::analysis::kinds::table::KindTable as TableBlock;

/// One block of the report.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading; level 1 is the title, 2 a section, 3 a subsection. `id`
    /// becomes the HTML anchor.
    Heading {
        /// 1–4.
        level: u8,
        /// The heading text.
        text: String,
        /// Anchor name (lowercase letters, digits and `-`).
        id: String,
    },
    /// A paragraph of plain text.
    Paragraph(String),
    /// A bulleted list of plain-text items.
    List(Vec<String>),
    /// A table.
    Table(TableBlock),
    /// A figure: the image at `file` (relative to the report folder) with
    /// its number, title and caption.
    Figure {
        /// Figure number in the report.
        number: usize,
        /// Relative path, e.g. `figures/box_stability.png`.
        file: String,
        /// Short title (the image's alternative text).
        title: String,
        /// What the figure shows.
        caption: String,
        /// Width of the image in pixels.
        width: u32,
        /// Height of the image in pixels.
        height: u32,
    },
    /// A list of links to files of the folder: `(relative path, description)`.
    Files(Vec<(String, String)>),
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Document {
    /// Title (also the HTML `<title>`).
    pub title: String,
    /// The blocks in order.
    pub blocks: Vec<Block>,
}

impl Document {
    /// Appends a heading with an anchor derived from its text.
    pub fn heading(&mut self, level: u8, text: impl Into<String>) {
        let text = text.into();
        let id = anchor(&text);
        self.blocks.push(Block::Heading { level, text, id });
    }

    /// Appends a paragraph (nothing when `text` is empty).
    pub fn paragraph(&mut self, text: impl Into<String>) {
        let text = text.into();
        if !text.trim().is_empty() {
            self.blocks.push(Block::Paragraph(text));
        }
    }

    /// Appends a table.
    pub fn table(&mut self, table: TableBlock) {
        self.blocks.push(Block::Table(table));
    }
}

/// An anchor name for `text`: lowercase ASCII letters and digits, other runs
/// of characters as one `-`.
pub fn anchor(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    while out.ends_with('-') {
        out.pop();
    }
    if out.is_empty() {
        out.push_str("section");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_are_plain() {
        assert_eq!(anchor("Repeated-measures ANOVA (table III)"), "repeated-measures-anova-table-iii");
        assert_eq!(anchor("Cronbach’s α"), "cronbach-s");
        assert_eq!(anchor("αβ"), "section");
    }
}
