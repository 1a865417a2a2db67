//! Exact null distributions of the Wilcoxon signed-rank statistic V and of the
//! Mann–Whitney statistic U for samples without ties, as R's `psignrank`,
//! `qsignrank`, `pwilcox` and `qwilcox`.
//!
//! * V = Σ ranks of the positive values among n: under H0 every one of the 2ⁿ
//!   sign patterns is equally likely, so P(V = v) = c_n(v) / 2ⁿ with c_n(v) the
//!   number of subsets of {1, …, n} summing to v; c is built one rank at a time,
//!   c_i(v) = c_(i−1)(v) + c_(i−1)(v − i).
//! * U = (Σ ranks of sample 1) − m(m + 1)/2 for samples of m and n: every one of
//!   the C(m+n, m) rank assignments is equally likely; the counts follow
//!   c(m, n; u) = c(m − 1, n; u − n) + c(m, n − 1; u) (Mann & Whitney 1947),
//!   the recursion of R's `cwilcox`.
//!
//! Only additions enter the counts, so they are exact integers below 2⁵³ (V for
//! n ≤ 52; U up to about C(m+n, m) < 9·10¹⁵) and carry a relative rounding
//! error of a few ε beyond. Lower-tail sums run over the shorter tail, as R does.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use crate::stats::{Alternative, StatsError, StatsResult};

/// Largest n whose signed-rank distribution [`ExactDist::signed_rank_cached`] keeps.
const CACHE_SIGNRANK_N: usize = 100;
/// Largest m·n whose rank-sum distribution [`ExactDist::rank_sum_cached`] keeps.
const CACHE_RANKSUM_MN: usize = 2500;
/// Most rank-sum distributions kept per thread.
const CACHE_RANKSUM_ENTRIES: usize = 64;

thread_local! {
    /// Per thread: the signed-rank distributions by n, the rank-sum ones by (m, n).
    /// A kept distribution is the one computed (the same counts), so results do
    /// not depend on what was asked before; at most ~1.4 MB per thread.
    static SIGNRANK: RefCell<BTreeMap<usize, Rc<ExactDist>>> = const { RefCell::new(BTreeMap::new()) };
    static RANKSUM: RefCell<BTreeMap<(usize, usize), Rc<ExactDist>>> = const { RefCell::new(BTreeMap::new()) };
}

/// Largest n for the exact signed-rank distribution (n(n + 1)/2 + 1 counts, ~n³/6 additions).
pub const SIGNRANK_MAX_N: usize = 1000;
/// Largest m·n for the exact rank-sum distribution (~(mn)²/4 additions).
pub const RANKSUM_MAX_MN: usize = 10_000;

/// An exact discrete null distribution on 0, 1, …, max, symmetric about max/2.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactDist {
    /// counts[v] = number of equally likely outcomes with statistic v.
    counts: Vec<f64>,
    /// How a count becomes a probability, in R's arithmetic.
    norm: Norm,
}

/// R's normalisation of the counts: `csignrank(v, n) * exp(-n log 2)`,
/// `cwilcox(u, m, n) / choose(m + n, n)`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Norm {
    Times(f64),
    Over(f64),
}

impl ExactDist {
    /// The distribution of the signed-rank statistic V for n values
    /// without ties or zeros. Errors: n = 0 or n above [`SIGNRANK_MAX_N`].
    pub fn signed_rank(n: usize) -> StatsResult<ExactDist> {
        if n == 0 || n > SIGNRANK_MAX_N {
            return Err(StatsError::InvalidArgument(format!(
                "exact signed-rank distribution: n must be in 1..={SIGNRANK_MAX_N}, got {n}"
            )));
        }
        let max = n * (n + 1) / 2;
        let mut counts = vec![0.0; max + 1];
        counts[0] = 1.0;
        for i in 1..=n {
            let top = i * (i + 1) / 2;
            for v in (i..=top).rev() {
                counts[v] += counts[v - i];
            }
        }
        // R's factor exp(−n ln 2), within an ulp or two of 2⁻ⁿ; its rounding shows
        // in R's reported confidence levels (1 − signif(α*, 2)).
        Ok(ExactDist { counts, norm: Norm::Times((-(n as f64) * std::f64::consts::LN_2).exp()) })
    }

    /// The distribution of the Mann–Whitney U for samples of m and n without
    /// ties. Errors: m or n = 0, or m·n above [`RANKSUM_MAX_MN`].
    pub fn rank_sum(m: usize, n: usize) -> StatsResult<ExactDist> {
        if m == 0 || n == 0 || m.saturating_mul(n) > RANKSUM_MAX_MN {
            return Err(StatsError::InvalidArgument(format!(
                "exact rank-sum distribution: needs m, n >= 1 and m·n <= {RANKSUM_MAX_MN}, got m = {m}, n = {n}"
            )));
        }
        // row[j] = counts of U for (i, j), i the current first-sample size.
        let mut row: Vec<Vec<f64>> = vec![vec![1.0]; n + 1];
        for i in 1..=m {
            let mut next: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
            next.push(vec![1.0]); // (i, 0): U = 0 only
            for j in 1..=n {
                // c(i, j; u) = c(i − 1, j; u − j) + c(i, j − 1; u)
                let mut c = vec![0.0; i * j + 1];
                for (u, &x) in row[j].iter().enumerate() {
                    c[u + j] += x;
                }
                for (u, &x) in next[j - 1].iter().enumerate() {
                    c[u] += x;
                }
                next.push(c);
            }
            row = next;
        }
        let counts = row.pop().unwrap_or_default();
        let total = counts.iter().sum();
        Ok(ExactDist { counts, norm: Norm::Over(total) })
    }

    /// [`ExactDist::signed_rank`], kept per thread for n ≤ 100 (a power sweep
    /// asks for the same n on every replication).
    pub fn signed_rank_cached(n: usize) -> StatsResult<Rc<ExactDist>> {
        if n > CACHE_SIGNRANK_N {
            return ExactDist::signed_rank(n).map(Rc::new);
        }
        if let Some(d) = SIGNRANK.with(|c| c.borrow().get(&n).cloned()) {
            return Ok(d);
        }
        let d = Rc::new(ExactDist::signed_rank(n)?);
        SIGNRANK.with(|c| c.borrow_mut().insert(n, d.clone()));
        Ok(d)
    }

    /// [`ExactDist::rank_sum`], kept per thread for m·n ≤ 2500 (at most 64 of them).
    pub fn rank_sum_cached(m: usize, n: usize) -> StatsResult<Rc<ExactDist>> {
        if m.saturating_mul(n) > CACHE_RANKSUM_MN {
            return ExactDist::rank_sum(m, n).map(Rc::new);
        }
        if let Some(d) = RANKSUM.with(|c| c.borrow().get(&(m, n)).cloned()) {
            return Ok(d);
        }
        let d = Rc::new(ExactDist::rank_sum(m, n)?);
        RANKSUM.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() < CACHE_RANKSUM_ENTRIES {
                c.insert((m, n), d.clone());
            }
        });
        Ok(d)
    }

    /// Largest value of the statistic.
    pub fn max(&self) -> usize {
        self.counts.len() - 1
    }

    fn prob(&self, count: f64) -> f64 {
        match self.norm {
            Norm::Times(f) => count * f,
            Norm::Over(c) => count / c,
        }
    }

    /// P(X = x).
    pub fn pmf(&self, x: usize) -> f64 {
        self.counts.get(x).map_or(0.0, |&c| self.prob(c))
    }

    /// Σ_{v < k} P(X = v), summed from v = 0.
    fn head(&self, k: usize) -> f64 {
        self.counts[..k.min(self.counts.len())].iter().map(|&c| self.prob(c)).sum()
    }

    /// P(X ≤ q) (R: `psignrank(q, n)`, `pwilcox(q, m, n)`): the sum over the
    /// shorter tail, by symmetry 1 − P(X < max − q) above the centre.
    pub fn cdf(&self, q: i64) -> f64 {
        self.tail(q, true)
    }

    /// P(X > q) (R: `psignrank(q, n, lower.tail = FALSE)`).
    pub fn sf(&self, q: i64) -> f64 {
        self.tail(q, false)
    }

    fn tail(&self, q: i64, lower: bool) -> f64 {
        let max = self.max() as i64;
        if q < 0 {
            return if lower { 0.0 } else { 1.0 };
        }
        if q >= max {
            return if lower { 1.0 } else { 0.0 };
        }
        // R compares q with max/2 in doubles.
        let (p, flipped) =
            if 2 * q <= max { (self.head(q as usize + 1), false) } else { (self.head((max - q) as usize), true) };
        if lower != flipped {
            p
        } else {
            1.0 - p
        }
    }

    /// The smallest q with P(X ≤ q) ≥ p, as R's `qsignrank` / `qwilcox`:
    /// for p ≤ 1/2 the first q whose cumulative sum reaches p − 10ε; above, by
    /// symmetry from the upper tail with 1 − p + 10ε. p must be in [0, 1].
    pub fn quantile(&self, p: f64) -> usize {
        let max = self.max();
        let mut cum = 0.0;
        if p <= 0.5 {
            let target = p - 10.0 * f64::EPSILON;
            for (q, c) in self.counts.iter().enumerate() {
                cum += self.prob(*c);
                if cum >= target {
                    return q;
                }
            }
            max
        } else {
            let target = 1.0 - p + 10.0 * f64::EPSILON;
            for (q, c) in self.counts.iter().enumerate() {
                cum += self.prob(*c);
                if cum > target {
                    return max - q;
                }
            }
            0
        }
    }
}

impl ExactDist {
    /// The p-value of an integer statistic `stat` as R's `wilcox.test`:
    /// `Less` P(X ≤ s), `Greater` P(X ≥ s), two-sided min(1, 2 P(X ≤ s)) for
    /// s ≤ max/2 and min(1, 2 P(X ≥ s)) above.
    pub fn p_value(&self, stat: f64, alternative: Alternative) -> f64 {
        let s = stat.round() as i64;
        match alternative {
            Alternative::Less => self.cdf(s),
            Alternative::Greater => self.sf(s - 1),
            Alternative::TwoSided => {
                let one = if stat > self.max() as f64 / 2.0 { self.sf(s - 1) } else { self.cdf(s) };
                (2.0 * one).min(1.0)
            }
        }
    }

    /// R's exact confidence limits from the `sorted` candidate values (Walsh
    /// averages or pairwise differences, as many as max + 1 − 1 = max): the
    /// values of order q and max + 1 − q, q = quantile(α/2) (α one-sided, at
    /// least 1), with the achieved α* = 2 P(X < q) (P(X < q) one-sided).
    /// Returns (low, high, α*).
    pub fn limits(&self, sorted: &[f64], alternative: Alternative, conf_level: f64) -> (f64, f64, f64) {
        let (low, high, achieved) = self.limit_positions(sorted.len(), alternative, conf_level);
        (low.map_or(f64::NEG_INFINITY, |i| sorted[i]), high.map_or(f64::INFINITY, |i| sorted[i]), achieved)
    }

    /// The 0-based positions among `big_n` sorted candidates of the limits of
    /// [`ExactDist::limits`] (`None` for an infinite one) and α*.
    pub fn limit_positions(
        &self,
        big_n: usize,
        alternative: Alternative,
        conf_level: f64,
    ) -> (Option<usize>, Option<usize>, f64) {
        let alpha = 1.0 - conf_level;
        let q_of = |a: f64| self.quantile(a).max(1);
        match alternative {
            Alternative::TwoSided => {
                let qu = q_of(alpha / 2.0);
                (Some(qu - 1), Some(big_n - qu), 2.0 * self.cdf(qu as i64 - 1))
            }
            Alternative::Greater => {
                let qu = q_of(alpha);
                (Some(qu - 1), None, self.cdf(qu as i64 - 1))
            }
            Alternative::Less => {
                let qu = q_of(alpha);
                (None, Some(big_n - qu), self.cdf(qu as i64 - 1))
            }
        }
    }
}

/// The values at the 0-based `positions` of `values` sorted by
/// `f64::total_cmp`, by selection (O(len) per position instead of a sort),
/// in the order of `positions`. The order statistics of a total order are
/// unique, so they are the values a sort puts there. `values` is reordered.
pub fn order_statistics(values: &mut [f64], positions: &[usize]) -> Vec<f64> {
    let mut wanted: Vec<usize> = positions.to_vec();
    wanted.sort_unstable();
    wanted.dedup();
    let mut found: Vec<(usize, f64)> = Vec::with_capacity(wanted.len());
    let mut start = 0;
    for &k in &wanted {
        let (_, x, _) = values[start..].select_nth_unstable_by(k - start, f64::total_cmp);
        found.push((k, *x));
        start = k;
    }
    positions.iter().map(|p| found.iter().find(|(k, _)| k == p).map_or(f64::NAN, |(_, x)| *x)).collect()
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // reference values as R prints them (17 digits)
mod tests {
    use super::*;

    /// V by enumerating all 2ⁿ sign patterns.
    fn enumerate_signed_rank(n: usize) -> Vec<f64> {
        let mut counts = vec![0.0; n * (n + 1) / 2 + 1];
        for mask in 0u32..(1 << n) {
            let v: usize = (0..n).filter(|i| mask & (1 << i) != 0).map(|i| i + 1).sum();
            counts[v] += 1.0;
        }
        counts
    }

    /// U by enumerating all subsets of size m of the ranks 1..=m+n.
    fn enumerate_rank_sum(m: usize, n: usize) -> Vec<f64> {
        let mut counts = vec![0.0; m * n + 1];
        for mask in 0u32..(1 << (m + n)) {
            if mask.count_ones() as usize != m {
                continue;
            }
            let s: usize = (0..m + n).filter(|i| mask & (1 << i) != 0).map(|i| i + 1).sum();
            counts[s - m * (m + 1) / 2] += 1.0;
        }
        counts
    }

    #[test]
    fn signed_rank_counts_match_enumeration() {
        for n in 1..=14 {
            let d = ExactDist::signed_rank(n).unwrap();
            assert_eq!(d.counts, enumerate_signed_rank(n), "n = {n}");
            let total: f64 = (0..=d.max()).map(|v| d.pmf(v)).sum();
            assert!((total - 1.0).abs() < 1e-14, "n = {n}: probabilities sum to {total}");
        }
    }

    #[test]
    fn rank_sum_counts_match_enumeration() {
        for m in 1..=7 {
            for n in 1..=7 {
                let d = ExactDist::rank_sum(m, n).unwrap();
                assert_eq!(d.counts, enumerate_rank_sum(m, n), "m = {m}, n = {n}");
            }
        }
    }

    #[test]
    fn tails_and_quantiles_as_r() {
        // R: psignrank(10, 10) = 0.0419921875; psignrank(30, 10, lower.tail = FALSE) = 0.384765625
        let d = ExactDist::signed_rank(10).unwrap();
        assert!((d.cdf(10) - 0.0419921875).abs() < 1e-15);
        assert!((d.sf(30) - 0.384765625).abs() < 1e-15);
        assert_eq!(d.cdf(-1), 0.0);
        assert_eq!(d.cdf(55), 1.0);
        // R: qsignrank(0.025, 10) = 9; qsignrank(0.975, 10) = 46
        assert_eq!(d.quantile(0.025), 9);
        assert_eq!(d.quantile(0.975), 46);
        // R: pwilcox(5, 4, 6) = 0.085714285714285715; qwilcox(0.025, 4, 6) = 3
        let w = ExactDist::rank_sum(4, 6).unwrap();
        assert!((w.cdf(5) - 0.085714285714285715).abs() < 1e-15);
        assert_eq!(w.quantile(0.025), 3);
        for q in -1..=25 {
            assert!((w.cdf(q) + w.sf(q) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_sizes_out_of_range() {
        assert!(ExactDist::signed_rank(0).is_err());
        assert!(ExactDist::signed_rank(SIGNRANK_MAX_N + 1).is_err());
        assert!(ExactDist::rank_sum(0, 3).is_err());
        assert!(ExactDist::rank_sum(101, 100).is_err());
    }
}
