//! The Wilcoxon signed-rank test of one sample (H0: symmetric about μ) or of
//! paired samples (on the differences a − b), with the matched-pairs
//! rank-biserial correlation and the Hodges–Lehmann estimate of the
//! (pseudo)median with its confidence interval.
//!
//! For the differences dᵢ = xᵢ − μ, ranked by |dᵢ| with midranks:
//!
//! ```text
//! W+ = Σ_{dᵢ > 0} rᵢ,   W− = Σ_{dᵢ < 0} rᵢ
//! ```
//!
//! Zeros (dᵢ = 0) are handled as SciPy's `zero_method`:
//! * `Wilcox`: dropped before ranking (R's only behaviour); n′ = number of non-zero dᵢ,
//!   E = n′(n′+1)/4, Var = [n′(n′+1)(2n′+1) − Σ(t³−t)/2] / 24;
//! * `Pratt`: ranked with the others, then their ranks dropped (Pratt 1959);
//!   with n₀ zeros, E = [n(n+1) − n₀(n₀+1)]/4 and
//!   Var = [n(n+1)(2n+1) − n₀(n₀+1)(2n₀+1) − Σ′(t³−t)/2] / 24, Σ′ without the zeros'
//!   tie group (Cureton 1967);
//! * `Zsplit`: ranked with the others, half of each zero's rank added to W+ and
//!   half to W−; E and Var as for n values with all ties.
//!
//! The normal approximation is z = (W+ − E − c) / √Var with the continuity
//! correction c = sign(W+ − E)/2 (two-sided), 1/2 (`Greater`), −1/2 (`Less`),
//! or 0 without correction; p = Φ(z) (`Less`), 1 − Φ(z) (`Greater`),
//! 2 min(Φ(z), 1 − Φ(z)) (two-sided). R's `wilcox.test` corrects by default,
//! SciPy's `wilcoxon` does not: `correct` selects.
//!
//! Without ties and zeros the exact null distribution of W+
//! ([`super::exact::ExactDist::signed_rank`]) gives p as R does: `Less`
//! P(V ≤ W+), `Greater` P(V ≥ W+), two-sided min(1, 2 P(V ≤ W+)) when W+ ≤ n(n+1)/4,
//! min(1, 2 P(V ≥ W+)) above (SciPy's exact p is the same).
//!
//! The Hodges–Lehmann estimate and interval follow R's
//! `wilcox.test(conf.int = TRUE)`, on the values xᵢ with dᵢ ≠ 0 (whatever the
//! zero method):
//! * exact form (when the test is exact): the median of the n(n+1)/2 Walsh
//!   averages (xᵢ + xⱼ)/2, i ≤ j, and the interval between the Walsh averages of
//!   order q and N + 1 − q, q = `qsignrank`(α/2, n) (α for one-sided intervals);
//!   the level is lowered to 1 − signif(α*, 2) when the achieved α* = 2 P(V < q)
//!   exceeds 1.5 α;
//! * asymptotic form: the roots in d of the (continuity-corrected) z statistic of
//!   x − d at ±z₁₋α/₂, found by `uniroot` (Brent, tolerance 1e-4, [`super::zeroin`])
//!   between min x and max x, α doubled until the roots are bracketed; the estimate is
//!   the root of the uncorrected z.
//!
//! Effect size: the matched-pairs rank-biserial correlation of Kerby (2014),
//! r = (W+ − W−) / (W+ + W−) on the non-zero differences ranked among
//! themselves (pingouin's `RBC` for the two-sided and `Greater` alternatives;
//! pingouin flips its sign for `Less`, this keeps the orientation of W+ − W−).
//!
//! References: Wilcoxon (1945); Pratt (1959); Hodges & Lehmann (1963); Hollander,
//! Wolfe & Chicken (2014), *Nonparametric Statistical Methods*, ch. 3; R
//! `wilcox.test`; SciPy `scipy.stats.wilcoxon`.

use super::exact::{order_statistics, ExactDist, SIGNRANK_MAX_N};
use super::qnorm::qnorm;
use super::zeroin::{uniroot_wilcox, zeroin, MAX_ITER, WILCOX_TOL};
use super::{median_sorted, signif, tie_term, LocationInterval, RankTestOptions, TestMethod};
use crate::stats::distributions::normal_cdf;
use crate::stats::ranks::average_ranks;
use crate::stats::{check_finite, Alternative, StatsError, StatsResult};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Largest n below which [`super::MethodChoice::Auto`] takes the exact distribution (R: n < 50).
pub const AUTO_EXACT_BELOW: usize = 50;

/// Treatment of zero differences (SciPy's `zero_method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ZeroMethod {
    /// Drop zeros before ranking (Wilcoxon; R's behaviour).
    #[default]
    Wilcox,
    /// Rank zeros with the others, then drop their ranks (Pratt).
    Pratt,
    /// Rank zeros with the others and split their ranks between W+ and W−.
    Zsplit,
}

/// Result of a Wilcoxon signed-rank test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignedRank {
    /// The test statistic W+ (R's V).
    pub statistic: f64,
    /// Sum of the ranks of the positive differences (R's V).
    pub w_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub w_minus: f64,
    /// min(W+, W−), SciPy's two-sided statistic.
    pub w_min: f64,
    /// The standardized statistic (W+ − E − c)/√Var when the p-value is asymptotic.
    pub z: Option<f64>,
    /// p-value for `alternative`.
    pub p: f64,
    /// Exact or asymptotic p-value.
    pub method: TestMethod,
    /// The alternative hypothesis tested.
    pub alternative: Alternative,
    /// The treatment of zeros.
    pub zero_method: ZeroMethod,
    /// Whether the normal approximation was continuity-corrected.
    pub correct: bool,
    /// Location under H0.
    pub mu: f64,
    /// Number of values (pairs) given.
    pub n: usize,
    /// Number of zero differences.
    pub n_zero: usize,
    /// Matched-pairs rank-biserial correlation (W+ − W−)/(W+ + W−) on the non-zero differences.
    pub rank_biserial: f64,
    /// Hodges–Lehmann (pseudo)median with its interval, when requested and
    /// defined (at least two distinct non-zero differences for the asymptotic form).
    pub location: Option<LocationInterval>,
}

/// Wilcoxon signed-rank test of H0: x is symmetric about `opts.mu`, zeros
/// treated by `zero_method` (R: `wilcox.test(x, mu = mu)`, which drops them;
/// SciPy: `wilcoxon(x - mu, zero_method = ...)`).
///
/// Errors: an empty sample, non-finite values or μ, a conf_level outside (0, 1),
/// `ZeroVariance` when every difference is zero (with the `Wilcox` or `Pratt`
/// method: nothing is left to rank), `InvalidArgument` for
/// [`super::MethodChoice::Exact`] on data with ties or zeros or more than
/// [`SIGNRANK_MAX_N`] values.
pub fn wilcoxon_signed_rank(x: &[f64], zero_method: ZeroMethod, opts: &RankTestOptions) -> StatsResult<SignedRank> {
    let what = "Wilcoxon signed-rank test";
    check_finite(x, what)?;
    signed_rank_core(x, zero_method, opts, what)
}

/// Wilcoxon signed-rank test on the paired differences a − b
/// (R: `wilcox.test(a, b, paired = TRUE, mu = mu)`; SciPy: `wilcoxon(a, b)`).
/// Errors as [`wilcoxon_signed_rank`], and `LengthMismatch`.
pub fn wilcoxon_paired(
    a: &[f64],
    b: &[f64],
    zero_method: ZeroMethod,
    opts: &RankTestOptions,
) -> StatsResult<SignedRank> {
    let what = "paired Wilcoxon signed-rank test";
    if a.len() != b.len() {
        return Err(StatsError::LengthMismatch { what: what.into(), a: a.len(), b: b.len() });
    }
    check_finite(a, what)?;
    check_finite(b, what)?;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    if let Some(index) = d.iter().position(|v| !v.is_finite()) {
        return Err(StatsError::TooLarge { what: format!("{what}: difference {index}") });
    }
    signed_rank_core(&d, zero_method, opts, what)
}

fn signed_rank_core(x: &[f64], zero_method: ZeroMethod, opts: &RankTestOptions, what: &str) -> StatsResult<SignedRank> {
    if x.is_empty() {
        return Err(StatsError::TooFewObservations { what: what.into(), needed: 1, got: 0 });
    }
    opts.check(what)?;
    let d: Vec<f64> = x.iter().map(|v| v - opts.mu).collect();
    if d.iter().any(|v| !v.is_finite()) {
        return Err(StatsError::TooLarge { what: format!("{what}: x − mu") });
    }
    let n = d.len();
    let n_zero = d.iter().filter(|&&v| v == 0.0).count();
    let nonzero: Vec<f64> = d.iter().copied().filter(|&v| v != 0.0).collect();
    // W+, W− and the tie term of the non-zero differences ranked among themselves
    let (nz_plus, nz_minus, nz_ties) = nonzero_rank_sums(&nonzero);
    let ties = nz_ties > 0.0;

    let (w_plus, w_minus, mean, var) = match zero_method {
        ZeroMethod::Wilcox => {
            let m = nonzero.len() as f64;
            (nz_plus, nz_minus, m * (m + 1.0) / 4.0, (m * (m + 1.0) * (2.0 * m + 1.0) - nz_ties / 2.0) / 24.0)
        }
        ZeroMethod::Pratt | ZeroMethod::Zsplit => {
            let ranks = average_ranks(&d.iter().map(|v| v.abs()).collect::<Vec<_>>())?;
            let (mut wp, mut wm) = signed_sums(&d, &ranks);
            let m = n as f64;
            let mut mean = m * (m + 1.0) / 4.0;
            let mut var = m * (m + 1.0) * (2.0 * m + 1.0);
            if zero_method == ZeroMethod::Pratt {
                let z = n_zero as f64;
                mean -= z * (z + 1.0) / 4.0;
                var -= z * (z + 1.0) * (2.0 * z + 1.0);
                // The zeros' tie group (the smallest ranks) leaves the tie term.
                let nonzero_ranks: Vec<f64> =
                    d.iter().zip(&ranks).filter(|(v, _)| **v != 0.0).map(|(_, r)| *r).collect();
                var -= tie_term(&nonzero_ranks) / 2.0;
            } else {
                let zero_half: f64 =
                    d.iter().zip(&ranks).filter(|(v, _)| **v == 0.0).map(|(_, r)| r).sum::<f64>() / 2.0;
                wp += zero_half;
                wm += zero_half;
                var -= tie_term(&ranks) / 2.0;
            }
            (wp, wm, mean, var / 24.0)
        }
    };
    if var.is_nan() || var <= 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: every difference is zero") });
    }

    let method = opts.method.resolve(
        n_zero == 0 && !ties,
        n < AUTO_EXACT_BELOW,
        n <= SIGNRANK_MAX_N,
        &format!("up to n = {SIGNRANK_MAX_N}, got {n}"),
        what,
    )?;
    let alternative = opts.alternative;
    let (p, z, dist) = match method {
        TestMethod::Exact => {
            let dist = ExactDist::signed_rank_cached(n)?;
            (dist.p_value(w_plus, alternative), None, Some(dist))
        }
        TestMethod::Asymptotic => {
            let diff = w_plus - mean;
            let z = (diff - continuity(diff, alternative, opts.correct)) / var.sqrt();
            (normal_p(z, alternative), Some(z), None)
        }
    };

    let rank_biserial = if nonzero.is_empty() { 0.0 } else { (nz_plus - nz_minus) / (nz_plus + nz_minus) };

    let location = match opts.conf_level {
        None => None,
        Some(cl) => {
            // R's values: the non-zero differences shifted back by mu.
            let xs: Vec<f64> = nonzero.iter().map(|v| v + opts.mu).collect();
            match &dist {
                Some(dist) => Some(exact_interval(&xs, dist, alternative, cl)),
                None => asymptotic_interval(&xs, alternative, cl, opts.correct),
            }
        }
    };
    if let Some(l) = &location {
        if !l.estimate.is_finite() {
            return Err(StatsError::TooLarge { what: format!("{what}: Hodges–Lehmann estimate") });
        }
    }

    Ok(SignedRank {
        statistic: w_plus,
        w_plus,
        w_minus,
        w_min: w_plus.min(w_minus),
        z,
        p,
        method,
        alternative,
        zero_method,
        correct: opts.correct,
        mu: opts.mu,
        n,
        n_zero,
        rank_biserial,
        location,
    })
}

/// (W+, W−, Σ(t³ − t)) of the non-zero values `d` ranked by |d| with midranks:
/// one sort by |d|, the midrank of each run of equal |d| given to its
/// positive and negative members. Ranks are halves and the sums exact, so
/// these are the numbers [`average_ranks`], [`signed_sums`] and [`tie_term`]
/// give (`rank_sums_as_ranking` in the tests).
fn nonzero_rank_sums(d: &[f64]) -> (f64, f64, f64) {
    let mut by_abs: Vec<f64> = d.to_vec();
    by_abs.sort_unstable_by(|a, b| a.abs().total_cmp(&b.abs()));
    let (mut plus, mut minus, mut ties) = (0.0, 0.0, 0.0);
    let mut start = 0;
    while start < by_abs.len() {
        let v = by_abs[start].abs();
        let mut end = start + 1;
        let mut positives = usize::from(by_abs[start] > 0.0);
        while end < by_abs.len() && by_abs[end].abs() == v {
            positives += usize::from(by_abs[end] > 0.0);
            end += 1;
        }
        let t = end - start;
        let mid = (start + 1 + end) as f64 / 2.0;
        plus += positives as f64 * mid;
        minus += (t - positives) as f64 * mid;
        let tf = t as f64;
        ties += tf * tf * tf - tf;
        start = end;
    }
    (plus, minus, ties)
}

/// (Σ ranks of the positive values, Σ ranks of the negative values).
fn signed_sums(d: &[f64], ranks: &[f64]) -> (f64, f64) {
    let mut plus = 0.0;
    let mut minus = 0.0;
    for (v, r) in d.iter().zip(ranks) {
        if *v > 0.0 {
            plus += r;
        } else if *v < 0.0 {
            minus += r;
        }
    }
    (plus, minus)
}

/// The continuity correction of R's `wilcox.test` for a centred statistic `diff`.
pub(crate) fn continuity(diff: f64, alternative: Alternative, correct: bool) -> f64 {
    if !correct {
        return 0.0;
    }
    match alternative {
        Alternative::TwoSided => {
            if diff > 0.0 {
                0.5
            } else if diff < 0.0 {
                -0.5
            } else {
                0.0
            }
        }
        Alternative::Greater => 0.5,
        Alternative::Less => -0.5,
    }
}

/// The normal p-value of z: Φ(z), 1 − Φ(z) = Φ(−z), or 2 min of the two.
pub(crate) fn normal_p(z: f64, alternative: Alternative) -> f64 {
    match alternative {
        Alternative::Less => normal_cdf(z),
        Alternative::Greater => normal_cdf(-z),
        Alternative::TwoSided => 2.0 * normal_cdf(z).min(normal_cdf(-z)),
    }
}

/// The exact limits of `candidates` (Walsh averages or pairwise differences,
/// in any order), their median and α*, as [`ExactDist::limits`] and
/// [`median_sorted`] give them on the sorted candidates, by selection.
pub(crate) fn selected_limits(
    candidates: &mut [f64],
    dist: &ExactDist,
    alternative: Alternative,
    conf_level: f64,
) -> (f64, f64, f64, f64) {
    let big_n = candidates.len();
    let (low, high, achieved) = dist.limit_positions(big_n, alternative, conf_level);
    let (m1, m2) = if big_n % 2 == 1 { (big_n / 2, big_n / 2) } else { (big_n / 2 - 1, big_n / 2) };
    let positions = [low.unwrap_or(m1), high.unwrap_or(m1), m1, m2];
    let v = order_statistics(candidates, &positions);
    let median = median_sorted(&[v[2], v[3]][..if big_n % 2 == 1 { 1 } else { 2 }]);
    let ci_low = if low.is_some() { v[0] } else { f64::NEG_INFINITY };
    let ci_high = if high.is_some() { v[1] } else { f64::INFINITY };
    (ci_low, ci_high, median, achieved)
}

/// R's exact Hodges–Lehmann interval from the Walsh averages.
fn exact_interval(xs: &[f64], dist: &ExactDist, alternative: Alternative, conf_level: f64) -> LocationInterval {
    let n = xs.len();
    let mut walsh = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        for j in i..n {
            walsh.push(xs[i] * 0.5 + xs[j] * 0.5);
        }
    }
    let (ci_low, ci_high, estimate, achieved) = selected_limits(&mut walsh, dist, alternative, conf_level);
    let alpha = 1.0 - conf_level;
    let conf_level = if achieved - alpha > alpha / 2.0 { 1.0 - signif(achieved, 2) } else { conf_level };
    LocationInterval { estimate, ci_low, ci_high, conf_level }
}

/// The z statistic of the signed-rank test of xs − d (zeros dropped), as the
/// function `W` inside R's `wilcox.test`; NaN when nothing is left to rank.
/// The values are sorted once and kept as their distinct values with
/// counts; each evaluation merges the ascending |v − d| of the distinct
/// values below d (walked down) and above d (walked up) in O(distinct
/// values), without sorting or allocating. The midranks, W+ and the tie term
/// are those of ranking |xs − d| (the same floating-point differences
/// compared the same way, runs of equal differences joined whether they come
/// from equal values or not, the rank sums exact in halves), so z is the same
/// number the ranking gives (`slow_z_of_shift` in the tests).
struct ShiftedSignedRank {
    /// The distinct values, ascending.
    values: Vec<f64>,
    /// How often each occurs.
    counts: Vec<usize>,
    /// Per evaluation: (|v − d|, count) of the values below d ascending, a
    /// +∞ sentinel, those above d ascending, +∞ (the sentinels end each run).
    scratch: RefCell<Vec<(f64, usize)>>,
}

/// The distinct values of `xs` sorted ascending, with their counts.
pub(crate) fn distinct_sorted(xs: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (mut values, mut counts): (Vec<f64>, Vec<usize>) = (Vec::new(), Vec::new());
    for v in sorted {
        // −0 and +0 are one value: they give the same differences
        if values.last() == Some(&v) {
            *counts.last_mut().expect("a value") += 1;
        } else {
            values.push(v);
            counts.push(1);
        }
    }
    (values, counts)
}

impl ShiftedSignedRank {
    fn new(xs: &[f64]) -> ShiftedSignedRank {
        let (values, counts) = distinct_sorted(xs);
        let scratch = RefCell::new(Vec::with_capacity(values.len() + 2));
        ShiftedSignedRank { values, counts, scratch }
    }

    fn z(&self, d: f64, alternative: Alternative, correct: bool) -> f64 {
        let (u, c) = (&self.values, &self.counts);
        // an overflowing shift is no rankable value (the ranking fails on it)
        if [u.first(), u.last()].into_iter().flatten().any(|v| !(v - d).is_finite()) {
            return f64::NAN;
        }
        // u[..lo] − d < 0, u[hi..] − d > 0, the zeros between are dropped
        let lo = u.partition_point(|&x| x - d < 0.0);
        let hi = lo + u[lo..].partition_point(|&x| x - d == 0.0);
        let mut buf = self.scratch.borrow_mut();
        buf.clear();
        buf.extend((0..lo).rev().map(|g| (-(u[g] - d), c[g])));
        buf.push((f64::INFINITY, 0));
        buf.extend((hi..u.len()).map(|g| (u[g] - d, c[g])));
        buf.push((f64::INFINITY, 0));
        let (negs, poss) = buf.split_at(lo + 1);
        let (mut i, mut j, mut placed) = (0usize, 0usize, 0usize);
        let (mut plus, mut ties) = (0.0, 0.0);
        loop {
            let v = negs[i].0.min(poss[j].0);
            if v == f64::INFINITY {
                break;
            }
            let (mut t, mut positives) = (0usize, 0usize);
            while negs[i].0 == v {
                t += negs[i].1;
                i += 1;
            }
            while poss[j].0 == v {
                t += poss[j].1;
                positives += poss[j].1;
                j += 1;
            }
            let mid = (2 * placed + t + 1) as f64 / 2.0;
            plus += positives as f64 * mid;
            let tf = t as f64;
            ties += tf * tf * tf - tf;
            placed += t;
        }
        if placed == 0 {
            return f64::NAN;
        }
        let nx = placed as f64;
        let zd = plus - nx * (nx + 1.0) / 4.0;
        let sigma = (nx * (nx + 1.0) * (2.0 * nx + 1.0) / 24.0 - ties / 48.0).sqrt();
        (zd - continuity(zd, alternative, correct)) / sigma
    }

    /// The median of the values.
    fn median(&self) -> f64 {
        let n: usize = self.counts.iter().sum();
        // the value of (0-based) order statistic k
        let at = |k: usize| {
            let mut seen = 0;
            for (v, c) in self.values.iter().zip(&self.counts) {
                seen += c;
                if k < seen {
                    return *v;
                }
            }
            f64::NAN
        };
        if n % 2 == 1 {
            at(n / 2)
        } else {
            median_sorted(&[at(n / 2 - 1), at(n / 2)])
        }
    }
}

/// [`ShiftedSignedRank::z`] by ranking, as R computes it: the reference the
/// fast form is tested against.
#[cfg(test)]
fn slow_z_of_shift(xs: &[f64], d: f64, alternative: Alternative, correct: bool) -> f64 {
    let xd: Vec<f64> = xs.iter().map(|x| x - d).filter(|v| *v != 0.0).collect();
    let nx = xd.len() as f64;
    let ranks = match average_ranks(&xd.iter().map(|v| v.abs()).collect::<Vec<_>>()) {
        Ok(r) => r,
        Err(_) => return f64::NAN,
    };
    let (plus, _) = signed_sums(&xd, &ranks);
    let zd = plus - nx * (nx + 1.0) / 4.0;
    let sigma = (nx * (nx + 1.0) * (2.0 * nx + 1.0) / 24.0 - tie_term(&ranks) / 48.0).sqrt();
    (zd - continuity(zd, alternative, correct)) / sigma
}

/// R's asymptotic Hodges–Lehmann interval (see the module documentation);
/// `None` where R has none (fewer than two distinct values, or no bracket).
fn asymptotic_interval(
    xs: &[f64],
    alternative: Alternative,
    conf_level: f64,
    correct: bool,
) -> Option<LocationInterval> {
    let mumin = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let mumax = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if xs.is_empty() || mumin >= mumax {
        return None;
    }
    let shifted = ShiftedSignedRank::new(xs);
    let w = |d: f64| shifted.z(d, alternative, correct);
    let (w_min, w_max) = (w(mumin), w(mumax));
    if !w_min.is_finite() || !w_max.is_finite() {
        return None;
    }
    let root = |zq: f64| -> Option<f64> {
        let (fl, fu) = (w_min - zq, w_max - zq);
        if fl * fu > 0.0 || fl.is_nan() || fu.is_nan() {
            return None;
        }
        Some(zeroin(|d| w(d) - zq, mumin, mumax, fl, fu, WILCOX_TOL, MAX_ITER))
    };
    // R's qnorm(a, lower.tail = FALSE) and qnorm(a); beyond a = 1 (where R's
    // doubling loop would stop on NaN) the bracket test is passed.
    let upper_q = |a: f64| if a >= 1.0 { f64::NEG_INFINITY } else { qnorm(a, false) };
    let lower_q = |a: f64| if a >= 1.0 { f64::INFINITY } else { qnorm(a, true) };
    let mut alpha = 1.0 - conf_level;
    let median = shifted.median();
    let (ci_low, ci_high) = match alternative {
        Alternative::TwoSided => {
            while w_min - upper_q(alpha / 2.0) < 0.0 || w_max - lower_q(alpha / 2.0) > 0.0 {
                alpha *= 2.0;
            }
            if alpha < 1.0 {
                (root(upper_q(alpha / 2.0))?, root(lower_q(alpha / 2.0))?)
            } else {
                (median, median)
            }
        }
        Alternative::Greater => {
            while w_min - upper_q(alpha) < 0.0 {
                alpha *= 2.0;
            }
            (if alpha < 1.0 { root(upper_q(alpha))? } else { median }, f64::INFINITY)
        }
        Alternative::Less => {
            // R tests the bracket with α/2 here but takes the root at α.
            while w_max - lower_q(alpha / 2.0) > 0.0 {
                alpha *= 2.0;
            }
            (f64::NEG_INFINITY, if alpha < 1.0 { root(lower_q(alpha))? } else { median })
        }
    };
    let requested = 1.0 - conf_level;
    let conf_level = if alpha >= 1.0 || requested < alpha * 0.75 { 1.0 - alpha.min(1.0) } else { conf_level };
    // The estimate: the root of the uncorrected statistic.
    let estimate = uniroot_wilcox(|d| shifted.z(d, alternative, false), mumin, mumax)?;
    Some(LocationInterval { estimate, ci_low, ci_high, conf_level })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::nonparametric::MethodChoice;

    fn opts() -> RankTestOptions {
        RankTestOptions::default()
    }
    const W: ZeroMethod = ZeroMethod::Wilcox;

    #[test]
    fn merged_z_is_the_ranked_z() {
        // ties, negative and positive values, shifts at data values, Walsh averages and between
        let xs = [-1.5, -0.5, -0.5, 0.25, 0.5, 0.5, 1.0, 1.75, 2.0, 2.0, 3.5, 1e-300, -7.0];
        let mut shifts = vec![-8.0, -7.0, 0.0, 0.1, 0.5, 0.75, 1.0, 4.0, 1e-300];
        for i in 0..xs.len() {
            for j in i..xs.len() {
                shifts.push(xs[i] * 0.5 + xs[j] * 0.5);
            }
        }
        shifts.extend((0..200).map(|i| -7.5 + 0.0537 * i as f64));
        let fast = ShiftedSignedRank::new(&xs);
        for alt in [Alternative::TwoSided, Alternative::Less, Alternative::Greater] {
            for correct in [true, false] {
                for &d in &shifts {
                    let (a, b) = (fast.z(d, alt, correct), slow_z_of_shift(&xs, d, alt, correct));
                    assert!(a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()), "d = {d}: {a} vs {b}");
                }
            }
        }
        assert!(ShiftedSignedRank::new(&[2.0, 2.0]).z(2.0, Alternative::TwoSided, true).is_nan());
    }

    #[test]
    fn rank_sums_as_ranking() {
        let cases: [&[f64]; 4] = [
            &[-1.5, -0.5, 0.5, 0.5, 1.0, -1.0, 2.0, -2.0, 2.0, 3.5, 1e-300, -1e-300, -7.0],
            &[1.0, 2.0, 3.0],
            &[-2.0, -2.0, -2.0],
            &[0.25],
        ];
        for d in cases {
            let ranks = average_ranks(&d.iter().map(|v| v.abs()).collect::<Vec<_>>()).unwrap();
            let (plus, minus) = signed_sums(d, &ranks);
            let (p, m, t) = nonzero_rank_sums(d);
            assert_eq!(
                (p.to_bits(), m.to_bits(), t.to_bits()),
                (plus.to_bits(), minus.to_bits(), tie_term(&ranks).to_bits())
            );
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a measurement of the example, not π
    fn exact_small_sample() {
        // R: wilcox.test(c(1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30),
        //                c(0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29),
        //                paired = TRUE, conf.int = TRUE)
        // V = 40, p-value = 0.0390625; CI 0.010 0.786, (pseudo)median 0.46
        let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
        let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
        let r = wilcoxon_paired(&x, &y, W, &opts()).unwrap();
        assert_eq!(r.w_plus, 40.0);
        assert_eq!(r.method, TestMethod::Exact);
        assert!((r.p - 0.0390625).abs() < 1e-15);
        let l = r.location.unwrap();
        assert!((l.ci_low - 0.010).abs() < 1e-12 && (l.ci_high - 0.786).abs() < 1e-12);
        assert!((l.estimate - 0.46).abs() < 1e-12);
    }

    #[test]
    fn errors() {
        assert!(matches!(wilcoxon_signed_rank(&[], W, &opts()), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(wilcoxon_signed_rank(&[0.0, 0.0], W, &opts()), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(wilcoxon_signed_rank(&[1.0, f64::NAN], W, &opts()), Err(StatsError::NonFinite { .. })));
        let exact = RankTestOptions { method: MethodChoice::Exact, ..opts() };
        assert!(wilcoxon_signed_rank(&[1.0, 1.0, 2.0], W, &exact).is_err());
        assert!(wilcoxon_paired(&[1.0], &[1.0, 2.0], W, &opts()).is_err());
        let bad_cl = RankTestOptions { conf_level: Some(1.0), ..opts() };
        assert!(wilcoxon_signed_rank(&[1.0, 2.0], W, &bad_cl).is_err());
        // all zero under zsplit: p = 1, no estimate
        let zs = opts();
        let r = wilcoxon_signed_rank(&[0.0, 0.0, 0.0], ZeroMethod::Zsplit, &zs).unwrap();
        assert_eq!(r.p, 1.0);
        assert!(r.location.is_none());
    }
}
