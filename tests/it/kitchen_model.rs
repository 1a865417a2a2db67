//! The kitchen study: the shipped file runs end to end, the same seed gives
//! the same bytes whatever the thread count, a teacher's rows do not depend
//! on the cohort or the shard, the allocation is balanced, the tables of the
//! contract are written and agree with each other, and bad study files are
//! clear errors naming the field and its line.

use std::path::Path;

use study::models::kitchen::rows::KitchenOutput;
use study::models::kitchen::world::{example_path, Outcome, World, WorldOptions};
use study::models::kitchen::{simulate, simulate_range, KitchenStudy};
use study::models::registry::parse_study_profile;

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/kitchen.toml"));

fn quick() -> KitchenStudy {
    let file = parse_study_profile(SHIPPED, Path::new("studies/kitchen.toml"), Some("quick")).expect("quick parses");
    KitchenStudy::from_file(&file).expect("resolves")
}

fn json(o: &KitchenOutput) -> String {
    serde_json::to_string(&(&o.sessions, &o.participants, &o.episodes, &o.rewards, &o.steps, &o.qtables, &o.reference))
        .expect("serialises")
}

/// The shipped file with `from` replaced by `to`, parsed.
fn edited(from: &str, to: &str) -> Result<study::config::StudyFile, String> {
    assert!(SHIPPED.contains(from), "{from}");
    study::models::parse_study(&SHIPPED.replacen(from, to, 1), Path::new("kitchen.toml")).map_err(|e| e.to_string())
}

#[test]
fn the_shipped_study_resolves_with_the_papers_world() {
    let file = study::models::parse_study(SHIPPED, Path::new("studies/kitchen.toml")).expect("parses");
    let s = KitchenStudy::from_file(&file).expect("resolves");
    assert_eq!(s.levels, ["plain", "gaze", "undo", "gaze_undo"]);
    assert_eq!((s.world.n_states(), s.world.pairs.len(), s.world.shortest_from_start()), (4_080, 16_880, 28));
    let w = World::new(WorldOptions::default());
    let outcomes = w.walk(&example_path()).expect("the example path is legal");
    assert_eq!((outcomes.len(), outcomes.last()), (28, Some(&Outcome::Goal)));
}

#[test]
fn same_seed_same_bytes_for_any_thread_count_cohort_size_and_shard() {
    let mut s = quick();
    s.model.output.steps = true;
    s.model.output.qtables = study::models::kitchen::config::QTables::Final;
    let one = simulate(&s, 5, 8, Some(1)).expect("simulates");
    let two = simulate(&s, 5, 8, Some(2)).expect("simulates");
    assert_eq!(json(&one), json(&two));
    let fewer = simulate(&s, 5, 4, Some(2)).expect("simulates");
    assert_eq!(one.sessions[..4], fewer.sessions[..]);
    let (a, b) = (simulate_range(&s, 5, 0..3, Some(2)).expect("a"), simulate_range(&s, 5, 3..8, Some(1)).expect("b"));
    let mut stacked = a.clone();
    stacked.sessions.extend(b.sessions.clone());
    stacked.rewards.extend(b.rewards.clone());
    assert_eq!(stacked.sessions, one.sessions);
    assert_eq!(stacked.rewards, one.rewards);
    assert_eq!(a.reference, one.reference, "the reference runs go with the first slice");
    assert!(b.reference.is_empty());
    let other = simulate(&s, 6, 8, Some(2)).expect("simulates");
    assert_ne!(one.sessions, other.sessions);
    assert!(simulate(&s, 5, 0, None).is_err());
}

#[test]
fn the_allocation_is_balanced_and_the_tables_agree() {
    let file = study::models::parse_study(SHIPPED, Path::new("studies/kitchen.toml")).expect("parses");
    let mut s = KitchenStudy::from_file(&file).expect("resolves");
    s.model.timing.session_s = 300.0;
    s.model.timing.reference_seeds = 0;
    s.model.output.steps = true;
    let out = simulate(&s, 11, 80, None).expect("simulates");
    for level in &s.levels {
        assert_eq!(out.sessions.iter().filter(|r| &r.condition == level).count(), 20, "{level}");
    }
    for r in &out.sessions {
        let expect = match r.condition.as_str() {
            "plain" => ("off", "off"),
            "gaze" => ("on", "off"),
            "undo" => ("off", "on"),
            _ => ("on", "on"),
        };
        assert_eq!((r.gaze, r.undo), expect);
        assert_eq!(r.block, r.participant / 4);
        let rewards: Vec<_> = out.rewards.iter().filter(|w| w.participant == r.participant).collect();
        assert_eq!(rewards.len(), r.rewards_given);
        let steps: Vec<_> = out.steps.iter().filter(|w| w.participant == r.participant).collect();
        assert_eq!(steps.len(), r.actions);
        assert_eq!(steps.iter().filter(|w| w.outcome == "goal").count(), r.goals);
        assert_eq!(steps.iter().filter(|w| w.kind == "undo").count(), r.undos);
        // ρ in every state but the goal; ±1 at the goal and a disaster (which reset to S0)
        for w in &steps {
            let expect = match w.outcome {
                "goal" => 1.0,
                "disaster" => -1.0,
                _ => -0.04,
            };
            assert_eq!(w.env_reward, expect, "{w:?}");
        }
        for pair in steps.windows(2) {
            if pair[0].outcome != "step" {
                assert_eq!(pair[1].state, "Shelf|Shelf,Shelf,Shelf,Shelf,Shelf|empty|empty");
            } else {
                assert_eq!(pair[1].state, pair[0].next_state);
            }
        }
        if r.gaze == "off" {
            assert_eq!(r.anticipatory_share, 0.0);
            assert!(rewards.iter().all(|w| w.kind == "feedback"));
            assert!(steps.iter().all(|w| w.gaze_target.is_empty()));
        }
        if r.undo == "off" {
            assert_eq!(r.undos, 0);
        }
        let episodes: Vec<_> = out.episodes.iter().filter(|e| e.participant == r.participant).collect();
        assert_eq!(episodes.len(), r.episodes);
        assert_eq!(episodes.iter().map(|e| e.actions).sum::<usize>(), r.actions);
        for w in rewards {
            assert!(w.t_arrived > w.t_decided && (-1.0..=1.0).contains(&w.value));
            if let Some(c) = w.credited_step {
                if c != w.meant_step {
                    assert_eq!(w.misattributed, 1);
                }
            } else {
                assert_eq!(w.misattributed, 1);
            }
        }
        // the undo of step k is the inverse of step k − 1, never of a USE
        for pair in steps.windows(2) {
            if pair[1].kind == "undo" {
                assert!(!pair[0].action.starts_with("USE"), "{:?}", pair[0]);
            }
        }
    }
    // every session ends at its limit or when the teacher quits
    assert!(out
        .sessions
        .iter()
        .all(|r| r.session_seconds <= 300.0 + 1e-9 && (r.quit == 1 || r.session_seconds == 300.0)));
}

#[test]
fn study_run_writes_the_contract_tables_and_figures() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("report");
    let path = dir.path().join("kitchen.toml");
    std::fs::write(&path, SHIPPED).expect("writes");
    let run = crate::common::study(&[
        "run",
        path.to_str().unwrap(),
        "--profile",
        "quick",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    for f in [
        "data/sessions.csv",
        "data/participants.csv",
        "data/episodes.csv",
        "data/rewards.csv",
        "data/reference_runs.csv",
        "tables/reference_summary.csv",
        "tables/reference_seeds.csv",
        "tables/condition_summary.csv",
        "tables/rewards_per_minute.csv",
        "figures/kitchen/habituation.png",
        "figures/kitchen/reward_timeline.png",
        "figures/kitchen/reference_curve.png",
        "figures/kitchen/shares.png",
        "figures/kitchen/first_goal.png",
        "results.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let sessions = std::fs::read_to_string(out.join("data/sessions.csv")).expect("reads");
    let header = sessions.lines().next().expect("header");
    for c in [
        "participant",
        "condition",
        "gaze",
        "undo",
        "actions",
        "first_goal_reached",
        "actions_to_first_goal",
        "goals",
        "disasters",
        "learned",
        "rewards_given",
        "feedback_rate",
        "habituation",
        "mean_reward",
        "positive_share",
        "anticipatory_share",
        "misattributed_share",
        "undos",
        "quit",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c} not in {header}");
    }
    assert_eq!(sessions.lines().count(), 9);
    let png = crate::common::decode(&out.join("figures/kitchen/reward_timeline.png"));
    assert!(png.distinct_colours() > 5);
}

#[test]
fn bad_study_files_name_the_field_and_its_line() {
    for (from, to, field) in [
        ("block_size = 4", "block_size = 6", "kitchen.allocation.block_size"),
        ("veto = false", "veto = true", "kitchen.agent.veto"),
        ("gaze_s = 1.5", "gaze_s = 3.0", "kitchen.timing.gaze_s"),
        ("alpha = 0.3", "alpha = 1.5", "kitchen.agent.alpha"),
        (
            "disasters = [\"Flour\", \"Eggs\", \"Spoon\", \"Bowl\"]",
            "disasters = [\"Tray\"]",
            "kitchen.world.disasters[0]",
        ),
        ("gamma = 0.95", "gamma = 1.0", "kitchen.agent.gamma"),
        ("answer = { mean = 0.6,", "answer = { mean = 1.6,", "kitchen.population.answer.mean"),
        ("episodes = 1 ", "episodes = 2 ", "study.episodes"),
    ] {
        let e = edited(from, to).expect_err(from);
        assert!(e.contains(field) && e.contains("kitchen.toml:"), "{from} → {e}");
    }
    let e = edited("use_location = \"table\"", "use_location = \"shelf\"").expect_err("unknown variant");
    assert!(e.contains("shelf") && e.contains("kitchen.toml:"), "{e}");
    let e = edited("gaze_undo = { gaze = \"intent\", undo = true }", "").expect_err("missing cell");
    assert!(e.contains("gaze_undo"), "{e}");
}
