//! Spreadsheet workbooks as input: one sheet of an Excel (`.xlsx`, `.xlsm`,
//! `.xlsb`, `.xls`) or OpenDocument (`.ods`) workbook read into the same
//! [`Table`] a CSV file gives, through the `calamine` crate.
//!
//! The sheet is the one named (`--sheet`), else the first. Its first
//! non-empty row is the header; every later row that is not empty is a data
//! row. Cells become text the way the CSV reader sees them: a number as the
//! shortest text that reads back as the same `f64` (Rust's `Display`, so
//! `2.5` stays `2.5` and `3.0` becomes `3`; the analysis gives the same
//! numbers as for the CSV file the sheet was exported to), a string as it
//! is, an empty cell as missing, a Boolean as `TRUE`/`FALSE` (as the
//! spreadsheet shows it), an error cell as its code (`#N/A` is missing; any
//! other, such as `#DIV/0!`, is refused by name when read as a number), a
//! date or time as ISO 8601 text (`2024-03-05`, `2024-03-05T14:30:00`), a
//! duration as `h:mm:ss`. Dates are labels here, not numbers: a date in a
//! metric column is an error naming its cell.
//!
//! Errors name the sheet and its row numbers as the spreadsheet shows them
//! (a data row's "line" is its spreadsheet row), and the header's cells by
//! their column letters (`B1`).

use std::collections::HashMap;
use std::io::Cursor;
use std::path::Path;

use calamine::{Data, Ods, Reader, Xls, Xlsb, Xlsx};
use polars::prelude::{Column, DataFrame};

use super::input_file::{self, InputKind};
use super::shown::quoted;
use super::table::{CsvFormat, Table};
use crate::data::error::{DataError, DataResult};

/// A workbook data file: 1 GiB (a sheet of 10⁶ rows × 20 columns is about
/// 100 MB zipped; the whole file is held in memory while it is read).
pub const WORKBOOK_FILE: InputKind = InputKind { what: "workbook", cap: 1 << 30 };

/// The workbook formats read, by their file name extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WorkbookFormat {
    /// Office Open XML (`.xlsx`, `.xlsm`).
    Xlsx,
    /// Excel's binary workbook (`.xlsb`).
    Xlsb,
    /// Excel 97–2003 (`.xls`).
    Xls,
    /// OpenDocument spreadsheet (`.ods`).
    Ods,
}

impl WorkbookFormat {
    /// The format a file name's extension stands for (any case); `None` for
    /// a file that is read as delimited text.
    pub fn of(path: &Path) -> Option<WorkbookFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "xlsx" | "xlsm" => Some(WorkbookFormat::Xlsx),
            "xlsb" => Some(WorkbookFormat::Xlsb),
            "xls" => Some(WorkbookFormat::Xls),
            "ods" => Some(WorkbookFormat::Ods),
            _ => None,
        }
    }

    /// What the format is called in messages.
    fn name(self) -> &'static str {
        match self {
            WorkbookFormat::Xlsx => "an Excel workbook (.xlsx)",
            WorkbookFormat::Xlsb => "an Excel binary workbook (.xlsb)",
            WorkbookFormat::Xls => "an Excel 97-2003 workbook (.xls)",
            WorkbookFormat::Ods => "an OpenDocument spreadsheet (.ods)",
        }
    }
}

/// A workbook opened in any of the formats, with the calls used here.
enum Book {
    Xlsx(Xlsx<Cursor<Vec<u8>>>),
    Xlsb(Xlsb<Cursor<Vec<u8>>>),
    Xls(Xls<Cursor<Vec<u8>>>),
    Ods(Ods<Cursor<Vec<u8>>>),
}

impl Book {
    fn open(format: WorkbookFormat, bytes: Vec<u8>) -> Result<Book, String> {
        let cursor = Cursor::new(bytes);
        let text = |e: &dyn std::fmt::Display| e.to_string();
        Ok(match format {
            WorkbookFormat::Xlsx => Book::Xlsx(calamine::open_workbook_from_rs(cursor).map_err(|e| text(&e))?),
            WorkbookFormat::Xlsb => Book::Xlsb(calamine::open_workbook_from_rs(cursor).map_err(|e| text(&e))?),
            WorkbookFormat::Xls => Book::Xls(calamine::open_workbook_from_rs(cursor).map_err(|e| text(&e))?),
            WorkbookFormat::Ods => Book::Ods(calamine::open_workbook_from_rs(cursor).map_err(|e| text(&e))?),
        })
    }

    fn sheet_names(&self) -> Vec<String> {
        match self {
            Book::Xlsx(b) => b.sheet_names(),
            Book::Xlsb(b) => b.sheet_names(),
            Book::Xls(b) => b.sheet_names(),
            Book::Ods(b) => b.sheet_names(),
        }
    }

    fn range(&mut self, sheet: &str) -> Result<calamine::Range<Data>, String> {
        match self {
            Book::Xlsx(b) => b.worksheet_range(sheet).map_err(|e| e.to_string()),
            Book::Xlsb(b) => b.worksheet_range(sheet).map_err(|e| e.to_string()),
            Book::Xls(b) => b.worksheet_range(sheet).map_err(|e| e.to_string()),
            Book::Ods(b) => b.worksheet_range(sheet).map_err(|e| e.to_string()),
        }
    }
}

/// Reads sheet `sheet` (default: the first) of the workbook at `path`, in
/// the format its extension names, into a table whose rows carry their
/// spreadsheet row numbers.
///
/// Errors ([`DataError::Data`]) name the sheet: an unknown sheet name (the
/// message lists the sheets, with a did-you-mean), a workbook without
/// sheets, an empty sheet, a header without data rows, a header naming a
/// column twice (both cells named), a file that is not the workbook its
/// name says.
pub fn read(path: &Path, format: WorkbookFormat, sheet: Option<&str>) -> DataResult<Table> {
    let bytes = input_file::read_bytes(path, WORKBOOK_FILE)?;
    let mut book = Book::open(format, bytes)
        .map_err(|e| DataError::data(path, format!("cannot read as {}: {e}", format.name())))?;
    let names = book.sheet_names();
    let name = choose_sheet(&names, sheet).map_err(|m| DataError::data(path, m))?;
    let range = book.range(&name).map_err(|e| DataError::data(path, format!("sheet {}: {e}", quoted(&name))))?;
    let frame = Sheet::new(&range).map_err(|m| DataError::data(path, format!("sheet {}: {m}", quoted(&name))))?;
    Ok(Table::from_sheet(path, frame.frame, name, frame.lines))
}

/// The sheet to read: the one asked for, else the first; an unknown name
/// lists the sheets (and the closest one).
fn choose_sheet(names: &[String], asked: Option<&str>) -> Result<String, String> {
    let listed = || names.iter().map(|n| quoted(n)).collect::<Vec<_>>().join(", ");
    match asked {
        None => names.first().cloned().ok_or_else(|| "the workbook has no sheets".to_string()),
        Some(asked) if names.iter().any(|n| n == asked) => Ok(asked.to_string()),
        Some(asked) => {
            let mut message = format!("no sheet {}; the sheets are: {}", quoted(asked), listed());
            if let Some(close) = names.iter().find(|n| n.trim().eq_ignore_ascii_case(asked.trim())) {
                message.push_str(&format!("; did you mean {}?", quoted(close)));
            } else if let Some(close) = super::suggest::closest(asked, names.iter().map(String::as_str)) {
                message.push_str(&format!("; did you mean {}?", quoted(close)));
            }
            Err(message)
        }
    }
}

/// A sheet's cells as a frame of text columns (missing cells null), with
/// the spreadsheet row of every data row.
struct Sheet {
    frame: DataFrame,
    lines: Vec<usize>,
}

impl Sheet {
    fn new(range: &calamine::Range<Data>) -> Result<Sheet, String> {
        let Some((top, left)) = range.start() else {
            return Err("the sheet is empty".into());
        };
        let (top, left) = (top as usize, left as usize);
        let mut rows = range.rows().enumerate().filter(|(_, row)| row.iter().any(|c| !is_blank(c)));
        let Some((header_at, header)) = rows.next() else {
            return Err("the sheet is empty".into());
        };
        let header_row = top + header_at + 1;
        let body: Vec<(usize, &[Data])> = rows.map(|(i, row)| (top + i + 1, row)).collect();
        if body.is_empty() {
            return Err(format!("the sheet has a header (row {header_row}) but no data rows"));
        }
        // Columns with an empty header and no data (formatted but unused
        // cells at the sheet's edge) are left out; an empty header above
        // data is named as polars names an unnamed CSV column.
        let width = header.len();
        let used: Vec<usize> = (0..width)
            .filter(|&j| !is_blank(&header[j]) || body.iter().any(|(_, row)| row.get(j).is_some_and(|c| !is_blank(c))))
            .collect();
        let mut names: Vec<String> = Vec::with_capacity(used.len());
        let mut seen: HashMap<String, usize> = HashMap::new();
        for &j in &used {
            let title = match &header[j] {
                c if is_blank(c) => format!("column_{}", j + 1),
                c => cell_text(c),
            };
            if let Some(&first) = seen.get(&title) {
                return Err(format!(
                    "the header names column {} twice (cells {}{header_row} and {}{header_row}); give the columns distinct names",
                    quoted(&title),
                    column_letters(left + first),
                    column_letters(left + j)
                ));
            }
            seen.insert(title.clone(), j);
            names.push(title);
        }
        let columns = used
            .iter()
            .zip(&names)
            .map(|(&j, title)| {
                let cells: Vec<Option<String>> =
                    body.iter().map(|(_, row)| row.get(j).filter(|c| !is_blank(c)).map(cell_text)).collect();
                Column::new(title.as_str().into(), cells)
            })
            .collect::<Vec<_>>();
        let frame = DataFrame::new(body.len(), columns).map_err(|e| e.to_string())?;
        Ok(Sheet { frame, lines: body.iter().map(|(line, _)| *line).collect() })
    }
}

/// Whether a cell holds nothing (an empty cell or an empty string).
fn is_blank(cell: &Data) -> bool {
    match cell {
        Data::Empty => true,
        Data::String(s) => s.trim().is_empty(),
        _ => false,
    }
}

/// A cell as the text the CSV reader would see for it (see the module
/// documentation).
fn cell_text(cell: &Data) -> String {
    match cell {
        Data::Int(i) => i.to_string(),
        Data::Float(x) => x.to_string(),
        Data::String(s) | Data::DateTimeIso(s) | Data::DurationIso(s) => s.clone(),
        Data::Bool(b) => if *b { "TRUE" } else { "FALSE" }.to_string(),
        Data::DateTime(d) if d.is_duration() => duration_text(d.as_f64()),
        Data::DateTime(d) => {
            let (y, mo, day, h, mi, s, ms) = d.to_ymd_hms_milli();
            match (h, mi, s, ms) {
                (0, 0, 0, 0) => format!("{y:04}-{mo:02}-{day:02}"),
                (_, _, _, 0) => format!("{y:04}-{mo:02}-{day:02}T{h:02}:{mi:02}:{s:02}"),
                _ => format!("{y:04}-{mo:02}-{day:02}T{h:02}:{mi:02}:{s:02}.{ms:03}"),
            }
        }
        Data::Error(e) => e.to_string(),
        Data::Empty => String::new(),
    }
}

/// A duration of `days` (Excel's unit) as `h:mm:ss`, with milliseconds when
/// it has them; hours are not wrapped at 24.
fn duration_text(days: f64) -> String {
    let total_ms = (days * 86_400_000.0).round();
    let sign = if total_ms < 0.0 { "-" } else { "" };
    let ms = total_ms.abs() as u64;
    let (h, m, s, milli) = (ms / 3_600_000, ms / 60_000 % 60, ms / 1000 % 60, ms % 1000);
    if milli == 0 {
        format!("{sign}{h}:{m:02}:{s:02}")
    } else {
        format!("{sign}{h}:{m:02}:{s:02}.{milli:03}")
    }
}

/// The spreadsheet letters of 0-based column `j`: A … Z, AA … ZZ, AAA ….
fn column_letters(j: usize) -> String {
    let mut n = j + 1;
    let mut letters = Vec::new();
    while n > 0 {
        let r = (n - 1) % 26;
        letters.push(b'A' + r as u8);
        n = (n - 1) / 26;
    }
    letters.reverse();
    String::from_utf8(letters).unwrap_or_default()
}

/// The delimited-text options a workbook does not take: a workbook's
/// numbers are stored as numbers and its cells are not separated by a
/// character. An error names the flag.
pub fn check_text_options(format: CsvFormat) -> Result<(), String> {
    if format.decimal_comma {
        return Err(
            "--decimal-comma describes a text file; a workbook stores its numbers as numbers (leave it out)".into()
        );
    }
    if format.delimiter.is_some() {
        return Err(
            "--delimiter describes a text file; a workbook's cells are not separated by a character (leave it out)"
                .into(),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_name_columns_as_spreadsheets_do() {
        assert_eq!(column_letters(0), "A");
        assert_eq!(column_letters(25), "Z");
        assert_eq!(column_letters(26), "AA");
        assert_eq!(column_letters(27), "AB");
        assert_eq!(column_letters(701), "ZZ");
        assert_eq!(column_letters(702), "AAA");
    }

    #[test]
    fn cells_read_as_the_csv_reader_sees_them() {
        assert_eq!(cell_text(&Data::Float(2.5)), "2.5");
        assert_eq!(cell_text(&Data::Float(3.0)), "3");
        assert_eq!(cell_text(&Data::Float(0.1 + 0.2)), "0.30000000000000004");
        assert_eq!(cell_text(&Data::Int(-7)), "-7");
        assert_eq!(cell_text(&Data::Bool(true)), "TRUE");
        assert_eq!(cell_text(&Data::Error(calamine::CellErrorType::Div0)), "#DIV/0!");
        let date = calamine::ExcelDateTime::new(45943.5, calamine::ExcelDateTimeType::DateTime, false);
        assert_eq!(cell_text(&Data::DateTime(date)), "2025-10-13T12:00:00");
        let day = calamine::ExcelDateTime::new(45943.0, calamine::ExcelDateTimeType::DateTime, false);
        assert_eq!(cell_text(&Data::DateTime(day)), "2025-10-13");
        let span = calamine::ExcelDateTime::new(1.0625, calamine::ExcelDateTimeType::TimeDelta, false);
        assert_eq!(cell_text(&Data::DateTime(span)), "25:30:00");
        for x in [0.1, 1e-7, 123456.789, -0.0025, 1e21, 5e-324] {
            assert_eq!(cell_text(&Data::Float(x)).parse::<f64>(), Ok(x), "{x} reads back");
        }
    }

    #[test]
    fn an_unknown_sheet_lists_the_sheets() {
        let names = vec!["Data".to_string(), "Notes".to_string()];
        assert_eq!(choose_sheet(&names, None).unwrap(), "Data");
        assert_eq!(choose_sheet(&names, Some("Notes")).unwrap(), "Notes");
        let e = choose_sheet(&names, Some("data")).unwrap_err();
        assert_eq!(e, "no sheet 'data'; the sheets are: 'Data', 'Notes'; did you mean 'Data'?");
        let e = choose_sheet(&names, Some("Results")).unwrap_err();
        assert_eq!(e, "no sheet 'Results'; the sheets are: 'Data', 'Notes'");
        assert!(choose_sheet(&[], None).unwrap_err().contains("no sheets"));
    }

    #[test]
    fn extensions_name_the_format() {
        assert_eq!(WorkbookFormat::of(Path::new("a/b.XLSX")), Some(WorkbookFormat::Xlsx));
        assert_eq!(WorkbookFormat::of(Path::new("b.ods")), Some(WorkbookFormat::Ods));
        assert_eq!(WorkbookFormat::of(Path::new("b.xls")), Some(WorkbookFormat::Xls));
        assert_eq!(WorkbookFormat::of(Path::new("b.csv")), None);
        assert_eq!(WorkbookFormat::of(Path::new("xlsx")), None);
    }
}
