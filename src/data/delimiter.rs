//! The field separator of a delimited text file: named (`--delimiter`) or
//! detected from the header line.
//!
//! Detection counts `,`, `;` and tab outside quoted fields on the first
//! non-blank line (the header, as R's `read.table` and Python's
//! `csv.Sniffer` look at the first lines) and takes the most frequent; a
//! header with none of them (one column) is read as comma-separated. A tie
//! goes to `,`, then tab, then `;`: a header of a comma-separated file very
//! rarely holds tabs or semicolons in its names, and a file that is really
//! separated otherwise has more of its separator than of commas.

use std::io::{BufRead, BufReader, Read};

/// How many bytes of the file the detection reads at most.
const SNIFF_BYTES: u64 = 1 << 20;

/// The separators detection knows, in order of precedence on a tie.
const CANDIDATES: [u8; 3] = [b',', b'\t', b';'];

/// Parses a `--delimiter` value: `,`, `;`, `tab` (or `\t`, or a tab
/// character), `|`, `comma`, `semicolon`, `pipe`; the error lists them.
pub fn parse(text: &str) -> Result<u8, String> {
    match text {
        "," | "comma" => Ok(b','),
        ";" | "semicolon" => Ok(b';'),
        "\t" | "\\t" | "tab" | "TAB" | "tsv" => Ok(b'\t'),
        "|" | "pipe" => Ok(b'|'),
        other => Err(format!(
            "unknown delimiter {}; use ',' (comma), ';' (semicolon), 'tab' or '|' (pipe)",
            super::shown::quoted(other)
        )),
    }
}

/// The name of a separator in messages: `','`, `';'`, `tab`.
pub fn name(separator: u8) -> String {
    match separator {
        b'\t' => "tab".into(),
        other => format!("'{}'", other as char),
    }
}

/// The separator of the text read from `reader` (from where it stands):
/// the most frequent of `,`, tab and `;` outside quotes on the first
/// non-blank line; `,` when there is none.
pub fn detect<R: Read>(reader: R) -> std::io::Result<u8> {
    let mut lines = BufReader::new(reader.take(SNIFF_BYTES));
    let mut line = Vec::new();
    loop {
        line.clear();
        if lines.read_until(b'\n', &mut line)? == 0 {
            return Ok(b',');
        }
        let content = line.strip_prefix(b"\xef\xbb\xbf").unwrap_or(&line);
        if content.iter().any(|b| !b.is_ascii_whitespace() || *b == b'\t') {
            return Ok(most_frequent(content));
        }
    }
}

/// The most frequent candidate separator outside `"`-quoted text of `line`.
fn most_frequent(line: &[u8]) -> u8 {
    let mut counts = [0usize; CANDIDATES.len()];
    let mut quoted = false;
    for &b in line {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted {
            if let Some(i) = CANDIDATES.iter().position(|&c| c == b) {
                counts[i] += 1;
            }
        }
    }
    let mut best = 0;
    for i in 1..CANDIDATES.len() {
        if counts[i] > counts[best] {
            best = i;
        }
    }
    CANDIDATES[best]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_decides() {
        let d = |t: &str| detect(t.as_bytes()).unwrap();
        assert_eq!(d("a,b,c\n1,2,3\n"), b',');
        assert_eq!(d("a\tb\tc\n1\t2\t3\n"), b'\t');
        assert_eq!(d("\n\"a\";\"b\"\n1;2\n"), b';');
        assert_eq!(d("\"x,y\"\t\"z\"\n"), b'\t', "commas inside quotes do not count");
        assert_eq!(d("single\n1\n"), b',');
        assert_eq!(d(""), b',');
        assert_eq!(d("\u{feff}a;b\n"), b';');
        assert_eq!(d("a,b;c\n"), b',', "a tie goes to the comma");
    }

    #[test]
    fn named_delimiters() {
        assert_eq!(parse("tab"), Ok(b'\t'));
        assert_eq!(parse("\\t"), Ok(b'\t'));
        assert_eq!(parse(";"), Ok(b';'));
        assert!(parse("x").unwrap_err().contains("unknown delimiter 'x'"));
        assert_eq!(name(b'\t'), "tab");
        assert_eq!(name(b';'), "';'");
    }
}
