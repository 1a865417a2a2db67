//! A tidy table: a polars frame plus where it came from, with column access
//! that names the row and the column of any bad cell.
//!
//! A CSV file is read with every column as text and converted here, so that a
//! cell that is not a number is reported exactly; a frame built in memory (a
//! simulated cohort) is wrapped as it is. Both go through the same analysis.

use std::path::{Path, PathBuf};

use polars::prelude::*;

use crate::error::{StudyError, StudyResult};

/// Cells that stand for a missing value.
const MISSING_MARKERS: [&str; 4] = ["", "NA", "NaN", "nan"];

/// A table of named columns. Rows are numbered from 1 for the first data row;
/// in a CSV file data row `r` is on line `r + 1`.
pub struct Table {
    source: PathBuf,
    frame: DataFrame,
}

impl Table {
    /// Reads the CSV file at `path` (header row required; UTF-8, comma-separated).
    pub fn read_csv(path: &Path) -> StudyResult<Table> {
        if !path.is_file() {
            return Err(StudyError::io(path, std::io::Error::new(std::io::ErrorKind::NotFound, "no such file")));
        }
        let frame = CsvReadOptions::default()
            .with_has_header(true)
            .with_infer_schema_length(Some(0))
            .try_into_reader_with_file_path(Some(path.to_path_buf()))
            .and_then(|reader| reader.finish())
            .map_err(|e| StudyError::data(path, format!("cannot read as CSV: {e}")))?;
        if frame.height() == 0 {
            return Err(StudyError::data(path, "the file has a header but no data rows"));
        }
        Ok(Table { source: path.to_path_buf(), frame })
    }

    /// Wraps a frame built in memory; `source` names it in error messages.
    pub fn from_frame(source: impl Into<PathBuf>, frame: DataFrame) -> Table {
        Table { source: source.into(), frame }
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

    /// The cells of column `name` as text (numbers are formatted); a missing
    /// cell is an error naming its row.
    pub fn text_column(&self, name: &str) -> StudyResult<Vec<String>> {
        let column = self.column(name)?;
        let text = column
            .cast(&DataType::String)
            .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
        let text = text
            .str()
            .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
        text.iter()
            .enumerate()
            .map(|(i, cell)| match cell.map(str::trim) {
                Some(t) if !MISSING_MARKERS.contains(&t) => Ok(t.to_string()),
                _ => Err(self.cell_error(i, name, "empty value")),
            })
            .collect()
    }

    /// The cells of column `name` as text, with `None` for empty or missing cells.
    pub fn optional_text_column(&self, name: &str) -> StudyResult<Vec<Option<String>>> {
        let column = self.column(name)?;
        let text = column
            .cast(&DataType::String)
            .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
        let text = text
            .str()
            .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
        Ok(text
            .iter()
            .map(|cell| cell.map(str::trim).filter(|t| !MISSING_MARKERS.contains(t)).map(str::to_string))
            .collect())
    }

    /// The cells of column `name` as numbers. An empty, `NA` or `NaN` cell and a
    /// cell that is not a number are errors naming the row and the column.
    pub fn numeric_column(&self, name: &str) -> StudyResult<Vec<f64>> {
        let column = self.column(name)?;
        if column.dtype().is_primitive_numeric() {
            let values = column
                .cast(&DataType::Float64)
                .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
            let values = values
                .f64()
                .map_err(|e| StudyError::data(&self.source, format!("column '{name}': {e}")))?;
            return values
                .iter()
                .enumerate()
                .map(|(i, v)| match v {
                    Some(x) if x.is_finite() => Ok(x),
                    _ => Err(self.cell_error(i, name, "missing or non-finite value")),
                })
                .collect();
        }
        let text = column
            .str()
            .map_err(|_| StudyError::data(&self.source, format!("column '{name}' holds {}, not numbers", column.dtype())))?;
        text.iter()
            .enumerate()
            .map(|(i, cell)| {
                let t = cell.map(str::trim).unwrap_or("");
                if MISSING_MARKERS.contains(&t) {
                    let shown = if t.is_empty() { "empty value".to_string() } else { format!("missing value '{t}'") };
                    return Err(self.cell_error(
                        i,
                        name,
                        &format!("{shown}; missing data are not imputed: fill the cell or remove the row"),
                    ));
                }
                parse_number(t).ok_or_else(|| self.cell_error(i, name, &not_a_number_message(t)))
            })
            .collect()
    }

    fn column(&self, name: &str) -> StudyResult<&Column> {
        self.frame.column(name).map_err(|_| {
            StudyError::data(
                &self.source,
                format!("no column '{name}'; the columns are: {}", self.column_names().join(", ")),
            )
        })
    }

    fn cell_error(&self, row: usize, column: &str, what: &str) -> StudyError {
        StudyError::data(&self.source, format!("row {} (line {}), column '{column}': {what}", row + 1, row + 2))
    }
}

/// Parses a decimal number; infinities and NaN are not numbers here.
fn parse_number(text: &str) -> Option<f64> {
    text.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The message for a cell that is not a number, with a hint for decimal commas.
fn not_a_number_message(text: &str) -> String {
    let mut parts = text.splitn(2, ',');
    let decimal_comma = matches!((parts.next(), parts.next()), (Some(a), Some(b))
        if !a.trim_start_matches('-').is_empty()
        && a.trim_start_matches('-').chars().all(|c| c.is_ascii_digit())
        && !b.is_empty() && b.chars().all(|c| c.is_ascii_digit()));
    if decimal_comma {
        format!("'{text}' is not a number (decimal commas are not read: write {})", text.replacen(',', ".", 1))
    } else {
        format!("'{text}' is not a number")
    }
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
        assert!(not_a_number_message("3,5").contains("write 3.5"));
        assert!(!not_a_number_message("a,b").contains("write"));
    }
}
