//! Real data sets as a researcher brings them: missing values, tab- and
//! semicolon-separated files with quoted fields, wide repeated-measures files,
//! two within levels (the paired t-test) and the repeated-measures correlation.
//! The data sets are copies of R's and pingouin's (tests/fixtures/realdata/, written
//! by tests/reference/realdata_inputs.R and .py); the expected values are
//! pingouin's and R's (tests/fixtures/realdata_inputs.json).

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common;
use common::{rel_err, study};

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/realdata").join(name).display().to_string()
}

fn expected() -> Value {
    common::fixture_json("realdata_inputs.json")
}

fn run(args: &[&str]) -> (Output, PathBuf, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let mut all: Vec<&str> = vec!["analyze"];
    all.extend_from_slice(args);
    let out_text = out.display().to_string();
    all.extend(["--out", &out_text, "--no-figures"]);
    let o = study(&all);
    (o, out, tmp)
}

fn ok(o: &Output) -> String {
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "failed: {}\n{stdout}", String::from_utf8_lossy(&o.stderr));
    stdout
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

fn record<'a>(results: &'a Value, test: &str) -> &'a Value {
    results["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["test"] == test)
        .unwrap_or_else(|| panic!("no {test} record in {}", results["analyses"]))
}

fn notes(results: &Value) -> Vec<String> {
    results["notes"].as_array().unwrap().iter().map(|n| n.as_str().unwrap().to_string()).collect()
}

fn close(got: &Value, want: f64, rel: f64, what: &str) {
    let g = got.as_f64().unwrap_or_else(|| panic!("{what}: {got} is not a number"));
    assert!(rel_err(g, want) <= rel, "{what}: {g} vs {want}");
}

const SLEEP: [&str; 8] = ["--design", "within", "--subject", "ID", "--factor", "group", "--metrics", "extra"];

/// Two within levels: R's `t.test(paired = TRUE)` on `sleep`, t(9) = −4.06,
/// p = .0028, not an ANOVA with "df (GG)" and Tukey.
#[test]
fn two_within_levels_give_the_paired_t_test() {
    let want = &expected()["sleep"];
    let (o, out, _tmp) = run(&[&[data("sleep.csv").as_str()][..], &SLEEP].concat());
    let stdout = ok(&o);
    assert!(stdout.contains("Paired t-test") && stdout.contains("t(9) = \u{2212}4.06"), "{stdout}");
    assert!(!stdout.contains("df (GG)") && !stdout.contains("Tukey"), "{stdout}");
    let r = results(&out);
    let t = record(&r, "paired_t");
    for key in ["t", "df", "p", "mean_diff", "dz", "g_av"] {
        close(&t[key], want[key].as_f64().unwrap(), 1e-9, key);
    }
    assert_eq!((t["a"].as_str(), t["b"].as_str(), t["n"].as_u64()), (Some("1"), Some("2"), Some(10)));
    for key in ["ci_low", "ci_high", "dz_ci_low", "dz_ci_high"] {
        assert!(t[key].is_f64(), "{key}");
    }
    assert!(r["analyses"].as_array().unwrap().iter().all(|x| x["test"] != "rm_anova" && x["test"] != "tukey"));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Paired t-tests"), "the report speaks of a paired test");

    // The RM-ANOVA only where asked for: F = t².
    let (o, out, _tmp) = run(&[&[data("sleep.csv").as_str(), "--paired-anova"][..], &SLEEP].concat());
    ok(&o);
    let r = results(&out);
    close(&record(&r, "rm_anova")["F"], want["F"].as_f64().unwrap(), 1e-9, "F");
    close(&record(&r, "paired_t")["t"], want["t"].as_f64().unwrap(), 1e-9, "t beside F");
}

/// A tab-separated file as R's `write.table(sep = "\t")` writes it (every
/// text field quoted) and a `;`-separated one are detected and give the
/// numbers of the CSV file; `--delimiter` names the separator.
#[test]
fn tsv_and_semicolon_files_are_read_with_quoted_fields() {
    let want = expected()["sleep"]["t"].as_f64().unwrap();
    for (file, extra) in [
        ("sleep.tsv", None),
        ("sleep_semicolon.csv", None),
        ("sleep.tsv", Some("tab")),
        ("sleep_semicolon.csv", Some(";")),
    ] {
        let path = data(file);
        let mut args: Vec<&str> = vec![path.as_str()];
        args.extend(SLEEP);
        if let Some(d) = extra {
            args.extend(["--delimiter", d]);
        }
        let (o, out, _tmp) = run(&args);
        ok(&o);
        close(&record(&results(&out), "paired_t")["t"], want, 1e-9, file);
        // the copy in the report is a comma-separated file the report can be rendered from again
        let copy = std::fs::read_to_string(out.join("data/input.csv")).unwrap();
        assert!(copy.starts_with("extra,group,ID"), "{copy}");
        let again = study(&["report", out.to_str().unwrap(), "--quiet"]);
        assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    }
    let path = data("sleep.tsv");
    let (o, _, _tmp) = run(&[&[path.as_str(), "--delimiter", "x"][..], &SLEEP].concat());
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown delimiter 'x'"));
}

/// pingouin's rm_anova_wide: a wide file (one column per week) with 4 missing
/// cells goes through in one command; the 3 participants with a missing week
/// are left out and named with their cells, as pingouin's listwise deletion
/// (F(3, 24) = 5.20, p = .0066).
#[test]
fn a_wide_file_with_missing_values_goes_through_in_one_command() {
    let want = &expected()["rm_anova_wide"];
    let path = data("rm_anova_wide.csv");
    let (o, out, _tmp) = run(&[
        &path,
        "--design",
        "within",
        "--subject",
        "participant",
        "--wide",
        "Before,1 week,2 week,3 week",
        "--factor",
        "week",
        "--metrics",
        "score",
    ]);
    let stdout = ok(&o);
    let r = results(&out);
    let aov = record(&r, "rm_anova");
    for key in ["F", "df1", "df2", "p"] {
        close(&aov[key], want[key].as_f64().unwrap(), 1e-9, key);
    }
    assert_eq!(r["n_subjects"], 12, "every participant was read");
    let note = notes(&r).into_iter().find(|n| n.contains("listwise")).expect("a note on the deletion");
    for p in want["dropped"].as_array().unwrap() {
        assert!(note.contains(&format!("'{}'", p.as_str().unwrap())), "{note}");
    }
    assert!(note.starts_with("score: 3 participant(s)"), "{note}");
    assert!(note.contains("'p3' (score at '3 week')") && note.contains("'p7' (score at '2 week', score at '3 week')"));
    assert!(stdout.contains("listwise"), "the summary shows the note: {stdout}");

    // --missing fail keeps the strict reading: the first missing cell is an error with its line
    let (o, _, _tmp) = run(&[
        &path,
        "--design",
        "within",
        "--subject",
        "participant",
        "--wide",
        "Before,1 week,2 week,3 week",
        "--factor",
        "week",
        "--metrics",
        "score",
        "--missing",
        "fail",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("row 12 (line 4), column 'score'") && e.contains("with --missing fail"), "{e}");
}

/// Palmer penguins (19 missing cells): the one-way ANOVA of body mass by
/// species leaves out the 2 birds without a mass, as pingouin does
/// (F(2, 339) = 343.6); the correlation matrix with `--missing pairwise`
/// uses each pair's complete rows.
#[test]
fn missing_values_in_a_between_design_are_left_out_per_analysis() {
    let want = &expected()["penguins"];
    let path = data("penguins.csv");
    let args = [
        path.as_str(),
        "--design",
        "between",
        "--subject",
        "id",
        "--factor",
        "species",
        "--metrics",
        "body_mass_g,flipper_length_mm",
        "--correlate",
        "flipper_length_mm,bill_length_mm",
    ];
    let (o, out, _tmp) = run(&args);
    ok(&o);
    let r = results(&out);
    let aov = r["analyses"].as_array().unwrap().iter().find(|x| x["test"] == "anova" && x["metric"] == "body_mass_g");
    let aov = aov.expect("the ANOVA of body mass");
    for key in ["F", "df1", "df2"] {
        close(&aov[key], want[key].as_f64().unwrap(), 1e-9, key);
    }
    close(&aov["p"], want["p"].as_f64().unwrap(), 1e-6, "p");
    let notes = notes(&r);
    let mass = notes.iter().find(|n| n.starts_with("body_mass_g:")).expect("a note for body mass");
    for id in want["dropped"].as_array().unwrap() {
        assert!(
            mass.contains(&format!("'{}' (body_mass_g at 'Adelie')", id.as_str().unwrap()))
                || mass.contains(&format!("'{}' (body_mass_g at 'Gentoo')", id.as_str().unwrap())),
            "{mass}"
        );
    }
    let pearson = record(&r, "pearson");
    close(&pearson["r"], want["r_flipper_bill"].as_f64().unwrap(), 1e-9, "pairwise r");
    assert_eq!(pearson["n"].as_u64(), want["n_flipper_bill"].as_u64());
}

/// afex's stroop data (study 1, each participant's means per congruency): the
/// repeated-measures correlation r_rm = −0.71 (pingouin `rm_corr`), not the
/// pooled r = −0.36 over 506 rows that treats a participant's two rows as
/// independent; the pooled one stays, labelled as such.
#[test]
fn correlations_in_a_within_design_are_repeated_measures_correlations() {
    let want = &expected()["stroop"];
    let path = data("stroop_means.csv");
    let (o, out, _tmp) = run(&[
        &path,
        "--design",
        "within",
        "--subject",
        "pno",
        "--factor",
        "congruency",
        "--metrics",
        "rt",
        "--correlate",
        "rt,acc",
    ]);
    let stdout = ok(&o);
    let r = results(&out);
    let rm = record(&r, "rm_corr");
    for key in ["r", "df"] {
        close(&rm[key], want[key].as_f64().unwrap(), 1e-9, key);
    }
    close(&rm["p"], want["p"].as_f64().unwrap(), 1e-6, "p");
    assert!((rm["ci_low"].as_f64().unwrap() - want["ci_low"].as_f64().unwrap()).abs() < 0.005);
    assert!((rm["ci_high"].as_f64().unwrap() - want["ci_high"].as_f64().unwrap()).abs() < 0.005);
    assert_eq!(rm["n_subjects"], 253);
    close(&record(&r, "pearson")["r"], want["pooled_r"].as_f64().unwrap(), 1e-9, "pooled r");
    assert!(stdout.contains("repeated-measures r_rm(252) = \u{2212}0.712"), "{stdout}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Repeated-measures correlations") && report.contains("over participant × level rows"));
}

/// psych's bfi (300 complete participants): two scales in one run, the
/// reverse-keyed items marked `-`, as `psych::alpha(keys = …)`; α, ω and the
/// scale scores as columns; `--items` alone (no factor) of the agreeableness
/// items without A1 reversed gets the note psych gives (r.drop = −0.31).
#[test]
fn questionnaires_several_scales_in_one_run_reverse_keyed() {
    let want = common::fixture_json("realdata_scales.json");
    let path = data("bfi_ac.csv");
    let (o, out, _tmp) = run(&[
        &path,
        "--subject",
        "participant",
        "--scale",
        "agreeableness=-A1,A2,A3,A4,A5",
        "--scale",
        "conscientiousness=C1,C2,C3,-C4,-C5",
    ]);
    let stdout = ok(&o);
    let r = results(&out);
    let alphas: Vec<&Value> =
        r["analyses"].as_array().unwrap().iter().filter(|x| x["test"] == "cronbach_alpha").collect();
    assert_eq!(alphas.len(), 2);
    assert_eq!(alphas[0]["scale"], "agreeableness");
    assert_eq!(alphas[0]["reversed"], serde_json::json!(["A1"]));
    close(&alphas[0]["alpha"], want["A"]["alpha"].as_f64().unwrap(), 1e-9, "alpha A");
    for (got, w) in alphas[0]["alpha_if_deleted"].as_array().unwrap().iter().zip(want["A"]["drop"].as_array().unwrap())
    {
        close(got, w.as_f64().unwrap(), 1e-9, "alpha if deleted");
    }
    close(&alphas[1]["alpha"], want["C"]["alpha"].as_f64().unwrap(), 1e-9, "alpha C");
    assert_eq!(alphas[1]["reversed"], serde_json::json!(["C4", "C5"]));
    let omegas: Vec<&Value> =
        r["analyses"].as_array().unwrap().iter().filter(|x| x["test"] == "mcdonald_omega").collect();
    assert_eq!(omegas.len(), 2);
    assert!(omegas.iter().all(|w| w["omega_total"].as_f64().unwrap() > 0.6));
    assert!(stdout.contains("Cronbach's α of agreeableness"), "{stdout}");
    let scores = std::fs::read_to_string(out.join("tables/scale_scores.csv")).unwrap();
    assert!(scores.starts_with("participant,agreeableness,conscientiousness\n61617,"), "{}", &scores[..80]);
    assert_eq!(scores.lines().count(), 301);

    let (o, out, _tmp) = run(&[&path, "--items", "A1,A2,A3,A4,A5"]);
    ok(&o);
    let r = results(&out);
    close(&record(&r, "cronbach_alpha")["alpha"], want["A_unkeyed"]["alpha"].as_f64().unwrap(), 1e-9, "unkeyed");
    let note = notes(&r).into_iter().find(|n| n.contains("item A1")).expect("a note on A1");
    assert!(note.contains("r = \u{2212}0.31") && note.contains("reverse-keyed"), "{note}");
}

/// pingouin's wine judges: `--icc Judge --subject Wine` with one metric
/// gives the six Shrout–Fleiss forms of pingouin's `intraclass_corr`.
#[test]
fn inter_rater_data_give_the_six_iccs() {
    let want = common::fixture_json("realdata_icc.json");
    let path = data("wine_icc.csv");
    let (o, out, _tmp) = run(&[&path, "--subject", "Wine", "--icc", "Judge", "--metrics", "Scores"]);
    ok(&o);
    let r = results(&out);
    let iccs: Vec<&Value> = r["analyses"].as_array().unwrap().iter().filter(|x| x["test"] == "icc").collect();
    let names = ["ICC(1,1)", "ICC(A,1)", "ICC(C,1)", "ICC(1,k)", "ICC(A,k)", "ICC(C,k)"];
    let types = ["ICC1", "ICC2", "ICC3", "ICC1k", "ICC2k", "ICC3k"];
    assert_eq!(iccs.len(), 6);
    for ((got, name), ty) in iccs.iter().zip(names).zip(types) {
        assert_eq!(got["type"], ty);
        let w = &want[name];
        for (key, wkey) in [("icc", "ICC"), ("F", "F"), ("df1", "df1"), ("df2", "df2")] {
            close(&got[key], w[wkey].as_f64().unwrap(), 1e-9, &format!("{ty} {key}"));
        }
        close(&got["p"], w["p"].as_f64().unwrap(), 1e-6, &format!("{ty} p"));
    }
}

/// pingouin's rm_corr data lack a factor: `--correlate` with `--subject` and
/// no `--factor` gives the repeated-measures correlation of Bakdash & Marusich
/// (r_rm = −0.507, df = 38, p = .0008, pingouin) where the pooled r is −0.07.
#[test]
fn correlations_without_a_factor_respect_repeated_rows() {
    let path = data("rm_corr_pingouin.csv");
    let (o, out, _tmp) = run(&[&path, "--subject", "Subject", "--correlate", "pH,PacO2"]);
    ok(&o);
    let r = results(&out);
    let rm = record(&r, "rm_corr");
    close(&rm["r"], -0.506770, 1e-5, "r_rm");
    assert_eq!(rm["df"], 38.0);
    assert!((rm["p"].as_f64().unwrap() - 0.000847).abs() < 5e-6);
    assert!(notes(&r).iter().any(|n| n.contains("several rows")));
}

/// Errors that name the cause: the column in which duplicated rows differ,
/// the other design, the levels there are, a factor with one row per level.
#[test]
fn errors_name_the_cause() {
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = tmp.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let err = |args: &[&str]| {
        let (o, _, _t) = run(args);
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let trials = write("trials.csv", "s,f,trial,y\n1,a,1,3\n1,a,2,4\n1,b,1,5\n2,a,1,1\n2,b,1,2\n");
    let e = err(&[&trials, "--design", "within", "--subject", "s", "--factor", "f", "--metrics", "y"]);
    assert!(
        e.contains("appears twice") && e.contains("differ in columns 'trial', 'y'") && e.contains("Aggregate"),
        "{e}"
    );

    let between = write("between.csv", "s,f,y\n1,a,1\n2,a,2\n3,b,3\n4,b,5\n");
    let e = err(&[&between, "--design", "within", "--subject", "s", "--factor", "f", "--metrics", "y"]);
    assert!(e.contains("only 0 of 4") && e.contains("--design between"), "{e}");
    let within = write("within.csv", "s,f,y\n1,a,1\n1,b,2\n2,a,3\n2,b,5\n");
    let e = err(&[&within, "--design", "between", "--subject", "s", "--factor", "f", "--metrics", "y"]);
    assert!(e.contains("--design within"), "{e}");
    let e =
        err(&[&within, "--design", "within", "--subject", "s", "--factor", "f", "--metrics", "y", "--levels", "a,c"]);
    assert!(e.contains("no rows at level 'c'; the levels are: a, b"), "{e}");
    let named = write("named.csv", "s,f,y\n1,control,1\n1,treated,2\n2,control,3\n2,treated,5\n");
    let e = err(&[
        &named,
        "--design",
        "within",
        "--subject",
        "s",
        "--factor",
        "f",
        "--metrics",
        "y",
        "--levels",
        "control,traeted",
    ]);
    assert!(e.contains("the levels are: control, treated; did you mean 'treated'?"), "{e}");
    let items = write("items.csv", "Subj,q1,q2\n1,3,4\n2,2,2\n3,5,4\n");
    let e = err(&[&items, "--design", "between", "--subject", "q1", "--factor", "Subj", "--metrics", "q2"]);
    assert!(e.contains("every level of 'Subj' has exactly one row") && e.contains("participant column"), "{e}");
}

/// The correlation matrix of one row per unit with its p-values adjusted over
/// the pairs, as R's `p.adjust` (tests/reference/correlation_adjust.R on
/// `mtcars`); without the flag no adjusted p is written.
#[test]
fn the_correlation_matrix_is_holm_or_bonferroni_adjustable() {
    let fx = common::fixture_json("correlation_adjust.json");
    let columns: Vec<&str> = fx["columns"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    let metrics = columns.join(",");
    for method in ["holm", "bonferroni"] {
        let (o, out, _tmp) =
            run(&[&data("mtcars.csv"), "--subject", "car", "--metrics", &metrics, "--correlation-adjust", method]);
        ok(&o);
        let res = results(&out);
        let m = record(&res, "correlation_matrix");
        assert_eq!(m["adjust"], method);
        let index = |name: &str| columns.iter().position(|c| *c == name).unwrap();
        for pair in fx["pairs"].as_array().unwrap() {
            let (i, j) = (index(pair["x"].as_str().unwrap()), index(pair["y"].as_str().unwrap()));
            let what = format!("{method} {} ~ {}", pair["x"], pair["y"]);
            close(&m["r"][i][j], pair["r"].as_f64().unwrap(), 1e-10, &what);
            close(&m["p"][i][j], pair["p"].as_f64().unwrap(), 1e-8, &what);
            close(&m["p_adjusted"][i][j], pair[method].as_f64().unwrap(), 1e-8, &what);
            close(&m["p_adjusted"][j][i], pair[method].as_f64().unwrap(), 1e-8, &what);
        }
        let csv = std::fs::read_to_string(out.join("tables/correlations.csv")).unwrap();
        assert!(csv.lines().next().unwrap().ends_with(",p_adjusted"), "{csv}");
    }
    let (o, out, _tmp) = run(&[&data("mtcars.csv"), "--subject", "car", "--metrics", &metrics]);
    ok(&o);
    let res = results(&out);
    let m = record(&res, "correlation_matrix");
    assert!(m.get("adjust").is_none() && m.get("p_adjusted").is_none(), "{m}");
}
