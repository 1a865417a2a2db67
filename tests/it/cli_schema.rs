//! `study schema`: the JSON Schema of the study file validates every
//! shipped study and flags a misspelt key.
//!
//! The study files are converted from TOML to JSON and checked by the small
//! validator below, which implements exactly the subset of JSON Schema
//! 2020-12 that `study schema` emits (`$ref` into `$defs`, `type`,
//! `properties`, `required`, `additionalProperties`, `items`,
//! `prefixItems`, `minItems`/`maxItems`, `enum`, `const`, `anyOf`/`oneOf`/
//! `allOf`, `if`/`then`/`else`, `minimum`/`maximum`); a test fails if the
//! schema ever uses another keyword, so the check cannot silently skip one.

use std::path::Path;

use serde_json::Value;

use crate::common::{study_limited, Limits};

/// Keywords the validator checks, and the annotations it may ignore.
const CHECKED: &[&str] = &[
    "$ref",
    "type",
    "properties",
    "required",
    "additionalProperties",
    "items",
    "prefixItems",
    "minItems",
    "maxItems",
    "enum",
    "const",
    "anyOf",
    "oneOf",
    "allOf",
    "if",
    "then",
    "else",
    "minimum",
    "maximum",
    "$defs",
];
const ANNOTATIONS: &[&str] = &["$schema", "title", "description", "default", "format", "examples"];

fn schema() -> Value {
    let d = tempfile::tempdir().unwrap();
    let out = study_limited(&["schema"], Some(d.path()), Limits::seconds(60));
    assert_eq!(out.code(), Some(0), "{}", out.stderr());
    serde_json::from_str(&out.stdout()).expect("study schema prints JSON")
}

/// Every keyword used anywhere in `schema` (as a schema, not as a property name).
fn keywords(schema: &Value, out: &mut Vec<String>) {
    let Value::Object(map) = schema else { return };
    for (key, value) in map {
        out.push(key.clone());
        match key.as_str() {
            "properties" | "$defs" => {
                if let Value::Object(children) = value {
                    children.values().for_each(|c| keywords(c, out));
                }
            }
            "anyOf" | "oneOf" | "allOf" | "prefixItems" => {
                if let Value::Array(items) = value {
                    items.iter().for_each(|c| keywords(c, out));
                }
            }
            "items" | "additionalProperties" | "if" | "then" | "else" => keywords(value, out),
            _ => {}
        }
    }
}

/// The errors of `value` against `schema` (with `root` for `$ref`), each
/// naming the path of the offending value.
fn validate(root: &Value, schema: &Value, value: &Value, path: &str, errors: &mut Vec<String>) {
    let schema = match schema {
        Value::Bool(true) => return,
        Value::Bool(false) => {
            errors.push(format!("{path}: not allowed"));
            return;
        }
        Value::Object(map) => map,
        _ => panic!("a schema is an object or a boolean"),
    };
    if let Some(Value::String(r)) = schema.get("$ref") {
        let name = r.strip_prefix("#/$defs/").expect("refs point into $defs");
        validate(root, &root["$defs"][name], value, path, errors);
    }
    if let Some(t) = schema.get("type") {
        let types: Vec<&str> = match t {
            Value::String(s) => vec![s.as_str()],
            Value::Array(a) => a.iter().map(|v| v.as_str().unwrap()).collect(),
            _ => panic!("type"),
        };
        let ok = types.iter().any(|t| match *t {
            "object" => value.is_object(),
            "array" => value.is_array(),
            "string" => value.is_string(),
            "boolean" => value.is_boolean(),
            "null" => value.is_null(),
            "number" => value.is_number(),
            "integer" => value.is_i64() || value.is_u64(),
            other => panic!("unknown type {other}"),
        });
        if !ok {
            errors.push(format!("{path}: expected {types:?}, got {value}"));
            return;
        }
    }
    if let Some(e) = schema.get("enum") {
        if !e.as_array().unwrap().contains(value) {
            errors.push(format!("{path}: {value} is not one of {e}"));
        }
    }
    if let Some(c) = schema.get("const") {
        if c != value {
            errors.push(format!("{path}: {value} is not {c}"));
        }
    }
    if let (Some(min), Some(x)) = (schema.get("minimum").and_then(Value::as_f64), value.as_f64()) {
        if x < min {
            errors.push(format!("{path}: {x} < {min}"));
        }
    }
    if let (Some(max), Some(x)) = (schema.get("maximum").and_then(Value::as_f64), value.as_f64()) {
        if x > max {
            errors.push(format!("{path}: {x} > {max}"));
        }
    }
    if let Value::Object(object) = value {
        let properties = schema.get("properties").and_then(Value::as_object);
        if let Some(Value::Array(required)) = schema.get("required") {
            for r in required {
                if !object.contains_key(r.as_str().unwrap()) {
                    errors.push(format!("{path}: missing `{}`", r.as_str().unwrap()));
                }
            }
        }
        for (key, child) in object {
            let at = format!("{path}.{key}");
            match properties.and_then(|p| p.get(key)) {
                Some(s) => validate(root, s, child, &at, errors),
                None => match schema.get("additionalProperties") {
                    Some(Value::Bool(false)) => errors.push(format!("{at}: unknown key")),
                    Some(s) => validate(root, s, child, &at, errors),
                    None => {}
                },
            }
        }
    }
    if let Value::Array(items) = value {
        let prefix = schema.get("prefixItems").and_then(Value::as_array);
        for (i, item) in items.iter().enumerate() {
            let at = format!("{path}[{i}]");
            match prefix.and_then(|p| p.get(i)) {
                Some(s) => validate(root, s, item, &at, errors),
                None => {
                    if let Some(s) = schema.get("items") {
                        validate(root, s, item, &at, errors);
                    }
                }
            }
        }
        if let Some(min) = schema.get("minItems").and_then(Value::as_u64) {
            if (items.len() as u64) < min {
                errors.push(format!("{path}: fewer than {min} items"));
            }
        }
        if let Some(max) = schema.get("maxItems").and_then(Value::as_u64) {
            if items.len() as u64 > max {
                errors.push(format!("{path}: more than {max} items"));
            }
        }
    }
    let passes = |s: &Value| {
        let mut e = Vec::new();
        validate(root, s, value, path, &mut e);
        e.is_empty()
    };
    if let Some(Value::Array(all)) = schema.get("allOf") {
        all.iter().for_each(|s| validate(root, s, value, path, errors));
    }
    if let Some(Value::Array(any)) = schema.get("anyOf") {
        if !any.iter().any(passes) {
            errors.push(format!("{path}: matches none of anyOf"));
        }
    }
    if let Some(Value::Array(one)) = schema.get("oneOf") {
        if one.iter().filter(|s| passes(s)).count() != 1 {
            errors.push(format!("{path}: does not match exactly one of oneOf"));
        }
    }
    if let Some(condition) = schema.get("if") {
        let branch = if passes(condition) { schema.get("then") } else { schema.get("else") };
        if let Some(s) = branch {
            validate(root, s, value, path, errors);
        }
    }
}

fn toml_to_json(text: &str) -> Value {
    let value: toml::Value = toml::from_str(text).expect("the study file is TOML");
    serde_json::to_value(value).expect("TOML converts to JSON")
}

fn errors_of(schema: &Value, text: &str) -> Vec<String> {
    let mut errors = Vec::new();
    validate(schema, schema, &toml_to_json(text), "", &mut errors);
    errors
}

#[test]
fn the_schema_uses_only_the_keywords_the_validator_checks() {
    let schema = schema();
    assert_eq!(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
    let mut used = Vec::new();
    keywords(&schema, &mut used);
    for k in &used {
        assert!(CHECKED.contains(&k.as_str()) || ANNOTATIONS.contains(&k.as_str()), "unchecked keyword {k}");
    }
    // Every model's table is in it, by the model's own derivation.
    for model in ["handover", "transparency"] {
        assert!(schema["properties"][model].is_object(), "{model}");
    }
    assert_eq!(schema["additionalProperties"], false);
}

#[test]
fn every_shipped_study_validates_against_the_schema() {
    let schema = schema();
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut checked = 0;
    let sub_studies = std::fs::read_dir(studies.join("emotion")).unwrap();
    for entry in std::fs::read_dir(&studies).unwrap().chain(sub_studies) {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let errors = errors_of(&schema, &std::fs::read_to_string(&path).unwrap());
            assert!(errors.is_empty(), "{}: {errors:#?}", path.display());
            checked += 1;
        }
    }
    assert!(checked >= 2, "the shipped studies were found");
}

#[test]
fn a_misspelt_key_a_wrong_type_and_a_wrong_model_are_flagged() {
    let schema = schema();
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml")).unwrap();
    assert!(text.contains("\nepisodes = "), "the study sets its episodes");
    let misspelt = text.replacen("\nepisodes = ", "\nepisode = ", 1);
    let errors = errors_of(&schema, &misspelt);
    assert!(errors.iter().any(|e| e == ".study.episode: unknown key"), "{errors:#?}");
    assert!(errors.iter().any(|e| e == ".study: missing `episodes`"), "{errors:#?}");
    let wrong_type = text.replacen("\nepisodes = ", "\nepisodes = \"eleven\" #", 1);
    assert!(errors_of(&schema, &wrong_type).iter().any(|e| e.starts_with(".study.episodes: expected")));
    let other_model = text.replacen("model = \"handover\"", "model = \"handovr\"", 1);
    assert!(errors_of(&schema, &other_model).iter().any(|e| e.starts_with(".study.model:")));
    let unknown_table = format!("{text}\n[handovr]\nx = 1\n");
    assert!(errors_of(&schema, &unknown_table).iter().any(|e| e == ".handovr: unknown key"));
    // A profile holds tables of the file; a key that is not one is flagged.
    let profile = format!("{text}\n[profile.quick.study]\nn = 4\n");
    assert!(errors_of(&schema, &profile).is_empty());
    let bad_profile = format!("{text}\n[profile.quick.stdy]\nn = 4\n");
    assert!(errors_of(&schema, &bad_profile).iter().any(|e| e == ".profile.quick.stdy: unknown key"));
}

#[test]
fn a_file_that_extends_another_may_hold_part_of_each_table_but_no_misspelt_key() {
    let schema = schema();
    let part = "extends = \"../emotion.toml\"\n[study]\nname = \"x\"\n[emotion.protocol]\nsteps = 10\n";
    assert_eq!(errors_of(&schema, part), Vec::<String>::new());
    let misspelt = part.replace("steps = 10", "stepz = 10");
    assert!(errors_of(&schema, &misspelt).iter().any(|e| e == ".emotion.protocol.stepz: unknown key"));
    let wrong_type = part.replace("steps = 10", "steps = \"ten\"");
    assert!(errors_of(&schema, &wrong_type).iter().any(|e| e.starts_with(".emotion.protocol.steps: expected")));
    assert!(errors_of(&schema, "extends = 3\n").iter().any(|e| e.starts_with(".extends: expected")));
    // Without `extends` the same part is not a study file.
    let alone = part.replacen("extends = \"../emotion.toml\"\n", "", 1);
    assert!(errors_of(&schema, &alone).iter().any(|e| e == ": missing `analysis`"), "{:?}", errors_of(&schema, &alone));
}
