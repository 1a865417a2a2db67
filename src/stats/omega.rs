//! McDonald's ω total of a scale from a one-factor model, as R's
//! `psych::omega(x, nfactors = 1)` computes it (McDonald 1999, Test Theory, ch. 6;
//! Revelle & Zinbarg 2009, Psychometrika 74, 145–154).
//!
//! The factor analysis is psych's default `fm = "minres"`: with R the items'
//! correlation matrix, the loadings λ minimise the off-diagonal squared residuals
//! Σ_{i<j} (r_ij − λ_i λ_j)². At the minimum λ is the leading eigenvector of R with its
//! diagonal replaced by the communalities h² = λ², scaled to the root of its
//! eigenvalue; it is found here by iterated principal axes (Harman 1976, §8.3):
//! h² ← λ² until no communality changes by more than 1e-15, with the leading
//! eigenpair by cyclic Jacobi rotations. Starting communalities are each item's
//! largest absolute correlation.
//!
//! Items whose loading is negative are reverse-keyed (their rows and columns of R
//! change sign, as `psych::omega` does by default), the overall sign making Σλ ≥ 0.
//! With V_t = Σ_ij r_ij the sum of the keyed correlation matrix and u² = 1 − λ²:
//!
//! - ω_total = (V_t − Σu²) / V_t (psych `omega.tot`);
//! - ω_h = (Σ|λ|)² / V_t (psych `omega_h`, which with one factor is the share of
//!   variance of the unit-weighted total due to the single factor).

use super::descriptive::mean_unchecked as mean;
use super::reliability::check_items;
use super::{scaled, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Iteration cap of the principal-axes loop.
const MAX_ITER: usize = 100_000;
/// Largest communality accepted: psych bounds uniquenesses below at 0.005, so a
/// solution beyond this (a Heywood case) is not psych's.
const MAX_COMMUNALITY: f64 = 0.995;

/// Result of [`omega_total`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OmegaTotal {
    /// ω_total = (V_t − Σu²) / V_t.
    pub omega_total: f64,
    /// ω_h = (Σ|λ|)² / V_t.
    pub omega_h: f64,
    /// Minres loadings on the single factor, in item order, signed as estimated (Σλ ≥ 0).
    pub loadings: Vec<f64>,
    /// Items reverse-keyed for ω (negative loading), in item order.
    pub reversed: Vec<bool>,
    /// Number of items k.
    pub k: usize,
    /// Number of participants n.
    pub n: usize,
    /// Principal-axes iterations used.
    pub iterations: usize,
}

/// McDonald's ω total (and ω_h) of `items` (k ≥ 3 slices, one per item, each with the
/// n ≥ 3 scores of the same participants in the same order), from a one-factor minres
/// model of their Pearson correlations. See the module documentation.
///
/// Errors: `TooFewGroups` (k < 3: one factor is not identified by two items),
/// `LengthMismatch`, `NonFinite`, `TooFewObservations` (n < 3), `ZeroVariance` (a
/// constant item), `InvalidArgument` when the iteration does not converge or the
/// solution is a Heywood case (a communality above 0.995, where psych's bounded
/// optimiser gives a different answer).
pub fn omega_total(items: &[&[f64]]) -> StatsResult<OmegaTotal> {
    let what = "omega_total";
    let k = items.len();
    let n = check_items(items, 3, 3, what)?;
    let r = correlations(items, what)?;

    // Iterated principal axes from h²_i = max_j |r_ij|.
    let mut h2: Vec<f64> =
        (0..k).map(|i| (0..k).filter(|&j| j != i).map(|j| r[i][j].abs()).fold(0.0, f64::max)).collect();
    let mut s = r.clone();
    let mut lambda = vec![0.0; k];
    let mut iterations = 0;
    loop {
        iterations += 1;
        for i in 0..k {
            s[i][i] = h2[i];
        }
        let (value, vector) = leading_eigenpair(&s);
        let root = value.max(0.0).sqrt();
        let sign = if vector.iter().sum::<f64>() < 0.0 { -1.0 } else { 1.0 };
        for (l, v) in lambda.iter_mut().zip(&vector) {
            *l = sign * v * root;
        }
        let change = lambda.iter().zip(&h2).map(|(l, h)| (l * l - h).abs()).fold(0.0, f64::max);
        for (h, l) in h2.iter_mut().zip(&lambda) {
            *h = l * l;
        }
        if change <= 1e-15 {
            break;
        }
        if iterations >= MAX_ITER {
            return Err(StatsError::InvalidArgument(format!(
                "{what}: the one-factor minres fit did not converge in {MAX_ITER} iterations"
            )));
        }
    }
    if let Some(i) = h2.iter().position(|&h| h > MAX_COMMUNALITY) {
        return Err(StatsError::InvalidArgument(format!(
            "{what}: Heywood case, item {i} has communality {:.4} > {MAX_COMMUNALITY} (the one-factor model is improper)",
            h2[i]
        )));
    }

    let reversed: Vec<bool> = lambda.iter().map(|&l| l < 0.0).collect();
    let key: Vec<f64> = reversed.iter().map(|&rev| if rev { -1.0 } else { 1.0 }).collect();
    let vt: f64 = (0..k).map(|i| (0..k).map(|j| key[i] * key[j] * r[i][j]).sum::<f64>()).sum();
    let uniq: f64 = h2.iter().map(|h| 1.0 - h).sum();
    let g: f64 = lambda.iter().map(|l| l.abs()).sum();
    Ok(OmegaTotal { omega_total: (vt - uniq) / vt, omega_h: g * g / vt, loadings: lambda, reversed, k, n, iterations })
}

/// Pearson correlation matrix of the items (two-pass centred sums of each item scaled
/// by its own power of two, see [`unit_scale`]; r does not depend on the units).
fn correlations(items: &[&[f64]], what: &str) -> StatsResult<Vec<Vec<f64>>> {
    let centred: Vec<Vec<f64>> = items
        .iter()
        .map(|item| {
            let v = scaled(item, unit_scale(item.iter()));
            let m = mean(&v);
            let m = m + v.iter().map(|x| x - m).sum::<f64>() / v.len() as f64;
            v.iter().map(|x| x - m).collect()
        })
        .collect();
    let k = items.len();
    let ss: Vec<f64> = centred.iter().map(|c| c.iter().map(|d| d * d).sum()).collect();
    if let Some(i) = (0..k).find(|&i| ss[i] <= 0.0 || items[i].iter().all(|&v| v == items[i][0])) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: item {i}") });
    }
    let mut r = vec![vec![1.0; k]; k];
    for i in 0..k {
        for j in (i + 1)..k {
            let sxy: f64 = centred[i].iter().zip(&centred[j]).map(|(a, b)| a * b).sum();
            let v = (sxy / (ss[i].sqrt() * ss[j].sqrt())).clamp(-1.0, 1.0);
            r[i][j] = v;
            r[j][i] = v;
        }
    }
    Ok(r)
}

/// Largest eigenvalue of the symmetric matrix `a` and its unit eigenvector, by cyclic
/// Jacobi rotations (Golub & Van Loan, Matrix Computations, §8.5) until the
/// off-diagonal mass is below 1e-30 of the total, or 100 sweeps.
fn leading_eigenpair(a: &[Vec<f64>]) -> (f64, Vec<f64>) {
    let k = a.len();
    let mut m: Vec<Vec<f64>> = a.to_vec();
    let mut v: Vec<Vec<f64>> = (0..k).map(|i| (0..k).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
    let total: f64 = m.iter().flatten().map(|x| x * x).sum();
    for _ in 0..100 {
        let off: f64 = (0..k)
            .flat_map(|i| (0..k).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum();
        if off <= 1e-30 * total {
            break;
        }
        for p in 0..k {
            for q in (p + 1)..k {
                if m[p][q] == 0.0 {
                    continue;
                }
                // Rotation that zeroes m[p][q] (the smaller root of t² + 2θt − 1 = 0).
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in m.iter_mut() {
                    let (x, y) = (row[p], row[q]);
                    row[p] = c * x - s * y;
                    row[q] = s * x + c * y;
                }
                let (upper, lower) = m.split_at_mut(q);
                for (x, y) in upper[p].iter_mut().zip(lower[0].iter_mut()) {
                    let (a, b) = (*x, *y);
                    *x = c * a - s * b;
                    *y = s * a + c * b;
                }
                for row in v.iter_mut() {
                    let (x, y) = (row[p], row[q]);
                    row[p] = c * x - s * y;
                    row[q] = s * x + c * y;
                }
            }
        }
    }
    let top = (0..k).fold(0, |best, i| if m[i][i] > m[best][best] { i } else { best });
    (m[top][top], v.iter().map(|row| row[top]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_finds_the_leading_eigenpair() {
        let a = vec![vec![2.0, 1.0, 0.0], vec![1.0, 2.0, 1.0], vec![0.0, 1.0, 2.0]];
        let (value, vector) = leading_eigenpair(&a);
        assert!((value - (2.0 + 2f64.sqrt())).abs() < 1e-14);
        let expected = [0.5, 0.5 * 2f64.sqrt(), 0.5];
        let sign = vector[1].signum();
        for (v, e) in vector.iter().zip(expected) {
            assert!((sign * v - e).abs() < 1e-14);
        }
    }

    #[test]
    fn heywood_case_is_an_error() {
        // Two items almost identical: the unbounded fit puts a communality above 0.995.
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let b = [1.0, 2.0, 3.0, 4.0, 5.0, 6.1];
        let c = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0];
        assert!(matches!(omega_total(&[&a, &b, &c]), Err(StatsError::InvalidArgument(_))));
    }

    #[test]
    fn errors() {
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [2.0, 1.0, 4.0, 3.0];
        let c = [1.0, 3.0, 2.0, 4.0];
        assert!(matches!(omega_total(&[&a, &b]), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(omega_total(&[&a, &b, &c[..3]]), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(omega_total(&[&a[..2], &b[..2], &c[..2]]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(omega_total(&[&a, &b, &[1.0; 4]]), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(omega_total(&[&a, &b, &[1.0, f64::NAN, 2.0, 3.0]]), Err(StatsError::NonFinite { .. })));
    }
}
