//! The ANCOVA form of `study analyze` (`--between … --covariate X[,X2]`)
//! driven as a user runs it on the committed data set
//! tests/fixtures/cli/ancova.csv (unbalanced 3 × 2 between design, covariates
//! pre and age): every effect of the ANOVA table (covariates included),
//! type III against afex's `aov_ez(covariate =, factorize = FALSE)` and
//! `car::Anova(type = 3)`, type II against `car::Anova(type = 2)`; the
//! marginal means adjusted to the covariates' means and their contrasts
//! (main and simple effects, Tukey, Holm and Bonferroni) against emmeans
//! (tests/reference/ancova.R, values in tests/fixtures/ancova.json); the
//! report saying the covariates and that the means are adjusted; errors.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{fixture_json, study};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli/ancova.csv")
}

fn analyze(out: &Path, covariates: &str, extra: &[&str]) -> Value {
    let data = data();
    let mut args = vec![
        "analyze",
        data.to_str().unwrap(),
        "--subject",
        "id",
        "--between",
        "group,sex",
        "--metrics",
        "y",
        "--covariate",
        covariates,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = study(&args);
    assert!(o.status.success(), "study analyze: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn close(got: &Value, want: &Value, tol: f64, what: &str) {
    let g = got.as_f64().unwrap_or_else(|| panic!("{what}: {got} is not a number"));
    let w = want.as_f64().unwrap_or_else(|| panic!("{what}: R gives {want}"));
    assert!((g - w).abs() <= tol * w.abs().max(1e-300), "{what}: got {g}, R gives {w}");
}

fn records<'a>(r: &'a Value, test: &str) -> Vec<&'a Value> {
    r["analyses"].as_array().unwrap().iter().filter(|x| x["test"] == test).collect()
}

/// One run of the fixture against our records, with the contrasts of `adjust`.
fn check_run(res: &Value, run: &Value, adjust: &str) {
    let tag = format!("covariates {} type {}", run["covariates"], run["ss_type"]);
    // the ANOVA table, afex's order: main effects, covariates, interactions
    let anova = records(res, "factorial_anova");
    let want = run["effects"].as_array().unwrap();
    let names: Vec<&Value> = anova.iter().map(|r| &r["effect"]).collect();
    assert_eq!(names, want.iter().map(|w| &w["effect"]).collect::<Vec<_>>(), "{tag}: effects");
    for (got, w) in anova.iter().zip(want) {
        let what = format!("{tag} {}", w["effect"]);
        assert_eq!(got["ss_type"], run["ss_type"], "{what}");
        for field in ["ss", "df1", "df2", "F", "mse", "ss_error", "partial_eta_sq", "generalized_eta_sq"] {
            if w.get(field).is_some() {
                close(&got[field], &w[field], 1e-10, &format!("{what} {field}"));
            }
        }
        close(&got["p"], &w["p"], 1e-8, &format!("{what} p"));
        if let Some(f) = w.get("afex_F") {
            close(&got["F"], f, 1e-10, &format!("{what} afex F"));
            close(&got["p"], &w["afex_p"], 1e-8, &format!("{what} afex p"));
        }
    }
    // the adjusted main-effect means
    let at = &run["at"];
    let means = records(res, "emmean");
    let want: Vec<&Value> =
        run["means"].as_array().unwrap().iter().filter(|m| m["by"] == serde_json::json!({})).collect();
    assert_eq!(means.len(), want.len(), "{tag}: means");
    for w in want {
        let what = format!("{tag} mean {} {}", w["effect"], w["level"]);
        let got = means.iter().find(|m| m["effect"] == w["effect"] && m["level"] == w["level"]).expect(&what);
        for field in ["emmean", "se", "df", "ci_low", "ci_high"] {
            close(&got[field], &w[field], 1e-10, &format!("{what} {field}"));
        }
        for (c, x) in at.as_object().unwrap() {
            close(&got["adjusted_for"][c], x, 1e-12, &format!("{what} adjusted for {c}"));
        }
    }
    // the contrasts of this adjustment
    let ours = records(res, "emmeans_contrast");
    let want: Vec<&Value> = run["contrasts"].as_array().unwrap().iter().filter(|c| c["adjust"] == adjust).collect();
    assert_eq!(ours.len(), want.len(), "{tag}: contrasts ({adjust})");
    for w in want {
        let what = format!("{tag} {adjust} {} {}−{} by {}", w["effect"], w["a"], w["b"], w["by"]);
        let got = ours
            .iter()
            .find(|o| o["effect"] == w["effect"] && o["a"] == w["a"] && o["b"] == w["b"] && o["by"] == w["by"])
            .unwrap_or_else(|| panic!("{what}: no such record"));
        assert_eq!(got["adjust"], adjust);
        for field in ["estimate", "se", "df", "t"] {
            close(&got[field], &w[field], 1e-10, &format!("{what} {field}"));
        }
        let (p, r) = (got["p_adj"].as_f64().unwrap(), w["p_adj"].as_f64().unwrap());
        if adjust == "tukey" {
            // R's ptukey is the limit (as in cli_factorial)
            assert!((p - r).abs() <= 2e-8, "{what} p_adj: got {p}, R gives {r}");
        } else {
            let tol = if r < 1e-4 { (1e-8 * r).max(1e-12) } else { 1e-8 * r };
            assert!((p - r).abs() <= tol, "{what} p_adj: got {p}, R gives {r}");
        }
        // Tukey limits: R's qtukey iterates to 1e-4 only; t quantiles otherwise
        let tol = if adjust == "tukey" { 1e-6 } else { 1e-9 };
        for field in ["ci_low", "ci_high"] {
            let (g, x) = (got[field].as_f64().unwrap(), w[field].as_f64().unwrap());
            assert!((g - x).abs() <= tol * x.abs().max(1.0), "{what} {field}: got {g}, R gives {x}");
        }
    }
}

#[test]
fn ancova_matches_afex_car_and_emmeans() {
    let reference = fixture_json("ancova.json");
    let tmp = tempfile::tempdir().unwrap();
    for (i, run) in reference["runs"].as_array().unwrap().iter().enumerate() {
        let covariates: Vec<&str> = run["covariates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
        let ss = run["ss_type"].as_u64().unwrap().to_string();
        for adjust in ["tukey", "holm", "bonferroni"] {
            let out = tmp.path().join(format!("{i}-{adjust}"));
            let res = analyze(&out, &covariates.join(","), &["--ss-type", &ss, "--adjust", adjust]);
            check_run(&res, run, adjust);
        }
    }
}

#[test]
fn the_report_names_the_covariates_and_says_the_means_are_adjusted() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let res = analyze(&out, "pre,age", &[]);
    let notes = res["notes"].to_string();
    assert!(notes.contains("ANCOVA") && notes.contains("adjusted to pre = ") && notes.contains("age = "), "{notes}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("adjusted to the covariates' means (pre, age)"), "{md}");
    let csv = std::fs::read_to_string(out.join("tables/factorial_anova.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "ss_type").unwrap();
    assert!(csv.lines().skip(1).all(|l| l.split(',').nth(col) == Some("3")), "ss_type written as 3: {csv}");
    assert!(csv.lines().any(|l| l.starts_with("y,pre,")), "the covariate's row: {csv}");
}

#[test]
fn bad_covariates_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let data = data();
    let run = |args: &[&str]| -> String {
        let out = tmp.path().join("e");
        let mut all = vec![
            "analyze",
            data.to_str().unwrap(),
            "--subject",
            "id",
            "--metrics",
            "y",
            "--out",
            out.to_str().unwrap(),
        ];
        all.extend_from_slice(args);
        let o = study(&all);
        assert!(!o.status.success(), "{args:?} should fail");
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    assert!(run(&["--between", "group", "--covariate", "y"]).contains("both a covariate and a metric"));
    assert!(run(&["--between", "group", "--covariate", "pre,pre"]).contains("named twice"));
    assert!(run(&["--between", "group", "--covariate", "nope"]).contains("nope"));
    // a covariate needs the factorial form with a between factor
    run(&["--within", "sex", "--covariate", "pre"]);
}
