//! The generic form of a record: any record type a kind owns, held without
//! an enum variant of its own, so that a new kind needs no edit here or in
//! [`crate::analysis::AnalysisRecord`].
//!
//! A kind's record is a plain struct in the kind's own file that derives
//! `Serialize`, `Deserialize`, `Clone`, `PartialEq` and `Debug` and says
//! which [`Kind`] it is ([`KindRecord::KIND`]); its kind points back at it
//! (`read: typed::read::<TheRecord>`). Then:
//!
//! - a record is made with `AnalysisRecord::from(the_record)`, and written
//!   to `results.json` as `{"test": KIND.name, …its fields, in order…}`,
//!   the bytes a tagged enum variant of the same fields gives;
//! - read back ([`super::Record`]), a record of a known kind deserialises
//!   into its type again ([`super::Record::get`]): `null` in an `f64` field
//!   is NaN (serde_json writes NaN as `null`); a record that does not parse
//!   (written by another version) keeps only its raw fields, as a record of
//!   an unknown kind does, and still renders through them.
//!
//! A record that writes a kernel's result after its identity fields
//! (`#[serde(flatten)] result: TheKernelResult`) reads back too: serde
//! buffers a flattened part before it knows the field types, and that
//! buffer holds a `null` as NaN, so an `f64` of the part reads NaN, as the
//! unflattened fields do. An `Option<f64>` of a flattened part that may be
//! `None` takes `#[serde(default, deserialize_with =
//! "crate::stats::nan_as_none")]`, so that its `null` reads back
//! `None` rather than `Some(NaN)` (both write `null`).
//!
//! Holding the record behind a trait object needs its serialisation erased:
//! [`Tree`] is the serde data model of one value (what `Serialize` called,
//! in order), built by serialising the record once and replayed into any
//! serializer, so results.json, the contract's field reader and
//! `serde_json::to_value` see exactly the calls the struct itself makes.

use std::any::Any;
use std::fmt;

use serde::de::{self, DeserializeOwned, IntoDeserializer};
use serde::ser::{self, Serialize, SerializeMap, Serializer};
use serde_json::{Map, Value};

use super::{Kind, Summary};

/// A record type owned by a kind.
pub trait KindRecord: Serialize + DeserializeOwned + Clone + PartialEq + fmt::Debug + Send + Sync + 'static {
    /// The kind the record is (its `"test"` name and result contract).
    const KIND: &'static Kind;
}

/// A reader of a record of a known kind from its fields in `results.json`
/// (`Kind::read`).
pub type Reader = fn(&Map<String, Value>) -> Result<Typed, String>;

/// Reads a `T` from a record's fields (the `"test"` key is ignored), `null`
/// read as NaN where `T` has an `f64`.
pub fn read<T: KindRecord>(fields: &Map<String, Value>) -> Result<Typed, String> {
    parse::<T>(&Value::Object(fields.clone())).map(Typed::new)
}

/// Reads a `T` from a record of `results.json` (an object; the `"test"`
/// key is ignored), `null` read as NaN where `T` has an `f64`.
pub fn parse<T: KindRecord>(record: &Value) -> Result<T, String> {
    de::Deserialize::deserialize(NullAsNan(record))
        .map_err(|e: serde_json::Error| format!("{} record: {e}", T::KIND.name))
}

/// The object-safe face of a [`KindRecord`].
trait AnyRecord: fmt::Debug + Send + Sync {
    fn kind(&self) -> &'static Kind;
    fn summary(&self) -> Summary;
    fn tree(&self) -> Tree;
    fn clone_box(&self) -> Box<dyn AnyRecord>;
    fn same(&self, other: &dyn AnyRecord) -> bool;
    fn as_any(&self) -> &dyn Any;
}

impl<T: KindRecord> AnyRecord for T {
    fn kind(&self) -> &'static Kind {
        T::KIND
    }
    fn summary(&self) -> Summary {
        T::KIND.summary_of(self)
    }
    fn tree(&self) -> Tree {
        // A derived `Serialize` of a struct cannot fail into a `Tree` (every
        // shape but a tuple or struct variant is kept; records have neither).
        self.serialize(TreeSerializer).unwrap_or_else(|e| Tree::Unsupported(e.0))
    }
    fn clone_box(&self) -> Box<dyn AnyRecord> {
        Box::new(self.clone())
    }
    fn same(&self, other: &dyn AnyRecord) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// Any kind's record, in its own type.
pub struct Typed(Box<dyn AnyRecord>);

impl Typed {
    /// Holds `record`.
    pub fn new<T: KindRecord>(record: T) -> Typed {
        Typed(Box::new(record))
    }

    /// The record's kind.
    pub fn kind(&self) -> &'static Kind {
        self.0.kind()
    }

    /// The record read through its kind's contract.
    pub fn summary(&self) -> Summary {
        self.0.summary()
    }

    /// The record as a `T`, if it is one.
    pub fn get<T: KindRecord>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref::<T>()
    }
}

impl Clone for Typed {
    fn clone(&self) -> Typed {
        Typed(self.0.clone_box())
    }
}

impl PartialEq for Typed {
    fn eq(&self, other: &Typed) -> bool {
        self.0.same(other.0.as_ref())
    }
}

impl fmt::Debug for Typed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// `{"test": name, …fields…}`: the kind's name first, then the record's
/// fields in their order.
impl Serialize for Typed {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let entries = match self.0.tree() {
            Tree::Struct(_, fields) => fields.into_iter().map(|(k, v)| (Tree::Str(k.to_string()), v)).collect(),
            Tree::Map(entries) => entries,
            Tree::Unsupported(why) => return Err(ser::Error::custom(why)),
            _ => return Err(ser::Error::custom(format!("a {} record is not a struct", self.kind().name))),
        };
        let mut map = serializer.serialize_map(Some(entries.len() + 1))?;
        map.serialize_entry("test", self.kind().name)?;
        for (k, v) in &entries {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

// ---------------------------------------------------------------------------
// Tree: one value in the serde data model

/// What a `Serialize` implementation called, replayable into any serializer.
#[derive(Debug, Clone, PartialEq)]
pub enum Tree {
    Bool(bool),
    I64(i64),
    U64(u64),
    F64(f64),
    Str(String),
    None,
    Unit,
    UnitVariant(&'static str, u32, &'static str),
    NewtypeVariant(&'static str, u32, &'static str, Box<Tree>),
    Seq(Vec<Tree>),
    Map(Vec<(Tree, Tree)>),
    Struct(&'static str, Vec<(&'static str, Tree)>),
    /// A shape records do not use (tuple or struct variants, bytes); an
    /// error when replayed.
    Unsupported(String),
}

impl Serialize for Tree {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use ser::{SerializeSeq, SerializeStruct};
        match self {
            Tree::Bool(b) => s.serialize_bool(*b),
            Tree::I64(i) => s.serialize_i64(*i),
            Tree::U64(u) => s.serialize_u64(*u),
            Tree::F64(x) => s.serialize_f64(*x),
            Tree::Str(t) => s.serialize_str(t),
            Tree::None => s.serialize_none(),
            Tree::Unit => s.serialize_unit(),
            Tree::UnitVariant(n, i, v) => s.serialize_unit_variant(n, *i, v),
            Tree::NewtypeVariant(n, i, v, t) => s.serialize_newtype_variant(n, *i, v, t.as_ref()),
            Tree::Seq(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for item in items {
                    seq.serialize_element(item)?;
                }
                seq.end()
            }
            Tree::Map(entries) => {
                let mut map = s.serialize_map(Some(entries.len()))?;
                for (k, v) in entries {
                    map.serialize_entry(k, v)?;
                }
                map.end()
            }
            Tree::Struct(name, fields) => {
                let mut st = s.serialize_struct(name, fields.len())?;
                for (k, v) in fields {
                    st.serialize_field(k, v)?;
                }
                st.end()
            }
            Tree::Unsupported(why) => Err(ser::Error::custom(why)),
        }
    }
}

/// Why a value could not be captured.
#[derive(Debug)]
pub struct TreeError(String);

impl fmt::Display for TreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TreeError {}

impl ser::Error for TreeError {
    fn custom<T: fmt::Display>(msg: T) -> TreeError {
        TreeError(msg.to_string())
    }
}

struct TreeSerializer;

/// A sequence or map being captured.
pub struct Collect {
    items: Vec<Tree>,
    entries: Vec<(Tree, Tree)>,
    key: Option<Tree>,
}

/// A struct being captured.
pub struct CollectStruct(&'static str, Vec<(&'static str, Tree)>);

fn unsupported<T>(what: &str) -> Result<T, TreeError> {
    Err(TreeError(format!("a record field cannot be a {what}")))
}

impl Serializer for TreeSerializer {
    type Ok = Tree;
    type Error = TreeError;
    type SerializeSeq = Collect;
    type SerializeTuple = Collect;
    type SerializeTupleStruct = Collect;
    type SerializeTupleVariant = ser::Impossible<Tree, TreeError>;
    type SerializeMap = Collect;
    type SerializeStruct = CollectStruct;
    type SerializeStructVariant = ser::Impossible<Tree, TreeError>;

    fn serialize_bool(self, v: bool) -> Result<Tree, TreeError> {
        Ok(Tree::Bool(v))
    }
    fn serialize_i8(self, v: i8) -> Result<Tree, TreeError> {
        Ok(Tree::I64(v.into()))
    }
    fn serialize_i16(self, v: i16) -> Result<Tree, TreeError> {
        Ok(Tree::I64(v.into()))
    }
    fn serialize_i32(self, v: i32) -> Result<Tree, TreeError> {
        Ok(Tree::I64(v.into()))
    }
    fn serialize_i64(self, v: i64) -> Result<Tree, TreeError> {
        Ok(Tree::I64(v))
    }
    fn serialize_u8(self, v: u8) -> Result<Tree, TreeError> {
        Ok(Tree::U64(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Tree, TreeError> {
        Ok(Tree::U64(v.into()))
    }
    fn serialize_u32(self, v: u32) -> Result<Tree, TreeError> {
        Ok(Tree::U64(v.into()))
    }
    fn serialize_u64(self, v: u64) -> Result<Tree, TreeError> {
        Ok(Tree::U64(v))
    }
    fn serialize_f32(self, v: f32) -> Result<Tree, TreeError> {
        // replayed as f64, as serde_json writes an f32 (ryu's f32 digits aside)
        unsupported(&format!("f32 ({v})"))
    }
    fn serialize_f64(self, v: f64) -> Result<Tree, TreeError> {
        Ok(Tree::F64(v))
    }
    fn serialize_char(self, v: char) -> Result<Tree, TreeError> {
        Ok(Tree::Str(v.to_string()))
    }
    fn serialize_str(self, v: &str) -> Result<Tree, TreeError> {
        Ok(Tree::Str(v.to_string()))
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<Tree, TreeError> {
        unsupported("byte string")
    }
    fn serialize_none(self) -> Result<Tree, TreeError> {
        Ok(Tree::None)
    }
    fn serialize_some<V: ?Sized + Serialize>(self, v: &V) -> Result<Tree, TreeError> {
        // serde_json writes `Some(v)` as `v`; so does the replay
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Tree, TreeError> {
        Ok(Tree::Unit)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Tree, TreeError> {
        Ok(Tree::Unit)
    }
    fn serialize_unit_variant(self, name: &'static str, i: u32, variant: &'static str) -> Result<Tree, TreeError> {
        Ok(Tree::UnitVariant(name, i, variant))
    }
    fn serialize_newtype_struct<V: ?Sized + Serialize>(self, _: &'static str, v: &V) -> Result<Tree, TreeError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<V: ?Sized + Serialize>(
        self,
        name: &'static str,
        i: u32,
        variant: &'static str,
        v: &V,
    ) -> Result<Tree, TreeError> {
        Ok(Tree::NewtypeVariant(name, i, variant, Box::new(v.serialize(TreeSerializer)?)))
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Collect, TreeError> {
        Ok(Collect { items: Vec::with_capacity(len.unwrap_or(0)), entries: Vec::new(), key: None })
    }
    fn serialize_tuple(self, len: usize) -> Result<Collect, TreeError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Collect, TreeError> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, TreeError> {
        unsupported("tuple variant")
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Collect, TreeError> {
        Ok(Collect { items: Vec::new(), entries: Vec::new(), key: None })
    }
    fn serialize_struct(self, name: &'static str, len: usize) -> Result<CollectStruct, TreeError> {
        Ok(CollectStruct(name, Vec::with_capacity(len)))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, TreeError> {
        unsupported("struct variant")
    }
}

impl ser::SerializeSeq for Collect {
    type Ok = Tree;
    type Error = TreeError;
    fn serialize_element<V: ?Sized + Serialize>(&mut self, v: &V) -> Result<(), TreeError> {
        self.items.push(v.serialize(TreeSerializer)?);
        Ok(())
    }
    fn end(self) -> Result<Tree, TreeError> {
        Ok(Tree::Seq(self.items))
    }
}

impl ser::SerializeTuple for Collect {
    type Ok = Tree;
    type Error = TreeError;
    fn serialize_element<V: ?Sized + Serialize>(&mut self, v: &V) -> Result<(), TreeError> {
        ser::SerializeSeq::serialize_element(self, v)
    }
    fn end(self) -> Result<Tree, TreeError> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeTupleStruct for Collect {
    type Ok = Tree;
    type Error = TreeError;
    fn serialize_field<V: ?Sized + Serialize>(&mut self, v: &V) -> Result<(), TreeError> {
        ser::SerializeSeq::serialize_element(self, v)
    }
    fn end(self) -> Result<Tree, TreeError> {
        ser::SerializeSeq::end(self)
    }
}

impl ser::SerializeMap for Collect {
    type Ok = Tree;
    type Error = TreeError;
    fn serialize_key<K: ?Sized + Serialize>(&mut self, k: &K) -> Result<(), TreeError> {
        self.key = Some(k.serialize(TreeSerializer)?);
        Ok(())
    }
    fn serialize_value<V: ?Sized + Serialize>(&mut self, v: &V) -> Result<(), TreeError> {
        let key = self.key.take().ok_or_else(|| TreeError("a map value without its key".into()))?;
        self.entries.push((key, v.serialize(TreeSerializer)?));
        Ok(())
    }
    fn end(self) -> Result<Tree, TreeError> {
        Ok(Tree::Map(self.entries))
    }
}

impl ser::SerializeStruct for CollectStruct {
    type Ok = Tree;
    type Error = TreeError;
    fn serialize_field<V: ?Sized + Serialize>(&mut self, key: &'static str, v: &V) -> Result<(), TreeError> {
        self.1.push((key, v.serialize(TreeSerializer)?));
        Ok(())
    }
    fn end(self) -> Result<Tree, TreeError> {
        Ok(Tree::Struct(self.0, self.1))
    }
}

// ---------------------------------------------------------------------------
// Reading back: `null` in an f64 is NaN

/// A JSON value deserialised with `null` read as NaN where an `f64` (or
/// `f32`) is wanted, at any depth; everything else as serde_json reads it.
struct NullAsNan<'a>(&'a Value);

impl<'de, 'a> de::Deserializer<'de> for NullAsNan<'a> {
    type Error = serde_json::Error;

    fn deserialize_any<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Array(items) => visitor.visit_seq(Items(items.iter())),
            Value::Object(map) => visitor.visit_map(Entries { iter: map.iter(), value: None }),
            // reached for a value serde buffers (a flattened part): NaN, so
            // that the part's `f64` fields read `null` as the others do
            Value::Null => visitor.visit_f64(f64::NAN),
            Value::Bool(b) => visitor.visit_bool(*b),
            Value::String(s) => visitor.visit_str(s),
            Value::Number(n) => {
                if let Some(u) = n.as_u64() {
                    visitor.visit_u64(u)
                } else if let Some(i) = n.as_i64() {
                    visitor.visit_i64(i)
                } else {
                    visitor.visit_f64(n.as_f64().unwrap_or(f64::NAN))
                }
            }
        }
    }

    fn deserialize_f64<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Null => visitor.visit_f64(f64::NAN),
            _ => self.deserialize_any(visitor),
        }
    }

    fn deserialize_f32<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        self.deserialize_f64(visitor)
    }

    fn deserialize_option<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Self::Error> {
        match self.0 {
            Value::Null => visitor.visit_none(),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_newtype_struct<V: de::Visitor<'de>>(
        self,
        _: &'static str,
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_enum<V: de::Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Self::Error> {
        match self.0 {
            // a unit variant, written as its name
            Value::String(s) => visitor.visit_enum(s.as_str().into_deserializer()),
            _ => Err(de::Error::custom("a record field's enum is written as its name")),
        }
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 char str string bytes byte_buf unit unit_struct
        seq tuple tuple_struct map struct identifier ignored_any
    }
}

struct Items<'a>(std::slice::Iter<'a, Value>);

impl<'de, 'a> de::SeqAccess<'de> for Items<'a> {
    type Error = serde_json::Error;
    fn next_element_seed<T: de::DeserializeSeed<'de>>(&mut self, seed: T) -> Result<Option<T::Value>, Self::Error> {
        self.0.next().map(|v| seed.deserialize(NullAsNan(v))).transpose()
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.0.len())
    }
}

struct Entries<'a> {
    iter: serde_json::map::Iter<'a>,
    value: Option<&'a Value>,
}

impl<'de, 'a> de::MapAccess<'de> for Entries<'a> {
    type Error = serde_json::Error;
    fn next_key_seed<K: de::DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, Self::Error> {
        match self.iter.next() {
            Some((k, v)) => {
                self.value = Some(v);
                seed.deserialize(k.as_str().into_deserializer()).map(Some)
            }
            None => Ok(None),
        }
    }
    fn next_value_seed<V: de::DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Self::Error> {
        let v = self.value.take().ok_or_else(|| de::Error::custom("a map value without its key"))?;
        seed.deserialize(NullAsNan(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

    static K: Kind = Kind {
        name: "typed_probe",
        method: "a probe",
        statistic: Some(super::super::Named { label: "z", field: "z" }),
        df: &[],
        p: Some("p"),
        effect: None,
        ci: None,
        alternative: None,
        alternative_field: None,
        identity: &["metric"],
        apa: None,
        omnibus: false,
        read: read::<Probe>,
    };

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Inner {
        z: f64,
        #[serde(rename = "P")]
        p_upper: f64,
        /// NaN, written `null`, in a flattened part
        w: f64,
        #[serde(default, deserialize_with = "crate::stats::nan_as_none")]
        hi: Option<f64>,
        #[serde(default, deserialize_with = "crate::stats::nan_as_none")]
        mid: Option<f64>,
    }

    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    struct Probe {
        metric: String,
        n: usize,
        shift: i64,
        p: f64,
        lo: Option<f64>,
        grid: Vec<[f64; 2]>,
        adjust: crate::stats::pairwise::PAdjust,
        #[serde(skip_serializing_if = "Option::is_none")]
        #[serde(default)]
        label: Option<String>,
        #[serde(flatten)]
        inner: Inner,
    }

    impl KindRecord for Probe {
        const KIND: &'static Kind = &K;
    }

    fn probe() -> Probe {
        Probe {
            metric: "m".into(),
            n: 12,
            shift: -3,
            p: f64::NAN,
            lo: None,
            grid: vec![[0.5, f64::NAN], [1e-300, 2.0]],
            adjust: crate::stats::pairwise::PAdjust::Holm,
            label: None,
            inner: Inner { z: 1.25, p_upper: 0.1, w: f64::NAN, hi: None, mid: Some(0.5) },
        }
    }

    /// The same record as an internally tagged enum variant writes it.
    #[derive(Serialize)]
    #[serde(tag = "test")]
    enum AsVariant<'a> {
        #[serde(rename = "typed_probe")]
        Probe(&'a Probe),
    }

    #[test]
    fn writes_the_bytes_of_a_tagged_variant() {
        let p = probe();
        let typed = Typed::new(p.clone());
        let want = serde_json::to_string_pretty(&AsVariant::Probe(&p)).unwrap();
        assert_eq!(serde_json::to_string_pretty(&typed).unwrap(), want);
        assert!(want.starts_with("{\n  \"test\": \"typed_probe\",\n  \"metric\": \"m\""), "{want}");
        assert!(want.contains("\"p\": null") && want.contains("\"adjust\": \"holm\""), "{want}");
        assert_eq!(serde_json::to_value(&typed).unwrap(), serde_json::to_value(AsVariant::Probe(&p)).unwrap());
    }

    #[test]
    fn reads_back_typed_with_null_as_nan() {
        let p = probe();
        let value = serde_json::to_value(Typed::new(p.clone())).unwrap();
        let back = read::<Probe>(value.as_object().unwrap()).unwrap();
        let got = back.get::<Probe>().unwrap();
        assert!(got.p.is_nan() && got.grid[0][1].is_nan());
        assert_eq!((got.n, got.shift, got.lo, got.grid[1], got.adjust), (12, -3, None, [1e-300, 2.0], p.adjust));
        assert_eq!((got.inner.z, got.inner.p_upper, got.inner.hi, got.inner.mid), (1.25, 0.1, None, Some(0.5)));
        assert!(got.inner.w.is_nan(), "a flattened part reads null as NaN");
        assert_eq!(serde_json::to_value(&back).unwrap(), value, "and writes the same");
        assert_eq!(back.kind().name, "typed_probe");
        // the contract reads the same values from the typed record and the fields
        let (a, b) = (back.summary(), K.summary_from(value.as_object().unwrap()));
        assert_eq!((a.statistic, b.statistic), (1.25, 1.25));
        assert!(a.p.is_nan() && b.p.is_nan());
        // a record that does not parse is an error naming the kind
        let mut broken = value.as_object().unwrap().clone();
        broken.remove("n");
        assert!(read::<Probe>(&broken).unwrap_err().contains("typed_probe record"));
    }

    #[test]
    fn clones_compare_and_downcast() {
        let a = Typed::new(probe());
        let mut q = probe();
        q.p = 0.5;
        q.grid[0][1] = 3.0; // NaN is equal to nothing, so neither would a record holding one be
        q.inner.w = 0.0;
        let (b, c) = (Typed::new(q.clone()), Typed::new(q));
        assert_eq!(b, c.clone());
        assert_ne!(a, b, "p differs");
        assert!(a.get::<Probe>().is_some());
        assert!(format!("{a:?}").starts_with("Probe {"));
    }
}
