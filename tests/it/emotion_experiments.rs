//! The emotion study's other experiments, each a study file that extends
//! `studies/emotion.toml`: the events experiment (fig. 6, table 2; its
//! tables `event_intervals`, `durations` and `tables/table2.csv`), the
//! demanding arena (fig. 7, fig. 8: a robot can move between its lamps)
//! and the ablations (the hand-crafted controller triggered at every step
//! cannot keep its energy). The runs are shortened copies that extend the
//! shipped files, so they test the shipped values; the learners' levels are
//! not asserted (they are predictions, see the README).

use std::path::Path;

use crate::common::{ok, study_in};

/// `NAME.toml` in `dir`, extending the shipped `studies/emotion/BASE.toml`
/// with `changes`.
fn extending(dir: &Path, name: &str, base: &str, changes: &str) -> String {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/emotion").join(format!("{base}.toml"));
    let text = format!("extends = \"{}\"\n[study]\nname = \"{name}\"\n{changes}", base.display());
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
    format!("{name}.toml")
}

/// The rows of CSV `path` as maps from column to cell.
fn csv(path: &Path) -> Vec<std::collections::BTreeMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().expect("a header").split(',').map(str::to_string).collect();
    lines.map(|l| header.iter().cloned().zip(l.split(',').map(str::to_string)).collect()).collect()
}

fn num(row: &std::collections::BTreeMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap_or_else(|_| panic!("{column} = {:?}", row[column]))
}

#[test]
fn the_events_experiment_writes_its_intervals_durations_and_table_2() {
    let d = tempfile::tempdir().unwrap();
    let file = extending(
        d.path(),
        "events_short",
        "emotion_events",
        "n = 4\n[emotion.protocol]\nevents = 600\nperiod_events = 10\n",
    );
    ok(study_in(d.path(), &["run", &file, "--out", "out", "--quiet"]));
    let out = d.path().join("out");
    assert!(!out.join("data/periods.csv").exists(), "the events experiment has intervals, not periods");
    let trials = csv(&out.join("data/trials.csv"));
    let durations = csv(&out.join("data/durations.csv"));
    let intervals = csv(&out.join("data/event_intervals.csv"));
    assert_eq!(durations.len(), 4);
    assert_eq!(intervals.len(), 4 * 60, "60 intervals of 10 events per trial");
    for (t, d) in trials.iter().zip(&durations) {
        assert_eq!(
            (&t["controller"], &t["trial"], &t["total_steps"]),
            (&d["controller"], &d["trial"], &d["total_steps"])
        );
        assert_eq!(num(t, "events"), 600.0);
        let mine: Vec<_> = intervals.iter().filter(|r| r["trial"] == t["trial"]).collect();
        let within: f64 = mine.iter().map(|r| num(r, "steps_in_interval")).sum();
        let last = mine.last().expect("intervals");
        assert_eq!(num(last, "interval"), 60.0);
        assert_eq!(num(last, "steps_cumulative"), num(t, "total_steps"), "the last interval ends the trial");
        // The first interval starts at step 1.
        assert_eq!(within, num(t, "total_steps"), "the intervals cover the trial");
        if t["controller"] == "interval_triggered" {
            // every 35 steps after the first step's selection: 35 · events + 1 steps
            assert_eq!(num(t, "total_steps"), 35.0 * 600.0 + 1.0);
            assert!(mine.iter().skip(1).all(|r| num(r, "steps_in_interval") == 350.0), "10 events of 35 steps");
        }
    }
    let table2 = csv(&out.join("tables/table2.csv"));
    let interval = table2.iter().find(|r| r["controller"] == "interval_triggered").expect("a row");
    assert!((num(interval, "total_steps_millions") - 0.021001).abs() < 1e-12, "{interval:?}");
    assert_eq!(num(interval, "paper_millions"), 1.05);
    // The curves are over event intervals, and the report labels the measures.
    let curves = csv(&out.join("tables/learning_curves.csv"));
    assert!(curves.iter().all(|r| r["x_kind"] == "event_interval"));
    assert!(out.join("figures/emotion/learning_curves.png").exists());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("| Steps run | total_steps | steps;"), "the measures are labelled");
    assert!(report.contains("| Collisions | collisions_pct | % of steps;"), "the measures are labelled");
}

/// The `[study]` rest, levels, analysis levels, contrast and protocol of a
/// short two-level variant.
fn two_levels(n: usize, a: &str, b: &str, protocol: &str) -> String {
    let levels = format!("[\"{a}\", \"{b}\"]");
    format!(
        "n = {n}\n[study.conditions]\nlevels = {levels}\n[analysis]\nlevels = {levels}\n\
         [emotion.contrast]\na = \"{a}\"\nb = \"{b}\"\n[emotion.protocol]\n{protocol}"
    )
}

#[test]
fn in_the_demanding_arena_the_robot_moves_between_the_lamps() {
    let d = tempfile::tempdir().unwrap();
    let changes =
        two_levels(6, "hand_crafted", "random", "steps = 40_000\nperiod = 1_000\nsummary_periods = [21, 40]\n");
    let file = extending(d.path(), "demanding_short", "emotion_demanding", &changes);
    ok(study_in(d.path(), &["run", &file, "--out", "out", "--quiet"]));
    let trials = csv(&d.path().join("out/data/trials.csv"));
    for t in &trials {
        // The first layout trapped every robot beside a ring: no source
        // eaten, standing still, energy 0.
        let (sources, still) = (num(t, "sources_used"), num(t, "still_share"));
        match t["controller"].as_str() {
            "random" => assert!(sources >= 0.3 && still < 0.7, "random trial {}: {t:?}", t["trial"]),
            _ => assert!(sources > 1.0 && num(t, "energy") > 0.3, "hand-crafted trial {}: {t:?}", t["trial"]),
        }
    }
}

/// The ablation level triggers its rules at every step. The paper's finding
/// for it ("a trapped robot which is incapable of maintaining its energy")
/// does not reproduce since avoid-obstacles turns on the spot after a bump
/// (the README's ablation table), so only the mechanism is asserted here.
#[test]
fn the_hand_crafted_controller_of_the_every_step_ablation_triggers_at_every_step() {
    let d = tempfile::tempdir().unwrap();
    let changes = two_levels(6, "hand_crafted_every_step", "random", "steps = 30_000\nperiod = 500\n");
    let file = extending(d.path(), "ablation_short", "emotion_ablations", &changes);
    ok(study_in(d.path(), &["run", &file, "--out", "out", "--quiet"]));
    let trials = csv(&d.path().join("out/data/trials.csv"));
    let every_step: Vec<_> = trials.iter().filter(|t| t["controller"] == "hand_crafted_every_step").collect();
    assert_eq!(every_step.len(), 3, "{trials:?}");
    for t in every_step {
        assert_eq!(num(t, "events_pct"), 100.0, "{t:?}");
        assert_eq!(num(t, "steps_per_event"), 1.0, "{t:?}");
    }
}
