//! Per-group means and residual cross-products of subject scores, the two
//! sums every factorial kernel starts from.

/// Means per group of the n × m scores `z` (row-major, one row per subject; `groups[s]`
/// the group of subject s, `counts` the group sizes, all > 0), g × m row-major; two-pass:
/// m = Σ z / n_c, then m += Σ (z − m) / n_c (Chan, Golub & LeVeque 1983).
pub(crate) fn group_means(z: &[f64], m: usize, groups: &[usize], counts: &[usize]) -> Vec<f64> {
    let g = counts.len();
    let mut means = vec![0.0; g * m];
    for (row, &cell) in z.chunks_exact(m).zip(groups) {
        means[cell * m..(cell + 1) * m].iter_mut().zip(row).for_each(|(s, x)| *s += x);
    }
    for (cell, &count) in counts.iter().enumerate() {
        means[cell * m..(cell + 1) * m].iter_mut().for_each(|x| *x /= count as f64);
    }
    let mut correction = vec![0.0; g * m];
    for (row, &cell) in z.chunks_exact(m).zip(groups) {
        for a in 0..m {
            correction[cell * m + a] += row[a] - means[cell * m + a];
        }
    }
    for (cell, &count) in counts.iter().enumerate() {
        for a in 0..m {
            means[cell * m + a] += correction[cell * m + a] / count as f64;
        }
    }
    means
}

/// The residual SSCP Σ_s (z_s − z̄_{g(s)})(z_s − z̄_{g(s)})ᵀ (m × m, symmetric, row-major)
/// of the scores `z` around their group means `means` (from [`group_means`]).
pub(crate) fn residual_sscp(z: &[f64], m: usize, groups: &[usize], means: &[f64]) -> Vec<f64> {
    let mut sscp = vec![0.0; m * m];
    let mut r = vec![0.0; m];
    for (row, &cell) in z.chunks_exact(m).zip(groups) {
        for a in 0..m {
            r[a] = row[a] - means[cell * m + a];
        }
        for a in 0..m {
            for b in a..m {
                sscp[a * m + b] += r[a] * r[b];
            }
        }
    }
    for a in 0..m {
        for b in 0..a {
            sscp[a * m + b] = sscp[b * m + a];
        }
    }
    sscp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_and_sscp_of_two_groups() {
        // Two scores per subject; subjects 0, 2 in group 0, subject 1 in group 1.
        let z = [1.0, 2.0, 10.0, 0.0, 3.0, 6.0];
        let means = group_means(&z, 2, &[0, 1, 0], &[2, 1]);
        assert_eq!(means, vec![2.0, 4.0, 10.0, 0.0]);
        // Residuals (−1, −2) and (1, 2) in group 0, none in group 1.
        assert_eq!(residual_sscp(&z, 2, &[0, 1, 0], &means), vec![2.0, 4.0, 4.0, 8.0]);
    }
}
