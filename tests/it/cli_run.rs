//! `study run` driven as a user runs it: determinism across thread counts,
//! seed and n overrides, and clear errors for bad study files.

use crate::common;
use common::{files, study};
use std::path::{Path, PathBuf};
use std::process::Output;

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

fn run_ok(args: &[&str]) -> Output {
    let o = study(args);
    assert!(o.status.success(), "study {}: {}", args.join(" "), String::from_utf8_lossy(&o.stderr));
    o
}

fn results(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn the_same_seed_gives_the_same_bytes_for_any_thread_count() {
    for name in ["handover.toml", "transparency.toml"] {
        let tmp = tempfile::tempdir().unwrap();
        let study_file = shipped(name);
        let s = study_file.to_str().unwrap();
        let (one, two) = (tmp.path().join("one"), tmp.path().join("two"));
        run_ok(&["run", s, "--threads", "1", "--quiet", "--out", one.to_str().unwrap()]);
        run_ok(&["run", s, "--threads", "2", "--quiet", "--out", two.to_str().unwrap()]);
        let (a, b) = (files(&one), files(&two));
        assert!(a.keys().any(|p| p.starts_with("data")), "{name}: data tables written");
        assert!(a.contains_key(Path::new("results.json")));
        assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "{name}: same files");
        for (path, bytes) in &a {
            assert!(bytes == &b[path], "{name}: {} differs between 1 and 2 threads", path.display());
        }
        // A second run over the previous report gives the same bytes again.
        run_ok(&["run", s, "--threads", "2", "--quiet", "--out", one.to_str().unwrap()]);
        assert_eq!(files(&one), a, "{name}: rerun identical");
    }
}

#[test]
fn seed_and_n_override_the_study_file() {
    let tmp = tempfile::tempdir().unwrap();
    let study_file = shipped("handover.toml");
    let s = study_file.to_str().unwrap();
    let (base, other) = (tmp.path().join("base"), tmp.path().join("other"));
    run_ok(&["run", s, "--quiet", "--out", base.to_str().unwrap()]);
    run_ok(&["run", s, "--quiet", "--seed", "7", "--n", "20", "--out", other.to_str().unwrap()]);
    let (r1, r2) = (results(&base), results(&other));
    assert_eq!(r1["n_subjects"], 15);
    assert_eq!(r2["n_subjects"], 20);
    assert_eq!(r2["run"]["seed"], 7);
    assert_eq!(r2["run"]["n"], 20);
    let f = |r: &serde_json::Value| {
        r["analyses"].as_array().unwrap().iter().find(|a| a["test"] == "rm_anova").unwrap()["F"].clone()
    };
    assert_ne!(f(&r1), f(&r2), "another seed gives another cohort");
    let runs = std::fs::read_to_string(other.join("data/runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 20 * 5, "20 participants × (baseline + 4 personalities)");
}

#[test]
fn the_handover_run_writes_the_paper_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let study_file = shipped("handover.toml");
    let o = run_ok(&["run", study_file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    for metric in ["performance_rate", "stability", "avg_action_consistency"] {
        assert!(stdout.contains(metric), "table III lists {metric}: {stdout}");
    }
    let table3 = std::fs::read_to_string(out.join("tables/table3.csv")).unwrap();
    assert_eq!(table3.lines().next().unwrap(), "metric,df_gg,df1_gg,df2_gg,mse,F,p,sig");
    assert_eq!(table3.lines().count(), 12, "eleven metrics");
    let patterns = std::fs::read_to_string(out.join("tables/interaction_patterns.csv")).unwrap();
    assert_eq!(patterns.lines().next().unwrap(), "personality,pattern,count");
    assert!(patterns.contains("impatient,robot_drops_object,"));
    assert!(patterns.contains("patient,human_takes_object_with_force,"));
    let runs = std::fs::read_to_string(out.join("data/runs.csv")).unwrap();
    assert_eq!(
        runs.lines().next().unwrap(),
        "participant,order,personality,performance_rate,cumulative_reward,total_strategy_changes,stability,fluency_score,\
         patient_impatient_score,leader_follower_score,avg_entropy,avg_qgap,avg_convergence,avg_action_consistency"
    );
    let r = results(&out);
    let kinds: Vec<&str> = r["analyses"].as_array().unwrap().iter().map(|a| a["test"].as_str().unwrap()).collect();
    for kind in
        ["rm_anova", "tukey", "pearson", "spearman", "correlation_matrix", "interaction_pattern", "descriptives"]
    {
        assert!(kinds.contains(&kind), "results.json has {kind}");
    }
    let baseline = r["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| a["test"] == "descriptives" && a["level"] == "baseline")
        .count();
    assert_eq!(baseline, 11, "the baseline run is reported descriptively for every metric");
    assert_eq!(r["run"]["study_sha256"].as_str().unwrap().len(), 64);
}

fn broken_study(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(shipped("handover.toml")).unwrap();
    assert!(text.contains(from), "the shipped file contains {from:?}");
    let path = dir.join("broken.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path).unwrap().lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn a_bad_study_file_names_the_file_the_field_and_the_line_and_loses_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    run_ok(&["run", shipped("handover.toml").to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    let before = files(&out);

    let typo = broken_study(tmp.path(), "episodes = 11", "episodez = 11");
    let o = study(&["run", typo.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    let line = line_of(&typo, "episodez");
    assert!(e.contains("broken.toml") && e.contains("episodez") && e.contains(&format!(":{line}")), "{e}");

    let range = broken_study(tmp.path(), "\nn = 15\n", "\nn = 0\n");
    let o = study(&["run", range.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("broken.toml") && e.contains("study.n") && !e.contains("panicked"), "{e}");

    let o = study(&["run", "no/such/study.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/study.toml"));

    assert_eq!(files(&out), before, "the previous report is intact");
}
