//! Determinism and shape of the transparency simulation's output: the same
//! seed gives byte-identical tables for any thread count, another seed gives
//! other tables, the allocation is 14 / 14, the participants table has the
//! contract columns, and every derived column agrees with the rows it is
//! derived from.

use std::path::Path;

use study::models::parse_study;
use study::models::transparency::{simulate, TransparencyOutput, TransparencyStudy};
use study::sim::SimError;

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/transparency.toml"));

fn study() -> TransparencyStudy {
    let file = parse_study(SHIPPED, Path::new("studies/transparency.toml")).expect("shipped study parses");
    TransparencyStudy::from_file(&file).expect("shipped study resolves")
}

fn json(out: &TransparencyOutput) -> String {
    serde_json::to_string(out).expect("rows serialise")
}

#[test]
fn same_seed_same_bytes_for_any_thread_count() {
    let s = study();
    let one = json(&simulate(&s, 42, 28, Some(1)).expect("simulates"));
    let two = json(&simulate(&s, 42, 28, Some(2)).expect("simulates"));
    let pool = json(&simulate(&s, 42, 28, None).expect("simulates"));
    assert_eq!(one, two, "1 vs 2 threads");
    assert_eq!(one, pool, "1 thread vs the current pool");
}

#[test]
fn different_seed_different_output() {
    let s = study();
    let a = simulate(&s, 1, 28, Some(1)).expect("simulates");
    let b = simulate(&s, 2, 28, Some(1)).expect("simulates");
    assert_ne!(json(&a), json(&b));
    assert_ne!(a.participants, b.participants);
    // A participant's rows do not depend on the cohort size.
    let c = simulate(&s, 1, 10, Some(2)).expect("simulates");
    assert_eq!(&a.participants[..10], &c.participants[..]);
}

#[test]
fn bad_arguments_are_errors() {
    let s = study();
    assert!(matches!(simulate(&s, 1, 0, None), Err(SimError::InvalidArgument(_))));
    assert!(matches!(simulate(&s, 1, 3, Some(0)), Err(SimError::InvalidArgument(_))));
    let handover = study::models::handover::shipped::handover().expect("handover parses");
    assert!(matches!(TransparencyStudy::from_file(&handover), Err(SimError::WrongModel { .. })));
}

#[test]
fn allocation_is_fourteen_and_fourteen() {
    let s = study();
    for seed in [s.seed, 1, 2, 3, 99] {
        let out = simulate(&s, seed, s.n, Some(2)).expect("simulates");
        let c1 = out.participants.iter().filter(|p| p.condition == "C1").count();
        let c2 = out.participants.iter().filter(|p| p.condition == "C2").count();
        assert_eq!((c1, c2), (14, 14), "seed {seed}");
    }
    // The allocation is random: the sequence differs between seeds and is
    // not a fixed alternation.
    let seq = |seed: u64| (0..28).map(|p| s.condition_of(seed, p)).collect::<Vec<_>>();
    assert_ne!(seq(1), seq(2));
    let alternating: Vec<usize> = (0..28).map(|p| p % 2).collect();
    assert!((1..20).any(|seed| seq(seed) != alternating));
}

#[test]
fn participants_table_has_the_contract_columns() {
    let out = simulate(&study(), 5, 4, Some(1)).expect("simulates");
    let row = serde_json::to_value(&out.participants[0]).expect("serialises");
    let keys: Vec<&str> = row.as_object().expect("object").keys().map(String::as_str).collect();
    let leading = [
        "participant",
        "condition",
        "empathic_concern",
        "believed_learned",
        "understood_next_move",
        "meets_expectations",
        "mean_reward",
        "switched_strategy",
        "attempts_to_solve",
    ];
    let header = field_order(&out.participants[0]);
    assert_eq!(&header[..leading.len()], &leading[..]);
    for k in [
        "believed_learned_answer",
        "understood_next_move_answer",
        "ec1",
        "ec2",
        "ec3",
        "ec4",
        "ec5",
        "ec6",
        "ec7",
        "age",
        "gender",
        "robot_experience",
        "fear_of_machines",
    ] {
        assert!(keys.contains(&k), "{k}");
    }
    let attempt = serde_json::to_value(&out.attempts[0]).expect("serialises");
    for k in ["participant", "condition", "attempt", "guess", "correct_balls", "reward", "emotions"] {
        assert!(attempt.get(k).is_some(), "attempts column {k}");
    }
    let item = serde_json::to_value(&out.items[0]).expect("serialises");
    for k in ["participant", "condition", "questionnaire", "item", "value"] {
        assert!(item.get(k).is_some(), "items column {k}");
    }
}

/// Field names of a struct in declaration order (the TOML serialiser keeps
/// the order; the JSON map of serde_json sorts its keys).
fn field_order<T: serde::Serialize>(value: &T) -> Vec<String> {
    let text = toml::to_string(value).expect("a flat struct serialises to TOML");
    text.lines().filter_map(|l| l.split_once(" = ").map(|(k, _)| k.trim().to_string())).collect()
}

#[test]
fn derived_columns_agree_with_their_rows() {
    let s = study();
    let n = 40;
    let out = simulate(&s, 9, n, Some(2)).expect("simulates");
    let cap = s.model.robot.max_attempts;
    assert_eq!(out.participants.len(), n);
    assert_eq!(out.items.len(), n * (7 + 4), "7 EC items, fear, and the three post items");
    let pointing = ["fear_low", "fear", "fear_high", "hope_low", "hope", "hope_high"];
    let feedback = ["sadness_low", "sadness", "sadness_high", "joy_low", "joy", "joy_high"];
    for (i, p) in out.participants.iter().enumerate() {
        assert_eq!(p.participant, i);
        let rows: Vec<_> = out.attempts.iter().filter(|a| a.participant == i).collect();
        assert_eq!(rows.len(), p.attempts_to_solve);
        assert!((1..=cap).contains(&rows.len()));
        for (t, a) in rows.iter().enumerate() {
            assert_eq!(a.attempt, t);
            assert_eq!(a.condition, p.condition);
            assert!((-3..=3).contains(&a.reward));
            assert!(a.correct_balls <= 2);
            // The robot ends the session when both balls are right.
            assert_eq!(a.correct_balls == 2, t + 1 == rows.len() && p.solved, "attempt {t} of participant {i}");
            // C1 expresses feedback emotions only; C2 the two pointing
            // emotions first, then the feedback emotion (none for a 0).
            let shown: Vec<&str> = a.emotions.split(';').filter(|x| !x.is_empty()).collect();
            let elicited: Vec<&str> = a.pointing_emotions.split(';').collect();
            assert_eq!(elicited.len(), 2);
            assert!(elicited.iter().all(|e| pointing.contains(e)));
            assert_eq!(a.feedback_emotion.is_empty(), a.reward == 0);
            if !a.feedback_emotion.is_empty() {
                assert!(feedback.contains(&a.feedback_emotion));
                assert_eq!(a.feedback_emotion.starts_with("joy"), a.reward > 0);
            }
            let mut want: Vec<&str> = if p.condition == "C2" { elicited.clone() } else { Vec::new() };
            if !a.feedback_emotion.is_empty() {
                want.push(a.feedback_emotion);
            }
            assert_eq!(shown, want);
        }
        let mean = rows.iter().map(|a| a.reward as f64).sum::<f64>() / rows.len() as f64;
        assert!((p.mean_reward - mean).abs() < 1e-12);
        assert_eq!(p.switched_strategy == 1, rows.iter().any(|a| a.after_switch));
        // Once switched, switched for good.
        if let Some(k) = rows.iter().position(|a| a.after_switch) {
            assert!(rows[k..].iter().all(|a| a.after_switch));
            assert!(k > 0, "a switch follows a feedback");
        }
        // Answers and their codes.
        let item = |q: &str, id: &str| {
            out.items
                .iter()
                .find(|r| r.participant == i && r.questionnaire == q && r.item == id)
                .map(|r| r.value)
                .expect("item row")
        };
        let raw: Vec<i64> = (1..=7).map(|k| item("empathic_concern", &format!("ec{k}"))).collect();
        let scored = [p.ec1, p.ec2, p.ec3, p.ec4, p.ec5, p.ec6, p.ec7];
        for (k, (&r, &sc)) in raw.iter().zip(&scored).enumerate() {
            assert!((1..=5).contains(&r));
            let reversed = matches!(k, 1 | 3 | 4);
            assert_eq!(sc, if reversed { 6 - r } else { r }, "ec{}", k + 1);
        }
        assert!((p.empathic_concern - scored.iter().sum::<i64>() as f64 / 7.0).abs() < 1e-12);
        let learned = item("learned", "believed_learned");
        let (code, answer) = [(0.0, "no"), (0.5, "unsure"), (1.0, "yes")][learned as usize];
        assert_eq!((p.believed_learned, p.believed_learned_answer), (code, answer));
        let understood = item("expectation", "understood_next_move");
        assert_eq!(i64::from(p.understood_next_move), understood);
        assert_eq!(p.understood_next_move_answer, if understood == 1 { "understood" } else { "not_understood" });
        assert_eq!(p.meets_expectations, item("meets_expectations", "meets_expectations"));
        assert!((1..=5).contains(&p.meets_expectations));
        assert_eq!(p.fear_of_machines, item("attitude", "fear_of_machines"));
        assert!((18..=60).contains(&p.age));
        assert!(p.gender == "male" || p.gender == "female");
        assert!(p.robot_experience <= 1);
        assert!(out.items.iter().filter(|r| r.participant == i).all(|r| r.condition == p.condition));
    }
}

#[test]
fn traits_and_ec_answers_do_not_depend_on_the_condition() {
    // The EC items are answered before the session from the traits stream:
    // the same participant index under two seeds whose allocation differs
    // still has the answers its own traits stream gives. Checked by
    // re-running with every participant's condition flipped.
    let s = study();
    let mut flipped = s.clone();
    flipped.conditions.reverse();
    flipped.shows.reverse();
    let a = simulate(&s, 3, 28, Some(1)).expect("simulates");
    let b = simulate(&flipped, 3, 28, Some(1)).expect("simulates");
    for (x, y) in a.participants.iter().zip(&b.participants) {
        assert_ne!(x.condition, y.condition);
        assert_eq!(
            (x.ec1, x.ec2, x.ec3, x.ec4, x.ec5, x.ec6, x.ec7),
            (y.ec1, y.ec2, y.ec3, y.ec4, y.ec5, y.ec6, y.ec7)
        );
        assert_eq!(
            (x.age, x.gender, x.fear_of_machines, &x.secret_code),
            (y.age, y.gender, y.fear_of_machines, &y.secret_code)
        );
    }
}
