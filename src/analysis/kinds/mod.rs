//! Test kinds as plug-ins with one result contract.
//!
//! A kind is one `static` [`Kind`] in the file of its family (its method,
//! and which record fields are its statistic, df, p, effect size, CI,
//! alternative and identity, and its APA string) plus one line in
//! [`KINDS`]; the family's tabulation (its report tables) is one line in
//! [`SECTIONS`]. Everything that reads results goes through it: the records
//! written by [`crate::analysis::run_plan`] ([`crate::analysis::AnalysisRecord::kind`]),
//! the records read back from `results.json` ([`Record`]), the report,
//! `study check` (keys and tolerances), `check --seeds` and the power
//! sweep's outcomes.
//!
//! - [`contract`]: the [`Kind`] and the [`Summary`] read through it;
//! - [`anova`], [`ttest`], [`posthoc`], [`correlation`], [`describe`], …:
//!   the kinds, one file per family;
//! - [`typed`]: the generic form of a record ([`typed::KindRecord`]), so a
//!   kind's record needs no variant of its own;
//! - [`record`]: a record of `results.json` read back with its kind;
//! - [`table`]: how a family's records become report tables ([`SECTIONS`]).
//!
//! # Adding a test kind
//!
//! The files a new kind touches are its own and one registry line:
//!
//! 1. its file here (or its family's): the record struct (derive
//!    `Serialize, Deserialize, Clone, PartialEq, Debug`; the field names
//!    are what `results.json` and scripts see), `impl KindRecord for it {
//!    const KIND = &THE_KIND; }`, the `static THE_KIND: Kind` naming its
//!    contract's fields with `read: typed::read::<TheRecord>`, and its
//!    tabulation (a [`table::Tabulate`]) reading [`Record::get`];
//! 2. one line in [`KINDS`] (and, for a family with tables of its own, one
//!    in [`SECTIONS`]; a `pub mod` line for a new file);
//! 3. the code that runs it pushes `AnalysisRecord::from(record)`; which
//!    tests run for a design is decided in [`crate::analysis::plan`].
//!
//! No match arm, enum variant or string key elsewhere: `study check` keys
//! and compares the record through its kind, the power sweep and `check
//! --seeds` read its [`Summary`], and a `results.json` record of a kind
//! this version does not know still renders and compares by its fields.
//! Every registered kind has its record type: [`crate::analysis::AnalysisRecord`]
//! holds any of them, with no variant per kind.

pub mod anova;
pub mod assumptions;
pub mod contingency;
pub mod contract;
pub mod correlation;
pub mod describe;
pub mod factorial;
mod fields;
pub mod level_correlation;
pub mod nonparametric;
pub mod paired;
pub mod posthoc;
pub mod record;
pub mod rm_corr;
pub mod scales;
pub mod survival;
pub mod table;
pub mod ttest;
pub mod typed;

pub use contract::{Kind, Named, Summary};
pub use record::Record;

/// The registry: every kind a record can be, in the order of
/// `[check.tests.TEST]`'s list of names.
pub static KINDS: &[&Kind] = &[
    &describe::DESCRIPTIVES,
    &anova::RM_ANOVA,
    &posthoc::TUKEY,
    &ttest::WELCH_T,
    &ttest::STUDENT_T,
    &anova::ANOVA,
    &anova::WELCH_ANOVA,
    &describe::CRONBACH_ALPHA,
    &correlation::PEARSON,
    &correlation::SPEARMAN,
    &correlation::CORRELATION_MATRIX,
    &describe::INTERACTION_PATTERN,
    &factorial::FACTORIAL_ANOVA,
    &factorial::EMMEAN,
    &factorial::EMMEANS_CONTRAST,
    &nonparametric::FRIEDMAN,
    &nonparametric::WILCOXON,
    &nonparametric::PAIRWISE_WILCOXON,
    &nonparametric::MANN_WHITNEY,
    &nonparametric::KRUSKAL,
    &nonparametric::DUNN,
    &nonparametric::COCHRAN_Q,
    &nonparametric::MCNEMAR,
    &assumptions::SHAPIRO,
    &assumptions::LEVENE,
    &assumptions::GAMES_HOWELL,
    &paired::PAIRED_T,
    &rm_corr::RM_CORR,
    &level_correlation::PEARSON_LEVEL,
    &scales::MCDONALD_OMEGA,
    &scales::ICC,
    &survival::KAPLAN_MEIER,
    &survival::LOGRANK,
    &contingency::FISHER_EXACT,
    &contingency::CHI_SQUARE,
];

/// The report's sections, in report order: each family's tabulation of its
/// kinds' records (a family whose kinds share a table has one entry).
pub static SECTIONS: &[table::Tabulate] = &[
    anova::tabulate_rm,
    anova::tabulate_one_way,
    factorial::tabulate,
    ttest::tabulate,
    paired::tabulate,
    posthoc::tabulate,
    assumptions::tabulate,
    nonparametric::tabulate,
    survival::tabulate,
    contingency::tabulate,
    rm_corr::tabulate,
    level_correlation::tabulate,
    correlation::tabulate_pairs,
    correlation::tabulate_matrix,
    describe::tabulate_reliability,
    scales::tabulate,
    describe::tabulate_patterns,
    describe::tabulate_descriptives,
];

/// The kind named `name` (a record's `"test"`), if registered.
pub fn kind(name: &str) -> Option<&'static Kind> {
    KINDS.iter().copied().find(|k| k.name == name)
}

/// The names of every registered kind, in registry order.
pub fn names() -> Vec<&'static str> {
    KINDS.iter().map(|k| k.name).collect()
}

/// Fields that say which result a record is: `test` and every kind's
/// identity fields (also used for records of kinds this version does not
/// know).
pub fn identifying_fields() -> Vec<&'static str> {
    let mut out = vec!["test"];
    for field in KINDS.iter().flat_map(|k| k.identity.iter().copied()) {
        if !out.contains(&field) {
            out.push(field);
        }
    }
    out
}

/// Serialises a `&'static Kind` as its name and reads a name back through
/// the registry (`#[serde(with = "crate::analysis::kinds::by_name")]`): an
/// unregistered name is an error naming the registered ones.
pub mod by_name {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::Kind;

    /// Writes the kind's name.
    pub fn serialize<S: Serializer>(kind: &&'static Kind, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(kind.name)
    }

    /// Reads a registered kind's name.
    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<&'static Kind, D::Error> {
        let name = String::deserialize(deserializer)?;
        super::kind(&name).ok_or_else(|| {
            serde::de::Error::custom(format!("unknown test \"{name}\"; tests: {}", super::names().join(", ")))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_distinct_and_contracts_are_consistent() {
        let names = names();
        for (i, a) in names.iter().enumerate() {
            assert!(!names[i + 1..].contains(a), "{a} twice");
            assert_eq!(kind(a).map(|k| k.name), Some(*a));
        }
        for k in KINDS {
            // a test has a statistic and a df per statistic degree; a kind without p has no APA string
            assert_eq!(k.is_test(), k.statistic.is_some(), "{}", k.name);
            assert_eq!(k.is_test(), k.apa.is_some(), "{}", k.name);
            assert!(k.df.len() <= contract::MAX_DF, "{}", k.name);
            assert!(!k.identity.is_empty() && !k.method.is_empty(), "{}", k.name);
        }
        assert!(kind("no_such_test").is_none());
    }
}
