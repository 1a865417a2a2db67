//! The studentized range distribution against SciPy and exact identities.
//!
//! Fixture: tests/fixtures/studentized_range_grid.json, written by
//! tests/reference/studentized_range.py (scipy.stats.studentized_range, whose
//! values match exact ones to ~1e-15 at small df and ~2e-13 at df = 1000).

use crate::common;
use serde_json::Value;
use study::stats::distributions::{normal_cdf, t_sf};
use study::stats::studentized_range::{ptukey, ptukey_sf, qtukey};
use study::stats::StatsError;

fn fixture() -> Value {
    common::fixture_json("studentized_range_grid.json")
}

fn df_of(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        _ => v.as_f64().expect("df is a number or \"inf\""),
    }
}

/// Every grid point (k 2–20, df 2–1000 and ∞, q 0–10) within 1e-10 absolute of SciPy.
#[test]
fn cdf_matches_scipy_on_grid() {
    let fx = fixture();
    let mut worst = (0.0f64, 0usize, 0.0f64, 0.0f64);
    let mut count = 0;
    for block in fx["grid"].as_array().unwrap() {
        let k = block["k"].as_u64().unwrap() as usize;
        let df = df_of(&block["df"]);
        let qs = block["q"].as_array().unwrap();
        let cdf = block["cdf"].as_array().unwrap();
        for (q, expect) in qs.iter().zip(cdf) {
            let q = q.as_f64().unwrap();
            let expect = expect.as_f64().unwrap();
            let got = ptukey(q, k, df).unwrap();
            let err = (got - expect).abs();
            if err > worst.0 {
                worst = (err, k, df, q);
            }
            // the upper tail must agree with the lower one
            let sf = ptukey_sf(q, k, df).unwrap();
            assert!((got + sf - 1.0).abs() <= 1e-10, "cdf + sf = {} at q={q} k={k} df={df}", got + sf);
            count += 1;
        }
    }
    assert!(count > 5000);
    assert!(worst.0 <= 1e-10, "max abs error {:e} at k={} df={} q={}", worst.0, worst.1, worst.2, worst.3);
    eprintln!("grid: {count} points, max abs error {:e} at k={} df={} q={}", worst.0, worst.1, worst.2, worst.3);
}

/// Many means (up to 100) and fractional df against SciPy, 1e-10 absolute.
#[test]
fn cdf_matches_scipy_beyond_grid() {
    let fx = fixture();
    let mut worst = (0.0f64, 0usize, 0.0f64, 0.0f64);
    for block in fx["extra"].as_array().unwrap() {
        let k = block["k"].as_u64().unwrap() as usize;
        let df = df_of(&block["df"]);
        for (q, expect) in block["q"].as_array().unwrap().iter().zip(block["cdf"].as_array().unwrap()) {
            let q = q.as_f64().unwrap();
            let err = (ptukey(q, k, df).unwrap() - expect.as_f64().unwrap()).abs();
            if err > worst.0 {
                worst = (err, k, df, q);
            }
        }
    }
    assert!(worst.0 <= 1e-10, "max abs error {:e} at k={} df={} q={}", worst.0, worst.1, worst.2, worst.3);
    eprintln!("extra: max abs error {:e} at k={} df={} q={}", worst.0, worst.1, worst.2, worst.3);
}

/// Internal consistency over a wide range (k to 100, df 0.5 to 1e7 and ∞, q to
/// 115): finite, cdf + sf = 1, monotone in q, and qtukey inverts ptukey for
/// p from 1e-6 to 1 − 1e-6.
#[test]
fn consistency_sweep() {
    for &k in &[2usize, 3, 7, 20, 100] {
        for &df in &[0.5, 1.0, 2.5, 17.0, 333.0, 1e5, 1e7, f64::INFINITY] {
            let mut prev = 0.0;
            for i in 0..=60 {
                let q = 0.25 * i as f64 + if i > 50 { (i - 50) as f64 * 10.0 } else { 0.0 };
                let c = ptukey(q, k, df).unwrap();
                let s = ptukey_sf(q, k, df).unwrap();
                assert!(c.is_finite() && s.is_finite(), "k={k} df={df} q={q}");
                assert!((c + s - 1.0).abs() <= 1e-10, "k={k} df={df} q={q}: cdf {c} + sf {s}");
                assert!(c >= prev - 1e-12, "not monotone at k={k} df={df} q={q}");
                prev = c;
            }
            for &p in &[1e-6, 0.01, 0.5, 0.95, 1.0 - 1e-6] {
                let q = qtukey(p, k, df).unwrap();
                let back = ptukey(q, k, df).unwrap();
                assert!((back - p).abs() <= 1e-10, "k={k} df={df} p={p}: q={q}, ptukey={back}");
            }
        }
    }
}

/// k = 2: P(Q ≤ q) = P(|T_df| ≤ q/√2) = 1 − 2 t_sf(q/√2, df), including
/// non-integer df (which exercises the endpoint correction with fractional powers).
#[test]
fn k2_identity() {
    let dfs = [
        1.5, 2.0, 2.5, 3.0, 3.7, 4.0, 5.0, 6.5, 7.0, 9.0, 10.0, 12.25, 15.0, 24.0, 33.3, 60.0, 101.0, 250.0, 1000.0,
        5000.0,
    ];
    let mut worst = (0.0f64, 0.0, 0.0);
    for &df in &dfs {
        for i in 0..=60 {
            let q = 0.2 * i as f64;
            let exact = 1.0 - 2.0 * t_sf(q / std::f64::consts::SQRT_2, df).unwrap();
            let got = ptukey(q, 2, df).unwrap();
            let err = (got - exact).abs();
            if err > worst.0 {
                worst = (err, df, q);
            }
        }
    }
    assert!(worst.0 <= 1e-10, "k=2 identity: max abs error {:e} at df={} q={}", worst.0, worst.1, worst.2);
    eprintln!("k=2 identity: max abs error {:e} at df={} q={}", worst.0, worst.1, worst.2);
}

/// k = 2 upper tail keeps its relative accuracy: P(Q > q) = 2 t_sf(q/√2, df),
/// and for df = ∞, 2 Φ(−q/√2).
#[test]
fn k2_upper_tail_relative() {
    for &(q, df) in &[(8.0, 50.0), (10.0, 100.0), (12.0, 1000.0), (15.0, 500.0), (20.0, 30.0), (30.0, 2.0), (50.0, 7.0)]
    {
        let exact = 2.0 * t_sf(q / std::f64::consts::SQRT_2, df).unwrap();
        let got = ptukey_sf(q, 2, df).unwrap();
        let rel = (got / exact - 1.0).abs();
        assert!(rel < 1e-8, "q={q} df={df}: {got:e} vs {exact:e} (rel {rel:e})");
        eprintln!("k=2 tail q={q} df={df}: {got:e}, relative error {rel:e}");
    }
    for &q in &[6.0, 10.0, 15.0, 20.0, 30.0] {
        let exact = 2.0 * normal_cdf(-q / std::f64::consts::SQRT_2);
        let got = ptukey_sf(q, 2, f64::INFINITY).unwrap();
        let rel = (got / exact - 1.0).abs();
        assert!(rel < 1e-10, "q={q} df=inf: {got:e} vs {exact:e} (rel {rel:e})");
    }
}

/// Far upper tail for k > 2 against cancellation-free reference integrals.
#[test]
fn upper_tail_matches_reference() {
    let fx = fixture();
    let mut worst = 0.0f64;
    for pt in fx["tail"].as_array().unwrap() {
        let q = pt["q"].as_f64().unwrap();
        let k = pt["k"].as_u64().unwrap() as usize;
        let df = df_of(&pt["df"]);
        let expect = pt["sf"].as_f64().unwrap();
        let got = ptukey_sf(q, k, df).unwrap();
        let rel = (got / expect - 1.0).abs();
        assert!(rel < 1e-9, "q={q} k={k} df={df}: {got:e} vs {expect:e} (rel {rel:e})");
        worst = worst.max(rel);
    }
    eprintln!("upper tail: max relative error {worst:e}");
}

#[test]
fn qtukey_round_trips() {
    let ks = [2usize, 3, 4, 5, 6, 8, 10, 15, 20];
    let dfs = [2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 120.0, 1000.0, f64::INFINITY];
    for &k in &ks {
        for &df in &dfs {
            for &p in &[0.5, 0.9, 0.95, 0.99] {
                let q = qtukey(p, k, df).unwrap();
                let back = ptukey(q, k, df).unwrap();
                assert!((back - p).abs() <= 1e-10, "p={p} k={k} df={df}: q={q}, ptukey={back}");
            }
        }
    }
}

#[test]
fn qtukey_matches_scipy_ppf() {
    let fx = fixture();
    let mut worst = 0.0f64;
    for pt in fx["ppf"].as_array().unwrap() {
        let p = pt["p"].as_f64().unwrap();
        let k = pt["k"].as_u64().unwrap() as usize;
        let df = df_of(&pt["df"]);
        let expect = pt["q"].as_f64().unwrap();
        let got = qtukey(p, k, df).unwrap();
        // SciPy's ppf is itself a root search on its cdf (tolerance ~1e-10 in q)
        assert!((got - expect).abs() <= 1e-8 * expect, "p={p} k={k} df={df}: {got} vs {expect}");
        worst = worst.max((got / expect - 1.0).abs());
    }
    eprintln!("qtukey vs SciPy ppf: max relative difference {worst:e}");
}

/// Classic table values (Harter 1960; also R's qtukey to its ~4-digit accuracy).
#[test]
fn qtukey_table_values() {
    for &(k, df, expect) in
        &[(3usize, 10.0, 3.877), (4, 20.0, 3.958), (5, 60.0, 3.977), (2, f64::INFINITY, 2.772), (10, 30.0, 4.824)]
    {
        let got = qtukey(0.95, k, df).unwrap();
        assert!((got - expect).abs() < 6e-4, "k={k} df={df}: {got} vs {expect}");
    }
}

#[test]
fn edge_cases() {
    assert_eq!(ptukey(0.0, 3, 10.0).unwrap(), 0.0);
    assert_eq!(ptukey(-1.0, 3, 10.0).unwrap(), 0.0);
    assert_eq!(ptukey_sf(-1.0, 3, 10.0).unwrap(), 1.0);
    assert_eq!(ptukey(f64::INFINITY, 3, 10.0).unwrap(), 1.0);
    assert_eq!(ptukey_sf(f64::INFINITY, 3, 10.0).unwrap(), 0.0);
    assert!(ptukey(1e6, 5, 3.0).unwrap() <= 1.0);
    assert!(ptukey_sf(1e3, 5, 3.0).unwrap() > 0.0);
    // monotone in q
    let mut prev = 0.0;
    for i in 1..200 {
        let v = ptukey(0.1 * i as f64, 4, 12.0).unwrap();
        assert!(v >= prev - 1e-15);
        prev = v;
    }
}

#[test]
fn invalid_input_is_an_error() {
    assert!(matches!(ptukey(1.0, 1, 10.0), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(ptukey(1.0, 0, 10.0), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(ptukey(1.0, 3, 0.0), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(ptukey(1.0, 3, -2.0), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(ptukey(1.0, 3, f64::NAN), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(ptukey(f64::NAN, 3, 10.0), Err(StatsError::NonFinite { .. })));
    assert!(matches!(ptukey_sf(f64::NAN, 3, 10.0), Err(StatsError::NonFinite { .. })));
    assert!(matches!(ptukey_sf(1.0, 1, 10.0), Err(StatsError::TooFewGroups { .. })));
    for p in [0.0, 1.0, -0.1, 1.5, f64::NAN] {
        assert!(matches!(qtukey(p, 3, 10.0), Err(StatsError::InvalidArgument(_))), "p={p}");
    }
    assert!(matches!(qtukey(0.95, 1, 10.0), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(qtukey(0.95, 3, 0.0), Err(StatsError::InvalidArgument(_))));
}
