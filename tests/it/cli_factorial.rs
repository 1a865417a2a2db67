//! `study analyze --within/--between` driven as a user runs it, on the shipped
//! 2 × 3 mixed data set `data/robot_sessions.csv`: every number of results.json
//! against afex's `aov_ez` and emmeans (tests/reference/robot_sessions.R, values in
//! tests/fixtures/robot_sessions.json), the report it writes, and the errors a
//! researcher's data can cause.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{fixture_json, study};

fn data() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/robot_sessions.csv").display().to_string()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("study-it-factorial-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

/// Runs the analysis of the shipped data set with `extra` flags into `out`.
fn analyze(out: &Path, extra: &[&str]) -> Value {
    let data = data();
    let out_s = out.display().to_string();
    let mut args = vec![
        "analyze",
        &data,
        "--subject",
        "participant",
        "--within",
        "session",
        "--between",
        "explanation",
        "--metrics",
        "trust,completion_time",
        "--out",
        &out_s,
        "--quiet",
    ];
    args.extend_from_slice(extra);
    let o = study(&args);
    assert!(o.status.success(), "study analyze failed: {}", String::from_utf8_lossy(&o.stderr));
    results(out)
}

fn close(got: &Value, want: &Value, rel: f64, what: &str) {
    let g = got.as_f64().unwrap_or_else(|| panic!("{what}: {got} is not a number"));
    let w = want.as_f64().unwrap_or_else(|| panic!("{what}: R gives {want}"));
    assert!((g - w).abs() <= rel * w.abs().max(1e-300), "{what}: got {g}, R gives {w}");
}

fn records<'a>(r: &'a Value, test: &str, metric: &str) -> Vec<&'a Value> {
    r["analyses"].as_array().unwrap().iter().filter(|x| x["test"] == test && x["metric"] == metric).collect()
}

/// The contrasts of the fixture for one metric, model and adjustment.
fn contrasts_in<'a>(m: &'a Value, model: &str, adjust: &str) -> Vec<&'a Value> {
    m["contrasts"].as_array().unwrap().iter().filter(|c| c["model"] == model && c["adjust"] == adjust).collect()
}

fn check_contrasts(r: &Value, reference: &Value, model: &str, adjust: &str) {
    for m in reference["metrics"].as_array().unwrap() {
        let metric = m["metric"].as_str().unwrap();
        let ours = records(r, "emmeans_contrast", metric);
        let want = contrasts_in(m, model, adjust);
        assert_eq!(ours.len(), want.len(), "{metric}: number of contrasts ({model}, {adjust})");
        for w in want {
            let what = format!("{metric} {model} {adjust} {} {}−{} by {}", w["effect"], w["a"], w["b"], w["by"]);
            let got = ours
                .iter()
                .find(|o| o["effect"] == w["effect"] && o["a"] == w["a"] && o["b"] == w["b"] && o["by"] == w["by"])
                .unwrap_or_else(|| panic!("{what}: no such record"));
            assert_eq!(got["model"], model);
            assert_eq!(got["adjust"], adjust);
            for (field, rel) in [("estimate", 1e-10), ("se", 1e-10), ("df", 1e-10), ("t", 1e-10)] {
                close(&got[field], &w[field], rel, &format!("{what} {field}"));
            }
            // Tolerances as in stats_factorial: Tukey p-values 1e-9 absolute against
            // SciPy's studentized range and 2e-8 against R (its ptukey is the limit);
            // Holm and Bonferroni p-values (t tail areas) 1e-8 relative, with a floor of
            // 1e-12 absolute below 1e-4.
            let p = got["p_adj"].as_f64().unwrap();
            if adjust == "tukey" {
                let scipy = w["p_adj_scipy"].as_f64().unwrap();
                assert!((p - scipy).abs() <= 1e-9, "{what} p_adj: got {p}, SciPy gives {scipy}");
                let r = w["p_adj"].as_f64().unwrap();
                assert!((p - r).abs() <= 2e-8, "{what} p_adj: got {p}, R gives {r}");
            } else {
                let r = w["p_adj"].as_f64().unwrap();
                let tol = if r < 1e-4 { (1e-8 * r).max(1e-12) } else { 1e-8 * r };
                assert!((p - r).abs() <= tol, "{what} p_adj: got {p}, R gives {r}");
            }
        }
    }
}

#[test]
fn the_shipped_mixed_data_set_gives_afex_and_emmeans_numbers() {
    let reference = fixture_json("robot_sessions.json");
    let out = tmp("default");
    let r = analyze(&out, &[]);
    assert_eq!(r["n_subjects"], 24);
    assert_eq!(r["factors"][0]["name"], "explanation");
    assert_eq!(r["factors"][1]["role"], "within");
    for m in reference["metrics"].as_array().unwrap() {
        let metric = m["metric"].as_str().unwrap();
        let ours = records(&r, "factorial_anova", metric);
        let want = m["effects"].as_array().unwrap();
        assert_eq!(ours.len(), want.len(), "{metric}: effects");
        for w in want {
            let effect = w["effect"].as_str().unwrap();
            let got = ours.iter().find(|o| o["effect"] == effect).unwrap_or_else(|| panic!("{metric}: no {effect}"));
            let what = format!("{metric} {effect}");
            assert_eq!(got["ss_type"], 3);
            for f in ["F", "df1", "df2", "mse", "generalized_eta_sq", "partial_eta_sq"] {
                close(&got[f], &w[f], 1e-10, &format!("{what} {f}"));
            }
            close(&got["p"], &w["p"], 1e-8, &format!("{what} p"));
            if w.get("eps_gg").is_some() {
                for f in ["eps_gg", "eps_hf", "mauchly_w"] {
                    close(&got[f], &w[f], 1e-10, &format!("{what} {f}"));
                }
                for f in ["p_gg", "p_hf", "mauchly_p"] {
                    close(&got[f], &w[f], 1e-8, &format!("{what} {f}"));
                }
                close(
                    &got["df1_gg"],
                    &(w["eps_gg"].as_f64().unwrap() * w["df1"].as_f64().unwrap()).into(),
                    1e-10,
                    &what,
                );
            } else {
                assert!(got.get("p_gg").is_none(), "{what}: a between effect has no correction");
            }
        }
        // The marginal means of the main effects (multivariate model).
        for w in m["contrasts"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["model"] == "means" && c["by"] == Value::Object(Default::default()))
        {
            let got = records(&r, "emmean", metric)
                .into_iter()
                .find(|o| o["effect"] == w["effect"] && o["level"] == w["level"])
                .unwrap_or_else(|| panic!("{metric}: no mean of {} {}", w["effect"], w["level"]));
            for (ours, theirs) in
                [("emmean", "emmean"), ("se", "se"), ("df", "df"), ("ci_low", "lower"), ("ci_high", "upper")]
            {
                close(&got[ours], &w[theirs], 1e-10, &format!("{metric} mean {} {ours}", w["level"]));
            }
        }
    }
    // The default post-hocs: multivariate model, Tukey.
    check_contrasts(&r, &reference, "multivariate", "tukey");
    // Mauchly rejects for completion_time: the report says so.
    let notes = r["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().contains("completion_time: Mauchly's test rejects sphericity for session")),
        "{notes:?}"
    );
    assert!(!notes.iter().any(|n| n.as_str().unwrap().starts_with("trust: Mauchly")), "{notes:?}");
    // The report: the APA table, the sphericity table, the interaction plots.
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for text in [
        "Factorial ANOVA",
        "ANOVA of",
        "explanation:session",
        "Mauchly W",
        "Estimated marginal means",
        "Pairwise comparisons of",
        "Multivariate model",
    ] {
        assert!(md.contains(text), "report.md lacks {text:?}");
    }
    for metric in ["trust", "completion_time"] {
        let png = out.join(format!("figures/interaction_{metric}.png"));
        assert!(png.exists(), "{} missing", png.display());
        assert!(md.contains(&format!("figures/interaction_{metric}.png")));
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn every_model_and_adjustment_matches_emmeans() {
    let reference = fixture_json("robot_sessions.json");
    for (model, adjust) in [
        ("multivariate", "holm"),
        ("multivariate", "bonferroni"),
        ("univariate", "tukey"),
        ("univariate", "holm"),
        ("univariate", "bonferroni"),
    ] {
        let out = tmp(&format!("{model}-{adjust}"));
        let r = analyze(&out, &["--posthoc-model", model, "--adjust", adjust]);
        check_contrasts(&r, &reference, model, adjust);
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn the_same_data_give_the_same_bytes() {
    let (a, b) = (tmp("bytes-a"), tmp("bytes-b"));
    analyze(&a, &[]);
    analyze(&b, &[]);
    for file in ["results.json", "report.md", "figures/interaction_trust.png"] {
        let read = |d: &Path| std::fs::read(d.join(file)).unwrap();
        let (x, y) = (read(&a), read(&b));
        // results.json names its report folder nowhere; the files are equal byte for byte
        assert!(x == y, "{file} differs between two runs");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

/// Runs `study analyze` on a CSV written from `csv` and returns its stderr (the
/// command must fail with exit code 2).
fn fails(name: &str, csv: &str, args: &[&str]) -> String {
    let dir = tmp(name);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("data.csv");
    std::fs::write(&file, csv).unwrap();
    let file_s = file.display().to_string();
    let out_s = dir.join("report").display().to_string();
    let mut all = vec!["analyze", &file_s, "--subject", "s", "--out", &out_s];
    all.extend_from_slice(args);
    let o = study(&all);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
    err
}

#[test]
fn bad_designs_are_clear_errors() {
    let mixed = "s,g,t,y\n1,a,x,1\n1,a,z,2\n2,a,x,2\n2,a,z,4\n3,b,x,3\n3,b,z,3\n4,b,x,5\n4,b,z,8\n";
    // a factor with one level
    let one = "s,g,t,y\n1,a,x,1\n2,a,x,2\n3,a,x,3\n";
    let e = fails("one-level", one, &["--between", "g", "--metrics", "y"]);
    assert!(e.contains("factor 'g' has only one level"), "{e}");
    // a between factor that varies within a subject
    let varies = "s,g,t,y\n1,a,x,1\n1,b,z,2\n2,a,x,2\n2,a,z,4\n";
    let e = fails("varies", varies, &["--within", "t", "--between", "g", "--metrics", "y"]);
    assert!(e.contains("between factor 'g' changes within subject '1'"), "{e}");
    // an empty between cell: every subject of group b lacks a within cell
    let empty = "s,g,t,y\n1,a,x,1\n1,a,z,2\n2,a,x,2\n2,a,z,4\n3,b,x,3\n4,b,x,5\n";
    let e = fails("empty-cell", empty, &["--within", "t", "--between", "g", "--metrics", "y"]);
    assert!(e.contains("no complete subject in between cell b"), "{e}");
    // too few subjects: one per group
    let few = "s,g,y\n1,a,1\n2,b,2\n";
    let e = fails("few", few, &["--between", "g", "--metrics", "y"]);
    assert!(e.contains("more subjects than cells"), "{e}");
    // trial-level rows without --aggregate name the column they differ in
    let trials = "s,t,trial,y\n1,x,1,1\n1,x,2,2\n1,z,1,3\n2,x,1,2\n2,z,1,4\n3,x,1,1\n3,z,1,5\n";
    let e = fails("trials", trials, &["--within", "t", "--metrics", "y"]);
    assert!(e.contains("differ in column 'trial'"), "{e}");
    // type II sums of squares with a within factor
    let e = fails("type2", mixed, &["--within", "t", "--between", "g", "--metrics", "y", "--ss-type", "2"]);
    assert!(e.contains("type II sums of squares are computed for between-subjects designs only"), "{e}");
    // the factorial flags need the factorial form
    let e = fails("form", mixed, &["--design", "within", "--factor", "t", "--metrics", "y", "--aggregate", "mean"]);
    assert!(e.contains("--within") || e.contains("factorial_form"), "{e}");
    // --factor and --within together
    let e = fails("both", mixed, &["--factor", "t", "--within", "t", "--metrics", "y"]);
    assert!(e.contains("cannot be used with"), "{e}");
    // one-factor choices are refused, not ignored
    for flags in [&["--missing", "fail"][..], &["--paired-anova"][..]] {
        let args: Vec<&str> =
            ["--within", "t", "--between", "g", "--metrics", "y"].iter().chain(flags).copied().collect();
        let e = fails("one-factor-choice", mixed, &args);
        assert!(e.contains("belong to the one-factor form"), "{flags:?}: {e}");
    }
}

#[test]
fn trial_level_rows_are_averaged_when_asked() {
    let trials = "s,t,trial,y\n1,x,1,1\n1,x,2,3\n1,z,1,3\n2,x,1,2\n2,z,1,4\n3,x,1,1\n3,z,1,6\n";
    let dir = tmp("aggregate");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("data.csv");
    std::fs::write(&file, trials).unwrap();
    let (file_s, out_s) = (file.display().to_string(), dir.join("report").display().to_string());
    let o = study(&[
        "analyze",
        &file_s,
        "--subject",
        "s",
        "--within",
        "t",
        "--metrics",
        "y",
        "--aggregate",
        "mean",
        "--out",
        &out_s,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = results(&dir.join("report"));
    // subject 1 at x is the mean of 1 and 3: differences z − x are 1, 2, 5 → paired t on 2 df.
    let f = records(&r, "factorial_anova", "y")[0];
    let d = [1.0f64, 2.0, 5.0];
    let mean = d.iter().sum::<f64>() / 3.0;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0;
    let t2 = mean * mean / (var / 3.0);
    close(&f["F"], &t2.into(), 1e-12, "F = t² of the paired differences");
    assert!(r["notes"].as_array().unwrap().iter().any(|n| n.as_str().unwrap().contains("mean of its rows")));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `study analyze` of the shipped data set in the one-factor form (session
/// within, explanation ignored) with `extra` flags, into `out`.
fn one_factor(out: &Path, extra: &[&str]) -> Value {
    let (data, out_s) = (data(), out.display().to_string());
    let mut args = vec!["analyze", &data, "--design", "within", "--subject", "participant", "--factor", "session"];
    args.extend_from_slice(&["--metrics", "trust", "--out", &out_s, "--quiet"]);
    args.extend_from_slice(extra);
    let o = study(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    results(out)
}

#[test]
fn the_one_factor_form_takes_holm_and_bonferroni_paired_t_tests() {
    let reference = fixture_json("robot_sessions.json");
    let want = &reference["one_factor"][0];
    for adjust in ["holm", "bonferroni", "tukey"] {
        let out = tmp(&format!("one-{adjust}"));
        let r = one_factor(&out, &["--adjust", adjust]);
        // the multivariate model of one within factor is the paired t-test (df = n − 1)
        let doc = serde_json::json!({"metrics": [want]});
        check_contrasts(&r, &doc, "multivariate", adjust);
        assert!(records(&r, "emmeans_contrast", "trust").iter().all(|c| c["df"] == 23.0));
        assert!(records(&r, "tukey", "trust").is_empty());
        let _ = std::fs::remove_dir_all(&out);
    }
    // without --posthoc-model or --adjust the one-factor form keeps its Tukey records
    let out = tmp("one-default");
    let r = one_factor(&out, &[]);
    assert_eq!(records(&r, "tukey", "trust").len(), 3);
    assert!(r.get("factors").is_none());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_two_way_between_design_gives_type_two_or_three() {
    // 2 × 2 between, balanced: type II and III agree, η²G = η²p.
    let mut csv = String::from("s,a,b,y\n");
    let ys = [3.1, 4.0, 2.2, 5.5, 6.1, 4.9, 7.2, 6.6, 3.3, 2.8, 4.1, 3.9, 8.0, 7.1, 6.4, 9.2];
    for (i, y) in ys.iter().enumerate() {
        csv.push_str(&format!("{i},{},{},{y}\n", ["a1", "a2"][i / 8], ["b1", "b2"][(i / 4) % 2]));
    }
    let dir = tmp("between");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("data.csv");
    std::fs::write(&file, csv).unwrap();
    let file_s = file.display().to_string();
    let mut effects = Vec::new();
    for ss in ["2", "3"] {
        let out_s = dir.join(format!("report{ss}")).display().to_string();
        let o = study(&[
            "analyze",
            &file_s,
            "--subject",
            "s",
            "--between",
            "a,b",
            "--metrics",
            "y",
            "--ss-type",
            ss,
            "--out",
            &out_s,
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r = results(&dir.join(format!("report{ss}")));
        let rec: Vec<Value> = records(&r, "factorial_anova", "y").into_iter().cloned().collect();
        assert_eq!(rec.len(), 3);
        assert_eq!(rec[2]["effect"], "a:b");
        for x in &rec {
            assert_eq!(x["ss_type"].as_u64().unwrap().to_string(), ss);
            assert!(x.get("p_gg").is_none());
            close(&x["generalized_eta_sq"], &x["partial_eta_sq"], 1e-12, "η²G = η²p");
        }
        effects.push(rec);
    }
    for (a, b) in effects[0].iter().zip(&effects[1]) {
        close(&a["F"], &b["F"], 1e-10, "balanced: type II = type III");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
