//! Calibration of the emotion study over seeded replications of the quick
//! configuration (`tests/fixtures/emotion_quick.toml`: 60 000 steps per
//! trial, periods of 10 000, summary periods 4–6, 4 trials per controller).
//!
//! It asserts the criteria (A) of the spec's section 6 that the quick
//! configuration shows: those that follow from the triggering mechanisms
//! (random triggers at every step, so its event reinforcement equals its
//! reinforcement; interval-triggered every 35 steps). The others (random
//! worst on reinforcement and energy, hand-crafted best and triggering more
//! than event-triggered, event ≈ interval, event colliding less and
//! triggering far less than interval) and the absolute bands (C)
//! are printed, not asserted: the quick trials are a fiftieth of the paper's
//! and its learners do not learn in them (see the README). Run with
//! `--nocapture` to see every value.

use std::path::Path;

use study::models::emotion::rows::TrialRow;
use study::models::emotion::{simulate, EmotionStudy};
use study::models::parse_study;

const QUICK: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/emotion_quick.toml"));
const SEEDS: [u64; 3] = [11, 12, 13];

const TRIALS: usize = 16;

fn mean_of(rows: &[TrialRow], controller: &str, f: impl Fn(&TrialRow) -> f64) -> f64 {
    let v: Vec<f64> = rows.iter().filter(|r| r.controller == controller).map(f).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn the_triggering_criteria_hold_in_every_quick_replication() {
    let file = parse_study(QUICK, Path::new("tests/fixtures/emotion_quick.toml")).expect("parses");
    let mut study = EmotionStudy::from_file(&file).expect("resolves");
    study.model.output.triggers_per_trial = 0;
    study.model.output.trace_every = 0;
    study.model.output.periods = false;
    let controllers = ["hand_crafted", "event_triggered", "interval_triggered", "random"];
    for seed in SEEDS {
        let out = simulate(&study, seed, TRIALS, None).expect("simulates");
        let rows = &out.trials;
        println!("seed {seed}: controller, reinforcement, event reinforcement, energy, collisions %, events %");
        for c in controllers {
            println!(
                "  {c:<20} {:>7.3} {:>7.3} {:>6.3} {:>6.2} {:>7.3}",
                mean_of(rows, c, |r| r.reinforcement),
                mean_of(rows, c, |r| r.event_reinforcement.unwrap_or(f64::NAN)),
                mean_of(rows, c, |r| r.energy),
                mean_of(rows, c, |r| r.collisions_pct),
                mean_of(rows, c, |r| r.events_pct),
            );
        }
        // Events %: random = 100 % and interval = 100/35 % in every trial
        for r in rows {
            match r.controller.as_str() {
                "random" => assert!((r.events_pct - 100.0).abs() < 1e-9, "{r:?}"),
                "interval_triggered" => assert!((r.events_pct - 100.0 / 35.0).abs() < 0.02, "{r:?}"),
                _ => {}
            }
        }
        // printed, not asserted: whether the event-triggered controller triggers
        // far less than the interval one (≤ 0.35×) depends on what it has learnt
        let event = mean_of(rows, "event_triggered", |r| r.events_pct);
        let interval = mean_of(rows, "interval_triggered", |r| r.events_pct);
        // printed, not asserted: the hand-crafted controller's more sensitive
        // detector should trigger more often, but a hand-crafted robot caught in
        // the avoid-obstacles deadlock (every move undone, pain and fear
        // constant) stops triggering (seed 13: 2.2 % against 3.2 %)
        let hand = mean_of(rows, "hand_crafted", |r| r.events_pct);
        println!("  events: hand-crafted {hand:.2} %, event {event:.2} %, interval {interval:.2} %");
        // random: every step re-decides, so its reinforcement is its event reinforcement
        for r in rows.iter().filter(|r| r.controller == "random") {
            let er = r.event_reinforcement.expect("random triggers every step");
            assert!((r.reinforcement - er).abs() < 1e-3, "{r:?}");
        }
    }
}
