//! Distribution functions against R (fixture written by
//! `tests/reference/distributions.R`) and, where R is approximate or wrong,
//! against 40-digit mpmath values (`tests/reference/distributions_mpmath.py`).
//!
//! Tolerance: relative error ≤ 1e-12 for every tail probability (down to
//! 1e-300) and every quantile in the fixtures. The grids and the places where
//! R itself is approximate are described in the scripts.

use crate::common;
use serde_json::Value;
use study::stats::distributions::*;

const R_FIXTURE: &str = "distributions.json";
const MP_FIXTURE: &str = "distributions_mpmath.json";
const TOL: f64 = 1e-12;

fn fixture(name: &str) -> Value {
    common::fixture_json(name)
}

fn num(row: &Value, key: &str) -> f64 {
    row[key].as_f64().unwrap_or_else(|| panic!("field {key} missing in {row}"))
}

fn rel_err(got: f64, want: f64) -> f64 {
    if got == want {
        0.0
    } else {
        (got - want).abs() / want.abs()
    }
}

/// Checks `f(row)` against `row[key]` for every row of `table`; reports the
/// worst case and fails if any relative error exceeds `TOL`.
fn check_table(file: &str, table: &str, key: &str, f: impl Fn(&Value) -> f64) {
    let fx = fixture(file);
    let rows = fx[table].as_array().expect("table is an array");
    assert!(!rows.is_empty(), "{table} is empty");
    let mut worst = (0.0_f64, String::new());
    let mut failures = Vec::new();
    for row in rows {
        let want = num(row, key);
        let got = f(row);
        let e = rel_err(got, want);
        if e.is_nan() || e > worst.0 {
            worst = (e, format!("{row} -> got {got:e}"));
        }
        if e.is_nan() || e > TOL {
            failures.push(format!("{row}: got {got:e}, want {want:e}, rel err {e:.2e}"));
        }
    }
    println!("{file} {table}.{key}: {} rows, max rel err {:.3e} at {}", rows.len(), worst.0, worst.1);
    assert!(
        failures.is_empty(),
        "{file} {table}.{key}: {} of {} rows beyond {TOL:e}:\n{}",
        failures.len(),
        rows.len(),
        failures.iter().take(40).cloned().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn t_cdf_matches_r_pt() {
    check_table(R_FIXTURE, "t_p", "cdf", |r| t_cdf(num(r, "t"), num(r, "df")).unwrap());
}

#[test]
fn t_sf_matches_r_pt_upper() {
    check_table(R_FIXTURE, "t_p", "sf", |r| t_sf(num(r, "t"), num(r, "df")).unwrap());
}

#[test]
fn t_quantile_matches_r_qt() {
    check_table(R_FIXTURE, "t_q", "q", |r| t_quantile(num(r, "p"), num(r, "df")).unwrap());
}

#[test]
fn f_sf_matches_r_pf_upper() {
    check_table(R_FIXTURE, "f_p", "sf", |r| f_sf(num(r, "f"), num(r, "df1"), num(r, "df2")).unwrap());
}

#[test]
fn f_cdf_matches_r_pf() {
    check_table(R_FIXTURE, "f_p_cdf", "cdf", |r| f_cdf(num(r, "f"), num(r, "df1"), num(r, "df2")).unwrap());
}

#[test]
fn f_quantile_matches_r_qf() {
    check_table(R_FIXTURE, "f_q", "q", |r| f_quantile(num(r, "p"), num(r, "df1"), num(r, "df2")).unwrap());
}

#[test]
fn chisq_sf_matches_r_pchisq_upper() {
    check_table(R_FIXTURE, "chisq_p", "sf", |r| chisq_sf(num(r, "x"), num(r, "df")).unwrap());
}

#[test]
fn normal_cdf_matches_r_pnorm() {
    check_table(R_FIXTURE, "normal_p", "cdf", |r| normal_cdf(num(r, "x")));
}

#[test]
fn normal_quantile_matches_r_qnorm() {
    check_table(R_FIXTURE, "normal_q", "q", |r| normal_quantile(num(r, "p")).unwrap());
}

#[test]
fn t_tails_match_mpmath_beyond_rs_range() {
    // df ≥ 5e5, where R's pt is a normal approximation
    check_table(MP_FIXTURE, "t_p", "sf", |r| t_sf(num(r, "t"), num(r, "df")).unwrap());
    check_table(MP_FIXTURE, "t_p", "cdf", |r| t_cdf(num(r, "t"), num(r, "df")).unwrap());
}

#[test]
fn f_tails_match_mpmath_where_r_is_off() {
    check_table(MP_FIXTURE, "f_p", "sf", |r| f_sf(num(r, "f"), num(r, "df1"), num(r, "df2")).unwrap());
    check_table(MP_FIXTURE, "f_p", "cdf", |r| f_cdf(num(r, "f"), num(r, "df1"), num(r, "df2")).unwrap());
}

#[test]
fn quantiles_match_mpmath_where_r_is_approximate() {
    check_table(MP_FIXTURE, "t_q", "q", |r| t_quantile(num(r, "p"), num(r, "df")).unwrap());
    check_table(MP_FIXTURE, "f_q", "q", |r| f_quantile(num(r, "p"), num(r, "df1"), num(r, "df2")).unwrap());
}

#[test]
fn closed_forms() {
    // Cauchy (df = 1): P(T > t) = atan(1/t)/π for t > 0; df = 2: P(T > t) = (1 - t/√(2+t²))/2.
    for &t in &[0.1_f64, 1.0, 3.0, 1e3, 1e100, 1e300] {
        let want = (1.0 / t).atan() / std::f64::consts::PI;
        assert!(rel_err(t_sf(t, 1.0).unwrap(), want) < 1e-14, "df = 1, t = {t}");
        let s = (2.0 + t * t).sqrt();
        if s.is_finite() {
            let want2 = 1.0 / (s * (s + t));
            assert!(rel_err(t_sf(t, 2.0).unwrap(), want2) < 1e-13, "df = 2, t = {t}");
        }
    }
    // χ² with 2 df: P(X > x) = exp(-x/2).
    for &x in &[1e-8_f64, 0.5, 3.0, 100.0, 1300.0] {
        assert!(rel_err(chisq_sf(x, 2.0).unwrap(), (-x / 2.0).exp()) < 1e-13, "x = {x}");
    }
    // F(1, ν) = t²(ν): P(F > t²) = 2 P(T > t).
    for &(t, nu) in &[(2.0, 5.0), (4.0, 22.414), (10.0, 3.0)] {
        let want = 2.0 * t_sf(t, nu).unwrap();
        assert!(rel_err(f_sf(t * t, 1.0, nu).unwrap(), want) < 1e-13);
    }
}

#[test]
fn edge_cases() {
    assert_eq!(t_sf(f64::INFINITY, 3.0).unwrap(), 0.0);
    assert_eq!(t_sf(f64::NEG_INFINITY, 3.0).unwrap(), 1.0);
    assert_eq!(t_cdf(0.0, 7.3).unwrap(), 0.5);
    assert_eq!(t_quantile(0.5, 7.3).unwrap(), 0.0);
    assert_eq!(f_sf(0.0, 2.0, 3.0).unwrap(), 1.0);
    assert_eq!(f_sf(f64::INFINITY, 2.0, 3.0).unwrap(), 0.0);
    assert_eq!(chisq_sf(0.0, 3.0).unwrap(), 1.0);
    assert_eq!(chisq_sf(f64::INFINITY, 3.0).unwrap(), 0.0);
    // Infinite df for t is the normal distribution.
    assert_eq!(t_sf(1.5, f64::INFINITY).unwrap(), normal_cdf(-1.5));
    assert!(t_sf(1.0, 0.0).is_err());
    assert!(t_sf(1.0, -2.0).is_err());
    assert!(t_sf(f64::NAN, 2.0).is_err());
    assert!(t_sf(1.0, f64::NAN).is_err());
    assert!(t_quantile(0.0, 2.0).is_err());
    assert!(t_quantile(1.0, 2.0).is_err());
    assert!(t_quantile(f64::NAN, 2.0).is_err());
    assert!(f_sf(1.0, 0.0, 2.0).is_err());
    assert!(f_sf(1.0, 2.0, f64::INFINITY).is_err());
    assert!(f_quantile(1.5, 2.0, 3.0).is_err());
    assert!(chisq_sf(1.0, -1.0).is_err());
    // Outside the supported (and verified) parameter range.
    assert!(chisq_sf(1e9, 1e9).is_err());
    assert!(f_sf(1.0, 3e6, 3e6).is_err());
    assert!(f_sf(1.0, 3.0, 1e12).is_ok());
    assert!(normal_quantile(0.0).is_err());
    // Quantiles invert the tail functions.
    for &(p, df) in &[(0.025, 22.414), (1e-20, 3.5), (0.9, 120.0)] {
        let q = t_quantile(p, df).unwrap();
        assert!(rel_err(t_cdf(q, df).unwrap(), p) < 1e-13);
    }
    for &(p, d1, d2) in &[(0.95, 2.28, 31.98), (1e-8, 3.0, 42.0), (0.5, 1.0, 1.0)] {
        let q = f_quantile(p, d1, d2).unwrap();
        assert!(rel_err(f_cdf(q, d1, d2).unwrap(), p) < 1e-13);
    }
}

mod properties {
    use proptest::prelude::*;
    use study::stats::distributions::*;

    /// Log-uniform degrees of freedom in [0.2, 1e7].
    fn df() -> impl Strategy<Value = f64> {
        (0.2f64.ln()..1e7f64.ln()).prop_map(f64::exp)
    }

    /// Log-uniform F degrees of freedom in [0.2, 1e6] (both above 2e6 is unsupported).
    fn f_df() -> impl Strategy<Value = f64> {
        (0.2f64.ln()..1e6f64.ln()).prop_map(f64::exp)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(500))]

        #[test]
        fn t_tails_are_complementary_and_monotone(t in -60.0f64..60.0, dt in 1e-6f64..1.0, nu in df()) {
            let (lo, up) = (t_cdf(t, nu).unwrap(), t_sf(t, nu).unwrap());
            prop_assert!((0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&up));
            prop_assert!((lo + up - 1.0).abs() <= 4.0 * f64::EPSILON, "{lo} + {up}");
            prop_assert!(t_sf(t + dt, nu).unwrap() <= up);
            // Symmetry: P(T > t) = P(T < −t).
            prop_assert_eq!(up, t_cdf(-t, nu).unwrap());
        }

        #[test]
        fn t_quantile_inverts_t_cdf(p in 1e-12f64..0.4999, nu in df()) {
            let q = t_quantile(p, nu).unwrap();
            let back = t_cdf(q, nu).unwrap();
            prop_assert!(((back - p) / p).abs() < 1e-13, "p {p} df {nu}: q {q} -> {back}");
            prop_assert_eq!(t_quantile(1.0 - p, nu).unwrap(), -t_quantile(1.0 - (1.0 - p), nu).unwrap());
        }

        #[test]
        fn f_tails_are_complementary(f in 1e-4f64..1e4, d1 in f_df(), d2 in f_df()) {
            let (lo, up) = (f_cdf(f, d1, d2).unwrap(), f_sf(f, d1, d2).unwrap());
            prop_assert!((0.0..=1.0).contains(&lo) && (0.0..=1.0).contains(&up));
            prop_assert!((lo + up - 1.0).abs() <= 4.0 * f64::EPSILON, "{lo} + {up}");
        }

        #[test]
        fn f_quantile_inverts_f_cdf(p in 1e-10f64..(1.0 - 1e-10), d1 in f_df(), d2 in f_df()) {
            let q = f_quantile(p, d1, d2).unwrap();
            prop_assume!(q > 1e-280 && q < 1e280);
            let back = if p <= 0.5 { f_cdf(q, d1, d2).unwrap() } else { f_sf(q, d1, d2).unwrap() };
            let want = if p <= 0.5 { p } else { 1.0 - p };
            // q is exact to ~1 ulp; the tail then moves by at most q·density·ulp.
            prop_assert!(((back - want) / want).abs() < 1e-12 * (1.0 + d1 + d2), "p {p} ({d1}, {d2}): q {q} -> {back}");
        }

        #[test]
        fn chisq_sf_is_monotone_and_bounded(x in 0.0f64..2e4, dx in 1e-3f64..10.0, nu in df()) {
            let s = chisq_sf(x, nu).unwrap();
            prop_assert!((0.0..=1.0).contains(&s));
            prop_assert!(chisq_sf(x + dx, nu).unwrap() <= s);
        }
    }
}
