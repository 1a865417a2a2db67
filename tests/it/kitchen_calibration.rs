//! The directions of section 6 of the kitchen study's spec over seeded
//! cohorts of the shipped study (Thomaz, Hoffman & Breazeal 2005 report no
//! numbers: no effect here is a target value, only its direction):
//!
//! - standard Q-learning with the environment's reward alone needs far more
//!   actions to its first goal than a session has (median ≥ 10 × 600), and
//!   in `plain` fewer than half of the agents learn the task;
//! - human reward makes learning within a session feasible (first goals in
//!   `plain` and `undo`, none for the reference within 600 actions);
//! - misattribution rises with the teachers' latency and slows learning (the
//!   shipped file's latency sweep);
//! - anticipatory rewards appear only with gaze;
//! - under `credit = "latest"` gaze raises misattribution and slows
//!   learning; under `"gaze_aware"` with veto gaze helps (both regimes);
//! - feedback habituates, more for teachers whose agent reached goals;
//! - undo helps (more first goals, fewer disasters);
//! - drift makes a teacher's rewards for the same judgement change over the session.

use std::path::Path;

use study::models::kitchen::config::{Credit, KitchenModel};
use study::models::kitchen::reference::run_reference;
use study::models::kitchen::rows::SessionRow;
use study::models::kitchen::sweep::{run_sweep, summarise, SweepRow};
use study::models::kitchen::{simulate, KitchenStudy};
use study::models::parse_study;

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/kitchen.toml"));
const SEEDS: [u64; 3] = [1, 2, 3];

fn shipped() -> KitchenStudy {
    with(|_| {})
}

/// The shipped study with `edit` applied to its `[kitchen]` table (rebuilt,
/// as the world and the population are built from it).
fn with(edit: impl FnOnce(&mut KitchenModel)) -> KitchenStudy {
    let file = parse_study(SHIPPED, Path::new("studies/kitchen.toml")).expect("parses");
    let s = KitchenStudy::from_file(&file).expect("resolves");
    let mut model = s.model.clone();
    model.timing.reference_seeds = 0;
    model.output.rewards = true;
    model.output.episodes = false;
    model.latency_sweep = None;
    edit(&mut model);
    KitchenStudy::new(model, s.levels).expect("rebuilds")
}

/// The sessions of cohorts of 80 over `SEEDS`.
fn sessions(s: &KitchenStudy) -> Vec<SessionRow> {
    SEEDS.iter().flat_map(|&seed| simulate(s, seed, 80, None).expect("simulates").sessions).collect()
}

fn cell<'a>(rows: &'a [SessionRow], c: &str) -> Vec<&'a SessionRow> {
    rows.iter().filter(|r| r.condition == c).collect()
}

fn mean(rows: &[&SessionRow], f: impl Fn(&SessionRow) -> f64) -> f64 {
    rows.iter().map(|r| f(r)).sum::<f64>() / rows.len().max(1) as f64
}

fn first_goals(rows: &[&SessionRow]) -> usize {
    rows.iter().filter(|r| r.first_goal_reached == 1).count()
}

/// Spearman's ρ of two samples (average ranks for ties).
fn spearman(x: &[f64], y: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < idx.len() {
            let mut j = i;
            while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
                j += 1;
            }
            for k in i..=j {
                r[idx[k]] = (i + j) as f64 / 2.0 + 1.0;
            }
            i = j + 1;
        }
        r
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let vx: f64 = rx.iter().map(|a| (a - mx).powi(2)).sum();
    let vy: f64 = ry.iter().map(|b| (b - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

#[test]
fn environment_reward_alone_needs_far_more_actions_than_a_session_has() {
    let s = with(|m| m.timing.reference_episodes = 1_200);
    let mut firsts: Vec<u64> = (0..4)
        .map(|r| {
            let rows = run_reference(&s, 7, r);
            rows.iter().find(|e| e.outcome == "goal").map_or(u64::MAX, |e| e.cumulative_actions)
        })
        .collect();
    firsts.sort_unstable();
    eprintln!("reference: actions to the first goal per seed {firsts:?}");
    assert!(firsts.iter().all(|&a| a > 600), "a reference agent reached a goal within one session: {firsts:?}");
    assert!(firsts[1] >= 6_000 && firsts[2] >= 6_000, "median first goal after {firsts:?} actions");
}

#[test]
fn the_shipped_cohorts_show_the_papers_directions() {
    let s = shipped();
    let rows = sessions(&s);
    let (plain, gaze, undo) = (cell(&rows, "plain"), cell(&rows, "gaze"), cell(&rows, "undo"));
    for c in ["plain", "gaze", "undo", "gaze_undo"] {
        let r = cell(&rows, c);
        eprintln!(
            "latest, {c}: first goals {}/{}, learned {}, disasters {:.2}, misattributed {:.3}, anticipatory {:.3}, habituation {:.3}, quit {}",
            first_goals(&r),
            r.len(),
            r.iter().filter(|x| x.learned == 1).count(),
            mean(&r, |x| x.disasters as f64),
            mean(&r, |x| x.misattributed_share),
            mean(&r, |x| x.anticipatory_share),
            mean(&r, |x| x.habituation),
            r.iter().filter(|x| x.quit == 1).count()
        );
    }
    // standard Q-learning with interactive reward: most agents do not learn
    let learned = plain.iter().filter(|r| r.learned == 1).count();
    assert!(2 * learned < plain.len(), "plain: {learned} of {} learned", plain.len());
    // human reward makes a first goal within a session feasible
    assert!(first_goals(&plain) + first_goals(&undo) >= 10, "{} + {}", first_goals(&plain), first_goals(&undo));
    // anticipatory rewards only with gaze
    assert!(rows.iter().filter(|r| r.gaze == "off").all(|r| r.anticipatory_share == 0.0));
    assert!(mean(&gaze, |r| r.anticipatory_share) > 0.2);
    // under latest credit, gaze misattributes and slows learning
    assert!(mean(&gaze, |r| r.misattributed_share) > mean(&plain, |r| r.misattributed_share) + 0.1);
    assert!(first_goals(&gaze) < first_goals(&plain), "gaze {} vs plain {}", first_goals(&gaze), first_goals(&plain));
    // undo helps
    assert!(first_goals(&undo) > first_goals(&plain), "undo {} vs plain {}", first_goals(&undo), first_goals(&plain));
    assert!(mean(&undo, |r| r.disasters as f64) < mean(&plain, |r| r.disasters as f64));
    assert!(undo.iter().any(|r| r.undos > 0));
    // habituation: feedback falls, more where the agent reached goals
    let all: Vec<&SessionRow> = rows.iter().collect();
    assert!(mean(&all, |r| r.habituation) < 0.0);
    let goals: Vec<f64> = rows.iter().map(|r| r.goals as f64).collect();
    let hab: Vec<f64> = rows.iter().map(|r| r.habituation).collect();
    assert!(spearman(&goals, &hab) < 0.0, "ρ(goals, habituation) = {}", spearman(&goals, &hab));
    // quitting stays a minority outcome
    assert!(2 * rows.iter().filter(|r| r.quit == 1).count() < rows.len());
}

#[test]
fn gaze_aware_credit_with_veto_lets_gaze_help() {
    let latest = sessions(&shipped());
    let rows = sessions(&with(|m| {
        m.agent.credit = Credit::GazeAware;
        m.agent.veto = true;
    }));
    let (plain, gaze) = (cell(&rows, "plain"), cell(&rows, "gaze"));
    let gaze_latest = cell(&latest, "gaze");
    let goals = |r: &[&SessionRow]| r.iter().map(|x| x.goals).sum::<usize>();
    eprintln!(
        "gaze_aware + veto: first goals gaze {} (under latest {}) vs plain {}; goals {} vs {}; disasters {:.2} vs {:.2}; misattributed {:.3} vs {:.3}",
        first_goals(&gaze),
        first_goals(&gaze_latest),
        first_goals(&plain),
        goals(&gaze),
        goals(&plain),
        mean(&gaze, |r| r.disasters as f64),
        mean(&plain, |r| r.disasters as f64),
        mean(&gaze, |r| r.misattributed_share),
        mean(&plain, |r| r.misattributed_share)
    );
    // the credit rule decides what gaze does: far more first goals than under latest
    assert!(
        first_goals(&gaze) >= 3 * first_goals(&gaze_latest).max(1),
        "gaze: {} vs {}",
        first_goals(&gaze),
        first_goals(&gaze_latest)
    );
    assert!(mean(&gaze, |r| r.misattributed_share) < mean(&gaze_latest, |r| r.misattributed_share));
    // and gaze now helps: at least as many goals as plain, fewer disasters
    assert!(first_goals(&gaze) >= first_goals(&plain) && goals(&gaze) > goals(&plain));
    assert!(mean(&gaze, |r| r.disasters as f64) < mean(&plain, |r| r.disasters as f64));
    assert!(gaze.iter().map(|r| r.vetoes).sum::<u32>() > 0 && plain.iter().all(|r| r.vetoes == 0));
}

#[test]
fn misattribution_rises_with_latency_and_slows_learning() {
    // the shipped file's latency sweep, at the spec's three values, over SEEDS
    let s = shipped();
    let file = parse_study(SHIPPED, Path::new("studies/kitchen.toml")).expect("parses");
    let shipped_sweep = KitchenStudy::from_file(&file).expect("resolves").model.latency_sweep;
    let mut sweep = shipped_sweep.expect("the shipped study sweeps the latency");
    assert_eq!(sweep.quitting, Some(false));
    sweep.medians = vec![0.6, 1.2, 2.4];
    let rows: Vec<SweepRow> =
        SEEDS.iter().flat_map(|&seed| run_sweep(&s, &sweep, seed, None).expect("sweeps")).collect();
    let plain: Vec<&SweepRow> = rows.iter().filter(|r| r.gaze == "off").collect();
    let shares: Vec<f64> = sweep
        .medians
        .iter()
        .map(|&v| {
            let at: Vec<f64> = plain.iter().filter(|r| r.latency == v).map(|r| r.misattributed_share).collect();
            at.iter().sum::<f64>() / at.len().max(1) as f64
        })
        .collect();
    let mis: Vec<f64> = plain.iter().map(|r| r.misattributed_share).collect();
    let slow: Vec<f64> = plain.iter().map(|r| r.actions_to_first_goal as f64).collect();
    eprintln!("misattributed share without gaze by latency 0.6/1.2/2.4 s: {shares:?}; ρ = {}", spearman(&mis, &slow));
    assert!(shares[0] < shares[1] && shares[1] < shares[2], "misattributed share by latency: {shares:?}");
    assert!(spearman(&mis, &slow) > 0.0, "ρ(misattributed, actions to first goal) = {}", spearman(&mis, &slow));
    // the summary the run writes says the same per cell
    let levels = s.levels.clone();
    let summary = summarise(&rows, &levels, 0.95).expect("summarises");
    for cell in ["plain", "undo"] {
        let m: Vec<f64> = summary
            .iter()
            .filter(|r| r.condition == cell && r.metric == "misattributed_share")
            .map(|r| r.mean)
            .collect();
        assert!(m.len() == 3 && m[0] < m[2], "{cell}: {m:?}");
    }
}

#[test]
fn drift_changes_the_rewards_for_the_same_judgement() {
    // the mean |first-third − last-third| difference of a teacher's rewards for good actions
    let change = |drift: f64| {
        let s = with(|m| {
            m.population.drift_per_minute = drift;
            m.population.motivation.quitting = false;
            m.population.noise = 0.0;
        });
        let out = simulate(&s, 4, 40, None).expect("simulates");
        let mut diffs = Vec::new();
        for r in &out.sessions {
            let good: Vec<_> =
                out.rewards.iter().filter(|w| w.participant == r.participant && w.appraisal == "good").collect();
            let third = r.session_seconds / 3.0;
            let m = |lo: f64, hi: f64| {
                let v: Vec<f64> =
                    good.iter().filter(|w| w.t_decided >= lo && w.t_decided < hi).map(|w| w.value).collect();
                (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
            };
            if let (Some(a), Some(b)) = (m(0.0, third), m(2.0 * third, f64::INFINITY)) {
                diffs.push((a - b).abs());
            }
        }
        diffs.iter().sum::<f64>() / diffs.len().max(1) as f64
    };
    let (none, some) = (change(0.0), change(0.1));
    eprintln!("mean |first − last third| of good rewards: drift 0 {none:.3}, drift 0.1/min {some:.3}");
    assert!(some > none + 0.05, "drift 0: {none}, drift 0.1: {some}");
}
