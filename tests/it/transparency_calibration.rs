//! Calibration: over many seeded cohorts of n = 28 with the shipped defaults,
//! the findings docs/studies.md lists under "What a simulated cohort should
//! reproduce" come out of the mechanism. Nothing in the model draws a measure
//! as a target; every threshold below is justified next to it. Run with
//! `--nocapture` to see the measured values.

use std::path::Path;

use study::models::parse_study;
use study::models::transparency::config::OutputConfig;
use study::models::transparency::{simulate, ParticipantRow, TransparencyStudy};
use study::stats::reliability::cronbach_alpha;

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/transparency.toml"));
const COHORTS: u64 = 200;
const N: usize = 28;

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn sd(v: &[f64]) -> f64 {
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt()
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

/// The `q`-quantile by linear interpolation between order statistics (R's type 7).
fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let h = (v.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

fn share(v: &[f64], pred: impl Fn(f64) -> bool) -> f64 {
    v.iter().filter(|&&x| pred(x)).count() as f64 / v.len() as f64
}

/// Welch's t of b − a.
fn welch_t(a: &[f64], b: &[f64]) -> f64 {
    let se = (sd(a).powi(2) / a.len() as f64 + sd(b).powi(2) / b.len() as f64).sqrt();
    if se == 0.0 {
        0.0
    } else {
        (mean(b) - mean(a)) / se
    }
}

#[derive(Default)]
struct Tally {
    /// Per cohort, C2 − C1.
    reward_gap: Vec<f64>,
    switch_gap: Vec<f64>,
    ec_gap: Vec<f64>,
    ec_t: Vec<f64>,
    alpha: Vec<f64>,
    /// Per cohort and condition: mean, sd of EC.
    ec_mean: [Vec<f64>; 2],
    ec_sd: [Vec<f64>; 2],
    /// Pooled over cohorts, per condition.
    pooled: [Vec<ParticipantRow>; 2],
    /// Counts of each feedback value −3 … 3, per condition.
    rewards: [[f64; 7]; 2],
}

fn run_cohorts() -> Tally {
    let file = parse_study(SHIPPED, Path::new("studies/transparency.toml")).expect("shipped study parses");
    let mut study = TransparencyStudy::from_file(&file).expect("resolves");
    study.set_output(OutputConfig { attempts: true, items: false });
    let mut t = Tally::default();
    for c in 0..COHORTS {
        let out = simulate(&study, 0xC0FFEE + c, N, None).expect("simulates");
        let by = |k: usize| out.participants.iter().filter(move |p| p.condition == ["C1", "C2"][k]);
        let col = |k: usize, f: fn(&ParticipantRow) -> f64| by(k).map(f).collect::<Vec<f64>>();
        let reward = [col(0, |p| p.mean_reward), col(1, |p| p.mean_reward)];
        let switched = [col(0, |p| f64::from(p.switched_strategy)), col(1, |p| f64::from(p.switched_strategy))];
        let ec = [col(0, |p| p.empathic_concern), col(1, |p| p.empathic_concern)];
        t.reward_gap.push(mean(&reward[1]) - mean(&reward[0]));
        t.switch_gap.push(mean(&switched[1]) - mean(&switched[0]));
        t.ec_gap.push(mean(&ec[1]) - mean(&ec[0]));
        t.ec_t.push(welch_t(&ec[0], &ec[1]));
        for (k, values) in ec.iter().enumerate() {
            t.ec_mean[k].push(mean(values));
            t.ec_sd[k].push(sd(values));
            t.pooled[k].extend(by(k).cloned());
        }
        let items: Vec<Vec<f64>> = (0..7)
            .map(|i| {
                out.participants.iter().map(|p| [p.ec1, p.ec2, p.ec3, p.ec4, p.ec5, p.ec6, p.ec7][i] as f64).collect()
            })
            .collect();
        let slices: Vec<&[f64]> = items.iter().map(Vec::as_slice).collect();
        t.alpha.push(cronbach_alpha(&slices, 0.95).expect("α of the EC items").alpha);
        for a in &out.attempts {
            let k = usize::from(a.condition == "C2");
            t.rewards[k][(a.reward + 3) as usize] += 1.0;
        }
    }
    t
}

#[test]
fn simulated_cohorts_reproduce_the_papers_findings() {
    let t = run_cohorts();
    let pooled = |k: usize, f: fn(&ParticipantRow) -> f64| t.pooled[k].iter().map(f).collect::<Vec<f64>>();
    for (name, f) in [
        ("empathic_concern", (|p| p.empathic_concern) as fn(&ParticipantRow) -> f64),
        ("mean_reward", |p| p.mean_reward),
        ("switched_strategy", |p| f64::from(p.switched_strategy)),
        ("believed_learned", |p| p.believed_learned),
        ("understood_next_move", |p| f64::from(p.understood_next_move)),
        ("meets_expectations", |p| p.meets_expectations as f64),
        ("attempts_to_solve", |p| p.attempts_to_solve as f64),
        ("solved", |p| f64::from(u8::from(p.solved))),
    ] {
        let (a, b) = (pooled(0, f), pooled(1, f));
        eprintln!("{name:22} C1 {:.3} ± {:.3}   C2 {:.3} ± {:.3}", mean(&a), sd(&a), mean(&b), sd(&b));
    }
    for k in 0..2 {
        let total: f64 = t.rewards[k].iter().sum();
        let shares: Vec<String> = t.rewards[k].iter().map(|c| format!("{:.3}", c / total)).collect();
        eprintln!("C{} feedback shares −3 … 3: {}", k + 1, shares.join(" "));
    }
    eprintln!(
        "per cohort: reward gap median {:.3} (share > 0: {:.2}); switch gap median {:.3} (share > 0: {:.2}, ≥ 0: {:.2})",
        median(t.reward_gap.clone()),
        share(&t.reward_gap, |d| d > 0.0),
        median(t.switch_gap.clone()),
        share(&t.switch_gap, |d| d > 0.0),
        share(&t.switch_gap, |d| d >= 0.0)
    );
    eprintln!(
        "EC α median {:.3} (10 % {:.3}, 90 % {:.3}); EC gap median {:.3}, |Welch t| > 2.056 in {:.3} of cohorts",
        median(t.alpha.clone()),
        quantile(t.alpha.clone(), 0.1),
        quantile(t.alpha.clone(), 0.9),
        median(t.ec_gap.clone()),
        share(&t.ec_t, |x| x.abs() > 2.056)
    );

    // 1. C2 receives more favourable rewards than C1 (hypothesis 2; the
    //    paper: mean 0.93 vs 0.09, t(22.9) = −1.85, i.e. a standard error of
    //    the difference of about 0.84 / 1.85 = 0.45 at 14 per group).
    //    Criteria: pooled over cohorts C2's mean reward exceeds C1's by at
    //    least 0.25 (more than half that standard error), and C2's exceeds
    //    C1's in at least 80 % of the cohorts of 28.
    let gap = mean(&pooled(1, |p| p.mean_reward)) - mean(&pooled(0, |p| p.mean_reward));
    assert!(gap >= 0.25, "pooled reward gap {gap}");
    assert!(share(&t.reward_gap, |d| d > 0.0) >= 0.8, "C2 > C1 in too few cohorts");
    //    Both conditions reward rather than punish (section 5.2: "a positive
    //    bias toward the robot"): the mean feedback is positive in each.
    assert!(mean(&pooled(0, |p| p.mean_reward)) > 0.0 && mean(&pooled(1, |p| p.mean_reward)) > 0.0);

    // 2. Participants rarely use ±3 (section 5.2: they "tended to avoid
    //    extreme positive or negative rewards in both conditions"). Using the
    //    seven values alike would put 2/7 ≈ 29 % of the feedback at ±3.
    //    Criteria: in each condition at most 6 % of the feedback is ±3, and
    //    ±3 is used less than a quarter as often as ±2.
    for k in 0..2 {
        let r = &t.rewards[k];
        let total: f64 = r.iter().sum();
        let extreme = (r[0] + r[6]) / total;
        let two = (r[1] + r[5]) / total;
        assert!(extreme <= 0.06, "C{}: ±3 share {extreme}", k + 1);
        assert!(extreme < 0.25 * two, "C{}: ±3 share {extreme} vs ±2 share {two}", k + 1);
    }

    // 3. More C2 participants switch strategy (14 % vs 43 %, i.e. 2 vs 6 of
    //    14, t(23.4) = −1.70). Criteria: the pooled share of switchers is at
    //    least 15 points higher in C2, and in at least 85 % of the cohorts
    //    C2 has at least as many switchers as C1 (ties are common at 14 per
    //    group when few switch).
    let sw =
        [mean(&pooled(0, |p| f64::from(p.switched_strategy))), mean(&pooled(1, |p| f64::from(p.switched_strategy)))];
    assert!(sw[1] - sw[0] >= 0.15, "switch shares {sw:?}");
    assert!(share(&t.switch_gap, |d| d >= 0.0) >= 0.85, "C2 ≥ C1 switchers in too few cohorts");
    //    Switching stays a minority phenomenon in C1 (paper 14 %) and does
    //    not take over C2 (43 %): each share is below 60 %.
    assert!(sw[0] < 0.3 && sw[1] < 0.6, "switch shares {sw:?}");

    // 4. Cronbach's α of the EC subscale near 0.7 (paper 0.72). At n = 28
    //    and k = 7 the sampling spread of α is wide (Feldt's 95 % interval
    //    around 0.72 is about 0.53–0.85), so the criterion is on the typical
    //    cohort: the median α over cohorts lies in [0.62, 0.80].
    let alpha = median(t.alpha.clone());
    assert!((0.62..=0.80).contains(&alpha), "median α {alpha}");

    // 5. EC means alike in both conditions (3.2 ± 0.4 vs 3.1 ± 0.4): EC is
    //    measured before the session from traits that do not depend on the
    //    condition. Criteria: the pooled means differ by less than 0.05; the
    //    Welch t of a cohort exceeds the two-sided 5 % critical value (2.056
    //    at about 26 df) in at most 10 % of the cohorts (5 % expected; 10 %
    //    is more than 3 binomial sd above it for 200 cohorts); every
    //    condition's typical (median) mean lies within 3.15 ± 0.2 and its
    //    typical sd within 0.3–0.55 (paper 0.4).
    let ec = [mean(&pooled(0, |p| p.empathic_concern)), mean(&pooled(1, |p| p.empathic_concern))];
    assert!((ec[1] - ec[0]).abs() < 0.05, "EC means {ec:?}");
    assert!(share(&t.ec_t, |x| x.abs() > 2.056) <= 0.10);
    for k in 0..2 {
        let m = median(t.ec_mean[k].clone());
        let s = median(t.ec_sd[k].clone());
        assert!((m - 3.15).abs() <= 0.2, "C{} EC mean {m}", k + 1);
        assert!((0.3..=0.55).contains(&s), "C{} EC sd {s}", k + 1);
    }

    // 6. The demographics of section 5 (19 men of 28, 75 % with robot
    //    experience, age mean 28 sd 9 within 18–60, fear of machines mean 1.5
    //    sd 0.6): pooled over the 5600 simulated participants each is within
    //    a few standard errors of the paper's value (binomial se ≈ 0.006,
    //    age se ≈ 0.12).
    let all: Vec<&ParticipantRow> = t.pooled.iter().flatten().collect();
    let of = |f: fn(&ParticipantRow) -> f64| all.iter().map(|p| f(p)).collect::<Vec<f64>>();
    let male = mean(&of(|p| f64::from(u8::from(p.gender == "male"))));
    let exp = mean(&of(|p| f64::from(p.robot_experience)));
    let age = of(|p| f64::from(p.age));
    let fear = of(|p| p.fear_of_machines as f64);
    eprintln!(
        "male {male:.3}, experience {exp:.3}, age {:.2} ± {:.2}, fear {:.2} ± {:.2} (max {})",
        mean(&age),
        sd(&age),
        mean(&fear),
        sd(&fear),
        fear.iter().copied().fold(0.0, f64::max)
    );
    assert!((male - 19.0 / 28.0).abs() < 0.025);
    assert!((exp - 0.75).abs() < 0.025);
    assert!((mean(&age) - 28.0).abs() < 0.75 && (sd(&age) - 9.0).abs() < 1.0);
    assert!((mean(&fear) - 1.5).abs() < 0.15 && (sd(&fear) - 0.6).abs() < 0.15);
}
