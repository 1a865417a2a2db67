//! Bounded time and memory: inputs that once ran for minutes, aborted or
//! exhausted memory are refused up front with a message that says what
//! would fit, or finish in seconds. Every case runs under a time limit, the
//! memory cases under an address-space limit too, so the old behaviour
//! (a hang, an abort, a kill) fails the test instead of the machine.

use crate::common;
use common::{study_limited, LimitedOutput, Limits};
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

fn path(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// A long-format CSV at `file`: `subjects` participants × `levels` levels
/// (within: every participant at every level) or `subjects` participants at
/// each level (between), with a metric `y` that varies.
fn long_csv(file: &Path, within: bool, levels: usize, subjects: usize) {
    let mut text = String::from("s,f,y\n");
    let mut noise = common::SplitMix64(levels as u64);
    for l in 0..levels {
        for s in 0..subjects {
            let subject = if within { s } else { l * subjects + s };
            text.push_str(&format!("p{subject},L{l},{:.6}\n", noise.unit() + 0.01 * l as f64));
        }
    }
    std::fs::write(file, text).unwrap();
}

fn analyze(data: &Path, design: &str, out: &Path, limits: Limits) -> LimitedOutput {
    let args = [
        "analyze",
        path(data),
        "--design",
        design,
        "--subject",
        "s",
        "--factor",
        "f",
        "--metrics",
        "y",
        "--out",
        path(out),
        "--quiet",
    ];
    study_limited(&args, None, limits)
}

/// Asserts a clean refusal: exit code 2, one `error:` line containing
/// every one of `needles`, within the limits.
fn refused(o: &LimitedOutput, needles: &[&str]) {
    let stderr = o.stderr();
    assert!(!o.timed_out, "timed out after {:?}: {stderr}", o.elapsed);
    assert_eq!(o.code(), Some(2), "{stderr}");
    assert!(stderr.starts_with("error: ") && stderr.trim_end().lines().count() == 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "missing {needle:?} in: {stderr}");
    }
}

/// Asserts a success within the limits.
fn succeeded(o: &LimitedOutput) {
    assert!(!o.timed_out, "timed out after {:?}: {}", o.elapsed, o.stderr());
    assert_eq!(o.code(), Some(0), "{}", o.stderr());
}

fn results(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap()
}

fn count_tests(doc: &serde_json::Value, test: &str) -> usize {
    doc["analyses"].as_array().unwrap().iter().filter(|r| r["test"] == test).count()
}

#[test]
fn a_within_factor_with_many_levels_runs_the_anova_and_leaves_out_the_pairs_with_a_note() {
    // 300 levels: 44 850 Tukey pairs, each a studentized-range integral (a minute before)
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("many.csv");
    long_csv(&data, true, 300, 3);
    let out = tmp.path().join("rep");
    let o = analyze(&data, "within", &out, Limits::seconds(60).memory_mib(2048));
    succeeded(&o);
    let doc = results(&out);
    assert_eq!(count_tests(&doc, "rm_anova"), 1);
    assert_eq!(count_tests(&doc, "descriptives"), 300);
    assert_eq!(count_tests(&doc, "tukey"), 0);
    let notes = doc["notes"].to_string();
    assert!(notes.contains("'f' has 300 levels") && notes.contains("at most 50 levels"), "{notes}");
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("44850 pairwise (Tukey) comparisons were left out"));
}

#[test]
fn at_the_post_hoc_bound_every_pair_is_compared_in_seconds() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("fifty.csv");
    long_csv(&data, true, 50, 3);
    let out = tmp.path().join("rep");
    let o = analyze(&data, "within", &out, Limits::seconds(60).memory_mib(2048));
    succeeded(&o);
    assert_eq!(count_tests(&results(&out), "tukey"), 50 * 49 / 2);
}

#[test]
fn a_between_factor_with_many_groups_is_analysed_without_its_pairs_in_bounded_memory() {
    // 1000 groups × 3 rows: 499 500 Tukey–Kramer pairs before (2000 groups took more than 3 GB)
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("groups.csv");
    long_csv(&data, false, 1000, 3);
    let out = tmp.path().join("rep");
    let o = analyze(&data, "between", &out, Limits::seconds(60).memory_mib(2048));
    succeeded(&o);
    let doc = results(&out);
    assert_eq!((count_tests(&doc, "anova"), count_tests(&doc, "welch_anova"), count_tests(&doc, "tukey")), (1, 1, 0));
    let size: u64 = common::files(&out).values().map(|b| b.len() as u64).sum();
    assert!(size < 20 << 20, "the report takes {size} bytes");
}

#[test]
fn a_factor_with_more_levels_than_the_bound_is_refused_naming_the_factor_the_count_and_the_limit() {
    // 20 000 within levels needed k × k matrices of 3.2 GB each and aborted
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("huge.csv");
    long_csv(&data, true, 20_000, 2);
    let out = tmp.path().join("rep");
    let o = analyze(&data, "within", &out, Limits::seconds(60).memory_mib(2048));
    refused(&o, &["factor 'f' has 20000 levels", "at most 1000 levels"]);
    assert!(!out.exists());
    let data = tmp.path().join("groups.csv");
    long_csv(&data, false, 2000, 3);
    let o = analyze(&data, "between", &out, Limits::seconds(60).memory_mib(2048));
    refused(&o, &["factor 'f' has 2000 levels", "at most 1000 levels"]);
}

#[test]
fn threads_are_capped_at_a_small_multiple_of_the_cores_in_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let out = tmp.path().join("out");
    let limits = || Limits::seconds(20).memory_mib(4096);
    let commands: [Vec<&str>; 4] = [
        vec!["run", path(&handover), "--out", path(&out), "--quiet"],
        vec!["check", path(&handover)],
        vec!["check", path(&handover), "--seeds", "1..3"],
        vec!["power", path(&handover), "--n", "5", "--reps", "2", "--out", path(&out), "--quiet"],
    ];
    for command in commands {
        let mut args = command.clone();
        args.extend(["--threads", "100000"]);
        let o = study_limited(&args, None, limits());
        refused(&o, &["--threads 100000", "at most"]);
        assert!(!out.exists(), "{command:?} left {out:?}");
    }
    // the cap itself is accepted
    let cap = (4 * std::thread::available_parallelism().map_or(1, usize::from)).to_string();
    let o = study_limited(&["run", path(&handover), "--out", path(&out), "--quiet", "--threads", &cap], None, limits());
    succeeded(&o);
}

/// `study power STUDY --n 5 --reps 4 --shard SHARD --threads 1 --out OUT`.
fn power_shard(study: &Path, shard: &str, out: &Path) -> LimitedOutput {
    let args = [
        "power",
        path(study),
        "--n",
        "5",
        "--reps",
        "4",
        "--shard",
        shard,
        "--threads",
        "1",
        "--out",
        path(out),
        "--quiet",
    ];
    study_limited(&args, None, Limits::seconds(30).memory_mib(2048))
}

#[test]
fn more_shards_than_replications_are_refused_before_anything_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let out = tmp.path().join("shards");
    let o = power_shard(&handover, "0/18446744073709551615", &out);
    refused(&o, &["18446744073709551615 shards for 4 replications"]);
    assert!(!out.exists());
}

/// `bytes` of a `.part` file with its JSON header edited by `edit`.
fn tampered(bytes: &[u8], edit: impl Fn(&mut serde_json::Value)) -> Vec<u8> {
    let magic = study::power::partial::MAGIC.len();
    let len = u64::from_le_bytes(bytes[magic..magic + 8].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[magic + 8..magic + 8 + len]).unwrap();
    edit(&mut header);
    let json = serde_json::to_vec(&header).unwrap();
    let mut out = bytes[..magic].to_vec();
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(&bytes[magic + 8 + len..]);
    out
}

#[test]
fn a_tampered_part_header_is_refused_before_the_merge_allocates_by_it() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let shard = tmp.path().join("shard");
    let o = power_shard(&handover, "0/2", &shard);
    succeeded(&o);
    let bytes = std::fs::read(shard.join("power-shard-0-of-2.part")).unwrap();
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let edits: [(&str, Edit, &str); 3] = [
        ("count", Box::new(|h| h["shard"]["count"] = serde_json::json!(u64::MAX)), "shard 0/18446744073709551615"),
        (
            "count and reps",
            Box::new(|h| {
                h["shard"]["count"] = serde_json::json!(u64::MAX);
                h["sweep"]["reps"] = serde_json::json!(u64::MAX);
            }),
            "18446744073709551615 replications",
        ),
        ("index", Box::new(|h| h["shard"]["index"] = serde_json::json!(7)), "shard 7/2"),
    ];
    for (what, edit, message) in edits {
        let dir = tmp.path().join(what.replace(' ', "-"));
        std::fs::create_dir(&dir).unwrap();
        let part = dir.join("power-shard-0-of-2.part");
        std::fs::write(&part, tampered(&bytes, edit)).unwrap();
        let merged = tmp.path().join("merged");
        let o = study_limited(
            &["power", "--merge", path(&dir), "--out", path(&merged), "--quiet"],
            None,
            Limits::seconds(20).memory_mib(2048),
        );
        refused(&o, &["power-shard-0-of-2.part", message]);
        assert!(!merged.exists(), "{what}");
    }
}

/// The shipped handover study with `replace` applied (pairs of old, new).
fn handover_with(dir: &Path, name: &str, replace: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(shipped("handover.toml")).unwrap();
    for (old, new) in replace {
        assert!(text.contains(old), "{old}");
        text = text.replacen(old, new, 1);
    }
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
fn a_cohort_too_large_for_memory_is_refused_with_the_n_that_fits() {
    let tmp = tempfile::tempdir().unwrap();
    let handover = shipped("handover.toml");
    let out = tmp.path().join("out");
    // the documented cap, 10⁶ participants, needs about 175 GB
    let o = study_limited(
        &["run", path(&handover), "--n", "1000000", "--out", path(&out), "--quiet"],
        None,
        Limits::seconds(20).memory_mib(2048),
    );
    refused(&o, &["handover.toml", "1000000 participants", "in memory", "at most", "participants fit"]);
    assert!(!out.exists());
}

#[test]
fn a_power_sweep_whose_cohorts_do_not_fit_in_memory_is_refused_before_it_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    for name in ["handover.toml", "transparency.toml"] {
        let file = shipped(name);
        // two workers, each holding one cohort of 10⁶ participants
        let o = study_limited(
            &[
                "power",
                path(&file),
                "--n",
                "15,1000000",
                "--reps",
                "2",
                "--threads",
                "2",
                "--out",
                path(&out),
                "--quiet",
            ],
            None,
            Limits::seconds(20).memory_mib(1024),
        );
        refused(&o, &[name, "--n 1000000", "in memory", "2 cohorts at a time", "participants fit"]);
        assert!(!out.exists(), "{name}: nothing written");
    }
}

#[test]
fn every_episode_q_tables_of_many_episodes_are_refused_by_validate_and_run_alike() {
    let tmp = tempfile::tempdir().unwrap();
    let file = handover_with(
        tmp.path(),
        "long.toml",
        &[("episodes = 11", "episodes = 100000"), ("qtables = \"final\"", "qtables = \"every_episode\"")],
    );
    let out = tmp.path().join("out");
    let validate = study_limited(&["validate", path(&file)], None, Limits::seconds(20).memory_mib(2048));
    refused(&validate, &["long.toml", "in memory", "episodes per run with 15 participants", "every_episode"]);
    let run = study_limited(
        &["run", path(&file), "--out", path(&out), "--quiet"],
        None,
        Limits::seconds(20).memory_mib(2048),
    );
    refused(&run, &["long.toml", "in memory", "episodes per run with 15 participants"]);
    assert_eq!(validate.stderr(), run.stderr(), "validate accepts exactly what run accepts");
    assert!(!out.exists());
}

#[test]
fn check_seeds_keeps_a_summary_not_every_seed_s_results() {
    // 1500 seeds of a 4-participant cohort: before, every seed's results stayed in memory
    // (370 KB each, 560 MB in all) and ran out of the address-space limit; now 45 MB
    let tmp = tempfile::tempdir().unwrap();
    let file = handover_with(
        tmp.path(),
        "small.toml",
        &[
            // the `[study]` line, not the comment above it that also says n = 15
            ("\nn = 15\n", "\nn = 4\n"),
            ("qtables = \"final\"", "qtables = \"none\""),
            ("episode_metrics = true", "episode_metrics = false"),
        ],
    );
    let o = study_limited(
        &["check", path(&file), "--seeds", "0..1500", "--threads", "2"],
        None,
        Limits::seconds(120).memory_mib(400),
    );
    succeeded(&o);
    assert!(o.stdout().contains("rm_anova"), "{}", o.stdout());
}

/// A report folder whose `results.json` names `levels` levels (descriptives
/// for every one), written from a small analysis.
fn report_with_levels(dir: &Path, levels: usize) -> PathBuf {
    let data = dir.join("small.csv");
    long_csv(&data, true, 3, 4);
    let out = dir.join("rep");
    succeeded(&analyze(&data, "within", &out, Limits::seconds(30)));
    let mut doc = results(&out);
    let names: Vec<String> = (0..levels).map(|l| format!("L{l}")).collect();
    let template = doc["analyses"].as_array().unwrap().iter().find(|r| r["test"] == "descriptives").unwrap().clone();
    let mut analyses: Vec<serde_json::Value> = names
        .iter()
        .map(|l| {
            let mut r = template.clone();
            r["level"] = serde_json::json!(l);
            r
        })
        .collect();
    analyses.extend(doc["analyses"].as_array().unwrap().iter().filter(|r| r["test"] != "descriptives").cloned());
    doc["levels"] = serde_json::json!(names);
    doc["analyses"] = serde_json::json!(analyses);
    std::fs::write(out.join("results.json"), serde_json::to_vec(&doc).unwrap()).unwrap();
    out
}

#[test]
fn a_results_file_with_many_levels_is_rendered_and_checked_in_linear_time() {
    let tmp = tempfile::tempdir().unwrap();
    // 100 000 levels: more than two minutes before (quadratic lookups of levels), seconds now
    let out = report_with_levels(tmp.path(), 100_000);
    let o = study_limited(&["report", path(&out), "--quiet"], None, Limits::seconds(90).memory_mib(4096));
    assert!(!o.timed_out, "study report timed out: {}", o.stderr());
    assert!(!o.stderr().contains("panicked"), "{}", o.stderr());
    let baseline = tmp.path().join("baseline.json");
    let handover = shipped("handover.toml");
    let args = ["check", path(&handover), "--run", path(&out), "--baseline", path(&baseline), "--update"];
    let o = study_limited(&args, None, Limits::seconds(60).memory_mib(4096));
    succeeded(&o);
    let args = ["check", path(&handover), "--run", path(&out), "--baseline", path(&baseline)];
    let o = study_limited(&args, None, Limits::seconds(60).memory_mib(4096));
    succeeded(&o);
}
