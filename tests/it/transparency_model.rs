//! The transparency model's pieces against the paper's tables and equations,
//! with hand-computed values: every row of tables 1 and 2, the undefined
//! first changes, the Mastermind decoder's states, coverage and updates
//! (eqs 6–7), and the participant's feedback rule.

use approx::assert_abs_diff_eq;

use study::models::transparency::config::{Empathy, Switching};
use study::models::transparency::decoder::{
    correct_balls, coverage, coverage_pairs, guess_state, is_terminal, label, phase_space, state_of, Decoder,
    DecoderParams, N_STATES, ROOT,
};
use study::models::transparency::participant::{display, switch_evidence, wrong_ball};
use study::sim::emotions::{
    feedback_emotion, pointing_emotion, relative_change, Emotion, Family, Intensity, PairHistory, Thresholds,
};
use study::sim::engine::stream_rng;
use study::sim::learner::QTable;

fn t() -> Thresholds {
    Thresholds::paper()
}

fn name(e: Emotion) -> &'static str {
    e.name()
}

// ---------------------------------------------------------------------------
// Table 1 (pointing emotions) and eqs 2–3.

#[test]
fn table_1_every_row() {
    // (ΔTD, positive valence, negative valence): rows < 0.25, [0.25, 0.5), ≥ 0.5.
    for (delta, pos, neg) in [
        (0.0, "hope_high", "fear_low"),
        (0.1, "hope_high", "fear_low"),
        (0.2499, "hope_high", "fear_low"),
        (0.25, "hope", "fear"),
        (0.4, "hope", "fear"),
        (0.4999, "hope", "fear"),
        (0.5, "hope_low", "fear_high"),
        (3.0, "hope_low", "fear_high"),
        (f64::INFINITY, "hope_low", "fear_high"),
    ] {
        assert_eq!(name(pointing_emotion(true, delta, &t())), pos, "ΔTD = {delta}, positive");
        assert_eq!(name(pointing_emotion(false, delta, &t())), neg, "ΔTD = {delta}, negative");
    }
}

#[test]
fn eq_2_valence_threshold_is_inclusive() {
    // Q 10 → 11: D_q = 0.1 exactly, positive; 10 → 11.5: 0.15, negative.
    // TD 2 → 2.2 after the first update: ΔTD = 0.1 (row < 0.25).
    let mut h = PairHistory::new(0.0);
    h.record(0.0, 10.0, 2.0);
    h.record(10.0, 11.0, 2.2);
    assert_abs_diff_eq!(h.d_q(), 0.1, epsilon = 0.0);
    assert_abs_diff_eq!(h.delta_td(), 0.1, epsilon = 1e-12);
    assert_eq!(name(h.pointing_emotion(&t())), "hope_high");
    let mut h = PairHistory::new(0.0);
    h.record(0.0, 10.0, 2.0);
    h.record(10.0, 11.5, 2.2);
    assert_eq!(name(h.pointing_emotion(&t())), "fear_low");
}

#[test]
fn eq_3_relative_change_of_the_td_error() {
    // TD 0.8 → −0.4: ΔTD = |−0.4 − 0.8| / 0.8 = 1.5 (high row); TD −2 → −1.4: 0.3 (middle row).
    let mut h = PairHistory::new(1.0);
    h.record(1.0, 1.02, 0.8);
    h.record(1.0, 1.05, -0.4);
    assert_abs_diff_eq!(h.delta_td(), 1.5, epsilon = 1e-12);
    assert_eq!(name(h.pointing_emotion(&t())), "hope_low");
    let mut h = PairHistory::new(1.0);
    h.record(1.0, 2.0, -2.0);
    h.record(2.0, 3.0, -1.4);
    assert_abs_diff_eq!(h.delta_td(), 0.3, epsilon = 1e-12);
    assert_eq!(name(h.pointing_emotion(&t())), "fear");
}

#[test]
fn undefined_first_changes_are_handled() {
    // A pair never updated (TD = −∞) is pointed with fear_high.
    let h = PairHistory::new(0.004);
    assert_eq!(h.updates, 0);
    assert_eq!(name(h.pointing_emotion(&t())), "fear_high");
    // First update: ΔTD is the limit 1 of |TD′ − TD| / |TD| as TD → −∞.
    let mut h = PairHistory::new(10.0);
    h.record(10.0, 10.5, 0.3);
    assert_eq!(h.delta_td(), 1.0);
    assert_eq!(name(h.pointing_emotion(&t())), "hope_low", "D_q = 0.05: positive, ΔTD = 1: high row");
    // Zero denominators: 0 → 0 is no change, 0 → x is an infinite change.
    assert_eq!(relative_change(0.0, 0.0), 0.0);
    assert_eq!(relative_change(0.5, 0.0), f64::INFINITY);
    assert_eq!(relative_change(f64::NEG_INFINITY, f64::NEG_INFINITY), 0.0);
    let mut h = PairHistory::new(0.0);
    h.record(0.0, 0.0, 0.0);
    assert_eq!(name(h.pointing_emotion(&t())), "hope_low", "Q unchanged at 0: positive; first update: high row");
    h.record(0.0, 0.2, 0.4);
    assert_eq!(name(h.pointing_emotion(&t())), "fear_high", "Q 0 → 0.2 and TD 0 → 0.4: both changes infinite");
}

// ---------------------------------------------------------------------------
// Table 2 (feedback emotions) and eq. 5.

#[test]
fn table_2_every_row() {
    // (R′, R, emotion): ΔR = |R′ − R| / |R|.
    for (r, prev, want) in [
        (2.0, 2.0, Some("joy_low")),        // ΔR = 0
        (2.2, 2.0, Some("joy_low")),        // 0.1
        (3.0, 4.0, Some("joy")),            // 0.25
        (2.0, 3.0, Some("joy")),            // 1/3
        (3.0, 2.0, Some("joy_high")),       // 0.5
        (1.0, -1.0, Some("joy_high")),      // 2
        (-2.0, -2.0, Some("sadness_low")),  // 0
        (-2.0, -3.0, Some("sadness")),      // 1/3
        (-3.0, -2.0, Some("sadness_high")), // 0.5
        (-1.0, 2.0, Some("sadness_high")),  // 1.5
        (0.0, 2.0, None),                   // zero feedback: indifference
        (0.0, 0.0, None),
    ] {
        assert_eq!(feedback_emotion(r, prev, &t()).map(name), want, "R′ = {r}, R = {prev}");
    }
}

#[test]
fn first_feedback_and_feedback_after_zero_are_high() {
    // Before the first feedback the previous one is 0: ΔR = ∞.
    assert_eq!(feedback_emotion(1.0, 0.0, &t()).map(name), Some("joy_high"));
    assert_eq!(feedback_emotion(-1.0, 0.0, &t()).map(name), Some("sadness_high"));
}

#[test]
fn emotion_names_and_families() {
    let all = [Family::Fear, Family::Hope, Family::Sadness, Family::Joy]
        .into_iter()
        .flat_map(|f| [Intensity::Low, Intensity::Mid, Intensity::High].map(|i| Emotion::new(f, i)));
    let names: Vec<&str> = all.clone().map(name).collect();
    assert_eq!(
        names,
        [
            "fear_low",
            "fear",
            "fear_high",
            "hope_low",
            "hope",
            "hope_high",
            "sadness_low",
            "sadness",
            "sadness_high",
            "joy_low",
            "joy",
            "joy_high"
        ]
    );
    assert_eq!(all.filter(Emotion::is_pointing).count(), 6);
}

// ---------------------------------------------------------------------------
// The decoder (section 3.4).

#[test]
fn states_are_the_ten_multisets() {
    assert_eq!(N_STATES, 10);
    assert_eq!((0..N_STATES).filter(|&s| is_terminal(s)).count(), 6);
    let labels: Vec<String> = (0..N_STATES).map(label).collect();
    assert_eq!(labels, ["", "0", "1", "2", "0-0", "0-1", "0-2", "1-1", "1-2", "2-2"]);
    assert_eq!(guess_state(2, 1), guess_state(1, 2));
    assert_eq!(guess_state(2, 1).map(label).as_deref(), Some("1-2"));
    let s = |c: [u8; 3]| state_of(c).expect("a state");
    assert_eq!(correct_balls(s([1, 1, 0]), s([0, 1, 1])), 1);
    assert_eq!(correct_balls(s([2, 0, 0]), s([1, 1, 0])), 1);
    assert_eq!(correct_balls(s([0, 0, 2]), s([1, 1, 0])), 0);
    assert_eq!(correct_balls(s([0, 2, 0]), s([0, 2, 0])), 2);
}

#[test]
fn coverage_is_every_state_that_can_reach_the_guess() {
    let s = |c: [u8; 3]| state_of(c).expect("a state");
    // The paper's example: C({x, y}) = {∅, {x}, {y}, {x, y}}.
    assert_eq!(coverage(s([0, 1, 1])), vec![ROOT, s([0, 1, 0]), s([0, 0, 1]), s([0, 1, 1])]);
    assert_eq!(coverage(s([2, 0, 0])), vec![ROOT, s([1, 0, 0]), s([2, 0, 0])]);
    // Pairs (s_c, a) with s_c ∪ {a} ∈ C, deepest first.
    assert_eq!(coverage_pairs(s([0, 1, 1])), vec![(s([0, 1, 0]), 2), (s([0, 0, 1]), 1), (ROOT, 1), (ROOT, 2)]);
    assert_eq!(coverage_pairs(s([2, 0, 0])), vec![(s([1, 0, 0]), 0), (ROOT, 0)]);
}

#[test]
fn eqs_6_and_7_against_hand_computation() {
    // Q = 0 everywhere, α = 0.5, γ = 0.9, guess {0, 1} (state 5).
    let q = QTable::zeros(&phase_space());
    let mut d = Decoder::with_table(q, DecoderParams { alpha: 0.5, gamma: 0.9, epsilon: 0.0 });
    let g = guess_state(0, 1).expect("guess");
    let ups = d.learn(g, 2.0);
    // Eq. 7: Q(s₂, a′) = 0 + 0.5 (2 − 0) = 1 for all a′ (TD 2).
    // Eq. 6: ({0}, 1) and ({1}, 0): 0.5 (0.9 · 1 − 0) = 0.45 (TD 0.9);
    //        (∅, 0) and (∅, 1): 0.5 (0.9 · 0.45 − 0) = 0.2025 (TD 0.405).
    let expect = [
        (g, 0, 1.0, 2.0),
        (g, 1, 1.0, 2.0),
        (g, 2, 1.0, 2.0),
        (1, 1, 0.45, 0.9),
        (2, 0, 0.45, 0.9),
        (0, 0, 0.2025, 0.405),
        (0, 1, 0.2025, 0.405),
    ];
    assert_eq!(ups.len(), expect.len());
    for (u, (s, a, after, td)) in ups.iter().zip(expect) {
        assert_eq!((u.state, u.action), (s, a));
        assert_abs_diff_eq!(u.after, after, epsilon = 1e-12);
        assert_abs_diff_eq!(u.td, td, epsilon = 1e-12);
    }
    // Untouched pairs stay 0.
    assert_eq!(d.q().get(0, 2), 0.0);
    assert_eq!(d.q().get(1, 0), 0.0);

    // Second feedback 3 for the same guess:
    // Q(s₂, ·) = 1 + 0.5 (3 − 1) = 2 (TD 2);
    // ({0}, 1): 0.45 + 0.5 (0.9 · 2 − 0.45) = 1.125 (TD 1.35);
    // (∅, 0): 0.2025 + 0.5 (0.9 · 1.125 − 0.2025) = 0.6075 (TD 0.81).
    d.learn(g, 3.0);
    assert_abs_diff_eq!(d.q().get(g, 1), 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(d.q().get(1, 1), 1.125, epsilon = 1e-12);
    assert_abs_diff_eq!(d.q().get(0, 0), 0.6075, epsilon = 1e-12);
    // The pointing emotion of (∅, 0): D_q = 0.405 / 0.2025 = 2 (negative),
    // ΔTD = |0.81 − 0.405| / 0.405 = 1 (high row): fear_high.
    let h = d.history(0, 0).expect("history");
    assert_abs_diff_eq!(h.d_q(), 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(h.delta_td(), 1.0, epsilon = 1e-12);
    assert_eq!(name(d.pointing_emotion(0, 0, &t())), "fear_high");
    // (∅, 2) was never updated.
    assert_eq!(name(d.pointing_emotion(0, 2, &t())), "fear_high");
    assert_eq!(d.history(0, 2).map(|h| h.updates), Some(0));

    // A non-terminal state learns nothing.
    assert!(d.learn(ROOT, 1.0).is_empty());
}

#[test]
fn a_steady_feedback_converges_to_hope_high_when_alpha_is_below_a_quarter() {
    // Section 3.1: with a constant feedback the TD error shrinks by (1 − α)
    // per update, so ΔTD → α; with α = 0.2 < 0.25 the terminal pairs end in
    // hope_high once D_q ≤ 0.1, i.e. after 6 updates: D_q of update k is
    // α(1 − α)^(k−1) / (1 − (1 − α)^(k−1)) = 0.0975 for k = 6.
    let q = QTable::zeros(&phase_space());
    let mut d = Decoder::with_table(q, DecoderParams { alpha: 0.2, gamma: 0.9, epsilon: 0.0 });
    let g = guess_state(1, 2).expect("guess");
    let mut names = Vec::new();
    for _ in 0..6 {
        d.learn(g, 2.0);
        names.push(name(d.history(g, 0).expect("history").pointing_emotion(&t())));
    }
    assert_eq!(names[..5], ["fear_high", "fear_low", "fear_low", "fear_low", "fear_low"]);
    assert_eq!(names[5], "hope_high");
    let h = d.history(g, 0).expect("history");
    assert_abs_diff_eq!(h.delta_td(), 0.2, epsilon = 1e-12);
    assert_abs_diff_eq!(h.d_q(), 0.2 * 0.8f64.powi(5) / (1.0 - 0.8f64.powi(5)), epsilon = 1e-12);
}

#[test]
fn choice_is_greedy_without_exploration() {
    let mut q = QTable::zeros(&phase_space());
    q.set(ROOT, 2, 0.5);
    q.set(3, 1, 0.3);
    let d = Decoder::with_table(q, DecoderParams { alpha: 0.2, gamma: 0.9, epsilon: 0.0 });
    let mut rng = stream_rng(1, 0, 0);
    for _ in 0..20 {
        assert_eq!(d.choose(ROOT, &mut rng), 2);
        assert_eq!(d.choose(3, &mut rng), 1);
    }
    let explorer = Decoder::new(DecoderParams { alpha: 0.2, gamma: 0.9, epsilon: 1.0 }, 0.01, &mut rng);
    let mut seen = [0usize; 3];
    for _ in 0..3000 {
        seen[explorer.choose(ROOT, &mut rng)] += 1;
    }
    assert!(seen.iter().all(|&k| (900..1100).contains(&k)), "ε = 1 points uniformly: {seen:?}");
}

// ---------------------------------------------------------------------------
// The participant.

#[test]
fn display_and_switch_evidence() {
    let e = Empathy { gain: 2.0, fear: 1.0, hope: 0.4, sadness: 0.8, joy: 0.3, intensity: [0.5, 0.75, 1.0] };
    let shown = [
        Emotion::new(Family::Fear, Intensity::High),
        Emotion::new(Family::Hope, Intensity::Low),
        Emotion::new(Family::Sadness, Intensity::Mid),
    ];
    // 1.0 · 1.0 + 0.4 · 0.5 + 0.8 · 0.75 = 1.8.
    assert_abs_diff_eq!(display(&shown, &e), 1.8, epsilon = 1e-12);
    assert_eq!(display(&[], &e), 0.0);

    let s = Switching {
        propensity_median: 0.4,
        propensity_log_sd: 1.0,
        repeat_evidence: 0.7,
        hope_evidence: 1.0,
        retained_bias: 0.0,
    };
    // (2 / 3) · (0.7 + 1.0 · 2) = 1.8.
    assert_abs_diff_eq!(switch_evidence(2, 3, true, true, 2, &s), 1.8, epsilon = 1e-12);
    assert_eq!(switch_evidence(0, 3, true, true, 2, &s), 0.0, "no positive feedback, nothing to misread");
    assert_eq!(switch_evidence(-2, 3, true, true, 2, &s), 0.0);
    assert_eq!(switch_evidence(3, 3, false, true, 2, &s), 0.0, "the rewarded guess was right");

    let code = state_of([0, 1, 1]).expect("code");
    assert!(wrong_ball(code, &[], 0));
    assert!(!wrong_ball(code, &[], 1));
    assert!(wrong_ball(code, &[1], 1));
}
