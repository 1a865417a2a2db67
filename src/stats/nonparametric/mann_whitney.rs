//! The Mann–Whitney U test (Wilcoxon rank-sum test) of two independent
//! samples, with the rank-biserial correlation, the common-language effect
//! size and the Hodges–Lehmann estimate of the location shift with its
//! confidence interval.
//!
//! With midranks rᵢ of the pooled sample (x − μ, y), m = |x|, n = |y|:
//!
//! ```text
//! U = Σ_{i ∈ x} rᵢ − m(m + 1)/2            (R's W, SciPy's statistic for x)
//! E = mn/2,  Var = mn/12 · [(m + n + 1) − Σ(t³ − t) / ((m + n)(m + n − 1))]
//! z = (U − E − c) / √Var
//! ```
//!
//! with the continuity correction c = sign(U − E)/2 (two-sided), 1/2
//! (`Greater`), −1/2 (`Less`) or 0, and p from Φ as in [`super::wilcoxon`]. R
//! and SciPy both correct by default. Without ties the exact null distribution
//! ([`super::exact::ExactDist::rank_sum`]) gives p as R's `wilcox.test`:
//! `Less` P(U ≤ u), `Greater` P(U ≥ u), two-sided min(1, 2 P(U ≤ u)) for u ≤ mn/2 and
//! min(1, 2 P(U ≥ u)) above (equal to SciPy's 2 P(U ≥ max(U, mn − U))).
//! [`super::MethodChoice::Auto`] follows R: exact when m < 50, n < 50 and no ties
//! (SciPy's `auto` takes the exact distribution only when a sample has at most 8 values).
//!
//! Effect sizes, on x and y without μ: the common-language effect size
//! A = P(X > Y) + ½ P(X = Y) over all mn pairs (Vargha & Delaney 2000; McGraw
//! & Wong 1992), and the rank-biserial correlation r = 2A − 1 = (U₁ − U₂)/(mn)
//! (Wendt 1972), as pingouin's `mwu` `CLES` and `RBC` for the two-sided and
//! `Greater` alternatives (pingouin reports 1 − A for `Less`).
//!
//! The Hodges–Lehmann shift is R's `wilcox.test(x, y, conf.int = TRUE)`:
//! exactly, the median of the mn differences xᵢ − yⱼ and the interval between
//! the differences of order q and mn + 1 − q, q = `qwilcox`(α/2, m, n) (α one-sided),
//! the level lowered to 1 − α* when the achieved α* = 2 P(U < q) exceeds 1.5 α;
//! asymptotically, the roots in d of the z statistic of (x − d, y) at ±z₁₋α/₂
//! (limits clamped to [min x − max y, max x − min y]) by `uniroot`
//! ([`super::zeroin`], tolerance 1e-4), the estimate the root of the
//! uncorrected z.
//!
//! References: Mann & Whitney (1947); Wilcoxon (1945); Hodges & Lehmann
//! (1963); Bauer (1972), JASA 67, 687–690 (the intervals); R `wilcox.test`;
//! SciPy `scipy.stats.mannwhitneyu`.

use super::exact::{ExactDist, RANKSUM_MAX_MN};
use super::qnorm::qnorm;
use super::wilcoxon::{continuity, distinct_sorted, normal_p, selected_limits};
use super::zeroin::{uniroot_wilcox, zeroin, MAX_ITER, WILCOX_TOL};
use super::{LocationInterval, RankTestOptions, TestMethod};
use crate::stats::{check_finite, Alternative, StatsError, StatsResult};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Sample sizes below which [`super::MethodChoice::Auto`] takes the exact distribution (R: both < 50).
pub const AUTO_EXACT_BELOW: usize = 50;

/// Result of a Mann–Whitney U test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MannWhitney {
    /// U of the first sample (R's W, SciPy's statistic).
    pub statistic: f64,
    /// U of the first sample.
    pub u1: f64,
    /// U of the second sample, mn − U₁.
    pub u2: f64,
    /// The standardized statistic when the p-value is asymptotic.
    pub z: Option<f64>,
    /// p-value for `alternative`.
    pub p: f64,
    /// Exact or asymptotic p-value.
    pub method: TestMethod,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// Whether the normal approximation was continuity-corrected.
    pub correct: bool,
    /// Location shift under H0.
    pub mu: f64,
    /// Size of the first sample.
    pub n_x: usize,
    /// Size of the second sample.
    pub n_y: usize,
    /// Rank-biserial correlation 2A − 1.
    pub rank_biserial: f64,
    /// Common-language effect size A = P(X > Y) + ½ P(X = Y).
    pub cles: f64,
    /// Hodges–Lehmann shift with its interval, when requested and defined.
    pub location: Option<LocationInterval>,
}

/// Mann–Whitney U test of x against y (R: `wilcox.test(x, y, mu = mu)`;
/// SciPy: `mannwhitneyu(x - mu, y)`).
///
/// Errors: an empty sample, non-finite values or μ, a conf_level outside (0, 1),
/// `ZeroVariance` when all pooled values are equal, `InvalidArgument` for
/// [`super::MethodChoice::Exact`] on data with ties or with m·n above [`RANKSUM_MAX_MN`].
pub fn mann_whitney(x: &[f64], y: &[f64], opts: &RankTestOptions) -> StatsResult<MannWhitney> {
    let what = "Mann–Whitney U test";
    for (s, name) in [(x, "x"), (y, "y")] {
        if s.is_empty() {
            return Err(StatsError::TooFewObservations { what: format!("{what} ({name})"), needed: 1, got: 0 });
        }
        check_finite(s, what)?;
    }
    opts.check(what)?;
    let (m, n) = (x.len(), y.len());
    let (mf, nf) = (m as f64, n as f64);
    let pooled: Vec<f64> = x.iter().map(|v| v - opts.mu).chain(y.iter().copied()).collect();
    if pooled.iter().any(|v| !v.is_finite()) {
        return Err(StatsError::TooLarge { what: format!("{what}: x − mu") });
    }
    let (rank_sum_x, t) = rank_sum_of_first(&pooled, m);
    let u1 = rank_sum_x - mf * (mf + 1.0) / 2.0;
    let u2 = mf * nf - u1;
    let ties = t > 0.0;
    let var = (mf * nf / 12.0) * ((mf + nf + 1.0) - t / ((mf + nf) * (mf + nf - 1.0)));
    let method = opts.method.resolve(
        !ties,
        m < AUTO_EXACT_BELOW && n < AUTO_EXACT_BELOW,
        m.saturating_mul(n) <= RANKSUM_MAX_MN,
        &format!("up to m·n = {RANKSUM_MAX_MN}, got {m}·{n}"),
        what,
    )?;
    if method == TestMethod::Asymptotic && (var.is_nan() || var <= 0.0) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: all values are tied") });
    }
    let alternative = opts.alternative;
    let (p, z, dist) = match method {
        TestMethod::Exact => {
            let dist = ExactDist::rank_sum_cached(m, n)?;
            (dist.p_value(u1, alternative), None, Some(dist))
        }
        TestMethod::Asymptotic => {
            let diff = u1 - mf * nf / 2.0;
            let z = (diff - continuity(diff, alternative, opts.correct)) / var.sqrt();
            (normal_p(z, alternative), Some(z), None)
        }
    };

    // Effect sizes on the unshifted samples.
    let u_raw = if opts.mu == 0.0 {
        u1
    } else {
        let raw: Vec<f64> = x.iter().chain(y).copied().collect();
        rank_sum_of_first(&raw, m).0 - mf * (mf + 1.0) / 2.0
    };
    let cles = u_raw / (mf * nf);

    let location = match opts.conf_level {
        None => None,
        Some(cl) => match &dist {
            Some(dist) => Some(exact_interval(x, y, dist, alternative, cl)),
            None => asymptotic_interval(x, y, alternative, cl, opts.correct),
        },
    };
    if let Some(l) = &location {
        if !l.estimate.is_finite() {
            return Err(StatsError::TooLarge { what: format!("{what}: Hodges–Lehmann shift") });
        }
    }
    Ok(MannWhitney {
        statistic: u1,
        u1,
        u2,
        z,
        p,
        method,
        alternative,
        correct: opts.correct,
        mu: opts.mu,
        n_x: m,
        n_y: n,
        rank_biserial: 2.0 * cles - 1.0,
        cles,
        location,
    })
}

/// (Σ midranks of pooled[..m], Σ(t³ − t)) of the pooled sample: one sort of
/// the (value, from the first sample) pairs, each run of equal values given
/// its midrank. Ranks are halves and the sums exact, so these are the
/// numbers [`crate::stats::ranks::average_ranks`] and [`super::tie_term`] give (`rank_sum_as_ranking`
/// in the tests).
fn rank_sum_of_first(pooled: &[f64], m: usize) -> (f64, f64) {
    let mut tagged: Vec<(f64, bool)> = pooled.iter().enumerate().map(|(i, &v)| (v, i < m)).collect();
    tagged.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let (mut sum, mut ties) = (0.0, 0.0);
    let mut start = 0;
    while start < tagged.len() {
        let v = tagged[start].0;
        let mut end = start + 1;
        let mut first = usize::from(tagged[start].1);
        // −0 and +0 tie, as in the ranking
        while end < tagged.len() && tagged[end].0 == v {
            first += usize::from(tagged[end].1);
            end += 1;
        }
        let mid = (start + 1 + end) as f64 / 2.0;
        sum += first as f64 * mid;
        let tf = (end - start) as f64;
        ties += tf * tf * tf - tf;
        start = end;
    }
    (sum, ties)
}

/// R's exact interval from the sorted pairwise differences xᵢ − yⱼ.
fn exact_interval(
    x: &[f64],
    y: &[f64],
    dist: &ExactDist,
    alternative: Alternative,
    conf_level: f64,
) -> LocationInterval {
    let mut diffs: Vec<f64> = x.iter().flat_map(|a| y.iter().map(move |b| a - b)).collect();
    let (ci_low, ci_high, estimate, achieved) = selected_limits(&mut diffs, dist, alternative, conf_level);
    let alpha = 1.0 - conf_level;
    let conf_level = if achieved - alpha > alpha / 2.0 { 1.0 - achieved } else { conf_level };
    LocationInterval { estimate, ci_low, ci_high, conf_level }
}

/// The z statistic of the rank-sum test of (x − d, y), as the function `W`
/// inside R's `wilcox.test`. Both samples are sorted once and kept as their
/// distinct values with counts; each evaluation merges the ascending
/// distinct x − d with the distinct y in O(distinct values), without sorting
/// or allocating: the midranks, the rank sum of x and the tie term are those
/// of ranking the pooled values (the same floating-point values compared the
/// same way, runs of equal values joined whether they come from equal values
/// of x or not; rank sums are exact in halves), so z is the number the
/// ranking gives (`slow_z_of_shift` in the tests).
struct ShiftedRankSum {
    /// The distinct values of x, ascending, with their counts.
    x: (Vec<f64>, Vec<usize>),
    /// (value, count) of the distinct y, ascending, then a +∞ sentinel that ends each run.
    y: Vec<(f64, usize)>,
    /// Sizes of the samples.
    m: usize,
    n: usize,
    /// Per evaluation: (x − d, count) of the distinct x followed by +∞.
    scratch: RefCell<Vec<(f64, usize)>>,
}

impl ShiftedRankSum {
    fn new(x: &[f64], y: &[f64]) -> ShiftedRankSum {
        let (yv, yc) = distinct_sorted(y);
        let mut ys: Vec<(f64, usize)> = yv.into_iter().zip(yc).collect();
        ys.push((f64::INFINITY, 0));
        let x = distinct_sorted(x);
        let scratch = RefCell::new(Vec::with_capacity(x.0.len() + 1));
        ShiftedRankSum { m: x.1.iter().sum(), x, y: ys, n: y.len(), scratch }
    }

    fn z(&self, d: f64, alternative: Alternative, correct: bool) -> f64 {
        let (xv, xc) = (&self.x.0, &self.x.1);
        let (mf, nf) = (self.m as f64, self.n as f64);
        // an overflowing shift is no rankable value (the ranking fails on it)
        if [xv.first(), xv.last()].into_iter().flatten().any(|v| !(v - d).is_finite()) {
            return f64::NAN;
        }
        let mut xd = self.scratch.borrow_mut();
        xd.clear();
        xd.extend(xv.iter().zip(xc).map(|(v, c)| (v - d, *c)));
        xd.push((f64::INFINITY, 0));
        let y = &self.y;
        let (mut i, mut j, mut placed) = (0usize, 0usize, 0usize);
        let (mut sum_x, mut ties) = (0.0, 0.0);
        loop {
            let v = xd[i].0.min(y[j].0);
            if v == f64::INFINITY {
                break;
            }
            let (mut t, mut from_x) = (0usize, 0usize);
            while xd[i].0 == v {
                t += xd[i].1;
                from_x += xd[i].1;
                i += 1;
            }
            while y[j].0 == v {
                t += y[j].1;
                j += 1;
            }
            let mid = (2 * placed + t + 1) as f64 / 2.0;
            sum_x += from_x as f64 * mid;
            let tf = t as f64;
            ties += tf * tf * tf - tf;
            placed += t;
        }
        let dz = sum_x - mf * (mf + 1.0) / 2.0 - mf * nf / 2.0;
        let sigma = ((mf * nf / 12.0) * ((mf + nf + 1.0) - ties / ((mf + nf) * (mf + nf - 1.0)))).sqrt();
        (dz - continuity(dz, alternative, correct)) / sigma
    }
}

/// [`ShiftedRankSum::z`] by ranking the pooled sample, as R computes it.
#[cfg(test)]
use {super::tie_term, crate::stats::ranks::average_ranks};

#[cfg(test)]
fn slow_z_of_shift(x: &[f64], y: &[f64], d: f64, alternative: Alternative, correct: bool) -> f64 {
    let (mf, nf) = (x.len() as f64, y.len() as f64);
    let pooled: Vec<f64> = x.iter().map(|v| v - d).chain(y.iter().copied()).collect();
    let ranks = match average_ranks(&pooled) {
        Ok(r) => r,
        Err(_) => return f64::NAN,
    };
    let dz = ranks[..x.len()].iter().sum::<f64>() - mf * (mf + 1.0) / 2.0 - mf * nf / 2.0;
    let sigma = ((mf * nf / 12.0) * ((mf + nf + 1.0) - tie_term(&ranks) / ((mf + nf) * (mf + nf - 1.0)))).sqrt();
    (dz - continuity(dz, alternative, correct)) / sigma
}

/// R's asymptotic interval of the shift; `None` where R has none (all values
/// equal, no bracket).
fn asymptotic_interval(
    x: &[f64],
    y: &[f64],
    alternative: Alternative,
    conf_level: f64,
    correct: bool,
) -> Option<LocationInterval> {
    let min = |s: &[f64]| s.iter().copied().fold(f64::INFINITY, f64::min);
    let max = |s: &[f64]| s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mumin = min(x) - max(y);
    let mumax = max(x) - min(y);
    if mumin.is_nan() || mumax.is_nan() || mumin >= mumax {
        return None;
    }
    let shifted = ShiftedRankSum::new(x, y);
    let w = |d: f64| shifted.z(d, alternative, correct);
    let (w_min, w_max) = (w(mumin), w(mumax));
    if !w_min.is_finite() || !w_max.is_finite() {
        return None;
    }
    let root = |zq: f64| -> f64 {
        let fl = w_min - zq;
        if fl <= 0.0 {
            return mumin;
        }
        let fu = w_max - zq;
        if fu >= 0.0 {
            return mumax;
        }
        zeroin(|d| w(d) - zq, mumin, mumax, fl, fu, WILCOX_TOL, MAX_ITER)
    };
    let alpha = 1.0 - conf_level;
    let (ci_low, ci_high) = match alternative {
        Alternative::TwoSided => (root(qnorm(alpha / 2.0, false)), root(qnorm(alpha / 2.0, true))),
        Alternative::Greater => (root(qnorm(alpha, false)), f64::INFINITY),
        Alternative::Less => (f64::NEG_INFINITY, root(qnorm(alpha, true))),
    };
    let estimate = uniroot_wilcox(|d| shifted.z(d, alternative, false), mumin, mumax)?;
    Some(LocationInterval { estimate, ci_low, ci_high, conf_level })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_small_samples() {
        // R: wilcox.test(c(0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46),
        //                c(1.15, 0.88, 0.90, 0.74, 1.21), alternative = "greater", conf.int = TRUE)
        // W = 35, p-value = 0.1272061272061272, shift 0.305, CI from -0.08
        let x = [0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46];
        let y = [1.15, 0.88, 0.90, 0.74, 1.21];
        let opts = RankTestOptions { alternative: Alternative::Greater, ..RankTestOptions::default() };
        let r = mann_whitney(&x, &y, &opts).unwrap();
        assert_eq!(r.u1, 35.0);
        assert_eq!(r.method, TestMethod::Exact);
        assert!((r.p - 0.1272061272061272).abs() < 1e-15, "{}", r.p);
        assert!((r.cles - 0.7).abs() < 1e-15);
        assert!((r.rank_biserial - 0.4).abs() < 1e-15);
        let l = r.location.unwrap();
        assert!((l.estimate - 0.305).abs() < 1e-12 && (l.ci_low + 0.08).abs() < 1e-12);
        assert_eq!(l.ci_high, f64::INFINITY);
    }

    #[test]
    fn rank_sum_as_ranking() {
        let pooled = [0.5, 1.0, 1.0, 2.5, -3.0, -0.0, 4.0, 1e-300, 1.0, 1.5, 2.0, 2.0, -1.0, 0.0, 6.5, 4.0];
        for m in [1, 5, 8, 15] {
            let ranks = average_ranks(&pooled).unwrap();
            let (sum, ties) = rank_sum_of_first(&pooled, m);
            assert_eq!(sum.to_bits(), ranks[..m].iter().sum::<f64>().to_bits());
            assert_eq!(ties.to_bits(), tie_term(&ranks).to_bits());
        }
    }

    #[test]
    fn merged_z_is_the_ranked_z() {
        let x = [0.5, 1.0, 1.0, 2.5, -3.0, 4.0, 4.0, 1e-300];
        let y = [1.0, 1.5, 2.0, 2.0, -1.0, 0.0, 6.5];
        let mut shifts = vec![-10.0, 0.0, 0.5, 1e-300, -1e-300, 3.0, 10.0];
        for a in x {
            for b in y {
                shifts.push(a - b);
            }
        }
        shifts.extend((0..300).map(|i| -9.5 + 0.0613 * i as f64));
        let fast = ShiftedRankSum::new(&x, &y);
        for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
            for correct in [true, false] {
                for &d in &shifts {
                    let (a, b) = (fast.z(d, alt, correct), slow_z_of_shift(&x, &y, d, alt, correct));
                    assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "d = {d}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn errors() {
        let o = RankTestOptions::default();
        assert!(matches!(mann_whitney(&[], &[1.0], &o), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(mann_whitney(&[1.0, 1.0], &[1.0], &o), Err(StatsError::ZeroVariance { .. })));
        assert!(mann_whitney(&[1.0, f64::INFINITY], &[1.0], &o).is_err());
        let exact = RankTestOptions { method: crate::stats::nonparametric::MethodChoice::Exact, ..o };
        assert!(mann_whitney(&[1.0, 2.0], &[2.0, 3.0], &exact).is_err());
    }
}
