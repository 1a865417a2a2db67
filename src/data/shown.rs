//! User text (a cell, a level, a column name) as error messages quote it:
//! control characters escaped, so that a NUL byte or a carriage return
//! cannot garble a terminal, and long text cut short, so that a 100 MB cell
//! is not echoed whole to stderr.

/// Characters of user text a message shows before cutting it.
pub const SHOWN_CHARS: usize = 60;

/// `text` in single quotes as a message shows it: see [`shown`].
pub fn quoted(text: &str) -> String {
    format!("'{}'", shown(text))
}

/// `text` as a message shows it: control characters escaped (`\0`, `\t`,
/// `\n`, `\r`, others as `\u{1b}`), and text longer than [`SHOWN_CHARS`]
/// characters cut there and followed by "… (N bytes)".
pub fn shown(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(4 * SHOWN_CHARS));
    for (i, c) in text.chars().enumerate() {
        if i == SHOWN_CHARS {
            out.push_str(&format!("… ({} bytes)", text.len()));
            break;
        }
        match c {
            '\0' => out.push_str("\\0"),
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(quoted("1\u{0}2"), "'1\\02'");
        assert_eq!(shown("a\tb\r\n\u{1b}[31m"), "a\\tb\\r\\n\\u{1b}[31m");
        assert_eq!(shown("y \"score\" ä"), "y \"score\" ä");
    }

    #[test]
    fn long_text_is_cut_with_its_size() {
        let long = "x".repeat(100_000);
        assert_eq!(shown(&long), format!("{}… (100000 bytes)", "x".repeat(SHOWN_CHARS)));
        let exact = "é".repeat(SHOWN_CHARS);
        assert_eq!(shown(&exact), exact);
    }
}
