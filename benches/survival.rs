//! The survival and contingency kernels: the log-rank test of n = 80 in 4
//! groups (target ≤ 10 µs), Kaplan–Meier of one group of 20, and Fisher's
//! exact test of a 2 × 2 table of 80 (target ≤ 2 µs for the p-values; with
//! the conditional MLE odds ratio and its interval, three `uniroot` searches
//! as R's `fisher.test` runs them, it takes longer). The data are generated
//! deterministically (SplitMix64): exponential times, about 25 % censored,
//! ties from rounding to whole units.
//!
//! Run with `cargo bench --bench survival`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use study::stats::contingency::{chi_square, fisher_exact, fisher_exact_p};
use study::stats::survival::{kaplan_meier, log_rank, ConfType};
use study::stats::Alternative;

/// SplitMix64 (Steele, Lea & Flood 2014), uniform in [0, 1).
struct Mix(u64);

impl Mix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// n observations in k groups: (time, event, group).
fn cohort(n: usize, k: usize) -> (Vec<f64>, Vec<bool>, Vec<usize>) {
    let mut r = Mix(2026);
    let mut time = Vec::with_capacity(n);
    let mut event = Vec::with_capacity(n);
    let mut group = Vec::with_capacity(n);
    for i in 0..n {
        let g = i % k;
        let rate = 1.0 + 0.3 * g as f64;
        time.push((-(1.0 - r.unit()).ln() / rate * 100.0).round());
        event.push(r.unit() > 0.25);
        group.push(g);
    }
    (time, event, group)
}

fn survival(c: &mut Criterion) {
    let (time, event, group) = cohort(80, 4);
    c.bench_function("log-rank n = 80, 4 groups", |b| {
        b.iter(|| log_rank(black_box(&time), black_box(&event), black_box(&group), 4).unwrap())
    });
    let (t20, e20) = (&time[..20], &event[..20]);
    c.bench_function("Kaplan–Meier n = 20 (log limits, median)", |b| {
        b.iter(|| kaplan_meier(black_box(t20), black_box(e20), 0.95, ConfType::Log).unwrap())
    });
    let table = [[25, 15], [12, 28]];
    c.bench_function("Fisher 2 × 2 n = 80, p-values", |b| b.iter(|| fisher_exact_p(black_box(table)).unwrap()));
    c.bench_function("Fisher 2 × 2 n = 80, p, OR and CI", |b| {
        b.iter(|| fisher_exact(black_box(table), Alternative::TwoSided, 0.95).unwrap())
    });
    c.bench_function("chi-squared 2 × 2 (Yates)", |b| {
        b.iter(|| chi_square(black_box(&[25, 15, 12, 28]), 2, 2, true).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = survival
}
criterion_main!(benches);
