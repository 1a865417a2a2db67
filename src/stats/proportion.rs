//! Intervals of a binomial proportion.

use super::distributions::normal_quantile;
use super::{StatsError, StatsResult};

/// The Wilson score interval of a binomial proportion with `successes` of
/// `trials` at confidence `conf` (Wilson 1927, "Probable inference, the law
/// of succession, and statistical inference", JASA 22, 209–212; R
/// `prop.test(x, n, correct = FALSE)$conf.int`): with p̂ = x/n and
/// z = Φ⁻¹((1 + conf)/2),
///
/// (p̂ + z²/2n ∓ z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n),
///
/// clamped to [0, 1]. `trials = 0` gives [0, 1].
///
/// Errors: `conf` outside (0, 1), `successes > trials`.
pub fn wilson_interval(successes: u64, trials: u64, conf: f64) -> StatsResult<(f64, f64)> {
    if successes > trials {
        return Err(StatsError::InvalidArgument(format!("{successes} successes out of {trials} trials")));
    }
    if !(conf > 0.0 && conf < 1.0) {
        return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf}")));
    }
    if trials == 0 {
        return Ok((0.0, 1.0));
    }
    let z = normal_quantile(0.5 + conf / 2.0)?;
    let m = trials as f64;
    let p = successes as f64 / m;
    let z2 = z * z;
    let denom = 1.0 + z2 / m;
    let centre = (p + z2 / (2.0 * m)) / denom;
    let half = z / denom * (p * (1.0 - p) / m + z2 / (4.0 * m * m)).sqrt();
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes == trials { 1.0 } else { (centre + half).min(1.0) };
    Ok((low, high))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::excessive_precision)] // R's 17-digit output, as printed
    fn wilson_matches_r_prop_test() {
        // R: prop.test(x, n, correct = FALSE)$conf.int
        let reference = [
            (0, 10, 0.0, 0.27753279986288915),
            (3, 10, 0.10779126740630104, 0.60322185253885452),
            (10, 10, 0.72246720013711085, 1.0),
            (812, 1000, 0.78660681258878218, 0.83500529011623159),
            (50, 1000, 0.038130262392748818, 0.065313820244250809),
        ];
        for (x, n, lo, hi) in reference {
            let (l, h) = wilson_interval(x, n, 0.95).expect("valid");
            assert!((l - lo).abs() < 1e-12, "{x}/{n}: {l} vs {lo}");
            assert!((h - hi).abs() < 1e-12, "{x}/{n}: {h} vs {hi}");
        }
        assert!(wilson_interval(3, 2, 0.95).is_err());
        assert_eq!(wilson_interval(0, 0, 0.95).ok(), Some((0.0, 1.0)));
    }

    #[test]
    fn wilson_matches_statsmodels() {
        // statsmodels proportion_confint(x, n, method="wilson"), = R prop.test(correct = FALSE)
        for (x, n, lo, hi) in [
            (12, 15, 0.548_145_512_848_306_4, 0.929_524_506_530_184_5),
            (0, 15, 0.0, 0.203_883_301_035_848_67),
            (15, 15, 0.796_116_698_964_151_3, 1.0),
        ] {
            let (a, b) = wilson_interval(x, n, 0.95).expect("valid");
            assert!((a - lo).abs() < 1e-9 && (b - hi).abs() < 1e-9, "{x}/{n}: [{a}, {b}] vs [{lo}, {hi}]");
        }
    }
}
