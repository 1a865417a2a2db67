//! Which result a record is: a key built from its identifying fields, so
//! that results are matched by what they are, not by their position.
//!
//! The identifying fields are `test` and whichever of [`identifying`] the
//! record has: the identity fields its kind declares
//! ([`crate::analysis::kinds::Kind::identity`]), collected over the registry
//! so that a record of a kind this version does not know is keyed alike. The key reads as the analysis is named in reports:
//! `rm_anova[stability]`, `tukey[stability: patient − follower]`,
//! `descriptives[stability: baseline]`, `pearson[stability ~ performance_rate]`,
//! `interaction_pattern[leader: robot_drops_object]`,
//! `cronbach_alpha[ec1, ec2, …]`.

use serde_json::{Map, Value};

/// Fields that say which result a record is (all other fields are its
/// values): `test` and every registered kind's identity fields.
pub fn identifying() -> &'static [&'static str] {
    static FIELDS: std::sync::OnceLock<Vec<&'static str>> = std::sync::OnceLock::new();
    FIELDS.get_or_init(crate::analysis::kinds::identifying_fields)
}

/// Whether `field` is one of the identifying fields.
pub fn is_identifying(field: &str) -> bool {
    identifying().contains(&field)
}

/// A record's key. `abbreviate` shortens lists of more than four names to
/// the first, the last and their number, for display; matching always uses
/// the full key.
pub fn record_key(record: &Map<String, Value>, abbreviate: bool) -> String {
    let text = |field: &str| -> Option<String> {
        match record.get(field)? {
            Value::String(s) => Some(s.clone()),
            Value::Array(items) => {
                let names: Vec<String> = items.iter().map(value_text).collect();
                if abbreviate && names.len() > 4 {
                    Some(format!("{}, …, {} ({})", names[0], names[names.len() - 1], names.len()))
                } else {
                    Some(names.join(", "))
                }
            }
            other => Some(value_text(other)),
        }
    };
    let test = text("test").unwrap_or_else(|| "?".into());
    let mut head: Vec<String> = Vec::new();
    if let Some(m) = text("metric") {
        head.push(m);
    }
    if let Some(e) = text("effect") {
        head.push(e);
    }
    match (text("x"), text("y")) {
        (Some(x), Some(y)) => head.push(format!("{x} ~ {y}")),
        (Some(v), None) | (None, Some(v)) => head.push(v),
        (None, None) => {}
    }
    for list in ["items", "variables"] {
        if let Some(v) = text(list) {
            head.push(v);
        }
    }
    let mut detail: Vec<String> = Vec::new();
    match (text("a"), text("b")) {
        (Some(a), Some(b)) => detail.push(format!("{a} − {b}")),
        (Some(v), None) | (None, Some(v)) => detail.push(v),
        (None, None) => {}
    }
    if let Some(l) = text("level") {
        detail.push(l);
    }
    if let Some(p) = text("pattern") {
        detail.push(p);
    }
    if let Some(by) = text("by") {
        detail.push(format!("by {by}"));
    }
    let head = head.join("; ");
    let detail = detail.join(": ");
    let inner = match (head.is_empty(), detail.is_empty()) {
        (false, false) => format!("{head}: {detail}"),
        (false, true) => head,
        (true, _) => detail,
    };
    format!("{test}[{inner}]")
}

/// A JSON value as plain text (strings without quotes).
pub fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn key(v: Value) -> String {
        record_key(v.as_object().unwrap(), false)
    }

    #[test]
    fn keys_name_the_result() {
        assert_eq!(key(json!({"test": "rm_anova", "metric": "stability", "F": 8.7})), "rm_anova[stability]");
        assert_eq!(
            key(json!({"test": "tukey", "metric": "stability", "a": "patient", "b": "follower", "diff": -0.3})),
            "tukey[stability: patient − follower]"
        );
        assert_eq!(
            key(json!({"test": "descriptives", "metric": "m", "level": "baseline"})),
            "descriptives[m: baseline]"
        );
        assert_eq!(key(json!({"test": "pearson", "x": "s", "y": "p", "r": 0.4})), "pearson[s ~ p]");
        assert_eq!(
            key(json!({"test": "interaction_pattern", "level": "leader", "pattern": "drop", "count": 3})),
            "interaction_pattern[leader: drop]"
        );
        assert_eq!(key(json!({"test": "cronbach_alpha", "items": ["i1", "i2"]})), "cronbach_alpha[i1, i2]");
        assert_eq!(key(json!({"test": "welch_t", "metric": "m", "a": "C1", "b": "C2"})), "welch_t[m: C1 − C2]");
    }

    #[test]
    fn effects_and_by_groups_keep_keys_unique() {
        let a = key(json!({"test": "anova", "metric": "m", "effect": "noise"}));
        let b = key(json!({"test": "anova", "metric": "m", "effect": "noise:angle"}));
        assert_eq!(b, "anova[m; noise:angle]");
        assert_ne!(a, b);
        let c =
            key(json!({"test": "tukey", "metric": "m", "effect": "noise", "a": "lo", "b": "hi", "by": {"angle": "0"}}));
        let d = key(
            json!({"test": "tukey", "metric": "m", "effect": "noise", "a": "lo", "b": "hi", "by": {"angle": "90"}}),
        );
        assert_eq!(c, "tukey[m; noise: lo − hi: by {\"angle\":\"0\"}]");
        assert_ne!(c, d);
        for field in ["metric", "effect", "by", "a", "b", "level", "x", "y", "pattern", "items", "variables"] {
            assert!(is_identifying(field), "{field}");
        }
        assert!(!is_identifying("p_gg"));
    }

    #[test]
    fn long_lists_are_abbreviated_for_display_only() {
        let r = json!({"test": "correlation_matrix", "variables": ["a", "b", "c", "d", "e"]});
        assert_eq!(record_key(r.as_object().unwrap(), false), "correlation_matrix[a, b, c, d, e]");
        assert_eq!(record_key(r.as_object().unwrap(), true), "correlation_matrix[a, …, e (5)]");
    }

    #[test]
    fn different_identities_give_different_keys() {
        let a = key(json!({"test": "tukey", "metric": "m", "a": "x", "b": "y"}));
        let b = key(json!({"test": "tukey", "metric": "m", "a": "y", "b": "x"}));
        let c = key(json!({"test": "student_t", "metric": "m", "a": "x", "b": "y"}));
        assert_ne!(a, b);
        assert_ne!(a, c);
    }
}
