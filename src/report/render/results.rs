//! `results.json` as the renderer reads it: the run information, the design
//! and the analysis records, checked for the fields every report needs.
//! Records stay [`serde_json::Value`]s, so a record kind this version does
//! not know is still shown (as a generic table) instead of being lost; the
//! figures read a kind's records in its own type ([`Results::read`],
//! [`Results::find`]).

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::analysis::kinds::typed::{self, KindRecord};
use crate::analysis::kinds::Record;
use crate::data::input_file::{self, RESULTS_JSON};
use crate::report::error::{ReportError, ReportResult};

/// What produced the run (`results.json` → `run`). Every field is optional:
/// `study analyze` writes no model, seed or study checksum.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunView {
    /// `run` or `analyze`.
    pub command: Option<String>,
    /// The study file or the CSV file.
    pub input: Option<String>,
    /// The version of `study` that wrote the results.
    pub version: Option<String>,
    /// The simulation model (`study run`).
    pub model: Option<String>,
    /// SHA-256 of the study file (`study run`).
    pub study_sha256: Option<String>,
    /// The files the study file extends, nearest first (`study run`).
    pub extends: Vec<String>,
    /// Seed of the simulation (`study run`).
    pub seed: Option<u64>,
    /// Number of simulated participants (`study run`).
    pub n: Option<u64>,
}

/// The parsed `results.json` of a report folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Results {
    /// Where the file was read from.
    pub path: PathBuf,
    /// Run information.
    pub run: RunView,
    /// `within` or `between`.
    pub design: String,
    /// The participant column.
    pub subject: String,
    /// The factor column.
    pub factor: String,
    /// The analysed levels, in analysis order.
    pub levels: Vec<String>,
    /// The analysed metrics, in plan order.
    pub metrics: Vec<String>,
    /// The analysed table inside the folder (e.g. `data/runs.csv`).
    pub table: Option<String>,
    /// Participants analysed.
    pub n_subjects: Option<u64>,
    /// Every analysis record (each an object with a `"test"` key).
    pub analyses: Vec<Value>,
    /// The notes of the run.
    pub notes: Vec<String>,
    /// The factors of a factorial design (empty for a one-factor design).
    pub factors: Vec<FactorView>,
    /// Where the records of each test are in `analyses`, and the first
    /// record of each (test, metric): the figures and sections look records
    /// up per metric, which for hundreds of metrics must not scan them all.
    index: RecordIndex,
}

/// Positions of the records in `analyses` by test and by (test, metric).
#[derive(Debug, Clone, PartialEq, Default)]
struct RecordIndex {
    by_test: std::collections::HashMap<String, Vec<usize>>,
    first_by_metric: std::collections::HashMap<(String, String), usize>,
}

impl RecordIndex {
    fn new(analyses: &[Value]) -> RecordIndex {
        let mut index = RecordIndex::default();
        for (i, r) in analyses.iter().enumerate() {
            let Some(test) = r.get("test").and_then(Value::as_str) else { continue };
            index.by_test.entry(test.to_string()).or_default().push(i);
            if let Some(metric) = r.get("metric").and_then(Value::as_str) {
                index.first_by_metric.entry((test.to_string(), metric.to_string())).or_insert(i);
            }
        }
        index
    }
}

/// One factor of a factorial design as `results.json` names it.
#[derive(Debug, Clone, PartialEq)]
pub struct FactorView {
    /// The factor's column.
    pub name: String,
    /// Whether it varies within participants.
    pub within: bool,
    /// Its levels, in analysis order.
    pub levels: Vec<String>,
}

impl Results {
    /// Reads and checks `DIR/results.json`. A missing file is a usage error
    /// (the folder is not a report); a file that is not JSON or lacks a
    /// required field is a data error naming the field.
    pub fn load(dir: &Path) -> ReportResult<Results> {
        let path = dir.join("results.json");
        if !input_file::exists(&path, RESULTS_JSON)? {
            return Err(ReportError::Invalid(format!(
                "{} is not a report folder of study: it has no results.json",
                dir.display()
            )));
        }
        let text = input_file::read_text(&path, RESULTS_JSON)?;
        let value: Value = serde_json::from_str(&text).map_err(|e| {
            ReportError::data(&path, format!("not valid JSON (line {}, column {}): {e}", e.line(), e.column()))
        })?;
        Self::from_value(&path, &value)
    }

    /// Checks a parsed `results.json`; `path` names it in error messages.
    pub fn from_value(path: &Path, value: &Value) -> ReportResult<Results> {
        let err = |msg: String| ReportError::data(path, msg);
        let obj = value.as_object().ok_or_else(|| err("the top level is not a JSON object".into()))?;
        let string = |key: &str| -> ReportResult<String> {
            obj.get(key)
                .and_then(Value::as_str)
                .map(str::to_string)
                .ok_or_else(|| err(format!("field '{key}' is missing or not a string")))
        };
        let strings = |key: &str, required: bool| -> ReportResult<Vec<String>> {
            match obj.get(key) {
                None if !required => Ok(Vec::new()),
                Some(Value::Array(items)) => items
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        v.as_str().map(str::to_string).ok_or_else(|| err(format!("{key}[{i}] is not a string")))
                    })
                    .collect(),
                _ => Err(err(format!("field '{key}' is missing or not a list"))),
            }
        };
        let design = string("design")?;
        if design != "within" && design != "between" {
            return Err(err(format!("field 'design' is \"{design}\"; expected \"within\" or \"between\"")));
        }
        let subject = string("subject")?;
        let factor = string("factor")?;
        let levels = strings("levels", true)?;
        if levels.is_empty() {
            return Err(err("field 'levels' is empty".into()));
        }
        let mut seen = std::collections::HashSet::with_capacity(levels.len());
        for l in &levels {
            if l.trim().is_empty() || !seen.insert(l.as_str()) {
                return Err(err(format!("field 'levels' holds an empty or repeated level \"{l}\"")));
            }
        }
        let metrics = strings("metrics", false)?;
        let notes = strings("notes", false)?;
        let analyses = match obj.get("analyses") {
            Some(Value::Array(items)) => items.clone(),
            _ => return Err(err("field 'analyses' is missing or not a list".into())),
        };
        for (i, a) in analyses.iter().enumerate() {
            if a.get("test").and_then(Value::as_str).is_none() {
                return Err(err(format!("analyses[{i}] has no \"test\" key")));
            }
        }
        let table = match obj.get("table") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(_) => return Err(err("field 'table' is not a string".into())),
        };
        let run = match obj.get("run") {
            Some(Value::Object(r)) => {
                let s = |k: &str| r.get(k).and_then(Value::as_str).map(str::to_string);
                RunView {
                    command: s("command"),
                    input: s("input"),
                    version: s("version"),
                    model: s("model"),
                    study_sha256: s("study_sha256"),
                    extends: r
                        .get("extends")
                        .and_then(Value::as_array)
                        .map(|a| a.iter().filter_map(Value::as_str).map(str::to_string).collect())
                        .unwrap_or_default(),
                    seed: r.get("seed").and_then(Value::as_u64),
                    n: r.get("n").and_then(Value::as_u64),
                }
            }
            None => RunView::default(),
            Some(_) => return Err(err("field 'run' is not an object".into())),
        };
        let factors = factor_views(obj.get("factors")).map_err(err)?;
        Ok(Results {
            path: path.to_path_buf(),
            run,
            design,
            subject,
            factor,
            levels,
            metrics,
            table,
            n_subjects: obj.get("n_subjects").and_then(Value::as_u64),
            index: RecordIndex::new(&analyses),
            analyses,
            notes,
            factors,
        })
    }

    /// Whether the run analysed a factorial design (`factors` in `results.json`).
    pub fn is_factorial(&self) -> bool {
        !self.factors.is_empty()
    }

    /// Whether the factor varies within participants.
    pub fn is_within(&self) -> bool {
        self.design == "within"
    }

    /// The records whose `"test"` is `test`, in file order.
    pub fn records<'a>(&'a self, test: &'a str) -> impl Iterator<Item = &'a Value> + 'a {
        self.index.by_test.get(test).into_iter().flatten().map(move |&i| &self.analyses[i])
    }

    /// The records of `T`'s kind read back as `T`, in file order; a record
    /// that does not parse as `T` (another version's) is left out, and
    /// shown with the records of unknown kinds.
    pub fn read<'a, T: KindRecord>(&'a self) -> impl Iterator<Item = T> + 'a {
        self.records(T::KIND.name).filter_map(|r| typed::parse::<T>(r).ok())
    }

    /// The first record of `T`'s kind of `metric`, read back as `T`.
    pub fn read_metric<T: KindRecord>(&self, metric: &str) -> Option<T> {
        typed::parse::<T>(self.record_where(T::KIND.name, "metric", metric)?).ok()
    }

    /// The first record of `T`'s kind whose identity fields (the contract's
    /// [`crate::analysis::kinds::Kind::identity`]) have the values `identity`,
    /// read back as `T`.
    pub fn find<T: KindRecord>(&self, identity: &[(&str, &str)]) -> Option<T> {
        debug_assert!(identity.iter().all(|(k, _)| T::KIND.identity.contains(k)), "{identity:?}");
        let matches = |r: &&Value| identity.iter().all(|(k, v)| r.get(*k).and_then(Value::as_str) == Some(*v));
        self.records(T::KIND.name).filter(matches).find_map(|r| typed::parse::<T>(r).ok())
    }

    /// Every analysis record read back with its kind, in file order (a
    /// record of an unknown kind keeps its raw object).
    pub fn typed_records(&self) -> Vec<Record> {
        self.analyses.iter().filter_map(Record::from_value).collect()
    }

    /// The first record of `test` whose field `key` is the string `value`.
    pub fn record_where<'a>(&'a self, test: &'a str, key: &str, value: &str) -> Option<&'a Value> {
        if key == "metric" {
            let i = self.index.first_by_metric.get(&(test.to_string(), value.to_string()))?;
            return self.analyses.get(*i);
        }
        self.records(test).find(|r| r.get(key).and_then(Value::as_str) == Some(value))
    }

    /// Every test kind present, in order of first appearance.
    pub fn tests_present(&self) -> Vec<String> {
        let mut kinds: Vec<String> = Vec::new();
        for r in &self.analyses {
            if let Some(t) = r.get("test").and_then(Value::as_str) {
                if !kinds.iter().any(|k| k == t) {
                    kinds.push(t.to_string());
                }
            }
        }
        kinds
    }

    /// Levels that appear in records (descriptives, interaction patterns) but
    /// were not analysed, e.g. a baseline run that is only described; in order
    /// of first appearance.
    pub fn extra_levels(&self) -> Vec<String> {
        // a factorial design describes its cells, and its marginal means name single levels
        if self.is_factorial() {
            return Vec::new();
        }
        // a set, not a search: a report may hold thousands of levels
        let mut seen: std::collections::HashSet<&str> = self.levels.iter().map(String::as_str).collect();
        let mut extra: Vec<String> = Vec::new();
        for r in &self.analyses {
            if let Some(l) = r.get("level").and_then(Value::as_str) {
                if !l.trim().is_empty() && seen.insert(l) {
                    extra.push(l.to_string());
                }
            }
        }
        extra
    }
}

/// The `factors` of `results.json`: absent for a one-factor design, else a list of
/// `{"name", "role": "within" | "between", "levels": [..]}` with at least two levels each.
fn factor_views(value: Option<&Value>) -> Result<Vec<FactorView>, String> {
    let Some(value) = value else { return Ok(Vec::new()) };
    let items = value.as_array().ok_or("field 'factors' is not a list")?;
    items
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let name = f.get("name").and_then(Value::as_str).ok_or(format!("factors[{i}] has no name"))?;
            let within = match f.get("role").and_then(Value::as_str) {
                Some("within") => true,
                Some("between") => false,
                _ => return Err(format!("factors[{i}] has no role \"within\" or \"between\"")),
            };
            let levels: Vec<String> = f
                .get("levels")
                .and_then(Value::as_array)
                .map(|l| l.iter().filter_map(Value::as_str).map(str::to_string).collect())
                .unwrap_or_default();
            if levels.len() < 2 {
                return Err(format!("factors[{i}] ({name}) has fewer than two levels"));
            }
            Ok(FactorView { name: name.to_string(), within, levels })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn minimal() -> Value {
        json!({"design": "within", "subject": "p", "factor": "f", "levels": ["a", "b"], "analyses": []})
    }

    #[test]
    fn minimal_results_parse() {
        let r = Results::from_value(Path::new("x"), &minimal()).unwrap();
        assert!(r.is_within());
        assert_eq!(r.levels, vec!["a", "b"]);
        assert!(r.notes.is_empty());
    }

    #[test]
    fn missing_or_wrong_fields_are_errors() {
        for key in ["design", "subject", "factor", "levels", "analyses"] {
            let mut v = minimal();
            v.as_object_mut().unwrap().remove(key);
            let e = Results::from_value(Path::new("x"), &v).unwrap_err().to_string();
            assert!(e.contains(key), "{e}");
        }
        let mut v = minimal();
        v["design"] = json!("mixed");
        assert!(Results::from_value(Path::new("x"), &v).is_err());
        let mut v = minimal();
        v["levels"] = json!(["a", "a"]);
        assert!(Results::from_value(Path::new("x"), &v).is_err());
        let mut v = minimal();
        v["analyses"] = json!([{"metric": "m"}]);
        assert!(Results::from_value(Path::new("x"), &v).is_err());
        assert!(Results::from_value(Path::new("x"), &json!([1, 2])).is_err());
    }

    #[test]
    fn extra_levels_and_kinds() {
        let mut v = minimal();
        v["analyses"] = json!([
            {"test": "descriptives", "level": "base"},
            {"test": "descriptives", "level": "a"},
            {"test": "tukey"},
        ]);
        let r = Results::from_value(Path::new("x"), &v).unwrap();
        assert_eq!(r.extra_levels(), vec!["base"]);
        assert_eq!(r.tests_present(), vec!["descriptives", "tukey"]);
    }
}
