//! Comparing two result documents value by value under a [`Tolerance`].
//!
//! A document is a baseline (`{"study": …, "seed": …, "n": …,
//! "study_sha256": …, "analyses": [ … ]}`) or anything else with an
//! `analyses` array of records carrying a `"test"` key (a `results.json`
//! converted with [`super::baseline_document`]). Records are matched by
//! their [key](super::key::record_key); within a record every field that is
//! not identifying is compared, arrays and objects element by element.
//! Results present on one side only are differences too.

use std::collections::{BTreeMap, BTreeSet};

use serde_json::{Map, Value};

use super::key::{is_identifying, record_key, value_text};
use super::tolerance::{Rule, Tolerance};

/// How a value differs from its baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DifferenceKind {
    /// A number moved beyond its tolerance.
    Moved,
    /// A string, boolean, null or the type of a value changed, or an array
    /// changed length.
    Changed,
    /// In the baseline, not in the results (a whole analysis when `field` is `None`).
    Missing,
    /// In the results, not in the baseline (a whole analysis when `field` is `None`).
    Added,
}

/// One value (or analysis) that differs from the baseline.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// The analysis's key (e.g. `tukey[stability: patient − follower]`).
    pub analysis: String,
    /// The key abbreviated for display (long lists of names shortened).
    pub label: String,
    /// The field, with array indices (`p_gg`, `r[2][3]`); `None` when the
    /// whole analysis is missing or added.
    pub field: Option<String>,
    /// What kind of difference.
    pub kind: DifferenceKind,
    /// The baseline's value (a summary such as `"7 values"` for an array
    /// that changed length).
    pub baseline: Option<Value>,
    /// The new value.
    pub now: Option<Value>,
    /// The rule the value was compared under.
    pub rule: Option<Rule>,
}

/// The outcome of [`compare`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Comparison {
    /// Every difference, in baseline order (additions last).
    pub differences: Vec<Difference>,
    /// Analyses present on both sides.
    pub analyses: usize,
    /// Values compared (numbers, strings, …; array elements count one each).
    pub values: usize,
    /// Information that is not a failure: the study file, seed or n changed,
    /// a field rule that matches no field.
    pub notes: Vec<String>,
}

impl Comparison {
    /// Whether nothing differs.
    pub fn passed(&self) -> bool {
        self.differences.is_empty()
    }
}

/// A record with its key and display label.
type Keyed<'a> = (String, String, &'a Map<String, Value>);

/// The records of `doc` by key, in document order; a key seen twice gets
/// ` #2`, ` #3`, … appended so that no record is lost.
fn records<'a>(doc: &'a Value, side: &str) -> Result<Vec<Keyed<'a>>, String> {
    let analyses =
        doc.get("analyses").and_then(Value::as_array).ok_or_else(|| format!("the {side} has no \"analyses\" array"))?;
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = Vec::with_capacity(analyses.len());
    for (i, record) in analyses.iter().enumerate() {
        let map = record.as_object().ok_or_else(|| format!("the {side}'s analyses[{i}] is not an object"))?;
        if !map.get("test").is_some_and(Value::is_string) {
            return Err(format!("the {side}'s analyses[{i}] has no \"test\" name"));
        }
        let (mut key, mut label) = (record_key(map, false), record_key(map, true));
        let count = seen.entry(key.clone()).or_insert(0);
        *count += 1;
        if *count > 1 {
            key = format!("{key} #{count}");
            label = format!("{label} #{count}");
        }
        out.push((key, label, map));
    }
    Ok(out)
}

/// Compares `now` with `baseline` under `tolerance`.
///
/// Errors when either document is not a list of result records (no
/// `analyses` array, a record without a `test`).
pub fn compare(baseline: &Value, now: &Value, tolerance: &Tolerance) -> Result<Comparison, String> {
    let base_records = records(baseline, "baseline")?;
    let now_records = records(now, "results")?;
    let now_index: BTreeMap<&str, usize> =
        now_records.iter().enumerate().map(|(i, (k, _, _))| (k.as_str(), i)).collect();
    let base_keys: BTreeSet<&str> = base_records.iter().map(|(k, _, _)| k.as_str()).collect();
    let mut cmp = Comparison::default();
    let mut fields_seen: BTreeSet<(&str, &str)> = BTreeSet::new();
    for (key, label, base) in &base_records {
        let test = base.get("test").and_then(Value::as_str).unwrap_or("");
        fields_seen.extend(base.keys().map(|f| (test, f.as_str())));
        let Some(&i) = now_index.get(key.as_str()) else {
            cmp.differences.push(whole(key, label, DifferenceKind::Missing));
            continue;
        };
        let now = now_records[i].2;
        fields_seen.extend(now.keys().map(|f| (test, f.as_str())));
        cmp.analyses += 1;
        let mut record = RecordCompare { tolerance, test, key, label, out: &mut cmp };
        record.fields(base, now);
    }
    for (key, label, _) in &now_records {
        if !base_keys.contains(key.as_str()) {
            cmp.differences.push(whole(key, label, DifferenceKind::Added));
        }
    }
    cmp.notes.extend(run_notes(baseline, now));
    for (path, test, field) in tolerance.overrides() {
        let used = fields_seen.iter().any(|(t, f)| *f == field && test.is_none_or(|test| test == *t));
        if !used {
            cmp.notes.push(format!("`{path}` matches no field of the results"));
        }
    }
    Ok(cmp)
}

fn whole(key: &str, label: &str, kind: DifferenceKind) -> Difference {
    Difference { analysis: key.into(), label: label.into(), field: None, kind, baseline: None, now: None, rule: None }
}

/// Notes on what produced the two documents: seed, n and study hash.
fn run_notes(baseline: &Value, now: &Value) -> Vec<String> {
    let mut notes = Vec::new();
    let field = |doc: &Value, name: &str| doc.get(name).filter(|v| !v.is_null()).cloned();
    let short = |v: &Value| value_text(v).chars().take(12).collect::<String>();
    if let (Some(b), Some(n)) = (field(baseline, "study_sha256"), field(now, "study_sha256")) {
        if b != n {
            notes.push(format!(
                "the study file changed since the baseline was written (SHA-256 {}… → {}…); only the results are compared",
                short(&b),
                short(&n)
            ));
        }
    }
    for name in ["seed", "n"] {
        if let (Some(b), Some(n)) = (field(baseline, name), field(now, name)) {
            if b != n {
                notes.push(format!("the baseline was written with {name} = {b}, the results have {name} = {n}"));
            }
        }
    }
    notes
}

/// The comparison of one pair of records.
struct RecordCompare<'a> {
    tolerance: &'a Tolerance,
    test: &'a str,
    key: &'a str,
    label: &'a str,
    out: &'a mut Comparison,
}

impl RecordCompare<'_> {
    fn fields(&mut self, base: &Map<String, Value>, now: &Map<String, Value>) {
        for (field, b) in base {
            if is_identifying(field) || self.ignored(field) {
                continue;
            }
            match now.get(field) {
                Some(n) => self.value(field, field, b, n),
                None => self.push(field, DifferenceKind::Missing, Some(b.clone()), None, None),
            }
        }
        for (field, n) in now {
            if !is_identifying(field) && !base.contains_key(field) && !self.ignored(field) {
                self.push(field, DifferenceKind::Added, None, Some(n.clone()), None);
            }
        }
    }

    fn ignored(&self, field: &str) -> bool {
        self.tolerance.override_for(self.test, field).is_some_and(|o| o.ignore)
    }

    /// Compares `b` and `n` at `path`; `top` is the record's field they are in.
    fn value(&mut self, top: &str, path: &str, b: &Value, n: &Value) {
        match (b, n) {
            (Value::Array(bs), Value::Array(ns)) => {
                if bs.len() != ns.len() {
                    let count = |len: usize| Value::String(format!("{len} values"));
                    self.push(path, DifferenceKind::Changed, Some(count(bs.len())), Some(count(ns.len())), None);
                    return;
                }
                for (i, (b, n)) in bs.iter().zip(ns).enumerate() {
                    self.value(top, &format!("{path}[{i}]"), b, n);
                }
            }
            (Value::Object(bs), Value::Object(ns)) => {
                for (k, b) in bs {
                    let sub = format!("{path}.{k}");
                    match ns.get(k) {
                        Some(n) => self.value(top, &sub, b, n),
                        None => self.push(&sub, DifferenceKind::Missing, Some(b.clone()), None, None),
                    }
                }
                for (k, n) in ns {
                    if !bs.contains_key(k) {
                        self.push(&format!("{path}.{k}"), DifferenceKind::Added, None, Some(n.clone()), None);
                    }
                }
            }
            (Value::Number(bn), Value::Number(nn)) => {
                self.out.values += 1;
                let rule = self.tolerance.rule(self.test, top, b);
                let same = match (as_integer(bn), as_integer(nn), rule) {
                    (Some(x), Some(y), Rule::Exact) => x == y,
                    _ => match (bn.as_f64(), nn.as_f64()) {
                        (Some(x), Some(y)) => rule.accepts(x, y),
                        _ => bn == nn,
                    },
                };
                if !same {
                    self.push(path, DifferenceKind::Moved, Some(b.clone()), Some(n.clone()), Some(rule));
                }
            }
            _ => {
                self.out.values += 1;
                if b != n {
                    self.push(path, DifferenceKind::Changed, Some(b.clone()), Some(n.clone()), Some(Rule::Exact));
                }
            }
        }
    }

    fn push(
        &mut self,
        field: &str,
        kind: DifferenceKind,
        baseline: Option<Value>,
        now: Option<Value>,
        rule: Option<Rule>,
    ) {
        self.out.differences.push(Difference {
            analysis: self.key.to_string(),
            label: self.label.to_string(),
            field: Some(field.to_string()),
            kind,
            baseline,
            now,
            rule,
        });
    }
}

/// An integer JSON number, exactly.
fn as_integer(n: &serde_json::Number) -> Option<i128> {
    n.as_i64().map(i128::from).or_else(|| n.as_u64().map(i128::from))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::tolerance::FieldTolerance;
    use serde_json::json;

    fn doc(analyses: Value) -> Value {
        json!({"study": "s", "seed": 1, "n": 15, "study_sha256": "abc", "analyses": analyses})
    }

    fn sample() -> Value {
        doc(json!([
            {"test": "rm_anova", "metric": "stability", "F": 8.74, "df1": 3.0, "df2": 42.0, "p": 1e-4, "p_gg": 2e-15, "eps_gg": 0.84},
            {"test": "tukey", "metric": "stability", "design": "within", "a": "patient", "b": "follower", "diff": -0.307, "p_adj": 3e-4},
            {"test": "tukey", "metric": "stability", "design": "within", "a": "leader", "b": "follower", "diff": -0.22, "p_adj": 0.012},
            {"test": "interaction_pattern", "level": "leader", "pattern": "drop", "count": 7},
            {"test": "correlation_matrix", "variables": ["a", "b"], "r": [[1.0, 0.5], [0.5, 1.0]], "n": 60},
        ]))
    }

    fn edit(mut d: Value, i: usize, field: &str, v: Value) -> Value {
        d["analyses"][i][field] = v;
        d
    }

    #[test]
    fn a_document_equals_itself() {
        let c = compare(&sample(), &sample(), &Tolerance::default()).unwrap();
        assert!(c.passed(), "{:?}", c.differences);
        assert_eq!(c.analyses, 5);
        // rm_anova 6 + tukey 3 + 3 + count 1 + matrix 4 + n 1
        assert_eq!(c.values, 18);
        assert!(c.notes.is_empty());
    }

    #[test]
    fn a_moved_statistic_is_reported_with_its_analysis_and_field() {
        let now = edit(sample(), 1, "diff", json!(-0.3071));
        let c = compare(&sample(), &now, &Tolerance::default()).unwrap();
        assert_eq!(c.differences.len(), 1);
        let d = &c.differences[0];
        assert_eq!(d.analysis, "tukey[stability: patient − follower]");
        assert_eq!(d.field.as_deref(), Some("diff"));
        assert_eq!(d.kind, DifferenceKind::Moved);
        assert_eq!(d.baseline, Some(json!(-0.307)));
        assert_eq!(d.now, Some(json!(-0.3071)));
    }

    #[test]
    fn values_within_tolerance_pass_and_beyond_fail() {
        let ok = edit(sample(), 0, "F", json!(8.74 * (1.0 + 5e-10)));
        assert!(compare(&sample(), &ok, &Tolerance::default()).unwrap().passed());
        let bad = edit(sample(), 0, "F", json!(8.74 * (1.0 + 5e-9)));
        assert!(!compare(&sample(), &bad, &Tolerance::default()).unwrap().passed());
        // A tiny p-value may move within the absolute floor.
        let tiny = edit(sample(), 0, "p_gg", json!(9e-13));
        assert!(compare(&sample(), &tiny, &Tolerance::default()).unwrap().passed());
        let tiny = edit(sample(), 0, "p_gg", json!(2e-12));
        assert!(!compare(&sample(), &tiny, &Tolerance::default()).unwrap().passed());
        // Uncorrected df and counts are exact.
        let df = edit(sample(), 0, "df2", json!(42.000000000001));
        assert_eq!(compare(&sample(), &df, &Tolerance::default()).unwrap().differences[0].rule, Some(Rule::Exact));
        let count = edit(sample(), 3, "count", json!(8));
        let c = compare(&sample(), &count, &Tolerance::default()).unwrap();
        assert_eq!(c.differences[0].analysis, "interaction_pattern[leader: drop]");
        // A matrix element is named with its indices.
        let mut m = sample();
        m["analyses"][4]["r"][0][1] = json!(0.6);
        let c = compare(&sample(), &m, &Tolerance::default()).unwrap();
        assert_eq!(c.differences[0].field.as_deref(), Some("r[0][1]"));
    }

    #[test]
    fn strings_and_types_are_exact() {
        let now = edit(sample(), 1, "design", json!("between"));
        let c = compare(&sample(), &now, &Tolerance::default()).unwrap();
        assert_eq!(c.differences[0].kind, DifferenceKind::Changed);
        let now = edit(sample(), 0, "F", Value::Null);
        assert_eq!(
            compare(&sample(), &now, &Tolerance::default()).unwrap().differences[0].kind,
            DifferenceKind::Changed
        );
        let mut short = sample();
        short["analyses"][4]["r"][0] = json!([1.0]);
        let c = compare(&sample(), &short, &Tolerance::default()).unwrap();
        assert_eq!(c.differences[0].field.as_deref(), Some("r[0]"));
        assert_eq!(c.differences[0].baseline, Some(json!("2 values")));
    }

    #[test]
    fn records_are_matched_by_key_not_position() {
        let mut shuffled = sample();
        shuffled["analyses"].as_array_mut().unwrap().reverse();
        assert!(compare(&sample(), &shuffled, &Tolerance::default()).unwrap().passed());
    }

    #[test]
    fn added_and_missing_results_are_differences() {
        let mut now = sample();
        let removed = now["analyses"].as_array_mut().unwrap().remove(2);
        now["analyses"]
            .as_array_mut()
            .unwrap()
            .push(json!({"test": "pearson", "x": "a", "y": "b", "r": 0.1, "p": 0.4}));
        now["analyses"][0].as_object_mut().unwrap().remove("eps_gg");
        now["analyses"][0]["eps_hf"] = json!(0.9);
        let c = compare(&sample(), &now, &Tolerance::default()).unwrap();
        let found: Vec<(String, Option<String>, DifferenceKind)> =
            c.differences.iter().map(|d| (d.analysis.clone(), d.field.clone(), d.kind)).collect();
        assert_eq!(
            found,
            vec![
                ("rm_anova[stability]".into(), Some("eps_gg".into()), DifferenceKind::Missing),
                ("rm_anova[stability]".into(), Some("eps_hf".into()), DifferenceKind::Added),
                (record_key(removed.as_object().unwrap(), false), None, DifferenceKind::Missing),
                ("pearson[a ~ b]".into(), None, DifferenceKind::Added),
            ]
        );
    }

    #[test]
    fn field_rules_apply_and_unused_rules_are_noted() {
        let now = edit(sample(), 1, "diff", json!(-0.3071));
        let mut t = Tolerance::default();
        t.tests
            .entry("tukey".into())
            .or_default()
            .insert("diff".into(), FieldTolerance { rel: Some(1e-3), ..Default::default() });
        t.fields.insert("no_such_field".into(), FieldTolerance { ignore: true, ..Default::default() });
        let c = compare(&sample(), &now, &t).unwrap();
        assert!(c.passed(), "{:?}", c.differences);
        assert_eq!(c.notes, vec!["`check.fields.no_such_field` matches no field of the results".to_string()]);
        let mut t = Tolerance::default();
        t.fields.insert("diff".into(), FieldTolerance { ignore: true, ..Default::default() });
        assert!(compare(&sample(), &now, &t).unwrap().passed());
    }

    #[test]
    fn a_changed_study_hash_is_information_not_a_failure() {
        let mut now = sample();
        now["study_sha256"] = json!("def");
        now["seed"] = json!(2);
        let c = compare(&sample(), &now, &Tolerance::default()).unwrap();
        assert!(c.passed());
        assert_eq!(c.notes.len(), 2);
        assert!(c.notes[0].contains("study file changed"), "{:?}", c.notes);
        assert!(c.notes[1].contains("seed = 1"), "{:?}", c.notes);
    }

    #[test]
    fn duplicate_keys_keep_every_record() {
        let d = doc(json!([
            {"test": "rm_anova", "metric": "m", "F": 1.0},
            {"test": "rm_anova", "metric": "m", "F": 2.0},
        ]));
        let mut now = d.clone();
        now["analyses"][1]["F"] = json!(3.0);
        let c = compare(&d, &now, &Tolerance::default()).unwrap();
        assert_eq!(c.differences.len(), 1);
        assert_eq!(c.differences[0].analysis, "rm_anova[m] #2");
    }

    #[test]
    fn malformed_documents_are_errors() {
        assert!(compare(&json!({"x": 1}), &sample(), &Tolerance::default()).unwrap_err().contains("baseline"));
        assert!(compare(&sample(), &json!([1, 2]), &Tolerance::default()).unwrap_err().contains("results"));
        let no_test = doc(json!([{"metric": "m"}]));
        assert!(compare(&no_test, &sample(), &Tolerance::default()).unwrap_err().contains("analyses[0]"));
        let not_object = doc(json!([3]));
        assert!(compare(&sample(), &not_object, &Tolerance::default()).is_err());
    }
}
