//! Per-level correlations of a within design (`--per-level`): Pearson's r of
//! the `--correlate` pair within each level, one row per participant, as R's
//! `cor.test` on the level's rows (tests/reference/level_correlations.R on
//! afex's stroop means; tests/fixtures/level_correlations.json), beside the
//! repeated-measures correlation (the default) and the pooled r, each
//! labelled as what it is; Holm- and Bonferroni-adjustable over the levels.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common::{self, rel_err, study};

fn stroop() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/realdata/stroop_means.csv").display().to_string()
}

const DESIGN: [&str; 10] =
    ["--design", "within", "--subject", "pno", "--factor", "congruency", "--metrics", "rt", "--correlate", "rt,acc"];

fn run(extra: &[&str]) -> (Output, PathBuf, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let (data, out_text) = (stroop(), out.display().to_string());
    let mut args: Vec<&str> = vec!["analyze", &data];
    args.extend(DESIGN);
    args.extend_from_slice(extra);
    args.extend(["--out", &out_text, "--no-figures"]);
    (study(&args), out, tmp)
}

fn records(dir: &Path, test: &str) -> Vec<Value> {
    let v: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    v["analyses"].as_array().unwrap().iter().filter(|r| r["test"] == test).cloned().collect()
}

fn close(got: &Value, want: &Value, rel: f64, what: &str) {
    let (g, w) = (got.as_f64().unwrap_or(f64::NAN), want.as_f64().unwrap());
    assert!(rel_err(g, w) <= rel, "{what}: {g} vs R's {w}");
}

#[test]
fn per_level_correlations_match_cor_test_and_are_labelled() {
    let want = common::fixture_json("level_correlations.json");
    let (o, out, _tmp) = run(&["--per-level", "--correlation-adjust", "holm"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let levels = records(&out, "pearson_level");
    assert_eq!(levels.len(), 2, "one record per level");
    for (record, level) in levels.iter().zip(["congruent", "incongruent"]) {
        let w = &want[level];
        assert_eq!(record["level"], level);
        assert_eq!((record["x"].as_str(), record["y"].as_str()), (Some("rt"), Some("acc")));
        assert_eq!(record["n"], w["n"], "n = participants at the level");
        for key in ["r", "t", "df", "p", "ci_low", "ci_high"] {
            close(&record[key], &w[key], 1e-9, &format!("{level} {key}"));
        }
        close(&record["p_adj"], &w["p_holm"], 1e-9, &format!("{level} Holm p"));
        assert_eq!(record["adjust"], "holm");
    }
    // the default and the pooled correlation stay, each labelled
    assert_eq!(records(&out, "rm_corr").len(), 1);
    assert_eq!(records(&out, "pearson").len(), 1);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Per-level correlations: Pearson's r within each level of congruency"), "{report}");
    assert!(report.contains("Repeated-measures correlations") && report.contains("over participant × level rows"));
    assert!(report.contains("p (Holm)"), "{report}");

    let (o, out, _tmp) = run(&["--per-level", "--correlation-adjust", "bonferroni", "--conf-level", "0.9"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let levels = records(&out, "pearson_level");
    for (record, level) in levels.iter().zip(["congruent", "incongruent"]) {
        close(&record["p_adj"], &want[level]["p_bonferroni"], 1e-9, &format!("{level} Bonferroni p"));
    }
    close(&levels[0]["ci_low"], &want["conf90"]["ci_low"], 1e-9, "90 % lower limit");
    close(&levels[0]["ci_high"], &want["conf90"]["ci_high"], 1e-9, "90 % upper limit");
}

#[test]
fn per_level_correlations_are_asked_for_and_need_a_within_factor() {
    // not asked: no per-level records (the study files' outputs are unchanged)
    let (o, out, _tmp) = run(&[]);
    assert!(o.status.success());
    assert!(records(&out, "pearson_level").is_empty());
    let (o, _out, _tmp) = run(&["--per-level"]);
    assert!(o.status.success());
    assert!(records(&_out, "pearson_level").iter().all(|r| r.get("p_adj").is_none()), "no adjustment unless asked");

    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r").display().to_string();
    let data = stroop();
    let between = study(&[
        "analyze",
        &data,
        "--design",
        "between",
        "--subject",
        "pno",
        "--factor",
        "congruency",
        "--metrics",
        "rt",
        "--correlate",
        "rt,acc",
        "--per-level",
        "--out",
        &out,
    ]);
    assert!(!between.status.success());
    assert!(String::from_utf8_lossy(&between.stderr)
        .contains("--per-level correlates the --correlate pair within each level of a within factor"));
    let alone = study(&["analyze", &data, "--correlate", "rt,acc", "--per-level", "--out", &out]);
    assert!(!alone.status.success());
    assert!(String::from_utf8_lossy(&alone.stderr).contains("--per-level"));
}
