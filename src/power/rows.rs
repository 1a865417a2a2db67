//! Long-format data straight from a simulator's row structs, without a
//! polars frame: the named fields of every row are read through `serde`
//! (the same `Serialize` derive that builds the tidy tables), and checked
//! against the design exactly as [`LongData::from_table`] checks a table.
//!
//! Field values map as the table path maps columns: integers and floats
//! become `f64` metric values; any scalar (integer, float, bool, string)
//! can serve as the subject or factor column and is compared as text (an
//! integer participant `3` is the subject `"3"`, as in the CSV). A metric
//! field that is not a number is an error, as `Table::numeric_column` makes
//! it one.

use std::collections::HashMap;

use serde::ser::{self, Impossible, Serialize};

use crate::data::{Design, LongData};
use crate::error::{StudyError, StudyResult};

/// Which fields of a row struct to read, and where each one goes.
#[derive(Debug, Clone)]
pub struct RowSpec {
    /// Field naming the participant.
    pub subject: String,
    /// Field naming the level of the factor.
    pub factor: String,
    /// Numeric fields, in the order [`LongData::columns`] will hold them.
    pub columns: Vec<String>,
    /// Levels kept, in this order (rows at other levels are left out).
    pub levels: Vec<String>,
    /// Within or between participants.
    pub design: Design,
}

/// Where a field of the row goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Skip,
    Subject,
    Factor,
    Column(usize),
}

/// One value read from a field; text goes to the serialiser's buffer.
enum Value {
    Int(i64),
    Number(f64),
    /// A string, char or enum variant, written to the buffer.
    Text,
    /// A bool, a unit or `None`, written to the buffer: usable as text, not
    /// as a metric.
    Other,
}

/// Reads [`RowSpec`] fields from rows of one struct type. The field layout
/// is learnt from the first row and reused, so reading a row costs one
/// `serialize` call and no name comparisons.
#[derive(Debug, Clone)]
pub struct RowReader {
    spec: RowSpec,
    /// The slot of each field position, learnt from the first row.
    slots: Vec<Slot>,
    /// Per wanted name: whether a field of that name exists.
    found: Vec<bool>,
    what: String,
}

impl RowReader {
    /// A reader for `spec`; `what` names the rows in error messages (e.g.
    /// `"simulated table 'runs'"`).
    pub fn new(spec: RowSpec, what: impl Into<String>) -> RowReader {
        RowReader { spec, slots: Vec::new(), found: Vec::new(), what: what.into() }
    }

    /// The specification read.
    pub fn spec(&self) -> &RowSpec {
        &self.spec
    }

    /// Builds the long-format data of `rows`: rows at levels outside
    /// `spec.levels` are left out; participants are ordered by first
    /// appearance; a participant × level pair (within) or a participant
    /// (between) may occur once; in a within design participants without a
    /// row for every level are dropped listwise. The same rules, errors and
    /// orders as [`LongData::from_table`] with `only_levels`.
    pub fn long_data<T: Serialize>(&mut self, rows: &[T]) -> StudyResult<LongData> {
        let spec = &self.spec;
        let k = spec.levels.len();
        if k < 2 {
            return Err(StudyError::Data {
                path: self.what.clone().into(),
                message: format!(
                    "column '{}' has only one level ({}); a comparison needs at least two",
                    spec.factor,
                    spec.levels.join(", ")
                ),
            });
        }
        let mut subjects_all: Vec<String> = Vec::new();
        let mut subject_index: HashMap<String, usize> = HashMap::new();
        let mut cells: Vec<(usize, usize)> = Vec::with_capacity(rows.len());
        let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); spec.columns.len()];
        let mut level_seen = vec![false; k];
        let mut row_numbers: Vec<usize> = Vec::with_capacity(rows.len());
        let mut seen: HashMap<(usize, usize), usize> = HashMap::with_capacity(rows.len());
        let mut scratch = RowValues::new(spec.columns.len());

        for (row_number, row) in rows.iter().enumerate() {
            self.read(row, &mut scratch)?;
            let spec = &self.spec;
            let level = &scratch.factor;
            let Some(l) = spec.levels.iter().position(|x| x == level) else { continue };
            level_seen[l] = true;
            let s = match subject_index.get(scratch.subject.as_str()) {
                Some(&s) => s,
                None => {
                    let s = subjects_all.len();
                    subjects_all.push(scratch.subject.clone());
                    subject_index.insert(scratch.subject.clone(), s);
                    s
                }
            };
            let key = match spec.design {
                Design::Within => (s, l),
                Design::Between => (s, 0),
            };
            if let Some(first) = seen.insert(key, row_number) {
                let who = &subjects_all[s];
                let what = match spec.design {
                    Design::Within => format!("participant '{who}' at level '{level}'"),
                    Design::Between => format!("participant '{who}' (a between design has one row per participant)"),
                };
                return Err(self.error(format!("{what} appears twice: rows {} and {}", first + 1, row_number + 1)));
            }
            for (column, slot) in values.iter_mut().zip(&scratch.columns) {
                match slot {
                    Some(v) => column.push(*v),
                    None => return Err(self.error(format!("row {}: a metric field is not a number", row_number + 1))),
                }
            }
            cells.push((s, l));
            row_numbers.push(row_number);
        }
        let spec = &self.spec;
        if let Some(absent) = level_seen.iter().position(|s| !s) {
            return Err(self.error(format!("column '{}' has no rows at level '{}'", spec.factor, spec.levels[absent])));
        }

        let mut keep_subject = vec![true; subjects_all.len()];
        if spec.design == Design::Within {
            let mut count = vec![0usize; subjects_all.len()];
            for &(s, _) in &cells {
                count[s] += 1;
            }
            for (keep, c) in keep_subject.iter_mut().zip(&count) {
                *keep = *c == k;
            }
        }
        let all_kept = keep_subject.iter().all(|&keep| keep);
        let (subjects, dropped_subjects, cells, columns) = if all_kept {
            (subjects_all, Vec::new(), cells, values)
        } else {
            let mut new_index = vec![usize::MAX; subjects_all.len()];
            let mut subjects = Vec::new();
            let mut dropped = Vec::new();
            for (i, name) in subjects_all.into_iter().enumerate() {
                if keep_subject[i] {
                    new_index[i] = subjects.len();
                    subjects.push(name);
                } else {
                    dropped.push(name);
                }
            }
            let kept: Vec<usize> = (0..cells.len()).filter(|&r| keep_subject[cells[r].0]).collect();
            let new_cells = kept.iter().map(|&r| (new_index[cells[r].0], cells[r].1)).collect();
            let new_values = values.into_iter().map(|v| kept.iter().map(|&r| v[r]).collect()).collect();
            (subjects, dropped, new_cells, new_values)
        };
        if spec.design == Design::Within && subjects.len() < 2 {
            return Err(self.error(format!(
                "only {} participant(s) have a row for every level of '{}' ({}); a within analysis needs at least 2",
                subjects.len(),
                spec.factor,
                spec.levels.join(", ")
            )));
        }
        let columns = spec.columns.iter().cloned().zip(columns).collect();
        Ok(LongData { design: spec.design, levels: spec.levels.clone(), subjects, dropped_subjects, columns, cells })
    }

    fn error(&self, message: String) -> StudyError {
        StudyError::Data { path: self.what.clone().into(), message }
    }

    /// Reads one row into `out`, learning the field layout on the first call.
    fn read<T: Serialize>(&mut self, row: &T, out: &mut RowValues) -> StudyResult<()> {
        if self.slots.is_empty() {
            self.learn(row)?;
        }
        out.clear();
        let mut collector = Collector { slots: &self.slots, index: 0, out };
        row.serialize(&mut collector).map_err(|e| self.error(e.0))?;
        if collector.index != self.slots.len() {
            return Err(self.error("rows have different fields".into()));
        }
        Ok(())
    }

    /// Finds the position of every wanted field; a missing field is an
    /// error naming the fields there are.
    fn learn<T: Serialize>(&mut self, row: &T) -> StudyResult<()> {
        let mut names = NameCollector::default();
        row.serialize(&mut names).map_err(|e| self.error(e.0))?;
        let spec = &self.spec;
        self.found = vec![false; spec.columns.len() + 2];
        let mut slots = Vec::with_capacity(names.names.len());
        for name in &names.names {
            let slot = if *name == spec.subject {
                self.found[0] = true;
                Slot::Subject
            } else if *name == spec.factor {
                self.found[1] = true;
                Slot::Factor
            } else if let Some(c) = spec.columns.iter().position(|c| c == name) {
                self.found[c + 2] = true;
                Slot::Column(c)
            } else {
                Slot::Skip
            };
            slots.push(slot);
        }
        let wanted = [&spec.subject, &spec.factor].into_iter().chain(spec.columns.iter());
        if let Some((name, _)) = wanted.zip(&self.found).find(|(_, f)| !**f) {
            return Err(self.error(format!("no column '{name}'; the columns are: {}", names.names.join(", "))));
        }
        self.slots = slots;
        Ok(())
    }
}

/// The wanted fields of one row.
struct RowValues {
    subject: String,
    factor: String,
    columns: Vec<Option<f64>>,
    /// Text of a metric field (only ever an error).
    scratch: String,
}

impl RowValues {
    fn new(n: usize) -> Self {
        RowValues { subject: String::new(), factor: String::new(), columns: vec![None; n], scratch: String::new() }
    }

    fn clear(&mut self) {
        self.subject.clear();
        self.factor.clear();
        self.scratch.clear();
        self.columns.iter_mut().for_each(|c| *c = None);
    }
}

#[derive(Debug)]
struct FieldError(String);

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FieldError {}

impl ser::Error for FieldError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        FieldError(msg.to_string())
    }
}

fn not_flat<T>(what: &str) -> Result<T, FieldError> {
    Err(FieldError(format!("a row must be a flat struct; found {what}")))
}

/// Implements every `ser::Serializer` method but `serialize_struct` as "not
/// a flat struct", for the two row-level serialisers below.
macro_rules! struct_only {
    () => {
        fn serialize_bool(self, _: bool) -> Result<(), FieldError> {
            not_flat("a bool")
        }
        fn serialize_i8(self, _: i8) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_i16(self, _: i16) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_i32(self, _: i32) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_i64(self, _: i64) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_u8(self, _: u8) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_u16(self, _: u16) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_u32(self, _: u32) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_u64(self, _: u64) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_f32(self, _: f32) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_f64(self, _: f64) -> Result<(), FieldError> {
            not_flat("a number")
        }
        fn serialize_char(self, _: char) -> Result<(), FieldError> {
            not_flat("a char")
        }
        fn serialize_str(self, _: &str) -> Result<(), FieldError> {
            not_flat("a string")
        }
        fn serialize_bytes(self, _: &[u8]) -> Result<(), FieldError> {
            not_flat("bytes")
        }
        fn serialize_none(self) -> Result<(), FieldError> {
            not_flat("an option")
        }
        fn serialize_some<V: ?Sized + Serialize>(self, _: &V) -> Result<(), FieldError> {
            not_flat("an option")
        }
        fn serialize_unit(self) -> Result<(), FieldError> {
            not_flat("a unit")
        }
        fn serialize_unit_struct(self, _: &'static str) -> Result<(), FieldError> {
            not_flat("a unit struct")
        }
        fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), FieldError> {
            not_flat("an enum")
        }
        fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, _: &V) -> Result<(), FieldError> {
            not_flat("a newtype")
        }
        fn serialize_newtype_variant<V: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &V,
        ) -> Result<(), FieldError> {
            not_flat("an enum")
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, FieldError> {
            not_flat("a sequence")
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, FieldError> {
            not_flat("a tuple")
        }
        fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, FieldError> {
            not_flat("a tuple struct")
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, FieldError> {
            not_flat("an enum")
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, FieldError> {
            not_flat("a map")
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, FieldError> {
            not_flat("an enum")
        }
    };
}

/// Collects the field names of a row.
#[derive(Default)]
struct NameCollector {
    names: Vec<&'static str>,
}

impl ser::Serializer for &mut NameCollector {
    type Ok = ();
    type Error = FieldError;
    type SerializeSeq = Impossible<(), FieldError>;
    type SerializeTuple = Impossible<(), FieldError>;
    type SerializeTupleStruct = Impossible<(), FieldError>;
    type SerializeTupleVariant = Impossible<(), FieldError>;
    type SerializeMap = Impossible<(), FieldError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), FieldError>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, FieldError> {
        Ok(self)
    }
    struct_only!();
}

impl ser::SerializeStruct for &mut NameCollector {
    type Ok = ();
    type Error = FieldError;

    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, _: &V) -> Result<(), FieldError> {
        self.names.push(key);
        Ok(())
    }

    fn end(self) -> Result<(), FieldError> {
        Ok(())
    }
}

/// Reads the wanted fields of a row into [`RowValues`].
struct Collector<'s, 'o> {
    slots: &'s [Slot],
    index: usize,
    out: &'o mut RowValues,
}

impl<'s, 'o, 'a> ser::Serializer for &'a mut Collector<'s, 'o> {
    type Ok = ();
    type Error = FieldError;
    type SerializeSeq = Impossible<(), FieldError>;
    type SerializeTuple = Impossible<(), FieldError>;
    type SerializeTupleStruct = Impossible<(), FieldError>;
    type SerializeTupleVariant = Impossible<(), FieldError>;
    type SerializeMap = Impossible<(), FieldError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), FieldError>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, FieldError> {
        Ok(self)
    }
    struct_only!();
}

impl<'s, 'o, 'a> ser::SerializeStruct for &'a mut Collector<'s, 'o> {
    type Ok = ();
    type Error = FieldError;

    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), FieldError> {
        let slot =
            self.slots.get(self.index).copied().ok_or_else(|| FieldError("rows have different fields".into()))?;
        self.index += 1;
        // subject and level are read as text into reused buffers: no allocation per row
        let as_text = |v: Value, buffer: &mut String| {
            use std::fmt::Write;
            match v {
                Value::Int(x) => {
                    let _ = write!(buffer, "{x}");
                }
                Value::Number(x) => {
                    let _ = write!(buffer, "{x}");
                }
                Value::Text | Value::Other => {}
            }
        };
        match slot {
            Slot::Skip => {}
            Slot::Subject => {
                let v = value.serialize(ValueSerializer { text: &mut self.out.subject })?;
                as_text(v, &mut self.out.subject);
            }
            Slot::Factor => {
                let v = value.serialize(ValueSerializer { text: &mut self.out.factor })?;
                as_text(v, &mut self.out.factor);
            }
            Slot::Column(c) => match value.serialize(ValueSerializer { text: &mut self.out.scratch })? {
                Value::Int(x) => self.out.columns[c] = Some(x as f64),
                Value::Number(x) if x.is_finite() => self.out.columns[c] = Some(x),
                Value::Number(_) => return Err(FieldError(format!("column '{key}': missing or non-finite value"))),
                Value::Text | Value::Other => {
                    return Err(FieldError(format!("column '{key}' holds text or flags, not numbers")))
                }
            },
        }
        Ok(())
    }

    fn end(self) -> Result<(), FieldError> {
        Ok(())
    }
}

/// Serialises one field value into a [`Value`], text into `text` (which
/// the caller clears); integers stay integers, so an id prints as its
/// decimal digits.
struct ValueSerializer<'b> {
    text: &'b mut String,
}

fn int(v: i64) -> Result<Value, FieldError> {
    Ok(Value::Int(v))
}

impl<'b> ser::Serializer for ValueSerializer<'b> {
    type Ok = Value;
    type Error = FieldError;
    type SerializeSeq = Impossible<Value, FieldError>;
    type SerializeTuple = Impossible<Value, FieldError>;
    type SerializeTupleStruct = Impossible<Value, FieldError>;
    type SerializeTupleVariant = Impossible<Value, FieldError>;
    type SerializeMap = Impossible<Value, FieldError>;
    type SerializeStruct = Impossible<Value, FieldError>;
    type SerializeStructVariant = Impossible<Value, FieldError>;

    fn serialize_bool(self, v: bool) -> Result<Value, FieldError> {
        self.text.push_str(if v { "true" } else { "false" });
        Ok(Value::Other)
    }
    fn serialize_i8(self, v: i8) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_i16(self, v: i16) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_i32(self, v: i32) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_i64(self, v: i64) -> Result<Value, FieldError> {
        int(v)
    }
    fn serialize_u8(self, v: u8) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_u16(self, v: u16) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_u32(self, v: u32) -> Result<Value, FieldError> {
        int(v.into())
    }
    fn serialize_u64(self, v: u64) -> Result<Value, FieldError> {
        i64::try_from(v).map_err(|_| FieldError(format!("{v} does not fit a 64-bit signed column"))).and_then(int)
    }
    fn serialize_f32(self, v: f32) -> Result<Value, FieldError> {
        Ok(Value::Number(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Value, FieldError> {
        Ok(Value::Number(v))
    }
    fn serialize_char(self, v: char) -> Result<Value, FieldError> {
        self.text.push(v);
        Ok(Value::Text)
    }
    fn serialize_str(self, v: &str) -> Result<Value, FieldError> {
        self.text.push_str(v.trim());
        Ok(Value::Text)
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<Value, FieldError> {
        Err(FieldError("a field holds bytes".into()))
    }
    fn serialize_none(self) -> Result<Value, FieldError> {
        Ok(Value::Other)
    }
    fn serialize_some<V: ?Sized + Serialize>(self, v: &V) -> Result<Value, FieldError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Value, FieldError> {
        Ok(Value::Other)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Value, FieldError> {
        Ok(Value::Other)
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<Value, FieldError> {
        self.text.push_str(variant);
        Ok(Value::Text)
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, v: &V) -> Result<Value, FieldError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<V: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &V,
    ) -> Result<Value, FieldError> {
        Err(FieldError("a field holds an enum with data".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, FieldError> {
        Err(FieldError("a field holds a sequence".into()))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, FieldError> {
        Err(FieldError("a field holds a tuple".into()))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, FieldError> {
        Err(FieldError("a field holds a tuple struct".into()))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, FieldError> {
        Err(FieldError("a field holds an enum".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, FieldError> {
        Err(FieldError("a field holds a map".into()))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, FieldError> {
        Err(FieldError("a field holds a nested struct".into()))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, FieldError> {
        Err(FieldError("a field holds an enum".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Row {
        participant: usize,
        order: usize,
        level: &'static str,
        x: f64,
        count: usize,
        flag: bool,
    }

    fn row(participant: usize, level: &'static str, x: f64) -> Row {
        Row { participant, order: 0, level, x, count: participant * 2, flag: true }
    }

    fn reader(columns: &[&str], levels: &[&str], design: Design) -> RowReader {
        RowReader::new(
            RowSpec {
                subject: "participant".into(),
                factor: "level".into(),
                columns: columns.iter().map(|c| c.to_string()).collect(),
                levels: levels.iter().map(|l| l.to_string()).collect(),
                design,
            },
            "rows",
        )
    }

    #[test]
    fn rows_become_long_data_with_levels_filtered_and_incomplete_subjects_dropped() {
        let rows = [
            row(1, "base", 9.0),
            row(1, "b", 2.0),
            row(1, "a", 1.0),
            row(0, "a", 3.0),
            row(0, "b", 4.0),
            row(2, "a", 5.0),
            row(3, "b", 6.0),
            row(3, "a", 7.0),
        ];
        let data = reader(&["x", "count"], &["a", "b"], Design::Within).long_data(&rows).expect("valid rows");
        assert_eq!(data.levels, ["a", "b"]);
        assert_eq!(data.subjects, ["1", "0", "3"]);
        assert_eq!(data.dropped_subjects, ["2"]);
        assert_eq!(data.within_matrix("x"), [1.0, 2.0, 3.0, 4.0, 7.0, 6.0]);
        assert_eq!(data.column("count"), Some(&[2.0, 2.0, 0.0, 0.0, 6.0, 6.0][..]));
    }

    #[test]
    fn bad_rows_are_errors() {
        let twice = [row(0, "a", 1.0), row(0, "a", 2.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Within).long_data(&twice).unwrap_err().to_string();
        assert!(e.contains("participant '0' at level 'a' appears twice: rows 1 and 2"), "{e}");
        let e = reader(&["y"], &["a", "b"], Design::Within).long_data(&twice).unwrap_err().to_string();
        assert!(e.contains("no column 'y'") && e.contains("participant, order, level, x, count, flag"), "{e}");
        let e = reader(&["flag"], &["a", "b"], Design::Within).long_data(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("not numbers"), "{e}");
        let e = reader(&["x"], &["a", "c"], Design::Within).long_data(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("no rows at level 'c'"), "{e}");
        let one_each = [row(0, "a", 1.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Between).long_data(&one_each).unwrap_err().to_string();
        assert!(e.contains("a between design has one row per participant"), "{e}");
        let e = reader(&["x"], &["a", "b"], Design::Within).long_data(&one_each).unwrap_err().to_string();
        assert!(e.contains("only 1 participant(s)"), "{e}");
    }
}
