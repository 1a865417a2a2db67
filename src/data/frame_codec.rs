//! A lossless binary form of the tidy frames a simulation produces (columns
//! of Int64, Float64, Boolean, String, or nulls only), so the shards of a
//! `study run` can hand their participants' rows to the merge bit for bit,
//! and the stacking of the shards' frames into the frame of the whole
//! cohort ([`stack`]).
//!
//! Layout of one frame (little-endian): the number of columns (u32) and rows
//! (u64); per column its name (u32 length + UTF-8), a type tag (0 nulls,
//! 1 Int64, 2 Float64, 3 Boolean, 4 String) and per row a validity byte
//! followed, for a valid cell, by the value (i64, the f64's bits, one byte,
//! or u32 length + UTF-8).

use polars::prelude::{Column, DataFrame, DataType};

/// A column's values as the codec holds them.
#[derive(Debug, Clone, PartialEq)]
enum Values {
    Null(usize),
    Int(Vec<Option<i64>>),
    Float(Vec<Option<f64>>),
    Bool(Vec<Option<bool>>),
    Text(Vec<Option<String>>),
}

impl Values {
    fn of(column: &Column) -> Result<Values, String> {
        let e = |err: polars::prelude::PolarsError| format!("column '{}': {err}", column.name());
        Ok(match column.dtype() {
            DataType::Null => Values::Null(column.len()),
            _ if column.null_count() == column.len() && column.dtype() == &DataType::String => {
                Values::Null(column.len())
            }
            DataType::Int64 => Values::Int(column.i64().map_err(e)?.iter().collect()),
            DataType::Float64 => Values::Float(column.f64().map_err(e)?.iter().collect()),
            DataType::Boolean => Values::Bool(column.bool().map_err(e)?.iter().collect()),
            DataType::String => Values::Text(column.str().map_err(e)?.iter().map(|v| v.map(str::to_string)).collect()),
            other => return Err(format!("column '{}' has type {other}, which a shard cannot carry", column.name())),
        })
    }

    fn into_column(self, name: &str) -> Column {
        match self {
            Values::Null(n) => Column::full_null(name.into(), n, &DataType::String),
            Values::Int(v) => Column::new(name.into(), v),
            Values::Float(v) => Column::new(name.into(), v),
            Values::Bool(v) => Column::new(name.into(), v),
            Values::Text(v) => Column::new(name.into(), v),
        }
    }

    fn len(&self) -> usize {
        match self {
            Values::Null(n) => *n,
            Values::Int(v) => v.len(),
            Values::Float(v) => v.len(),
            Values::Bool(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }

    /// Appends `other` (a column of the same name from the next shard): a
    /// column of nulls takes the type of the other side, as a column
    /// built from all the rows would have.
    fn append(self, other: Values, name: &str) -> Result<Values, String> {
        fn nulls<T>(n: usize) -> Vec<Option<T>> {
            std::iter::repeat_with(|| None).take(n).collect()
        }
        Ok(match (self, other) {
            (Values::Null(a), Values::Null(b)) => Values::Null(a + b),
            (Values::Null(a), Values::Int(b)) => Values::Int(nulls(a).into_iter().chain(b).collect()),
            (Values::Null(a), Values::Float(b)) => Values::Float(nulls(a).into_iter().chain(b).collect()),
            (Values::Null(a), Values::Bool(b)) => Values::Bool(nulls(a).into_iter().chain(b).collect()),
            (Values::Null(a), Values::Text(b)) => Values::Text(nulls(a).into_iter().chain(b).collect()),
            (Values::Int(mut a), Values::Null(b)) => {
                a.extend(nulls(b));
                Values::Int(a)
            }
            (Values::Float(mut a), Values::Null(b)) => {
                a.extend(nulls(b));
                Values::Float(a)
            }
            (Values::Bool(mut a), Values::Null(b)) => {
                a.extend(nulls(b));
                Values::Bool(a)
            }
            (Values::Text(mut a), Values::Null(b)) => {
                a.extend(nulls::<String>(b));
                Values::Text(a)
            }
            (Values::Int(mut a), Values::Int(b)) => {
                a.extend(b);
                Values::Int(a)
            }
            (Values::Float(mut a), Values::Float(b)) => {
                a.extend(b);
                Values::Float(a)
            }
            (Values::Bool(mut a), Values::Bool(b)) => {
                a.extend(b);
                Values::Bool(a)
            }
            (Values::Text(mut a), Values::Text(b)) => {
                a.extend(b);
                Values::Text(a)
            }
            _ => return Err(format!("column '{name}' has different types in different shards")),
        })
    }
}

/// Appends the encoding of `frame` to `out`.
pub fn encode_frame(frame: &DataFrame, out: &mut Vec<u8>) -> Result<(), String> {
    let columns = frame.columns();
    out.extend_from_slice(&(columns.len() as u32).to_le_bytes());
    out.extend_from_slice(&(frame.height() as u64).to_le_bytes());
    for column in columns {
        put_text(out, column.name().as_str());
        match Values::of(column)? {
            Values::Null(_) => out.push(0),
            Values::Int(v) => {
                out.push(1);
                put_cells(out, &v, |out, x| out.extend_from_slice(&x.to_le_bytes()));
            }
            Values::Float(v) => {
                out.push(2);
                put_cells(out, &v, |out, x| out.extend_from_slice(&x.to_bits().to_le_bytes()));
            }
            Values::Bool(v) => {
                out.push(3);
                put_cells(out, &v, |out, x| out.push(u8::from(*x)));
            }
            Values::Text(v) => {
                out.push(4);
                put_cells(out, &v, |out, x| put_text(out, x));
            }
        }
    }
    Ok(())
}

fn put_text(out: &mut Vec<u8>, text: &str) {
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(text.as_bytes());
}

fn put_cells<T>(out: &mut Vec<u8>, cells: &[Option<T>], put: impl Fn(&mut Vec<u8>, &T)) {
    for cell in cells {
        match cell {
            Some(x) => {
                out.push(1);
                put(out, x);
            }
            None => out.push(0),
        }
    }
}

/// Reads frames written by [`encode_frame`] from a byte slice.
pub struct FrameReader<'a> {
    bytes: &'a [u8],
}

/// A frame as decoded: its columns' names and values, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameParts {
    columns: Vec<(String, Values)>,
    height: usize,
}

impl<'a> FrameReader<'a> {
    /// A reader at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> FrameReader<'a> {
        FrameReader { bytes }
    }

    /// Whether every byte was read.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err("the data ends inside a table".into());
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn text(&mut self) -> Result<String, String> {
        let len = u32::from_le_bytes(self.array()?) as usize;
        String::from_utf8(self.take(len)?.to_vec()).map_err(|_| "a text cell is not UTF-8".to_string())
    }

    fn cells<T>(
        &mut self,
        rows: usize,
        mut get: impl FnMut(&mut Self) -> Result<T, String>,
    ) -> Result<Vec<Option<T>>, String> {
        // every cell takes at least its validity byte: a count larger than
        // the bytes left is refused before anything is allocated for it
        if rows > self.bytes.len() {
            return Err("the data ends inside a table".into());
        }
        let mut out = Vec::with_capacity(rows);
        for _ in 0..rows {
            out.push(match self.array::<1>()?[0] {
                0 => None,
                1 => Some(get(self)?),
                _ => return Err("a cell's validity byte is neither 0 nor 1".into()),
            });
        }
        Ok(out)
    }

    /// The next frame.
    pub fn frame(&mut self) -> Result<FrameParts, String> {
        let columns = u32::from_le_bytes(self.array()?) as usize;
        let height = usize::try_from(u64::from_le_bytes(self.array()?)).map_err(|_| "too many rows".to_string())?;
        if columns > self.bytes.len() {
            return Err("the data ends inside a table".into());
        }
        let mut out = Vec::with_capacity(columns);
        for _ in 0..columns {
            let name = self.text()?;
            let values = match self.array::<1>()?[0] {
                0 => Values::Null(height),
                1 => Values::Int(self.cells(height, |r| Ok(i64::from_le_bytes(r.array()?)))?),
                2 => Values::Float(self.cells(height, |r| Ok(f64::from_bits(u64::from_le_bytes(r.array()?))))?),
                3 => Values::Bool(self.cells(height, |r| Ok(r.array::<1>()?[0] != 0))?),
                4 => Values::Text(self.cells(height, |r| r.text())?),
                tag => return Err(format!("unknown column type {tag}")),
            };
            out.push((name, values));
        }
        Ok(FrameParts { columns: out, height })
    }
}

/// Stacks the frames of consecutive shards (in shard order) into one, as
/// one frame built from all their rows: same column names in the same
/// order, a column of nulls in one shard taking the type of the others.
pub fn stack(parts: Vec<FrameParts>) -> Result<DataFrame, String> {
    let mut parts = parts.into_iter();
    let first = parts.next().ok_or_else(|| "no shard holds the table".to_string())?;
    let mut columns = first.columns;
    for part in parts {
        let names_match =
            part.columns.len() == columns.len() && part.columns.iter().zip(&columns).all(|((a, _), (b, _))| a == b);
        if !names_match {
            return Err("the shards' tables have different columns".into());
        }
        let mut merged = Vec::with_capacity(columns.len());
        for ((name, mine), (_, theirs)) in columns.into_iter().zip(part.columns) {
            let values = mine.append(theirs, &name)?;
            merged.push((name, values));
        }
        columns = merged;
    }
    let height = columns.first().map_or(first.height, |(_, v)| v.len());
    let columns: Vec<Column> = columns.into_iter().map(|(name, values)| values.into_column(&name)).collect();
    if columns.is_empty() {
        return DataFrame::new(height, columns).map_err(|e| e.to_string());
    }
    DataFrame::new_infer_height(columns).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(ints: Vec<Option<i64>>, floats: Vec<Option<f64>>, text: Vec<Option<&str>>, nulls: usize) -> DataFrame {
        DataFrame::new_infer_height(vec![
            Column::new("i".into(), ints),
            Column::new("f".into(), floats),
            Column::new("s".into(), text),
            Column::full_null("n".into(), nulls, &DataType::String),
        ])
        .expect("a frame")
    }

    fn round_trip(df: &DataFrame) -> FrameParts {
        let mut bytes = Vec::new();
        encode_frame(df, &mut bytes).expect("encodes");
        let mut reader = FrameReader::new(&bytes);
        let parts = reader.frame().expect("decodes");
        assert!(reader.is_empty());
        parts
    }

    #[test]
    fn frames_stack_bit_for_bit() {
        let a = frame(vec![Some(1), None], vec![Some(0.1), Some(f64::NAN)], vec![Some("x"), None], 2);
        let b = frame(vec![Some(-3)], vec![Some(-0.0)], vec![Some("ü")], 1);
        let whole = stack(vec![round_trip(&a), round_trip(&b)]).expect("stacks");
        assert_eq!(whole.height(), 3);
        let f: Vec<Option<u64>> =
            whole.column("f").unwrap().f64().unwrap().iter().map(|v| v.map(f64::to_bits)).collect();
        assert_eq!(f, vec![Some(0.1f64.to_bits()), Some(f64::NAN.to_bits()), Some((-0.0f64).to_bits())]);
        assert_eq!(whole.column("n").unwrap().dtype(), &DataType::String);
        assert_eq!(whole.column("s").unwrap().str().unwrap().get(2), Some("ü"));
    }

    #[test]
    fn a_column_of_nulls_takes_the_type_of_the_other_shards() {
        let a = DataFrame::new_infer_height(vec![Column::full_null("x".into(), 2, &DataType::String)]).unwrap();
        let b = DataFrame::new_infer_height(vec![Column::new("x".into(), vec![Some(2.5)])]).unwrap();
        let whole = stack(vec![round_trip(&a), round_trip(&b)]).expect("stacks");
        assert_eq!(whole.column("x").unwrap().dtype(), &DataType::Float64);
        assert_eq!(whole.column("x").unwrap().null_count(), 2);
        let c = DataFrame::new_infer_height(vec![Column::new("x".into(), vec![Some("t")])]).unwrap();
        assert!(stack(vec![round_trip(&b), round_trip(&c)]).is_err());
        let mut bytes = Vec::new();
        encode_frame(&b, &mut bytes).unwrap();
        assert!(FrameReader::new(&bytes[..bytes.len() - 1]).frame().is_err());
    }
}
