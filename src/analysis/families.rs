//! Which families of tests a plan runs: the study file's `[analysis]`
//! `tests = ["parametric", "nonparametric"]` and `study analyze`'s
//! `--tests parametric|nonparametric|both` / `--nonparametric`.
//!
//! - `parametric` (the default, alone): the RM-ANOVA and Tukey pairs
//!   (within), Welch's / Student's t-test or the one-way and Welch ANOVA with
//!   Tukey HSD (between);
//! - `nonparametric`: their rank-based alternatives, decided in
//!   [`super::nonparametric`]: Wilcoxon signed-rank (within, two levels),
//!   Friedman with pairwise Wilcoxon tests (Holm) (within, three or more),
//!   Mann–Whitney U (between, two), Kruskal–Wallis with Dunn's tests (Holm)
//!   (between, three or more), and McNemar's test (two levels) or Cochran's
//!   Q (three or more) when a within metric is binary;
//! - `assumptions`: the assumption checks beside the parametric tests
//!   (Shapiro–Wilk, Levene and Brown–Forsythe; Games–Howell beside Welch's
//!   ANOVA), see [`super::assumptions`].
//!
//! The assumption checks run when the parametric family runs together with
//! the nonparametric one or with `assumptions`: asking for more than the
//! default is asking for the checks. The default (`["parametric"]`) runs
//! neither, so a study file without `tests` keeps its results byte for
//! byte. Nothing is swapped: when a check rejects, a note names the
//! alternative's result beside the parametric one.

use serde::{de, Deserialize, Deserializer, Serialize, Serializer};

/// One family a plan's `tests` can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TestFamily {
    /// The parametric tests.
    Parametric,
    /// The rank-based alternatives.
    Nonparametric,
    /// The assumption checks of the parametric tests.
    Assumptions,
}

impl TestFamily {
    /// The name in a study file.
    pub fn name(self) -> &'static str {
        match self {
            TestFamily::Parametric => "parametric",
            TestFamily::Nonparametric => "nonparametric",
            TestFamily::Assumptions => "assumptions",
        }
    }

    fn parse(text: &str) -> Option<TestFamily> {
        [TestFamily::Parametric, TestFamily::Nonparametric, TestFamily::Assumptions]
            .into_iter()
            .find(|f| f.name() == text)
    }
}

/// The families a plan runs (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tests {
    /// Run the parametric tests.
    pub parametric: bool,
    /// Run the rank-based alternatives.
    pub nonparametric: bool,
    /// `assumptions` was named.
    assumptions_named: bool,
}

impl Default for Tests {
    /// The parametric tests only.
    fn default() -> Tests {
        Tests::PARAMETRIC
    }
}

impl Tests {
    /// The parametric tests only (the default).
    pub const PARAMETRIC: Tests = Tests { parametric: true, nonparametric: false, assumptions_named: false };
    /// The rank-based tests only.
    pub const NONPARAMETRIC: Tests = Tests { parametric: false, nonparametric: true, assumptions_named: false };
    /// Both families, with the assumption checks.
    pub const BOTH: Tests = Tests { parametric: true, nonparametric: true, assumptions_named: false };

    /// The families named in `names`; an empty list is an error.
    pub fn from_families(names: &[TestFamily]) -> Result<Tests, String> {
        if names.is_empty() {
            return Err("names no family of tests; use [\"parametric\"], [\"nonparametric\"] or both".into());
        }
        let has = |f| names.contains(&f);
        let tests = Tests {
            parametric: has(TestFamily::Parametric),
            nonparametric: has(TestFamily::Nonparametric),
            assumptions_named: has(TestFamily::Assumptions),
        };
        if !tests.parametric && !tests.nonparametric {
            return Err("\"assumptions\" checks the parametric tests: name \"parametric\" too".into());
        }
        Ok(tests)
    }

    /// These families with the assumption checks asked for as well.
    pub fn with_assumptions(self) -> Tests {
        Tests { assumptions_named: true, ..self }
    }

    /// Whether the assumption checks run: beside the parametric tests, when
    /// the nonparametric family or `assumptions` is asked for too.
    pub fn assumptions(&self) -> bool {
        self.parametric && (self.nonparametric || self.assumptions_named)
    }

    /// Whether these are the default families (parametric only).
    pub fn is_default(&self) -> bool {
        *self == Tests::PARAMETRIC
    }

    /// The families, in study-file order.
    pub fn families(&self) -> Vec<TestFamily> {
        let mut out = Vec::new();
        if self.parametric {
            out.push(TestFamily::Parametric);
        }
        if self.nonparametric {
            out.push(TestFamily::Nonparametric);
        }
        if self.assumptions_named {
            out.push(TestFamily::Assumptions);
        }
        out
    }
}

impl Serialize for Tests {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.families().iter().map(|f| f.name()))
    }
}

impl<'de> Deserialize<'de> for Tests {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Tests, D::Error> {
        let names = Vec::<String>::deserialize(deserializer)?;
        let families = names
            .iter()
            .map(|n| {
                TestFamily::parse(n).ok_or_else(|| {
                    de::Error::custom(format!(
                        "unknown family of tests \"{n}\"; the families: \"parametric\", \"nonparametric\", \"assumptions\""
                    ))
                })
            })
            .collect::<Result<Vec<_>, D::Error>>()?;
        Tests::from_families(&families).map_err(de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_and_checks() {
        assert!(Tests::default().is_default() && !Tests::default().assumptions());
        assert!(Tests::BOTH.assumptions());
        assert!(!Tests::NONPARAMETRIC.assumptions());
        assert!(Tests::PARAMETRIC.with_assumptions().assumptions());
        let t: Tests = serde_json::from_str(r#"["nonparametric", "parametric"]"#).unwrap();
        assert_eq!(t, Tests::BOTH);
        assert_eq!(serde_json::to_string(&t).unwrap(), r#"["parametric","nonparametric"]"#);
        assert!(serde_json::from_str::<Tests>("[]").is_err());
        assert!(serde_json::from_str::<Tests>(r#"["assumptions"]"#).is_err());
        let e = serde_json::from_str::<Tests>(r#"["bayes"]"#).unwrap_err().to_string();
        assert!(e.contains("unknown family of tests \"bayes\""), "{e}");
    }
}
