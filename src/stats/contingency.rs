//! Tests of contingency tables of counts: Fisher's exact test of a 2 × 2
//! table with the conditional maximum-likelihood odds ratio and its exact
//! interval, and Pearson's χ² test of an r × c table.
//!
//! **Fisher's exact test** (Fisher 1935; Agresti 2013, §3.5, §16.6). With
//! the margins fixed, the count x = n₁₁ of the table [[n₁₁, n₁₂], [n₂₁,
//! n₂₂]] follows the noncentral hypergeometric distribution with odds
//! ratio ψ on the support lo..hi, lo = max(0, k − n), hi = min(k, m) (m, n
//! the column sums, k the first row's sum):
//! P(x; ψ) ∝ C(m, x) C(n, k − x) ψˣ. The p-values at ψ = 1 are, as R's
//! `fisher.test` computes them: `less` P(X ≤ x), `greater` P(X ≥ x),
//! `two.sided` the sum of P(y) over the y with P(y) ≤ P(x) (1 + 10⁻⁷)
//! (the relative tolerance absorbs rounding of equal probabilities). The
//! estimate is the conditional MLE, the ψ with E(X; ψ) = x (0 at x = lo,
//! ∞ at x = hi); the limits solve P(X ≥ x; ψ_L) = α/2 and
//! P(X ≤ x; ψ_U) = α/2 (Cornfield 1956; one-sided: α). Like R, the roots are
//! found by `uniroot` on (0, 1) for ψ (or 1/ψ) with its default tolerance
//! ε^¼ and the same Brent iterates ([`super::nonparametric::zeroin`]), so the
//! estimates agree with R's to its last digits rather than to 10⁻⁴.
//!
//! **Pearson's χ²** (Pearson 1900; Agresti 2013, §3.2). Expected counts
//! Eᵢⱼ = rᵢ cⱼ / N; χ² = Σ (|nᵢⱼ − Eᵢⱼ| − y)² / Eᵢⱼ on (r − 1)(c − 1) df,
//! with Yates' continuity correction y = min(½, minᵢⱼ |nᵢⱼ − Eᵢⱼ|) for a
//! 2 × 2 table when asked (R's default `correct = TRUE`), else y = 0 (R
//! `chisq.test`). Cramér's V = √(χ²ᵤ / (N (min(r, c) − 1))) from the
//! uncorrected statistic χ²ᵤ. The χ² approximation is poor when an expected
//! count is below 5 ([`ChiSquare::min_expected`]).
//!
//! References: R. A. Fisher (1935), The logic of inductive inference, JRSS
//! 98, 39–82; J. Cornfield (1956), A statistical problem arising from
//! retrospective studies, Proc. Third Berkeley Symp. 4, 135–148; K. Pearson
//! (1900), Phil. Mag. 50, 157–175; F. Yates (1934), JRSS Suppl. 1, 217–235;
//! A. Agresti (2013), *Categorical Data Analysis*, 3rd ed., Wiley; R
//! `stats::fisher.test`, `stats::chisq.test`.

use serde::Serialize;

use super::distributions::chisq_sf;
use super::nonparametric::zeroin::{zeroin, MAX_ITER};
use super::{Alternative, StatsError, StatsResult};

/// `uniroot`'s default tolerance, `.Machine$double.eps^0.25`.
const UNIROOT_TOL: f64 = 1.220703125e-4;

/// R's relative tolerance of equal probabilities in the two-sided p.
const REL_ERR: f64 = 1.0 + 1e-7;

/// Fisher's exact test of a 2 × 2 table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FisherExact {
    /// The p-value of the alternative asked for.
    pub p: f64,
    /// Two-sided p.
    pub p_two_sided: f64,
    /// One-sided p of H1: ψ < 1, P(X ≤ x).
    pub p_less: f64,
    /// One-sided p of H1: ψ > 1, P(X ≥ x).
    pub p_greater: f64,
    /// The conditional MLE of the odds ratio (may be 0 or ∞).
    pub odds_ratio: f64,
    /// Lower confidence limit of the odds ratio (0 when unbounded).
    pub ci_low: f64,
    /// Upper confidence limit of the odds ratio (may be ∞).
    pub ci_high: f64,
    /// The confidence level.
    pub conf_level: f64,
    /// The alternative of `p` and the interval.
    pub alternative: Alternative,
}

/// The noncentral hypergeometric distribution of n₁₁ given the margins.
struct Hyper {
    lo: usize,
    hi: usize,
    x: usize,
    /// log C(m, y) C(n, k − y) up to a constant, y = lo..=hi.
    logdc: Vec<f64>,
}

impl Hyper {
    fn new(t: [[u64; 2]; 2]) -> Hyper {
        let (m, n, k) = (t[0][0] + t[1][0], t[0][1] + t[1][1], t[0][0] + t[0][1]);
        let lo = k.saturating_sub(n) as usize;
        let hi = k.min(m) as usize;
        // log C(m, y) C(n, k − y) by the ratio of consecutive terms
        let mut logdc = Vec::with_capacity(hi - lo + 1);
        let mut acc = 0.0;
        logdc.push(acc);
        for y in lo..hi {
            let y = y as f64;
            let (m, n, k) = (m as f64, n as f64, k as f64);
            acc += ((m - y) * (k - y)).ln() - ((y + 1.0) * (n - k + y + 1.0)).ln();
            logdc.push(acc);
        }
        Hyper { lo, hi, x: t[0][0] as usize, logdc }
    }

    /// The probabilities of lo..=hi at odds ratio `ncp` (0 < ncp < ∞).
    fn density(&self, ncp: f64, out: &mut Vec<f64>) {
        out.clear();
        let l = ncp.ln();
        let mut max = f64::NEG_INFINITY;
        for (i, d) in self.logdc.iter().enumerate() {
            let v = d + l * (self.lo + i) as f64;
            max = max.max(v);
            out.push(v);
        }
        let mut sum = 0.0;
        for v in out.iter_mut() {
            *v = (*v - max).exp();
            sum += *v;
        }
        out.iter_mut().for_each(|v| *v /= sum);
    }

    /// E(X; ncp).
    fn mean(&self, ncp: f64, buf: &mut Vec<f64>) -> f64 {
        if ncp == 0.0 {
            return self.lo as f64;
        }
        if ncp == f64::INFINITY {
            return self.hi as f64;
        }
        self.density(ncp, buf);
        buf.iter().enumerate().map(|(i, d)| (self.lo + i) as f64 * d).sum()
    }

    /// P(X ≤ q; ncp), or P(X ≥ q; ncp) for the upper tail.
    fn tail(&self, q: usize, ncp: f64, upper: bool, buf: &mut Vec<f64>) -> f64 {
        if ncp == 0.0 {
            return f64::from(u8::from(if upper { q <= self.lo } else { q >= self.lo }));
        }
        if ncp == f64::INFINITY {
            return f64::from(u8::from(if upper { q <= self.hi } else { q >= self.hi }));
        }
        self.density(ncp, buf);
        let i = q - self.lo;
        if upper {
            buf[i..].iter().sum()
        } else {
            buf[..=i].iter().sum()
        }
    }

    /// The root of `f` on (lower, 1) as R's `uniroot(f, c(lower, 1))`.
    fn uniroot(mut f: impl FnMut(f64) -> f64, lower: f64) -> f64 {
        let (fa, fb) = (f(lower), f(1.0));
        zeroin(f, lower, 1.0, fa, fb, UNIROOT_TOL, MAX_ITER)
    }

    /// The conditional MLE of the odds ratio.
    fn mle(&self, buf: &mut Vec<f64>) -> f64 {
        let x = self.x as f64;
        if self.x == self.lo {
            return 0.0;
        }
        if self.x == self.hi {
            return f64::INFINITY;
        }
        let mu = self.mean(1.0, buf);
        if mu > x {
            Hyper::uniroot(|t| self.mean(t, buf) - x, 0.0)
        } else if mu < x {
            1.0 / Hyper::uniroot(|t| self.mean(1.0 / t, buf) - x, f64::EPSILON)
        } else {
            1.0
        }
    }

    /// The upper limit: P(X ≤ x; ψ) = alpha.
    fn upper_limit(&self, alpha: f64, buf: &mut Vec<f64>) -> f64 {
        if self.x == self.hi {
            return f64::INFINITY;
        }
        let p = self.tail(self.x, 1.0, false, buf);
        if p < alpha {
            Hyper::uniroot(|t| self.tail(self.x, t, false, buf) - alpha, 0.0)
        } else if p > alpha {
            1.0 / Hyper::uniroot(|t| self.tail(self.x, 1.0 / t, false, buf) - alpha, f64::EPSILON)
        } else {
            1.0
        }
    }

    /// The lower limit: P(X ≥ x; ψ) = alpha.
    fn lower_limit(&self, alpha: f64, buf: &mut Vec<f64>) -> f64 {
        if self.x == self.lo {
            return 0.0;
        }
        let p = self.tail(self.x, 1.0, true, buf);
        if p > alpha {
            Hyper::uniroot(|t| self.tail(self.x, t, true, buf) - alpha, 0.0)
        } else if p < alpha {
            1.0 / Hyper::uniroot(|t| self.tail(self.x, 1.0 / t, true, buf) - alpha, f64::EPSILON)
        } else {
            1.0
        }
    }

    /// The three p-values at ψ = 1: (two-sided, less, greater).
    fn p_values(&self, buf: &mut Vec<f64>) -> (f64, f64, f64) {
        self.density(1.0, buf);
        let i = self.x - self.lo;
        let less: f64 = buf[..=i].iter().sum();
        let greater: f64 = buf[i..].iter().sum();
        let cut = buf[i] * REL_ERR;
        let two: f64 = buf.iter().filter(|d| **d <= cut).sum();
        (two.min(1.0), less.min(1.0), greater.min(1.0))
    }
}

/// Checks a confidence level in (0, 1).
fn check_conf(conf_level: f64, what: &str) -> StatsResult<()> {
    if conf_level > 0.0 && conf_level < 1.0 {
        Ok(())
    } else {
        Err(StatsError::InvalidArgument(format!("{what}: confidence level must be in (0, 1), got {conf_level}")))
    }
}

/// The p-values of Fisher's exact test of `table` (rows × columns), without
/// the odds ratio: (two-sided, less, greater). Errors on an empty table.
pub fn fisher_exact_p(table: [[u64; 2]; 2]) -> StatsResult<(f64, f64, f64)> {
    check_table(table)?;
    let h = Hyper::new(table);
    let mut buf = Vec::with_capacity(h.hi - h.lo + 1);
    Ok(h.p_values(&mut buf))
}

fn check_table(table: [[u64; 2]; 2]) -> StatsResult<()> {
    let total: u64 = table.iter().flatten().sum();
    if total == 0 {
        return Err(StatsError::TooFewObservations { what: "Fisher's exact test".into(), needed: 1, got: 0 });
    }
    if total > 1 << 40 {
        return Err(StatsError::InvalidArgument(format!("Fisher's exact test: {total} observations are too many")));
    }
    Ok(())
}

/// Fisher's exact test of the 2 × 2 `table` [[n₁₁, n₁₂], [n₂₁, n₂₂]] with
/// the conditional MLE odds ratio (n₁₁ n₂₂ / (n₁₂ n₂₁) in large samples) and
/// its `conf_level` interval for `alternative` (R `fisher.test(x,
/// alternative, conf.level)`; see the module documentation).
///
/// Errors: an empty table, a confidence level outside (0, 1).
///
/// ```
/// use study::stats::contingency::fisher_exact;
/// use study::stats::Alternative;
/// // R: fisher.test(matrix(c(8, 1, 2, 5), 2)): p = 0.034965034965035, odds ratio 15.469687462886906
/// let f = fisher_exact([[8, 2], [1, 5]], Alternative::TwoSided, 0.95).unwrap();
/// assert!((f.p - 0.034_965_034_965_035).abs() < 1e-12);
/// assert!((f.odds_ratio - 15.469_687_462_886_906).abs() < 1e-6);
/// ```
pub fn fisher_exact(table: [[u64; 2]; 2], alternative: Alternative, conf_level: f64) -> StatsResult<FisherExact> {
    check_table(table)?;
    check_conf(conf_level, "Fisher's exact test")?;
    let h = Hyper::new(table);
    let mut buf = Vec::with_capacity(h.hi - h.lo + 1);
    let (p_two_sided, p_less, p_greater) = h.p_values(&mut buf);
    let odds_ratio = h.mle(&mut buf);
    let (p, ci_low, ci_high) = match alternative {
        Alternative::TwoSided => {
            let alpha = (1.0 - conf_level) / 2.0;
            (p_two_sided, h.lower_limit(alpha, &mut buf), h.upper_limit(alpha, &mut buf))
        }
        Alternative::Less => (p_less, 0.0, h.upper_limit(1.0 - conf_level, &mut buf)),
        Alternative::Greater => (p_greater, h.lower_limit(1.0 - conf_level, &mut buf), f64::INFINITY),
    };
    Ok(FisherExact { p, p_two_sided, p_less, p_greater, odds_ratio, ci_low, ci_high, conf_level, alternative })
}

/// Pearson's χ² test of an r × c table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChiSquare {
    /// The statistic (with Yates' correction when [`ChiSquare::yates`]).
    pub chi2: f64,
    /// (r − 1)(c − 1).
    pub df: f64,
    /// P(χ²(df) ≥ chi2).
    pub p: f64,
    /// The expected counts, r × c row-major.
    pub expected: Vec<f64>,
    /// The smallest expected count.
    pub min_expected: f64,
    /// Whether Yates' continuity correction was applied (2 × 2, asked for,
    /// and some |n − E| > 0).
    pub yates: bool,
    /// Cramér's V from the uncorrected statistic.
    pub cramers_v: f64,
    /// Total count N.
    pub n: u64,
}

/// Pearson's χ² test of the `rows` × `cols` row-major `table` of counts,
/// with Yates' correction for a 2 × 2 table when `correct` (R
/// `chisq.test(x, correct)`; see the module documentation).
///
/// Errors: fewer than two rows or columns, a length that is not rows ×
/// cols, and a row or column without counts (an expected count of 0: the
/// statistic is undefined, R gives NaN).
pub fn chi_square(table: &[u64], rows: usize, cols: usize, correct: bool) -> StatsResult<ChiSquare> {
    let what = "Pearson's chi-squared test";
    if rows < 2 || cols < 2 {
        return Err(StatsError::TooFewGroups {
            what: format!("{what} (rows and columns)"),
            needed: 2,
            got: rows.min(cols),
        });
    }
    if table.len() != rows * cols {
        return Err(StatsError::LengthMismatch { what: what.into(), a: table.len(), b: rows * cols });
    }
    let row_sum: Vec<f64> = (0..rows).map(|i| table[i * cols..(i + 1) * cols].iter().sum::<u64>() as f64).collect();
    let col_sum: Vec<f64> = (0..cols).map(|j| (0..rows).map(|i| table[i * cols + j]).sum::<u64>() as f64).collect();
    let total: u64 = table.iter().sum();
    if let Some(i) = row_sum.iter().position(|s| *s == 0.0) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: row {} of the table has no counts, so its expected counts are 0 and the statistic is undefined",
            i + 1
        )));
    }
    if let Some(j) = col_sum.iter().position(|s| *s == 0.0) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: column {} of the table has no counts, so its expected counts are 0 and the statistic is undefined",
            j + 1
        )));
    }
    let n = total as f64;
    let expected: Vec<f64> = (0..rows * cols).map(|c| row_sum[c / cols] * col_sum[c % cols] / n).collect();
    let dev: Vec<f64> = table.iter().zip(&expected).map(|(o, e)| (*o as f64 - e).abs()).collect();
    let y = if correct && rows == 2 && cols == 2 { dev.iter().fold(0.5f64, |m, d| m.min(*d)) } else { 0.0 };
    let stat = |y: f64| dev.iter().zip(&expected).map(|(d, e)| (d - y) * (d - y) / e).sum::<f64>();
    let chi2 = stat(y);
    let df = ((rows - 1) * (cols - 1)) as f64;
    let p = chisq_sf(chi2, df)?;
    let uncorrected = if y > 0.0 { stat(0.0) } else { chi2 };
    let cramers_v = (uncorrected / (n * (rows.min(cols) - 1) as f64)).sqrt();
    let min_expected = expected.iter().fold(f64::INFINITY, |m, e| m.min(*e));
    Ok(ChiSquare { chi2, df, p, expected, min_expected, yates: y > 0.0, cramers_v, n: total })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fisher_tea_tasting() {
        // R: fisher.test(matrix(c(3, 1, 1, 3), 2)): p = 0.4857, OR = 6.408309, CI [0.2117329, 621.9337505]
        let f = fisher_exact([[3, 1], [1, 3]], Alternative::TwoSided, 0.95).unwrap();
        assert!((f.p - 0.4857142857142857).abs() < 1e-12);
        assert!((f.odds_ratio - 6.408309).abs() < 1e-5);
        assert!((f.ci_low - 0.2117329).abs() < 1e-6 && (f.ci_high - 621.9337505).abs() < 1e-4);
        let g = fisher_exact([[3, 1], [1, 3]], Alternative::Greater, 0.95).unwrap();
        assert!((g.p - 0.2428571428571429).abs() < 1e-12 && g.ci_high.is_infinite());
    }

    #[test]
    fn fisher_edges() {
        // a zero cell: OR = ∞; an empty row: p = 1, OR = 0, CI [0, ∞]
        let f = fisher_exact([[3, 0], [0, 4]], Alternative::TwoSided, 0.95).unwrap();
        assert!(f.odds_ratio.is_infinite() && f.ci_high.is_infinite());
        assert!((f.p - 0.02857142857142857).abs() < 1e-12);
        let e = fisher_exact([[0, 0], [3, 4]], Alternative::TwoSided, 0.95).unwrap();
        assert_eq!((e.p, e.odds_ratio, e.ci_low), (1.0, 0.0, 0.0));
        assert!(e.ci_high.is_infinite());
        assert!(fisher_exact([[0, 0], [0, 0]], Alternative::TwoSided, 0.95).is_err());
        assert!(fisher_exact([[1, 2], [3, 4]], Alternative::TwoSided, 1.0).is_err());
        assert_eq!(fisher_exact_p([[3, 1], [1, 3]]).unwrap().0, f64::min(1.0, 0.4857142857142857));
    }

    #[test]
    fn chi_square_yates_and_errors() {
        // R: chisq.test(matrix(c(12, 5, 7, 9), 2)): X-squared = 1.3104, p = 0.2523
        let c = chi_square(&[12, 7, 5, 9], 2, 2, true).unwrap();
        assert!(c.yates && (c.chi2 - 1.455_996_378_814_68).abs() < 1e-12);
        let u = chi_square(&[12, 7, 5, 9], 2, 2, false).unwrap();
        assert!(!u.yates && u.chi2 > c.chi2 && (u.cramers_v - c.cramers_v).abs() < 1e-15);
        assert!(chi_square(&[0, 0, 5, 9], 2, 2, true).is_err());
        assert!(chi_square(&[1, 2, 3], 1, 3, true).is_err());
        assert!(chi_square(&[1, 2, 3], 2, 2, true).is_err());
    }
}
