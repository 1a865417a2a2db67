//! The result contract every test kind fulfils, once: which fields of its
//! record are the statistic, the degrees of freedom, the p-value, the effect
//! size, the confidence interval and the alternative, the way R's `htest`
//! (`statistic`, `parameter`, `p.value`, `estimate`, `conf.int`,
//! `alternative`, `method`) or a pingouin one-row table names them.
//!
//! A [`Kind`] holds only field names; [`Kind::summary_of`] reads them from a
//! typed result (any `Serialize` struct: a kernel's result or a record, with
//! no detour through JSON, so the power sweep can use it on every
//! replication) and [`Kind::summary_from`] from a record read back from
//! `results.json`. Both give the same [`Summary`], so the report, `study
//! check`, `--seeds` and `study power` agree on what "the" p-value of a test
//! is.

use serde::Serialize;
use serde_json::{Map, Value};

/// A reported quantity: how it is printed and the record field that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Named {
    /// Its symbol in tables and APA strings (`F`, `t`, `q`, `η²p`, `g`).
    pub label: &'static str,
    /// The record field holding the value (`F`, `t`, `q`, `partial_eta_sq`).
    pub field: &'static str,
}

/// The most degrees of freedom a statistic has (F has two).
pub const MAX_DF: usize = 2;

/// One test kind: its `"test"` name, its method and where its record keeps
/// each part of the result contract. Kinds without a test (descriptives,
/// reliability, counts) have no statistic and no p-value.
#[derive(Debug)]
pub struct Kind {
    /// The record's `"test"` key in `results.json`.
    pub name: &'static str,
    /// The method, as a sentence (R's `htest$method`).
    pub method: &'static str,
    /// The test statistic.
    pub statistic: Option<Named>,
    /// The degrees-of-freedom fields of the statistic, in order, matching
    /// the p-value reported (the corrected df for a corrected p).
    pub df: &'static [&'static str],
    /// The p-value field (`p_gg`, `p_adj`, `p`).
    pub p: Option<&'static str>,
    /// The effect size.
    pub effect: Option<Named>,
    /// The fields of the confidence interval's lower and upper limit.
    pub ci: Option<[&'static str; 2]>,
    /// The alternative hypothesis, when fixed by the method
    /// (`"two.sided"`); see [`Kind::alternative_field`].
    pub alternative: Option<&'static str>,
    /// A field holding the alternative, when the record has one.
    pub alternative_field: Option<&'static str>,
    /// The fields that say which result a record is (besides `"test"`),
    /// e.g. `metric`, `a`, `b`; `study check` keys records by them.
    pub identity: &'static [&'static str],
    /// The result as an APA-style string (`F(2.25, 31.57) = 0.70, p = .521`),
    /// when the kind has one.
    pub apa: Option<fn(&Summary) -> String>,
    /// Whether the kind is a metric's omnibus test (the one a report's
    /// summary paragraph names).
    pub omnibus: bool,
    /// How a record of the kind is read back into its own type
    /// (`typed::read::<TheRecord>`, see [`super::typed`]).
    pub read: super::typed::Reader,
}

/// One result read through its kind's contract. Missing values are NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// The kind read.
    pub kind: &'static Kind,
    /// The statistic's value (NaN without one).
    pub statistic: f64,
    /// The degrees of freedom, `df_len` of them.
    pub df: [f64; MAX_DF],
    /// How many entries of `df` are used.
    pub df_len: usize,
    /// The p-value (NaN without one).
    pub p: f64,
    /// The effect size (NaN without one).
    pub effect: f64,
    /// The confidence interval (NaN without one).
    pub ci: [f64; 2],
}

impl Summary {
    /// A summary with every value missing.
    fn empty(kind: &'static Kind) -> Summary {
        Summary {
            kind,
            statistic: f64::NAN,
            df: [f64::NAN; MAX_DF],
            df_len: kind.df.len().min(MAX_DF),
            p: f64::NAN,
            effect: f64::NAN,
            ci: [f64::NAN; 2],
        }
    }

    /// The used degrees of freedom.
    pub fn df(&self) -> &[f64] {
        &self.df[..self.df_len]
    }

    /// The APA string of the result, if its kind has one.
    pub fn apa(&self) -> Option<String> {
        self.kind.apa.map(|f| f(self))
    }

    /// Stores `value` if `field` is one of the contract's fields.
    fn set(&mut self, field: &str, value: f64) {
        let k = self.kind;
        if k.statistic.is_some_and(|s| s.field == field) {
            self.statistic = value;
        }
        if k.p == Some(field) {
            self.p = value;
        }
        if k.effect.is_some_and(|e| e.field == field) {
            self.effect = value;
        }
        if let Some(i) = k.df.iter().take(MAX_DF).position(|d| *d == field) {
            self.df[i] = value;
        }
        if let Some(i) = k.ci.and_then(|ci| ci.iter().position(|c| *c == field)) {
            self.ci[i] = value;
        }
    }
}

/// Kinds are registered once, by name: two kinds are the same when their
/// names are.
impl PartialEq for Kind {
    fn eq(&self, other: &Kind) -> bool {
        self.name == other.name
    }
}

impl Eq for Kind {}

impl Kind {
    /// Whether the kind has a p-value (it is a test).
    pub fn is_test(&self) -> bool {
        self.p.is_some()
    }

    /// The contract's fields that hold numbers.
    pub fn field_names(&self) -> impl Iterator<Item = &'static str> + '_ {
        let named = |n: Option<Named>| n.map(|n| n.field);
        named(self.statistic)
            .into_iter()
            .chain(self.p)
            .chain(named(self.effect))
            .chain(self.df.iter().copied())
            .chain(self.ci.into_iter().flatten())
    }

    /// Whether `field` is part of the contract.
    fn reads(&self, field: &str) -> bool {
        self.field_names().any(|f| f == field)
    }

    /// The summary of a typed result: a kernel's result struct or a record
    /// (a struct, or a map such as a record with a flattened result) with
    /// the contract's field names; a field that is absent or not a number is
    /// NaN. Reads the fields without allocating (see [`super::fields`]).
    pub fn summary_of<T: ?Sized + Serialize>(&'static self, result: &T) -> Summary {
        let mut summary = Summary::empty(self);
        super::fields::read_numbers(result, &|field| self.reads(field), &mut |field, x| summary.set(field, x));
        summary
    }

    /// The summary of a record read back from `results.json` (`null`, a
    /// missing field or text read as NaN).
    pub fn summary_from(&'static self, fields: &Map<String, Value>) -> Summary {
        let mut summary = Summary::empty(self);
        for field in self.field_names() {
            summary.set(field, fields.get(field).and_then(Value::as_f64).unwrap_or(f64::NAN));
        }
        summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static K: Kind = Kind {
        name: "k",
        method: "a test",
        statistic: Some(Named { label: "F", field: "F" }),
        df: &["df1", "df2"],
        p: Some("p"),
        effect: Some(Named { label: "η²", field: "eta" }),
        ci: Some(["lo", "hi"]),
        alternative: Some("two.sided"),
        alternative_field: None,
        identity: &["metric"],
        apa: None,
        omnibus: true,
        read: super::super::typed::read::<R>,
    };

    #[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
    struct R {
        metric: String,
        #[serde(rename = "F")]
        f: f64,
        df1: usize,
        df2: f64,
        p: f64,
        eta: f64,
        lo: Option<f64>,
        hi: Option<f64>,
    }

    impl super::super::typed::KindRecord for R {
        const KIND: &'static Kind = &K;
    }

    #[test]
    fn typed_and_read_back_summaries_agree() {
        let r = R { metric: "m".into(), f: 3.5, df1: 2, df2: 30.5, p: 0.04, eta: 0.2, lo: Some(0.1), hi: None };
        let typed = K.summary_of(&r);
        assert_eq!((typed.statistic, typed.p, typed.effect), (3.5, 0.04, 0.2));
        assert_eq!(typed.df(), [2.0, 30.5]);
        assert_eq!(typed.ci[0], 0.1);
        assert!(typed.ci[1].is_nan());
        let json = serde_json::to_value(&r).unwrap();
        let back = K.summary_from(json.as_object().unwrap());
        assert_eq!((back.statistic, back.p, back.effect, back.df, back.ci[0]), (3.5, 0.04, 0.2, [2.0, 30.5], 0.1));
        assert!(back.ci[1].is_nan());
    }

    #[test]
    fn missing_fields_are_nan() {
        let s = K.summary_of(&3.0);
        assert!(s.p.is_nan() && s.statistic.is_nan());
        let s = K.summary_from(&Map::new());
        assert!(s.p.is_nan() && s.effect.is_nan() && s.df.iter().all(|d| d.is_nan()));
    }
}
