//! The robot's rules (Dolfin 2025, section III-C, appendices A–B) pinned
//! against hand-computed values, and the interaction model's timing rules on
//! scripted episodes.

use study::models::handover::config::{ActionSelection, HandoverModel, Orientation, PersonalityConfig};
use study::models::handover::interaction::{event, run_episode, EpisodeContext, Failure, EVENT_NAMES};
use study::models::handover::participant::{Ask, EpisodePlan, Participant, PopulationModel, Release, Strategy};
use study::models::handover::robot::{
    phase1_state, phase2_state, phase3_state, phase_space, Hand, Rewards, Robot, RobotParams, CLOSE, GO_DROP, GO_SERVE,
    INITIATE, MOVE_HOME, N_ACTIONS, N_STATES, OPEN, OPEN_PARTIAL, PHASE_OF_STATE, WAIT,
};
use study::models::handover::shipped;
use study::sim::engine::stream_rng;
use study::sim::learner::{epsilon_greedy, replay_final_reward, ActionFilter, Experience, PhaseSpace, QTable};
use study::sim::policy_metrics::{
    action_consistency, l1_distance, mean_entropy, mean_gap, state_entropy, state_gap, MetricScope,
};

const TOL: f64 = 1e-12;

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= TOL * b.abs().max(1.0), "{what}: {a} vs expected {b}");
}

fn shipped_personality(name: &str) -> PersonalityConfig {
    let file = shipped::handover().expect("shipped study parses");
    file.model_table::<HandoverModel>().cloned().expect("handover table").personalities[name].clone()
}

fn rewards() -> Rewards {
    let file = shipped::handover().expect("shipped study parses");
    Rewards::new(&file.model_table::<HandoverModel>().cloned().expect("handover table").reward)
}

#[test]
fn phase_decomposition_leaves_39_learnable_values() {
    // Section III-C2: Σ_p |A_p|·|S_p|. Appendices A–B: 1·1 + 2·4 + 2·6 + 3·6.
    let space = phase_space();
    assert_eq!(space.learnable_count(), 1 + 8 + 12 + 18);
    let q = QTable::zeros(&space);
    assert_eq!(q.learnable_count(), 39);
    assert_eq!((q.n_states(), q.n_actions()), (17, 8));
    // The worked example of figure 3: 9 states, 6 actions, 54 → 19.
    let fig3 = PhaseSpace {
        phase_of_state: vec![1, 1, 2, 2, 2, 2, 3, 3, 3],
        actions_of_phase: vec![vec![], vec![0], vec![1, 2], vec![3, 4, 5]],
        n_actions: 6,
    };
    assert_eq!(fig3.learnable_count(), 19);
}

#[test]
fn valid_actions_follow_the_phases() {
    let q = QTable::zeros(&phase_space());
    let expect: [&[usize]; 4] = [&[0], &[1, 2], &[3, 4], &[5, 6, 7]];
    for (s, &p) in PHASE_OF_STATE.iter().enumerate() {
        let want = match s {
            0 => 0,
            1..=4 => 1,
            5..=10 => 2,
            _ => 3,
        };
        assert_eq!(p, want, "phase of state {s}");
        assert_eq!(q.valid_actions(s), expect[p], "valid actions of state {s}");
    }
    // Table VII indices.
    assert_eq!(phase1_state(true, true), 1);
    assert_eq!(phase1_state(true, false), 2);
    assert_eq!(phase1_state(false, true), 3);
    assert_eq!(phase1_state(false, false), 4);
    assert_eq!(phase2_state(Some(Orientation::Serve), Orientation::Serve), 5);
    assert_eq!(phase2_state(Some(Orientation::Serve), Orientation::Drop), 6);
    assert_eq!(phase2_state(Some(Orientation::Drop), Orientation::Serve), 7);
    assert_eq!(phase2_state(Some(Orientation::Drop), Orientation::Drop), 8);
    assert_eq!(phase2_state(None, Orientation::Serve), 9);
    assert_eq!(phase2_state(None, Orientation::Drop), 10);
    assert_eq!(phase3_state(true, Hand::Open), 11);
    assert_eq!(phase3_state(true, Hand::Partial), 12);
    assert_eq!(phase3_state(true, Hand::Closed), 13);
    assert_eq!(phase3_state(false, Hand::Open), 14);
    assert_eq!(phase3_state(false, Hand::Partial), 15);
    assert_eq!(phase3_state(false, Hand::Closed), 16);
    assert_eq!((MOVE_HOME, INITIATE, WAIT, GO_SERVE, GO_DROP, OPEN, OPEN_PARTIAL, CLOSE), (0, 1, 2, 3, 4, 5, 6, 7));
}

#[test]
fn q_is_initialised_on_valid_pairs_and_invalid_pairs_are_never_updated() {
    let mut q = QTable::zeros(&phase_space());
    let mut rng = stream_rng(7, 0, 0);
    q.init_uniform(0.01, &mut rng);
    let mut nonzero = 0;
    for s in 0..N_STATES {
        for a in 0..N_ACTIONS {
            let v = q.get(s, a);
            if q.is_valid(s, a) {
                assert!((0.0..0.01).contains(&v), "Q({s},{a}) = {v} not in [0, 0.01)");
                nonzero += usize::from(v > 0.0);
            } else {
                assert_eq!(v, 0.0, "invalid Q({s},{a})");
            }
        }
    }
    assert!(nonzero >= 38, "the uniform draws are not all zero");
    for s in 0..N_STATES {
        for a in 0..N_ACTIONS {
            if !q.is_valid(s, a) {
                assert_eq!(q.td_update(s, a, 100.0, Some(1), 0.5, 0.8), 0.0);
                assert!(!q.set(s, a, 3.0));
                assert_eq!(q.get(s, a), 0.0, "invalid Q({s},{a}) changed");
            }
        }
    }
}

#[test]
fn td_update_matches_hand_computation() {
    let mut q = QTable::zeros(&phase_space());
    q.set(5, GO_SERVE, 0.5);
    q.set(16, OPEN, 2.0);
    q.set(16, CLOSE, -1.0);
    // δ = 1 + 0.8·2 − 0.5 = 2.1; Q = 0.5 + 0.15·2.1 = 0.815.
    let delta = q.td_update(5, GO_SERVE, 1.0, Some(16), 0.15, 0.8);
    close(delta, 2.1, "δ");
    close(q.get(5, GO_SERVE), 0.815, "Q(5, serve)");
    // Terminal: no bootstrap. Q(16, close) = −1 + 0.5·(3 − (−1)) = 1.
    q.td_update(16, CLOSE, 3.0, None, 0.5, 0.8);
    close(q.get(16, CLOSE), 1.0, "Q(16, close)");
}

#[test]
fn bootstrap_max_depends_on_the_action_filter() {
    let base = {
        let mut q = QTable::zeros(&phase_space());
        q.set(16, OPEN, -1.0);
        q.set(16, OPEN_PARTIAL, -2.0);
        q.set(16, CLOSE, -3.0);
        q
    };
    // Valid only: target 0 + 0.8·(−1) → Q(9, drop) = 0.15·(−0.8) = −0.12.
    let mut valid = base.clone().with_filter(ActionFilter::ValidOnly);
    valid.td_update(9, GO_DROP, 0.0, Some(16), 0.15, 0.8);
    close(valid.get(9, GO_DROP), -0.12, "valid-only bootstrap");
    // Algorithm 2: the max over all actions includes the invalid zeros.
    let mut all = base.with_filter(ActionFilter::RejectInvalid);
    all.td_update(9, GO_DROP, 0.0, Some(16), 0.15, 0.8);
    close(all.get(9, GO_DROP), 0.0, "reject-invalid bootstrap");
}

#[test]
fn epsilon_sequences_of_the_personalities() {
    // ε_{e+1} = max(floor, ε_e·(1 − decay)), hand-computed.
    // 0.9 · 0.95^e (never reaching the floor 0.1 within 11 episodes).
    const BASE: [f64; 11] = [
        0.9,
        0.855,
        0.81225,
        0.7716375,
        0.733055625,
        0.69640284375,
        0.6615827015625,
        0.628503566484375,
        0.597078388160156,
        0.567224468752148,
        0.538863245314541,
    ];
    let cases: [(&str, [f64; 11]); 5] = [
        ("baseline", BASE),
        (
            "leader",
            [
                0.8,
                0.72,
                0.648,
                0.5832,
                0.52488,
                0.472392,
                0.4251528,
                0.38263752,
                0.344373768,
                0.3099363912,
                0.27894275208,
            ],
        ),
        ("follower", [0.6, 0.48, 0.384, 0.3072, 0.24576, 0.196608, 0.1572864, 0.12582912, 0.100663296, 0.1, 0.1]),
        ("impatient", BASE),
        ("patient", BASE),
    ];
    for (name, expected) in cases {
        let params = RobotParams::new(&shipped_personality(name));
        let got = params.schedule.sequence(11);
        for (e, (g, x)) in got.iter().zip(expected).enumerate() {
            assert!((g - x).abs() < 1e-12, "{name} episode {e}: ε = {g}, expected {x}");
        }
        // The robot applies the same schedule episode by episode.
        let mut robot = Robot::with_table(QTable::zeros(&phase_space()), params, rewards(), Orientation::Serve);
        for (e, x) in expected.iter().enumerate() {
            assert!((robot.epsilon() - x).abs() < 1e-12, "{name} robot ε at episode {e}");
            robot.end_episode(0.0);
        }
    }
}

#[test]
fn reward_function() {
    let r = rewards();
    // Success: 4 phases × 10 + 2 × (40 − 22) unused seconds = 76.
    close(r.final_reward(true, 22.0, 40.0), 76.0, "success reward");
    close(r.final_reward(true, 45.0, 40.0), 40.0, "no bonus past the limit");
    close(r.final_reward(false, 10.0, 40.0), -40.0, "failure reward");
    close(r.hand_reward(Hand::Closed, CLOSE), -2.0, "closing a closed hand");
    close(r.hand_reward(Hand::Partial, CLOSE), -2.0, "closing a partially open hand");
    close(r.hand_reward(Hand::Open, CLOSE), 0.0, "closing an open hand");
    close(r.hand_reward(Hand::Closed, OPEN), 0.0, "opening");
    close(r.hand_reward(Hand::Closed, OPEN_PARTIAL), 0.0, "partial opening");
}

/// One scripted successful leader episode; every value hand-computed
/// (α = 0.15, γ = 0.8, Q = 0 initially, algorithm-2 bootstrap).
#[test]
fn one_episode_q_values_after_the_replay() {
    let params = RobotParams::new(&shipped_personality("leader"));
    let q = QTable::zeros(&phase_space()).with_filter(ActionFilter::RejectInvalid);
    let mut robot = Robot::with_table(q, params, rewards(), Orientation::Serve);
    robot.record(0, MOVE_HOME, Some(1), 0.0);
    robot.record(1, INITIATE, Some(5), 0.0);
    // Leader's serve bonus, learnt at once: Q(5,3) = 0.15·(10 + 0.8·0) = 1.5.
    robot.record(5, GO_SERVE, Some(16), 10.0);
    close(robot.q().get(5, GO_SERVE), 1.5, "immediate serve bonus");
    // Closing penalty, learnt at once: Q(16,7) = 0.15·(−2 + 0.8·0) = −0.3.
    robot.record(16, CLOSE, Some(16), -2.0);
    close(robot.q().get(16, CLOSE), -0.3, "immediate closing penalty");
    robot.record(16, OPEN, None, 0.0);
    assert_eq!(robot.trajectory().len(), 5);
    // Final reward 40 + 2·(40 − 22) = 76 over 5 valid steps: share 15.2.
    let final_reward = robot.rewards().final_reward(true, 22.0, 40.0);
    let share = robot.end_episode(final_reward);
    close(share, 15.2, "share");
    let q = robot.q();
    close(q.get(0, MOVE_HOME), 2.28, "Q(0,0) = 0.15·(15.2 + 0.8·0)");
    close(q.get(1, INITIATE), 2.46, "Q(1,1) = 0.15·(15.2 + 0.8·1.5)");
    close(q.get(5, GO_SERVE), 3.555, "Q(5,3) = 1.5 + 0.15·(15.2 + 0 − 1.5)");
    close(q.get(16, CLOSE), 2.025, "Q(16,7) = −0.3 + 0.15·(15.2 + 0 + 0.3)");
    close(q.get(16, OPEN), 2.28, "Q(16,5) = 0.15·15.2 (terminal)");
    let touched = [(0, 0), (1, 1), (5, 3), (16, 7), (16, 5)];
    for s in 0..N_STATES {
        for a in 0..N_ACTIONS {
            if !touched.contains(&(s, a)) {
                assert_eq!(q.get(s, a), 0.0, "Q({s},{a}) untouched");
            }
        }
    }
    assert!(robot.trajectory().is_empty(), "buffer cleared");
    close(robot.epsilon(), 0.72, "leader ε after one episode");
}

#[test]
fn replay_skips_invalid_steps_and_can_share_per_phase() {
    let mut q = QTable::zeros(&phase_space());
    let steps = [
        Experience { state: 0, action: MOVE_HOME, next: Some(2), reward: 0.0, phase: 0, valid: true },
        Experience { state: 2, action: OPEN, next: Some(2), reward: 0.0, phase: 1, valid: false },
        Experience { state: 2, action: WAIT, next: None, reward: 0.0, phase: 1, valid: true },
    ];
    // Per valid step: −40 / 2 = −20; Q(0,0) = 0.15·(−20 + 0.8·0) = −3;
    // Q(2,2) = 0.15·(−20) = −3.
    let share = replay_final_reward(&mut q, &steps, -40.0, true, 4, 0.15, 0.8);
    close(share, -20.0, "share per valid step");
    close(q.get(0, MOVE_HOME), -3.0, "Q(0,0)");
    close(q.get(2, WAIT), -3.0, "Q(2,2)");
    assert_eq!(q.get(2, OPEN), 0.0);
    // Per phase: −40 / 4 = −10.
    let mut q = QTable::zeros(&phase_space());
    let share = replay_final_reward(&mut q, &steps, -40.0, false, 4, 0.15, 0.8);
    close(share, -10.0, "share per phase");
    close(q.get(2, WAIT), -1.5, "Q(2,2) per phase");
}

/// Empirical action frequencies against the closed forms, 4 standard errors.
#[test]
fn epsilon_greedy_choice_probabilities() {
    let draws = 200_000;
    let mut q = QTable::zeros(&phase_space());
    q.set(16, OPEN, 0.3);
    q.set(16, OPEN_PARTIAL, 0.1);
    q.set(16, CLOSE, 0.2);
    let eps = 0.6;
    for (filter, p_greedy) in [
        // Valid only: 1 − ε + ε/3.
        (ActionFilter::ValidOnly, 1.0 - eps + eps / 3.0),
        // Algorithm 2: ((1 − ε) + ε/8) / ((1 − ε) + 3ε/8).
        (ActionFilter::RejectInvalid, ((1.0 - eps) + eps / 8.0) / ((1.0 - eps) + 3.0 * eps / 8.0)),
    ] {
        let q = q.clone().with_filter(filter);
        let mut rng = stream_rng(11, 0, 0);
        let hits = (0..draws).filter(|_| epsilon_greedy(&q, 16, eps, &mut rng) == Some(OPEN)).count();
        let p = hits as f64 / draws as f64;
        let se = (p_greedy * (1.0 - p_greedy) / draws as f64).sqrt();
        assert!((p - p_greedy).abs() < 4.0 * se, "{filter:?}: P(greedy) = {p}, expected {p_greedy}");
    }
    // Algorithm 2 with every valid value < 0: the argmax is invalid, so only
    // exploration yields a valid action: uniform over the three.
    let mut neg = QTable::zeros(&phase_space()).with_filter(ActionFilter::RejectInvalid);
    neg.set(16, OPEN, -0.3);
    neg.set(16, OPEN_PARTIAL, -0.1);
    neg.set(16, CLOSE, -0.2);
    let mut rng = stream_rng(12, 0, 0);
    let hits = (0..draws).filter(|_| epsilon_greedy(&neg, 16, 0.2, &mut rng) == Some(OPEN_PARTIAL)).count();
    let p = hits as f64 / draws as f64;
    let se = (2.0 / 9.0 / draws as f64).sqrt();
    assert!((p - 1.0 / 3.0).abs() < 4.0 * se, "uniform when all valid values are negative: {p}");
    // ε = 0 never explores; with an invalid argmax it takes the greedy valid action.
    assert_eq!(epsilon_greedy(&neg, 16, 0.0, &mut rng), Some(OPEN_PARTIAL));
    assert_eq!(epsilon_greedy(&q, 16, 0.0, &mut rng), Some(OPEN));
}

#[test]
fn snapshot_metrics_match_hand_computation() {
    let cs = MetricScope::ChoiceStates;
    let mut q = QTable::zeros(&phase_space());
    // Two actions with Q = 0 and ln 3: p = (1/4, 3/4), H = −(¼ ln ¼ + ¾ ln ¾).
    q.set(1, WAIT, 3f64.ln());
    let h = -(0.25 * 0.25f64.ln() + 0.75 * 0.75f64.ln());
    close(state_entropy(&q, 1, 1.0, cs), h, "entropy of state 1");
    close(state_entropy(&q, 2, 1.0, cs), 2f64.ln(), "entropy of a two-way tie");
    close(state_entropy(&q, 11, 1.0, cs), 3f64.ln(), "entropy of a three-way tie");
    close(state_entropy(&q, 0, 1.0, cs), 0.0, "single-action state");
    // Mean over the 16 choice states: 10 two-action states with ln 2 (one of
    // them replaced by h) and 6 three-action states with ln 3.
    let expected = (h + 9.0 * 2f64.ln() + 6.0 * 3f64.ln()) / 16.0;
    close(mean_entropy(&q, 1.0, cs), expected, "mean entropy");
    q.set(12, OPEN, 3.0);
    q.set(12, OPEN_PARTIAL, 1.0);
    q.set(12, CLOSE, 2.0);
    close(state_gap(&q, 12, cs), 1.0, "gap 3 − 2");
    close(mean_gap(&q, cs), (3f64.ln() + 1.0) / 16.0, "mean gap");
    let mut r = q.clone();
    r.set(12, OPEN, 1.5);
    r.set(3, INITIATE, -0.5);
    close(l1_distance(&q, &r), 1.5 + 0.5, "L1 distance");
    // Greedy changes in state 12 (open → close); state 3's greedy (lowest
    // index on the tie 0/0 = initiate) becomes wait under ValidOnly.
    close(action_consistency(&q, &r, cs), 14.0 / 16.0, "action consistency");
}

/// Section IV-C4 as written: every state, every one of the 8 actions, the
/// invalid entries with their 0.
#[test]
fn snapshot_metrics_over_all_actions_match_hand_computation() {
    let all = MetricScope::AllActions;
    let mut q = QTable::zeros(&phase_space());
    // All 8 entries 0: uniform softmax, H = ln 8, no gap.
    close(state_entropy(&q, 5, 1.0, all), 8f64.ln(), "all-zero row");
    close(mean_entropy(&q, 1.0, all), 8f64.ln(), "mean over 17 zero rows");
    close(mean_gap(&q, all), 0.0, "no gap on ties");
    // One entry ln 7 among seven zeros: p = (7/14, 1/14 × 7), gap ln 7.
    q.set(1, WAIT, 7f64.ln());
    let h = -(0.5 * 0.5f64.ln() + 7.0 * (1.0 / 14.0) * (1.0 / 14.0f64).ln());
    close(state_entropy(&q, 1, 1.0, all), h, "one raised entry");
    close(state_gap(&q, 1, all), 7f64.ln(), "gap to the invalid zeros");
    // Valid values all negative: the best is an invalid 0, the gap is 0 and
    // the softmax puts less mass on the valid entries.
    q.set(12, OPEN, -1.0);
    q.set(12, OPEN_PARTIAL, -2.0);
    q.set(12, CLOSE, -3.0);
    close(state_gap(&q, 12, all), 0.0, "five invalid zeros tie for the best");
    let z = 5.0 + (-1f64).exp() + (-2f64).exp() + (-3f64).exp();
    let h12 = -(5.0 * (1.0 / z) * (1.0 / z).ln()
        + [-1.0f64, -2.0, -3.0].iter().map(|&x| x.exp() / z * (x - z.ln())).sum::<f64>());
    close(state_entropy(&q, 12, 1.0, all), h12, "negative valid values");
    let expected = (15.0 * 8f64.ln() + h + h12) / 17.0;
    close(mean_entropy(&q, 1.0, all), expected, "mean entropy over 17 states");
    close(mean_gap(&q, all), 7f64.ln() / 17.0, "mean gap over 17 states");
    // argmax over all actions, the lowest index among ties: state 12's best
    // moves from the invalid action 0 to OPEN when OPEN turns positive; state
    // 1's stays WAIT.
    let mut r = q.clone();
    r.set(12, OPEN, 0.5);
    r.set(1, WAIT, 1.0);
    close(action_consistency(&q, &r, all), 16.0 / 17.0, "one of 17 best actions changed");
    close(l1_distance(&q, &r), 1.5 + (7f64.ln() - 1.0), "L1 distance");
}

#[test]
fn event_names_are_snake_case_and_cover_the_papers_patterns() {
    for name in EVENT_NAMES {
        assert!(name.chars().all(|c| c.is_ascii_lowercase() || c == '_'), "{name}");
    }
    for needed in ["robot_drops_object", "human_takes_object_with_force", "misalignment", "meet_in_the_middle"] {
        assert!(EVENT_NAMES.contains(&needed), "{needed}");
    }
}

fn scripted_robot(personality: &str, open_on_arrival: bool) -> Robot {
    scripted_robot_exploring(personality, open_on_arrival, 0.0)
}

/// [`scripted_robot`] exploring with a constant ε.
fn scripted_robot_exploring(personality: &str, open_on_arrival: bool, epsilon: f64) -> Robot {
    let mut q = QTable::zeros(&phase_space()).with_filter(ActionFilter::RejectInvalid);
    q.set(0, MOVE_HOME, 1.0);
    for s in 1..=4 {
        q.set(s, INITIATE, 1.0);
    }
    for s in 5..=10 {
        q.set(s, GO_SERVE, 1.0);
    }
    for s in 11..=16 {
        if open_on_arrival {
            q.set(s, OPEN, 1.0);
        } else {
            q.set(s, CLOSE, 1.0);
        }
    }
    let mut params = RobotParams::new(&shipped_personality(personality));
    params.schedule.start = epsilon; // ε = 0: the scripted policy is followed
    params.schedule.floor = epsilon;
    Robot::with_table(q, params, rewards(), Orientation::Serve)
}

fn plan(ask: Ask, release: Release, patience: f64) -> EpisodePlan {
    EpisodePlan {
        strategy: Strategy { ask, orientation: Orientation::Serve, release },
        drain_start: 6.0,
        free_at: 14.0,
        patience,
        busy_touch: false,
    }
}

/// The impatient robot initiates at once (t = max(2, 6) = 6), arrives at 8
/// and opens (done at 9) while the participant drains until 14: the object
/// drops.
#[test]
fn an_early_release_drops_the_object() {
    let file = shipped::handover().expect("shipped study");
    let h = file.model_table::<HandoverModel>().cloned().expect("handover table");
    let ctx = EpisodeContext { task: &h.task, interaction: &h.interaction, arrival_wait_weight: 0.5 };
    let mut robot = scripted_robot("impatient", true);
    let mut rng = stream_rng(1, 0, 0);
    let out = run_episode(&mut robot, &plan(Ask::AfterDraining, Release::Wait, 8.0), ctx, &mut rng);
    assert_eq!(out.failure, Some(Failure::DroppedEarly));
    close(out.duration, 9.0, "duration");
    close(out.final_reward, -40.0, "final reward");
    assert!(out.events.has(event::ROBOT_DROPS_OBJECT));
    assert!(out.events.has(event::HUMAN_MOVES_TOWARDS_ROBOT), "hand entered after the robot stopped");
    assert_eq!(out.robot_actions, [Some(1), Some(3), Some(5)]);
    assert_eq!(out.events.joined(), "human_moves_towards_robot;robot_drops_object");
}

/// The patient robot initiates at 7, arrives at 14; the participant is free at
/// 14 (no wait for the arrival) and at the hand at 15 (reach 1 s), so with
/// patience 4 s they take the item with force at 19, during the robot's
/// second closing (17 → 20); they hold it until 20. Reward 40 + 2·(60 − 20)
/// = 120 (the shipped 60 s limit), two closing penalties.
#[test]
fn a_slow_release_provokes_a_forceful_take() {
    let file = shipped::handover().expect("shipped study");
    let mut h = file.model_table::<HandoverModel>().cloned().expect("handover table");
    h.interaction.force_take_drop = 0.0;
    let ctx = EpisodeContext { task: &h.task, interaction: &h.interaction, arrival_wait_weight: 0.5 };
    let mut robot = scripted_robot("patient", false);
    let mut rng = stream_rng(1, 0, 0);
    let out = run_episode(&mut robot, &plan(Ask::AfterDraining, Release::Wait, 4.0), ctx, &mut rng);
    assert_eq!(out.failure, None);
    assert!(out.forced);
    close(out.duration, 20.0, "duration");
    close(out.final_reward, 120.0, "final reward");
    close(out.immediate_reward, -4.0, "two closing penalties");
    assert!(out.events.has(event::HUMAN_TAKES_OBJECT_WITH_FORCE));
    assert!(!out.events.has(event::ROBOT_DROPS_OBJECT));
    assert_eq!(out.robot_actions, [Some(1), Some(3), Some(7)]);
}

/// A participant who asks early (H1) has the hand in the workspace when the
/// robot starts: the robot moves towards the hand; opening on arrival at 11
/// (baseline: home 5, start at 6, move 5) completes at 13, before the
/// participant is free (14): with catch_while_busy = 0 the object drops.
/// With a pulling participant who is free the same release succeeds.
#[test]
fn asking_early_and_pulling() {
    let file = shipped::handover().expect("shipped study");
    let mut h = file.model_table::<HandoverModel>().cloned().expect("handover table");
    h.interaction.catch_while_busy = 0.0;
    let ctx = EpisodeContext { task: &h.task, interaction: &h.interaction, arrival_wait_weight: 0.5 };
    let mut robot = scripted_robot("baseline", true);
    let mut rng = stream_rng(1, 0, 0);
    let out = run_episode(&mut robot, &plan(Ask::Early, Release::Pull, 8.0), ctx, &mut rng);
    assert!(out.events.has(event::ROBOT_MOVES_TOWARDS_HUMAN));
    assert_eq!(out.failure, Some(Failure::DroppedEarly));
    close(out.duration, 13.0, "drop time");

    let mut early = plan(Ask::Early, Release::Pull, 8.0);
    early.free_at = 10.0;
    let mut robot = scripted_robot("baseline", true);
    let out = run_episode(&mut robot, &early, ctx, &mut rng);
    assert_eq!(out.failure, None);
    assert!(out.events.has(event::HUMAN_HOLDS_ITEM_UNTIL_ROBOT_RELEASES));
    // Released at 13, held 1 s: 14; reward 40 + 2·(60 − 14) = 132.
    close(out.duration, 14.0, "duration");
    close(out.final_reward, 132.0, "final reward");
}

/// The robot's strategy is what its policy prefers, whatever it explores:
/// with ε = 1 its actions vary over episodes while `robot_policy` stays the
/// scripted greedy actions (initiate, serve, open); a state whose valid
/// values are all below the invalid zeros has no preferred action.
#[test]
fn the_robots_strategy_is_its_preferred_action_not_its_exploration() {
    let file = shipped::handover().expect("shipped study");
    let h = file.model_table::<HandoverModel>().cloned().expect("handover table");
    let ctx = EpisodeContext { task: &h.task, interaction: &h.interaction, arrival_wait_weight: 0.5 };
    let mut rng = stream_rng(3, 0, 0);
    let mut explored = false;
    for _ in 0..40 {
        let mut robot = scripted_robot_exploring("baseline", true, 1.0);
        let out = run_episode(&mut robot, &plan(Ask::AfterDraining, Release::Pull, 8.0), ctx, &mut rng);
        let reached = out.robot_actions.iter().filter(|a| a.is_some()).count();
        assert_eq!(&out.robot_policy[..reached], &[Some(1), Some(3), Some(5)][..reached]);
        explored |= out.robot_actions[..reached] != [Some(1), Some(3), Some(5)][..reached];
    }
    assert!(explored, "ε = 1 explores");
    let mut q = QTable::zeros(&phase_space()).with_filter(ActionFilter::RejectInvalid);
    q.set(5, GO_SERVE, -1.0);
    q.set(5, GO_DROP, -2.0);
    let params = RobotParams::new(&shipped_personality("baseline"));
    let robot = Robot::with_table(q, params, rewards(), Orientation::Serve);
    assert_eq!(robot.preferred(5), None, "every valid value below 0");
    assert_eq!(robot.preferred(0), Some(0), "a tie at 0 goes to the lowest index, the valid move home");
}

#[test]
fn shipped_robots_choose_among_the_valid_actions() {
    let file = shipped::handover().expect("shipped study");
    assert_eq!(
        file.model_table::<HandoverModel>().cloned().expect("handover").robot.action_selection,
        ActionSelection::ValidOnly
    );
}

/// The run's pace factor k ~ LogNormal(0, σ²) (`run_pace_log_sd`) scales
/// both mean secondary-task times of the run: with the episode-to-episode
/// sds at 0 an episode's insertion takes k · insertion_mean_i and its
/// draining k · drain_mean_i; σ = 0 keeps k = 1; over 20 000 runs ln k has
/// mean 0 and sd σ (standard errors σ/√n = 0.006 and about σ/√(2n) = 0.004).
#[test]
fn a_runs_pace_scales_both_secondary_task_means() {
    let file = shipped::handover().expect("shipped study");
    let mut pop = file.model_table::<HandoverModel>().cloned().expect("handover table").population;
    pop.secondary_task.insertion_sd = 0.0;
    pop.secondary_task.drain_sd = 0.0;
    pop.secondary_task.min_time = 1e-9;
    let model = PopulationModel::new(&pop).expect("population");
    let mut rng = stream_rng(21, 0, 0);
    let mut person = Participant::draw(&model, 0.0, &mut rng);
    let (insertion, drain) = (person.traits.insertion_mean, person.traits.drain_mean);
    person.start_run(0, 1.0, 0.0, &mut rng);
    assert_eq!(person.pace, 1.0);
    let plan = person.plan_episode(&model, 0.0, &mut rng);
    close(plan.drain_start, insertion, "insertion at pace 1");
    close(plan.free_at - plan.drain_start, drain, "draining at pace 1");

    const RUNS: usize = 20_000;
    let sigma = 0.8;
    let mut logs = Vec::with_capacity(RUNS);
    for order in 0..RUNS {
        person.start_run(order, 1.0, sigma, &mut rng);
        let plan = person.plan_episode(&model, 0.0, &mut rng);
        assert!((plan.drain_start - person.pace * insertion).abs() < 1e-9 * insertion.max(1.0));
        assert!(
            (plan.free_at - plan.drain_start - person.pace * drain).abs()
                < 1e-9 * drain.max(1.0) * person.pace.max(1.0)
        );
        logs.push(person.pace.ln());
    }
    let mean = logs.iter().sum::<f64>() / RUNS as f64;
    let sd = (logs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (RUNS - 1) as f64).sqrt();
    assert!(mean.abs() < 0.025, "mean ln k {mean}");
    assert!((sd - sigma).abs() < 0.016, "sd ln k {sd}");
}
