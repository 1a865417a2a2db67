//! `study analyze` driven as a user runs it: the binary on CSV files, its exit
//! code, its output and the report it writes. Expected values come from R
//! (tests/reference/cli_examples.R: afex, emmeans, psych, stats).

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common;
use common::{analyze_args, study};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli").join(name)
}

fn expected(name: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(fixture(name)).unwrap()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

/// The records of `test` (and, if given, of `metric`) in results.json.
fn records<'a>(results: &'a Value, test: &str, metric: Option<&str>) -> Vec<&'a Value> {
    results["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["test"] == test && metric.is_none_or(|m| r["metric"] == m))
        .collect()
}

fn close(got: &Value, want: &Value, rel: f64, what: &str) {
    let (g, w) = (got.as_f64().unwrap_or_else(|| panic!("{what}: {got} is not a number")), want.as_f64().unwrap());
    assert!((g - w).abs() <= rel * w.abs().max(1e-300), "{what}: got {g}, R gives {w}");
}

fn within_args(out: &str) -> Vec<&str> {
    vec![
        "--design",
        "within",
        "--subject",
        "participant",
        "--factor",
        "personality",
        "--metrics",
        "score,second",
        "--out",
        out,
    ]
}

#[test]
fn within_design_matches_afex_and_emmeans() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let data = fixture("within.csv");
    let mut args = vec!["analyze", data.to_str().unwrap()];
    args.extend(within_args(out.to_str().unwrap()));
    args.extend(["--correlate", "score,second"]);
    let o = study(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("df (GG)") && stdout.contains("score") && stdout.contains("second"), "{stdout}");
    assert!(
        stdout.contains("listwise deletion") && stdout.contains("P07"),
        "the deleted participant is reported: {stdout}"
    );

    let res = results(&out);
    assert_eq!(res["n_subjects"], 12);
    let want = expected("within_expected.json");
    for metric in ["score", "second"] {
        let rm = records(&res, "rm_anova", Some(metric));
        assert_eq!(rm.len(), 1);
        let w = &want[metric];
        for field in ["F", "p", "mauchly_w", "mauchly_p", "eps_gg", "p_gg", "mse"] {
            close(&rm[0][field], &w[field], 1e-9, &format!("{metric} {field}"));
        }
        let tukey = records(&res, "tukey", Some(metric));
        assert_eq!(tukey.len(), 6);
        for (i, pair) in tukey.iter().enumerate() {
            close(&pair["diff"], &w["tukey_diff"][i], 1e-9, &format!("{metric} tukey diff {i}"));
            // R's ptukey is accurate to about 1e-9 at these df.
            let (g, r) = (pair["p_adj"].as_f64().unwrap(), w["tukey_p"][i].as_f64().unwrap());
            assert!((g - r).abs() < 1e-7, "{metric} tukey p {i}: {g} vs R {r}");
        }
    }
    assert_eq!(records(&res, "correlation_matrix", None).len(), 1);
    close(&records(&res, "pearson", None)[0]["r"], &want["correlate"]["r"], 1e-10, "pearson r");
    close(&records(&res, "pearson", None)[0]["p"], &want["correlate"]["p"], 1e-8, "pearson p");
    for table in ["table3.csv", "tukey.csv", "descriptives.csv", "correlations.csv", "rm_anova.csv"] {
        assert!(out.join("tables").join(table).is_file(), "{table} written");
    }
    let table3 = std::fs::read_to_string(out.join("tables/table3.csv")).unwrap();
    assert!(table3.starts_with("metric,df_gg,"), "{table3}");
}

#[test]
fn two_groups_give_welch_and_student_t_and_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let data = fixture("between2.csv");
    let mut args = analyze_args(data.to_str().unwrap(), "between", "participant", "condition", "meets");
    args.extend(["--items", "ec1,ec2,ec3,ec4,ec5", "--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let res = results(&out);
    let want = expected("between2_expected.json");
    let welch = records(&res, "welch_t", Some("meets"));
    for field in ["t", "df", "ci_low", "ci_high"] {
        close(&welch[0][field], &want["welch"][field], 1e-10, &format!("welch {field}"));
    }
    close(&welch[0]["p"], &want["welch"]["p"], 1e-8, "welch p");
    assert_eq!(welch[0]["a"], "C1");
    let student = records(&res, "student_t", Some("meets"));
    close(&student[0]["t"], &want["student"]["t"], 1e-10, "student t");
    close(&student[0]["p"], &want["student"]["p"], 1e-8, "student p");
    let alpha = records(&res, "cronbach_alpha", None);
    close(&alpha[0]["alpha"], &want["alpha"]["alpha"], 1e-10, "alpha");
    close(&alpha[0]["alpha_std"], &want["alpha"]["alpha_std"], 1e-10, "alpha_std");
    assert!(String::from_utf8_lossy(&o.stdout).contains("t("), "APA string printed");
}

#[test]
fn three_groups_give_anova_welch_anova_and_tukey_hsd() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let data = fixture("between3.csv");
    let mut args = analyze_args(data.to_str().unwrap(), "between", "id", "group", "y");
    args.extend(["--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let res = results(&out);
    let want = expected("between3_expected.json");
    close(&records(&res, "anova", None)[0]["F"], &want["anova"]["F"], 1e-10, "F");
    close(&records(&res, "anova", None)[0]["p"], &want["anova"]["p"], 1e-8, "p");
    close(&records(&res, "welch_anova", None)[0]["F"], &want["welch_anova"]["F"], 1e-10, "Welch F");
    close(&records(&res, "welch_anova", None)[0]["df2"], &want["welch_anova"]["df2"], 1e-10, "Welch df2");
    close(&records(&res, "welch_anova", None)[0]["p"], &want["welch_anova"]["p"], 1e-8, "Welch p");
    let tukey = records(&res, "tukey", None);
    assert_eq!(tukey.len(), 3);
    // R's TukeyHSD orders pairs mid-low, high-low, high-mid with diff = later − earlier;
    // study reports (low, mid), (low, high), (mid, high) with diff = a − b.
    for (i, pair) in tukey.iter().enumerate() {
        let r_diff = -want["tukey_diff"][i].as_f64().unwrap();
        assert!((pair["diff"].as_f64().unwrap() - r_diff).abs() < 1e-10 * r_diff.abs());
        let (g, r) = (pair["p_adj"].as_f64().unwrap(), want["tukey_p"][i].as_f64().unwrap());
        assert!((g - r).abs() < 1e-7, "tukey p {i}: {g} vs R {r}");
    }
}

/// Writes `text` as a CSV in `dir` and runs a within analysis on it.
fn analyze_text(dir: &Path, text: &str, metrics: &str) -> Output {
    let data = dir.join("data.csv");
    std::fs::write(&data, text).unwrap();
    let out = dir.join("out");
    let mut args = analyze_args(data.to_str().unwrap(), "within", "s", "f", metrics);
    args.extend(["--out", out.to_str().unwrap()]);
    study(&args)
}

fn assert_fails_with(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "exit code 2; stderr: {}", stderr(o));
    let e = stderr(o);
    for needle in needles {
        assert!(e.contains(needle), "message names {needle:?}: {e}");
    }
    assert!(!e.contains("panicked"), "no panic: {e}");
}

const GOOD: &str = "s,f,y\n1,a,1\n1,b,2.5\n2,a,2\n2,b,2\n3,a,3\n3,b,5\n";

#[test]
fn bad_inputs_get_clear_messages_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    assert_fails_with(&analyze_text(d, GOOD, "z"), &["no column 'z'", "s, f, y"]);
    assert_fails_with(
        &analyze_text(d, "s,f,y\n1,a,1\n1,b,x2\n2,a,2\n2,b,3\n", "y"),
        &["row 2 (line 3)", "column 'y'", "'x2' is not a number"],
    );
    // a missing cell leaves its participant out; too few left is an error naming them
    for cell in ["", "NA"] {
        let text = format!("s,f,y\n1,a,1\n1,b,{cell}\n2,a,2\n2,b,3\n");
        assert_fails_with(&analyze_text(d, &text, "y"), &["listwise deletion", "'1' (y at 'b')", "only 1 participant"]);
    }
    assert_fails_with(&analyze_text(d, "s,f,y\n1,a,1\n1,b,3,5\n", "y"), &["cannot read as CSV"]);
    assert_fails_with(&analyze_text(d, "s,f,y\n1,a,1\n2,a,2\n", "y"), &["only one level"]);
    assert_fails_with(
        &analyze_text(d, "s,f,y\n1,a,1\n1,a,2\n1,b,2\n", "y"),
        &["participant '1' at level 'a' appears twice", "rows 1 and 2"],
    );
    assert_fails_with(&analyze_text(d, "s,f,y\n1,a,1\n1,b,2\n2,a,1\n", "y"), &["only 1 of 2 participants"]);
    // the same difference for every participant: the paired t-test is undefined, and a note says so
    let o = analyze_text(d, "s,f,y\n1,a,1\n1,b,2\n2,a,3\n2,b,4\n3,a,5\n3,b,6\n", "y");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("every participant has the same difference"));
    let three = "s,f,y\n1,a,1\n1,b,2\n1,c,3\n2,a,3\n2,b,4\n2,c,5\n3,a,5\n3,b,6\n3,c,7\n";
    assert_fails_with(&analyze_text(d, three, "y"), &["zero variance"]);
    assert_fails_with(&analyze_text(d, "s,f,y\n1,a,2,5\n", "y"), &["cannot read as CSV"]);
    assert_fails_with(&analyze_text(d, "s,f,y\n", "y"), &["no data rows"]);
    assert_fails_with(&analyze_text(d, "s,f,y\n1,a,\"3,5\"\n1,b,2\n", "y"), &["decimal commas", "3.5"]);
    let missing = d.join("nope.csv");
    let o = study(&analyze_args(missing.to_str().unwrap(), "within", "s", "f", "y"));
    assert_fails_with(&o, &["nope.csv", "no such file"]);
    let o = study(&["analyze", "x.csv", "--design", "sideways", "--subject", "s", "--factor", "f", "--metrics", "y"]);
    assert_eq!(o.status.code(), Some(2), "usage errors exit 2");
}

#[test]
fn a_failed_run_leaves_the_previous_report_intact() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = analyze_text(d, GOOD, "y");
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(d.join("out/results.json")).unwrap();
    let o = analyze_text(d, "s,f,y\n1,a,1\n1,b,oops\n", "y");
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(d.join("out/results.json")).unwrap(), before, "previous report unchanged");
    let leftovers: Vec<_> = std::fs::read_dir(d).unwrap().filter_map(|e| e.ok()).map(|e| e.file_name()).collect();
    assert_eq!(leftovers.len(), 2, "no staging folder left behind: {leftovers:?}");
}

#[test]
fn a_folder_that_is_not_a_report_is_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("out")).unwrap();
    std::fs::write(d.join("out/thesis.tex"), "precious").unwrap();
    assert_fails_with(&analyze_text(d, GOOD, "y"), &["not a report written by study", "--force"]);
    assert_eq!(std::fs::read_to_string(d.join("out/thesis.tex")).unwrap(), "precious");
}

#[test]
fn every_subcommand_has_help() {
    for args in [vec!["--help"], vec!["analyze", "--help"]] {
        let o = study(&args);
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    }
}

/// Analyses `csv` (columns s, g, floor, score) between the levels of `g`,
/// asserts that the run succeeds, and returns its results and report.md.
fn analyze_floor_and_score(csv: &str) -> (serde_json::Value, String) {
    let d = tempfile::tempdir().unwrap();
    let data = d.path().join("data.csv");
    std::fs::write(&data, csv).unwrap();
    let out = d.path().join("out");
    let mut args = analyze_args(data.to_str().unwrap(), "between", "s", "g", "floor,score");
    args.extend(["--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    (results(&out), std::fs::read_to_string(out.join("report.md")).unwrap())
}

/// Three levels, every one constant on `floor` (a short simulated run with no
/// collision at all): the F ratio is undefined, so the metric is a note and
/// the other metric is analysed as usual.
#[test]
fn a_metric_constant_in_every_one_of_three_groups_is_a_note_not_a_failed_run() {
    let (res, md) = analyze_floor_and_score(
        "s,g,floor,score\n1,a,0,1.5\n2,a,0,2.5\n3,a,0,2\n4,b,0,4\n5,b,0,3.5\n6,b,0,5\n7,c,1,3\n8,c,1,2\n9,c,1,4\n",
    );
    assert!(records(&res, "anova", Some("floor")).is_empty(), "no ANOVA of a metric constant in every level");
    assert_eq!(records(&res, "anova", Some("score")).len(), 1);
    let notes = res["notes"].to_string();
    let note = "floor: the ANOVAs and pairwise comparisons are undefined because every level has zero variance";
    assert!(notes.contains(note), "{notes}");
    assert!(md.contains(note), "the report says so");
}

#[test]
fn a_metric_constant_in_both_groups_is_a_note_not_a_failed_run() {
    let (res, md) =
        analyze_floor_and_score("s,g,floor,score\n1,a,0,1.5\n2,a,0,2.5\n3,a,0,2\n4,b,0,4\n5,b,0,3.5\n6,b,0,5\n");
    assert!(records(&res, "welch_t", Some("floor")).is_empty(), "no t-test of a constant metric");
    assert_eq!(records(&res, "welch_t", Some("score")).len(), 1);
    let notes = res["notes"].to_string();
    assert!(
        notes.contains("floor: the t-tests are undefined because both levels ('a' and 'b') have zero variance"),
        "{notes}"
    );
    assert!(md.contains("the t-tests are undefined"), "the report says so");
}
