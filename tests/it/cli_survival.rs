//! Times to an event and binary outcomes end to end: `study analyze
//! --survival TIME:EVENT --binary COL,…` on the Veterans' Administration lung
//! cancer trial (survival::veteran, written to
//! tests/fixtures/survival/veteran.csv by tests/reference/survival.R with R's
//! survfit / survdiff / fisher.test / chisq.test values in
//! tests/fixtures/survival.json), with two groups (the arm) and three (a band
//! of the Karnofsky score); the tables and the Kaplan–Meier figure; bad input;
//! and a study file asking for them through `study run` and `study check`.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common::{self, study};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/survival/veteran.csv")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what}: {}", String::from_utf8_lossy(&o.stderr));
}

fn fails(o: &Output, what: &str, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{what}: should fail");
    assert!(err.contains(needle), "{what}: {err}");
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

use crate::common::records_of as records;

/// `got` against R's `want`: relative 1e-10 (1e-8 for a p-value), nulls alike.
#[track_caller]
fn close(got: &Value, want: &Value, p: bool, ctx: &str) {
    match (got.as_f64(), want.as_f64()) {
        (None, None) => {}
        (Some(g), Some(w)) => {
            let tol = if p { 1e-8 } else { 1e-10 };
            let ok = common::rel_err(g, w) <= tol || (p && w < 1e-4 && (g - w).abs() <= 1e-12) || g == w;
            assert!(ok, "{ctx}: got {g:e}, want {w:e}");
        }
        _ => panic!("{ctx}: got {got}, want {want}"),
    }
}

#[track_caller]
fn arrays(got: &Value, want: &Value, ctx: &str) {
    let (g, w) = (got.as_array().unwrap(), want.as_array().unwrap());
    assert_eq!(g.len(), w.len(), "{ctx}: length");
    for (i, (a, b)) in g.iter().zip(w).enumerate() {
        close(a, b, false, &format!("{ctx}[{i}]"));
    }
}

/// Runs `study analyze` on the veteran data grouped by `factor`.
fn analyze(factor: &str, out: &Path) -> Value {
    let o = study(&[
        "analyze",
        s(&data()),
        "--subject",
        "participant",
        "--design",
        "between",
        "--factor",
        factor,
        "--survival",
        "time:status",
        "--binary",
        "prior,long",
        "--out",
        s(out),
        "--quiet",
    ]);
    ok(&o, "study analyze");
    results(out)
}

/// Every record of the run against R's values for `factor`.
fn agrees_with_r(res: &Value, factor: &str) {
    let f = common::fixture_json("survival.json");
    let want = &f["cli"][factor];
    let levels: Vec<&str> = want["levels"].as_array().unwrap().iter().map(|l| l.as_str().unwrap()).collect();
    assert_eq!(res["levels"], want["levels"]);
    let km = records(res, "kaplan_meier");
    assert_eq!(km.len(), levels.len());
    for (got, w) in km.iter().zip(want["kaplan_meier"].as_array().unwrap()) {
        let ctx = format!("KM {factor} {}", w["group"]);
        assert_eq!(got["level"], w["group"]);
        assert_eq!(
            (got["metric"].as_str(), got["event"].as_str(), got["effect"].as_str()),
            (Some("time"), Some("status"), Some(factor))
        );
        for field in ["time", "n_risk", "events", "censored", "survival", "se", "ci_low", "ci_high"] {
            arrays(&got[field], &w[field], &format!("{ctx} {field}"));
        }
        for field in ["median", "median_ci_low", "median_ci_high"] {
            close(&got[field], &w[field], false, &format!("{ctx} {field}"));
        }
    }
    let lr = records(res, "logrank");
    assert_eq!(lr.len(), 1);
    let (got, w) = (lr[0], &want["logrank"]);
    arrays(&got["observed"], &w["observed"], "observed");
    arrays(&got["expected"], &w["expected"], "expected");
    close(&got["chi2"], &w["chi2"], false, "chi2");
    close(&got["df"], &w["df"], false, "df");
    close(&got["p"], &w["p"], true, "p");
    assert_eq!(got["groups"], want["levels"]);
    for b in want["binary"].as_array().unwrap() {
        let metric = b["metric"].as_str().unwrap();
        let chi: Vec<&Value> = records(res, "chi_square").into_iter().filter(|r| r["metric"] == metric).collect();
        assert_eq!(chi.len(), 1, "{metric}");
        close(&chi[0]["chi2"], &b["chi"]["chi2"], false, &format!("{metric} chi2"));
        close(&chi[0]["p"], &b["chi"]["p"], true, &format!("{metric} chi p"));
        let expected: Vec<Value> =
            chi[0]["expected"].as_array().unwrap().iter().flat_map(|r| r.as_array().unwrap().clone()).collect();
        arrays(&Value::Array(expected), &b["chi"]["expected"], &format!("{metric} expected"));
        let fisher: Vec<&Value> = records(res, "fisher_exact").into_iter().filter(|r| r["metric"] == metric).collect();
        match b.get("fisher") {
            Some(w) => {
                assert_eq!(fisher.len(), 1);
                let g = fisher[0];
                assert_eq!(g["table"], w["table"]);
                close(&g["p"], &w["p"], true, &format!("{metric} Fisher p"));
                close(&g["p_less"], &w["p_less"], true, &format!("{metric} Fisher p less"));
                close(&g["p_greater"], &w["p_greater"], true, &format!("{metric} Fisher p greater"));
                close(&g["odds_ratio"], &w["odds_ratio"], false, &format!("{metric} OR"));
                close(&g["ci_low"], &w["ci"][0], false, &format!("{metric} OR low"));
                close(&g["ci_high"], &w["ci"][1], false, &format!("{metric} OR high"));
            }
            None => assert!(fisher.is_empty(), "no Fisher test for more than two groups"),
        }
    }
}

#[test]
fn two_groups_match_r_with_tables_and_the_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("arm");
    let res = analyze("arm", &out);
    agrees_with_r(&res, "arm");
    for table in ["kaplan_meier.csv", "km_medians.csv", "logrank.csv", "binary_tests.csv"] {
        assert!(out.join("tables").join(table).is_file(), "{table}");
    }
    let medians = std::fs::read_to_string(out.join("tables/km_medians.csv")).unwrap();
    assert!(medians.contains("time,status,arm,standard,69,64,103.0,59.0,132.0,0.95"), "{medians}");
    let png = common::decode(&out.join("figures/km_time_arm.png"));
    assert!(png.distinct_colours() > 20 && png.ink_share() > 0.02);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "Log-rank tests of equal survival",
        "χ²(1) = 0.01, p = .928",
        "OR = 1.13 [0.51, 2.52]",
        "biased toward no difference",
        "km_time_arm.png",
    ] {
        assert!(report.contains(needle), "report lacks {needle}");
    }
    // `study report` renders the same report again from the folder
    let again = tmp.path().join("again");
    std::fs::create_dir_all(&again).unwrap();
    let before = std::fs::read(out.join("report.md")).unwrap();
    ok(&study(&["report", s(&out), "--quiet"]), "study report");
    assert_eq!(std::fs::read(out.join("report.md")).unwrap(), before, "the report renders identically");
}

#[test]
fn three_groups_match_r_and_have_no_fisher_test() {
    let tmp = tempfile::tempdir().unwrap();
    let res = analyze("band", &tmp.path().join("band"));
    agrees_with_r(&res, "band");
    assert_eq!(records(&res, "logrank")[0]["df"], 2.0);
}

#[test]
fn runs_are_byte_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    analyze("arm", &a);
    analyze("arm", &b);
    for f in ["results.json", "report.md", "tables/kaplan_meier.csv", "figures/km_time_arm.png"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f}");
    }
}

/// The veteran data with `edit` applied to the first data row.
fn edited(dir: &Path, edit: impl Fn(&str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(data()).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[1] = edit(&lines[1]);
    let path = dir.join("bad.csv");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

#[test]
fn bad_input_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let run = |data: &Path, extra: &[&str]| {
        let mut args = vec!["analyze", s(data), "--subject", "participant", "--factor", "arm", "--out", s(&out)];
        args.extend(extra);
        study(&args)
    };
    let between = ["--design", "between"];
    let negative = edited(tmp.path(), |l| l.replacen(",72,", ",-72,", 1));
    fails(
        &run(&negative, &[&between[..], &["--survival", "time:status"]].concat()),
        "negative time",
        "row 1 (line 2), column 'time': value -72 a time must be ≥ 0",
    );
    let two = edited(tmp.path(), |l| l.replacen(",72,1,", ",72,2,", 1));
    fails(
        &run(&two, &[&between[..], &["--survival", "time:status"]].concat()),
        "event 2",
        "column 'status': value 2 must be 0 or 1",
    );
    fails(
        &run(&data(), &[&between[..], &["--binary", "time"]].concat()),
        "non-binary",
        "column 'time': value 72 must be 0 or 1",
    );
    fails(
        &run(&data(), &[&between[..], &["--survival", "time"]].concat()),
        "no event column",
        "--survival: expected TIME:EVENT",
    );
    fails(&run(&data(), &[&between[..], &["--survival", "tim:status"]].concat()), "unknown column", "tim");
    fails(
        &run(&data(), &["--design", "within", "--survival", "time:status"]),
        "within",
        "--survival: times to an event are compared between groups",
    );
    fails(
        &study(&["analyze", s(&data()), "--survival", "time:status"]),
        "no factor",
        "--survival and --binary compare the groups of one between factor",
    );
}

/// The shipped transparency study with survival and binary outcomes added to
/// its `[analysis]` (`extra` after `conf_level`).
fn transparency_with(dir: &Path, extra: &str) -> PathBuf {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/transparency.toml")).unwrap();
    let from = "conf_level = 0.95\n";
    assert!(text.contains(from));
    let path = dir.join("transparency.toml");
    std::fs::write(&path, text.replacen(from, &format!("{from}{extra}\n"), 1)).unwrap();
    path
}

#[test]
fn a_study_file_asks_for_them_and_check_keeps_them() {
    let tmp = tempfile::tempdir().unwrap();
    let file = transparency_with(
        tmp.path(),
        "survival = [{ time = \"attempts_to_solve\", event = \"switched_strategy\" }]\nbinary = [\"switched_strategy\", \"understood_next_move\"]",
    );
    let run = tmp.path().join("run");
    ok(&study(&["run", s(&file), "--n", "16", "--quiet", "--out", s(&run)]), "study run");
    let res = results(&run);
    assert_eq!(records(&res, "kaplan_meier").len(), 2);
    assert_eq!(records(&res, "logrank").len(), 1);
    assert_eq!(records(&res, "fisher_exact").len(), 2);
    assert_eq!(records(&res, "chi_square").len(), 2);
    assert!(run.join("figures/km_attempts_to_solve_condition.png").is_file());
    // every record has its own `study check` key
    let keys: Vec<String> = res["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| study::check::key::record_key(r.as_object().unwrap(), false))
        .collect();
    let mut unique = keys.clone();
    unique.sort();
    unique.dedup();
    assert_eq!(unique.len(), keys.len());
    assert!(keys.contains(&"kaplan_meier[attempts_to_solve; condition: C1]".to_string()), "{keys:?}");
    assert!(keys.contains(&"fisher_exact[switched_strategy; condition: C1 − C2]".to_string()), "{keys:?}");
    let baseline = tmp.path().join("b.json");
    ok(&study(&["check", s(&file), "--run", s(&run), "--baseline", s(&baseline), "--update"]), "check --update");
    let check = study(&["check", s(&file), "--run", s(&run), "--baseline", s(&baseline)]);
    ok(&check, "check");

    let bad =
        transparency_with(tmp.path(), "survival = [{ time = \"attempts_to_solv\", event = \"switched_strategy\" }]");
    let o = study(&["validate", s(&bad)]);
    fails(&o, "unknown time column", "analysis.survival[0].time");
    fails(&o, "did you mean", "did you mean \"attempts_to_solve\"");
}
