//! The small dense linear algebra of the factorial kernels: a Cholesky factor and
//! a triangular solve for symmetric positive definite matrices of the size of an
//! effect's degrees of freedom, and a Householder QR for cell-level least squares.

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

/// The quadratic form bᵀ A⁻¹ b = ‖L⁻¹ b‖² with A = L Lᵀ (`b` is overwritten).
pub(crate) fn inverse_quadratic_form(l: &[f64], d: usize, b: &mut [f64]) -> f64 {
    forward_solve(l, d, b);
    b.iter().map(|x| x * x).sum()
}

/// Householder QR of the `rows` × `cols` matrix `x` (row-major, overwritten) applied to
/// `y`: on return `y` holds Qᵀy, so that for every j < cols, y[j]² is the part of ‖y‖²
/// explained by column j beyond columns 0..j (the sequential sums of squares of a
/// least-squares fit; Golub & Van Loan 2013, Algorithm 5.2.1). Needs rows ≥ cols.
///
/// # Errors
/// [`StatsError::InvalidArgument`] when a column is (to 1e-10 relative) in the span of
/// the columns before it; `what` names the model.
pub(crate) fn householder_qty(x: &mut [f64], rows: usize, cols: usize, y: &mut [f64], what: &str) -> StatsResult<()> {
    for j in 0..cols {
        let original: f64 = (0..rows).map(|i| x[i * cols + j] * x[i * cols + j]).sum::<f64>().sqrt();
        let norm: f64 = (j..rows).map(|i| x[i * cols + j] * x[i * cols + j]).sum::<f64>().sqrt();
        if !(norm > 1e-10 * original) {
            return Err(StatsError::InvalidArgument(format!("{what}: the model matrix is rank deficient")));
        }
        let alpha = if x[j * cols + j] > 0.0 { -norm } else { norm };
        // v = x[j.., j] − α e_1, stored in place; H = I − 2 v vᵀ / (vᵀ v).
        x[j * cols + j] -= alpha;
        let vtv: f64 = (j..rows).map(|i| x[i * cols + j] * x[i * cols + j]).sum();
        for c in (j + 1)..cols {
            let dot: f64 = (j..rows).map(|i| x[i * cols + j] * x[i * cols + c]).sum();
            let f = 2.0 * dot / vtv;
            for i in j..rows {
                x[i * cols + c] -= f * x[i * cols + j];
            }
        }
        let dot: f64 = (j..rows).map(|i| x[i * cols + j] * y[i]).sum();
        let f = 2.0 * dot / vtv;
        for i in j..rows {
            y[i] -= f * x[i * cols + j];
        }
        x[j * cols + j] = alpha;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_system() {
        let a = [4.0, 2.0, 0.4, 2.0, 3.0, 0.5, 0.4, 0.5, 2.0];
        let l = cholesky(&a, 3, "a").unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let llt: f64 = (0..3).map(|k| l[i * 3 + k] * l[j * 3 + k]).sum();
                assert!((llt - a[i * 3 + j]).abs() < 1e-14);
            }
        }
        // bᵀ A⁻¹ b with A⁻¹ b = x solved by hand: A x = b for b = (1, 2, 3).
        let mut b = [1.0, 2.0, 3.0];
        let q = inverse_quadratic_form(&l, 3, &mut b);
        let x = [-0.15992167101827678, 0.5404699738903395, 1.3968668407310705];
        for i in 0..3 {
            let ax: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((ax - [1.0, 2.0, 3.0][i]).abs() < 1e-12, "{ax}");
        }
        let want: f64 = x.iter().zip([1.0, 2.0, 3.0]).map(|(x, b)| x * b).sum();
        assert!((q - want).abs() < 1e-12);
        assert!(cholesky(&[1.0, 1.0, 1.0, 1.0], 2, "s").is_err());
    }

    #[test]
    fn householder_gives_sequential_sums_of_squares() {
        // Columns 1 and t = 0, 1, 2, 3; y = 1, 3, 2, 6: ȳ = 3, SS_regression = 7²/5 = 9.8, SS_residual = 4.2.
        let mut x = [1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0];
        let mut y = [1.0, 3.0, 2.0, 6.0];
        householder_qty(&mut x, 4, 2, &mut y, "t").unwrap();
        assert!((y[0] * y[0] - 36.0).abs() < 1e-12);
        assert!((y[1] * y[1] - 9.8).abs() < 1e-12);
        assert!((y[2] * y[2] + y[3] * y[3] - 4.2).abs() < 1e-12);
        let mut same = [1.0, 2.0, 1.0, 2.0];
        assert!(householder_qty(&mut same, 2, 2, &mut [1.0, 2.0], "s").is_err());
    }
}
