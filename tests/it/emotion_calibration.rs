//! Calibration of the emotion study over seeded replications of the main
//! experiment (`studies/emotion.toml` with the quick profile's 3 trials per
//! controller) at 1 200 000 steps per trial (60 periods of 20 000, table 1
//! over periods 31–60 as in the paper). The learners need about
//! 250 000–1 000 000 steps before their reinforcement rises (the curves of
//! the full-length run), so the quick profile's 300 000 steps are too short
//! for anything that needs learning; 1 200 000 steps is the shortest length
//! at which both learners have learned in every replication (3 × 12 trials,
//! about 43 M simulated steps, some 45 s of CPU).
//!
//! The open environment and behaviour values were tuned on the random and
//! hand-crafted controllers only (see the study file), so the learners'
//! values are predictions. Asserted here, in every replication, is what
//! reproduces of criteria (A) and (B) of the spec's section 6: the
//! triggering mechanisms (random every step, its event reinforcement equal
//! to its reinforcement; interval every 35 steps; the hand-crafted detector,
//! ξ = 1.5, triggering more than the event one, ξ = 2); random worst on
//! reinforcement (< −0.2) and energy (< 0.1, below every other controller);
//! the hand-crafted controller best on reinforcement (ahead of both learners
//! by ≥ 0.05) and its event reinforcement below its reinforcement (its
//! triggers fire "when something goes wrong"), as the event-triggered
//! learner's is; both learners learn (reinforcement ≥ random's + 0.4); the
//! event-triggered robot collides less than the interval-triggered one
//! (ratio ≤ 0.7); and its events fall as it learns (periods 1–5 against
//! 56–60). What does not reproduce (the hand-crafted controller best
//! on energy and colliding more than the learners, random colliding most,
//! the event-triggered controller triggering far less than the interval
//! one, and event ≈ interval on reinforcement and energy: it holds at this
//! length, within ±0.1, but not at full length, where most interval robots
//! have come to roam between the lamps, 2.5 sources per period against 1.6
//! here, at a lower energy) is printed with
//! the absolute bands (C), not asserted; the README gives the causes. Run
//! with `--nocapture` to see every value.

use std::path::Path;

use study::models::emotion::rows::TrialRow;
use study::models::emotion::{simulate, EmotionStudy};
use study::models::registry::load_study_profile;

const SEEDS: [u64; 3] = [1, 2, 3];

fn mean_of(rows: &[TrialRow], controller: &str, f: impl Fn(&TrialRow) -> f64) -> f64 {
    let v: Vec<f64> = rows.iter().filter(|r| r.controller == controller).map(f).collect();
    v.iter().sum::<f64>() / v.len() as f64
}

/// Table 1 of the paper (Results): reinforcement, event reinforcement,
/// energy, collisions %, events %.
const PAPER: [(&str, [f64; 5]); 4] = [
    ("hand_crafted", [0.34, -0.03, 0.83, 3.0, 6.1]),
    ("event_triggered", [0.24, 0.04, 0.63, 0.6, 0.5]),
    ("interval_triggered", [0.21, 0.20, 0.62, 1.7, 2.7]),
    ("random", [-0.38, -0.38, 0.02, 5.6, 100.0]),
];

/// Their printed ± (reinforcement, event reinforcement, energy, collisions, events).
const PAPER_HALF: [[f64; 5]; 4] = [
    [0.01, 0.02, 0.01, 0.8, 1.6],
    [0.01, 0.02, 0.01, 0.3, 0.0],
    [0.03, 0.03, 0.04, 0.1, 0.0],
    [0.01, 0.01, 0.01, 1.2, 0.0],
];

#[test]
fn what_reproduces_holds_in_every_seeded_replication() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/emotion.toml");
    let file = load_study_profile(&path, Some("quick")).expect("the quick profile loads");
    let mut study = EmotionStudy::from_file(&file).expect("resolves");
    study.model.protocol.steps = 1_200_000;
    study.model.protocol.period = 20_000;
    for seed in SEEDS {
        replication(&mut study, seed, file.study.n);
    }
}

/// The main experiment as shipped (4 × 30 trials × 3 000 000 steps, about
/// 6 minutes of CPU) at the study's seed: the same assertions hold at full
/// length. `cargo test --release --test it emotion_calibration:: --
/// --ignored --nocapture`.
#[test]
#[ignore = "the full main experiment: about 6 CPU-minutes"]
fn what_reproduces_holds_at_full_length() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/emotion.toml");
    let file = load_study_profile(&path, None).expect("the study loads");
    let mut study = EmotionStudy::from_file(&file).expect("resolves");
    replication(&mut study, file.study.seed, file.study.n);
}

/// Simulates `n` trials of `study` with `seed`, prints table 1 beside the
/// paper's with the bands (C), and asserts what reproduces.
/// (Triggers and trace are not written: they do not change the trials.)
fn replication(study: &mut EmotionStudy, seed: u64, n: usize) {
    study.model.output.triggers_per_trial = 0;
    study.model.output.trace_every = 0;
    let out = simulate(study, seed, n, None).expect("simulates");
    let rows = &out.trials;
    let m = |c: &str, f: fn(&TrialRow) -> f64| mean_of(rows, c, f);
    println!("seed {seed}: controller, reinforcement, event reinforcement, energy, collisions %, events % (paper)");
    for (c, paper) in PAPER {
        println!(
            "  {c:<20} {:>7.3} {:>7.3} {:>6.3} {:>6.2} {:>7.3}   ({:.2} {:.2} {:.2} {:.1} {:.1})",
            m(c, |r| r.reinforcement),
            m(c, |r| r.event_reinforcement.unwrap_or(f64::NAN)),
            m(c, |r| r.energy),
            m(c, |r| r.collisions_pct),
            m(c, |r| r.events_pct),
            paper[0],
            paper[1],
            paper[2],
            paper[3],
            paper[4],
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
    // random: every step re-decides, so its reinforcement is its event reinforcement
    for r in rows.iter().filter(|r| r.controller == "random") {
        let er = r.event_reinforcement.expect("random triggers every step");
        assert!((r.reinforcement - er).abs() < 1e-3, "{r:?}");
    }
    let (hand, event, interval) = ("hand_crafted", "event_triggered", "interval_triggered");
    let reinf = |c: &str| m(c, |r| r.reinforcement);
    let energy = |c: &str| m(c, |r| r.energy);
    let collisions = |c: &str| m(c, |r| r.collisions_pct);
    let event_reinf = |c: &str| m(c, |r| r.event_reinforcement.unwrap_or(f64::NAN));
    // A: random worst on reinforcement and energy
    assert!(reinf("random") < -0.2, "seed {seed}: random reinforcement");
    assert!(energy("random") < 0.1, "seed {seed}: random energy");
    for c in [hand, event, interval] {
        assert!(energy("random") < energy(c), "seed {seed}: random energy vs {c}");
        assert!(reinf("random") < reinf(c), "seed {seed}: random reinforcement vs {c}");
    }
    // A: the hand-crafted controller best on reinforcement
    for c in [event, interval] {
        let d = reinf(hand) - reinf(c);
        assert!(d >= 0.05, "seed {seed}: hand-crafted − {c} reinforcement {d:.3}");
    }
    // B: both learners learn
    for c in [event, interval] {
        let d = reinf(c) - reinf("random");
        assert!(d >= 0.4, "seed {seed}: {c} − random reinforcement {d:.3}");
    }
    // A: the event-triggered robot collides less than the interval-triggered one
    let ratio = collisions(event) / collisions(interval);
    assert!(ratio <= 0.7, "seed {seed}: collisions event / interval {ratio:.2}");
    let d_r = reinf(event) - reinf(interval);
    let d_e = energy(event) - energy(interval);
    // B: the event-triggered controller's events fall as it learns
    // (periods 1–5 against 56–60, over its trials)
    let events_in = |from: usize, to: usize| {
        let v: Vec<f64> = out
            .periods
            .iter()
            .filter(|p| p.controller == event && (from..=to).contains(&p.period))
            .map(|p| p.events_pct)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (early, late) = (events_in(1, 5), events_in(56, 60));
    assert!(early > late, "seed {seed}: event-triggered events % {early:.2} early, {late:.2} late");
    // A: the more sensitive detector (ξ = 1.5) triggers more
    assert!(m(hand, |r| r.events_pct) > m(event, |r| r.events_pct), "seed {seed}: events %");
    // B: emotion triggers come when things go wrong
    for c in [hand, event] {
        assert!(event_reinf(c) < reinf(c) - 0.05, "seed {seed}: {c} event reinforcement");
    }
    // printed, not asserted: what does not reproduce
    let events = m(event, |r| r.events_pct) / m(interval, |r| r.events_pct);
    println!(
        "  event / interval: collisions ×{ratio:.2} (paper 0.35), events ×{events:.2} (paper ≤ 0.35), \
             Δ reinforcement {d_r:+.3}, Δ energy {d_e:+.3} (paper: both within ±0.05)"
    );
    println!(
        "  hand-crafted − best learner: energy {:+.3} (paper ≥ +0.1); collisions hand-crafted {:.2} %, \
             event {:.2} %, interval {:.2} %, random {:.2} % (paper 3.0, 0.6, 1.7, 5.6)",
        energy(hand) - energy(event).max(energy(interval)),
        collisions(hand),
        collisions(event),
        collisions(interval),
        collisions("random"),
    );
    println!(
        "  event reinforcement − reinforcement: event {:+.3} (paper −0.20), interval {:+.3} (paper −0.01)",
        event_reinf(event) - reinf(event),
        event_reinf(interval) - reinf(interval),
    );
    // C: absolute calibration bands (± max(2 × the paper's ±, 0.03) for
    // reinforcement and energy, ±50 % relative for collisions), printed
    for ((c, paper), half) in PAPER.iter().zip(PAPER_HALF) {
        let band = |k: usize| (2.0 * half[k]).max(0.03);
        let cells = [
            (m(c, |r| r.reinforcement), paper[0], band(0), "reinforcement"),
            (m(c, |r| r.energy), paper[2], band(2), "energy"),
            (m(c, |r| r.collisions_pct), paper[3], 0.5 * paper[3], "collisions %"),
        ];
        let verdicts: Vec<String> = cells
            .iter()
            .map(|(v, p, b, name)| {
                let inside = (v - p).abs() <= *b;
                format!("{name} {v:.3} in {:.3}..{:.3}: {}", p - b, p + b, if inside { "yes" } else { "no" })
            })
            .collect();
        println!("  C {c:<20} {}", verdicts.join("; "));
    }
}
