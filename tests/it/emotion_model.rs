//! The emotion study: the quick configuration runs end to end,
//! the same seed gives the same bytes whatever the thread count, a trial's
//! rows do not depend on the cohort, the tables of the contract are written,
//! and bad study files are clear errors.

use std::path::Path;

use study::models::emotion::{simulate, EmotionStudy};
use study::models::parse_study;

const QUICK: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/emotion_quick.toml"));
const MAIN: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/emotion.toml"));

fn quick() -> EmotionStudy {
    let file = parse_study(QUICK, Path::new("tests/fixtures/emotion_quick.toml")).expect("quick study parses");
    EmotionStudy::from_file(&file).expect("resolves")
}

/// The quick study with `from` replaced by `to`, parsed.
fn edited(from: &str, to: &str) -> Result<study::config::StudyFile, String> {
    assert!(QUICK.contains(from), "{from}");
    parse_study(&QUICK.replacen(from, to, 1), Path::new("quick.toml")).map_err(|e| e.to_string())
}

#[test]
fn the_shipped_studies_parse_and_resolve() {
    for (name, text) in [
        ("studies/emotion.toml", MAIN),
        (
            "studies/emotion/emotion_events.toml",
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/emotion/emotion_events.toml")),
        ),
        (
            "studies/emotion/emotion_demanding.toml",
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/emotion/emotion_demanding.toml")),
        ),
    ] {
        let file = parse_study(text, Path::new(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let s = EmotionStudy::from_file(&file).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(s.levels.len() >= 2);
    }
}

#[test]
fn same_seed_same_rows_for_any_thread_count_and_cohort_size() {
    let mut s = quick();
    s.model.protocol.steps = 6_000;
    s.model.protocol.period = 2_000;
    s.model.protocol.summary_periods = [2, 3];
    let one = simulate(&s, 5, 4, Some(1)).expect("simulates");
    let two = simulate(&s, 5, 4, Some(2)).expect("simulates");
    let j = |o: &study::models::emotion::rows::EmotionOutput| {
        serde_json::to_string(&(&o.trials, &o.periods, &o.triggers, &o.trace)).expect("serialises")
    };
    assert_eq!(j(&one), j(&two));
    let fewer = simulate(&s, 5, 2, Some(2)).expect("simulates");
    assert_eq!(&one.trials[..2], &fewer.trials[..]);
    let other = simulate(&s, 6, 4, Some(2)).expect("simulates");
    assert_ne!(one.trials, other.trials);
    // shape: one trial row per trial, 3 periods each, controllers in level order
    assert_eq!(one.trials.len(), 4);
    assert_eq!(one.periods.len(), 12);
    let names: Vec<&str> = one.trials.iter().map(|t| t.controller.as_str()).collect();
    assert_eq!(names, ["hand_crafted", "event_triggered", "interval_triggered", "random"]);
    // the random controller triggers every step but the first; the interval one every 35
    let random = &one.periods[9..12];
    assert!(
        random.iter().skip(1).all(|p| p.events == 2_000),
        "{:?}",
        random.iter().map(|p| p.events).collect::<Vec<_>>()
    );
    let interval: u64 = one.periods[6..9].iter().map(|p| p.events).sum();
    assert_eq!(interval, 5_999 / 35);
    for p in &one.periods {
        let shares = p.share_happiness + p.share_sadness + p.share_fear + p.share_anger + p.share_neutral;
        assert!((shares - 1.0).abs() < 1e-9);
        assert!((p.share_avoid + p.share_seek + p.share_wall - 1.0).abs() < 1e-9);
        assert!((0.0..=1.0).contains(&p.energy) && p.reinforcement.abs() <= 1.0);
        assert!(p.collisions >= p.bump_onsets && p.collisions >= p.food_bumps);
    }
    // random: its reinforcement equals its event reinforcement up to the first step
    let r = &one.trials[3];
    assert!((r.reinforcement - r.event_reinforcement.expect("events")).abs() < 0.01, "{r:?}");
}

#[test]
fn study_run_writes_the_contract_tables_and_figures() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("report");
    let path = dir.path().join("quick.toml");
    let text = QUICK
        .replace("steps = 60_000", "steps = 20_000")
        .replace("summary_periods = [4, 6]", "summary_periods = [1, 2]");
    std::fs::write(&path, text).expect("writes");
    let run = crate::common::study(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    for f in [
        "data/trials.csv",
        "data/periods.csv",
        "data/triggers.csv",
        "data/trace.csv",
        "tables/table1.csv",
        "tables/contrast.csv",
        "tables/learning_curves.csv",
        "figures/emotion/learning_curves.png",
        "figures/emotion/arena.png",
        "results.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let trials = std::fs::read_to_string(out.join("data/trials.csv")).expect("reads");
    let header = trials.lines().next().expect("header");
    for c in [
        "experiment",
        "controller",
        "trial",
        "reinforcement",
        "event_reinforcement",
        "energy",
        "collisions_pct",
        "events_pct",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c} not in {header}");
    }
    let table1 = std::fs::read_to_string(out.join("tables/table1.csv")).expect("reads");
    assert!(table1.contains("event_triggered,energy,") && table1.contains(",0.63,0.01"), "{table1}");
    let png = crate::common::decode(&out.join("figures/emotion/learning_curves.png"));
    assert!(png.distinct_colours() > 5);
}

#[test]
fn bad_study_files_are_clear_errors() {
    let cases = [
        ("period = 10_000", "period = 7_000", "emotion.protocol.period"),
        ("summary_periods = [4, 6]", "summary_periods = [4, 9]", "emotion.protocol.summary_periods"),
        ("interval = 35,", "interval = 0,", "emotion.controllers.interval_triggered.interval"),
        ("levels = [\"hand_crafted\",", "levels = [\"hand_made\",", "no controller \"hand_made\""),
        ("lamps = [[90.0, 90.0],", "lamps = [[1600.0, 90.0],", "emotion.arena.lamps[0]"),
        ("gamma = 0.9 ", "gamma = 1.0 ", "emotion.learner.gamma"),
        ("a = \"event_triggered\"", "a = \"events\"", "emotion.contrast.a"),
        ("sensors_deg = [[90, 90], ", "sensors_deg = [", "emotion.robot.sensors_deg"),
    ];
    for (from, to, needle) in cases {
        let err = edited(from, to).expect_err(to);
        assert!(err.contains(needle), "{to}: {err}");
    }
    // an arena with no free place to start is refused before simulating
    let file = edited("start_clearance_mm = 50.0", "start_clearance_mm = 5000.0").expect("parses");
    let err = EmotionStudy::from_file(&file).expect_err("no start");
    assert!(err.to_string().contains("start_clearance_mm"), "{err}");
}
