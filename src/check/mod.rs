//! Regression checks of statistical results: a run's `results.json`
//! compared with a committed baseline under a tolerance policy, and the
//! spread of the results over many seeds.
//!
//! - [`tolerance`]: the policy (which fields are exact, which relative, the
//!   `[check]` table of a study file);
//! - [`key`]: which result a record is, so records are matched by identity;
//! - [`diff`]: the comparison of two documents, a pure function;
//! - [`seeds`]: parsing `--seeds` and summarising results over seeds;
//! - [`render`]: the printed tables.
//!
//! A baseline is `{"study": NAME, "seed": …, "n": …, "study_sha256": …,
//! "analyses": [ … ]}`: the `analyses` of `results.json` and, for
//! information, what produced them.

pub(crate) mod diff;
pub mod key;
pub(crate) mod render;
pub mod seeds;
pub(crate) mod seeds_partial;
pub(crate) mod tolerance;

pub use diff::{compare, Comparison, Difference, DifferenceKind};
pub use tolerance::{FieldTolerance, Rule, Tolerance};

use serde_json::{Map, Value};

/// The baseline document of `results` (the parsed `results.json` of a run
/// of study `study`): its analyses, and the seed, n and study hash the run
/// recorded (null when the run did not record them).
///
/// Errors when `results` has no `analyses` array.
pub fn baseline_document(study: &str, results: &Value) -> Result<Value, String> {
    let analyses = results
        .get("analyses")
        .filter(|a| a.is_array())
        .ok_or_else(|| "the results have no \"analyses\" array".to_string())?;
    let run = results.get("run");
    let info = |name: &str| run.and_then(|r| r.get(name)).cloned().unwrap_or(Value::Null);
    let mut doc = Map::new();
    doc.insert("study".into(), Value::String(study.to_string()));
    doc.insert("seed".into(), info("seed"));
    doc.insert("n".into(), info("n"));
    doc.insert("study_sha256".into(), info("study_sha256"));
    doc.insert("analyses".into(), analyses.clone());
    Ok(Value::Object(doc))
}

/// Checks that `doc` looks like a baseline (an object with an `analyses`
/// array of records with a `test` name); the message says what is wrong.
pub fn validate_baseline(doc: &Value) -> Result<(), String> {
    let analyses = doc
        .as_object()
        .ok_or("a baseline is a JSON object")?
        .get("analyses")
        .and_then(Value::as_array)
        .ok_or("a baseline needs an \"analyses\" array")?;
    for (i, record) in analyses.iter().enumerate() {
        if !record.get("test").is_some_and(Value::is_string) {
            return Err(format!("analyses[{i}] has no \"test\" name"));
        }
    }
    Ok(())
}

/// The text of a baseline file: `doc` pretty-printed with a final newline.
pub fn baseline_text(doc: &Value) -> Result<String, String> {
    serde_json::to_string_pretty(doc).map(|s| s + "\n").map_err(|e| format!("serialising the baseline: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_baseline_keeps_the_analyses_and_the_run_info() {
        let results = json!({
            "run": {"command": "run", "seed": 7, "n": 15, "study_sha256": "ab", "version": "0.1.0"},
            "design": "within",
            "analyses": [{"test": "rm_anova", "metric": "m", "F": 1.5}],
            "notes": ["x"],
        });
        let doc = baseline_document("handover", &results).unwrap();
        assert_eq!(
            doc,
            json!({"study": "handover", "seed": 7, "n": 15, "study_sha256": "ab", "analyses": [{"test": "rm_anova", "metric": "m", "F": 1.5}]})
        );
        assert_eq!(validate_baseline(&doc), Ok(()));
        let text = baseline_text(&doc).unwrap();
        assert!(text.ends_with("}\n"));
        assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), doc);
    }

    #[test]
    fn run_info_missing_from_the_results_is_null() {
        let doc = baseline_document("x", &json!({"analyses": []})).unwrap();
        assert_eq!(doc["seed"], Value::Null);
        assert!(baseline_document("x", &json!({"analyses": 3})).is_err());
    }

    #[test]
    fn malformed_baselines_are_named() {
        assert!(validate_baseline(&json!([1])).unwrap_err().contains("object"));
        assert!(validate_baseline(&json!({"analysis": []})).unwrap_err().contains("analyses"));
        assert!(validate_baseline(&json!({"analyses": [{"test": "t"}, {"x": 1}]}))
            .unwrap_err()
            .contains("analyses[1]"));
    }
}
