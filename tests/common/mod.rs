//! Helpers shared by the reference tests: reading the JSON fixtures that the
//! scripts in `tests/reference/` write, and comparing numbers.
#![allow(dead_code)]

use serde_json::Value;

/// The parsed fixture `tests/fixtures/NAME`.
pub fn fixture_json(name: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("parse {}: {e}", path.display()))
}

/// A JSON array of numbers.
pub fn vec_f64(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// The number at `key`.
pub fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("missing number {key}"))
}

/// Relative error of `actual` against `expected` (absolute when expected is 0).
pub fn rel_err(actual: f64, expected: f64) -> f64 {
    if expected == 0.0 {
        actual.abs()
    } else {
        (actual - expected).abs() / expected.abs()
    }
}
