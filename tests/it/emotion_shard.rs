//! The emotion study split by trials: `simulate_range` slices stack to the
//! whole cohort's rows, and `study run --shard I/N` parts merge (`study
//! merge`) into exactly the bytes of the unsharded report.

use std::path::Path;

use study::models::emotion::{simulate, simulate_range, EmotionStudy};
use study::models::parse_study;

use crate::common::{files, study};

const QUICK: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/emotion_quick.toml"));

/// The quick study at 8 000 steps per trial (periods of 2 000).
fn short() -> String {
    QUICK
        .replace("steps = 60_000", "steps = 8_000")
        .replace("period = 10_000", "period = 2_000")
        .replace("summary_periods = [4, 6]", "summary_periods = [3, 4]")
}

#[test]
fn stacked_trial_ranges_are_the_whole_cohort() {
    let file = parse_study(&short(), Path::new("short.toml")).expect("parses");
    let s = EmotionStudy::from_file(&file).expect("resolves");
    let whole = simulate(&s, 9, 8, Some(2)).expect("simulates");
    let a = simulate_range(&s, 9, 0..3, Some(1)).expect("first slice");
    let b = simulate_range(&s, 9, 3..8, Some(2)).expect("second slice");
    let mut stacked = a.clone();
    stacked.trials.extend(b.trials);
    stacked.periods.extend(b.periods);
    stacked.triggers.extend(b.triggers);
    stacked.trace.extend(b.trace.clone());
    assert_eq!(stacked.trials, whole.trials);
    assert_eq!(stacked.periods, whole.periods);
    assert_eq!(stacked.triggers, whole.triggers);
    assert_eq!(stacked.trace, whole.trace, "the trace (trial 0) goes with the first slice");
    assert!(!a.trace.is_empty() && b.trace.is_empty());
}

#[test]
fn a_sharded_run_merges_to_the_bytes_of_the_unsharded_one() {
    let d = tempfile::tempdir().expect("temp dir");
    let path = d.path().join("short.toml");
    std::fs::write(&path, short()).expect("writes");
    let p = path.to_str().unwrap();
    let single = d.path().join("single");
    let run = study(&["run", p, "--out", single.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let parts = d.path().join("parts");
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = study(&["run", p, "--out", parts.to_str().unwrap(), "--shard", &shard, "--quiet"]);
        assert!(o.status.success(), "shard {shard}: {}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = d.path().join("merged");
    let o = study(&["merge", parts.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (files(&single), files(&merged));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>(), "the same files");
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{} differs between the unsharded and the merged report", name.display());
    }
}
