//! The standard normal CDF, the crate's one Φ, against 50-digit mpmath values
//! (`tests/reference/normal_mpmath.py`): relative error ≤ 2e-15 for every
//! x in [−38, 38] whose Φ is a normal double, and within two units of the
//! least subnormal below (Φ(−38.18) ≈ 2.6e-319).

use crate::common;
use study::stats::distributions::normal_cdf;

#[test]
fn normal_cdf_matches_mpmath_down_to_the_subnormals() {
    let fx = common::fixture_json("normal_mpmath.json");
    let rows = fx["normal_cdf"].as_array().expect("rows");
    assert!(rows.len() > 700, "{} rows", rows.len());
    let tiny = f64::from_bits(1); // the least subnormal
    let mut worst = (0.0_f64, 0.0_f64);
    for row in rows {
        let x = row["x"].as_f64().expect("x");
        let want: f64 = row["cdf"].as_str().expect("cdf as text").parse().expect("a number");
        let got = normal_cdf(x);
        if want < f64::MIN_POSITIVE {
            assert!((got - want).abs() <= 2.0 * tiny, "Φ({x}) = {got:e}, want {want:e}");
        } else {
            let e = ((got - want) / want).abs();
            assert!(e <= 2e-15, "Φ({x}) = {got:e}, want {want:e}, rel err {e:.2e}");
            if e > worst.1 {
                worst = (x, e);
            }
        }
    }
    println!("normal_cdf: {} points, max rel err {:.2e} at x = {}", rows.len(), worst.1, worst.0);
    assert!(normal_cdf(f64::NAN).is_nan());
    assert_eq!((normal_cdf(f64::NEG_INFINITY), normal_cdf(f64::INFINITY)), (0.0, 1.0));
    assert_eq!(normal_cdf(-40.0), 0.0, "below the least subnormal");
}
