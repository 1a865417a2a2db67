//! The records of the time-to-event and binary-outcome tests in
//! `results.json` (each with its `"test"` key), with the field names that
//! scripts rely on:
//!
//! | `test` | fields |
//! |---|---|
//! | `kaplan_meier` | metric (the time column), event (the event column), effect (the grouping: a factor, or `A:B` for the cells of several), level (the group), n, n_events, time, n_risk, events, censored, survival, se, ci_low, ci_high (one entry per distinct time), median, median_ci_low, median_ci_high, conf_level, conf_type |
//! | `logrank` | metric, event, effect, groups, n, observed, expected (per group), chi2, df, p |
//! | `fisher_exact` | metric (the binary column), effect, a, b (the two levels), table ([[a: 1, a: 0], [b: 1, b: 0]]), p, p_less, p_greater, odds_ratio, ci_low, ci_high, conf_level, alternative |
//! | `chi_square` | metric, effect, levels, table (a row per level: [1, 0] counts), expected, chi2, df, p, yates, min_expected, cramers_v, n |
//!
//! A `null` is a value R gives as NA (a limit where Ŝ = 0, a median the curve
//! never reaches) or, for the odds ratio and its upper limit, an infinite
//! value (a zero cell). What each field means for a reader is said once by
//! the record's kind ([`super::kinds::survival`], [`super::kinds::contingency`]).
//!
//! Each record type is its kind's own ([`KindRecord`]): it is written as the
//! generic [`crate::analysis::AnalysisRecord`] and read back into
//! its type ([`crate::analysis::kinds::Record::get`]).

use serde::{Deserialize, Serialize};

use super::kinds::typed::KindRecord;
use super::kinds::{contingency, survival, Kind};

/// The Kaplan–Meier curve of one group.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KaplanMeierRecord {
    pub metric: String,
    pub event: String,
    pub effect: String,
    pub level: String,
    pub n: usize,
    pub n_events: usize,
    pub time: Vec<f64>,
    pub n_risk: Vec<usize>,
    pub events: Vec<usize>,
    pub censored: Vec<usize>,
    pub survival: Vec<f64>,
    pub se: Vec<Option<f64>>,
    pub ci_low: Vec<Option<f64>>,
    pub ci_high: Vec<Option<f64>>,
    pub median: Option<f64>,
    pub median_ci_low: Option<f64>,
    pub median_ci_high: Option<f64>,
    pub conf_level: f64,
    pub conf_type: String,
}

/// The log-rank test of the groups of one grouping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogRankRecord {
    pub metric: String,
    pub event: String,
    pub effect: String,
    pub groups: Vec<String>,
    pub n: Vec<usize>,
    pub observed: Vec<f64>,
    pub expected: Vec<f64>,
    pub chi2: f64,
    pub df: f64,
    pub p: f64,
}

/// Fisher's exact test of a binary metric between two levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FisherRecord {
    pub metric: String,
    pub effect: String,
    pub a: String,
    pub b: String,
    pub table: [[u64; 2]; 2],
    pub p: f64,
    pub p_less: f64,
    pub p_greater: f64,
    /// `None` when infinite.
    pub odds_ratio: Option<f64>,
    pub ci_low: f64,
    /// `None` when infinite.
    pub ci_high: Option<f64>,
    pub conf_level: f64,
    pub alternative: String,
}

/// Pearson's χ² test of a binary metric over the levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChiSquareRecord {
    pub metric: String,
    pub effect: String,
    pub levels: Vec<String>,
    pub table: Vec<[u64; 2]>,
    pub expected: Vec<[f64; 2]>,
    pub chi2: f64,
    pub df: f64,
    pub p: f64,
    pub yates: bool,
    pub min_expected: f64,
    pub cramers_v: f64,
    pub n: u64,
}

impl KindRecord for KaplanMeierRecord {
    const KIND: &'static Kind = &survival::KAPLAN_MEIER;
}

impl KindRecord for LogRankRecord {
    const KIND: &'static Kind = &survival::LOGRANK;
}

impl KindRecord for FisherRecord {
    const KIND: &'static Kind = &contingency::FISHER_EXACT;
}

impl KindRecord for ChiSquareRecord {
    const KIND: &'static Kind = &contingency::CHI_SQUARE;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::AnalysisRecord;

    fn records() -> Vec<AnalysisRecord> {
        let km = |level: &str| KaplanMeierRecord {
            metric: "t".into(),
            event: "e".into(),
            effect: "g".into(),
            level: level.into(),
            n: 2,
            n_events: 1,
            time: vec![1.0, 2.0],
            n_risk: vec![2, 1],
            events: vec![1, 0],
            censored: vec![0, 1],
            survival: vec![0.5, 0.5],
            se: vec![Some(0.35), Some(0.35)],
            ci_low: vec![Some(0.12), Some(0.12)],
            ci_high: vec![Some(1.0), Some(1.0)],
            median: Some(1.5),
            median_ci_low: Some(1.0),
            median_ci_high: None,
            conf_level: 0.95,
            conf_type: "log".into(),
        };
        vec![
            AnalysisRecord::from(km("a")),
            AnalysisRecord::from(km("b")),
            AnalysisRecord::from(LogRankRecord {
                metric: "t".into(),
                event: "e".into(),
                effect: "g".into(),
                groups: vec!["a".into(), "b".into()],
                n: vec![2, 2],
                observed: vec![1.0, 2.0],
                expected: vec![1.5, 1.5],
                chi2: 0.4,
                df: 1.0,
                p: 0.53,
            }),
            AnalysisRecord::from(FisherRecord {
                metric: "y".into(),
                effect: "g".into(),
                a: "a".into(),
                b: "b".into(),
                table: [[3, 0], [0, 4]],
                p: 0.029,
                p_less: 1.0,
                p_greater: 0.029,
                odds_ratio: None,
                ci_low: 0.93,
                ci_high: None,
                conf_level: 0.95,
                alternative: "two.sided".into(),
            }),
            AnalysisRecord::from(ChiSquareRecord {
                metric: "y".into(),
                effect: "g".into(),
                levels: vec!["a".into(), "b".into()],
                table: vec![[3, 0], [0, 4]],
                expected: vec![[1.3, 1.7], [1.7, 2.3]],
                chi2: 3.2,
                df: 1.0,
                p: 0.07,
                yates: true,
                min_expected: 1.3,
                cramers_v: 1.0,
                n: 7,
            }),
        ]
    }

    #[test]
    fn tags_kinds_and_summaries() {
        for rec in records() {
            let json = serde_json::to_value(&rec).unwrap();
            assert_eq!(json["test"], rec.test_name());
            let read = crate::analysis::kinds::Record::from_value(&json).unwrap();
            let back = read.summary().unwrap();
            assert_eq!(format!("{:?}", rec.summary()), format!("{back:?}"), "{}", rec.test_name());
            // read back into its own type, equal to the record written
            assert_eq!(read.typed.as_ref().map(|t| AnalysisRecord::from(t.clone())), Some(rec.clone()));
        }
        let s = records()[2].summary();
        assert_eq!((s.statistic, s.df(), s.p), (0.4, &[1.0][..], 0.53));
        let f = records()[3].summary();
        assert!(f.effect.is_nan() && f.ci[1].is_nan() && f.ci[0] == 0.93);
    }
}
