//! `study power` and `study check --seeds` track the log-rank test of the
//! times to an event and Fisher's exact / χ² tests of the binary outcomes,
//! in the form of several factors (kitchen: per between factor and over the
//! cells) and the one-factor form (transparency with outcomes added): each
//! tracked p is the p `study run` reports for the same cohort, the existing
//! rows stay byte-identical, and the output does not depend on the thread
//! count or a split into shards. A within design's `binary` columns get
//! McNemar's test / Cochran's Q in `study analyze` (against R's values,
//! tests/reference/mcnemar.R) and are tracked by the sweep.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::study;
use study::analysis::design::readable;
use study::power::outcomes::OutcomeTests;
use study::power::{replication_seed, Outcome};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(o: &std::process::Output, what: &str) -> String {
    assert!(o.status.success(), "{what}: {}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)).unwrap()
}

/// The shipped kitchen study with a short reference agent (the analysed
/// sessions are the shipped ones); `outcomes: false` drops its survival and
/// binary entries.
fn kitchen(dir: &Path, outcomes: bool) -> PathBuf {
    let mut text = shipped("kitchen.toml")
        .replacen("reference_episodes = 5000", "reference_episodes = 40", 1)
        .replacen("reference_seeds = 20", "reference_seeds = 2", 1);
    if !outcomes {
        let from = text.find("survival = [{").unwrap();
        let to = text[from..].find("conf_level").unwrap() + from;
        text.replace_range(from..to, "");
    }
    let path = dir.join(if outcomes { "kitchen.toml" } else { "kitchen_plain.toml" });
    std::fs::write(&path, text).unwrap();
    path
}

/// The shipped transparency study (one between factor) with a time to an
/// event and two binary outcomes.
fn transparency(dir: &Path) -> PathBuf {
    let from = "conf_level = 0.95\n";
    let extra = "survival = [{ time = \"attempts_to_solve\", event = \"switched_strategy\" }]\n\
                 binary = [\"switched_strategy\", \"understood_next_move\"]\n";
    let path = dir.join("transparency.toml");
    std::fs::write(&path, shipped("transparency.toml").replacen(from, &format!("{from}{extra}"), 1)).unwrap();
    path
}

/// The tracked outcome tests of replication `r` of size `n` of the study
/// in `file`, with their outcomes.
fn tracked(file: &Path, n: usize, r: usize) -> (u64, Vec<(study::power::PowerTest, Outcome)>) {
    let study_file = study::models::registry::load_study_profile(file, None).unwrap();
    let model = study::commands::power::cohort(&study_file).unwrap();
    let outcomes = OutcomeTests::of_file(&study_file).expect("the plan has outcomes");
    let seed = replication_seed(study_file.study.seed, n, r);
    let table = model.table(seed, n).unwrap();
    let tests = outcomes.tests(&table).unwrap();
    let mut out = Vec::new();
    outcomes.evaluate(&table, &tests, &mut out);
    assert_eq!(out.len(), tests.len());
    (seed, tests.into_iter().zip(out).collect())
}

/// Every tracked p equals the p of the record `study run` writes for the
/// same cohort (`--seed` the replication's seed, `--n` its size).
fn same_as_the_run(file: &Path, n: usize, r: usize, dir: &Path) -> Vec<study::power::PowerTest> {
    let (seed, tracked) = tracked(file, n, r);
    let out = dir.join(format!("run-{r}"));
    let seed_s = seed.to_string();
    let n_s = n.to_string();
    ok(&study(&["run", s(file), "--seed", &seed_s, "--n", &n_s, "--quiet", "--out", s(&out)]), "study run");
    let res: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let records = res["analyses"].as_array().unwrap();
    let mut found = 0;
    for (test, outcome) in &tracked {
        let what = format!("{} of {} by {}", test.analysis.name, test.metric, test.a);
        let record = records.iter().find(|x| {
            x["test"] == test.analysis.name
                && x["metric"] == test.metric.as_str()
                && readable(x["effect"].as_str().unwrap_or_default()) == test.a
        });
        match record {
            Some(record) => {
                let p = record["p"].as_f64().unwrap();
                assert_eq!(p.to_bits(), outcome.p.to_bits(), "{what}");
                found += 1;
            }
            // a test the run leaves out with a note (say a log-rank test without events) fails
            None => assert!(outcome.p.is_nan(), "{what}: not in the run, yet p = {}", outcome.p),
        }
    }
    assert!(2 * found >= tracked.len(), "{found} of {} tests in the run", tracked.len());
    tracked.into_iter().map(|(t, _)| t).collect()
}

#[test]
fn kitchen_tracks_the_runs_log_rank_fisher_and_chi_square_p_values() {
    let tmp = tempfile::tempdir().unwrap();
    let file = kitchen(tmp.path(), true);
    let tests = same_as_the_run(&file, 16, 2, tmp.path());
    let names: Vec<String> = tests.iter().map(|t| format!("{} {} {}", t.analysis.name, t.metric, t.a)).collect();
    for want in [
        "logrank actions_to_first_goal gaze",
        "logrank actions_to_first_goal undo",
        "logrank actions_to_first_goal gaze × undo",
        "fisher_exact first_goal_reached gaze",
        "chi_square first_goal_reached gaze × undo",
        "fisher_exact quit undo",
        "chi_square learned undo",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
    }
    // two groups: Fisher and χ²; the four cells: χ² only
    assert_eq!(tests.len(), 3 + 3 * (2 + 2 + 1));
    assert!(!names.iter().any(|n| n.starts_with("fisher_exact") && n.ends_with("gaze × undo")));
}

#[test]
fn transparency_one_factor_tracks_the_runs_p_values() {
    let tmp = tempfile::tempdir().unwrap();
    let file = transparency(tmp.path());
    let tests = same_as_the_run(&file, 24, 1, tmp.path());
    let names: Vec<String> = tests.iter().map(|t| format!("{} {} {}", t.analysis.name, t.metric, t.a)).collect();
    assert_eq!(
        names,
        [
            "logrank attempts_to_solve condition",
            "fisher_exact switched_strategy condition",
            "chi_square switched_strategy condition",
            "fisher_exact understood_next_move condition",
            "chi_square understood_next_move condition",
        ]
    );
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `study power` of `file` (`sweep` arguments) on one thread and on two,
/// and as two shards merged: the same bytes; returns power.csv.
fn power_is_deterministic(file: &Path, sweep: &[&str], dir: &Path) -> String {
    let run = |name: &str, extra: &[&str]| -> PathBuf {
        let out = dir.join(name);
        let mut args = vec!["power", s(file)];
        args.extend(sweep);
        args.extend(extra);
        args.extend(["--quiet", "--out", s(&out)]);
        ok(&study(&args), name);
        out
    };
    let one = run("one", &["--threads", "1"]);
    let two = run("two", &["--threads", "2"]);
    let shards = dir.join("shards");
    for i in 0..2 {
        let spec = format!("{i}/2");
        let mut args = vec!["power", s(file)];
        args.extend(sweep);
        args.extend(["--shard", &spec, "--quiet", "--out", s(&shards)]);
        ok(&study(&args), "shard");
    }
    let merged = dir.join("merged");
    ok(&study(&["power", "--merge", s(&shards), "--out", s(&merged)]), "merge");
    for f in ["power.csv", "power.json", "power_curve.png", "power_outcomes.png"] {
        assert_eq!(read(&one.join(f)), read(&two.join(f)), "{f}: 1 and 2 threads differ");
        assert_eq!(read(&one.join(f)), read(&merged.join(f)), "{f}: merged shards differ");
    }
    String::from_utf8(read(&one.join("power.csv"))).unwrap()
}

#[test]
fn kitchen_power_adds_outcome_rows_keeps_the_others_and_is_deterministic() {
    let tmp = tempfile::tempdir().unwrap();
    let file = kitchen(tmp.path(), true);
    let sweep = ["--n", "12,16", "--reps", "4", "--seed", "5"];
    let csv = power_is_deterministic(&file, &sweep, &tmp.path().join("with"));
    for row in [
        "12,logrank,actions_to_first_goal,gaze,,p,4,",
        "16,logrank,actions_to_first_goal,gaze × undo,,p,4,",
        "16,fisher_exact,quit,gaze,,p,4,",
        "12,chi_square,learned,gaze × undo,,p,4,",
    ] {
        assert!(csv.contains(row), "{row} in\n{csv}");
    }
    // the rows of the plan without outcomes are the same bytes
    let plain = kitchen(tmp.path(), false);
    let out = tmp.path().join("plain");
    let mut args = vec!["power", s(&plain)];
    args.extend(sweep);
    args.extend(["--quiet", "--out", s(&out)]);
    ok(&study(&args), "power without outcomes");
    let before = String::from_utf8(read(&out.join("power.csv"))).unwrap();
    let kept: Vec<&str> = csv
        .lines()
        .filter(|l| !l.contains(",logrank,") && !l.contains(",fisher_exact,") && !l.contains(",chi_square,"))
        .collect();
    assert_eq!(kept, before.lines().collect::<Vec<_>>());
    assert!(!out.join("power_outcomes.png").exists(), "no outcome figure without outcomes");
    // the printed summary lists them
    let mut args = vec!["power", s(&file), "--n", "12", "--reps", "2", "--out"];
    let printed = tmp.path().join("printed");
    args.push(s(&printed));
    let text = ok(&study(&args), "power summary");
    assert!(text.contains("logrank actions_to_first_goal: gaze × undo (p)"), "{text}");
    assert!(text.contains("fisher_exact first_goal_reached: gaze (p)"), "{text}");
}

#[test]
fn one_factor_power_tracks_the_outcomes_deterministically() {
    let tmp = tempfile::tempdir().unwrap();
    let file = transparency(tmp.path());
    let csv = power_is_deterministic(&file, &["--n", "8,12", "--reps", "4", "--seed", "9"], tmp.path());
    for row in [
        "8,welch_t,",
        "12,logrank,attempts_to_solve,condition,,p,4,",
        "12,fisher_exact,switched_strategy,condition,,p,4,",
    ] {
        assert!(csv.contains(row), "{row} in\n{csv}");
    }
}

#[test]
fn check_seeds_tracks_the_outcome_tests_and_shards() {
    let tmp = tempfile::tempdir().unwrap();
    let file = kitchen(tmp.path(), true);
    let one = tmp.path().join("one");
    ok(&study(&["check", s(&file), "--seeds", "0..3", "--threads", "1", "--out", s(&one)]), "check --seeds");
    let csv = String::from_utf8(read(&one.join("seeds.csv"))).unwrap();
    for key in [
        "logrank[actions_to_first_goal; gaze]",
        "logrank[actions_to_first_goal; gaze:undo]",
        "fisher_exact[first_goal_reached; gaze: off − on]",
        "chi_square[quit; gaze:undo]",
    ] {
        assert!(csv.contains(key), "{key} in\n{csv}");
    }
    let two = tmp.path().join("two");
    ok(&study(&["check", s(&file), "--seeds", "0..3", "--threads", "2", "--out", s(&two)]), "check --seeds, 2 threads");
    assert_eq!(read(&two.join("seeds.csv")), csv.as_bytes());
    let shards = tmp.path().join("shards");
    for i in 0..2 {
        let spec = format!("{i}/2");
        ok(&study(&["check", s(&file), "--seeds", "0..3", "--out", s(&shards), "--shard", &spec]), "seed shard");
    }
    ok(&study(&["merge", s(&shards)]), "merge");
    assert_eq!(read(&shards.join("seeds.csv")), csv.as_bytes());
    // the one-factor form as well
    let file = transparency(tmp.path());
    let out = tmp.path().join("transparency");
    ok(&study(&["check", s(&file), "--seeds", "0..2", "--out", s(&out)]), "check --seeds transparency");
    let csv = String::from_utf8(read(&out.join("seeds.csv"))).unwrap();
    assert!(csv.contains("logrank[attempts_to_solve; condition]"), "{csv}");
    assert!(csv.contains("fisher_exact[understood_next_move; condition: C1 − C2]"), "{csv}");
}
