//! Building polars frames column by column and writing them as CSV.

use std::fs::File;
use std::path::Path;

use polars::prelude::*;

use crate::report::error::{ReportError, ReportResult};

/// Collects named columns of equal length into a frame.
#[derive(Default)]
pub struct FrameBuilder {
    columns: Vec<Column>,
}

impl FrameBuilder {
    /// A builder with no columns.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a text column.
    pub fn text<S: AsRef<str>>(mut self, name: &str, values: impl IntoIterator<Item = S>) -> Self {
        let values: Vec<String> = values.into_iter().map(|s| s.as_ref().to_string()).collect();
        self.columns.push(Column::new(name.into(), values));
        self
    }

    /// Adds a floating-point column.
    pub fn float(mut self, name: &str, values: impl IntoIterator<Item = f64>) -> Self {
        let values: Vec<f64> = values.into_iter().collect();
        self.columns.push(Column::new(name.into(), values));
        self
    }

    /// Adds an integer column.
    pub fn int(mut self, name: &str, values: impl IntoIterator<Item = i64>) -> Self {
        let values: Vec<i64> = values.into_iter().collect();
        self.columns.push(Column::new(name.into(), values));
        self
    }

    /// The frame; columns of unequal length are an error.
    pub fn build(self) -> ReportResult<DataFrame> {
        DataFrame::new_infer_height(self.columns).map_err(|e| ReportError::Internal(format!("building a table: {e}")))
    }
}

/// Writes `frame` as CSV (header, comma-separated) to `path`.
pub fn write_csv(frame: &mut DataFrame, path: &Path) -> ReportResult<()> {
    let mut file = File::create(path).map_err(|e| ReportError::io(path, e))?;
    CsvWriter::new(&mut file)
        .include_header(true)
        .finish(frame)
        .map_err(|e| ReportError::Output(format!("{}: {e}", path.display())))
}
