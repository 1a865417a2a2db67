//! The tidy tables of a report folder (`DIR/data/*.csv`) as the figures read
//! them: cells as optional text, numbers parsed on demand. Reading is
//! tolerant: a missing or unparsable cell is a gap that the figure leaves
//! out, not an error, because a figure should show what the data hold.
//!
//! A table is either read from its file ([`DataTable::load`]) or wraps a
//! table the command already holds in memory ([`DataTable::in_memory`]:
//! the analysed CSV of `study analyze`, the simulated frames of `study
//! run`); both give the same cells, so a report drawn from memory and one
//! drawn again from the folder are the same bytes. The cells stay in the
//! table's polars frame; a column is converted when a figure asks for it,
//! and its numbers are kept for the next figure that asks.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

use polars::prelude::DataFrame;

use crate::data::{CsvFormat, Table};

/// One CSV table, column by column.
pub struct DataTable {
    /// Path inside the report folder, e.g. `data/runs.csv`.
    pub file: String,
    table: Table,
    columns: Vec<String>,
    /// Numbers are written with a decimal comma (`3,5`).
    decimal_comma: bool,
    /// The columns [`DataTable::numbers`] has parsed.
    parsed: RefCell<Vec<(String, Numbers)>>,
}

/// A column's cells as numbers (`None` for a gap), shared by the figures
/// that read it.
pub type Numbers = Rc<Vec<Option<f64>>>;

/// The cells of one text column: the distinct values in order of first
/// appearance, and per row the index of its value (`None` for a gap).
#[derive(Debug, Clone, PartialEq)]
pub struct Coded {
    /// The distinct values.
    pub values: Vec<String>,
    /// Per row, the index into `values`.
    pub codes: Vec<Option<u32>>,
}

impl Coded {
    /// The cell of row `i`.
    pub fn get(&self, i: usize) -> Option<&str> {
        self.codes.get(i).copied().flatten().map(|c| self.values[c as usize].as_str())
    }
}

impl DataTable {
    /// Reads `DIR/REL`. `Ok(None)` when the file does not exist; `Err` with a
    /// message when it exists but cannot be read as CSV (header and at least
    /// one data row). A file whose header line holds `;` but no `,` is read
    /// as `;`-separated with decimal commas (the format `study analyze
    /// --decimal-comma` accepts and copies into the folder).
    pub fn load(dir: &Path, rel: &str) -> Result<Option<DataTable>, String> {
        let path = dir.join(rel);
        if !path.is_file() {
            return Ok(None);
        }
        // messages name the file inside the folder, not the folder's location
        let prefix = format!("{}/", dir.display());
        let message = |e: crate::data::error::DataError| e.to_string().replace(&prefix, "");
        let decimal_comma = decimal_comma_file(&path);
        let table =
            Table::read_csv_with(&path, CsvFormat { decimal_comma, ..CsvFormat::default() }).map_err(message)?;
        Ok(Some(DataTable::wrap(rel, table, decimal_comma)))
    }

    /// The table `frame` as a table named `rel`, its numbers read with
    /// decimal commas when `decimal_comma` is set (the frame is shared, not
    /// copied). See [`InMemory::add`] for a frame the folder holds as a file.
    pub fn in_memory(rel: &str, frame: &DataFrame, decimal_comma: bool) -> DataTable {
        DataTable::wrap(rel, Table::from_frame(rel, frame.clone()), decimal_comma)
    }

    /// Builds a table in memory from named columns of equal length (cells
    /// as text, `None` for a gap).
    #[cfg(test)]
    pub fn from_columns(file: &str, columns: Vec<(String, Vec<Option<String>>)>) -> Result<DataTable, String> {
        let height = columns.first().map(|c| c.1.len()).unwrap_or(0);
        if let Some(c) = columns.iter().find(|c| c.1.len() != height) {
            return Err(format!("column '{}' has {} cells, expected {height}", c.0, c.1.len()));
        }
        let columns: Vec<polars::prelude::Column> =
            columns.into_iter().map(|(name, cells)| polars::prelude::Column::new(name.into(), cells)).collect();
        let frame = DataFrame::new_infer_height(columns).map_err(|e| e.to_string())?;
        Ok(DataTable::in_memory(file, &frame, false))
    }

    fn wrap(rel: &str, table: Table, decimal_comma: bool) -> DataTable {
        let columns = table.column_names();
        DataTable { file: rel.to_string(), table, columns, decimal_comma, parsed: RefCell::default() }
    }

    /// Number of data rows.
    pub fn height(&self) -> usize {
        self.table.height()
    }

    /// Column names in file order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Whether the table has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c == name)
    }

    /// The cells of column `name` as text.
    pub fn coded(&self, name: &str) -> Option<Coded> {
        if !self.has(name) {
            return None;
        }
        let (values, codes) = self.table.optional_coded_column(name).ok()?;
        Some(Coded { values, codes })
    }

    /// The cells of column `name` as numbers; `true`/`false` read as 1/0,
    /// and a cell that is empty or not a finite number is `None`. Parsed
    /// once per column (several figures read the same metric).
    pub fn numbers(&self, name: &str) -> Option<Numbers> {
        if !self.has(name) {
            return None;
        }
        if let Some((_, values)) = self.parsed.borrow().iter().find(|(c, _)| c == name) {
            return Some(Rc::clone(values));
        }
        let comma = self.decimal_comma;
        let mut out = Vec::with_capacity(self.height());
        self.table.visit_text(name, |c| out.push(c.and_then(|c| parse_cell_as(c, comma)))).ok()?;
        let out = Rc::new(out);
        self.parsed.borrow_mut().push((name.to_string(), Rc::clone(&out)));
        Some(out)
    }

    /// Whether column `name` holds numbers in every non-empty cell (and at
    /// least one).
    pub fn is_numeric(&self, name: &str) -> bool {
        if !self.has(name) {
            return false;
        }
        let (mut filled, mut numeric) = (false, true);
        let visited = self.table.visit_text(name, |c| {
            if let Some(c) = c {
                filled = true;
                numeric &= parse_cell_as(c, self.decimal_comma).is_some();
            }
        });
        visited.is_ok() && filled && numeric
    }
}

impl Clone for DataTable {
    /// A copy sharing the cells (polars frames share their columns).
    fn clone(&self) -> DataTable {
        DataTable::in_memory(&self.file, self.table.frame(), self.decimal_comma)
    }
}

/// Tables of a report folder that the command writing the folder holds in
/// memory, so that drawing the report reads no file a second time.
///
/// A frame stands in for its file only where [`DataTable::load`] would read
/// the same cells from the file: the file was written from the frame (a
/// CSV written by polars reads back as the frame's cells, numbers included,
/// as [`crate::data::Table::visit_text`] formats them the same way) or is a
/// byte copy of the file the frame was read from, in the format `load`
/// reads it in, and it has data rows. Otherwise the renderer reads the file,
/// so `study report` always gives the bytes the writing command gave.
#[derive(Clone, Default)]
pub struct InMemory {
    tables: Vec<DataTable>,
}

impl InMemory {
    /// No tables: every table is read from its file.
    pub fn new() -> InMemory {
        InMemory::default()
    }

    /// Adds `frame`, which the folder `dir` holds as the file `rel`: written
    /// from it, or copied from the file it was read from with
    /// `decimal_comma`. Left out when `load` would read the file
    /// differently: in the other number format, or not at all (no rows).
    pub fn add(&mut self, dir: &Path, rel: &str, frame: &DataFrame, decimal_comma: bool) {
        let path = dir.join(rel);
        if frame.height() > 0 && path.is_file() && decimal_comma_file(&path) == decimal_comma {
            self.tables.push(DataTable::in_memory(rel, frame, decimal_comma));
        }
    }

    /// The table held for the file `rel`, if any.
    pub fn get(&self, rel: &str) -> Option<&DataTable> {
        self.tables.iter().find(|t| t.file == rel)
    }
}

/// A cell as a number: a finite decimal, or a boolean as 1/0.
pub fn parse_cell(cell: &str) -> Option<f64> {
    let t = cell.trim();
    match t {
        "true" | "TRUE" | "True" => Some(1.0),
        "false" | "FALSE" | "False" => Some(0.0),
        _ => t.parse::<f64>().ok().filter(|x| x.is_finite()),
    }
}

/// Whether [`DataTable::load`] reads the file at `path` with decimal
/// commas: its first line separates its fields by `;` (and holds no `,`).
pub fn decimal_comma_file(path: &Path) -> bool {
    use std::io::{BufRead, Read};
    let Ok(opened) = crate::data::input_file::open(path, crate::data::input_file::CSV_FILE) else { return false };
    let file = opened.file;
    let mut line = String::new();
    match std::io::BufReader::new(file.take(64 * 1024)).read_line(&mut line) {
        Ok(_) => line.contains(';') && !line.contains(','),
        Err(_) => false,
    }
}

/// [`parse_cell`], reading one decimal comma as a decimal point when
/// `decimal_comma` is set (`"3,5"` → 3.5).
pub fn parse_cell_as(cell: &str, decimal_comma: bool) -> Option<f64> {
    if decimal_comma && cell.matches(',').count() == 1 && !cell.contains('.') {
        parse_cell(&cell.replace(',', "."))
    } else {
        parse_cell(cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_parse_tolerantly() {
        assert_eq!(parse_cell(" 1.5 "), Some(1.5));
        assert_eq!(parse_cell("true"), Some(1.0));
        assert_eq!(parse_cell("false"), Some(0.0));
        assert_eq!(parse_cell("NaN"), None);
        assert_eq!(parse_cell("inf"), None);
        assert_eq!(parse_cell("abc"), None);
        assert_eq!(parse_cell_as("3,5", true), Some(3.5));
        assert_eq!(parse_cell_as("3,5", false), None);
        assert_eq!(parse_cell_as("1.000,5", true), None);
    }

    #[test]
    fn a_frame_and_its_csv_file_give_the_same_cells() {
        use polars::prelude::Column;
        let floats = [0.1, 1.0 / 3.0, 1e-7, 1e21, -0.0, 2.5e-310, f64::NAN, f64::INFINITY, 123456789.125];
        let n = floats.len();
        let mut frame = DataFrame::new_infer_height(vec![
            Column::new("x".into(), floats.iter().map(|&v| Some(v)).chain([None]).collect::<Vec<_>>()),
            Column::new("i".into(), (0..=n as i64).map(|v| (v != 3).then_some(v * 1_000_003 - 7)).collect::<Vec<_>>()),
            Column::new("b".into(), (0..=n).map(|v| (v != 2).then_some(v % 2 == 0)).collect::<Vec<_>>()),
            Column::new(
                "s".into(),
                (0..=n).map(|v| ["a", " b ", "NA", "", "x,y", "q\"r", "7"][v % 7].to_string()).collect::<Vec<_>>(),
            ),
        ])
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("data")).unwrap();
        crate::report::frame::write_csv(&mut frame, &dir.path().join("data/t.csv")).unwrap();
        let file = DataTable::load(dir.path(), "data/t.csv").unwrap().unwrap();
        let mut memory = InMemory::new();
        memory.add(dir.path(), "data/t.csv", &frame, false);
        let held = memory.get("data/t.csv").expect("the frame stands in for its file");
        assert_eq!(file.columns(), held.columns());
        for c in ["x", "i", "b", "s"] {
            let (a, b) = (file.numbers(c).unwrap(), held.numbers(c).unwrap());
            let bits = |v: &[Option<f64>]| v.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&a), bits(&b), "numbers of {c}");
            assert_eq!(file.coded(c), held.coded(c), "cells of {c}");
            assert_eq!(file.is_numeric(c), held.is_numeric(c), "{c}");
        }
        assert_eq!(held.numbers("x").unwrap()[0], Some(0.1));
        assert_eq!(held.numbers("b").unwrap()[..3], [Some(1.0), Some(0.0), None]);
        // a frame is not held for a file read in the other number format, or missing
        let mut other = InMemory::new();
        other.add(dir.path(), "data/t.csv", &frame, true);
        other.add(dir.path(), "data/missing.csv", &frame, false);
        assert!(other.get("data/t.csv").is_none() && other.get("data/missing.csv").is_none());
    }

    #[test]
    fn in_memory_tables() {
        let t = DataTable::from_columns(
            "x.csv",
            vec![
                ("a".into(), vec![Some("1".into()), None]),
                ("b".into(), vec![Some("y".into()), Some(" 2 ".into())]),
                ("c".into(), vec![Some("NA".into()), Some("y".into())]),
            ],
        )
        .unwrap();
        assert_eq!(t.height(), 2);
        assert_eq!(*t.numbers("a").unwrap(), vec![Some(1.0), None]);
        assert!(Rc::ptr_eq(&t.numbers("a").unwrap(), &t.numbers("a").unwrap()), "parsed once");
        assert!(t.is_numeric("a"));
        assert!(!t.is_numeric("b"));
        assert!(t.numbers("d").is_none() && t.coded("d").is_none());
        let b = t.coded("b").unwrap();
        assert_eq!((b.get(0), b.get(1)), (Some("y"), Some("2")), "cells are trimmed");
        let c = t.coded("c").unwrap();
        assert_eq!((c.get(0), c.get(1), c.values.len()), (None, Some("y"), 1), "NA is a gap");
        assert!(DataTable::from_columns("x", vec![("a".into(), vec![None]), ("b".into(), vec![])]).is_err());
    }
}
