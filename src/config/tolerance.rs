//! The `[check]` table of a study file: the tolerance policy of `study check`
//! as the file states it. How the policy is applied to result fields (the
//! field classes and rules) belongs to `study check`; the study file only
//! holds the numbers.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Default relative tolerance of statistics and p-values.
pub const DEFAULT_REL: f64 = 1e-9;
/// Default absolute floor of p-values (a p-value below it may move by it).
pub const DEFAULT_P_ABS: f64 = 1e-12;

/// The `[check]` table of a study file: the tolerance policy of `study check`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// Relative tolerance of statistics (every number that is not a count,
    /// an uncorrected df or a p-value).
    #[serde(default = "default_rel")]
    pub rel: f64,
    /// Absolute floor of the tolerance of statistics.
    #[serde(default)]
    pub abs: f64,
    /// Relative tolerance of p-values.
    #[serde(default = "default_rel")]
    pub p_rel: f64,
    /// Absolute floor of the tolerance of p-values, so that tiny p-values
    /// (say 1e-15 against 2e-15) do not fail on rounding.
    #[serde(default = "default_p_abs")]
    pub p_abs: f64,
    /// Rules for a field of every test, by field name (`eps_hf`, `r`, …; for
    /// arrays the rule covers every element).
    #[serde(default)]
    pub fields: BTreeMap<String, FieldTolerance>,
    /// Rules for a field of one test: `tests.TEST.FIELD`; these win over
    /// [`Tolerance::fields`].
    #[serde(default)]
    pub tests: BTreeMap<String, BTreeMap<String, FieldTolerance>>,
}

fn default_rel() -> f64 {
    DEFAULT_REL
}

fn default_p_abs() -> f64 {
    DEFAULT_P_ABS
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            rel: DEFAULT_REL,
            abs: 0.0,
            p_rel: DEFAULT_REL,
            p_abs: DEFAULT_P_ABS,
            fields: BTreeMap::new(),
            tests: BTreeMap::new(),
        }
    }
}

/// The rule for one field, overriding its class's.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FieldTolerance {
    /// Relative tolerance.
    #[serde(default)]
    pub rel: Option<f64>,
    /// Absolute tolerance (floor).
    #[serde(default)]
    pub abs: Option<f64>,
    /// Leave the field out of the comparison.
    #[serde(default)]
    pub ignore: bool,
}
