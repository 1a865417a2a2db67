//! The tidy tables of a report folder (`DIR/data/*.csv`) as the figures read
//! them: every cell as optional text, numbers parsed on demand. Reading is
//! tolerant: a missing or unparsable cell is a gap that the figure leaves
//! out, not an error, because a figure should show what the data hold.

use std::path::Path;

use crate::data::{CsvFormat, Table};

/// One CSV table, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct DataTable {
    /// Path inside the report folder, e.g. `data/runs.csv`.
    pub file: String,
    columns: Vec<String>,
    cells: Vec<Vec<Option<String>>>,
    height: usize,
    /// Numbers are written with a decimal comma (`3,5`).
    decimal_comma: bool,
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
        let message = |e: crate::error::StudyError| e.to_string().replace(&prefix, "");
        let decimal_comma = semicolon_header(&path);
        let table = Table::read_csv_with(&path, CsvFormat { decimal_comma }).map_err(message)?;
        let columns = table.column_names();
        let mut cells = Vec::with_capacity(columns.len());
        for c in &columns {
            cells.push(table.optional_text_column(c).map_err(|e| e.to_string())?);
        }
        Ok(Some(DataTable { file: rel.to_string(), height: table.height(), columns, cells, decimal_comma }))
    }

    /// Builds a table in memory from named columns of equal length (cells
    /// as text, `None` for a gap).
    pub fn from_columns(file: &str, columns: Vec<(String, Vec<Option<String>>)>) -> Result<DataTable, String> {
        let height = columns.first().map(|c| c.1.len()).unwrap_or(0);
        if let Some(c) = columns.iter().find(|c| c.1.len() != height) {
            return Err(format!("column '{}' has {} cells, expected {height}", c.0, c.1.len()));
        }
        let (names, cells) = columns.into_iter().unzip();
        Ok(DataTable { file: file.to_string(), columns: names, cells, height, decimal_comma: false })
    }

    /// Number of data rows.
    pub fn height(&self) -> usize {
        self.height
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
    pub fn text(&self, name: &str) -> Option<&[Option<String>]> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(&self.cells[i])
    }

    /// The cells of column `name` as numbers; `true`/`false` read as 1/0,
    /// and a cell that is empty or not a finite number is `None`.
    pub fn numbers(&self, name: &str) -> Option<Vec<Option<f64>>> {
        let comma = self.decimal_comma;
        Some(self.text(name)?.iter().map(|c| c.as_deref().and_then(|c| parse_cell_as(c, comma))).collect())
    }

    /// Whether column `name` holds numbers in every non-empty cell (and at
    /// least one).
    pub fn is_numeric(&self, name: &str) -> bool {
        match self.text(name) {
            Some(cells) => {
                let filled: Vec<&str> = cells.iter().flatten().map(String::as_str).collect();
                !filled.is_empty() && filled.iter().all(|c| parse_cell_as(c, self.decimal_comma).is_some())
            }
            None => false,
        }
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

/// Whether the first line of the file at `path` separates its fields by
/// `;` (and holds no `,`).
fn semicolon_header(path: &Path) -> bool {
    use std::io::{BufRead, Read};
    let Ok(file) = std::fs::File::open(path) else { return false };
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
    fn in_memory_tables() {
        let t = DataTable::from_columns(
            "x.csv",
            vec![("a".into(), vec![Some("1".into()), None]), ("b".into(), vec![Some("y".into()), Some("2".into())])],
        )
        .unwrap();
        assert_eq!(t.height(), 2);
        assert_eq!(t.numbers("a").unwrap(), vec![Some(1.0), None]);
        assert!(t.is_numeric("a"));
        assert!(!t.is_numeric("b"));
        assert!(t.numbers("c").is_none());
        assert!(DataTable::from_columns("x", vec![("a".into(), vec![None]), ("b".into(), vec![])]).is_err());
    }
}
