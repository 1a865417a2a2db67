//! Statistics kernels on the dataset the peer tools time too
//! (`benches/data/rm_n15_k4.csv`: 15 participants × 4 levels, within):
//! the repeated-measures ANOVA with Mauchly's test and the Greenhouse–Geisser
//! and Huynh–Feldt corrections, and the within-subject Tukey comparisons of
//! the 4 level means (6 pairs), with their p-values and reduced to their
//! decisions at α = .05 (as a power sweep computes them).
//!
//! The factorial kernels are timed on generated data: a 2 × 2 within design with
//! n = 20 and a 2 (between) × 3 (within) design with n = 30 (the ANOVA with its
//! sphericity tests, and the marginal means of the within factor with Tukey pairs).
//!
//! Run with `cargo bench --bench stats`; `benches/peers/peers.sh` reads the
//! estimates criterion writes and compares them with pingouin and R.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use study::stats::factorial::{marginal_means, mixed_anova, pairwise_contrasts, Design, EmmAdjust, Factor};
use study::stats::rm_anova::rm_anova;
use study::stats::tukey::{tukey_within, tukey_within_decisions};

/// The participant × level matrix (row-major) of the shared dataset, with
/// participants and levels in order of first appearance.
fn dataset() -> (Vec<f64>, usize, usize) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/data/rm_n15_k4.csv");
    let text = std::fs::read_to_string(path).expect("benches/data/rm_n15_k4.csv is readable");
    let (mut subjects, mut levels, mut cells) = (Vec::<String>::new(), Vec::<String>::new(), Vec::new());
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        let index = |names: &mut Vec<String>, name: &str| match names.iter().position(|n| n == name) {
            Some(i) => i,
            None => {
                names.push(name.to_string());
                names.len() - 1
            }
        };
        let s = index(&mut subjects, f[0]);
        let l = index(&mut levels, f[1]);
        cells.push((s, l, f[2].parse::<f64>().expect("a number")));
    }
    let (n, k) = (subjects.len(), levels.len());
    let mut matrix = vec![f64::NAN; n * k];
    for (s, l, v) in cells {
        matrix[s * k + l] = v;
    }
    (matrix, n, k)
}

fn kernels(c: &mut Criterion) {
    let (matrix, n, k) = dataset();
    assert_eq!((n, k), (15, 4));
    c.bench_function("rm_anova_n15_k4", |b| b.iter(|| rm_anova(black_box(&matrix), n, k).expect("valid data")));

    let anova = rm_anova(&matrix, n, k).expect("valid data");
    let means: Vec<f64> = (0..k).map(|l| (0..n).map(|s| matrix[s * k + l]).sum::<f64>() / n as f64).collect();
    // as an analysis calls it: the critical value of the intervals is
    // remembered per thread after the first call of a design
    c.bench_function("tukey_within_k4", |b| {
        b.iter(|| tukey_within(black_box(&means), n, anova.mse, anova.df2, 0.95).expect("valid"))
    });
    let mut decisions = Vec::new();
    c.bench_function("tukey_within_decisions_k4", |b| {
        b.iter(|| {
            tukey_within_decisions(black_box(&means), n, anova.mse, anova.df2, 0.95, 0.05, &mut decisions)
                .expect("valid");
            decisions.len()
        })
    });
    // every call with a new confidence level, so every call solves for the
    // critical value (more levels than the per-thread memory holds)
    let levels: Vec<f64> = (0..40).map(|i| 0.95 - 1e-4 * i as f64).collect();
    let mut i = 0;
    c.bench_function("tukey_within_k4_uncached", |b| {
        b.iter(|| {
            i = (i + 1) % levels.len();
            tukey_within(black_box(&means), n, anova.mse, anova.df2, levels[i]).expect("valid")
        })
    });
}

/// `n` subjects × `cells` values from a fixed linear congruential sequence (uniform
/// noise plus a per-cell trend), and the group of each subject (`groups` groups in turn).
fn factorial_data(n: usize, cells: usize, groups: usize) -> (Vec<f64>, Vec<usize>) {
    let mut state = 0x2545_F491_4F6C_DD1D_u64;
    let mut unit = || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let values = (0..n * cells).map(|i| unit() * 2.0 + 0.3 * (i % cells) as f64).collect();
    (values, (0..n).map(|s| s % groups).collect())
}

fn factorial(c: &mut Criterion) {
    let within = Design::new(vec![Factor::new("a", 2), Factor::new("b", 2)], vec![]);
    let (values, groups) = factorial_data(20, 4, 1);
    c.bench_function("mixed_anova_within_2x2_n20", |b| {
        b.iter(|| mixed_anova(&within, black_box(&values), &groups).expect("valid data"))
    });
    let mixed = Design::new(vec![Factor::new("time", 3)], vec![Factor::new("group", 2)]);
    let (values, groups) = factorial_data(30, 3, 2);
    c.bench_function("mixed_anova_2between_3within_n30", |b| {
        b.iter(|| mixed_anova(&mixed, black_box(&values), &groups).expect("valid data"))
    });
    c.bench_function("marginal_means_tukey_2between_3within_n30", |b| {
        b.iter(|| {
            let mm = marginal_means(&mixed, black_box(&values), &groups, &["time"], &[], 0.95).expect("valid data");
            pairwise_contrasts(&mm, EmmAdjust::Tukey).expect("valid means")
        })
    });
}

// No plots: criterion's plotting needs system fonts, which a bare machine lacks.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = kernels, factorial
}
criterion_main!(benches);
