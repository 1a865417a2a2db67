//! Internal-consistency reliability of a multi-item scale: Cronbach's α (raw and
//! standardised) with Feldt's confidence interval, α if an item is deleted and the
//! corrected item–total correlations; and reverse keying of Likert items.
//!
//! Items are passed as one slice per item, each holding one score per participant
//! (complete cases only: drop or impute missing answers beforehand).

use super::descriptive::mean_unchecked as mean;
use super::distributions::f_quantile;
use super::{check_finite, scaled, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// Cronbach's α of a set of items; see [`cronbach_alpha`].
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct CronbachAlpha {
    /// Raw α = k/(k − 1)·(1 − Σ s²ᵢ / s²_total) from the item covariance matrix
    /// (R `psych::alpha` `raw_alpha`, pingouin `cronbach_alpha`).
    pub alpha: f64,
    /// Standardised α = k·r̄ / (1 + (k − 1)·r̄), r̄ the mean inter-item correlation
    /// (R `psych::alpha` `std.alpha`).
    pub alpha_std: f64,
    /// Number of items.
    pub k: usize,
    /// Number of participants.
    pub n: usize,
    /// Lower Feldt confidence limit, 1 − (1 − α)·F_{(1+c)/2}(n − 1, (n − 1)(k − 1)).
    pub ci_low: f64,
    /// Upper Feldt confidence limit, 1 − (1 − α)·F_{(1−c)/2}(n − 1, (n − 1)(k − 1)).
    pub ci_high: f64,
    /// Raw α of the remaining k − 1 items when each item is left out, in item order
    /// (R `psych::alpha` `alpha.drop$raw_alpha`). Empty when k = 2, since α of a
    /// single item is undefined.
    pub alpha_if_deleted: Vec<f64>,
    /// Corrected item–total correlation: each item's correlation with the sum of the
    /// other items, in item order (R `psych::alpha` `item.stats$r.drop`).
    pub item_total_corrected: Vec<f64>,
}

/// Checks the item slices of a scale: at least `min_items` items (else `TooFewGroups`),
/// all of one length (`LengthMismatch`), finite (`NonFinite`), with at least `min_n`
/// participants (`TooFewObservations`), in that order; returns the number of
/// participants n.
pub(crate) fn check_items(items: &[&[f64]], min_items: usize, min_n: usize, what: &str) -> StatsResult<usize> {
    let k = items.len();
    if k < min_items {
        return Err(StatsError::TooFewGroups { what: what.to_string(), needed: min_items, got: k });
    }
    let n = items[0].len();
    for (i, item) in items.iter().enumerate() {
        if item.len() != n {
            return Err(StatsError::LengthMismatch { what: format!("{what}: item {i}"), a: n, b: item.len() });
        }
        check_finite(item, &format!("{what}: item {i}"))?;
    }
    if n < min_n {
        return Err(StatsError::TooFewObservations { what: what.to_string(), needed: min_n, got: n });
    }
    Ok(n)
}

/// Raw α of the items whose indices are `keep`, from the covariance matrix `c`.
fn alpha_of(c: &[Vec<f64>], keep: &[usize]) -> f64 {
    let k = keep.len() as f64;
    let trace: f64 = keep.iter().map(|&i| c[i][i]).sum();
    let total: f64 = keep.iter().map(|&i| keep.iter().map(|&j| c[i][j]).sum::<f64>()).sum();
    k / (k - 1.0) * (1.0 - trace / total)
}

/// Cronbach's α of `items` (k ≥ 2 slices, one per item, each with the n ≥ 2 scores of
/// the same participants in the same order), with a `conf_level` confidence interval.
///
/// - α = k/(k − 1)·(1 − tr C / ΣC), C the k × k item covariance matrix
///   (Cronbach, 1951, Psychometrika 16, 297–334);
/// - standardised α = k·r̄ / (1 + (k − 1)·r̄), r̄ the mean off-diagonal correlation;
/// - CI after Feldt, Woodruff & Salih (1987, Appl. Psychol. Meas. 11, 93–103):
///   [1 − (1 − α)·F_{(1+c)/2}, 1 − (1 − α)·F_{(1−c)/2}] with F quantiles on
///   (n − 1, (n − 1)(k − 1)) degrees of freedom. This is the interval of pingouin's
///   `cronbach_alpha` (which rounds it to 3 decimals; the limits here are unrounded).
///   `psych::alpha`'s `feldt` interval is computed differently and is not matched;
/// - α if deleted: raw α of C with item i's row and column removed (needs k ≥ 3;
///   empty for k = 2);
/// - corrected item–total correlation of item i:
///   (Σⱼ Cᵢⱼ − Cᵢᵢ) / √(Cᵢᵢ·ΣC₋ᵢ), C₋ᵢ the matrix without item i (psych's `r.drop`).
///
/// No item is reverse-keyed automatically: apply [`reverse_key`] first. Negative α
/// (items negatively correlated on average) is returned as computed.
///
/// Errors: `TooFewGroups` (k < 2), `LengthMismatch`, `NonFinite`, `TooFewObservations`
/// (n < 2), `ZeroVariance` when an item is constant (its correlations are undefined)
/// or the sum of all items, or of all items but one, is constant;
/// `InvalidArgument` (conf_level outside (0, 1)).
///
/// ```
/// use study::stats::reliability::cronbach_alpha;
/// // R: k / (k − 1) · (1 − Σ var(item) / var(Σ items)) = 0.897435897435897
/// let a = [3.0, 4.0, 3.0, 5.0, 2.0, 4.0, 3.0];
/// let b = [2.0, 4.0, 4.0, 5.0, 1.0, 4.0, 3.0];
/// let c = [3.0, 5.0, 3.0, 4.0, 2.0, 5.0, 2.0];
/// let r = cronbach_alpha(&[&a, &b, &c], 0.95).unwrap();
/// assert!((r.alpha - 0.897_435_897_435_897).abs() < 1e-12);
/// assert!(r.ci_low < r.alpha && r.alpha < r.ci_high);
/// ```
pub fn cronbach_alpha(items: &[&[f64]], conf_level: f64) -> StatsResult<CronbachAlpha> {
    let what = "cronbach_alpha";
    let k = items.len();
    let n = check_items(items, 2, 2, what)?;
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf_level}")));
    }
    for (i, item) in items.iter().enumerate() {
        if item.iter().all(|&v| v == item[0]) {
            return Err(StatsError::ZeroVariance { what: format!("{what}: item {i}") });
        }
    }

    // Covariance matrix from centred scores (two passes), of the items multiplied by
    // one power of two (exact, see `unit_scale`; α is scale-free) so that no
    // cross-product over- or underflows.
    let sc = unit_scale(items.iter().flat_map(|i| i.iter()));
    let items: Vec<Vec<f64>> = items.iter().map(|i| scaled(i, sc)).collect();
    let centred: Vec<Vec<f64>> = items
        .iter()
        .map(|item| {
            let m = mean(item);
            item.iter().map(|v| v - m).collect()
        })
        .collect();
    let mut c = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in i..k {
            let s: f64 = centred[i].iter().zip(&centred[j]).map(|(a, b)| a * b).sum::<f64>() / (n - 1) as f64;
            c[i][j] = s;
            c[j][i] = s;
        }
    }
    if let Some(i) = (0..k).find(|&i| c[i][i] <= 0.0) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: item {i}") });
    }
    let all: Vec<usize> = (0..k).collect();
    let total_var: f64 = c.iter().flatten().sum();
    if total_var <= 0.0 {
        return Err(StatsError::ZeroVariance { what: format!("{what}: total score") });
    }
    let alpha = alpha_of(&c, &all);

    // Standardised alpha from the mean off-diagonal correlation.
    let mut r_sum = 0.0;
    for i in 0..k {
        for j in (i + 1)..k {
            r_sum += c[i][j] / (c[i][i].sqrt() * c[j][j].sqrt());
        }
    }
    let r_bar = r_sum / (k * (k - 1) / 2) as f64;
    let kf = k as f64;
    let alpha_std = kf * r_bar / (1.0 + (kf - 1.0) * r_bar);

    // Leave-one-out statistics.
    let mut alpha_if_deleted = Vec::with_capacity(if k > 2 { k } else { 0 });
    let mut item_total_corrected = Vec::with_capacity(k);
    for i in 0..k {
        let rest: Vec<usize> = (0..k).filter(|&j| j != i).collect();
        let v_rest: f64 = rest.iter().map(|&a| rest.iter().map(|&b| c[a][b]).sum::<f64>()).sum();
        if v_rest <= 0.0 {
            return Err(StatsError::ZeroVariance { what: format!("{what}: total score without item {i}") });
        }
        let cov_rest: f64 = rest.iter().map(|&j| c[i][j]).sum();
        item_total_corrected.push(cov_rest / (c[i][i].sqrt() * v_rest.sqrt()));
        if k > 2 {
            alpha_if_deleted.push(alpha_of(&c, &rest));
        }
    }

    let df1 = (n - 1) as f64;
    let df2 = df1 * (kf - 1.0);
    let ci_low = 1.0 - (1.0 - alpha) * f_quantile((1.0 + conf_level) / 2.0, df1, df2)?;
    let ci_high = 1.0 - (1.0 - alpha) * f_quantile((1.0 - conf_level) / 2.0, df1, df2)?;

    Ok(CronbachAlpha { alpha, alpha_std, k, n, ci_low, ci_high, alpha_if_deleted, item_total_corrected })
}

/// Reverse-keys item scores on a `min`–`max` scale: x ↦ min + max − x (so on a 1–5
/// Likert item 1 ↔ 5, 2 ↔ 4, 3 stays 3). Values outside [min, max] are mapped by the
/// same formula, not checked.
pub fn reverse_key(values: &[f64], min: f64, max: f64) -> Vec<f64> {
    values.iter().map(|&x| min + max - x).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reverse_key_likert() {
        assert_eq!(reverse_key(&[1.0, 2.0, 3.0, 5.0], 1.0, 5.0), vec![5.0, 4.0, 3.0, 1.0]);
        assert_eq!(reverse_key(&[1.0, 7.0], 1.0, 7.0), vec![7.0, 1.0]);
    }

    #[test]
    fn two_items_have_no_alpha_if_deleted() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let b = [2.0, 1.0, 4.0, 3.0, 5.0];
        let res = cronbach_alpha(&[&a, &b], 0.95).unwrap();
        assert!(res.alpha_if_deleted.is_empty());
        // With two items r.drop is the inter-item correlation, here 0.8.
        assert!((res.item_total_corrected[0] - 0.8).abs() < 1e-14);
        assert!((res.item_total_corrected[1] - 0.8).abs() < 1e-14);
    }

    #[test]
    fn errors() {
        let a = [1.0, 2.0, 3.0];
        let z = [2.0, 2.0, 2.0];
        assert!(matches!(cronbach_alpha(&[&a], 0.95), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(cronbach_alpha(&[&a, &z], 0.95), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(cronbach_alpha(&[&a, &[1.0, 2.0]], 0.95), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(cronbach_alpha(&[&[1.0], &[2.0]], 0.95), Err(StatsError::TooFewObservations { .. })));
        let neg = reverse_key(&a, 1.0, 3.0);
        assert!(matches!(cronbach_alpha(&[&a, &neg], 0.95), Err(StatsError::ZeroVariance { .. })));
        assert!(matches!(cronbach_alpha(&[&a, &[1.0, 3.0, 2.0]], 1.5), Err(StatsError::InvalidArgument(_))));
    }
}
