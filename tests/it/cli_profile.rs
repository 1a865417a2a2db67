//! Study-file profiles: `[profile.NAME]` tables override the file's fields
//! with `--profile NAME` (run, check, power, validate); the profile's name
//! is recorded only when one is used; errors name the profile's field and
//! line, and an unknown profile lists the file's.

use std::path::Path;

use serde_json::Value;

use crate::common::{fails, ok, study_in};

const PROFILES: &str = "
[profile.quick.study]
n = 4
seed = 99

[profile.quick.handover.task]
time_limit = 30.0

[profile.tiny.study]
n = 2
";

/// `my.toml`: the shipped handover study with [`PROFILES`] appended.
fn with_profiles(dir: &Path, extra: &str) -> String {
    ok(study_in(dir, &["init", "handover", "my.toml"]));
    let mut text = std::fs::read_to_string(dir.join("my.toml")).unwrap();
    text.push_str(extra);
    std::fs::write(dir.join("my.toml"), &text).unwrap();
    text
}

fn results(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap()
}

#[test]
fn a_profile_overrides_fields_and_is_recorded_only_when_used() {
    let d = tempfile::tempdir().unwrap();
    let text = with_profiles(d.path(), PROFILES);
    assert!(text.contains("time_limit = 60.0"), "the handover task has a time limit");
    let v = ok(study_in(d.path(), &["validate", "my.toml"]));
    assert!(v.contains("profiles: quick, tiny"), "{v}");
    ok(study_in(d.path(), &["run", "my.toml", "--profile", "quick", "--out", "quick", "--quiet"]));
    let quick = results(&d.path().join("quick"));
    assert_eq!(quick["run"]["profile"], "quick");
    assert_eq!(quick["run"]["n"], 4);
    assert_eq!(quick["run"]["seed"], 99);
    ok(study_in(d.path(), &["run", "my.toml", "--n", "4", "--out", "plain", "--quiet"]));
    let plain = results(&d.path().join("plain"));
    assert!(plain["run"].get("profile").is_none(), "no profile, no field: {}", plain["run"]);
    assert_ne!(plain["run"]["seed"], 99, "the file's own seed");
    // The same file without its profiles gives the same results as the file
    // without a [profile] table (only the hash of the text differs).
    let bare = tempfile::tempdir().unwrap();
    ok(study_in(bare.path(), &["init", "handover", "my.toml"]));
    ok(study_in(bare.path(), &["run", "my.toml", "--n", "4", "--out", "plain", "--quiet"]));
    assert_eq!(results(&bare.path().join("plain"))["analyses"], plain["analyses"]);
    // check and power take the profile too.
    let p = ok(study_in(d.path(), &["power", "my.toml", "--profile", "tiny", "--n", "3", "--reps", "4", "--quiet"]));
    assert!(p.is_empty(), "{p}");
    let power: Value =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("reports/handover-power/power.json")).unwrap())
            .unwrap();
    assert_eq!(power["sweep"]["profile"], "tiny");
    let s = ok(study_in(d.path(), &["check", "my.toml", "--profile", "tiny", "--seeds", "0..2"]));
    assert!(s.contains("n = 2 per seed"), "{s}");
    let e = fails(study_in(d.path(), &["check", "my.toml", "--profile", "quick"]));
    assert!(e.contains("handover-quick.json"), "a profile's baseline is its own: {e}");
}

#[test]
fn an_unknown_profile_lists_the_files_profiles() {
    let d = tempfile::tempdir().unwrap();
    with_profiles(d.path(), PROFILES);
    let e = fails(study_in(d.path(), &["run", "my.toml", "--profile", "quik"]));
    assert!(e.contains("no profile \"quik\"") && e.contains("quick, tiny"), "{e}");
    assert!(e.contains("did you mean \"quick\""), "{e}");
    let e = fails(study_in(d.path(), &["run", "handover", "--profile", "quick"]));
    assert!(e.contains("has no profiles"), "{e}");
}

#[test]
fn errors_in_a_profile_name_its_field_and_line() {
    let d = tempfile::tempdir().unwrap();
    let text = with_profiles(d.path(), "\n[profile.bad.study]\nn = 0\n");
    let line = text.lines().position(|l| l == "n = 0").unwrap() + 1;
    let e = fails(study_in(d.path(), &["run", "my.toml", "--profile", "bad"]));
    assert!(e.contains("`profile.bad.study.n`") && e.contains(&format!(":{line}:")), "{e}");
    // validate checks every profile.
    let e = fails(study_in(d.path(), &["validate", "my.toml"]));
    assert!(e.contains("`profile.bad.study.n`"), "{e}");
    // A misspelt key in a profile is an unknown field at its line.
    let d = tempfile::tempdir().unwrap();
    let text = with_profiles(d.path(), "\n[profile.typo.study]\nepisode = 3\n");
    let line = text.lines().position(|l| l == "episode = 3").unwrap() + 1;
    let e = fails(study_in(d.path(), &["run", "my.toml", "--profile", "typo"]));
    assert!(e.contains("unknown field `episode`") && e.contains(&format!(":{line}:")), "{e}");
}
