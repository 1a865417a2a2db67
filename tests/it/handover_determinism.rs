//! Determinism and shape of the handover simulation's output: the same seed
//! gives byte-identical tables for any thread count, another seed gives other
//! tables, and every derived column agrees with the rows it is derived from.

use std::collections::BTreeMap;

use study::models::handover::shipped;
use study::models::handover::{simulate, HandoverOutput, HandoverStudy};
use study::sim::SimError;

fn study() -> HandoverStudy {
    let file = shipped::handover().expect("shipped study parses");
    HandoverStudy::from_file(&file).expect("shipped study resolves")
}

fn json(out: &HandoverOutput) -> String {
    serde_json::to_string(out).expect("rows serialise")
}

#[test]
fn same_seed_same_bytes_for_any_thread_count() {
    let s = study();
    let one = json(&simulate(&s, 42, 23, Some(1)).expect("simulates"));
    let two = json(&simulate(&s, 42, 23, Some(2)).expect("simulates"));
    let pool = json(&simulate(&s, 42, 23, None).expect("simulates"));
    assert_eq!(one, two, "1 vs 2 threads");
    assert_eq!(one, pool, "1 thread vs the current pool");
    let again = json(&simulate(&s, 42, 23, Some(2)).expect("simulates"));
    assert_eq!(two, again, "repeat");
}

#[test]
fn different_seed_different_output() {
    let s = study();
    let a = simulate(&s, 1, 15, Some(1)).expect("simulates");
    let b = simulate(&s, 2, 15, Some(1)).expect("simulates");
    assert_ne!(json(&a), json(&b));
    assert_ne!(a.runs, b.runs);
    // A participant's rows do not depend on the cohort size.
    let c = simulate(&s, 1, 7, Some(2)).expect("simulates");
    assert_eq!(&a.runs[..7 * 5], &c.runs[..]);
}

#[test]
fn bad_arguments_are_errors() {
    let s = study();
    assert!(matches!(simulate(&s, 1, 0, None), Err(SimError::InvalidArgument(_))));
    assert!(matches!(simulate(&s, 1, 3, Some(0)), Err(SimError::InvalidArgument(_))));
}

#[test]
fn runs_table_has_exactly_the_contract_columns() {
    let out = simulate(&study(), 5, 2, Some(1)).expect("simulates");
    let row = serde_json::to_value(&out.runs[0]).expect("serialises");
    let keys: Vec<&str> = row.as_object().expect("object").keys().map(String::as_str).collect();
    let mut expected = vec![
        "participant",
        "order",
        "personality",
        "performance_rate",
        "cumulative_reward",
        "total_strategy_changes",
        "stability",
        "fluency_score",
        "patient_impatient_score",
        "leader_follower_score",
        "avg_entropy",
        "avg_qgap",
        "avg_convergence",
        "avg_action_consistency",
    ];
    let mut got = keys.clone();
    got.sort_unstable();
    expected.sort_unstable();
    assert_eq!(got, expected);
    // Every analysis metric of the study file is a column.
    for m in study::models::handover::config::RUN_METRICS {
        assert!(keys.contains(&m), "{m}");
    }
}

#[test]
fn derived_columns_agree_with_their_rows() {
    let s = study();
    let n = 12;
    let out = simulate(&s, 9, n, Some(2)).expect("simulates");
    let episodes = s.episodes;
    assert_eq!(out.participants.len(), n);
    assert_eq!(out.runs.len(), n * 5);
    assert_eq!(out.episodes.len(), n * 5 * episodes);
    assert_eq!(out.episode_metrics.len(), n * 5 * episodes);
    assert_eq!(out.items.len(), n * 5 * 17);
    assert_eq!(out.qtables.len(), n * 5 * 39, "final snapshot, valid entries");

    // Order: participant, then order, baseline first; Latin-square rows.
    let file = shipped::handover().expect("parses");
    for (i, r) in out.runs.iter().enumerate() {
        assert_eq!(r.participant, i / 5);
        assert_eq!(r.order, i % 5);
        assert_eq!(r.personality, file.sequence(r.participant)[r.order]);
    }
    for (i, e) in out.episodes.iter().enumerate() {
        assert_eq!((e.participant, e.order, e.episode), (i / (5 * episodes), (i / episodes) % 5, i % episodes));
    }

    let eps: BTreeMap<&str, Vec<f64>> = ["baseline", "patient", "impatient", "leader", "follower"]
        .into_iter()
        .map(|p| (p, s.robots[s.personalities.iter().position(|x| x == p).expect("known")].schedule.sequence(episodes)))
        .collect();
    for (k, run) in out.runs.iter().enumerate() {
        let eps_rows = &out.episodes[k * episodes..(k + 1) * episodes];
        let successes = eps_rows.iter().filter(|e| e.success).count();
        let changes = eps_rows.iter().filter(|e| e.strategy_changed).count();
        let distinct = eps_rows.windows(2).filter(|w| w[0].joint_strategy != w[1].joint_strategy).count();
        assert_eq!(changes, distinct, "changed flags agree with the joint strategy ids");
        assert_eq!(run.total_strategy_changes, changes);
        assert!((run.stability - (1.0 - changes as f64 / (episodes - 1) as f64)).abs() < 1e-12);
        assert!((run.performance_rate - successes as f64 / episodes as f64 * 100.0).abs() < 1e-9);
        let reward: f64 = eps_rows.iter().map(|e| e.reward).sum();
        assert!((run.cumulative_reward - reward).abs() < 1e-9);
        for (e, row) in eps_rows.iter().enumerate() {
            assert!((row.epsilon - eps[run.personality.as_str()][e]).abs() < 1e-12, "ε of episode {e}");
            assert_eq!(row.success, row.failure.is_empty());
            assert!(row.duration > 0.0 && row.duration <= s.model.task.time_limit + 1e-9);
        }
        let m = &out.episode_metrics[k * episodes..(k + 1) * episodes];
        let mean =
            |f: fn(&study::models::handover::EpisodeMetricRow) -> f64| m.iter().map(f).sum::<f64>() / episodes as f64;
        assert!((run.avg_entropy - mean(|r| r.entropy)).abs() < 1e-12);
        assert!((run.avg_qgap - mean(|r| r.qgap)).abs() < 1e-12);
        // Convergence and consistency compare consecutive snapshots: none for
        // the first episode, the run value is the mean over the other ten.
        assert!(m[0].convergence.is_none() && m[0].action_consistency.is_none());
        assert!(m[1..].iter().all(|r| r.convergence.is_some() && r.action_consistency.is_some()));
        let paired_mean = |f: fn(&study::models::handover::EpisodeMetricRow) -> Option<f64>| {
            m.iter().filter_map(f).sum::<f64>() / (episodes - 1) as f64
        };
        assert!((run.avg_convergence - paired_mean(|r| r.convergence)).abs() < 1e-12);
        assert!((run.avg_action_consistency - paired_mean(|r| r.action_consistency)).abs() < 1e-12);
        assert!((0.0..=1.0).contains(&run.avg_action_consistency));
        // Softmax over the 8 actions of every state: 0 ≤ H ≤ ln 8.
        assert!(run.avg_entropy >= 0.0 && run.avg_entropy <= 8f64.ln());

        // Questionnaires: raw answers on 1–7; the fluency score is the mean
        // after reversing items 9 and 13.
        let items = &out.items[k * 17..(k + 1) * 17];
        assert!(items.iter().all(|i| (1..=7).contains(&i.value) && i.personality == run.personality));
        let fluency: Vec<_> = items.iter().filter(|i| i.questionnaire == "fluency").collect();
        assert_eq!(fluency.len(), 15);
        let scored: i64 =
            fluency.iter().map(|i| if i.item == "q9" || i.item == "q13" { 8 - i.value } else { i.value }).sum();
        assert!((run.fluency_score - scored as f64 / 15.0).abs() < 1e-12);
        let pi = items.iter().find(|i| i.item == "patient_impatient").expect("PI item");
        let lf = items.iter().find(|i| i.item == "leader_follower").expect("LF item");
        assert_eq!(run.patient_impatient_score, pi.value as f64);
        assert_eq!(run.leader_follower_score, lf.value as f64);
    }
    // Events are `;`-joined snake_case names.
    let names = study::models::handover::interaction::EVENT_NAMES;
    for e in &out.episodes {
        for name in e.events.split(';').filter(|x| !x.is_empty()) {
            assert!(names.contains(&name), "{name}");
        }
    }
    // Final Q-table snapshots are taken after the last episode.
    assert!(out.qtables.iter().all(|q| q.episode == episodes - 1));
}
