//! Bivariate correlation: Pearson's r (with its t test and Fisher-z confidence
//! interval), Spearman's ρ (Pearson's r of average ranks, t-approximation p), and
//! correlation matrices of several variables.
//!
//! Sums of squares and cross-products are accumulated about the (refined) means in a
//! second pass over the data, never as Σx² − n·x̄², so r keeps its accuracy when the
//! data have a large offset relative to their spread.
//!
//! Significance stars are deliberately not produced here: the result structs expose
//! `p` and the reporting layer formats it.

use super::distributions::{normal_quantile, t_sf};
use super::ranks::average_ranks;
use super::{check_finite, check_len, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// Pearson's product-moment correlation with its test and confidence interval.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Pearson {
    /// r = Sxy / √(Sxx·Syy), with S the centred sums of squares and cross-products.
    pub r: f64,
    /// Two-sided p of H0: ρ = 0, from `t` on `df` degrees of freedom (0 when |r| = 1).
    pub p: f64,
    /// Lower Fisher-z confidence limit; `None` when n = 3 (the interval needs n ≥ 4).
    #[serde(default, deserialize_with = "super::nan_as_none")]
    pub ci_low: Option<f64>,
    /// Upper Fisher-z confidence limit; `None` when n = 3.
    #[serde(default, deserialize_with = "super::nan_as_none")]
    pub ci_high: Option<f64>,
    /// Number of (x, y) pairs.
    pub n: usize,
    /// Degrees of freedom, n − 2.
    pub df: f64,
    /// t = r·√(df / (1 − r²)); ±∞ when |r| = 1.
    pub t: f64,
}

/// Spearman's rank correlation with its large-sample t test.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Spearman {
    /// ρ: Pearson's r of the average ranks of x and of y.
    pub rho: f64,
    /// Two-sided p from `t` on `df` degrees of freedom (0 when |ρ| = 1).
    pub p: f64,
    /// Number of (x, y) pairs.
    pub n: usize,
    /// t = ρ·√(df / (1 − ρ²)); ±∞ when |ρ| = 1.
    pub t: f64,
    /// Degrees of freedom, n − 2.
    pub df: f64,
}

/// Which coefficient a [`correlation_matrix`] holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CorrMethod {
    /// Pearson's r, p as in [`pearson`].
    #[default]
    Pearson,
    /// Spearman's ρ, p as in [`spearman`].
    Spearman,
}

/// Pairwise correlations of several variables observed on the same n cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrelationMatrix {
    /// The coefficient used.
    pub method: CorrMethod,
    /// Symmetric matrix of coefficients, `r[i][j]` between variables i and j; diagonal 1.
    pub r: Vec<Vec<f64>>,
    /// Symmetric matrix of two-sided p-values (unadjusted for multiplicity); diagonal 0.
    pub p: Vec<Vec<f64>>,
    /// Number of cases (every variable has this length).
    pub n: usize,
}

/// Mean of `xs · s` with one refinement step: x̄ + Σ(xᵢ − x̄)/n, which removes most
/// of the rounding error of the naive sum.
fn scaled_mean(xs: &[f64], s: f64) -> f64 {
    let n = xs.len() as f64;
    let m = xs.iter().map(|x| x * s).sum::<f64>() / n;
    m + xs.iter().map(|x| x * s - m).sum::<f64>() / n
}

/// Centred sums (Sxx, Syy, Sxy) in two passes, of x and y each multiplied by the
/// power of two that brings its largest |value| to [0.5, 1) ([`unit_scale`]: exact, and
/// r does not depend on either variable's units), so that no sum over- or underflows.
fn centred_sums(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let (sx, sy) = (unit_scale(x), unit_scale(y));
    let (mx, my) = (scaled_mean(x, sx), scaled_mean(y, sy));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a * sx - mx, b * sy - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    (sxx, syy, sxy)
}

fn is_constant(xs: &[f64]) -> bool {
    xs.iter().all(|&v| v == xs[0])
}

/// Checks shared by the bivariate coefficients: equal lengths, finite values, n ≥ 3,
/// neither variable constant.
fn check_pair(x: &[f64], y: &[f64], what: &str) -> StatsResult<()> {
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch { what: what.to_string(), a: x.len(), b: y.len() });
    }
    check_finite(x, &format!("{what}: x"))?;
    check_finite(y, &format!("{what}: y"))?;
    check_len(x, 3, what)?;
    if is_constant(x) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: x") });
    }
    if is_constant(y) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: y") });
    }
    Ok(())
}

/// One variable's scaled deviations from its mean and their sum of squares,
/// as [`centred_sums`] computes them (the same operations in the same
/// order), for a matrix that pairs every variable with every other.
struct Centred {
    dev: Vec<f64>,
    ss: f64,
}

impl Centred {
    fn new(x: &[f64]) -> Centred {
        let s = unit_scale(x);
        let m = scaled_mean(x, s);
        let dev: Vec<f64> = x.iter().map(|a| a * s - m).collect();
        let mut ss = 0.0;
        for d in &dev {
            ss += d * d;
        }
        Centred { dev, ss }
    }

    /// (Sxx, Syy, Sxy) of the pair, equal bit for bit to
    /// [`centred_sums`] of the two variables.
    fn sums(&self, other: &Centred) -> (f64, f64, f64) {
        let mut sxy = 0.0;
        for (dx, dy) in self.dev.iter().zip(&other.dev) {
            sxy += dx * dy;
        }
        (self.ss, other.ss, sxy)
    }
}

/// r, t and two-sided p for two validated, non-constant samples of length n ≥ 3.
fn r_t_p(x: &[f64], y: &[f64], what: &str) -> StatsResult<(f64, f64, f64)> {
    r_t_p_of(centred_sums(x, y), x.len(), what)
}

/// r, t and two-sided p from the centred sums of a pair of n values.
fn r_t_p_of((sxx, syy, sxy): (f64, f64, f64), n: usize, what: &str) -> StatsResult<(f64, f64, f64)> {
    if sxx == 0.0 || syy == 0.0 {
        // Non-constant data whose deviations all underflow: nothing meaningful to report.
        return Err(StatsError::ZeroVariance { what: what.to_string() });
    }
    // √(Sxx·Syy) is exact more often than √Sxx·√Syy (e.g. an exact line gives |r| = 1);
    // the product of roots is the fallback when Sxx·Syy would overflow or underflow.
    let prod = sxx * syy;
    let denom = if prod.is_finite() && prod > 0.0 { prod.sqrt() } else { sxx.sqrt() * syy.sqrt() };
    let r = (sxy / denom).clamp(-1.0, 1.0);
    let df = (n - 2) as f64;
    let one_minus_r2 = (1.0 - r) * (1.0 + r);
    if one_minus_r2 == 0.0 {
        return Ok((r, r.signum() * f64::INFINITY, 0.0));
    }
    let t = r * (df / one_minus_r2).sqrt();
    let p = (2.0 * t_sf(t.abs(), df)?).min(1.0);
    Ok((r, t, p))
}

fn check_conf(conf_level: f64) -> StatsResult<()> {
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf_level}")));
    }
    Ok(())
}

/// Pearson's r between `x` and `y` with the t test of ρ = 0 and a `conf_level`
/// Fisher-z confidence interval, as R's `cor.test(x, y, method = "pearson")`.
///
/// - r = Sxy / √(Sxx·Syy) (centred sums, two passes);
/// - t = r·√(df / (1 − r²)), df = n − 2, p = 2·P(T_df > |t|);
/// - CI = tanh(atanh r ∓ z_{(1+c)/2} / √(n − 3)).
///
/// Edge cases: at n = 3 the test is available but the interval is not (n − 3 = 0),
/// so `ci_low`/`ci_high` are `None`, as R's `cor.test` returns no `conf.int` then.
/// When |r| = 1 (an exact linear relation), t = ±∞, p = 0 and the interval is [r, r].
///
/// Errors: `LengthMismatch`, `NonFinite`, `TooFewObservations` (n < 3),
/// `ZeroVariance` (x or y constant), `InvalidArgument` (conf_level outside (0, 1)).
///
/// # Example
/// ```
/// use study::stats::correlation::pearson;
/// // R: cor.test(c(1, 2, 3, 4, 5), c(2, 1, 4, 3, 5)): r = 0.8, t(3) = 2.3094, p = .1041
/// let r = pearson(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 1.0, 4.0, 3.0, 5.0], 0.95).unwrap();
/// assert!((r.r - 0.8).abs() < 1e-12);
/// assert!((r.t - 2.309_401_076_8).abs() < 1e-9);
/// assert!((r.p - 0.104_088_038_7).abs() < 1e-9);
/// ```
pub fn pearson(x: &[f64], y: &[f64], conf_level: f64) -> StatsResult<Pearson> {
    check_pair(x, y, "pearson")?;
    check_conf(conf_level)?;
    let n = x.len();
    let (r, t, p) = r_t_p(x, y, "pearson")?;
    let (ci_low, ci_high) = if n < 4 {
        (None, None)
    } else if r.abs() == 1.0 {
        (Some(r), Some(r))
    } else {
        let h = normal_quantile((1.0 + conf_level) / 2.0)? / ((n - 3) as f64).sqrt();
        let z = r.atanh();
        (Some((z - h).tanh()), Some((z + h).tanh()))
    };
    Ok(Pearson { r, p, ci_low, ci_high, n, df: (n - 2) as f64, t })
}

/// Spearman's ρ between `x` and `y`: Pearson's r of their average ranks (ties share
/// the mean rank), with p from the t approximation t = ρ·√((n − 2)/(1 − ρ²)) on n − 2
/// degrees of freedom, exactly as SciPy's `scipy.stats.spearmanr`.
///
/// ρ equals R's `cor(x, y, method = "spearman")`; R's `cor.test` p differs for small
/// samples without ties because it uses the exact null distribution (AS 89) instead.
/// When |ρ| = 1, t = ±∞ and p = 0.
///
/// Errors: `LengthMismatch`, `NonFinite`, `TooFewObservations` (n < 3),
/// `ZeroVariance` (x or y constant).
pub fn spearman(x: &[f64], y: &[f64]) -> StatsResult<Spearman> {
    check_pair(x, y, "spearman")?;
    let rx = average_ranks(x)?;
    let ry = average_ranks(y)?;
    let (rho, t, p) = r_t_p(&rx, &ry, "spearman")?;
    let n = x.len();
    Ok(Spearman { rho, p, n, t, df: (n - 2) as f64 })
}

/// All pairwise correlations of `vars` (each slice one variable, all of the same
/// length n ≥ 3), with each pair's two-sided p as [`pearson`] or [`spearman`] computes
/// it. The diagonal holds r = 1, p = 0. No multiplicity adjustment is applied.
///
/// Reference: R `cor(cbind(...), method = ...)` for the coefficients.
///
/// Errors: `TooFewGroups` (fewer than 2 variables), `LengthMismatch`, `NonFinite`,
/// `TooFewObservations` (n < 3), `ZeroVariance` (a constant variable).
pub fn correlation_matrix(vars: &[&[f64]], method: CorrMethod) -> StatsResult<CorrelationMatrix> {
    let what = "correlation_matrix";
    if vars.len() < 2 {
        return Err(StatsError::TooFewGroups { what: what.to_string(), needed: 2, got: vars.len() });
    }
    let n = vars[0].len();
    for (j, v) in vars.iter().enumerate() {
        if v.len() != n {
            return Err(StatsError::LengthMismatch { what: format!("{what}: variable {j}"), a: n, b: v.len() });
        }
        check_finite(v, &format!("{what}: variable {j}"))?;
        check_len(v, 3, what)?;
        if is_constant(v) {
            return Err(StatsError::ZeroVariance { what: format!("{what}: variable {j}") });
        }
    }
    let data: Vec<Vec<f64>> = match method {
        CorrMethod::Pearson => vars.iter().map(|v| v.to_vec()).collect(),
        CorrMethod::Spearman => vars.iter().map(|v| average_ranks(v)).collect::<StatsResult<_>>()?,
    };
    let k = vars.len();
    // each variable centred once: the pairs' sums are those of `r_t_p`
    let centred: Vec<Centred> = data.iter().map(|v| Centred::new(v)).collect();
    let mut r = vec![vec![1.0; k]; k];
    let mut p = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in (i + 1)..k {
            let (rij, _, pij) = r_t_p_of(centred[i].sums(&centred[j]), n, what)?;
            r[i][j] = rij;
            r[j][i] = rij;
            p[i][j] = pij;
            p[j][i] = pij;
        }
    }
    Ok(CorrelationMatrix { method, r, p, n })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_matrix_gives_every_pair_bit_for_bit() {
        // units far apart, negative values, a near-constant variable
        let vars: Vec<Vec<f64>> = vec![
            vec![1e-300, 3e-300, 2e-300, 7e-300, 5e-300, 4e-300],
            vec![1.0e12, 1.0e12 + 3.0, 1.0e12 - 2.0, 1.0e12 + 7.5, 1.0e12 + 0.25, 1.0e12 - 1.0],
            vec![-0.3, 0.1, 0.7, -1.9, 0.2, 0.4],
            vec![0.1 + 0.2, 0.3, 0.3, 0.30000000000000004, 0.3, 0.2999999999999999],
        ];
        let refs: Vec<&[f64]> = vars.iter().map(Vec::as_slice).collect();
        let m = correlation_matrix(&refs, CorrMethod::Pearson).unwrap();
        for i in 0..vars.len() {
            for j in i + 1..vars.len() {
                let (r, _, p) = r_t_p(&vars[i], &vars[j], "pair").unwrap();
                assert_eq!((m.r[i][j].to_bits(), m.p[i][j].to_bits()), (r.to_bits(), p.to_bits()), "{i},{j}");
            }
        }
    }

    #[test]
    fn n3_has_no_interval() {
        let res = pearson(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0], 0.95).unwrap();
        assert_eq!(res.ci_low, None);
        assert_eq!(res.ci_high, None);
        assert!((res.r - 0.5).abs() < 1e-15);
    }

    #[test]
    fn perfect_line() {
        let res = pearson(&[1.0, 2.0, 3.0, 4.0], &[-2.0, -4.0, -6.0, -8.0], 0.95).unwrap();
        assert_eq!(res.r, -1.0);
        assert_eq!(res.p, 0.0);
        assert_eq!(res.t, f64::NEG_INFINITY);
        assert_eq!((res.ci_low, res.ci_high), (Some(-1.0), Some(-1.0)));
    }

    #[test]
    fn errors() {
        assert!(matches!(pearson(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0], 0.95), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(pearson(&[1.0, 2.0], &[1.0, 2.0], 0.95), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(pearson(&[1.0, 2.0, 3.0], &[1.0, 2.0], 0.95), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(pearson(&[1.0, 2.0, 3.0], &[1.0, 2.0, 4.0], 1.0), Err(StatsError::InvalidArgument(_))));
        assert!(matches!(spearman(&[1.0, f64::NAN, 3.0], &[1.0, 2.0, 3.0]), Err(StatsError::NonFinite { .. })));
        assert!(matches!(
            correlation_matrix(&[&[1.0, 2.0, 3.0]], CorrMethod::Pearson),
            Err(StatsError::TooFewGroups { .. })
        ));
    }
}
