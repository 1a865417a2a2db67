//! Study files with several factors (`[analysis] between = ["condition",
//! "gender"]`), driven through the binary: `study run` writes the factorial
//! records, report, tables and interaction figures; `study check` round-trips
//! a baseline written with `--update`; `study check --seeds` and `study power`
//! track every effect (sharded and merged to the same bytes); the data the
//! run wrote, read back by `study analyze --between`, give the same records;
//! and the study file's errors name the field and its line.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{files, study};

fn fixture() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/transparency_by_gender.toml").display().to_string()
}

fn ok(o: &std::process::Output, what: &str) -> String {
    assert!(
        o.status.success(),
        "{what} failed: {}\n{}",
        String::from_utf8_lossy(&o.stderr),
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

fn analyses(doc: &Value) -> &Vec<Value> {
    doc["analyses"].as_array().expect("an analyses array")
}

fn run(out: &Path) -> Value {
    let (study_file, out_s) = (fixture(), out.display().to_string());
    ok(&study(&["run", &study_file, "--out", &out_s, "--quiet"]), "study run");
    results(out)
}

#[test]
fn run_writes_the_factorial_records_report_and_figures() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("report");
    let doc = run(&out);
    let records = analyses(&doc);
    let effects: Vec<(&str, &str)> = records
        .iter()
        .filter(|r| r["test"] == "factorial_anova")
        .map(|r| (r["metric"].as_str().unwrap(), r["effect"].as_str().unwrap()))
        .collect();
    let mut expected = Vec::new();
    for m in ["empathic_concern", "mean_reward", "meets_expectations"] {
        for e in ["condition", "gender", "condition:gender"] {
            expected.push((m, e));
        }
    }
    assert_eq!(effects, expected);
    for r in records.iter().filter(|r| r["test"] == "factorial_anova") {
        assert_eq!(r["ss_type"], 3);
        assert!(r["F"].as_f64().unwrap() >= 0.0 && (0.0..=1.0).contains(&r["p"].as_f64().unwrap()), "{r}");
        assert!(r.get("mauchly_w").is_none(), "between effects have no sphericity test: {r}");
    }
    // main-effect and simple-effect contrasts, and the marginal means, name their effect
    assert!(records
        .iter()
        .any(|r| r["test"] == "emmeans_contrast" && r["effect"] == "gender" && r["by"] == serde_json::json!({})));
    assert!(records.iter().any(|r| r["test"] == "emmeans_contrast"
        && r["effect"] == "condition"
        && r["by"] == serde_json::json!({"gender": "female"})));
    assert!(records.iter().any(|r| r["test"] == "emmean" && r["effect"] == "condition" && r["level"] == "C2"));
    // the cells are described
    assert!(records.iter().any(|r| r["test"] == "descriptives" && r["level"] == "C1 × female"));
    let written = files(&out);
    for want in [
        "results.json",
        "data/participants.csv",
        "tables/factorial_anova.csv",
        "report.md",
        "figures/interaction_mean_reward.png",
    ] {
        assert!(written.keys().any(|p| p.ends_with(want)), "{want} missing from {:?}", written.keys());
    }
    let anova_csv = std::fs::read_to_string(out.join("tables/factorial_anova.csv")).unwrap();
    assert!(anova_csv.contains("condition:gender"), "{anova_csv}");
}

#[test]
fn check_round_trips_a_baseline_and_finds_a_moved_value() {
    let d = tempfile::tempdir().unwrap();
    let baseline = d.path().join("baseline.json");
    let (study_file, baseline_s) = (fixture(), baseline.display().to_string());
    ok(&study(&["check", &study_file, "--baseline", &baseline_s, "--update"]), "check --update");
    let text = ok(&study(&["check", &study_file, "--baseline", &baseline_s]), "check");
    assert!(text.contains("within tolerance"), "{text}");
    // the keys name metric and effect: one record per key
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&baseline).unwrap()).unwrap();
    let keys: Vec<String> = analyses(&doc)
        .iter()
        .filter(|r| r["test"] == "factorial_anova" || r["test"] == "emmeans_contrast")
        .map(|r| format!("{}|{}|{}|{}|{}", r["test"], r["metric"], r["effect"], r["by"], r["a"]))
        .collect();
    let unique: std::collections::BTreeSet<&String> = keys.iter().collect();
    assert_eq!(unique.len(), keys.len(), "{keys:?}");
    // move the F of one interaction: check names it and fails
    let mut moved = doc.clone();
    let records = moved["analyses"].as_array_mut().unwrap();
    let r = records
        .iter_mut()
        .find(|r| r["test"] == "factorial_anova" && r["metric"] == "mean_reward" && r["effect"] == "condition:gender")
        .unwrap();
    r["F"] = Value::from(r["F"].as_f64().unwrap() * 1.5 + 1.0);
    std::fs::write(&baseline, serde_json::to_string_pretty(&moved).unwrap()).unwrap();
    let o = study(&["check", &study_file, "--baseline", &baseline_s]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("factorial_anova[mean_reward; condition:gender]"), "{text}");
}

#[test]
fn the_data_read_back_give_the_same_records() {
    // Without [analysis.levels] the run orders the levels as they first appear, as `study analyze` does.
    let d = tempfile::tempdir().unwrap();
    let variant = with_analysis(
        d.path(),
        "[analysis]\nsubject = \"participant\"\nbetween = [\"condition\", \"gender\"]\n\
         metrics = [\"empathic_concern\", \"mean_reward\", \"meets_expectations\"]\n",
    );
    let out = d.path().join("report");
    let (variant_s, out_s) = (variant.display().to_string(), out.display().to_string());
    ok(&study(&["run", &variant_s, "--out", &out_s, "--quiet"]), "study run");
    let ran = results(&out);
    let again = d.path().join("again");
    let (data, again_s) = (out.join("data/participants.csv").display().to_string(), again.display().to_string());
    ok(
        &study(&[
            "analyze",
            &data,
            "--subject",
            "participant",
            "--between",
            "condition,gender",
            "--metrics",
            "empathic_concern,mean_reward,meets_expectations",
            "--out",
            &again_s,
            "--quiet",
        ]),
        "study analyze",
    );
    let read = results(&again);
    let tests: std::collections::BTreeSet<&str> = analyses(&ran).iter().filter_map(|r| r["test"].as_str()).collect();
    for kind in ["descriptives", "factorial_anova", "emmean", "emmeans_contrast"] {
        assert!(tests.contains(kind), "{kind} in {tests:?}");
    }
    assert_eq!(analyses(&ran), analyses(&read));
    assert_eq!(ran["factors"], read["factors"]);
}

#[test]
fn seeds_and_power_track_every_effect_and_shard() {
    let d = tempfile::tempdir().unwrap();
    let study_file = fixture();
    let seeds = d.path().join("seeds");
    let seeds_s = seeds.display().to_string();
    let text = ok(&study(&["check", &study_file, "--seeds", "0..4", "--out", &seeds_s]), "check --seeds");
    let csv = std::fs::read_to_string(seeds.join("seeds.csv")).unwrap();
    for e in ["condition]", "gender]", "condition:gender]"] {
        assert!(csv.contains(&format!("factorial_anova[mean_reward; {e}")), "{e} in\n{csv}\n{text}");
    }
    // sharded seeds merge to the same file
    let shards = d.path().join("seed_shards");
    let shards_s = shards.display().to_string();
    for i in 0..2 {
        let shard = format!("{i}/2");
        ok(&study(&["check", &study_file, "--seeds", "0..4", "--out", &shards_s, "--shard", &shard]), "seed shard");
    }
    ok(&study(&["merge", &shards_s]), "merge seeds");
    assert_eq!(std::fs::read_to_string(shards.join("seeds.csv")).unwrap(), csv);

    let power = d.path().join("power");
    let power_s = power.display().to_string();
    let sweep = ["power", &study_file, "--n", "16,24", "--reps", "6", "--seed", "3"];
    let mut whole = sweep.to_vec();
    whole.extend(["--out", &power_s]);
    let text = ok(&study(&whole), "study power");
    assert!(text.contains("factors: condition (between) × gender (between)"), "{text}");
    let power_csv = std::fs::read_to_string(power.join("power.csv")).unwrap();
    let rows: Vec<&str> = power_csv.lines().filter(|l| l.contains("factorial_anova")).collect();
    assert_eq!(rows.len(), 2 * 3 * 3, "{power_csv}");
    assert!(power_csv.contains("factorial_anova,mean_reward,condition × gender,,p,6,"), "{power_csv}");
    assert!(power.join("power_curve.png").is_file());
    // the same bytes on one thread as on all cores
    let one = d.path().join("one_thread");
    let one_s = one.display().to_string();
    let mut single = sweep.to_vec();
    single.extend(["--out", &one_s, "--threads", "1", "--quiet"]);
    ok(&study(&single), "study power --threads 1");
    assert_eq!(std::fs::read_to_string(one.join("power.csv")).unwrap(), power_csv);
    let shards = d.path().join("power_shards");
    let shards_s = shards.display().to_string();
    for i in 0..2 {
        let shard = format!("{i}/2");
        let mut a = sweep.to_vec();
        a.extend(["--out", &shards_s, "--shard", &shard, "--quiet"]);
        ok(&study(&a), "power shard");
    }
    let merged = d.path().join("merged");
    let merged_s = merged.display().to_string();
    ok(&study(&["merge", &shards_s, "--out", &merged_s]), "merge power");
    assert_eq!(std::fs::read_to_string(merged.join("power.csv")).unwrap(), power_csv);
    assert_eq!(
        std::fs::read(merged.join("power_curve.png")).unwrap(),
        std::fs::read(power.join("power_curve.png")).unwrap()
    );
}

/// The fixture with its `[analysis]` replaced by `analysis`.
fn with_analysis(dir: &Path, analysis: &str) -> PathBuf {
    let text = std::fs::read_to_string(fixture()).unwrap();
    let head = &text[..text.find("[analysis]").unwrap()];
    let path = dir.join("variant.toml");
    std::fs::write(&path, format!("{head}{analysis}")).unwrap();
    path
}

fn refused(dir: &Path, analysis: &str) -> (String, usize) {
    let path = with_analysis(dir, analysis);
    let path_s = path.display().to_string();
    let o = study(&["validate", &path_s]);
    assert!(!o.status.success(), "accepted:\n{analysis}");
    let message = String::from_utf8_lossy(&o.stderr).into_owned();
    let text = std::fs::read_to_string(&path).unwrap();
    let analysis_line = text.lines().position(|l| l == "[analysis]").unwrap() + 1;
    (message, analysis_line)
}

#[test]
fn study_file_errors_name_the_field_and_line() {
    let d = tempfile::tempdir().unwrap();
    let base = "subject = \"participant\"\nmetrics = [\"mean_reward\"]\n";
    let cases: [(&str, &str, usize); 7] = [
        ("between = [\"condition\", \"gendr\"]\n", "unknown factor column \"gendr\" (did you mean \"gender\"?)", 1),
        ("between = [\"condition\"]\nwithin = [\"condition\"]\n", "also in `between`", 2),
        ("between = [\"condition\", \"gender\"]\ndesign = \"between\"\n", "one-factor form", 2),
        ("between = [\"gender\"]\nitems = [\"ec1\", \"ec2\"]\n", "`items` belongs to the one-factor form", 2),
        ("between = [\"condition\"]\n[analysis.levels]\ncondition = [\"C1\"]\n", "at least two levels", 3),
        (
            "between = [\"condition\"]\n[analysis.levels]\ncondition = [\"C1\", \"C3\"]\n",
            "not a level of \"condition\"",
            3,
        ),
        ("within = [\"condition\"]\n", "list it in `between`", 1),
    ];
    for (lines, wanted, offset) in cases {
        let analysis = format!("[analysis]\n{base}{lines}");
        let (message, at) = refused(d.path(), &analysis);
        assert!(message.contains(wanted), "{analysis}\n→ {message}");
        // the line of the offending key (after [analysis] and the two base lines)
        let line = at + 2 + offset;
        assert!(message.contains(&format!(":{line}:")), "line {line} in {message}");
    }
    // the one-factor form still works beside a file of several factors' syntax
    let path = with_analysis(
        d.path(),
        "[analysis]\ndesign = \"between\"\nsubject = \"participant\"\nfactor = \"condition\"\nmetrics = [\"mean_reward\"]\n",
    );
    ok(&study(&["validate", &path.display().to_string()]), "the one-factor form");
}

#[test]
fn the_schema_has_both_forms() {
    let text = ok(&study(&["schema"]), "study schema");
    let schema: Value = serde_json::from_str(&text).unwrap();
    let defs = &schema["$defs"];
    let several = &defs["FactorialSection"]["properties"];
    for key in ["within", "between", "levels", "ss_type", "posthoc_model", "adjust", "aggregate"] {
        assert!(several.get(key).is_some(), "{key} in {several}");
    }
    assert!(defs["AnalysisPlan"]["properties"].get("factor").is_some());
    assert!(defs["StudySection"]["properties"].get("factors").is_some());
    assert_eq!(defs["StudyFactor"]["additionalProperties"], false);
}

/// The fixture's text with `[study.conditions]` replaced by `factors`.
fn with_factors(factors: &str) -> String {
    let text = std::fs::read_to_string(fixture()).unwrap();
    let start = text.find("[study.conditions]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap();
    format!("{}{factors}{}", &text[..start], &text[end..])
}

#[test]
fn study_factors_are_read_through_one_accessor() {
    use study::models::registry::parse_study;
    let path = Path::new("by_gender.toml");
    // [study.conditions] reads as a one-element list
    let file = parse_study(&std::fs::read_to_string(fixture()).unwrap(), path).unwrap();
    let factors = file.study.factors();
    assert_eq!(factors.len(), 1);
    assert_eq!((factors[0].name.as_str(), factors[0].design), ("condition", study::config::Design::Between));
    assert_eq!(factors[0].levels, ["C1", "C2"]);
    assert!(!file.study.has_factor_list());
    assert_eq!(file.analysis.factorial().map(|p| p.factors.len()), Some(2));

    let two = "[[study.factors]]\nname = \"condition\"\ndesign = \"between\"\nlevels = [\"C1\", \"C2\"]\n\n\
               [[study.factors]]\nname = \"gaze\"\ndesign = \"between\"\nlevels = [\"none\", \"mutual\"]";
    let parsed = study::config::parse_study(&with_factors(two), path, &study::models::registry::CATALOG);
    // the study's own checks pass; what the transparency model then says of its conditions is its own
    if let Ok(file) = &parsed {
        assert_eq!(file.study.factors().len(), 2);
    } else if let Err(e) = &parsed {
        assert!(!e.field().unwrap_or_default().starts_with("study.factors"), "{e}");
    }
    let cases = [
        (
            "[study.conditions]\nfactor = \"condition\"\nlevels = [\"C1\", \"C2\"]\n\n[[study.factors]]\nname = \"g\"\ndesign = \"between\"\nlevels = [\"a\", \"b\"]",
            "study.factors",
            "not both",
        ),
        ("[[study.factors]]\nname = \"g\"\ndesign = \"between\"\nlevels = [\"a\"]", "study.factors[0].levels", "two levels"),
        (
            "[[study.factors]]\nname = \"g\"\ndesign = \"between\"\nlevels = [\"a\", \"b\"]\nlatin_square = [[\"a\", \"b\"], [\"b\", \"a\"]]",
            "study.factors[0].latin_square",
            "within factors",
        ),
        (
            "[[study.factors]]\nname = \"g\"\ndesign = \"within\"\nlevels = [\"a\", \"b\"]\nlatin_square = [[\"a\", \"b\"], [\"b\", \"a\"]]",
            "study.design",
            "must be \"within\"",
        ),
        (
            "[[study.factors]]\nname = \"g\"\ndesign = \"between\"\nlevels = [\"a\", \"b\"]\n\n[[study.factors]]\nname = \"g\"\ndesign = \"between\"\nlevels = [\"c\", \"d\"]",
            "study.factors[1].name",
            "declared twice",
        ),
    ];
    for (factors, field, wanted) in cases {
        let e = parse_study(&with_factors(factors), path).expect_err(factors);
        assert_eq!(e.field(), Some(field), "{e}");
        assert!(e.to_string().contains(wanted) && e.line().is_some(), "{e}");
    }
    // 2 × 2 between cells need at least 8 participants, 2 in each cell
    let small = with_factors(two).replacen("\nn = 28\n", "\nn = 6\n", 1);
    assert_ne!(small, with_factors(two), "the fixture's n is 28");
    let e = parse_study(&small, path).expect_err("n = 6 over 4 cells");
    assert_eq!(e.field(), Some("study.n"), "{e}");
    assert!(e.to_string().contains("over 4 cells of the between factors") && e.line().is_some(), "{e}");
    assert!(e.to_string().contains("set n to at least 8"), "{e}");
}

#[test]
fn a_sharded_run_merges_to_the_same_factorial_records() {
    let d = tempfile::tempdir().unwrap();
    let whole = run(&d.path().join("whole"));
    let (study_file, shards) = (fixture(), d.path().join("shards").display().to_string());
    for i in 0..2 {
        let shard = format!("{i}/2");
        ok(&study(&["run", &study_file, "--out", &shards, "--shard", &shard, "--quiet"]), "run shard");
    }
    let merged = d.path().join("merged");
    ok(&study(&["merge", &shards, "--out", &merged.display().to_string()]), "merge run");
    let merged = results(&merged);
    assert!(analyses(&merged).iter().any(|r| r["test"] == "factorial_anova"));
    assert_eq!(analyses(&merged), analyses(&whole));
}
