//! Reading row structs field by field through `serde`, without a detour
//! through JSON: the one definition of a "row" (a flat struct whose fields
//! are scalars), shared by the output tables (`report::rows`) and the power
//! sweep (`power::rows`).
//!
//! [`visit_fields`] walks the fields of a row in declaration order and hands
//! each name and value to a [`FieldVisitor`]; a row that is not a struct is an
//! error. [`scalar`] reads one field value as a [`Scalar`], appending any text
//! to a buffer the caller owns, so reading a row on a hot path need not
//! allocate.

use serde::ser::{self, Impossible, Serialize};

/// A row or a field value that is not of the flat shape, or a custom error
/// raised by a `Serialize` implementation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RowError(pub String);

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

fn not_flat<T>(what: &str) -> Result<T, RowError> {
    Err(RowError(format!("a row must be a flat struct; found {what}")))
}

/// One `ser::Serializer` method per `method: type` pair, each returning
/// `$body` with the value bound to `$v`.
macro_rules! each_type {
    ($ok:ty, $v:ident => $body:expr; $($method:ident: $t:ty),+ $(,)?) => {
        $(
            fn $method(self, $v: $t) -> Result<$ok, RowError> {
                $body
            }
        )+
    };
}

/// The `ser::Serializer` methods both serialisers below reject alike:
/// bytes and every compound shape but a plain struct; an enum variant with
/// one value is rejected as `$newtype_variant`.
macro_rules! not_compound {
    ($newtype_variant:literal) => {
        fn serialize_newtype_variant<V: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &V,
        ) -> Result<Self::Ok, RowError> {
            not_flat($newtype_variant)
        }
        fn serialize_bytes(self, _: &[u8]) -> Result<Self::Ok, RowError> {
            not_flat("bytes")
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, RowError> {
            not_flat("a sequence")
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, RowError> {
            not_flat("a tuple")
        }
        fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, RowError> {
            not_flat("a tuple struct")
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, RowError> {
            not_flat("an enum")
        }
        fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, RowError> {
            not_flat("a map")
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, RowError> {
            not_flat("an enum")
        }
    };
}

/// Receives the fields of one row, in declaration order.
pub trait FieldVisitor {
    /// One field: its name and its value (read it with [`scalar`], or not at
    /// all to skip it).
    fn field<V: ?Sized + Serialize>(&mut self, name: &'static str, value: &V) -> Result<(), RowError>;
}

/// Hands every field of `row` to `visitor`. A row that serialises as
/// anything but a struct (a number, a sequence, a map, an enum, …) is the
/// error "a row must be a flat struct; found …"; an error of the visitor
/// stops the walk and is returned as is.
pub fn visit_fields<T: ?Sized + Serialize, F: FieldVisitor>(row: &T, visitor: &mut F) -> Result<(), RowError> {
    row.serialize(StructOnly(visitor))
}

/// The row-level serialiser: accepts a struct and nothing else.
struct StructOnly<'v, F>(&'v mut F);

impl<'v, F: FieldVisitor> ser::Serializer for StructOnly<'v, F> {
    type Ok = ();
    type Error = RowError;
    type SerializeSeq = Impossible<(), RowError>;
    type SerializeTuple = Impossible<(), RowError>;
    type SerializeTupleStruct = Impossible<(), RowError>;
    type SerializeTupleVariant = Impossible<(), RowError>;
    type SerializeMap = Impossible<(), RowError>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), RowError>;

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, RowError> {
        Ok(self)
    }
    fn serialize_bool(self, _: bool) -> Result<(), RowError> {
        not_flat("a bool")
    }
    each_type!((), _v => not_flat("a number");
        serialize_i8: i8, serialize_i16: i16, serialize_i32: i32, serialize_i64: i64,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32, serialize_u64: u64,
        serialize_f32: f32, serialize_f64: f64);
    fn serialize_char(self, _: char) -> Result<(), RowError> {
        not_flat("a char")
    }
    fn serialize_str(self, _: &str) -> Result<(), RowError> {
        not_flat("a string")
    }
    not_compound!("an enum");
    fn serialize_none(self) -> Result<(), RowError> {
        not_flat("an option")
    }
    fn serialize_some<V: ?Sized + Serialize>(self, _: &V) -> Result<(), RowError> {
        not_flat("an option")
    }
    fn serialize_unit(self) -> Result<(), RowError> {
        not_flat("a unit")
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), RowError> {
        not_flat("a unit struct")
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), RowError> {
        not_flat("an enum")
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, _: &V) -> Result<(), RowError> {
        not_flat("a newtype")
    }
}

impl<'v, F: FieldVisitor> ser::SerializeStruct for StructOnly<'v, F> {
    type Ok = ();
    type Error = RowError;

    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), RowError> {
        self.0.field(key, value)
    }

    fn end(self) -> Result<(), RowError> {
        Ok(())
    }
}

/// One field value. The text of [`Scalar::Text`] is in the buffer given to
/// [`scalar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scalar {
    /// Any integer type (a `u64` above `i64::MAX` is an error).
    Int(i64),
    /// `f32` or `f64`.
    Float(f64),
    Bool(bool),
    /// A string, a char or a unit enum variant (its name), appended to the
    /// buffer untrimmed.
    Text,
    /// `None`, `()` or a unit struct.
    Null,
}

/// Reads one field value; `Some(x)` and newtypes are read through to `x`.
/// Text is appended to `text` (the caller clears it). A value that is not a
/// scalar (a sequence, map, nested struct, enum with data or bytes) is the
/// error "a row must be a flat struct; found …".
pub fn scalar<V: ?Sized + Serialize>(value: &V, text: &mut String) -> Result<Scalar, RowError> {
    value.serialize(ScalarSerializer { text })
}

/// The field-level serialiser behind [`scalar`].
struct ScalarSerializer<'b> {
    text: &'b mut String,
}

impl<'b> ser::Serializer for ScalarSerializer<'b> {
    type Ok = Scalar;
    type Error = RowError;
    type SerializeSeq = Impossible<Scalar, RowError>;
    type SerializeTuple = Impossible<Scalar, RowError>;
    type SerializeTupleStruct = Impossible<Scalar, RowError>;
    type SerializeTupleVariant = Impossible<Scalar, RowError>;
    type SerializeMap = Impossible<Scalar, RowError>;
    type SerializeStruct = Impossible<Scalar, RowError>;
    type SerializeStructVariant = Impossible<Scalar, RowError>;

    fn serialize_bool(self, v: bool) -> Result<Scalar, RowError> {
        Ok(Scalar::Bool(v))
    }
    each_type!(Scalar, v => Ok(Scalar::Int(v.into()));
        serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_u8: u8, serialize_u16: u16, serialize_u32: u32);
    fn serialize_i64(self, v: i64) -> Result<Scalar, RowError> {
        Ok(Scalar::Int(v))
    }
    fn serialize_u64(self, v: u64) -> Result<Scalar, RowError> {
        i64::try_from(v).map(Scalar::Int).map_err(|_| RowError(format!("{v} does not fit a 64-bit signed column")))
    }
    fn serialize_f32(self, v: f32) -> Result<Scalar, RowError> {
        Ok(Scalar::Float(v.into()))
    }
    fn serialize_f64(self, v: f64) -> Result<Scalar, RowError> {
        Ok(Scalar::Float(v))
    }
    fn serialize_char(self, v: char) -> Result<Scalar, RowError> {
        self.text.push(v);
        Ok(Scalar::Text)
    }
    fn serialize_str(self, v: &str) -> Result<Scalar, RowError> {
        self.text.push_str(v);
        Ok(Scalar::Text)
    }
    not_compound!("an enum with data");
    fn serialize_none(self) -> Result<Scalar, RowError> {
        Ok(Scalar::Null)
    }
    fn serialize_some<V: ?Sized + Serialize>(self, v: &V) -> Result<Scalar, RowError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Scalar, RowError> {
        Ok(Scalar::Null)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Scalar, RowError> {
        Ok(Scalar::Null)
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<Scalar, RowError> {
        self.text.push_str(variant);
        Ok(Scalar::Text)
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, v: &V) -> Result<Scalar, RowError> {
        v.serialize(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, RowError> {
        not_flat("a nested struct")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;

    #[derive(Serialize)]
    enum Kind {
        Plain,
        Tagged(u8),
    }

    #[derive(Serialize)]
    struct Id(u32);

    #[derive(Serialize)]
    struct Row {
        id: Id,
        name: &'static str,
        initial: char,
        kind: Kind,
        x: f32,
        ok: bool,
        maybe: Option<i16>,
        some: Option<u64>,
        unit: (),
    }

    /// Collects every field as (name, scalar, text).
    #[derive(Default)]
    struct Collect(Vec<(&'static str, Scalar, String)>);

    impl FieldVisitor for Collect {
        fn field<V: ?Sized + Serialize>(&mut self, name: &'static str, value: &V) -> Result<(), RowError> {
            let mut text = String::new();
            let v = scalar(value, &mut text)?;
            self.0.push((name, v, text));
            Ok(())
        }
    }

    #[test]
    fn fields_are_read_in_order_as_scalars_with_text_in_the_buffer() {
        let row = Row {
            id: Id(7),
            name: " a b ",
            initial: 'q',
            kind: Kind::Plain,
            x: 0.5,
            ok: true,
            maybe: None,
            some: Some(3),
            unit: (),
        };
        let mut got = Collect::default();
        visit_fields(&row, &mut got).unwrap();
        let expected = [
            ("id", Scalar::Int(7), ""),
            ("name", Scalar::Text, " a b "),
            ("initial", Scalar::Text, "q"),
            ("kind", Scalar::Text, "Plain"),
            ("x", Scalar::Float(0.5), ""),
            ("ok", Scalar::Bool(true), ""),
            ("maybe", Scalar::Null, ""),
            ("some", Scalar::Int(3), ""),
            ("unit", Scalar::Null, ""),
        ];
        assert_eq!(got.0.len(), expected.len());
        for ((name, v, text), (e_name, e_v, e_text)) in got.0.iter().zip(expected) {
            assert_eq!((*name, *v, text.as_str()), (e_name, e_v, e_text));
        }
    }

    #[test]
    fn text_is_appended_to_the_buffer() {
        let mut text = String::from("x=");
        assert_eq!(scalar("y", &mut text), Ok(Scalar::Text));
        assert_eq!(text, "x=y");
    }

    #[test]
    fn rows_and_fields_of_other_shapes_are_errors() {
        let mut sink = Collect::default();
        let message = |e: RowError| e.0;
        assert_eq!(message(visit_fields(&3u8, &mut sink).unwrap_err()), "a row must be a flat struct; found a number");
        assert_eq!(
            message(visit_fields(&vec![1u8], &mut sink).unwrap_err()),
            "a row must be a flat struct; found a sequence"
        );
        let mut text = String::new();
        assert_eq!(
            message(scalar(&vec![1u8], &mut text).unwrap_err()),
            "a row must be a flat struct; found a sequence"
        );
        assert_eq!(
            message(scalar(&Kind::Tagged(1), &mut text).unwrap_err()),
            "a row must be a flat struct; found an enum with data"
        );
        assert_eq!(
            message(scalar(&u64::MAX, &mut text).unwrap_err()),
            format!("{} does not fit a 64-bit signed column", u64::MAX)
        );
        assert_eq!(scalar(&(i64::MAX as u64), &mut text), Ok(Scalar::Int(i64::MAX)));
        assert!(sink.0.is_empty() && text.is_empty());
    }
}
