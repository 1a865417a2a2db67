//! Calibration of the emotion study over seeded replications of the main
//! experiment's quick profile (`studies/emotion.toml --profile quick`: 3
//! trials per controller) at 120 000 steps per trial (60 periods of 2 000,
//! table 1 over periods 31–60 as in the paper).
//!
//! The open environment and behaviour values were tuned on the random and
//! hand-crafted controllers only (see the study file), so the learners'
//! values are predictions. Asserted here, in every replication, is what
//! reproduces of criteria (A) and (B) of the spec's section 6 at this
//! length: the triggering mechanisms (random every step, its event
//! reinforcement equal to its reinforcement; interval every 35 steps; the
//! hand-crafted detector, ξ = 1.5, triggering more than the event one,
//! ξ = 2); random reinforcement < −0.2 and energy < 0.1; random's energy
//! below, and its collisions above, every other controller's; the
//! hand-crafted controller ahead of the event-triggered learner by ≥ 0.05 on
//! reinforcement and ≥ 0.1 on energy, and its event reinforcement below its
//! reinforcement (its triggers fire "when something goes wrong"); and the
//! interval-triggered learner above random on reinforcement and energy (it
//! learns). What does not reproduce (the event-triggered learner above random,
//! the learners colliding less than the hand-crafted controller, event
//! colliding less, triggering far less than, and performing as well as
//! interval) is printed with the absolute bands (C), not asserted; the README
//! gives the cause. Run with `--nocapture` to see every value.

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
fn what_reproduces_holds_in_every_seeded_quick_replication() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/emotion.toml");
    let file = load_study_profile(&path, Some("quick")).expect("the quick profile loads");
    let mut study = EmotionStudy::from_file(&file).expect("resolves");
    study.model.protocol.steps = 120_000;
    study.model.protocol.period = 2_000;
    study.model.output.triggers_per_trial = 0;
    study.model.output.trace_every = 0;
    study.model.output.periods = false;
    let n = file.study.n;
    for seed in SEEDS {
        let out = simulate(&study, seed, n, None).expect("simulates");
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
        // A: random worst on reinforcement and energy
        assert!(m("random", |r| r.reinforcement) < -0.2, "seed {seed}: random reinforcement");
        assert!(m("random", |r| r.energy) < 0.1, "seed {seed}: random energy");
        // A: random worst on energy and collisions
        for c in [hand, event, interval] {
            assert!(m("random", |r| r.energy) < m(c, |r| r.energy), "seed {seed}: random energy vs {c}");
            assert!(
                m("random", |r| r.collisions_pct) > m(c, |r| r.collisions_pct),
                "seed {seed}: random collisions vs {c}"
            );
        }
        // A: the hand-crafted controller ahead of the event-triggered learner
        let dr = m(hand, |r| r.reinforcement) - m(event, |r| r.reinforcement);
        let de = m(hand, |r| r.energy) - m(event, |r| r.energy);
        assert!(dr >= 0.05 && de >= 0.1, "seed {seed}: hand-crafted − {event}: {dr:.3}, {de:.3}");
        // B: the interval-triggered learner learns: above random on reinforcement and energy
        assert!(
            m(interval, |r| r.reinforcement) > m("random", |r| r.reinforcement) + 0.1
                && m(interval, |r| r.energy) > m("random", |r| r.energy) + 0.1,
            "seed {seed}: interval vs random"
        );
        // A: the more sensitive detector (ξ = 1.5) triggers more
        assert!(m(hand, |r| r.events_pct) > m(event, |r| r.events_pct), "seed {seed}: events %");
        // B: the hand-crafted controller's triggers come when things go wrong
        let hand_er = m(hand, |r| r.event_reinforcement.unwrap_or(f64::NAN));
        assert!(hand_er < m(hand, |r| r.reinforcement), "seed {seed}: hand-crafted event reinforcement");
        // printed, not asserted: what does not reproduce at this length
        let ratio = m(event, |r| r.collisions_pct) / m(interval, |r| r.collisions_pct);
        let events = m(event, |r| r.events_pct) / m(interval, |r| r.events_pct);
        let d_r = m(event, |r| r.reinforcement) - m(interval, |r| r.reinforcement);
        let d_e = m(event, |r| r.energy) - m(interval, |r| r.energy);
        println!(
            "  event / interval: collisions ×{ratio:.2} (paper 0.35), events ×{events:.2} (paper ≤ 0.35), \
             Δ reinforcement {d_r:+.3}, Δ energy {d_e:+.3} (paper: both within ±0.05)"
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
}
