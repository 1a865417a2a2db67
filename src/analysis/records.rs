//! One serialisable record per reported result. `results.json` is
//! `{"analyses": [record, …]}`; each record carries a `"test"` key (its
//! kind's name) and the field names below, which scripts and baselines rely
//! on. What the fields mean (statistic, df, p, effect, CI) is said once, by
//! the record's [`Kind`]; read back, a record is a [`super::kinds::Record`].

use serde::Serialize;

use super::kinds::{anova, correlation, describe, factorial, posthoc, ttest, Kind, Summary};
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
    /// How often an observable event (interaction pattern) occurred at a level.
    InteractionPattern { level: String, pattern: String, count: usize },
    /// A matrix of pairwise Pearson correlations with their p-values.
    CorrelationMatrix {
        variables: Vec<String>,
        r: Vec<Vec<f64>>,
        p: Vec<Vec<f64>>,
        n: usize,
        /// The multiplicity adjustment of `p_adjusted`, when one was asked for.
        #[serde(skip_serializing_if = "Option::is_none")]
        adjust: Option<crate::stats::pairwise::PAdjust>,
        /// `p` adjusted over the k(k − 1)/2 pairs (the diagonal stays 0).
        #[serde(skip_serializing_if = "Option::is_none")]
        p_adjusted: Option<Vec<Vec<f64>>>,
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
    /// McDonald's ω total of a scale.
    McdonaldOmega { scale: String, items: Vec<String>, omega_total: f64, omega_h: f64, k: usize, n: usize },
    /// One of the six intraclass correlations of a metric.
    Icc {
        metric: String,
        #[serde(rename = "type")]
        form: crate::stats::icc::IccKind,
        icc: Option<f64>,
        #[serde(rename = "F")]
        f: f64,
        df1: f64,
        df2: f64,
        p: f64,
        ci_low: Option<f64>,
        ci_high: Option<f64>,
        n_targets: usize,
        k_raters: usize,
        conf_level: f64,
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
    /// The Kaplan–Meier curve of one group.
    KaplanMeier(super::survival_records::KaplanMeierRecord),
    /// The log-rank test of the groups of a grouping.
    #[serde(rename = "logrank")]
    LogRank(super::survival_records::LogRankRecord),
    /// Fisher's exact test of a binary metric between two levels.
    FisherExact(super::survival_records::FisherRecord),
    /// Pearson's χ² test of a binary metric over the levels.
    ChiSquare(super::survival_records::ChiSquareRecord),
    /// A rank test or an assumption check (tagged by its own test).
    #[serde(untagged)]
    Nonparametric(super::nonpar_records::NonparRecord),
}

impl AnalysisRecord {
    /// The record's registered kind: its result contract (see
    /// [`crate::analysis::kinds`]).
    pub fn kind(&self) -> &'static Kind {
        match self {
            AnalysisRecord::Descriptives { .. } => &describe::DESCRIPTIVES,
            AnalysisRecord::RmAnova { .. } => &anova::RM_ANOVA,
            AnalysisRecord::Tukey { .. } => &posthoc::TUKEY,
            AnalysisRecord::WelchT { .. } => &ttest::WELCH_T,
            AnalysisRecord::StudentT { .. } => &ttest::STUDENT_T,
            AnalysisRecord::Anova { .. } => &anova::ANOVA,
            AnalysisRecord::WelchAnova { .. } => &anova::WELCH_ANOVA,
            AnalysisRecord::CronbachAlpha { .. } => &describe::CRONBACH_ALPHA,
            AnalysisRecord::Pearson { .. } => &correlation::PEARSON,
            AnalysisRecord::Spearman { .. } => &correlation::SPEARMAN,
            AnalysisRecord::CorrelationMatrix { .. } => &correlation::CORRELATION_MATRIX,
            AnalysisRecord::InteractionPattern { .. } => &describe::INTERACTION_PATTERN,
            AnalysisRecord::FactorialAnova { .. } => &factorial::FACTORIAL_ANOVA,
            AnalysisRecord::Emmean { .. } => &factorial::EMMEAN,
            AnalysisRecord::EmmeansContrast { .. } => &factorial::EMMEANS_CONTRAST,
            AnalysisRecord::Nonparametric(r) => r.kind(),
            AnalysisRecord::PairedT { .. } => &super::kinds::paired::PAIRED_T,
            AnalysisRecord::RmCorr { .. } => &super::kinds::rm_corr::RM_CORR,
            AnalysisRecord::PearsonLevel(_) => &super::kinds::level_correlation::PEARSON_LEVEL,
            AnalysisRecord::McdonaldOmega { .. } => &super::kinds::scales::MCDONALD_OMEGA,
            AnalysisRecord::Icc { .. } => &super::kinds::scales::ICC,
            AnalysisRecord::KaplanMeier(r) => super::survival_records::OutcomeKind::kind(r),
            AnalysisRecord::LogRank(r) => super::survival_records::OutcomeKind::kind(r),
            AnalysisRecord::FisherExact(r) => super::survival_records::OutcomeKind::kind(r),
            AnalysisRecord::ChiSquare(r) => super::survival_records::OutcomeKind::kind(r),
        }
    }

    /// The record's test name as written in the `"test"` key.
    pub fn test_name(&self) -> &'static str {
        self.kind().name
    }

    /// The record read through its kind's contract.
    pub fn summary(&self) -> Summary {
        self.kind().summary_of(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_record_has_a_registered_kind_matching_its_tag() {
        let records = [
            AnalysisRecord::InteractionPattern { level: "x".into(), pattern: "p".into(), count: 1 },
            AnalysisRecord::CorrelationMatrix {
                variables: vec![],
                r: vec![],
                p: vec![],
                n: 0,
                adjust: None,
                p_adjusted: None,
            },
            AnalysisRecord::Tukey {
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
            },
        ];
        for rec in &records {
            let json = serde_json::to_value(rec).expect("a record serialises");
            assert_eq!(json["test"], rec.test_name());
            assert!(crate::analysis::kinds::kind(rec.test_name()).is_some());
            // the typed summary and the summary read back agree
            let back = crate::analysis::kinds::Record::from_value(&json).unwrap().summary().unwrap();
            let typed = rec.summary();
            assert_eq!(format!("{typed:?}"), format!("{back:?}"));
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
