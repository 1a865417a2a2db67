//! Sweeps split over processes as a cluster job array runs them: `study
//! power`, `study check --seeds` and `study run` as 3 shards started in
//! parallel into one shared folder, `study merge DIR`, and the merge
//! compared byte for byte with the unsharded run; `--shard slurm` from the
//! job array's environment. All of it from an empty folder with the
//! shipped study by name, as an installed binary is used.

use std::path::Path;
use std::process::{Command, Output, Stdio};

use crate::common::files;

/// Starts `study args` in `dir` with the extra environment `env`.
fn spawn(dir: &Path, args: &[&str], env: &[(&str, String)]) -> std::process::Child {
    let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
    command.args(args).current_dir(dir).stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        command.env(k, v);
    }
    command.spawn().expect("the binary starts")
}

fn ok(out: Output) -> String {
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn study_in(dir: &Path, args: &[&str]) -> String {
    ok(spawn(dir, args, &[]).wait_with_output().expect("the binary finishes"))
}

/// Runs shards 0, 1 and 2 of `args` at once (`--shard I/3`, or `--shard
/// slurm` with the job array's variables when `slurm`), all into one folder.
fn three_shards(dir: &Path, args: &[&str], slurm: bool) {
    let children: Vec<_> = (0..3)
        .map(|i| {
            let mut a: Vec<String> = args.iter().map(|s| s.to_string()).collect();
            let env = if slurm {
                a.extend(["--shard".into(), "slurm".into()]);
                vec![
                    ("SLURM_ARRAY_TASK_ID", (i + 1).to_string()),
                    ("SLURM_ARRAY_TASK_MIN", "1".to_string()),
                    ("SLURM_ARRAY_TASK_COUNT", "3".to_string()),
                ]
            } else {
                a.extend(["--shard".into(), format!("{i}/3")]);
                Vec::new()
            };
            let a: Vec<&str> = a.iter().map(String::as_str).collect();
            spawn(dir, &a, &env)
        })
        .collect();
    for child in children {
        ok(child.wait_with_output().expect("a shard finishes"));
    }
}

fn same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>(), "the same files");
    for (name, bytes) in &fa {
        assert!(bytes == &fb[name], "{} differs between {} and {}", name.display(), a.display(), b.display());
    }
}

#[test]
fn a_sharded_power_sweep_merges_to_the_unsharded_bytes() {
    let d = tempfile::tempdir().unwrap();
    let sweep = ["power", "handover", "--n", "6,8", "--reps", "10", "--seed", "5", "--quiet"];
    let mut single = sweep.to_vec();
    single.extend(["--out", "single"]);
    study_in(d.path(), &single);
    let mut shard = sweep.to_vec();
    shard.extend(["--out", "shards"]);
    three_shards(d.path(), &shard, false);
    let parts: Vec<_> = files(&d.path().join("shards")).into_keys().collect();
    assert!(parts.iter().any(|p| p.ends_with("power-shard-2-of-3.part")), "{parts:?}");
    let text = study_in(d.path(), &["merge", "shards", "--out", "merged"]);
    assert!(text.contains("Report written to merged"), "{text}");
    same_files(&d.path().join("single"), &d.path().join("merged"));
    // `power --merge` still adds the same shards up.
    study_in(d.path(), &["power", "--merge", "shards", "--out", "merged2", "--quiet"]);
    same_files(&d.path().join("single"), &d.path().join("merged2"));
}

#[test]
fn a_sharded_seed_sweep_merges_to_the_unsharded_bytes() {
    let d = tempfile::tempdir().unwrap();
    let single = study_in(d.path(), &["check", "handover.toml", "--seeds", "0..7", "--out", "seeds"]);
    let expected = std::fs::read(d.path().join("seeds/seeds.csv")).unwrap();
    std::fs::remove_dir_all(d.path().join("seeds")).unwrap();
    // The shards take their number from a Slurm array numbered from 1.
    three_shards(d.path(), &["check", "handover.toml", "--seeds", "0..7", "--out", "seeds"], true);
    assert!(!d.path().join("seeds/seeds.csv").exists(), "shards write only their own part");
    let merged = study_in(d.path(), &["merge", "seeds"]);
    assert_eq!(merged, single, "the printed summary");
    assert!(std::fs::read(d.path().join("seeds/seeds.csv")).unwrap() == expected, "seeds.csv");
}

#[test]
fn a_sharded_run_merges_to_the_unsharded_report() {
    let d = tempfile::tempdir().unwrap();
    let single = study_in(d.path(), &["run", "handover", "--n", "5", "--out", "report"]);
    std::fs::rename(d.path().join("report"), d.path().join("single")).unwrap();
    three_shards(d.path(), &["run", "handover", "--n", "5", "--out", "shards", "--quiet"], false);
    let merged = study_in(d.path(), &["merge", "shards", "--out", "report"]);
    assert_eq!(merged, single, "the printed summary");
    same_files(&d.path().join("single"), &d.path().join("report"));
}

#[test]
fn merge_refuses_missing_or_mixed_shards() {
    let d = tempfile::tempdir().unwrap();
    study_in(d.path(), &["check", "handover", "--seeds", "0..4", "--out", "s", "--shard", "0/2"]);
    let out = spawn(d.path(), &["merge", "s"], &[]).wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("shards missing from the merge: 1/2"), "{e}");
    study_in(d.path(), &["power", "handover", "--n", "6", "--reps", "4", "--out", "s", "--shard", "0/2", "--quiet"]);
    let out = spawn(d.path(), &["merge", "s"], &[]).wait_with_output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.code() == Some(2) && e.contains("merge one sweep at a time"), "{e}");
    let out = spawn(d.path(), &["check", "handover", "--seeds", "0..4", "--out", "t", "--shard", "slurm"], &[])
        .wait_with_output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.code() == Some(2) && e.contains("SLURM_ARRAY_TASK_ID is not set"), "{e}");
}

/// The "done when", in one empty folder: the shipped studies by
/// name, a study file written to edit and run, completions, the schema,
/// and sharded `check --seeds` and `power` merging to the unsharded bytes.
#[test]
fn done_when_from_an_empty_folder() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    assert!(study_in(dir, &["list"]).lines().any(|l| l.starts_with("handover ")));
    study_in(dir, &["run", "handover.toml", "--quiet"]);
    assert!(dir.join("reports/handover/results.json").is_file());
    study_in(dir, &["init", "transparency", "my.toml"]);
    study_in(dir, &["run", "my.toml", "--quiet"]);
    assert!(dir.join("reports/transparency/results.json").is_file());
    assert!(study_in(dir, &["completions", "bash"]).contains("_study()"));
    let schema: serde_json::Value = serde_json::from_str(&study_in(dir, &["schema"])).expect("JSON");
    assert!(schema["properties"]["transparency"].is_object());
    let seeds = study_in(dir, &["check", "my.toml", "--seeds", "0..4", "--out", "one"]);
    for i in 0..2 {
        study_in(dir, &["check", "my.toml", "--seeds", "0..4", "--out", "two", "--shard", &format!("{i}/2")]);
    }
    assert_eq!(study_in(dir, &["merge", "two"]).replace("two/", "one/"), seeds);
    assert!(std::fs::read(dir.join("one/seeds.csv")).unwrap() == std::fs::read(dir.join("two/seeds.csv")).unwrap());
    let power = ["power", "my.toml", "--n", "12", "--reps", "6", "--quiet"];
    study_in(dir, &[&power[..], &["--out", "p1"]].concat());
    for i in 0..2 {
        study_in(dir, &[&power[..], &["--out", "p2", "--shard", &format!("{i}/2")]].concat());
    }
    study_in(dir, &["merge", "p2", "--out", "p3", "--quiet"]);
    same_files(&dir.join("p1"), &dir.join("p3"));
}
