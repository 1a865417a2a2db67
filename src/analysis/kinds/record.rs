//! A record of `results.json` read back with its kind: the registered
//! [`Kind`] of its `"test"`, its fields as they were written and the record
//! in its kind's own type ([`super::typed::KindRecord`], [`Record::get`]). A record of a kind this version does not
//! know keeps its raw object (`kind` is `None`), so it is still shown and
//! compared field by field; so does a record of a known kind that does not
//! parse as its type (`typed` is `None`).

use serde_json::{Map, Value};

use super::typed::{KindRecord, Typed};
use super::{kind, Kind, Summary};

/// One analysis record read from `results.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The registered kind of its `"test"`, `None` for an unknown test.
    pub kind: Option<&'static Kind>,
    /// Its `"test"` key.
    pub test: String,
    /// The whole record, `"test"` included.
    pub fields: Map<String, Value>,
    /// The record in its kind's own type, when the fields parse as it.
    pub typed: Option<Typed>,
}

impl Record {
    /// Reads a record: an object with a string `"test"`; `None` otherwise.
    pub fn from_value(value: &Value) -> Option<Record> {
        let fields = value.as_object()?;
        let test = fields.get("test")?.as_str()?.to_string();
        let kind = kind(&test);
        let typed = kind.and_then(|k| (k.read)(fields).ok());
        Some(Record { kind, test, fields: fields.clone(), typed })
    }

    /// The records of a document `{"analyses": [ … ]}` (entries that are not
    /// records are skipped).
    pub fn all(doc: &Value) -> Vec<Record> {
        doc.get("analyses")
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Record::from_value).collect())
            .unwrap_or_default()
    }

    /// The summary through its kind's contract (`None` for an unknown kind).
    pub fn summary(&self) -> Option<Summary> {
        self.kind.map(|k| k.summary_from(&self.fields))
    }

    /// The record as a `T`, when it was read back as one.
    pub fn get<T: KindRecord>(&self) -> Option<&T> {
        self.typed.as_ref().and_then(Typed::get)
    }

    /// Whether the record is of the kind `kind`.
    pub fn is(&self, kind: &Kind) -> bool {
        self.test == kind.name
    }

    /// Field `field` as a number (NaN when absent or not a number).
    pub fn num(&self, field: &str) -> f64 {
        self.fields.get(field).and_then(Value::as_f64).unwrap_or(f64::NAN)
    }

    /// Field `field` as text (empty when absent or not a string).
    pub fn text(&self, field: &str) -> &str {
        self.fields.get(field).and_then(Value::as_str).unwrap_or("")
    }

    /// The fields that say which result the record is: its kind's identity,
    /// or for an unknown kind every field any kind identifies by.
    pub fn identity(&self) -> Vec<&'static str> {
        match self.kind {
            Some(k) => k.identity.to_vec(),
            None => super::identifying_fields().into_iter().filter(|f| *f != "test").collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn known_and_unknown_records() {
        let r = Record::from_value(&json!({"test": "rm_anova", "metric": "m", "F": 2.0, "p_gg": 0.04, "p": 0.01,
            "df1_gg": 1.5, "df2_gg": 20.5, "partial_eta_sq": null}))
        .unwrap();
        let s = r.summary().unwrap();
        assert_eq!((s.statistic, s.p, s.df()), (2.0, 0.04, &[1.5, 20.5][..]));
        assert!(s.effect.is_nan(), "null reads as NaN");
        assert_eq!(s.apa().unwrap(), "F(1.50, 20.50) = 2.00, p = .040");
        let u = Record::from_value(&json!({"test": "bayes_factor", "metric": "m", "chi_sq": 3.0})).unwrap();
        assert!(u.kind.is_none() && u.summary().is_none());
        assert_eq!(u.fields["chi_sq"], 3.0);
        assert!(u.identity().contains(&"metric"));
        assert!(Record::from_value(&json!({"metric": "m"})).is_none());
        assert_eq!(Record::all(&json!({"analyses": [{"test": "x"}, 3]})).len(), 1);
    }
}
