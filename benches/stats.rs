//! Statistics kernels on the dataset the peer tools time too
//! (`benches/data/rm_n15_k4.csv`: 15 participants × 4 levels, within):
//! the repeated-measures ANOVA with Mauchly's test and the Greenhouse–Geisser
//! and Huynh–Feldt corrections, and the within-subject Tukey comparisons of
//! the 4 level means (6 pairs), with their p-values and reduced to their
//! decisions at α = .05 (as a power sweep computes them).
//!
//! The nonparametric kernels and the Shapiro–Wilk test are timed beside them
//! (measurements only).
//! The factorial kernels are timed on generated data (`benches/data/factorial_*.csv`,
//! written by `benches/peers/make_data.py`): a 2 × 2 within design with
//! n = 20 and a 2 (between) × 3 (within) design with n = 30 (the ANOVA with its
//! sphericity tests, and the marginal means of the within factor with Tukey pairs).
//!
//! Run with `cargo bench --bench stats`; `benches/peers/peers.sh` reads the
//! estimates criterion writes and compares them with pingouin and R.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use study::stats::factorial::{marginal_means, mixed_anova, pairwise_contrasts, Design, EmmAdjust, Factor};
use study::stats::icc::icc;
use study::stats::nonparametric::friedman::friedman;
use study::stats::nonparametric::mann_whitney::mann_whitney;
use study::stats::nonparametric::wilcoxon::{wilcoxon_paired, wilcoxon_signed_rank, ZeroMethod};
use study::stats::nonparametric::{MethodChoice, RankTestOptions};
use study::stats::normality::shapiro_wilk;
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

/// Column `col` of `benches/data/NAME` (a header line, then numbers; written
/// by `benches/peers/make_data.py`, which the peers read too).
fn data_column(name: &str, col: usize) -> Vec<f64> {
    let path = format!("{}/benches/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').nth(col).expect("a column").parse::<f64>().expect("a number"))
        .collect()
}

/// The nonparametric kernels and assumption checks at the sizes of a typical
/// HRI study: Friedman on the shared 15 × 4 dataset, Wilcoxon and
/// Mann–Whitney on 30 values with ties (normal approximation, Hodges–Lehmann
/// interval by root finding; and the tests alone), the exact signed-rank test of 50 distinct
/// differences (with the exact interval), Shapiro–Wilk on 60 values.
fn nonparametric(c: &mut Criterion) {
    let (matrix, n, k) = dataset();
    c.bench_function("friedman_n15_k4", |b| b.iter(|| friedman(black_box(&matrix), n, k).expect("valid data")));

    let (a, bb) = (data_column("np_pairs_n30.csv", 0), data_column("np_pairs_n30.csv", 1));
    let opts = RankTestOptions::default();
    c.bench_function("wilcoxon_paired_n30_ties", |b| {
        b.iter(|| wilcoxon_paired(black_box(&a), black_box(&bb), ZeroMethod::Wilcox, &opts).expect("valid data"))
    });
    c.bench_function("mann_whitney_n30_ties", |b| {
        b.iter(|| mann_whitney(black_box(&a), black_box(&bb), &opts).expect("valid data"))
    });
    // the tests alone, without the Hodges–Lehmann interval (what pingouin and SciPy compute)
    let test_only = RankTestOptions { conf_level: None, ..RankTestOptions::default() };
    c.bench_function("wilcoxon_paired_n30_ties_test", |b| {
        b.iter(|| wilcoxon_paired(black_box(&a), black_box(&bb), ZeroMethod::Wilcox, &test_only).expect("valid data"))
    });
    c.bench_function("mann_whitney_n30_ties_test", |b| {
        b.iter(|| mann_whitney(black_box(&a), black_box(&bb), &test_only).expect("valid data"))
    });
    let d = data_column("np_exact_n50.csv", 0);
    let exact = RankTestOptions { method: MethodChoice::Exact, ..RankTestOptions::default() };
    c.bench_function("wilcoxon_exact_n50", |b| {
        b.iter(|| wilcoxon_signed_rank(black_box(&d), ZeroMethod::Wilcox, &exact).expect("valid data"))
    });
    let x = data_column("np_shapiro_n60.csv", 0);
    c.bench_function("shapiro_wilk_n60", |b| b.iter(|| shapiro_wilk(black_box(&x)).expect("valid data")));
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

/// The values of `benches/data/NAME` (subject-major, the last within factor
/// fastest) and the group of each of its `n` subjects (`groups` groups in turn).
fn factorial_data(name: &str, n: usize, groups: usize) -> (Vec<f64>, Vec<usize>) {
    let file = format!("factorial_{name}.csv");
    let values = data_column(&file, 3);
    (values, (0..n).map(|s| s % groups).collect())
}

fn factorial(c: &mut Criterion) {
    let within = Design::new(vec![Factor::new("a", 2), Factor::new("b", 2)], vec![]);
    let (values, groups) = factorial_data("within_2x2_n20", 20, 1);
    c.bench_function("mixed_anova_within_2x2_n20", |b| {
        b.iter(|| mixed_anova(&within, black_box(&values), &groups).expect("valid data"))
    });
    let mixed = Design::new(vec![Factor::new("time", 3)], vec![Factor::new("group", 2)]);
    let (values, groups) = factorial_data("mixed_2x3_n30", 30, 2);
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
    targets = kernels, nonparametric, realdata_kernels, factorial
}
criterion_main!(benches);
