//! A tidy table: a polars frame plus where it came from, with column access
//! that names the row, the line and the column of any bad cell.
//!
//! A CSV file is first checked structurally by a streaming pass
//! ([`super::scan`]: ragged rows, stray quotes, duplicate header names,
//! non-UTF-8 bytes, each named by its line), then parsed by polars with every
//! column as text, and converted here, so that a cell that is not a number is
//! reported exactly; a frame built in memory (a simulated cohort) is wrapped
//! as it is. Both go through the same analysis.

use std::collections::HashMap;
use std::io::{Seek, SeekFrom};
use std::path::{Path, PathBuf};

use polars::prelude::*;

use super::input_file;
use super::scan::{self, Layout};
use super::shown::{quoted, shown};
use crate::data::error::{DataError, DataResult};

/// Cells that stand for a missing value (after trimming white space): R's
/// `NA`, pandas' `NaN`/`nan`, spreadsheets' `#N/A`, databases' `NULL`.
const MISSING_MARKERS: [&str; 8] = ["", "NA", "NaN", "nan", "N/A", "#N/A", "NULL", "null"];

/// Column names a "no column" message lists before cutting the list.
const LISTED_COLUMNS: usize = 40;

/// How the cells of a CSV file are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CsvFormat {
    /// Numbers use a decimal comma (`3,5`), as spreadsheets in many locales
    /// export them; fields are then separated by `;`. Off: a decimal point
    /// and `,` between fields.
    pub decimal_comma: bool,
    /// The field separator (`--delimiter`); `None`: `;` with decimal
    /// commas, else detected from the header line ([`super::delimiter`]).
    pub delimiter: Option<u8>,
}

impl CsvFormat {
    /// The field separator: the one named, else `;` with decimal commas,
    /// `,` otherwise (before detection).
    pub fn separator(&self) -> u8 {
        match self.delimiter {
            Some(d) => d,
            None if self.decimal_comma => b';',
            None => b',',
        }
    }
}

/// A table of named columns. Rows are numbered from 1 for the first data row;
/// [`Table::line`] gives the line of the file a row is on.
pub struct Table {
    source: PathBuf,
    frame: DataFrame,
    format: CsvFormat,
    /// Where the rows are in the file; `None` for a frame built in memory.
    layout: Option<Layout>,
    /// The file line of every row of a frame built from a file's rows (a
    /// melted wide file); overrides `layout`.
    lines: Option<Vec<usize>>,
    /// The workbook sheet the rows come from ([`super::workbook`]); its
    /// rows' "lines" are the spreadsheet's row numbers.
    sheet: Option<String>,
}

impl Table {
    /// Reads the CSV file at `path`: header row required, UTF-8 (a BOM is
    /// dropped), comma-separated, LF or CRLF line ends, fields optionally
    /// quoted with `"`. Blank lines are skipped. See [`Table::read_csv_with`].
    pub fn read_csv(path: &Path) -> DataResult<Table> {
        Table::read_csv_with(path, CsvFormat::default())
    }

    /// Reads the CSV file at `path` written in `format`.
    ///
    /// Errors ([`DataError::Data`], prefixed "cannot read as CSV" for the
    /// structure) name the line: a row with more or fewer fields than the
    /// header, a `"` inside an unquoted field, a quoted field never closed,
    /// a byte that is not UTF-8, a header naming a column twice, an empty
    /// file, a header without data rows; with decimal commas, a header
    /// separated by `,` instead of `;`.
    ///
    /// The file is opened through [`input_file::open`] (a regular file of at
    /// most [`input_file::CSV_FILE`]'s cap) and read by both passes through
    /// the same handle.
    pub fn read_csv_with(path: &Path, format: CsvFormat) -> DataResult<Table> {
        let mut file = input_file::open(path, input_file::CSV_FILE)?.file;
        let structure = |message: String| DataError::data(path, format!("cannot read as CSV: {message}"));
        let mut format = format;
        if format.delimiter.is_none() && !format.decimal_comma {
            let detected = super::delimiter::detect(&file).map_err(|e| DataError::io(path, e))?;
            file.seek(SeekFrom::Start(0)).map_err(|e| DataError::io(path, e))?;
            format.delimiter = Some(detected);
        }
        let layout = scan::scan(&file, format.separator())
            .map_err(|e| DataError::io(path, e))?
            .map_err(|fault| structure(fault.message))?;
        if format.decimal_comma && layout.header.len() == 1 && layout.header[0].contains(',') {
            return Err(structure(
                "with --decimal-comma the fields must be separated by ';' (as spreadsheets export them with decimal commas), but the header has ',' and no ';'"
                    .into(),
            ));
        }
        if layout.rows == 0 {
            return Err(DataError::data(path, "the file has a header but no data rows"));
        }
        file.seek(SeekFrom::Start(0)).map_err(|e| DataError::io(path, e))?;
        let parse = CsvParseOptions::default().with_separator(format.separator());
        let frame = CsvReadOptions::default()
            .with_has_header(true)
            .with_infer_schema_length(Some(0))
            .with_parse_options(parse)
            .into_reader_with_file_handle(file)
            .finish()
            .map_err(|e| structure(e.to_string()))?;
        let frame = drop_blank_rows(frame, &layout).map_err(structure)?;
        if frame.width() != layout.header.len() {
            return Err(structure(format!(
                "the header has {} columns but {} were read",
                layout.header.len(),
                frame.width()
            )));
        }
        let mut table =
            Table { source: path.to_path_buf(), frame, format, layout: Some(layout), lines: None, sheet: None };
        table.use_scanned_names();
        Ok(table)
    }

    /// Wraps a frame built in memory; `source` names it in error messages.
    pub fn from_frame(source: impl Into<PathBuf>, frame: DataFrame) -> Table {
        Table { source: source.into(), frame, format: CsvFormat::default(), layout: None, lines: None, sheet: None }
    }

    /// Wraps a frame made from the rows of the file `source`, row `i`
    /// coming from line `lines[i]` (errors name that line).
    /// `format` is how its cells are written (decimal commas).
    pub fn with_lines(source: impl Into<PathBuf>, frame: DataFrame, format: CsvFormat, lines: Vec<usize>) -> Table {
        Table { source: source.into(), frame, format, layout: None, lines: Some(lines), sheet: None }
    }

    /// Wraps a frame read from sheet `sheet` of the workbook `source`, row
    /// `i` being the spreadsheet's row `rows[i]` (errors name the sheet and
    /// that row).
    pub fn from_sheet(source: impl Into<PathBuf>, frame: DataFrame, sheet: String, rows: Vec<usize>) -> Table {
        let format = CsvFormat::default();
        Table { source: source.into(), frame, format, layout: None, lines: Some(rows), sheet: Some(sheet) }
    }

    /// A frame made from this table's rows, row `i` coming from line (or
    /// spreadsheet row) `lines[i]`: the same source, format and sheet.
    pub fn relined(&self, frame: DataFrame, lines: Vec<usize>) -> Table {
        Table { lines: Some(lines), layout: None, frame, ..self.same_origin() }
    }

    /// An empty table of the same origin (source, format, sheet).
    fn same_origin(&self) -> Table {
        Table {
            source: self.source.clone(),
            frame: DataFrame::empty(),
            format: self.format,
            layout: None,
            lines: None,
            sheet: self.sheet.clone(),
        }
    }

    /// Reads the data file at `path`: a workbook's sheet when its name ends
    /// in a workbook extension ([`super::workbook::WorkbookFormat::of`];
    /// `sheet` names the sheet, default the first), else delimited text
    /// written in `format` ([`Table::read_csv_with`]). A sheet named for a
    /// text file, and decimal commas or a delimiter for a workbook, are
    /// errors naming the flag.
    pub fn read_input(path: &Path, format: CsvFormat, sheet: Option<&str>) -> DataResult<Table> {
        match super::workbook::WorkbookFormat::of(path) {
            Some(book) => {
                super::workbook::check_text_options(format).map_err(|m| DataError::data(path, m))?;
                super::workbook::read(path, book, sheet)
            }
            None if sheet.is_some() => Err(DataError::data(
                path,
                "--sheet picks a sheet of a workbook (.xlsx, .xlsm, .xlsb, .xls, .ods); this file is read as delimited text",
            )),
            None => Table::read_csv_with(path, format),
        }
    }

    /// The workbook sheet the table was read from (`None` for a text file
    /// or a frame built in memory).
    pub fn sheet(&self) -> Option<&str> {
        self.sheet.as_deref()
    }

    /// How the cells were written.
    pub fn format(&self) -> CsvFormat {
        self.format
    }

    /// Where the table came from (a file path or the name of a simulated table).
    pub fn source(&self) -> &Path {
        &self.source
    }

    /// The underlying frame.
    pub fn frame(&self) -> &DataFrame {
        &self.frame
    }

    /// Number of data rows.
    pub fn height(&self) -> usize {
        self.frame.height()
    }

    /// Column names in order.
    pub fn column_names(&self) -> Vec<String> {
        self.frame.get_column_names().iter().map(|s| s.to_string()).collect()
    }

    /// The 1-based line of the file on which data row `row` (0-based)
    /// starts; for a frame built in memory, the line it has when written as
    /// CSV with a header (`row + 2`).
    pub fn line(&self, row: usize) -> usize {
        if let Some(line) = self.lines.as_ref().and_then(|lines| lines.get(row)) {
            return *line;
        }
        match &self.layout {
            Some(layout) => layout.line_of(row),
            None => row + 2,
        }
    }

    /// The cells of column `name` as text (numbers are formatted); a missing
    /// cell is an error naming its row.
    pub fn text_column(&self, name: &str) -> DataResult<Vec<String>> {
        let text = self.string_cells(name)?;
        let cells = text.str().map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))?;
        cells
            .iter()
            .enumerate()
            .map(|(i, cell)| match cell.map(str::trim) {
                Some(t) if !MISSING_MARKERS.contains(&t) => Ok(t.to_string()),
                _ => Err(self.cell_error(i, name, "empty value")),
            })
            .collect()
    }

    /// The cells of column `name` as text, with `None` for empty or missing cells.
    pub fn optional_text_column(&self, name: &str) -> DataResult<Vec<Option<String>>> {
        let mut out = Vec::with_capacity(self.height());
        self.visit_text(name, |cell| out.push(cell.map(str::to_string)))?;
        Ok(out)
    }

    /// Calls `visit` with every cell of column `name` in row order, as
    /// trimmed text, `None` for an empty or missing cell (`NA`, `NaN`, …).
    /// Numbers of a frame built in memory are formatted as the CSV writer
    /// writes them (polars formats both with the shortest text that reads
    /// back as the same number), so a table and its CSV file give the same
    /// cells.
    pub fn visit_text(&self, name: &str, mut visit: impl FnMut(Option<&str>)) -> DataResult<()> {
        let text = self.string_cells(name)?;
        let cells = text.str().map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))?;
        for cell in cells.iter() {
            visit(cell.map(str::trim).filter(|t| !MISSING_MARKERS.contains(t)));
        }
        Ok(())
    }

    /// The distinct cells of column `name` in order of first appearance and,
    /// per row, the index of its cell among them, `None` for an empty or
    /// missing cell: [`Table::optional_text_column`] without a string per row.
    pub fn optional_coded_column(&self, name: &str) -> DataResult<(Vec<String>, Vec<Option<u32>>)> {
        let text = self.string_cells(name)?;
        let cells = text.str().map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))?;
        let mut index: HashMap<&str, u32> = HashMap::new();
        let mut names: Vec<String> = Vec::new();
        let mut codes = Vec::with_capacity(cells.len());
        for cell in cells.iter() {
            let Some(t) = cell.map(str::trim).filter(|t| !MISSING_MARKERS.contains(t)) else {
                codes.push(None);
                continue;
            };
            let code = match index.get(t) {
                Some(&c) => c,
                None => {
                    let c = u32::try_from(names.len()).map_err(|_| {
                        DataError::data(&self.source, format!("column '{name}' has more than 2³² distinct values"))
                    })?;
                    index.insert(t, c);
                    names.push(t.to_string());
                    c
                }
            };
            codes.push(Some(code));
        }
        Ok((names, codes))
    }

    /// The distinct cells of text column `name` in order of first appearance
    /// and, per row, the index of its cell among them: [`Table::text_column`]
    /// without a string per row. A missing cell is an error naming its row.
    pub(crate) fn coded_column(&self, name: &str) -> DataResult<(Vec<String>, Vec<u32>)> {
        let (names, codes) = self.optional_coded_column(name)?;
        let codes = codes
            .into_iter()
            .enumerate()
            .map(|(i, c)| c.ok_or_else(|| self.cell_error(i, name, "empty value")))
            .collect::<DataResult<Vec<u32>>>()?;
        Ok((names, codes))
    }

    /// The cells of column `name` as numbers. An empty or missing cell (`NA`,
    /// `NaN`, …) and a cell that is not a finite number are errors naming the
    /// row, the line and the column; a decimal comma gets a hint (or, with
    /// [`CsvFormat::decimal_comma`], is read).
    pub fn numeric_column(&self, name: &str) -> DataResult<Vec<f64>> {
        self.numeric_cells(
            name,
            |i, v| match v {
                Some(x) if x.is_finite() => Ok(x),
                _ => Err(self.cell_error(i, name, "missing or non-finite value")),
            },
            |i, t| {
                let shown =
                    if t.is_empty() { "empty value".to_string() } else { format!("missing value {}", quoted(t)) };
                Err(self.cell_error(
                    i,
                    name,
                    &format!(
                        "{shown}; with --missing fail a missing value is an error (the default, --missing listwise, \
                         leaves out the participant's rows of the analyses that use the cell, and says so)"
                    ),
                ))
            },
            |x| x,
        )
    }

    /// The cells of column `name` as numbers, `None` for an empty or
    /// missing cell (`NA`, `NaN`, …: [`MISSING_MARKERS`]); a cell that is
    /// neither a number nor missing is an error as in
    /// [`Table::numeric_column`].
    pub fn optional_numeric_column(&self, name: &str) -> DataResult<Vec<Option<f64>>> {
        self.numeric_cells(
            name,
            |i, v| match v {
                Some(x) if x.is_finite() => Ok(Some(x)),
                Some(x) if x.is_nan() => Ok(None),
                None => Ok(None),
                Some(_) => Err(self.cell_error(i, name, "non-finite value")),
            },
            |_, _| Ok(None),
            Some,
        )
    }

    /// The cells of column `name` read one way for both accessors: a numeric
    /// column's values (null as `None`) through `stored`; a text column's
    /// cells trimmed, a missing marker ([`MISSING_MARKERS`]) through
    /// `missing`, any other cell parsed ([`parse_cell`], decimal comma as the
    /// format says) and passed to `parsed`.
    fn numeric_cells<T>(
        &self,
        name: &str,
        stored: impl Fn(usize, Option<f64>) -> DataResult<T>,
        missing: impl Fn(usize, &str) -> DataResult<T>,
        parsed: impl Fn(f64) -> T,
    ) -> DataResult<Vec<T>> {
        let column = self.column(name)?;
        if column.dtype().is_primitive_numeric() {
            let values = column
                .cast(&DataType::Float64)
                .map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))?;
            let values = values.f64().map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))?;
            return values.iter().enumerate().map(|(i, v)| stored(i, v)).collect();
        }
        let text = column.str().map_err(|_| {
            DataError::data(&self.source, format!("column '{name}' holds {}, not numbers", column.dtype()))
        })?;
        let decimal_comma = self.format.decimal_comma;
        text.iter()
            .enumerate()
            .map(|(i, cell)| {
                let t = cell.map(str::trim).unwrap_or("");
                if MISSING_MARKERS.contains(&t) {
                    return missing(i, t);
                }
                parse_cell(t, decimal_comma).map(&parsed).map_err(|why| self.cell_error(i, name, &why))
            })
            .collect()
    }

    /// The field separator the file was read with (`,` for a frame built
    /// in memory).
    pub fn separator(&self) -> u8 {
        self.format.separator()
    }

    /// Column `name` cast to text.
    fn string_cells(&self, name: &str) -> DataResult<Column> {
        self.column(name)?
            .cast(&DataType::String)
            .map_err(|e| DataError::data(&self.source, format!("column '{name}': {e}")))
    }

    fn column(&self, name: &str) -> DataResult<&Column> {
        self.frame.column(name).map_err(|_| DataError::data(&self.source, self.no_column_message(name)))
    }

    /// "no column …; the columns are: …" with a hint at the likely cause.
    fn no_column_message(&self, name: &str) -> String {
        let names = self.column_names();
        let mut listed: Vec<String> = names.iter().take(LISTED_COLUMNS).map(|n| shown(n)).collect();
        if names.len() > LISTED_COLUMNS {
            listed.push(format!("… ({} columns)", names.len()));
        }
        let mut message = format!("no column {}; the columns are: {}", quoted(name), listed.join(", "));
        if let Some(padded) = names.iter().find(|n| n.trim() == name) {
            message.push_str(&format!(" ({} has spaces around its name)", quoted(padded)));
        } else if let Some(close) = super::suggest::closest(name, names.iter().map(String::as_str)) {
            message.push_str(&format!("; did you mean {}?", quoted(close)));
        } else if names.len() == 1 && names[0].contains(';') && !self.format.decimal_comma {
            message.push_str(
                " (the header is one column containing ';': for a file with ';' between fields and decimal commas, pass --decimal-comma)",
            );
        } else if names.len() == 1 && names[0].contains('\t') {
            message.push_str(" (the header is one column containing tabs: the file is tab-separated; save it as CSV)");
        }
        message
    }

    fn cell_error(&self, row: usize, column: &str, what: &str) -> DataError {
        let at = match &self.sheet {
            Some(sheet) => format!("sheet {}, row {}", quoted(sheet), self.line(row)),
            None => format!("line {}", self.line(row)),
        };
        DataError::data(&self.source, format!("row {} ({at}), column '{column}': {what}", row + 1))
    }

    /// Names the columns as the structural check read the header: RFC 4180
    /// unquoted (`"y ""score"""` is `y "score"`, which polars reads as
    /// `y ""score""`) and without a byte-order mark. An empty name keeps the
    /// name polars gave it.
    fn use_scanned_names(&mut self) {
        let Some(layout) = &self.layout else { return };
        let names: Vec<String> = self
            .frame
            .get_column_names()
            .iter()
            .zip(&layout.header)
            .map(|(read, scanned)| if scanned.is_empty() { read.to_string() } else { scanned.clone() })
            .collect();
        // Fails only for names that are not distinct, which the duplicate
        // check of the scan rules out; the frame keeps polars' names then.
        let _ = self.frame.set_column_names(&names);
    }
}

/// Removes the rows polars made of blank lines, so that the frame holds
/// exactly the data records of `layout`. Polars keeps blank lines between
/// data rows as rows of nulls and may keep some trailing ones.
fn drop_blank_rows(frame: DataFrame, layout: &Layout) -> Result<DataFrame, String> {
    let height = frame.height();
    let inner = layout.inner_blanks();
    if height == layout.rows {
        return Ok(frame);
    }
    let kept_trailing = height.checked_sub(layout.rows + inner).filter(|&t| t <= layout.trailing_blanks);
    let Some(kept_trailing) = kept_trailing else {
        return Err(format!("{height} rows were parsed but the file has {} data rows", layout.rows));
    };
    let frame = frame.slice(0, height - kept_trailing);
    if inner == 0 {
        return Ok(frame);
    }
    let mut mask = vec![false; frame.height()];
    for row in 0..layout.rows {
        let at = row + layout.blanks_before_row(row);
        match mask.get_mut(at) {
            Some(m) => *m = true,
            None => return Err("blank lines could not be aligned with the parsed rows".into()),
        }
    }
    let mask = BooleanChunked::from_slice(PlSmallStr::from_static("keep"), &mask);
    frame.filter(&mask).map_err(|e| e.to_string())
}

/// Parses a trimmed, non-missing cell; the error says why it is not a number.
fn parse_cell(text: &str, decimal_comma: bool) -> Result<f64, String> {
    if decimal_comma {
        if text.contains('.') {
            return Err(format!(
                "{} contains '.', which --decimal-comma does not read (a thousands separator? write the number without it)",
                quoted(text)
            ));
        }
        let point = text.replacen(',', ".", 1);
        return parse_number(&point).ok_or_else(|| not_a_number_message(text, &point));
    }
    parse_number(text).ok_or_else(|| not_a_number_message(text, text))
}

/// Parses a decimal number; infinities and NaN are not numbers here.
fn parse_number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The message for a cell that is not a number (`parsed` is the text that
/// was parsed), with a hint for decimal commas and thousands separators.
fn not_a_number_message(text: &str, parsed: &str) -> String {
    let shown = quoted(text);
    if parsed.parse::<f64>().is_ok_and(|x| x.is_infinite()) {
        return format!("{shown} is not a finite number");
    }
    if is_iso_date(text) {
        return format!("{shown} is a date, not a number (a date is read as a label)");
    }
    let mut parts = text.splitn(2, ',');
    let (Some(whole), Some(fraction)) = (parts.next(), parts.next()) else {
        return format!("{shown} is not a number");
    };
    let digits = whole.strip_prefix('-').unwrap_or(whole);
    let comma_number = !digits.is_empty()
        && digits.chars().all(|c| c.is_ascii_digit())
        && !fraction.is_empty()
        && fraction.chars().all(|c| c.is_ascii_digit());
    if !comma_number || parsed != text {
        return format!("{shown} is not a number");
    }
    let point = text.replacen(',', ".", 1);
    if fraction.len() == 3 && digits.len() <= 3 {
        // "1,005": a thousands separator as likely as a decimal comma.
        format!(
            "{shown} is not a number: a thousands separator (write {}) or a decimal comma (write {point}, or pass --decimal-comma for a file with ';' between fields)?",
            text.replacen(',', "", 1)
        )
    } else {
        format!(
            "{shown} is not a number (decimal commas are not read: write {point}, or pass --decimal-comma for a file with ';' between fields)"
        )
    }
}

/// Whether `text` starts with an ISO 8601 date, `YYYY-MM-DD` (as a
/// workbook's date cells are read).
fn is_iso_date(text: &str) -> bool {
    let b = text.as_bytes();
    b.len() >= 10
        && b[4] == b'-'
        && b[7] == b'-'
        && [0, 1, 2, 3, 5, 6, 8, 9].iter().all(|&i| b[i].is_ascii_digit())
        && (b.len() == 10 || b[10] == b'T')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_parse_and_non_numbers_do_not() {
        assert_eq!(parse_number("1.5"), Some(1.5));
        assert_eq!(parse_number("-2e3"), Some(-2000.0));
        assert_eq!(parse_number("abc"), None);
        assert_eq!(parse_number("inf"), None);
    }

    #[test]
    fn decimal_comma_gets_a_hint() {
        assert!(not_a_number_message("3,5", "3,5").contains("write 3.5"));
        assert!(!not_a_number_message("a,b", "a,b").contains("write"));
        assert!(not_a_number_message("1e999", "1e999").contains("not a finite number"));
        assert_eq!(
            not_a_number_message("2024-03-05", "2024-03-05"),
            "'2024-03-05' is a date, not a number (a date is read as a label)"
        );
        assert!(not_a_number_message("2024-03-05T10:00:00", "2024-03-05T10:00:00").contains("is a date"));
        assert!(!not_a_number_message("2024-03-055", "2024-03-055").contains("date"));
        let thousands = not_a_number_message("1,005", "1,005");
        assert!(
            thousands.contains("thousands separator (write 1005)") && thousands.contains("write 1.005"),
            "{thousands}"
        );
        assert!(not_a_number_message("1\u{0}2", "1\u{0}2").starts_with("'1\\02'"));
    }

    #[test]
    fn decimal_comma_cells() {
        assert_eq!(parse_cell("3,5", true), Ok(3.5));
        assert_eq!(parse_cell("-0,25", true), Ok(-0.25));
        assert_eq!(parse_cell("7", true), Ok(7.0));
        assert!(parse_cell("1.234,5", true).is_err_and(|e| e.contains("thousands")));
        assert!(parse_cell("1,2,3", true).is_err());
        assert!(parse_cell("3,5", false).is_err());
    }
}
