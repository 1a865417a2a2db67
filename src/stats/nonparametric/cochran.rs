//! Tests for related binary outcomes: Cochran's Q for k conditions and
//! McNemar's test for two.
//!
//! Cochran's Q, for n subjects × k conditions of 0/1 outcomes with condition
//! totals Cⱼ, subject totals Rᵢ and grand total N:
//!
//! ```text
//! Q = (k − 1) [k Σⱼ Cⱼ² − N²] / [k N − Σᵢ Rᵢ²],  df = k − 1,  p = P(χ²_(k−1) > Q)
//! ```
//!
//! (pingouin `cochran`), with the effect size η²_Q = Q / (n (k − 1)) of Serlin,
//! Carr & Marascuilo (1982). For k = 2 Q is McNemar's uncorrected statistic.
//!
//! McNemar's test on the discordant counts b (1 then 0) and c (0 then 1):
//! χ² = (|b − c| − 1)² / (b + c) with the continuity correction (R's
//! `mcnemar.test` default, which drops it when b = c), (b − c)² / (b + c)
//! without; df = 1. Effect size: the odds ratio b / c of the discordant pairs.
//! The exact (conditional) form is the binomial test of b among the b + c
//! discordant pairs with probability ½ (R `binom.test(b, b + c)`):
//! p = min(1, 2 P(X ≤ min(b, c))), X ~ Bin(b + c, ½), and 1 when b = c
//! ([`mcnemar_exact_p`]).
//!
//! References: Cochran (1950), Biometrika 37, 256–266; McNemar (1947),
//! Psychometrika 12, 153–157; Fagerland, Lydersen & Laake (2013), BMC Med.
//! Res. Methodol. 13, 91 (the exact conditional test); R `mcnemar.test`,
//! `binom.test`.

use super::{check_layout, TestMethod};
use crate::stats::distributions::chisq_sf;
use crate::stats::{StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Result of [`cochran_q`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CochranQ {
    /// The statistic Q.
    pub statistic: f64,
    /// k − 1.
    pub df: f64,
    /// P(χ²_(k−1) > Q).
    pub p: f64,
    /// η²_Q = Q / (n (k − 1)).
    pub eta_sq_q: f64,
    /// Always asymptotic (χ² approximation).
    pub method: TestMethod,
    /// Number of subjects.
    pub n: usize,
    /// Number of conditions.
    pub k: usize,
}

/// Cochran's Q on `values`, n subjects × k conditions in row-major order, each 0 or 1.
///
/// Errors: `LengthMismatch` unless values has n·k entries, fewer than 2
/// subjects or conditions, a value other than 0 or 1, `ZeroVariance` when no
/// subject's outcomes differ between conditions.
pub fn cochran_q(values: &[f64], n: usize, k: usize) -> StatsResult<CochranQ> {
    let what = "Cochran's Q";
    check_layout(values, n, k, what)?;
    if let Some(i) = values.iter().position(|&v| v != 0.0 && v != 1.0) {
        return Err(StatsError::InvalidArgument(format!("{what}: value {i} is {}, not 0 or 1", values[i])));
    }
    let kf = k as f64;
    let mut cols = vec![0.0; k];
    let mut row_sq = 0.0;
    for row in values.chunks(k) {
        let r: f64 = row.iter().sum();
        row_sq += r * r;
        for (c, v) in cols.iter_mut().zip(row) {
            *c += v;
        }
    }
    let total: f64 = cols.iter().sum();
    let denom = kf * total - row_sq;
    if denom.is_nan() || denom <= 0.0 {
        return Err(StatsError::ZeroVariance {
            what: format!("{what}: no subject's outcomes differ between conditions"),
        });
    }
    let q = (kf - 1.0) * (kf * cols.iter().map(|c| c * c).sum::<f64>() - total * total) / denom;
    let df = kf - 1.0;
    Ok(CochranQ {
        statistic: q,
        df,
        p: chisq_sf(q, df)?,
        eta_sq_q: q / (n as f64 * (kf - 1.0)),
        method: TestMethod::Asymptotic,
        n,
        k,
    })
}

/// Result of [`mcnemar`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct McNemar {
    /// The χ² statistic.
    pub statistic: f64,
    /// 1.
    pub df: f64,
    /// P(χ²₁ > statistic).
    pub p: f64,
    /// Whether the continuity correction was applied (requested and b ≠ c).
    pub correct: bool,
    /// Odds ratio of the discordant pairs b / c (∞ for c = 0, written as JSON null).
    #[serde(serialize_with = "super::finite_or_null", deserialize_with = "super::null_as_pos_inf")]
    pub odds_ratio: f64,
    /// Number of discordant pairs b + c.
    pub n_discordant: u64,
    /// Always asymptotic (χ² approximation).
    pub method: TestMethod,
}

/// McNemar's test from the discordant counts b and c of a paired 2 × 2 table
/// (R: `mcnemar.test(matrix(c(a, c, b, d), 2), correct = correct)`).
///
/// Errors: `ZeroVariance` when b + c = 0 (no discordant pairs).
pub fn mcnemar(b: u64, c: u64, correct: bool) -> StatsResult<McNemar> {
    if b + c == 0 {
        return Err(StatsError::ZeroVariance { what: "McNemar's test: no discordant pairs".into() });
    }
    let (bf, cf) = (b as f64, c as f64);
    let applied = correct && b != c;
    let d = (bf - cf).abs() - if applied { 1.0 } else { 0.0 };
    let statistic = d * d / (bf + cf);
    Ok(McNemar {
        statistic,
        df: 1.0,
        p: chisq_sf(statistic, 1.0)?,
        correct: applied,
        odds_ratio: if c == 0 { f64::INFINITY } else { bf / cf },
        n_discordant: b + c,
        method: TestMethod::Asymptotic,
    })
}

/// The largest number of discordant pairs whose binomial terms are summed
/// directly (2^−N stays a normal double); above, the tail is the regularized
/// incomplete beta I_½(N − k, k + 1) through the F distribution.
const DIRECT_MAX: u64 = 1000;

/// The exact two-sided p-value of McNemar's test, the binomial test of b
/// successes in b + c trials with probability ½ (R: `binom.test(b, b + c)$p.value`):
/// min(1, 2 P(X ≤ min(b, c))), 1 for b = c.
///
/// P(X ≤ k) = 2^−N Σ_{i ≤ k} C(N, i), the binomial coefficients by the
/// recurrence C(N, i + 1) = C(N, i)(N − i)/(i + 1) for N ≤ 1000, and
/// P(X ≤ k) = I_½(N − k, k + 1) = F_cdf((k + 1)/(N − k); 2(N − k), 2(k + 1)) above.
///
/// Errors: `ZeroVariance` when b + c = 0 (no discordant pairs).
pub fn mcnemar_exact_p(b: u64, c: u64) -> StatsResult<f64> {
    let n = b.checked_add(c).ok_or_else(|| StatsError::TooLarge { what: "McNemar's test: b + c".into() })?;
    if n == 0 {
        return Err(StatsError::ZeroVariance { what: "McNemar's test: no discordant pairs".into() });
    }
    if b == c {
        return Ok(1.0);
    }
    let k = b.min(c);
    let lower = if n <= DIRECT_MAX { half_cdf_direct(n, k) } else { half_cdf_beta(n, k)? };
    Ok((2.0 * lower).min(1.0))
}

/// P(X ≤ k), X ~ Bin(n, ½), k < n ≤ 1000: 2⁻ⁿ Σ_{i ≤ k} C(n, i).
fn half_cdf_direct(n: u64, k: u64) -> f64 {
    let scale = 0.5f64.powi(n as i32);
    let mut term = 1.0; // C(n, 0)
    let mut sum = 0.0;
    for i in 0..=k {
        sum += term * scale;
        term *= (n - i) as f64 / (i + 1) as f64;
    }
    sum
}

/// P(X ≤ k), X ~ Bin(n, ½), k < n: I_½(n − k, k + 1) through the F distribution.
fn half_cdf_beta(n: u64, k: u64) -> StatsResult<f64> {
    let (nf, kf) = (n as f64, k as f64);
    crate::stats::distributions::f_cdf((kf + 1.0) / (nf - kf), 2.0 * (nf - kf), 2.0 * (kf + 1.0))
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // reference values as R prints them (17 digits)
mod tests {
    use super::*;

    #[test]
    fn mcnemar_as_r() {
        // R: mcnemar.test(matrix(c(794, 86, 150, 570), 2)) (Agresti 1990, presidential approval)
        // McNemar's chi-squared = 16.817796610169491, df = 1, p-value = 4.1145622813459436e-05
        let r = mcnemar(150, 86, true).unwrap();
        assert!((r.statistic - 16.817796610169491).abs() < 1e-12, "{}", r.statistic);
        assert!((r.p - 4.1145622813459436e-05).abs() < 1e-15, "{}", r.p);
        assert!(mcnemar(0, 0, true).is_err());
        assert_eq!(mcnemar(3, 3, true).unwrap().statistic, 0.0);
    }

    #[test]
    fn exact_p_as_binom_test() {
        // R: binom.test(1, 9)$p.value = 0.0390625 (2 · 10/512); binom.test(0, 3) = 0.25
        assert_eq!(mcnemar_exact_p(1, 8).unwrap(), 0.0390625);
        assert_eq!(mcnemar_exact_p(3, 0).unwrap(), 0.25);
        assert_eq!(mcnemar_exact_p(4, 4).unwrap(), 1.0);
        assert_eq!(mcnemar_exact_p(2, 3).unwrap(), 1.0);
        assert!(mcnemar_exact_p(0, 0).is_err());
        // the two forms agree where they meet
        for (n, k) in [(1000, 480), (1000, 300), (600, 299), (40, 3)] {
            let (direct, beta) = (half_cdf_direct(n, k), half_cdf_beta(n, k).unwrap());
            assert!((direct - beta).abs() <= 1e-12 * direct, "n = {n}, k = {k}: {direct} vs {beta}");
        }
    }

    #[test]
    fn cochran_two_conditions_is_uncorrected_mcnemar() {
        // subjects: (1,0) ×3, (0,1) ×1, (1,1) ×2, (0,0) ×2 → b = 3, c = 1
        let rows = [[1.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 1.0], [0.0, 0.0], [0.0, 0.0]];
        let values: Vec<f64> = rows.iter().flatten().copied().collect();
        let q = cochran_q(&values, 8, 2).unwrap();
        let m = mcnemar(3, 1, false).unwrap();
        assert!((q.statistic - m.statistic).abs() < 1e-12);
        assert!(cochran_q(&[1.0, 0.5, 0.0, 1.0], 2, 2).is_err());
        assert!(matches!(cochran_q(&[1.0, 1.0, 0.0, 0.0], 2, 2), Err(StatsError::ZeroVariance { .. })));
    }
}
