//! Calibration: over many seeded cohorts of n = 15 with the shipped defaults,
//! the qualitative findings of the paper (docs/studies.md, "What a simulated
//! cohort should reproduce") come out of the mechanism. Nothing in the model
//! draws a metric as a target; every threshold below is justified next to it.
//! Run with `--nocapture` to see the measured values.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use study::commands::check::{check_seeds, SeedsOptions};
use study::models::handover::config::{ActionSelection, HandoverModel, QTableEntries, QTableSnapshots};
use study::models::handover::shipped;

use study::models::handover::robot::{phase_space, N_STATES};
use study::models::handover::{simulate, simulate_participant, HandoverStudy, RunRow};
use study::sim::learner::QTable;
use study::stats::descriptive::describe;

const COHORTS: u64 = 120;
const N: usize = 15;
const LEVELS: [&str; 4] = ["patient", "impatient", "leader", "follower"];

fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// The sums of squares of a one-way RM-ANOVA on a subjects × levels table
/// (one value per cell): (SS_A, SS_{A×S}) (Maxwell & Delaney, *Designing
/// Experiments and Analyzing Data*, ch. 11).
fn anova_sums(y: &[[f64; 4]]) -> (f64, f64) {
    let n = y.len() as f64;
    let k = 4.0;
    let grand = y.iter().flatten().sum::<f64>() / (n * k);
    let level_means: Vec<f64> = (0..4).map(|j| y.iter().map(|r| r[j]).sum::<f64>() / n).collect();
    let subject_means: Vec<f64> = y.iter().map(|r| r.iter().sum::<f64>() / k).collect();
    let ss_a: f64 = level_means.iter().map(|m| n * (m - grand).powi(2)).sum();
    let mut ss_err = 0.0;
    for (i, r) in y.iter().enumerate() {
        for j in 0..4 {
            ss_err += (r[j] - subject_means[i] - level_means[j] + grand).powi(2);
        }
    }
    (ss_a, ss_err)
}

/// Partial η² of the within factor: SS_A / (SS_A + SS_{A×S}).
fn partial_eta_squared(y: &[[f64; 4]]) -> f64 {
    let (ss_a, ss_err) = anova_sums(y);
    if ss_a + ss_err == 0.0 {
        0.0
    } else {
        ss_a / (ss_a + ss_err)
    }
}

/// The residual mean square SS_{A×S} / ((n − 1)(k − 1)), table III's MSE.
fn residual_mean_square(y: &[[f64; 4]]) -> f64 {
    anova_sums(y).1 / ((y.len() - 1) * 3) as f64
}

/// Mean and its standard error sd / √n ([`describe`]).
fn mean_and_standard_error(v: &[f64]) -> (f64, f64) {
    let d = describe(v, 0.95).expect("at least two finite values");
    (d.mean, d.se)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        (v[m - 1] + v[m]) / 2.0
    }
}

/// The `q` quantile (type 1: the smallest value with at least q·n values at or below it).
fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[k - 1]
}

fn share(v: &[f64], pred: impl Fn(f64) -> bool) -> f64 {
    v.iter().filter(|&&x| pred(x)).count() as f64 / v.len() as f64
}

#[derive(Default)]
struct Tally {
    /// Sum over cohorts of the cohort mean, per metric and level.
    means: BTreeMap<(&'static str, &'static str), f64>,
    /// Per cohort: follower − best other level, stability and consistency.
    follower_stability_margin: Vec<f64>,
    follower_consistency_margin: Vec<f64>,
    /// Per participant (all cohorts): follower − leader action consistency.
    follower_minus_leader_consistency: Vec<f64>,
    /// Per cohort: the residual mean squares of the performance rate's and
    /// the cumulative reward's RM-ANOVA (table III's MSE).
    mse_pr: Vec<f64>,
    mse_reward: Vec<f64>,
    eta_pr: Vec<f64>,
    eta_reward: Vec<f64>,
    eta_stability: Vec<f64>,
    r_stability_pr: Vec<f64>,
    pi_gap: Vec<f64>,
    lf_gap: Vec<f64>,
    drops: BTreeMap<&'static str, f64>,
    forced: BTreeMap<&'static str, f64>,
    /// Personality runs without a successful handover, over all cohorts.
    runs_without_success: f64,
    /// Per level: cohorts with at least one run of stability 0.
    cohorts_with_zero_stability: BTreeMap<&'static str, f64>,
}

impl Tally {
    /// Prints the measured values (`--nocapture`).
    fn print(&self) {
        for (m, _) in METRICS {
            let row: Vec<String> = LEVELS.iter().map(|l| format!("{l} {:.3}", self.means[&(m, *l)])).collect();
            eprintln!("{m:24} {}", row.join("  "));
        }
        eprintln!("drops per 165 episodes:  {:?}", LEVELS.map(|l| (l, per_165(self.drops[l]))));
        eprintln!("forced per 165 episodes: {:?}", LEVELS.map(|l| (l, per_165(self.forced[l]))));
        eprintln!(
            "median partial η²: performance {:.3}, cumulative reward {:.3}, stability {:.3}",
            median(self.eta_pr.clone()),
            median(self.eta_reward.clone()),
            median(self.eta_stability.clone())
        );
        eprintln!(
            "r(stability, performance): median {:.3}, 5–95 % {:.3}–{:.3}, share ≥ .724 {:.3}, share > 0.254 (p < .05, n = 60) {:.2}",
            median(self.r_stability_pr.clone()),
            quantile(self.r_stability_pr.clone(), 0.05),
            quantile(self.r_stability_pr.clone(), 0.95),
            share(&self.r_stability_pr, |r| r >= 0.724),
            share(&self.r_stability_pr, |r| r > 0.254)
        );
        eprintln!(
            "PI impatient − patient: median {:.3} (share > 0: {:.2}); LF leader − follower: median {:.3}",
            median(self.pi_gap.clone()),
            share(&self.pi_gap, |d| d > 0.0),
            median(self.lf_gap.clone())
        );
        eprintln!(
            "follower margin: stability median {:.3} (share > 0: {:.2}); consistency mean {:.4} (share > 0: {:.2})",
            median(self.follower_stability_margin.clone()),
            share(&self.follower_stability_margin, |d| d > 0.0),
            self.follower_consistency_margin.iter().sum::<f64>() / COHORTS as f64,
            share(&self.follower_consistency_margin, |d| d > 0.0)
        );
        let (d, se) = mean_and_standard_error(&self.follower_minus_leader_consistency);
        eprintln!("consistency follower − leader per participant: {d:.4} ± {se:.4} (standard error)");
        eprintln!(
            "runs without a success: {:.3}; cohorts with a run of stability 0: {:?}",
            self.runs_without_success / (COHORTS as usize * N * 4) as f64,
            LEVELS.map(|l| (l, self.cohorts_with_zero_stability.get(l).copied().unwrap_or(0.0) / COHORTS as f64))
        );
        eprintln!(
            "MSE: performance rate median {:.1}, cumulative reward median {:.0}",
            median(self.mse_pr.clone()),
            median(self.mse_reward.clone())
        );
    }
}

/// A runs-table column and how to read it.
type Column = (&'static str, fn(&RunRow) -> f64);

const METRICS: [Column; 7] = [
    ("performance_rate", |r| r.performance_rate),
    ("cumulative_reward", |r| r.cumulative_reward),
    ("stability", |r| r.stability),
    ("avg_action_consistency", |r| r.avg_action_consistency),
    ("patient_impatient_score", |r| r.patient_impatient_score),
    ("leader_follower_score", |r| r.leader_follower_score),
    ("fluency_score", |r| r.fluency_score),
];

/// The shipped study without items and per-episode metrics, with the given
/// Q-table snapshots.
fn shipped_study(qtables: QTableSnapshots, qtable_entries: QTableEntries) -> HandoverStudy {
    edited_study(qtables, qtable_entries, |_| {})
}

/// [`shipped_study`] with `edit` applied to the study file's model first.
fn edited_study(
    qtables: QTableSnapshots,
    qtable_entries: QTableEntries,
    edit: impl FnOnce(&mut HandoverModel),
) -> HandoverStudy {
    let mut file = shipped::handover().expect("shipped study parses");
    edit(file.model_table_mut::<HandoverModel>().expect("handover table"));
    let mut study = HandoverStudy::from_file(&file).expect("resolves");
    let mut output = study.output().clone();
    output.items = false;
    output.episode_metrics = false;
    output.qtables = qtables;
    output.qtable_entries = qtable_entries;
    study.set_output(output);
    study
}

fn run_cohorts(study: &HandoverStudy) -> Tally {
    let mut t = Tally::default();
    for seed in 0..COHORTS {
        let out = simulate(study, 0xC0FFEE + seed, N, None).expect("simulates");
        let level = |name: &str| LEVELS.iter().position(|l| *l == name);
        let mut table: BTreeMap<&str, Vec<[f64; 4]>> = BTreeMap::new();
        for (m, _) in METRICS {
            table.insert(m, vec![[0.0; 4]; N]);
        }
        let (mut stab, mut pr) = (Vec::new(), Vec::new());
        for r in &out.runs {
            if let Some(j) = level(&r.personality) {
                for (m, f) in METRICS {
                    if let Some(rows) = table.get_mut(m) {
                        rows[r.participant][j] = f(r);
                    }
                }
                stab.push(r.stability);
                pr.push(r.performance_rate);
            }
        }
        let level_mean = |m: &str, j: usize| table[m].iter().map(|r| r[j]).sum::<f64>() / N as f64;
        for (m, _) in METRICS {
            for (j, l) in LEVELS.iter().enumerate() {
                *t.means.entry((m, *l)).or_default() += level_mean(m, j) / COHORTS as f64;
            }
        }
        let margin = |m: &str| level_mean(m, 3) - (0..3).map(|j| level_mean(m, j)).fold(f64::NEG_INFINITY, f64::max);
        t.follower_stability_margin.push(margin("stability"));
        t.follower_consistency_margin.push(margin("avg_action_consistency"));
        t.eta_pr.push(partial_eta_squared(&table["performance_rate"]));
        t.mse_pr.push(residual_mean_square(&table["performance_rate"]));
        t.mse_reward.push(residual_mean_square(&table["cumulative_reward"]));
        t.follower_minus_leader_consistency.extend(table["avg_action_consistency"].iter().map(|r| r[3] - r[2]));
        t.eta_reward.push(partial_eta_squared(&table["cumulative_reward"]));
        t.eta_stability.push(partial_eta_squared(&table["stability"]));
        t.r_stability_pr.push(pearson(&stab, &pr));
        t.runs_without_success += pr.iter().filter(|&&x| x == 0.0).count() as f64;
        for (j, l) in LEVELS.iter().enumerate() {
            if table["stability"].iter().any(|r| r[j] == 0.0) {
                *t.cohorts_with_zero_stability.entry(l).or_default() += 1.0;
            }
        }
        t.pi_gap.push(level_mean("patient_impatient_score", 1) - level_mean("patient_impatient_score", 0));
        t.lf_gap.push(level_mean("leader_follower_score", 2) - level_mean("leader_follower_score", 3));
        for e in &out.episodes {
            if let Some(j) = level(&e.personality) {
                let l = LEVELS[j];
                if e.events.contains("robot_drops_object") {
                    *t.drops.entry(l).or_default() += 1.0;
                }
                if e.events.contains("human_takes_object_with_force") {
                    *t.forced.entry(l).or_default() += 1.0;
                }
            }
        }
    }
    t
}

/// Counts per 165 episodes (15 participants × 11 episodes, one personality):
/// the unit of tables V and VIII.
fn per_165(count: f64) -> f64 {
    count / COHORTS as f64
}

#[test]
fn simulated_cohorts_reproduce_the_papers_findings() {
    let t = run_cohorts(&shipped_study(QTableSnapshots::None, QTableEntries::Valid));
    t.print();
    let mean = |m: &str, l: &str| t.means[&(m, l)];

    // 1. Personality does not move performance much. Table III: F(3, 42) =
    //    1.64 for the performance rate (MSE 560.57) and 1.54 for the
    //    cumulative reward, i.e. partial η² = 3F / (3F + 42) = .105 and .099,
    //    against .29 for stability (F = 5.76); the performance-rate means of
    //    the four personalities then have a spread (sd over the levels) of
    //    √(F·MSE·3 / (15·4)) = 6.8 points. Criteria: the personality means of
    //    the performance rate (pooled over cohorts) spread by at most 7
    //    points; the typical (median) cohort's partial η² of performance and
    //    reward is below .25 (at n = 15 even a null effect gives .067 on
    //    average) and below that of stability.
    let prs: Vec<f64> = LEVELS.iter().map(|l| mean("performance_rate", l)).collect();
    let pr_mean = prs.iter().sum::<f64>() / 4.0;
    let pr_spread = (prs.iter().map(|x| (x - pr_mean).powi(2)).sum::<f64>() / 4.0).sqrt();
    eprintln!("performance-rate spread of the personality means: {pr_spread:.2} points");
    assert!(pr_spread <= 7.0, "performance-rate spread {pr_spread}");
    let (eta_pr, eta_rw, eta_st) =
        (median(t.eta_pr.clone()), median(t.eta_reward.clone()), median(t.eta_stability.clone()));
    assert!(eta_pr < 0.25, "performance rate partial η² {eta_pr}");
    assert!(eta_rw < 0.25, "cumulative reward partial η² {eta_rw}");
    assert!(
        eta_pr < eta_st && eta_rw < eta_st,
        "personality moves stability ({eta_st}) more than performance ({eta_pr}, {eta_rw})"
    );
    // The residual mean square of the performance rate is what the
    // participants' run-to-run pace (`run_pace_log_sd`) was chosen for: the
    // paper's 560.57 against about 13² = 170 from the binomial noise of 11
    // episodes. Criterion: the median cohort's MSE lies within a factor of
    // two of it (at n = 15 a cohort's MSE has 42 degrees of freedom, a
    // relative sd of about √(2/42) = 22 %).
    let mse = median(t.mse_pr.clone());
    assert!((560.57 / 2.0..560.57 * 2.0).contains(&mse), "performance-rate MSE {mse}");

    // 2. The follower has the highest stability (median 0.65, the highest of
    //    the four, figure 6) and the highest action consistency, the impatient
    //    robot the lowest (figure 8; Tukey: follower above impatient, p =
    //    .021, and above leader, p = .038). Criteria: pooled over the cohorts
    //    the follower's stability is above every other personality's by at
    //    least 0.05, and highest in at least 70 % of the cohorts (the leader,
    //    whose serve bonus settles its orientation preference, comes second
    //    and overtakes it in about a sixth of the cohorts of 15; the paper's
    //    follower–leader difference, Tukey p = .023, is one cohort). Action
    //    consistency (section IV-C4's formula: argmax over all 8 actions of
    //    all 17 states, over the 10 pairs of consecutive snapshots): the
    //    follower is above every other personality pooled over the cohorts,
    //    its mean lead over the leader (the next) exceeds twice its standard
    //    error over the 1 800 participants, and it is the highest in more than
    //    half of the cohorts; the impatient robot is the lowest. The lead is
    //    small (about 0.003, half a best-action change per run, against the
    //    paper's 0.02): `consistency_lead_is_less_exploration_net_of_zero_crossings`
    //    below pins where it comes from, and
    //    `follower_only_ties_the_leader_when_invalid_choices_are_redrawn` why
    //    ε-greedy ranges over the valid actions.
    for l in &LEVELS[..3] {
        assert!(mean("stability", "follower") > mean("stability", l) + 0.05, "stability follower vs {l}");
    }
    assert!(share(&t.follower_stability_margin, |d| d > 0.0) >= 0.7);
    let ac = |l: &str| mean("avg_action_consistency", l);
    for l in &LEVELS[..3] {
        assert!(ac("follower") > ac(l), "consistency follower {} vs {l} {}", ac("follower"), ac(l));
    }
    let (lead, se) = mean_and_standard_error(&t.follower_minus_leader_consistency);
    assert!(lead > 2.0 * se, "consistency follower − leader {lead} ± {se}");
    assert!(share(&t.follower_consistency_margin, |d| d > 0.0) > 0.5);
    assert!(LEVELS.iter().all(|l| *l == "impatient" || ac("impatient") < ac(l)), "consistency impatient lowest");

    // 3. The impatient robot drops the object most, the patient robot
    //    provokes the most forceful takes (table V: 36 drops vs at most 14;
    //    47 forceful takes vs at most 18, ratios ≈ 2.6). Criterion: each is at
    //    least 1.25 times the next personality's count, pooled over cohorts.
    let next =
        |m: &BTreeMap<&str, f64>, top: &str| LEVELS.iter().filter(|l| **l != top).map(|l| m[l]).fold(0.0, f64::max);
    assert!(t.drops["impatient"] >= 1.25 * next(&t.drops, "impatient"), "drops {:?}", t.drops);
    assert!(t.forced["patient"] >= 1.25 * next(&t.forced, "patient"), "forceful takes {:?}", t.forced);

    // 4. Patient_Impatient separates patient from impatient (Tukey p = .017
    //    at n = 15), Leader_Follower barely separates leader from follower
    //    (both ≈ the midpoint, F = 2.06, n.s.). Criterion: the impatient robot
    //    is rated more impatient than the patient one by at least 0.5 scale
    //    points (median cohort) and in at least 90 % of cohorts; the
    //    leader–follower gap is under 0.3 points and under a third of it.
    let pi = median(t.pi_gap.clone());
    let lf = median(t.lf_gap.clone()).abs();
    assert!(pi >= 0.5, "PI gap {pi}");
    assert!(share(&t.pi_gap, |d| d > 0.0) >= 0.9);
    assert!(lf < 0.3 && lf < pi / 3.0, "LF gap {lf} vs PI gap {pi}");

    // 5. Stability and performance rate correlate strongly and positively
    //    (the paper: r = .724 over the 60 personality runs). In the mechanism
    //    a failure makes the participant shift and turns the robot's
    //    preference in the failed states (their values fall below the invalid
    //    zeros, or below the alternative), while a success leaves both
    //    strategies as they were; the robot's exploratory choices are not
    //    strategy changes. Criteria: median r ≥ 0.6, r significant at .05
    //    (r > 0.254 for n = 60) in at least 95 % of cohorts, and the paper's
    //    r inside the central 90 % of the simulated cohorts' r (it is a
    //    plausible draw from the model).
    let r = median(t.r_stability_pr.clone());
    assert!(r >= 0.6, "median r {r}");
    assert!(share(&t.r_stability_pr, |x| x > 0.254) >= 0.95);
    let (lo, hi) = (quantile(t.r_stability_pr.clone(), 0.05), quantile(t.r_stability_pr.clone(), 0.95));
    assert!(lo < 0.724 && 0.724 < hi, "the paper's r = .724 outside the simulated 5–95 % range {lo}–{hi}");
}

/// Changes of a state's best action ([`QTable::argmax_all`]: over all 8
/// actions, invalid entries 0, lowest index among ties, as the
/// action-consistency metric),
/// summed per personality over runs.
#[derive(Default)]
struct BestActionChanges {
    runs: f64,
    /// From one valid action to another.
    between_valid: f64,
    /// To or from an invalid entry's 0: every valid value of the state
    /// crossed below, or back above, 0.
    zero_crossings: f64,
    /// Zero crossings between the snapshots around a failed episode.
    crossings_after_failure: f64,
    failures: f64,
}

/// Where the follower's lead on action consistency comes from, over 4 000
/// simulated participants (one simulated at a time; every run's snapshots
/// after each of its 11 episodes). A change of best action in a state is
/// either between two valid actions, or a crossing of 0 by the state's
/// best valid value (then the best action is an invalid entry's fixed 0).
/// Checked: (1) the two kinds add up to each run's `avg_action_consistency`
/// (1 − changes / (17 states × 10 snapshot pairs)); (2) the follower, whose
/// ε is lowest, changes between valid actions least of the four (measured
/// 3.20 per run against the leader's 3.69 and 4.9–5.3 for the baseline ε
/// schedule); (3) its α = 0.5 makes a failure push a state across 0 more
/// often than any α = 0.15 robot (0.45 against 0.37–0.40 crossings per
/// failure), which takes back part of the lead: (4) in all the follower
/// changes its best action at least 0.2 times per run less than the leader
/// (measured 4.72 against 5.25; the standard error of a personality's mean
/// is about ±0.04).
#[test]
fn consistency_lead_is_less_exploration_net_of_zero_crossings() {
    const PARTICIPANTS: usize = 4000;
    let study = shipped_study(QTableSnapshots::EveryEpisode, QTableEntries::Valid);
    let layout = QTable::zeros(&phase_space());
    let mut changes: BTreeMap<String, BestActionChanges> = BTreeMap::new();
    for p in 0..PARTICIPANTS {
        let out = simulate_participant(&study, 0xAC0_0000, p);
        for run in &out.runs {
            let name = run.personality.as_str();
            let failed: Vec<bool> = out.episodes.iter().filter(|e| e.personality == name).map(|e| !e.success).collect();
            let episodes = failed.len();
            assert!(episodes >= 2, "{name}: {episodes} episodes");
            // The snapshot after each episode, rebuilt from its valid entries.
            let mut snapshots = vec![layout.clone(); episodes];
            for row in out.qtables.iter().filter(|r| r.personality == name) {
                snapshots[row.episode].set(row.state, row.action, row.q);
            }
            let best: Vec<Vec<Option<usize>>> =
                snapshots.iter().map(|q| (0..N_STATES).map(|s| q.argmax_all(s)).collect()).collect();
            let c = changes.entry(name.to_string()).or_default();
            c.runs += 1.0;
            let mut run_changes = 0.0;
            for e in 1..episodes {
                c.failures += f64::from(u8::from(failed[e]));
                for (s, (&before, &after)) in best[e - 1].iter().zip(&best[e]).enumerate() {
                    let (Some(before), Some(after)) = (before, after) else { continue };
                    if before == after {
                        continue;
                    }
                    run_changes += 1.0;
                    if layout.is_valid(s, before) && layout.is_valid(s, after) {
                        c.between_valid += 1.0;
                    } else {
                        c.zero_crossings += 1.0;
                        if failed[e] {
                            c.crossings_after_failure += 1.0;
                        }
                    }
                }
            }
            let consistency = 1.0 - run_changes / (N_STATES * (episodes - 1)) as f64;
            assert!(
                (consistency - run.avg_action_consistency).abs() < 1e-12,
                "participant {p} {name}: {consistency} vs {}",
                run.avg_action_consistency
            );
        }
    }
    for (name, c) in &changes {
        eprintln!(
            "{name:10} per run: between valid actions {:.3}, zero crossings {:.3}; crossings per failure {:.3}",
            c.between_valid / c.runs,
            c.zero_crossings / c.runs,
            c.crossings_after_failure / c.failures
        );
    }
    let per_run = |l: &str, f: fn(&BestActionChanges) -> f64| f(&changes[l]) / changes[l].runs;
    for l in &LEVELS[..3] {
        assert!(
            per_run("follower", |c| c.between_valid) < per_run(l, |c| c.between_valid),
            "follower changes between valid actions less than {l}"
        );
    }
    let per_failure = |l: &str| changes[l].crossings_after_failure / changes[l].failures;
    for l in &LEVELS[..3] {
        assert!(per_failure("follower") > per_failure(l), "crossings per failure, follower vs {l}");
    }
    let total = |c: &BestActionChanges| c.between_valid + c.zero_crossings;
    assert!(per_run("follower", total) + 0.2 < per_run("leader", total), "best-action changes per run");
}

/// Why ε-greedy ranges over the valid actions (`action_selection =
/// "valid_only"`, section III-C2: "the agent only considers actions
/// appropriate for the specific stage"). Read literally, algorithm 2 draws
/// the ε-greedy choice over all 8 actions and repeats an invalid one; the
/// other action of a two-action state is then taken with probability (ε/8)
/// / (1 − ε + 2ε/8) (0.05 at ε = 0.3) instead of ε/2 (0.15), so the
/// personalities' ε schedules, the one thing that sets the follower apart
/// from the leader besides its α, change their choices little, and the
/// follower's faster learning from failures (its α = 0.5 values cross below
/// the invalid zeros more often) is no longer outweighed. Checked on the
/// same 120 cohorts with `action_selection = "reject_invalid"`: both
/// criteria of the follower's lead in `simulated_cohorts_reproduce_the_papers_findings`
/// fail (its mean lead over the leader is not above twice its standard error,
/// and it is the highest in at most half of the cohorts) (measured: follower −
/// leader −0.0012 ± 0.0007, highest in 41 % of the cohorts, against +0.0028
/// ± 0.0007 and 60 % with the shipped reading).
#[test]
fn follower_only_ties_the_leader_when_invalid_choices_are_redrawn() {
    let t = run_cohorts(&edited_study(QTableSnapshots::None, QTableEntries::Valid, |h| {
        h.robot.action_selection = ActionSelection::RejectInvalid;
    }));
    t.print();
    let (lead, se) = mean_and_standard_error(&t.follower_minus_leader_consistency);
    assert!(lead <= 2.0 * se, "consistency follower − leader {lead} ± {se}");
    assert!(share(&t.follower_consistency_margin, |d| d > 0.0) <= 0.5);
}

// ---------------------------------------------------------------------------
// Table III over 40 cohorts: for every metric, the simulated median F and
// the share of cohorts with p_GG < .05 against the paper's F and
// significance (`data/papers/handover_table3.csv`), as
// `study check studies/handover.toml --seeds 1..41` prints them, for the
// shipped study file and for the readings of section IV-C4 the README's
// table lists. Run with `--nocapture` to see every figure.
//
// A metric *reproduces* table III when its median F lies within
// max(1.5, 0.5 × paper F) of the paper's F and it is significant in at
// least half of the cohorts exactly where the paper found it significant.

/// The paper's table III: (metric, F, significant at .05).
fn paper() -> Vec<(String, f64, bool)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/papers/handover_table3.csv");
    let text = std::fs::read_to_string(path).expect("data/papers/handover_table3.csv");
    text.lines()
        .skip(1)
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            (f[0].to_string(), f[4].parse().expect("F"), f[6] != "ns")
        })
        .collect()
}

/// Median F and share significant of one metric over the seeds.
#[derive(Debug, Clone, Copy)]
struct Simulated {
    median_f: f64,
    share: f64,
}

impl Simulated {
    /// Whether the metric reproduces the paper's row (module docs).
    fn reproduces(self, paper_f: f64, paper_significant: bool) -> bool {
        let close = (self.median_f - paper_f).abs() <= (0.5 * paper_f).max(1.5);
        close && (self.share >= 0.5) == paper_significant
    }
}

/// The shipped study file with `edits` applied (each replaces the first
/// occurrence of an exact text).
fn study_file(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/handover.toml");
    let mut text = std::fs::read_to_string(shipped).expect("studies/handover.toml");
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} is not a line of the shipped study file");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).expect("writes the study file");
    path
}

/// Table III over seeds 1..41 for the study file `path`.
fn table3(path: &Path) -> BTreeMap<String, Simulated> {
    let report =
        check_seeds(&SeedsOptions { study: path.to_path_buf(), seeds: (1..41).collect(), ..SeedsOptions::default() })
            .expect("the seeds run");
    assert!(report.failures.is_empty(), "{:?}", report.failures);
    report
        .rows
        .iter()
        .filter_map(|r| {
            let metric = r.analysis.strip_prefix("rm_anova[")?.strip_suffix(']')?;
            Some((metric.to_string(), Simulated { median_f: r.median?, share: r.share()? }))
        })
        .collect()
}

/// Prints the reading's table and returns the metrics that reproduce the paper.
fn reproduced(name: &str, table: &BTreeMap<String, Simulated>) -> Vec<String> {
    println!("{name}:");
    let mut ok = Vec::new();
    for (metric, f, significant) in paper() {
        let s = table[&metric];
        let yes = s.reproduces(f, significant);
        println!(
            "  {metric:<26} paper F {f:>5.2} {:<3}  simulated median F {:>6.2}, significant in {:>3.0} %  {}",
            if significant { "sig" } else { "ns" },
            s.median_f,
            100.0 * s.share,
            if yes { "reproduces" } else { "differs" }
        );
        if yes {
            ok.push(metric);
        }
    }
    ok
}

#[test]
fn shipped_reading_reproduces_eight_rows_and_not_the_followers_q_scale() {
    let dir = tempfile::tempdir().expect("temp dir");
    let t = table3(&study_file(dir.path(), "shipped", &[]));
    let ok = reproduced("shipped", &t);
    let expected = [
        "cumulative_reward",
        "fluency_score",
        "leader_follower_score",
        "patient_impatient_score",
        "performance_rate",
        "stability",
        "total_strategy_changes",
        "avg_entropy",
    ];
    for m in expected {
        assert!(ok.iter().any(|o| o == m), "{m} no longer reproduces table III: {:?}", t[m]);
    }
    // The follower's α = 0.5 moves its Q-values more per update: Q-gap and
    // convergence separate the personalities in every cohort (README).
    assert!(t["avg_qgap"].median_f > 10.0 && t["avg_qgap"].share > 0.9, "{:?}", t["avg_qgap"]);
    assert!(t["avg_convergence"].median_f > 20.0 && t["avg_convergence"].share > 0.9, "{:?}", t["avg_convergence"]);
    // Action consistency: F near the paper's, significant in too few cohorts.
    let ac = t["avg_action_consistency"];
    assert!((ac.median_f - 3.35).abs() <= 1.675 && ac.share < 0.5, "{ac:?}");
}

#[test]
fn a_q_table_carried_over_the_runs_brings_qgap_to_the_paper_but_not_convergence() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = study_file(dir.path(), "carried", &[("q_table = \"per_run\"", "q_table = \"per_participant\"")]);
    let t = table3(&path);
    let ok = reproduced("q_table = per_participant", &t);
    assert!(ok.iter().any(|m| m == "avg_qgap"), "{:?}", t["avg_qgap"]);
    assert!(t["avg_convergence"].median_f > 20.0, "{:?}", t["avg_convergence"]);
    // … at the price of the strategy effects the paper found.
    assert!(t["stability"].share < 0.5, "{:?}", t["stability"]);
    assert!(t["avg_entropy"].median_f < 1.0, "{:?}", t["avg_entropy"]);
}

#[test]
fn on_the_softmax_policy_qgap_and_convergence_no_longer_separate_the_personalities() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = study_file(dir.path(), "policy", &[("measured_on = \"q_values\"", "measured_on = \"policy\"")]);
    let t = table3(&path);
    reproduced("measured_on = policy", &t);
    for m in ["avg_qgap", "avg_convergence"] {
        assert!(t[m].median_f < 4.0 && t[m].share < 0.5, "{m}: {:?}", t[m]);
    }
    // The other rows do not read the Q-gap or the convergence.
    let shipped = table3(&study_file(dir.path(), "shipped", &[]));
    for m in ["stability", "avg_entropy", "avg_action_consistency"] {
        assert_eq!(t[m].median_f, shipped[m].median_f, "{m}");
    }
}
