//! The tolerance policy: how far a value may move from its baseline before
//! `study check` reports it.
//!
//! Every field of a result record falls in one class, decided by its JSON
//! type and its name:
//!
//! | class | fields | rule |
//! |---|---|---|
//! | integer | JSON integers: `n`, `k`, `count`, `n_a`, … | exact |
//! | uncorrected df | `df`, `df1`, `df2` with an integral baseline value | exact |
//! | p-value | `p`, `p_*` (`p_gg`, `p_adj`, …), `*_p` (`mauchly_p`) | `|now − base| ≤ max(p_rel · max(|now|, |base|), p_abs)` |
//! | statistic | every other number (F, t, r, ε, corrected df, CIs, means, …) | `|now − base| ≤ max(rel · max(|now|, |base|), abs)` |
//! | text | strings, booleans, `null` | exact |
//!
//! The defaults are `rel = p_rel = 1e-9`, `abs = 0` and `p_abs = 1e-12`; a
//! study file's optional `[check]` table overrides them, and sets rules for
//! single fields in `[check.fields]` (every test) and `[check.tests.TEST]`
//! (one test), e.g.
//!
//! ```toml
//! [check]
//! rel = 1e-9
//! p_rel = 1e-9
//! p_abs = 1e-12
//! [check.fields]
//! eps_hf = { rel = 1e-6 }
//! [check.tests.tukey]
//! p_adj = { rel = 1e-6, abs = 1e-10 }
//! ```
//!
//! A field rule's `rel` and `abs` replace the class's; the one not given
//! keeps the class's value (0 for an exact class). `ignore = true` leaves the
//! field out of the comparison.

use serde_json::Value;

pub use crate::config::tolerance::{FieldTolerance, Tolerance};

/// The tests a result record can carry in its `"test"` key (the names
/// `[check.tests.TEST]` may use): the registered kinds.
pub fn known_tests() -> Vec<&'static str> {
    crate::analysis::kinds::names()
}

/// The class of a field (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldClass {
    /// A JSON integer (a count, n, k).
    Integer,
    /// The degrees of freedom of an uncorrected test (`df`, `df1`, `df2`
    /// with an integral value).
    UncorrectedDf,
    /// A p-value.
    PValue,
    /// Any other number.
    Statistic,
    /// A string, boolean or null.
    Text,
}

/// How a value is compared with its baseline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Must be equal.
    Exact,
    /// `|now − base| ≤ max(rel · max(|now|, |base|), abs)`.
    Within {
        /// Relative tolerance.
        rel: f64,
        /// Absolute tolerance.
        abs: f64,
    },
    /// Not compared.
    Ignore,
}

impl Rule {
    /// Whether `now` is close enough to `base` under this rule.
    pub fn accepts(&self, base: f64, now: f64) -> bool {
        match *self {
            Rule::Ignore => true,
            // Written so that equal infinities pass and NaN never does.
            Rule::Exact => base == now,
            Rule::Within { rel, abs } => {
                if base == now {
                    return true;
                }
                let diff = (now - base).abs();
                let scale = base.abs().max(now.abs());
                diff <= (rel * scale).max(abs)
            }
        }
    }

    /// A short description for messages (`exact`, `rel 1e-9 or abs 1e-12`).
    pub fn describe(&self) -> String {
        match *self {
            Rule::Exact => "exact".into(),
            Rule::Ignore => "ignored".into(),
            Rule::Within { rel, abs } => {
                if abs == 0.0 {
                    format!("rel {rel:e}")
                } else if rel == 0.0 {
                    format!("abs {abs:e}")
                } else {
                    format!("rel {rel:e} or abs {abs:e}")
                }
            }
        }
    }
}

/// Whether `field` names a p-value: `p`, `p_…` or `…_p`.
pub fn is_p_value(field: &str) -> bool {
    field == "p" || field.starts_with("p_") || field.ends_with("_p")
}

/// The class of field `field` (its top-level name, without array indices)
/// whose baseline value is `base`.
pub fn classify(field: &str, base: &Value) -> FieldClass {
    match base {
        Value::Number(n) if n.is_i64() || n.is_u64() => FieldClass::Integer,
        Value::Number(n) => {
            let integral = n.as_f64().is_some_and(|x| x.is_finite() && x.fract() == 0.0);
            if integral && matches!(field, "df" | "df1" | "df2") {
                FieldClass::UncorrectedDf
            } else if is_p_value(field) {
                FieldClass::PValue
            } else {
                FieldClass::Statistic
            }
        }
        _ => FieldClass::Text,
    }
}

impl Tolerance {
    /// The rule of `field` of a `test` record whose baseline value is `base`.
    pub fn rule(&self, test: &str, field: &str, base: &Value) -> Rule {
        let class = classify(field, base);
        let (class_rule, rel, abs) = match class {
            FieldClass::Integer | FieldClass::UncorrectedDf | FieldClass::Text => (Rule::Exact, 0.0, 0.0),
            FieldClass::PValue => (Rule::Within { rel: self.p_rel, abs: self.p_abs }, self.p_rel, self.p_abs),
            FieldClass::Statistic => (Rule::Within { rel: self.rel, abs: self.abs }, self.rel, self.abs),
        };
        match self.override_for(test, field) {
            None => class_rule,
            Some(o) if o.ignore => Rule::Ignore,
            // Text is compared exactly whatever the rule says.
            Some(_) if class == FieldClass::Text => Rule::Exact,
            Some(o) => Rule::Within { rel: o.rel.unwrap_or(rel), abs: o.abs.unwrap_or(abs) },
        }
    }

    /// The field rule for `field` of `test`: `tests.TEST.FIELD`, else `fields.FIELD`.
    pub fn override_for(&self, test: &str, field: &str) -> Option<&FieldTolerance> {
        self.tests.get(test).and_then(|t| t.get(field)).or_else(|| self.fields.get(field))
    }

    /// The field rules, as `(path, test, field)` with the path as written in
    /// the study file (`check.fields.F`, `check.tests.T.F`).
    pub fn overrides(&self) -> Vec<(String, Option<&str>, &str)> {
        let mut out: Vec<(String, Option<&str>, &str)> =
            self.fields.keys().map(|f| (format!("check.fields.{f}"), None, f.as_str())).collect();
        for (test, fields) in &self.tests {
            for f in fields.keys() {
                out.push((format!("check.tests.{test}.{f}"), Some(test.as_str()), f.as_str()));
            }
        }
        out
    }

    /// Checks every tolerance is finite and ≥ 0, every field rule says
    /// something and every test name is known. On error returns the
    /// offending field (as a dotted path from the study file's top, e.g.
    /// `check.tests.tukey.p_adj.rel`) and what is wrong.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let check = |field: String, value: f64| -> Result<(), (String, String)> {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err((field, format!("must be a finite number ≥ 0, got {value}")))
            }
        };
        check("check.rel".into(), self.rel)?;
        check("check.abs".into(), self.abs)?;
        check("check.p_rel".into(), self.p_rel)?;
        check("check.p_abs".into(), self.p_abs)?;
        for test in self.tests.keys() {
            if crate::analysis::kinds::kind(test).is_none() {
                return Err((
                    format!("check.tests.{test}"),
                    format!("unknown test \"{test}\"; tests: {}", known_tests().join(", ")),
                ));
            }
        }
        for (path, _, field) in self.overrides() {
            let rule = match self.override_for_path(&path) {
                Some(rule) => rule,
                None => continue,
            };
            if field.trim().is_empty() {
                return Err((path, "the field name must not be empty".into()));
            }
            if let Some(rel) = rule.rel {
                check(format!("{path}.rel"), rel)?;
            }
            if let Some(abs) = rule.abs {
                check(format!("{path}.abs"), abs)?;
            }
            if rule.rel.is_none() && rule.abs.is_none() && !rule.ignore {
                return Err((path, "give `rel`, `abs` or `ignore = true`".into()));
            }
        }
        Ok(())
    }

    fn override_for_path(&self, path: &str) -> Option<&FieldTolerance> {
        if let Some(field) = path.strip_prefix("check.fields.") {
            return self.fields.get(field);
        }
        let rest = path.strip_prefix("check.tests.")?;
        self.tests.iter().find_map(|(test, fields)| {
            rest.strip_prefix(test.as_str()).and_then(|r| r.strip_prefix('.')).and_then(|f| fields.get(f))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::tolerance::{DEFAULT_P_ABS, DEFAULT_REL};
    use serde_json::json;

    #[test]
    fn classes_follow_type_and_name() {
        assert_eq!(classify("n", &json!(15)), FieldClass::Integer);
        assert_eq!(classify("count", &json!(0)), FieldClass::Integer);
        assert_eq!(classify("df1", &json!(3.0)), FieldClass::UncorrectedDf);
        assert_eq!(classify("df", &json!(25.86)), FieldClass::Statistic);
        assert_eq!(classify("df1_gg", &json!(3.0)), FieldClass::Statistic);
        assert_eq!(classify("p", &json!(0.5)), FieldClass::PValue);
        assert_eq!(classify("p_gg", &json!(0.5)), FieldClass::PValue);
        assert_eq!(classify("mauchly_p", &json!(0.5)), FieldClass::PValue);
        assert_eq!(classify("eps_gg", &json!(0.5)), FieldClass::Statistic);
        assert_eq!(classify("partial_eta_sq", &json!(0.5)), FieldClass::Statistic);
        assert_eq!(classify("design", &json!("within")), FieldClass::Text);
        assert_eq!(classify("mean", &Value::Null), FieldClass::Text);
    }

    #[test]
    fn default_rules() {
        let t = Tolerance::default();
        let f = t.rule("rm_anova", "F", &json!(8.74));
        assert!(f.accepts(8.74, 8.74 * (1.0 + 0.9e-9)));
        assert!(!f.accepts(8.74, 8.74 * (1.0 + 1.1e-9)));
        let p = t.rule("rm_anova", "p_gg", &json!(1e-15));
        assert!(p.accepts(1e-15, 5e-13), "tiny p-values move within the absolute floor");
        assert!(!p.accepts(1e-15, 2e-12));
        assert!(!p.accepts(0.05, 0.05 * (1.0 + 2e-9)));
        assert_eq!(t.rule("rm_anova", "df1", &json!(3.0)), Rule::Exact);
        assert!(!Rule::Exact.accepts(42.0, 41.0));
        assert_eq!(t.rule("interaction_pattern", "count", &json!(3)), Rule::Exact);
        // A statistic of 0 only accepts 0 without an absolute floor.
        assert!(!t.rule("tukey", "diff", &json!(0.0)).accepts(0.0, 1e-300));
    }

    #[test]
    fn field_rules_override_classes_and_tests_win_over_fields() {
        let mut t = Tolerance::default();
        t.fields.insert("p_adj".into(), FieldTolerance { abs: Some(1e-6), ..Default::default() });
        t.tests
            .entry("tukey".into())
            .or_default()
            .insert("p_adj".into(), FieldTolerance { rel: Some(0.1), ..Default::default() });
        t.fields.insert("count".into(), FieldTolerance { rel: Some(0.5), ..Default::default() });
        t.fields.insert("q".into(), FieldTolerance { ignore: true, ..Default::default() });
        assert_eq!(t.rule("tukey", "p_adj", &json!(0.5)), Rule::Within { rel: 0.1, abs: DEFAULT_P_ABS });
        assert_eq!(t.rule("other", "p_adj", &json!(0.5)), Rule::Within { rel: DEFAULT_REL, abs: 1e-6 });
        assert_eq!(t.rule("interaction_pattern", "count", &json!(10)), Rule::Within { rel: 0.5, abs: 0.0 });
        assert_eq!(t.rule("tukey", "q", &json!(2.0)), Rule::Ignore);
        assert!(Rule::Ignore.accepts(1.0, 100.0));
    }

    #[test]
    fn validation_names_the_field() {
        let mut t = Tolerance { rel: -1.0, ..Default::default() };
        assert_eq!(t.validate().unwrap_err().0, "check.rel");
        t.rel = 1e-9;
        t.p_abs = f64::NAN;
        assert_eq!(t.validate().unwrap_err().0, "check.p_abs");
        t.p_abs = 0.0;
        t.tests
            .entry("tukey".into())
            .or_default()
            .insert("p_adj".into(), FieldTolerance { abs: Some(-1.0), ..Default::default() });
        assert_eq!(t.validate().unwrap_err().0, "check.tests.tukey.p_adj.abs");
        t.tests.clear();
        t.fields.insert("F".into(), FieldTolerance::default());
        let (field, message) = t.validate().unwrap_err();
        assert_eq!(field, "check.fields.F");
        assert!(message.contains("rel"), "{message}");
        t.fields.clear();
        t.tests
            .entry("tukee".into())
            .or_default()
            .insert("q".into(), FieldTolerance { ignore: true, ..Default::default() });
        let (field, message) = t.validate().unwrap_err();
        assert_eq!(field, "check.tests.tukee");
        assert!(message.contains("tukey"), "{message}");
        t.tests.clear();
        assert_eq!(t.validate(), Ok(()));
    }
}
