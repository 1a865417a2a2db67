//! Turning a slice of row structs (anything `Serialize` as a flat struct)
//! into a polars frame, one column per field, without a detour through JSON.
//!
//! Field types map to columns as: integers → Int64, floats → Float64,
//! bools → Boolean, strings → String, `Option::None` → null. A field whose
//! value is a nested struct, sequence or map is an error.

use polars::prelude::*;
use serde::ser::{self, Impossible, Serialize};

use crate::error::{StudyError, StudyResult};

/// One cell value.
enum Cell {
    Int(i64),
    Float(f64),
    Bool(bool),
    Text(String),
    Null,
}

/// A column being collected.
enum ColumnData {
    Unknown(usize),
    Int(Vec<Option<i64>>),
    Float(Vec<Option<f64>>),
    Bool(Vec<Option<bool>>),
    Text(Vec<Option<String>>),
}

impl ColumnData {
    fn push(&mut self, cell: Cell, field: &str) -> Result<(), RowError> {
        if let ColumnData::Unknown(nulls) = self {
            let nulls = *nulls;
            *self = match &cell {
                Cell::Null => {
                    *self = ColumnData::Unknown(nulls + 1);
                    return Ok(());
                }
                Cell::Int(_) => ColumnData::Int(vec![None; nulls]),
                Cell::Float(_) => ColumnData::Float(vec![None; nulls]),
                Cell::Bool(_) => ColumnData::Bool(vec![None; nulls]),
                Cell::Text(_) => ColumnData::Text(vec![None; nulls]),
            };
        }
        match (self, cell) {
            (ColumnData::Int(v), Cell::Int(x)) => v.push(Some(x)),
            (ColumnData::Int(v), Cell::Null) => v.push(None),
            (ColumnData::Float(v), Cell::Float(x)) => v.push(Some(x)),
            (ColumnData::Float(v), Cell::Int(x)) => v.push(Some(x as f64)),
            (ColumnData::Float(v), Cell::Null) => v.push(None),
            (ColumnData::Bool(v), Cell::Bool(x)) => v.push(Some(x)),
            (ColumnData::Bool(v), Cell::Null) => v.push(None),
            (ColumnData::Text(v), Cell::Text(x)) => v.push(Some(x)),
            (ColumnData::Text(v), Cell::Null) => v.push(None),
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
pub fn rows_to_frame<T: Serialize>(rows: &[T]) -> StudyResult<Option<DataFrame>> {
    if rows.is_empty() {
        return Ok(None);
    }
    let mut columns: Vec<(String, ColumnData)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let mut collector = RowCollector { columns: &mut columns, index: 0, first: i == 0 };
        row.serialize(&mut collector).map_err(|e| StudyError::Output(format!("building a table: {}", e.0)))?;
        if collector.index != columns.len() {
            return Err(StudyError::Output("building a table: rows have different fields".into()));
        }
    }
    let columns = columns.into_iter().map(|(name, data)| data.into_column(&name)).collect();
    DataFrame::new_infer_height(columns).map(Some).map_err(|e| StudyError::Output(format!("building a table: {e}")))
}

#[derive(Debug)]
struct RowError(String);

impl std::fmt::Display for RowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for RowError {}

impl ser::Error for RowError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        RowError(msg.to_string())
    }
}

/// Serialises one row (a struct) into the columns.
struct RowCollector<'a> {
    columns: &'a mut Vec<(String, ColumnData)>,
    index: usize,
    first: bool,
}

fn unsupported<T>(what: &str) -> Result<T, RowError> {
    Err(RowError(format!("a row must be a flat struct; found {what}")))
}

impl<'a, 'b> ser::Serializer for &'b mut RowCollector<'a> {
    type Ok = ();
    type Error = RowError;
    type SerializeSeq = Impossible<(), RowError>;
    type SerializeTuple = Impossible<(), RowError>;
    type SerializeTupleStruct = Impossible<(), RowError>;
    type SerializeTupleVariant = Impossible<(), RowError>;
    type SerializeMap = Impossible<(), RowError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), RowError>;

    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Self, RowError> {
        Ok(self)
    }
    fn serialize_bool(self, _: bool) -> Result<(), RowError> { unsupported("a bool") }
    fn serialize_i8(self, _: i8) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_i16(self, _: i16) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_i32(self, _: i32) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_i64(self, _: i64) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_u8(self, _: u8) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_u16(self, _: u16) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_u32(self, _: u32) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_u64(self, _: u64) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_f32(self, _: f32) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_f64(self, _: f64) -> Result<(), RowError> { unsupported("a number") }
    fn serialize_char(self, _: char) -> Result<(), RowError> { unsupported("a char") }
    fn serialize_str(self, _: &str) -> Result<(), RowError> { unsupported("a string") }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), RowError> { unsupported("bytes") }
    fn serialize_none(self) -> Result<(), RowError> { unsupported("an option") }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), RowError> { unsupported("an option") }
    fn serialize_unit(self) -> Result<(), RowError> { unsupported("a unit") }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), RowError> { unsupported("a unit struct") }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), RowError> { unsupported("an enum") }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, _: &T) -> Result<(), RowError> { unsupported("a newtype") }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(self, _: &'static str, _: u32, _: &'static str, _: &T) -> Result<(), RowError> { unsupported("an enum") }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, RowError> { unsupported("a sequence") }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, RowError> { unsupported("a tuple") }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, RowError> { unsupported("a tuple struct") }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeTupleVariant, RowError> { unsupported("an enum") }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, RowError> { unsupported("a map") }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeStructVariant, RowError> { unsupported("an enum") }
}

impl<'a, 'b> ser::SerializeStruct for &'b mut RowCollector<'a> {
    type Ok = ();
    type Error = RowError;

    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), RowError> {
        let cell = value.serialize(CellSerializer)?;
        if self.first {
            self.columns.push((key.to_string(), ColumnData::Unknown(0)));
        }
        let (name, column) = self
            .columns
            .get_mut(self.index)
            .ok_or_else(|| RowError("rows have different fields".into()))?;
        if name != key {
            return Err(RowError(format!("rows have different fields ('{name}' vs '{key}')")));
        }
        column.push(cell, key)?;
        self.index += 1;
        Ok(())
    }

    fn end(self) -> Result<(), RowError> {
        Ok(())
    }
}

/// Serialises one field value into a [`Cell`].
struct CellSerializer;

impl ser::Serializer for CellSerializer {
    type Ok = Cell;
    type Error = RowError;
    type SerializeSeq = Impossible<Cell, RowError>;
    type SerializeTuple = Impossible<Cell, RowError>;
    type SerializeTupleStruct = Impossible<Cell, RowError>;
    type SerializeTupleVariant = Impossible<Cell, RowError>;
    type SerializeMap = Impossible<Cell, RowError>;
    type SerializeStruct = Impossible<Cell, RowError>;
    type SerializeStructVariant = Impossible<Cell, RowError>;

    fn serialize_bool(self, v: bool) -> Result<Cell, RowError> { Ok(Cell::Bool(v)) }
    fn serialize_i8(self, v: i8) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_i16(self, v: i16) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_i32(self, v: i32) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_i64(self, v: i64) -> Result<Cell, RowError> { Ok(Cell::Int(v)) }
    fn serialize_u8(self, v: u8) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_u16(self, v: u16) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_u32(self, v: u32) -> Result<Cell, RowError> { Ok(Cell::Int(v.into())) }
    fn serialize_u64(self, v: u64) -> Result<Cell, RowError> {
        i64::try_from(v).map(Cell::Int).map_err(|_| RowError(format!("{v} does not fit a 64-bit signed column")))
    }
    fn serialize_f32(self, v: f32) -> Result<Cell, RowError> { Ok(Cell::Float(v.into())) }
    fn serialize_f64(self, v: f64) -> Result<Cell, RowError> { Ok(Cell::Float(v)) }
    fn serialize_char(self, v: char) -> Result<Cell, RowError> { Ok(Cell::Text(v.to_string())) }
    fn serialize_str(self, v: &str) -> Result<Cell, RowError> { Ok(Cell::Text(v.to_string())) }
    fn serialize_bytes(self, _: &[u8]) -> Result<Cell, RowError> { unsupported("bytes") }
    fn serialize_none(self) -> Result<Cell, RowError> { Ok(Cell::Null) }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<Cell, RowError> { v.serialize(self) }
    fn serialize_unit(self) -> Result<Cell, RowError> { Ok(Cell::Null) }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Cell, RowError> { Ok(Cell::Null) }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<Cell, RowError> {
        Ok(Cell::Text(variant.to_string()))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, v: &T) -> Result<Cell, RowError> { v.serialize(self) }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(self, _: &'static str, _: u32, _: &'static str, _: &T) -> Result<Cell, RowError> { unsupported("an enum with data") }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, RowError> { unsupported("a sequence") }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, RowError> { unsupported("a tuple") }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, RowError> { unsupported("a tuple struct") }
    fn serialize_tuple_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeTupleVariant, RowError> { unsupported("an enum") }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, RowError> { unsupported("a map") }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, RowError> { unsupported("a nested struct") }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self::SerializeStructVariant, RowError> { unsupported("an enum") }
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
