//! The rank tests and assumption checks end to end: `study analyze` with
//! `--nonparametric` / `--tests` on the CLI fixtures against R
//! (tests/reference/cli_nonparametric.R: friedman.test, wilcox.test,
//! kruskal.test, shapiro.test, car::leveneTest, Dunn and Games–Howell by
//! hand), the default output unchanged, and a study file asking for the
//! rank tests through `study run`, `study power` and `study check`.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common;
use common::{analyze_args, study};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli").join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn ok(o: &Output, what: &str) {
    assert!(o.status.success(), "{what}: {}", String::from_utf8_lossy(&o.stderr));
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

/// The expected records of R for `test`.
fn expected(test: &str) -> Vec<Value> {
    let all: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(fixture("nonparametric_expected.json")).unwrap()).unwrap();
    all.into_iter().filter(|r| r["test"] == test).collect()
}

/// The record of results.json with the same test and identity as `want`.
fn matching<'a>(res: &'a Value, want: &Value) -> &'a Value {
    let keys = ["test", "metric", "a", "b", "level", "center"];
    res["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| keys.iter().all(|k| want.get(*k).is_none() || r.get(*k) == want.get(*k)))
        .unwrap_or_else(|| panic!("no record like {want}"))
}

/// Every number of R's records of the run's metrics against ours: statistics
/// 1e-10 relative, p-values 1e-8; the Games–Howell interval 1e-6 (of max(|x|, 1)), as R's
/// `qtukey` is computed only to 1e-4 in its iteration (ours to full precision).
fn agrees(res: &Value, test: &str) -> usize {
    let metrics = res["metrics"].as_array().unwrap();
    let want: Vec<Value> = expected(test).into_iter().filter(|w| metrics.contains(&w["metric"])).collect();
    assert!(!want.is_empty(), "R has {test} records");
    for w in &want {
        let got = matching(res, w);
        for (field, value) in w.as_object().unwrap() {
            let Some(x) = value.as_f64() else { continue };
            let g = got[field].as_f64().unwrap_or_else(|| panic!("{test}.{field}: {} in {got}", got[field]));
            let scale = if test == "games_howell" && field.starts_with("ci") {
                1e-6 * x.abs().max(1.0)
            } else if field.starts_with('p') {
                1e-8 * x.abs().max(1e-12)
            } else {
                1e-10 * x.abs().max(1e-12)
            };
            assert!((g - x).abs() <= scale, "{test}.{field}: got {g}, R gives {x} ({got})");
        }
    }
    want.len()
}

fn analyze(data: &str, design: &str, subject: &str, factor: &str, metrics: &str, out: &Path, extra: &[&str]) -> Value {
    let path = fixture(data);
    let mut args = analyze_args(s(&path), design, subject, factor, metrics);
    args.extend(["--out", s(out), "--quiet"]);
    args.extend_from_slice(extra);
    ok(&study(&args), &format!("study analyze {data} {}", extra.join(" ")));
    results(out)
}

#[test]
fn within_friedman_pairwise_wilcoxon_and_residual_normality_match_r() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("w");
    let res = analyze("within.csv", "within", "participant", "personality", "score,second", &out, &["--nonparametric"]);
    assert_eq!(agrees(&res, "friedman"), 2);
    assert_eq!(agrees(&res, "pairwise_wilcoxon"), 12);
    assert_eq!(agrees(&res, "shapiro"), 8);
    // the parametric tests are still there, unchanged in kind
    let tests: Vec<&str> = res["analyses"].as_array().unwrap().iter().map(|r| r["test"].as_str().unwrap()).collect();
    assert!(tests.contains(&"rm_anova") && tests.contains(&"tukey"));
    let f = matching(&res, &expected("friedman")[0]);
    assert_eq!(f["method"], Value::Null, "Friedman's record has no method field");
    let pw = matching(&res, &expected("pairwise_wilcoxon")[0]);
    assert_eq!((pw["method"].as_str(), pw["adjust"].as_str()), (Some("exact"), Some("holm")));
    // the report: the APA strings and a Q–Q plot per metric and level
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Rank tests (nonparametric)") && md.contains("Assumption checks"), "{md}");
    assert!(md.contains("χ²(3) = 6.10, p = .107, W = 0.17"), "Friedman's APA string: {md}");
    for level in ["patient", "impatient", "leader", "follower"] {
        let png = out.join(format!("figures/qq_score_{level}.png"));
        assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG", "{}", png.display());
    }
}

#[test]
fn between_two_levels_mann_whitney_and_levene_match_r() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("b2");
    let res = analyze("between2.csv", "between", "participant", "condition", "meets", &out, &["--tests", "both"]);
    assert_eq!(agrees(&res, "mann_whitney"), 1);
    assert_eq!(agrees(&res, "levene"), 2);
    let mw = matching(&res, &expected("mann_whitney")[0]);
    assert!(mw["cles"].as_f64().is_some() && mw["method"].is_string());
}

#[test]
fn between_three_levels_kruskal_dunn_games_howell_match_r() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("b3");
    let res = analyze("between3.csv", "between", "id", "group", "y", &out, &["--tests", "both"]);
    assert_eq!(agrees(&res, "kruskal"), 1);
    assert_eq!(agrees(&res, "dunn"), 3);
    assert_eq!(agrees(&res, "games_howell"), 3);
    assert_eq!(agrees(&res, "levene"), 2);
    assert_eq!(agrees(&res, "shapiro"), 3);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("p(Holm)") || md.contains("p (Holm)"), "{md}");
}

#[test]
fn the_default_is_the_parametric_family_byte_for_byte_and_nonparametric_alone_has_no_anova() {
    let tmp = tempfile::tempdir().unwrap();
    let (plain, param, rank) = (tmp.path().join("a"), tmp.path().join("b"), tmp.path().join("c"));
    analyze("within.csv", "within", "participant", "personality", "score", &plain, &[]);
    analyze("within.csv", "within", "participant", "personality", "score", &param, &["--tests", "parametric"]);
    assert_eq!(std::fs::read(plain.join("results.json")).unwrap(), std::fs::read(param.join("results.json")).unwrap());
    let res =
        analyze("within.csv", "within", "participant", "personality", "score", &rank, &["--tests", "nonparametric"]);
    let tests: Vec<&str> = res["analyses"].as_array().unwrap().iter().map(|r| r["test"].as_str().unwrap()).collect();
    assert!(tests.contains(&"friedman") && !tests.contains(&"rm_anova") && !tests.contains(&"shapiro"), "{tests:?}");
    // --nonparametric and --tests together are a usage error
    let data = fixture("within.csv");
    let mut args = analyze_args(s(&data), "within", "participant", "personality", "score");
    let d = tmp.path().join("d");
    args.extend(["--nonparametric", "--tests", "both", "--out", s(&d)]);
    assert_eq!(study(&args).status.code(), Some(2));
}

/// A copy of the shipped handover study that asks for both families.
fn both_families(dir: &Path) -> PathBuf {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml");
    let text = std::fs::read_to_string(shipped).unwrap();
    let from = "describe_levels = [\"baseline\"]";
    assert!(text.contains(from));
    let path = dir.join("ranks.toml");
    std::fs::write(&path, text.replacen(from, &format!("tests = [\"parametric\", \"nonparametric\"]\n{from}"), 1))
        .unwrap();
    path
}

#[test]
fn a_study_file_asking_for_the_rank_tests_runs_them_and_power_and_check_track_them() {
    let tmp = tempfile::tempdir().unwrap();
    let file = both_families(tmp.path());
    let run = tmp.path().join("run");
    ok(&study(&["run", s(&file), "--n", "8", "--quiet", "--out", s(&run)]), "study run");
    let res = results(&run);
    let count = |t: &str| res["analyses"].as_array().unwrap().iter().filter(|r| r["test"] == t).count();
    assert_eq!(count("friedman"), 11, "one Friedman test per metric");
    assert_eq!(count("pairwise_wilcoxon"), 11 * 6);
    assert!(count("shapiro") > 0 && count("rm_anova") == 11);

    let power = tmp.path().join("power");
    ok(&study(&["power", s(&file), "--n", "6,9", "--reps", "12", "--quiet", "--out", s(&power)]), "study power");
    let csv = std::fs::read_to_string(power.join("power.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.iter().filter(|r| r[1] == "friedman" && r[5] == "p").count(), 22);
    assert_eq!(rows.iter().filter(|r| r[1] == "pairwise_wilcoxon" && r[5] == "p_adj").count(), 2 * 11 * 6);
    assert_eq!(rows.iter().filter(|r| r[1] == "rm_anova").count(), 22, "the parametric tests on the same cohorts");
    assert!(power.join("power_rank_tests.png").is_file() && power.join("power_curve.png").is_file());

    // study check writes a baseline with the rank tests and passes against it
    let baseline = tmp.path().join("ranks.json");
    ok(&study(&["check", s(&file), "--run", s(&run), "--baseline", s(&baseline), "--update"]), "check --update");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&baseline).unwrap()).unwrap();
    assert!(doc["analyses"].as_array().unwrap().iter().any(|r| r["test"] == "friedman"));
    ok(&study(&["check", s(&file), "--run", s(&run), "--baseline", s(&baseline)]), "check");
    let seeds = study(&["check", s(&file), "--seeds", "1..3"]);
    ok(&seeds, "check --seeds");
    let text = String::from_utf8_lossy(&seeds.stdout);
    assert!(text.contains("friedman[stability]") && text.contains("pairwise_wilcoxon[stability: "), "{text}");
}
