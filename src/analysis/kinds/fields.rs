//! Reading the numeric fields of a typed result through `serde`, without a
//! detour through JSON: a struct, a struct enum variant or a map (a record
//! whose result is `#[serde(flatten)]`ed serialises as one), each field
//! handed over by name when it is wanted.

use serde::ser::{self, Impossible, Serialize};

use crate::data::flat_rows::{scalar, RowError, Scalar};

/// Calls `found(field, value)` for every top-level field of `value` that
/// `wanted(field)` and that holds a number (an integer, a float, `Some` of
/// one); other values, and a value that is not a struct or a map, are
/// skipped.
pub fn read_numbers<T: ?Sized + Serialize>(
    value: &T,
    wanted: &dyn Fn(&str) -> bool,
    found: &mut dyn FnMut(&'static str, f64),
) {
    let mut reader = Reader { wanted, found, key: None, text: String::new() };
    // Shapes other than a struct or map are nothing to read, not an error.
    let _ = value.serialize(&mut reader);
}

struct Reader<'a> {
    wanted: &'a dyn Fn(&str) -> bool,
    found: &'a mut dyn FnMut(&'static str, f64),
    /// The wanted field whose value comes next (map entries), if any.
    key: Option<&'static str>,
    text: String,
}

impl Reader<'_> {
    fn value<V: ?Sized + Serialize>(&mut self, name: &'static str, value: &V) {
        if !(self.wanted)(name) {
            return;
        }
        self.text.clear();
        let x = match scalar(value, &mut self.text) {
            Ok(Scalar::Float(x)) => x,
            Ok(Scalar::Int(i)) => i as f64,
            _ => return,
        };
        (self.found)(name, x);
    }
}

fn skip<T>() -> Result<T, RowError> {
    Err(RowError("not a struct or map".into()))
}

macro_rules! skip_scalars {
    ($($method:ident: $t:ty),+ $(,)?) => {
        $(fn $method(self, _: $t) -> Result<(), RowError> { skip() })+
    };
}

impl<'r, 'a> ser::Serializer for &'r mut Reader<'a> {
    type Ok = ();
    type Error = RowError;
    type SerializeSeq = Impossible<(), RowError>;
    type SerializeTuple = Impossible<(), RowError>;
    type SerializeTupleStruct = Impossible<(), RowError>;
    type SerializeTupleVariant = Impossible<(), RowError>;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    skip_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_f32: f32,
        serialize_f64: f64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);
    fn serialize_none(self) -> Result<(), RowError> {
        skip()
    }
    fn serialize_some<V: ?Sized + Serialize>(self, v: &V) -> Result<(), RowError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), RowError> {
        skip()
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), RowError> {
        skip()
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), RowError> {
        skip()
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, v: &V) -> Result<(), RowError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<V: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &V,
    ) -> Result<(), RowError> {
        skip()
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, RowError> {
        skip()
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, RowError> {
        skip()
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, RowError> {
        skip()
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, RowError> {
        skip()
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, RowError> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, RowError> {
        Ok(self)
    }
    fn serialize_struct_variant(self, _: &'static str, _: u32, _: &'static str, _: usize) -> Result<Self, RowError> {
        Ok(self)
    }
}

impl ser::SerializeStruct for &mut Reader<'_> {
    type Ok = ();
    type Error = RowError;
    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), RowError> {
        self.value(key, value);
        Ok(())
    }
    fn end(self) -> Result<(), RowError> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for &mut Reader<'_> {
    type Ok = ();
    type Error = RowError;
    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), RowError> {
        self.value(key, value);
        Ok(())
    }
    fn end(self) -> Result<(), RowError> {
        Ok(())
    }
}

impl ser::SerializeMap for &mut Reader<'_> {
    type Ok = ();
    type Error = RowError;
    fn serialize_key<K: ?Sized + Serialize>(&mut self, key: &K) -> Result<(), RowError> {
        self.text.clear();
        self.key = None;
        if let Ok(Scalar::Text) = scalar(key, &mut self.text) {
            // Field names of derived structs are `'static`; match them against
            // the wanted names without allocating.
            self.key = static_name(&self.text, self.wanted);
        }
        Ok(())
    }
    fn serialize_value<V: ?Sized + Serialize>(&mut self, value: &V) -> Result<(), RowError> {
        if let Some(name) = self.key.take() {
            self.value(name, value);
        }
        Ok(())
    }
    fn end(self) -> Result<(), RowError> {
        Ok(())
    }
}

/// The `'static` contract field named `text`, if wanted. Map keys arrive
/// as borrowed text; the registry's field names are the `'static` copies.
fn static_name(text: &str, wanted: &dyn Fn(&str) -> bool) -> Option<&'static str> {
    if !wanted(text) {
        return None;
    }
    super::KINDS.iter().flat_map(|k| k.field_names()).find(|f| *f == text)
}
