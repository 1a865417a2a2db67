//! The choices of an analysis of real data, beside the plan's columns: how
//! missing values are handled and what a design with two within levels
//! reports, and whether a correlation matrix's p-values are adjusted. A
//! study file writes them under `[analysis.choices]`; `study analyze` takes
//! them from its flags (`--missing`, `--paired-anova`,
//! `--correlation-adjust`, `--per-level`).

use serde::{Deserialize, Serialize};

use crate::data::Missing;

/// Choices of an analysis; the defaults are those of `study analyze`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Choices {
    /// What to do with missing values ([`Missing`]; default listwise).
    #[serde(default)]
    pub missing: Missing,
    /// With two within levels, also the repeated-measures ANOVA (F = t²,
    /// the same p) beside the paired t-test.
    #[serde(default)]
    pub paired_anova: bool,
    /// Adjusts the correlation matrix's p-values for multiplicity over its
    /// k(k − 1)/2 pairs (R's `p.adjust`: `holm` or `bonferroni`); none by
    /// default. The stars of the heat map then use the adjusted p.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation_adjust: Option<crate::stats::pairwise::PAdjust>,
    /// In a within design, also Pearson's r of each `correlate` pair within
    /// every level (one row per participant; [`super::level_correlations`]),
    /// adjusted over the levels by `correlation_adjust` when it is given.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub per_level_correlations: bool,
}
