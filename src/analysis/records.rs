//! One serialisable record per reported result. `results.json` is
//! `{"analyses": [record, …]}`; each record carries a `"test"` key (its
//! kind's name) and its fields, which scripts and baselines rely on. What
//! the fields mean (statistic, df, p, effect, CI) is said once, by the
//! record's [`Kind`]; read back, a record is a [`super::kinds::Record`].
//!
//! Every kind's record is a type of its own that implements [`KindRecord`]
//! (in the kind's file under [`super::kinds`], or beside the analysis that
//! makes it: [`super::nonpar_records`], [`super::survival_records`]); an
//! [`AnalysisRecord`] holds any of them, made by `AnalysisRecord::from(record)`
//! and read with [`AnalysisRecord::get`], so a new kind needs no edit here
//! (see [`super::kinds::typed`]).

use serde::Serialize;

use super::kinds::typed::{KindRecord, Typed};
use super::kinds::{Kind, Summary};

/// A reported result: a record of any registered kind, written to
/// `results.json` as `{"test": its kind's name, …its fields…}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct AnalysisRecord(Typed);

impl<T: KindRecord> From<T> for AnalysisRecord {
    fn from(record: T) -> AnalysisRecord {
        AnalysisRecord(Typed::new(record))
    }
}

impl From<Typed> for AnalysisRecord {
    fn from(record: Typed) -> AnalysisRecord {
        AnalysisRecord(record)
    }
}

impl AnalysisRecord {
    /// The record's registered kind: its result contract (see
    /// [`crate::analysis::kinds`]).
    pub fn kind(&self) -> &'static Kind {
        self.0.kind()
    }

    /// The record's test name as written in the `"test"` key.
    pub fn test_name(&self) -> &'static str {
        self.kind().name
    }

    /// The record read through its kind's contract.
    pub fn summary(&self) -> Summary {
        self.0.summary()
    }

    /// The record as a `T`, if it is one.
    pub fn get<T: KindRecord>(&self) -> Option<&T> {
        self.0.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::kinds::{correlation, describe, posthoc};

    #[test]
    fn every_record_has_a_registered_kind_matching_its_tag() {
        let records = [
            AnalysisRecord::from(describe::PatternRecord { level: "x".into(), pattern: "p".into(), count: 1 }),
            AnalysisRecord::from(correlation::MatrixRecord {
                variables: vec!["a".into(), "b".into()],
                r: vec![vec![1.0, f64::NAN], vec![f64::NAN, 1.0]],
                p: vec![vec![0.0, 0.5], vec![0.5, 0.0]],
                n: 3,
                adjust: None,
                p_adjusted: None,
            }),
            AnalysisRecord::from(posthoc::TukeyRecord {
                metric: "m".into(),
                design: crate::data::Design::Within,
                a: "a".into(),
                b: "b".into(),
                diff: -0.5,
                se: 0.1,
                df: 28.0,
                q: 7.07,
                p_adj: 0.001,
                ci_low: -0.8,
                ci_high: -0.2,
            }),
            // flattened kernel results, with NaN (written null) and None
            AnalysisRecord::from(describe::DescriptivesRecord {
                metric: "m".into(),
                level: "x".into(),
                result: crate::stats::descriptive::Descriptives {
                    sd: f64::NAN,
                    ..crate::stats::descriptive::describe(&[2.0, 3.0], 0.95).unwrap()
                },
            }),
            AnalysisRecord::from(correlation::PearsonRecord {
                x: "a".into(),
                y: "b".into(),
                result: crate::stats::correlation::pearson(&[1.0, 2.0, 4.0], &[1.0, 3.0, 2.0], 0.95).unwrap(),
            }),
            AnalysisRecord::from(crate::analysis::nonpar_records::PairwiseWilcoxonRecord {
                pair: crate::analysis::nonpar_records::SignedRankRecord {
                    metric: "m".into(),
                    a: "a".into(),
                    b: "b".into(),
                    w_plus: 3.0,
                    w_min: 3.0,
                    z: None,
                    p: f64::NAN,
                    method: "exact".into(),
                    rbc: 0.0,
                    hl_estimate: Some(0.25),
                    hl_ci_low: None,
                    hl_ci_high: Some(f64::NAN),
                    conf_level: None,
                    n: 3,
                    n_zero: 0,
                },
                p_adj: 1.0,
                adjust: "holm".into(),
            }),
        ];
        for rec in &records {
            let json = serde_json::to_value(rec).expect("a record serialises");
            assert_eq!(json["test"], rec.test_name());
            assert!(crate::analysis::kinds::kind(rec.test_name()).is_some());
            // the typed summary and the summary read back agree
            let read = crate::analysis::kinds::Record::from_value(&json).unwrap();
            let back = read.summary().unwrap();
            let typed = rec.summary();
            assert_eq!(format!("{typed:?}"), format!("{back:?}"));
            // a record of the generic form reads back into its own type, which
            // writes the same bytes (NaN as null and back)
            let again = read.typed.as_ref().expect("read back typed");
            assert_eq!(serde_json::to_string(again).unwrap(), serde_json::to_string(rec).unwrap());
        }
        let d = records[3].get::<describe::DescriptivesRecord>().unwrap();
        assert!(d.result.sd.is_nan());
        let back = crate::analysis::kinds::Record::from_value(&serde_json::to_value(&records[3]).unwrap()).unwrap();
        assert!(back.get::<describe::DescriptivesRecord>().unwrap().result.sd.is_nan(), "null reads back NaN");
        let back = crate::analysis::kinds::Record::from_value(&serde_json::to_value(&records[4]).unwrap()).unwrap();
        let pearson = &back.get::<correlation::PearsonRecord>().unwrap().result;
        assert_eq!((pearson.ci_low, pearson.n), (None, 3), "n = 3 has no interval, read back None");
        let back = crate::analysis::kinds::Record::from_value(&serde_json::to_value(&records[5]).unwrap()).unwrap();
        let pair = &back.get::<crate::analysis::nonpar_records::PairwiseWilcoxonRecord>().unwrap().pair;
        assert_eq!((pair.z, pair.hl_estimate, pair.hl_ci_low, pair.hl_ci_high), (None, Some(0.25), None, None));
        assert!(pair.p.is_nan());
        let s = records[2].summary();
        assert_eq!((s.statistic, s.p, s.effect, s.df(), s.ci), (7.07, 0.001, -0.5, &[28.0][..], [-0.8, -0.2]));
    }

    /// Every record of the committed baselines reads back as its kind's type
    /// and writes the same object again.
    #[test]
    fn baseline_records_read_back_as_their_types() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/baselines");
        let mut read = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            for (i, value) in doc["analyses"].as_array().unwrap().iter().enumerate() {
                let record = crate::analysis::kinds::Record::from_value(value).unwrap();
                assert!(record.kind.is_some(), "{}: record {i} ({}) of an unknown kind", path.display(), record.test);
                let typed = record.typed.as_ref().unwrap_or_else(|| {
                    let read = (record.kind.unwrap().read)(&record.fields).unwrap_err();
                    panic!("{}: record {i} does not read back: {read}", path.display())
                });
                assert_eq!(&serde_json::to_value(typed).unwrap(), value, "{}: record {i}", path.display());
                read += 1;
            }
        }
        assert!(read > 100, "{read} records");
    }

    #[test]
    fn flattened_results_are_read_through_the_contract() {
        let result = crate::stats::correlation::Spearman { rho: 0.4, p: 0.02, n: 30, t: 2.3, df: 28.0 };
        let rec = AnalysisRecord::from(correlation::SpearmanRecord { x: "a".into(), y: "b".into(), result });
        let s = rec.summary();
        assert_eq!((s.statistic, s.p, s.effect, s.df()), (2.3, 0.02, 0.4, &[28.0][..]));
    }
}
