//! A streaming structural check of a CSV file before polars parses it.
//!
//! Polars reads well-formed files fast but reports malformed ones vaguely
//! (or not at all: a row with too few fields is silently padded with nulls,
//! duplicate header names are silently renamed). This pass reads the file
//! once through a fixed-size buffer, holding one record at a time, and
//! checks the structure against RFC 4180 (Shafranovich, 2005, *Common Format
//! and MIME Type for Comma-Separated Values (CSV) Files*):
//!
//! - a field is either unquoted (no `"` in it) or enclosed in `"` with inner
//!   quotes doubled, the closing quote followed by a separator or the line end;
//! - every record has as many fields as the header, whose names are distinct;
//! - line ends are LF or CRLF; the text is UTF-8 (a leading BOM is dropped).
//!
//! Every error names the physical line. The pass also records where data rows
//! start (a quoted field may span lines) and which lines are blank, so that a
//! row of the parsed frame can be mapped back to its line.
//!
//! What it holds is bounded: a physical line may have at most [`MAX_LINE`]
//! bytes, a record (a quoted field may span lines) [`MAX_RECORD`], a cell
//! [`MAX_CELL`] and a record [`MAX_COLUMNS`] fields, so a file without line
//! ends or with a huge header is refused after reading a few MiB. A
//! compressed file, an archive, or UTF-16/UTF-32 text is named by its first
//! bytes ([`super::input_file::sniff`]).

use std::fs::File;
use std::io::{BufRead, BufReader, Read};

use super::input_file::{size_text, sniff, Sniffed};

/// The most bytes a physical line may have (without its line end).
pub(crate) const MAX_LINE: usize = 8 << 20;
/// The most bytes a record may have (it may span lines in quoted fields).
pub(crate) const MAX_RECORD: usize = 8 << 20;
/// The most bytes a cell may have.
pub(crate) const MAX_CELL: usize = 1 << 20;
/// The most fields a record may have.
pub(crate) const MAX_COLUMNS: usize = 10_000;

/// Where the data rows of a file are: the header and a map from row to line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Column names in order, unquoted, without the BOM.
    pub header: Vec<String>,
    /// Number of data records (blank lines not counted).
    pub rows: usize,
    /// Data records in file order, each with the number of blank lines
    /// between the header and it; only the records where that number changes
    /// are listed (an empty list: no blank lines among the data).
    pub blanks_before: Vec<(usize, usize)>,
    /// Line map: `(row, line)` pairs at every row whose line is not the line
    /// of the previous row plus one, in row order; row 0 is always listed.
    breakpoints: Vec<(usize, usize)>,
    /// Blank lines after the header that are followed by no data record.
    pub trailing_blanks: usize,
}

impl Layout {
    /// 1-based line on which data row `row` (0-based) starts.
    pub fn line_of(&self, row: usize) -> usize {
        let at = self.breakpoints.partition_point(|&(r, _)| r <= row);
        match at.checked_sub(1).and_then(|i| self.breakpoints.get(i)) {
            Some(&(r, line)) => line + (row - r),
            // Only reachable for an empty map, which `scan` never returns.
            None => row + 2,
        }
    }

    /// Blank lines between the header and data row `row` (0-based).
    pub fn blanks_before_row(&self, row: usize) -> usize {
        let at = self.blanks_before.partition_point(|&(r, _)| r <= row);
        at.checked_sub(1).and_then(|i| self.blanks_before.get(i)).map_or(0, |&(_, b)| b)
    }

    /// Total blank lines among the data rows (not counting trailing ones).
    pub fn inner_blanks(&self) -> usize {
        self.blanks_before.last().map_or(0, |&(_, b)| b)
    }
}

/// A structural fault, with the line it is on; `message` reads after
/// "cannot read as CSV: ".
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Fault {
    /// What is wrong, naming the line.
    pub message: String,
}

fn fault(message: impl Into<String>) -> Fault {
    Fault { message: message.into() }
}

/// How the scanner sits inside a record.
#[derive(Clone, Copy, PartialEq, Eq)]
enum State {
    /// At the start of a field.
    FieldStart,
    /// Inside an unquoted field.
    Unquoted,
    /// Inside a quoted field.
    Quoted,
    /// Just after a quote inside a quoted field: an escaped quote follows,
    /// or the field has ended.
    QuoteInQuoted,
}

/// The record being assembled.
struct Record {
    /// Line on which it starts.
    line: usize,
    /// Fields completed so far.
    fields: usize,
    /// Line on which the open quoted field started.
    quote_line: usize,
    state: State,
    /// Field texts (only kept for the header).
    texts: Option<Vec<Vec<u8>>>,
    current: Vec<u8>,
    /// Bytes of the current field so far.
    cell_len: usize,
    /// Bytes of the record so far.
    len: usize,
}

impl Record {
    fn new(line: usize, keep_text: bool) -> Record {
        Record {
            line,
            fields: 0,
            quote_line: line,
            state: State::FieldStart,
            texts: keep_text.then(Vec::new),
            current: Vec::new(),
            cell_len: 0,
            len: 0,
        }
    }

    fn end_field(&mut self) {
        self.fields += 1;
        self.cell_len = 0;
        if let Some(texts) = &mut self.texts {
            texts.push(std::mem::take(&mut self.current));
        }
    }

    fn push(&mut self, byte: u8) {
        self.cell_len += 1;
        if self.texts.is_some() {
            self.current.push(byte);
        }
    }
}

/// Size of the read buffer: the pass holds at most this plus one record.
const BUFFER: usize = 1 << 18;

/// Checks the structure of the CSV file `file` (read from where it stands)
/// with field separator `separator`. `Ok(Err(fault))` is a malformed file;
/// the outer error an I/O failure.
pub(crate) fn scan(file: &File, separator: u8) -> std::io::Result<Result<Layout, Fault>> {
    scan_reader(BufReader::with_capacity(BUFFER, file), separator)
}

/// Reads one physical line (through its `\n`) into `buf`, at most
/// [`MAX_LINE`] + 2 bytes; `Ok(None)` at the end of the input,
/// `Ok(Some(false))` when the line is longer than [`MAX_LINE`].
fn read_line<R: BufRead>(reader: &mut R, buf: &mut Vec<u8>) -> std::io::Result<Option<bool>> {
    buf.clear();
    // The line, its "\r\n" and one byte more.
    let limit = MAX_LINE + 3;
    let n = reader.by_ref().take(limit as u64).read_until(b'\n', buf)?;
    if n == 0 {
        return Ok(None);
    }
    let content = buf.strip_suffix(b"\n").unwrap_or(buf);
    let content = content.strip_suffix(b"\r").unwrap_or(content);
    Ok(Some(content.len() <= MAX_LINE))
}

/// The fault for a file whose first bytes show it is not UTF-8 text.
fn sniffed_fault(sniffed: Sniffed) -> Fault {
    match sniffed {
        Sniffed::Utf16 => {
            fault("line 1: the file is UTF-16 (a spreadsheet's \"Unicode text\"); save it as \"CSV UTF-8\"")
        }
        Sniffed::Utf32 => fault("line 1: the file is UTF-32; save it as \"CSV UTF-8\""),
        other => fault(format!("the file is {}", other.describe())),
    }
}

/// [`scan`] over any buffered reader.
pub(crate) fn scan_reader<R: BufRead>(mut reader: R, separator: u8) -> std::io::Result<Result<Layout, Fault>> {
    let mut line_buf: Vec<u8> = Vec::new();
    let mut line_no = 0usize;
    let mut header: Option<Vec<String>> = None;
    let mut record: Option<Record> = None;
    let mut rows = 0usize;
    let mut breakpoints: Vec<(usize, usize)> = Vec::new();
    let mut blanks_before: Vec<(usize, usize)> = Vec::new();
    let mut pending_blanks = 0usize;
    let mut blanks_total = 0usize;
    let mut after_header = 0usize;
    let head = reader.fill_buf()?;
    if let Some(sniffed) = sniff(head.strip_prefix(b"\xef\xbb\xbf").unwrap_or(head)) {
        return Ok(Err(sniffed_fault(sniffed)));
    }
    while let Some(within_cap) = read_line(&mut reader, &mut line_buf)? {
        line_no += 1;
        if !within_cap {
            let mac = if line_buf.contains(&b'\r') {
                " (it holds carriage returns (\\r) without line feeds: the file uses old Mac line ends; save it with LF or CRLF line ends)"
            } else {
                "; is it a CSV file with line ends?"
            };
            return Ok(Err(fault(format!(
                "line {line_no} is longer than {} (the most one line may hold){mac}",
                size_text(MAX_LINE as u64)
            ))));
        }
        let mut bytes: &[u8] = &line_buf;
        if line_no == 1 {
            if let Some(rest) = bytes.strip_prefix(b"\xef\xbb\xbf") {
                bytes = rest;
            }
        }
        let had_newline = bytes.last() == Some(&b'\n');
        let content = bytes.strip_suffix(b"\n").unwrap_or(bytes);
        let content = content.strip_suffix(b"\r").unwrap_or(content);

        if record.is_none() {
            if content.is_empty() {
                // A blank line: before the header it is skipped, among the
                // data it is counted.
                if header.is_some() {
                    pending_blanks += 1;
                }
                continue;
            }
            if let Some(cr) = content.iter().position(|&b| b == b'\r') {
                if header.is_none() {
                    return Ok(Err(fault(format!(
                        "line {line_no}: a carriage return (\\r) without a line feed at column {}: the file uses old Mac line ends; save it with LF or CRLF line ends",
                        cr + 1
                    ))));
                }
            }
            record = Some(Record::new(line_no, header.is_none()));
        }
        let Some(rec) = record.as_mut() else { continue };
        // Checking each line is enough: a line end is ASCII, so a record of
        // valid lines is valid.
        if let Err(e) = std::str::from_utf8(content) {
            return Ok(Err(not_utf8(line_no, content, e)));
        }
        if let Err(f) = step(rec, content, separator, line_no) {
            return Ok(Err(f));
        }
        rec.len += content.len() + 1;
        if rec.len > MAX_RECORD {
            return Ok(Err(fault(format!(
                "line {}: the record starting here is longer than {} (the most one record may hold); is a quoted field's closing '\"' missing?",
                rec.line,
                size_text(MAX_RECORD as u64)
            ))));
        }
        if rec.state == State::Quoted {
            // The quoted field continues on the next line.
            if !had_newline {
                return Ok(Err(fault(format!(
                    "line {}: a quoted field opened here is never closed (a '\"' is missing)",
                    rec.quote_line
                ))));
            }
            rec.push(b'\n');
            continue;
        }
        // The record is complete.
        rec.end_field();
        let Some(done) = record.take() else { continue };
        match &header {
            None => {
                let names = header_names(done.texts.unwrap_or_default());
                if let Some(f) = duplicate_names(&names, done.line) {
                    return Ok(Err(f));
                }
                header = Some(names);
                after_header = line_no + 1;
                pending_blanks = 0;
            }
            Some(names) => {
                if done.fields != names.len() {
                    return Ok(Err(ragged(done.line, done.fields, names.len(), separator)));
                }
                if pending_blanks > 0 {
                    blanks_total += pending_blanks;
                    blanks_before.push((rows, blanks_total));
                    pending_blanks = 0;
                }
                // The line the map gives this row so far: one line per row
                // since the last breakpoint.
                let mapped = breakpoints.last().map(|&(r, line)| line + (rows - r));
                if mapped != Some(done.line) {
                    breakpoints.push((rows, done.line));
                }
                rows += 1;
            }
        }
    }
    if let Some(rec) = record {
        // Only a quoted field left open can leave a record unfinished.
        return Ok(Err(fault(format!(
            "line {}: a quoted field opened here is never closed (a '\"' is missing)",
            rec.quote_line
        ))));
    }
    let Some(header) = header else {
        return Ok(Err(fault("the file is empty (no header row)")));
    };
    if breakpoints.is_empty() {
        breakpoints.push((0, after_header));
    }
    Ok(Ok(Layout { header, rows, blanks_before, breakpoints, trailing_blanks: pending_blanks }))
}

/// Feeds the bytes of one physical line (without its line end) to `rec`.
fn step(rec: &mut Record, content: &[u8], separator: u8, line: usize) -> Result<(), Fault> {
    // Fast path: a line with no quote that starts a record.
    if rec.state == State::FieldStart && rec.fields == 0 && rec.texts.is_none() && !content.contains(&b'"') {
        rec.fields += content.iter().filter(|&&b| b == separator).count();
        rec.state = State::Unquoted;
        if rec.fields >= MAX_COLUMNS {
            return Err(too_many_fields(line));
        }
        if content.len() > MAX_CELL {
            if let Some(field) = content.split(|&b| b == separator).position(|cell| cell.len() > MAX_CELL) {
                return Err(cell_fault(line, field + 1));
            }
        }
        return Ok(());
    }
    for (i, &b) in content.iter().enumerate() {
        if rec.cell_len > MAX_CELL {
            return Err(cell_too_long(rec, line));
        }
        match rec.state {
            State::FieldStart | State::Unquoted => {
                if b == separator {
                    rec.end_field();
                    if rec.fields >= MAX_COLUMNS {
                        return Err(too_many_fields(line));
                    }
                    rec.state = State::FieldStart;
                } else if b == b'"' {
                    if rec.state == State::FieldStart {
                        rec.state = State::Quoted;
                        rec.quote_line = line;
                    } else {
                        return Err(fault(format!(
                            "line {line}, column {}: a '\"' inside an unquoted field (field {}); enclose the whole field in quotes and double the quote (\"\")",
                            i + 1,
                            rec.fields + 1
                        )));
                    }
                } else {
                    rec.state = State::Unquoted;
                    rec.push(b);
                }
            }
            State::Quoted => {
                if b == b'"' {
                    rec.state = State::QuoteInQuoted;
                } else {
                    rec.push(b);
                }
            }
            State::QuoteInQuoted => {
                if b == b'"' {
                    rec.state = State::Quoted;
                    rec.push(b'"');
                } else if b == separator {
                    rec.end_field();
                    if rec.fields >= MAX_COLUMNS {
                        return Err(too_many_fields(line));
                    }
                    rec.state = State::FieldStart;
                } else {
                    return Err(fault(format!(
                        "line {line}, column {}: text after the closing quote of field {}; a quoted field must end at a '{}' or the line end",
                        i + 1,
                        rec.fields + 1,
                        separator as char
                    )));
                }
            }
        }
    }
    if rec.cell_len > MAX_CELL {
        return Err(cell_too_long(rec, line));
    }
    if rec.state == State::QuoteInQuoted {
        rec.state = State::Unquoted;
    }
    Ok(())
}

/// The fault for a record with more than [`MAX_COLUMNS`] fields.
fn too_many_fields(line: usize) -> Fault {
    fault(format!(
        "line {line} has more than {MAX_COLUMNS} fields (the most a record may have); keep only the columns the analysis uses"
    ))
}

/// The fault for the current cell of `rec`, on `line`, when it is longer
/// than [`MAX_CELL`]: a quoted cell is named by the line it starts on.
fn cell_too_long(rec: &Record, line: usize) -> Fault {
    let start = if matches!(rec.state, State::Quoted | State::QuoteInQuoted) { rec.quote_line } else { line };
    cell_fault(start, rec.fields + 1)
}

/// The fault for field `field` starting on `line`, longer than [`MAX_CELL`].
fn cell_fault(line: usize, field: usize) -> Fault {
    fault(format!(
        "line {line}, field {field}: the cell is longer than {} (the most one cell may hold)",
        size_text(MAX_CELL as u64)
    ))
}

/// Header names from the header's field texts; a text that is not UTF-8
/// cannot occur (the line was checked), lossy conversion is a formality.
fn header_names(texts: Vec<Vec<u8>>) -> Vec<String> {
    texts.into_iter().map(|t| String::from_utf8_lossy(&t).into_owned()).collect()
}

/// An error for the first repeated non-empty header name.
fn duplicate_names(names: &[String], line: usize) -> Option<Fault> {
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, name) in names.iter().enumerate() {
        if name.is_empty() {
            continue;
        }
        if let Some(first) = seen.insert(name.as_str(), i) {
            return Some(fault(format!(
                "line {line}: the header names column {} twice (columns {} and {}); rename one of them",
                super::shown::quoted(name),
                first + 1,
                i + 1
            )));
        }
    }
    None
}

/// The error for a record with the wrong number of fields.
fn ragged(line: usize, got: usize, want: usize, separator: u8) -> Fault {
    let sep = separator as char;
    let hint = if got > want && separator == b',' {
        " (a value containing ',' must be quoted; decimal commas need --decimal-comma and ';' between fields)"
            .to_string()
    } else if got > want {
        format!(" (a value containing '{sep}' must be quoted)")
    } else {
        String::new()
    };
    fault(format!("line {line} has {got} field(s), the header has {want}{hint}"))
}

/// The error for a line that is not UTF-8.
fn not_utf8(line: usize, content: &[u8], e: std::str::Utf8Error) -> Fault {
    let at = e.valid_up_to();
    let byte = content.get(at).copied().unwrap_or(0);
    let column = String::from_utf8_lossy(&content[..at]).chars().count() + 1;
    fault(format!(
        "line {line}, column {column}: byte 0x{byte:02X} is not UTF-8; save the file as UTF-8 (it may be Latin-1 or Windows-1252)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout(text: &[u8]) -> Result<Layout, Fault> {
        scan_reader(text, b',').expect("reading from memory cannot fail")
    }

    #[test]
    fn lines_records_cells_and_fields_are_capped() {
        let message = |text: &[u8]| layout(text).expect_err("refused").message;
        let mut long = b"a,b\n1,".to_vec();
        long.resize(long.len() + MAX_LINE + 1, b'2');
        assert!(message(&long).starts_with("line 2 is longer than 8 MiB"), "{}", message(&long));
        let mac = [b"a,b\r1,2\r".repeat(MAX_LINE / 8 + 1), b"\n".to_vec()].concat();
        assert!(message(&mac).contains("old Mac line ends"), "{}", message(&mac));
        // Ten quoted cells of 0.9 MiB, each over lines of 1000 bytes: no
        // line and no cell is too long, the record is.
        let cell = format!("\"{}\"", [&"x".repeat(999), "\n"].concat().repeat(900));
        let record = vec![cell; 10].join(",");
        let text = format!("{}\n{record}\n", (0..10).map(|i| format!("c{i}")).collect::<Vec<_>>().join(","));
        let m = message(text.as_bytes());
        assert!(m.starts_with("line 2: the record starting here is longer than 8 MiB"), "{m}");
        let wide = format!("{}\n", vec!["1"; MAX_COLUMNS + 1].join(","));
        assert!(message(wide.as_bytes()).starts_with("line 1 has more than 10000 fields"));
        let fine = format!(
            "{}\n{}\n",
            vec!["c"; MAX_COLUMNS].iter().enumerate().map(|(i, c)| format!("{c}{i}")).collect::<Vec<_>>().join(","),
            vec!["1"; MAX_COLUMNS].join(",")
        );
        assert_eq!(layout(fine.as_bytes()).expect("10000 fields are read").header.len(), MAX_COLUMNS);
    }

    #[test]
    fn plain_file_maps_rows_to_lines() {
        let l = layout(b"a,b\n1,2\n3,4\n").expect("well-formed");
        assert_eq!(l.header, ["a", "b"]);
        assert_eq!(l.rows, 2);
        assert_eq!((l.line_of(0), l.line_of(1)), (2, 3));
        assert_eq!(l.inner_blanks(), 0);
    }

    #[test]
    fn bom_crlf_quotes_and_multi_line_fields() {
        let l = layout(b"\xef\xbb\xbf\"a\",b\r\n\"x\ny\",2\r\n\"q\"\"\",3\r\n5,6").expect("well-formed");
        assert_eq!(l.header, ["a", "b"]);
        assert_eq!(l.rows, 3);
        assert_eq!((l.line_of(0), l.line_of(1), l.line_of(2)), (2, 4, 5));
    }

    #[test]
    fn blank_lines_are_counted() {
        let l = layout(b"\na,b\n1,2\n\n\n3,4\n\n").expect("well-formed");
        assert_eq!(l.rows, 2);
        assert_eq!((l.line_of(0), l.line_of(1)), (3, 6));
        assert_eq!((l.blanks_before_row(0), l.blanks_before_row(1)), (0, 2));
        assert_eq!(l.trailing_blanks, 1);
    }

    #[test]
    fn faults_name_the_line() {
        let e = |t: &[u8]| layout(t).expect_err("malformed").message;
        assert!(e(b"a,b\n1,2\n1,2,3\n").contains("line 3 has 3 field(s), the header has 2"));
        assert!(e(b"a,b\n1\n").contains("line 2 has 1 field(s)"));
        assert!(e(b"a,b,a\n1,2,3\n").contains("'a' twice (columns 1 and 3)"));
        assert!(e(b"a,b\n1,\"2\n").contains("line 2: a quoted field"));
        assert!(e(b"a,b\n1,2\"\n").contains("line 2, column 4"));
        assert!(e(b"a,b\n1,\"2\"x\n").contains("text after the closing quote"));
        assert!(e(b"a,b\n1,\xe92\n").contains("line 2, column 3: byte 0xE9"));
        assert!(e(b"a,b\r1,2\r").contains("old Mac"));
        assert!(e(b"\xff\xfea\0,\0b\0").contains("UTF-16"));
        assert!(e(b"").contains("empty"));
        assert!(e(b"\n\n").contains("empty"));
    }
}
