//! One serialisable record per reported result. `results.json` is
//! `{"analyses": [record, …]}`; each record carries a `"test"` key and the
//! field names below, which scripts and baselines rely on.

use serde::Serialize;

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
    /// One Tukey-adjusted pairwise comparison (within or between).
    Tukey {
        metric: String,
        design: crate::data::Design,
        a: String,
        b: String,
        diff: f64,
        se: f64,
        df: f64,
        q: f64,
        p_adj: f64,
        ci_low: f64,
        ci_high: f64,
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
        items: Vec<String>,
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
    /// How often an observable event (interaction pattern) occurred at a level.
    InteractionPattern { level: String, pattern: String, count: usize },
    /// A matrix of pairwise Pearson correlations with their p-values.
    CorrelationMatrix { variables: Vec<String>, r: Vec<Vec<f64>>, p: Vec<Vec<f64>>, n: usize },
}

impl AnalysisRecord {
    /// Every test name a record can carry in its `"test"` key, one per
    /// variant (as [`AnalysisRecord::test_name`] gives them).
    pub const TEST_NAMES: [&'static str; 12] = [
        "descriptives",
        "rm_anova",
        "tukey",
        "welch_t",
        "student_t",
        "anova",
        "welch_anova",
        "cronbach_alpha",
        "pearson",
        "spearman",
        "correlation_matrix",
        "interaction_pattern",
    ];

    /// The record's test name as written in the `"test"` key.
    pub fn test_name(&self) -> &'static str {
        match self {
            AnalysisRecord::Descriptives { .. } => "descriptives",
            AnalysisRecord::RmAnova { .. } => "rm_anova",
            AnalysisRecord::Tukey { .. } => "tukey",
            AnalysisRecord::WelchT { .. } => "welch_t",
            AnalysisRecord::StudentT { .. } => "student_t",
            AnalysisRecord::Anova { .. } => "anova",
            AnalysisRecord::WelchAnova { .. } => "welch_anova",
            AnalysisRecord::CronbachAlpha { .. } => "cronbach_alpha",
            AnalysisRecord::Pearson { .. } => "pearson",
            AnalysisRecord::Spearman { .. } => "spearman",
            AnalysisRecord::CorrelationMatrix { .. } => "correlation_matrix",
            AnalysisRecord::InteractionPattern { .. } => "interaction_pattern",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_names_are_distinct_and_match_the_serialised_tag() {
        let names = AnalysisRecord::TEST_NAMES;
        for (i, a) in names.iter().enumerate() {
            assert!(!names[i + 1..].contains(a), "{a} twice");
        }
        let records = [
            AnalysisRecord::InteractionPattern { level: "x".into(), pattern: "p".into(), count: 1 },
            AnalysisRecord::CorrelationMatrix { variables: vec![], r: vec![], p: vec![], n: 0 },
        ];
        for rec in &records {
            let json = serde_json::to_value(rec).expect("a record serialises");
            assert_eq!(json["test"], rec.test_name());
            assert!(names.contains(&rec.test_name()));
        }
    }
}
