//! Ranking of a sample with ties given their average ("mid") rank.
//!
//! This is the ranking behind Spearman's ρ and the rank-based tests: R's
//! `rank(x, ties.method = "average")`, SciPy's `scipy.stats.rankdata(x, method = "average")`.

use super::{check_finite, StatsResult};

/// Ranks `xs` from 1 (smallest) to n (largest); a run of `m` tied values occupying
/// positions `j+1, …, j+m` of the sorted sample each get the mean rank `j + (m + 1)/2`.
///
/// The ranks sum to n(n + 1)/2 whatever the ties. An empty input gives an empty vector.
/// Errors: `NonFinite` if any value is NaN or infinite (there is no order to rank them by).
///
/// Reference: R `rank(x, ties.method = "average")`.
pub fn average_ranks(xs: &[f64]) -> StatsResult<Vec<f64>> {
    check_finite(xs, "average_ranks")?;
    let n = xs.len();
    let mut order: Vec<usize> = (0..n).collect();
    // All values are finite (checked above), so `partial_cmp` always returns `Some`;
    // `-0.0` and `0.0` compare equal and therefore tie, as they do in R.
    order.sort_by(|&a, &b| xs[a].partial_cmp(&xs[b]).unwrap_or(std::cmp::Ordering::Equal));
    let mut ranks = vec![0.0; n];
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && xs[order[end]] == xs[order[start]] {
            end += 1;
        }
        // Positions start..end (0-based) hold ranks start+1 ..= end; their mean:
        let mid = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = mid;
        }
        start = end;
    }
    Ok(ranks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_get_the_mean_rank() {
        // R: rank(c(3, 1, 4, 1, 5, 9, 2, 6, 5)) = 4 1.5 5 1.5 6.5 9 3 8 6.5
        let r = average_ranks(&[3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0, 5.0]).unwrap();
        assert_eq!(r, vec![4.0, 1.5, 5.0, 1.5, 6.5, 9.0, 3.0, 8.0, 6.5]);
    }

    #[test]
    fn all_tied_and_empty() {
        assert_eq!(average_ranks(&[2.0, 2.0, 2.0]).unwrap(), vec![2.0, 2.0, 2.0]);
        assert!(average_ranks(&[]).unwrap().is_empty());
        assert_eq!(average_ranks(&[-0.0, 0.0]).unwrap(), vec![1.5, 1.5]);
    }

    #[test]
    fn rejects_nan() {
        assert!(average_ranks(&[1.0, f64::NAN]).is_err());
    }
}
