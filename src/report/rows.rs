//! Turning a slice of row structs (anything `Serialize` as a flat struct)
//! into a polars frame, one column per field, without a detour through JSON.
//!
//! Field types map to columns as: integers → Int64, floats → Float64,
//! bools → Boolean, strings → String, `Option::None` → null. A field whose
//! value is a nested struct, sequence or map is an error.

use polars::prelude::*;
use serde::Serialize;

use crate::data::flat_rows::{scalar, visit_fields, FieldVisitor, RowError, Scalar};
use crate::report::error::{ReportError, ReportResult};

/// A column being collected; `Unknown(n)` has seen only `n` nulls so far.
enum ColumnData {
    Unknown(usize),
    Int(Vec<Option<i64>>),
    Float(Vec<Option<f64>>),
    Bool(Vec<Option<bool>>),
    Text(Vec<Option<String>>),
}

impl ColumnData {
    /// Appends one cell; `text` holds the string of a [`Scalar::Text`]. The
    /// first non-null value fixes the column type; an integer in a float
    /// column is widened, any other change of type is an error.
    fn push(&mut self, value: Scalar, text: String, field: &str) -> Result<(), RowError> {
        if let ColumnData::Unknown(nulls) = self {
            let nulls = *nulls;
            *self = match value {
                Scalar::Null => {
                    *self = ColumnData::Unknown(nulls + 1);
                    return Ok(());
                }
                Scalar::Int(_) => ColumnData::Int(vec![None; nulls]),
                Scalar::Float(_) => ColumnData::Float(vec![None; nulls]),
                Scalar::Bool(_) => ColumnData::Bool(vec![None; nulls]),
                Scalar::Text => ColumnData::Text(vec![None; nulls]),
            };
        }
        match (self, value) {
            (ColumnData::Int(v), Scalar::Int(x)) => v.push(Some(x)),
            (ColumnData::Int(v), Scalar::Null) => v.push(None),
            (ColumnData::Float(v), Scalar::Float(x)) => v.push(Some(x)),
            (ColumnData::Float(v), Scalar::Int(x)) => v.push(Some(x as f64)),
            (ColumnData::Float(v), Scalar::Null) => v.push(None),
            (ColumnData::Bool(v), Scalar::Bool(x)) => v.push(Some(x)),
            (ColumnData::Bool(v), Scalar::Null) => v.push(None),
            (ColumnData::Text(v), Scalar::Text) => v.push(Some(text)),
            (ColumnData::Text(v), Scalar::Null) => v.push(None),
            _ => return Err(RowError(format!("field '{field}' changes type between rows"))),
        }
        Ok(())
    }

    fn into_column(self, name: &str) -> Column {
        match self {
            ColumnData::Unknown(n) => Column::full_null(name.into(), n, &DataType::String),
            ColumnData::Int(v) => Column::new(name.into(), v),
            ColumnData::Float(v) => Column::new(name.into(), v),
            ColumnData::Bool(v) => Column::new(name.into(), v),
            ColumnData::Text(v) => Column::new(name.into(), v),
        }
    }
}

/// Builds a frame from `rows`; an empty slice gives `None` (no columns known).
pub fn rows_to_frame<T: Serialize>(rows: &[T]) -> ReportResult<Option<DataFrame>> {
    if rows.is_empty() {
        return Ok(None);
    }
    let mut columns: Vec<(String, ColumnData)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let mut collector = RowCollector { columns: &mut columns, index: 0, first: i == 0 };
        visit_fields(row, &mut collector).map_err(|e| ReportError::Internal(format!("building a table: {e}")))?;
        if collector.index != columns.len() {
            return Err(ReportError::Internal("building a table: rows have different fields".into()));
        }
    }
    let columns = columns.into_iter().map(|(name, data)| data.into_column(&name)).collect();
    DataFrame::new_infer_height(columns).map(Some).map_err(|e| ReportError::Internal(format!("building a table: {e}")))
}

/// Appends the fields of one row to the columns; the first row names them.
struct RowCollector<'a> {
    columns: &'a mut Vec<(String, ColumnData)>,
    index: usize,
    first: bool,
}

impl FieldVisitor for RowCollector<'_> {
    fn field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), RowError> {
        // a fresh String per cell, as the column keeps it: allocates only for text
        let mut text = String::new();
        let cell = scalar(value, &mut text)?;
        if self.first {
            self.columns.push((key.to_string(), ColumnData::Unknown(0)));
        }
        let (name, column) =
            self.columns.get_mut(self.index).ok_or_else(|| RowError("rows have different fields".into()))?;
        if name != key {
            return Err(RowError(format!("rows have different fields ('{name}' vs '{key}')")));
        }
        column.push(cell, text, key)?;
        self.index += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    struct Row {
        id: usize,
        name: &'static str,
        x: f64,
        ok: bool,
        maybe: Option<u8>,
    }

    #[test]
    fn rows_become_typed_columns() {
        let rows = [
            Row { id: 0, name: "a", x: 1.5, ok: true, maybe: None },
            Row { id: 1, name: "b", x: -2.0, ok: false, maybe: Some(3) },
        ];
        let frame = rows_to_frame(&rows).unwrap().unwrap();
        assert_eq!(frame.height(), 2);
        assert_eq!(frame.get_column_names(), ["id", "name", "x", "ok", "maybe"]);
        assert_eq!(frame.column("id").unwrap().dtype(), &DataType::Int64);
        assert_eq!(frame.column("x").unwrap().dtype(), &DataType::Float64);
        assert_eq!(frame.column("ok").unwrap().dtype(), &DataType::Boolean);
        let maybe = frame.column("maybe").unwrap();
        assert_eq!(maybe.dtype(), &DataType::Int64);
        assert_eq!(maybe.null_count(), 1);
    }

    #[test]
    fn empty_rows_give_no_frame_and_nested_values_are_errors() {
        assert!(rows_to_frame::<Row>(&[]).unwrap().is_none());
        #[derive(Serialize)]
        struct Nested {
            v: Vec<u8>,
        }
        assert!(rows_to_frame(&[Nested { v: vec![1] }]).is_err());
    }
}
