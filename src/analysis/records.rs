//! One serialisable record per reported result. `results.json` is
//! `{"analyses": [record, …]}`; each record carries a `"test"` key (its
//! kind's name) and the field names below, which scripts and baselines rely
//! on. What the fields mean (statistic, df, p, effect, CI) is said once, by
//! the record's [`Kind`]; read back, a record is a [`super::kinds::Record`].
//!
//! A kind's record is either a variant here (the older kinds) or, for a kind
//! whose record type implements [`KindRecord`], the generic
//! [`AnalysisRecord::Typed`] made by `AnalysisRecord::from(record)`: such a
//! kind needs no edit in this file (see [`super::kinds::typed`]).

use serde::Serialize;

use super::kinds::typed::{KindRecord, Typed};
use super::kinds::{anova, correlation, describe, factorial, ttest, Kind, Summary};
use crate::stats::correlation::{Pearson, Spearman};
use crate::stats::descriptive::Descriptives;
use crate::stats::reliability::CronbachAlpha;
use crate::stats::ttest::TwoSampleT;

/// A reported result, tagged by its test.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "test", rename_all = "snake_case")]
pub enum AnalysisRecord {
    /// Descriptive statistics of one metric at one level.
    Descriptives {
        metric: String,
        level: String,
        #[serde(flatten)]
        result: Descriptives,
    },
    /// One-way repeated-measures ANOVA with sphericity corrections.
    RmAnova {
        metric: String,
        #[serde(flatten)]
        result: crate::stats::rm_anova::RmAnova,
    },
    /// Welch's two-sample t-test.
    WelchT {
        metric: String,
        a: String,
        b: String,
        #[serde(flatten)]
        result: TwoSampleT,
    },
    /// Student's (pooled-variance) two-sample t-test.
    StudentT {
        metric: String,
        a: String,
        b: String,
        #[serde(flatten)]
        result: TwoSampleT,
    },
    /// One-way between-subjects ANOVA.
    Anova {
        metric: String,
        #[serde(flatten)]
        result: crate::stats::anova::OneWayAnova,
    },
    /// Welch's one-way ANOVA for unequal variances.
    WelchAnova {
        metric: String,
        #[serde(flatten)]
        result: crate::stats::anova::WelchAnova,
    },
    /// Cronbach's α over a set of items.
    CronbachAlpha {
        /// The scale's name (`--scale NAME=…`), absent for `--items`.
        #[serde(skip_serializing_if = "Option::is_none")]
        scale: Option<String>,
        items: Vec<String>,
        /// The reverse-keyed items, absent when none is.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        reversed: Vec<String>,
        #[serde(flatten)]
        result: CronbachAlpha,
    },
    /// Pearson's product-moment correlation.
    Pearson {
        x: String,
        y: String,
        #[serde(flatten)]
        result: Pearson,
    },
    /// Spearman's rank correlation.
    Spearman {
        x: String,
        y: String,
        #[serde(flatten)]
        result: Spearman,
    },
    /// One effect of a factorial ANOVA.
    FactorialAnova {
        metric: String,
        #[serde(flatten)]
        result: super::factorial::FactorialAnovaRow,
    },
    /// One estimated marginal mean of a factorial design.
    Emmean {
        metric: String,
        #[serde(flatten)]
        result: super::factorial::EmmeanRow,
    },
    /// One pairwise contrast of estimated marginal means.
    EmmeansContrast {
        metric: String,
        #[serde(flatten)]
        result: super::factorial::EmmContrastRow,
    },
    /// The paired t-test of two within levels.
    PairedT {
        metric: String,
        a: String,
        b: String,
        #[serde(flatten)]
        result: super::kinds::paired::PairedResult,
    },
    /// The repeated-measures correlation of two metrics.
    RmCorr {
        x: String,
        y: String,
        #[serde(flatten)]
        result: crate::stats::rm_corr::RmCorr,
    },
    /// Pearson's r of two metrics within one level of the within factor.
    PearsonLevel(super::level_correlations::PearsonLevelRecord),
    /// A rank test or an assumption check (tagged by its own test).
    #[serde(untagged)]
    Nonparametric(super::nonpar_records::NonparRecord),
    /// The record of any kind whose record type is its own
    /// ([`KindRecord`]), written with its kind's `"test"` first.
    #[serde(untagged)]
    Typed(Typed),
}

impl<T: KindRecord> From<T> for AnalysisRecord {
    fn from(record: T) -> AnalysisRecord {
        AnalysisRecord::Typed(Typed::new(record))
    }
}

impl AnalysisRecord {
    /// The record's registered kind: its result contract (see
    /// [`crate::analysis::kinds`]).
    pub fn kind(&self) -> &'static Kind {
        match self {
            AnalysisRecord::Descriptives { .. } => &describe::DESCRIPTIVES,
            AnalysisRecord::RmAnova { .. } => &anova::RM_ANOVA,
            AnalysisRecord::WelchT { .. } => &ttest::WELCH_T,
            AnalysisRecord::StudentT { .. } => &ttest::STUDENT_T,
            AnalysisRecord::Anova { .. } => &anova::ANOVA,
            AnalysisRecord::WelchAnova { .. } => &anova::WELCH_ANOVA,
            AnalysisRecord::CronbachAlpha { .. } => &describe::CRONBACH_ALPHA,
            AnalysisRecord::Pearson { .. } => &correlation::PEARSON,
            AnalysisRecord::Spearman { .. } => &correlation::SPEARMAN,
            AnalysisRecord::FactorialAnova { .. } => &factorial::FACTORIAL_ANOVA,
            AnalysisRecord::Emmean { .. } => &factorial::EMMEAN,
            AnalysisRecord::EmmeansContrast { .. } => &factorial::EMMEANS_CONTRAST,
            AnalysisRecord::Nonparametric(r) => r.kind(),
            AnalysisRecord::PairedT { .. } => &super::kinds::paired::PAIRED_T,
            AnalysisRecord::RmCorr { .. } => &super::kinds::rm_corr::RM_CORR,
            AnalysisRecord::PearsonLevel(_) => &super::kinds::level_correlation::PEARSON_LEVEL,
            AnalysisRecord::Typed(r) => r.kind(),
        }
    }

    /// The record's test name as written in the `"test"` key.
    pub fn test_name(&self) -> &'static str {
        self.kind().name
    }

    /// The record read through its kind's contract.
    pub fn summary(&self) -> Summary {
        match self {
            AnalysisRecord::Typed(r) => r.summary(),
            _ => self.kind().summary_of(self),
        }
    }

    /// The record as a `T`, if it is one (a record of the generic form).
    pub fn get<T: KindRecord>(&self) -> Option<&T> {
        match self {
            AnalysisRecord::Typed(r) => r.get(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::kinds::posthoc;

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
            if let AnalysisRecord::Typed(t) = rec {
                let again = read.typed.as_ref().expect("read back typed");
                assert_eq!(serde_json::to_string(again).unwrap(), serde_json::to_string(t).unwrap());
            }
        }
        let s = records[2].summary();
        assert_eq!((s.statistic, s.p, s.effect, s.df(), s.ci), (7.07, 0.001, -0.5, &[28.0][..], [-0.8, -0.2]));
    }

    #[test]
    fn flattened_results_are_read_through_the_contract() {
        let result = crate::stats::correlation::Spearman { rho: 0.4, p: 0.02, n: 30, t: 2.3, df: 28.0 };
        let rec = AnalysisRecord::Spearman { x: "a".into(), y: "b".into(), result };
        let s = rec.summary();
        assert_eq!((s.statistic, s.p, s.effect, s.df()), (2.3, 0.02, 0.4, &[28.0][..]));
    }
}
