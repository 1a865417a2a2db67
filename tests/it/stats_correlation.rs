//! Pearson, Spearman and correlation matrices against R (`cor.test`, `cor`) and SciPy
//! (`spearmanr` p), from tests/fixtures/correlation.json, written by
//! tests/reference/correlation.py. Tolerances: relative 1e-10 on r, ρ, t and the CI
//! limits; relative 1e-8 on p (absolute 1e-12 when p < 1e-4).

use crate::common;
use common::{num, rel_err, vec_f64};
use proptest::prelude::*;
use serde_json::Value;
use study::stats::correlation::{correlation_matrix, pearson, spearman, CorrMethod};
use study::stats::StatsError;

const STAT_REL: f64 = 1e-10;
const P_REL: f64 = 1e-8;
const P_ABS_FLOOR: f64 = 1e-12;

fn fixture() -> Value {
    common::fixture_json("correlation.json")
}

fn check_stat(name: &str, what: &str, actual: f64, expected: f64, max: &mut f64) {
    let e = rel_err(actual, expected);
    *max = max.max(e);
    assert!(e <= STAT_REL, "{name}: {what} = {actual:e}, expected {expected:e} (rel err {e:e})");
}

fn check_p(name: &str, actual: f64, expected: f64, max: &mut f64) {
    let tol = if expected < 1e-4 { (P_REL * expected).max(P_ABS_FLOOR) } else { P_REL * expected };
    let d = (actual - expected).abs();
    if expected >= 1e-4 {
        *max = max.max(d / expected);
    }
    assert!(d <= tol, "{name}: p = {actual:e}, expected {expected:e}");
}

#[test]
fn pearson_matches_r_cor_test() {
    let fx = fixture();
    let (mut max_stat, mut max_p) = (0.0_f64, 0.0_f64);
    let cases = fx["pearson"].as_array().unwrap();
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let x = vec_f64(&case["x"]);
        let y = vec_f64(&case["y"]);
        let exp = &case["expected"];
        let res = pearson(&x, &y, num(case, "conf_level")).unwrap();
        check_stat(name, "r", res.r, num(exp, "r"), &mut max_stat);
        check_stat(name, "t", res.t, num(exp, "t"), &mut max_stat);
        assert_eq!(res.df, num(exp, "df"), "{name}: df");
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap(), "{name}: n");
        check_p(name, res.p, num(exp, "p"), &mut max_p);
        if exp["ci_low"].is_null() {
            assert_eq!((res.ci_low, res.ci_high), (None, None), "{name}: R gives no CI");
        } else {
            check_stat(name, "ci_low", res.ci_low.unwrap(), num(exp, "ci_low"), &mut max_stat);
            check_stat(name, "ci_high", res.ci_high.unwrap(), num(exp, "ci_high"), &mut max_stat);
        }
    }
    assert!(cases.len() >= 15);
    println!("pearson: {} cases, max rel err stat {max_stat:e}, p {max_p:e}", cases.len());
}

#[test]
fn spearman_matches_r_rho_and_scipy_p() {
    let fx = fixture();
    let (mut max_stat, mut max_p) = (0.0_f64, 0.0_f64);
    let cases = fx["spearman"].as_array().unwrap();
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let x = vec_f64(&case["x"]);
        let y = vec_f64(&case["y"]);
        let exp = &case["expected"];
        let res = spearman(&x, &y).unwrap();
        check_stat(name, "rho", res.rho, num(exp, "rho"), &mut max_stat);
        check_p(name, res.p, num(exp, "p"), &mut max_p);
        assert_eq!(res.df, num(exp, "df"), "{name}: df");
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap(), "{name}: n");
        if exp["t"].is_null() {
            assert!(res.t.is_infinite() && res.t.signum() == res.rho.signum(), "{name}: t = {}", res.t);
        } else {
            check_stat(name, "t", res.t, num(exp, "t"), &mut max_stat);
        }
    }
    println!("spearman: {} cases, max rel err stat {max_stat:e}, p {max_p:e}", cases.len());
}

#[test]
fn matrices_match_r_and_scipy() {
    let fx = fixture();
    let (mut max_stat, mut max_p) = (0.0_f64, 0.0_f64);
    for case in fx["matrix"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let vars: Vec<Vec<f64>> = case["vars"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = vars.iter().map(|v| v.as_slice()).collect();
        let method = match case["method"].as_str().unwrap() {
            "pearson" => CorrMethod::Pearson,
            _ => CorrMethod::Spearman,
        };
        let res = correlation_matrix(&refs, method).unwrap();
        let exp = &case["expected"];
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap());
        let k = vars.len();
        assert_eq!(res.r.len(), k);
        for i in 0..k {
            let er = vec_f64(&exp["r"][i]);
            let ep = vec_f64(&exp["p"][i]);
            for j in 0..k {
                check_stat(name, &format!("r[{i}][{j}]"), res.r[i][j], er[j], &mut max_stat);
                check_p(&format!("{name} p[{i}][{j}]"), res.p[i][j], ep[j], &mut max_p);
            }
            assert_eq!(res.r[i][i], 1.0);
            assert_eq!(res.p[i][i], 0.0);
        }
        // Each off-diagonal entry is the bivariate statistic.
        let pair = match method {
            CorrMethod::Pearson => pearson(&vars[0], &vars[1], 0.95).unwrap().r,
            CorrMethod::Spearman => spearman(&vars[0], &vars[1]).unwrap().rho,
        };
        assert_eq!(res.r[0][1], pair);
    }
    println!("matrix: max rel err stat {max_stat:e}, p {max_p:e}");
}

#[test]
fn invalid_inputs_are_errors() {
    assert!(matches!(pearson(&[1.0, 2.0, 3.0], &[5.0, 5.0, 5.0], 0.95), Err(StatsError::ZeroVariance { .. })));
    assert!(matches!(spearman(&[1.0, 2.0, 3.0], &[1.0, 2.0, f64::INFINITY]), Err(StatsError::NonFinite { .. })));
    assert!(matches!(spearman(&[1.0, 2.0], &[1.0, 2.0]), Err(StatsError::TooFewObservations { .. })));
    let a = [1.0, 2.0, 3.0, 4.0];
    assert!(matches!(
        correlation_matrix(&[&a, &[1.0, 2.0, 3.0]], CorrMethod::Spearman),
        Err(StatsError::LengthMismatch { .. })
    ));
    assert!(matches!(correlation_matrix(&[&a, &[0.0; 4]], CorrMethod::Pearson), Err(StatsError::ZeroVariance { .. })));
}

/// Pairs with values in [-100, 100] whose x and y both vary appreciably (so that
/// re-centring after a shift loses no more than a few bits).
fn pairs() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (4usize..40)
        .prop_flat_map(|n| (prop::collection::vec(-100.0..100.0f64, n), prop::collection::vec(-100.0..100.0f64, n)))
        .prop_filter("both variables vary", |(x, y)| spread(x) > 1.0 && spread(y) > 1.0)
}

fn spread(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|a| (a - m) * (a - m)).sum::<f64>().sqrt()
}

proptest! {
    #[test]
    fn r_invariant_to_shift_and_scale((x, y) in pairs(), c in -1e3..1e3f64, d in -1e3..1e3f64,
                                      a in 0.01..100.0f64, b in 0.01..100.0f64) {
        let r0 = pearson(&x, &y, 0.95).unwrap().r;
        let xs: Vec<f64> = x.iter().map(|v| a * v + c).collect();
        let ys: Vec<f64> = y.iter().map(|v| b * v + d).collect();
        let r1 = pearson(&xs, &ys, 0.95).unwrap().r;
        prop_assert!((r1 - r0).abs() < 1e-9, "r {} vs {}", r0, r1);
        let xn: Vec<f64> = x.iter().map(|v| -a * v + c).collect();
        let r2 = pearson(&xn, &y, 0.95).unwrap().r;
        prop_assert!((r2 + r0).abs() < 1e-9, "negative scaling: {} vs {}", r2, -r0);
        let yn: Vec<f64> = y.iter().map(|v| -b * v).collect();
        let r3 = pearson(&x, &yn, 0.95).unwrap().r;
        prop_assert!((r3 + r0).abs() < 1e-9);
    }

    #[test]
    fn r_invariant_to_permuting_pairs((x, y) in pairs(), seed in any::<u64>()) {
        // A permutation from sorting by pseudo-random keys (splitmix64 of the index).
        let key = |i: usize| {
            let mut z = seed.wrapping_add((i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let mut idx: Vec<usize> = (0..x.len()).collect();
        idx.sort_by_key(|&i| key(i));
        let xp: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
        let yp: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
        let a = pearson(&x, &y, 0.9).unwrap();
        let b = pearson(&xp, &yp, 0.9).unwrap();
        prop_assert!((a.r - b.r).abs() < 1e-12);
        let sa = spearman(&x, &y).unwrap().rho;
        let sb = spearman(&xp, &yp).unwrap().rho;
        prop_assert!((sa - sb).abs() < 1e-12);
    }

    #[test]
    fn rho_invariant_to_increasing_transforms(
        (x, y) in (4usize..40).prop_flat_map(|n| (prop::collection::vec(-50i32..50, n), prop::collection::vec(-50i32..50, n)))
            .prop_filter("both vary", |(x, y)| x.iter().any(|&v| v != x[0]) && y.iter().any(|&v| v != y[0]))
    ) {
        // Integer data (with ties); the transforms are strictly increasing and keep
        // distinct integers distinct in floating point, so the ranks are identical.
        let x: Vec<f64> = x.into_iter().map(f64::from).collect();
        let y: Vec<f64> = y.into_iter().map(f64::from).collect();
        let r0 = spearman(&x, &y).unwrap();
        let fx: Vec<f64> = x.iter().map(|v| (v / 10.0).exp()).collect();
        let gy: Vec<f64> = y.iter().map(|v| v * v * v + 5.0 * v - 1e3).collect();
        let r1 = spearman(&fx, &gy).unwrap();
        prop_assert_eq!(r0.rho, r1.rho);
        prop_assert_eq!(r0.p, r1.p);
        let hx: Vec<f64> = x.iter().map(|v| v.atan()).collect();
        prop_assert_eq!(spearman(&hx, &y).unwrap().rho, r0.rho);
    }
}
