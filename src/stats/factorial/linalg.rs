//! The small dense linear algebra of the factorial kernels: a Cholesky factor
//! and triangular solves for symmetric positive definite matrices of the size of
//! an effect's degrees of freedom.

use crate::stats::{StatsError, StatsResult};

/// The lower Cholesky factor L (row-major d × d, upper triangle zero) of the
/// symmetric positive definite `a` (row-major, only its lower triangle read):
/// A = L Lᵀ (Golub & Van Loan 2013, *Matrix Computations*, 4th ed., Algorithm 4.2.1).
///
/// # Errors
/// [`StatsError::InvalidArgument`] when a pivot is not positive (A not positive
/// definite to working precision); `what` names the matrix.
pub(crate) fn cholesky(a: &[f64], d: usize, what: &str) -> StatsResult<Vec<f64>> {
    let mut l = vec![0.0; d * d];
    for j in 0..d {
        let mut s = a[j * d + j];
        for k in 0..j {
            s -= l[j * d + k] * l[j * d + k];
        }
        if s.is_nan() || s <= 0.0 {
            return Err(StatsError::InvalidArgument(format!("{what}: matrix is not positive definite")));
        }
        let r = s.sqrt();
        l[j * d + j] = r;
        for i in (j + 1)..d {
            let mut v = a[i * d + j];
            for k in 0..j {
                v -= l[i * d + k] * l[j * d + k];
            }
            l[i * d + j] = v / r;
        }
    }
    Ok(l)
}

/// Solves L x = b in place (L lower triangular d × d from [`cholesky`]).
pub(crate) fn forward_solve(l: &[f64], d: usize, b: &mut [f64]) {
    for i in 0..d {
        let mut v = b[i];
        for k in 0..i {
            v -= l[i * d + k] * b[k];
        }
        b[i] = v / l[i * d + i];
    }
}

/// Solves Lᵀ x = b in place (L lower triangular d × d from [`cholesky`]).
pub(crate) fn backward_solve(l: &[f64], d: usize, b: &mut [f64]) {
    for i in (0..d).rev() {
        let mut v = b[i];
        for k in (i + 1)..d {
            v -= l[k * d + i] * b[k];
        }
        b[i] = v / l[i * d + i];
    }
}

/// The quadratic form bᵀ A⁻¹ b = ‖L⁻¹ b‖² with A = L Lᵀ (`b` is overwritten).
pub(crate) fn inverse_quadratic_form(l: &[f64], d: usize, b: &mut [f64]) -> f64 {
    forward_solve(l, d, b);
    b.iter().map(|x| x * x).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_system() {
        let a = [4.0, 2.0, 0.4, 2.0, 3.0, 0.5, 0.4, 0.5, 2.0];
        let l = cholesky(&a, 3, "a").unwrap();
        let mut x = [1.0, 2.0, 3.0];
        forward_solve(&l, 3, &mut x);
        backward_solve(&l, 3, &mut x);
        for i in 0..3 {
            let ax: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((ax - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
        }
        let mut b = [1.0, 2.0, 3.0];
        let q = inverse_quadratic_form(&l, 3, &mut b);
        let want: f64 = x.iter().zip([1.0, 2.0, 3.0]).map(|(x, b)| x * b).sum();
        assert!((q - want).abs() < 1e-14);
        assert!(cholesky(&[1.0, 1.0, 1.0, 1.0], 2, "s").is_err());
    }
}
