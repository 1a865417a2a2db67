//! McNemar's test and Cochran's Q of binary within metrics: the kernel
//! against R's `mcnemar.test` (with and without the continuity correction)
//! and `binom.test` (the exact form), and `study analyze --nonparametric` on
//! binary CLI data against R (tests/reference/mcnemar.R): the exact p below
//! 25 discordant pairs, the χ² one from 25 on, Cochran's Q for three levels,
//! and no binary test for a metric that is not 0/1.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common;
use common::{analyze_args, study};
use study::stats::nonparametric::cochran::{mcnemar, mcnemar_exact_p};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn close(got: f64, want: &Value, tol: f64, what: &str) {
    let want = want.as_f64().unwrap_or_else(|| panic!("{what}: {want}"));
    assert!((got - want).abs() <= tol * want.abs().max(1e-12), "{what}: got {got}, R gives {want}");
}

#[test]
fn mcnemar_matches_mcnemar_test_and_binom_test() {
    let fx: Value = serde_json::from_str(&std::fs::read_to_string(fixture("mcnemar.json")).unwrap()).unwrap();
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for c in cases {
        let (b, cc) = (c["b"].as_u64().unwrap(), c["c"].as_u64().unwrap());
        let what = format!("b = {b}, c = {cc}");
        let corrected = mcnemar(b, cc, true).unwrap();
        close(corrected.statistic, &c["chi2"], 1e-10, &format!("{what} χ²"));
        close(corrected.p, &c["p_chi2"], 1e-8, &format!("{what} p"));
        let plain = mcnemar(b, cc, false).unwrap();
        close(plain.statistic, &c["chi2_uncorrected"], 1e-10, &format!("{what} χ² uncorrected"));
        close(plain.p, &c["p_uncorrected"], 1e-8, &format!("{what} p uncorrected"));
        close(mcnemar_exact_p(b, cc).unwrap(), &c["p_exact"], 1e-8, &format!("{what} exact p"));
    }
}

fn analyze(data: &str, levels: &str, metrics: &str, out: &Path) -> Value {
    let path = fixture(&format!("cli/{data}"));
    let mut args = analyze_args(path.to_str().unwrap(), "within", "participant", "trial", metrics);
    args.extend(["--levels", levels, "--nonparametric", "--quiet", "--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert!(o.status.success(), "study analyze {data}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

use crate::common::records_of as records;

#[test]
fn binary_within_metrics_get_mcnemar_or_cochran_as_r_computes_them() {
    let want: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(fixture("cli/binary_expected.json")).unwrap()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let two = analyze("binary2.csv", "before,after", "success,kept", &tmp.path().join("two"));
    let three = analyze("binary3.csv", "t1,t2,t3", "success", &tmp.path().join("three"));
    for w in &want {
        let res = if w["test"] == "cochran_q" { &three } else { &two };
        let got = records(res, w["test"].as_str().unwrap());
        let got = got.iter().find(|r| r["metric"] == w["metric"]).unwrap_or_else(|| panic!("no record like {w}"));
        for (field, value) in w.as_object().unwrap() {
            match value {
                Value::Number(_) => {
                    let tol = if field.starts_with('p') { 1e-8 } else { 1e-10 };
                    close(got[field].as_f64().unwrap(), value, tol, &format!("{}.{field}", w["metric"]))
                }
                _ => assert_eq!(&got[field], value, "{}.{field}", w["metric"]),
            }
        }
    }
    // 25 discordant pairs take the χ² p, 7 the exact one
    let methods: Vec<&str> = records(&two, "mcnemar").iter().map(|r| r["method"].as_str().unwrap()).collect();
    assert_eq!(methods, ["approx", "exact"]);
    assert!(records(&three, "mcnemar").is_empty() && records(&two, "cochran_q").is_empty());
    let md = std::fs::read_to_string(tmp.path().join("two/report.md")).unwrap();
    assert!(
        md.contains("McNemar's test of each binary (0/1) metric") && md.contains("χ²(1) = 7.84, p = .005, OR = 0.25"),
        "{md}"
    );
}

#[test]
fn a_metric_that_is_not_binary_has_no_binary_test() {
    let tmp = tempfile::tempdir().unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli/within.csv");
    let out = tmp.path().join("w");
    let mut args = analyze_args(path.to_str().unwrap(), "within", "participant", "personality", "score");
    args.extend(["--nonparametric", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(study(&args).status.success());
    let res: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert!(records(&res, "cochran_q").is_empty() && records(&res, "mcnemar").is_empty());
    assert!(!res["notes"].to_string().contains("Cochran"), "no note for a continuous metric");
}
