//! Statistics kernels on the dataset the peer tools time too
//! (`benches/data/rm_n15_k4.csv`: 15 participants × 4 levels, within):
//! the repeated-measures ANOVA with Mauchly's test and the Greenhouse–Geisser
//! and Huynh–Feldt corrections, and the within-subject Tukey comparisons of
//! the 4 level means (6 pairs), with their p-values and reduced to their
//! decisions at α = .05 (as a power sweep computes them).
//!
//! Run with `cargo bench --bench stats`; `benches/peers/peers.sh` reads the
//! estimates criterion writes and compares them with pingouin and R.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use study::stats::icc::icc;
use study::stats::omega::omega_total;
use study::stats::rm_anova::rm_anova;
use study::stats::rm_corr::rm_corr;
use study::stats::ttest::paired_effect_sizes;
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

/// The kernels for real-data analyses on the same matrix read as 15 targets × 4 raters
/// (ICC), 4 items of 15 participants (ω), levels 1 vs 2 (paired effect sizes) and the
/// level index against the score within participants (repeated-measures correlation).
fn realdata_kernels(c: &mut Criterion) {
    let (matrix, n, k) = dataset();
    c.bench_function("icc_n15_k4", |b| b.iter(|| icc(black_box(&matrix), n, k, 0.95).expect("valid data")));
    let items: Vec<Vec<f64>> = (0..k).map(|l| (0..n).map(|s| matrix[s * k + l]).collect()).collect();
    let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
    // A Heywood case is an error, not a panic, and costs the same iterations.
    c.bench_function("omega_total_n15_k4", |b| b.iter(|| omega_total(black_box(&refs)).is_ok()));
    c.bench_function("paired_effect_sizes_n15", |b| {
        b.iter(|| paired_effect_sizes(black_box(&items[0]), black_box(&items[1]), 0.95).expect("valid data"))
    });
    let subjects: Vec<usize> = (0..n * k).map(|i| i / k).collect();
    let x: Vec<f64> = (0..n * k).map(|i| (i % k) as f64).collect();
    c.bench_function("rm_corr_n15_k4", |b| {
        b.iter(|| rm_corr(black_box(&subjects), black_box(&x), black_box(&matrix), 0.95).expect("valid data"))
    });
}

// No plots: criterion's plotting needs system fonts, which a bare machine lacks.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = kernels, realdata_kernels
}
criterion_main!(benches);
