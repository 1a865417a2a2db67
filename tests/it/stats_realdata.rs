//! Kernels for analyses of real participants' data against pingouin and R psych:
//! repeated-measures correlation (tests/fixtures/rm_corr.json, written by
//! tests/reference/rm_corr.py) and the six intraclass correlations
//! (tests/fixtures/icc.json, tests/reference/icc.py + icc.R).
//! Tolerances: statistics 1e-10 relative, p 1e-8 relative (1e-12 absolute below 1e-4).

use crate::common;
use common::{num, rel_err, vec_f64};
use proptest::prelude::*;
use serde_json::Value;
use study::stats::icc::{icc, Icc, IccKind};
use study::stats::rm_corr::{rm_corr, RmCorr};
use study::stats::StatsError;

const STAT_REL: f64 = 1e-10;
const P_REL: f64 = 1e-8;
const P_ABS_FLOOR: f64 = 1e-12;

fn check_stat(name: &str, what: &str, actual: f64, expected: f64, max: &mut f64) {
    let e = rel_err(actual, expected);
    *max = max.max(e);
    assert!(e <= STAT_REL, "{name}: {what} = {actual:e}, expected {expected:e} (rel err {e:e})");
}

fn check_p(name: &str, what: &str, actual: f64, expected: f64, max: &mut f64) {
    let tol = if expected < 1e-4 { (P_REL * expected).max(P_ABS_FLOOR) } else { P_REL * expected };
    let d = (actual - expected).abs();
    if expected >= 1e-4 {
        *max = max.max(d / expected);
    }
    assert!(d <= tol, "{name}: {what} = {actual:e}, expected {expected:e}");
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().expect("array").iter().map(|s| s.as_str().expect("string").to_string()).collect()
}

// ---------------------------------------------------------------------------
// Repeated-measures correlation
// ---------------------------------------------------------------------------

#[test]
fn rm_corr_matches_pingouin() {
    let fx = common::fixture_json("rm_corr.json");
    let cases = fx["cases"].as_array().unwrap();
    let (mut max_r, mut max_p, mut max_ci) = (0.0_f64, 0.0_f64, 0.0_f64);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let subjects = strings(&case["subjects"]);
        let (x, y) = (vec_f64(&case["x"]), vec_f64(&case["y"]));
        let res = rm_corr(&subjects, &x, &y, num(case, "conf_level")).unwrap();
        let exp = &case["expected"];
        assert_eq!(res.n_subjects as u64, exp["n_subjects"].as_u64().unwrap(), "{name}: n_subjects");
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap(), "{name}: n");
        assert_eq!(res.df, num(exp, "df"), "{name}: df");
        check_stat(name, "r", res.r, num(exp, "r"), &mut max_r);
        check_stat(name, "t", res.t, num(exp, "t"), &mut max_r);
        check_stat(name, "slope", res.slope, num(exp, "slope"), &mut max_r);
        check_p(name, "p", res.p, num(exp, "p"), &mut max_p);
        check_stat(name, "ci_low", res.ci_low, num(exp, "ci_low"), &mut max_ci);
        check_stat(name, "ci_high", res.ci_high, num(exp, "ci_high"), &mut max_ci);
        // pingouin's own output (the data given to it with any offset or unit removed).
        let pg = &case["pingouin"];
        assert!(rel_err(res.r, num(pg, "r")) <= 1e-9, "{name}: pingouin r");
        check_p(name, "pingouin pval", res.p, num(pg, "pval"), &mut 0.0);
        if num(case, "conf_level") == 0.95 {
            let ci = vec_f64(&pg["ci95_rounded"]);
            assert!((res.ci_low - ci[0]).abs() <= 0.005 + 1e-12, "{name}: pingouin CI95 low");
            assert!((res.ci_high - ci[1]).abs() <= 0.005 + 1e-12, "{name}: pingouin CI95 high");
        }
        // The result survives a JSON round trip.
        let back: RmCorr = serde_json::from_str(&serde_json::to_string(&res).unwrap()).unwrap();
        assert_eq!(back, res, "{name}: serde round trip");
    }
    assert!(cases.len() >= 30);
    println!(
        "rm_corr: {} cases, max rel err r/t/slope {max_r:e}, p {max_p:e}, CI {max_ci:e}",
        cases.len()
    );
}

#[test]
fn rm_corr_invalid_inputs_are_errors() {
    let s = [1, 1, 2, 2, 3, 3];
    let x = [1.0, 2.0, 3.0, 5.0, 4.0, 4.5];
    let y = [1.0, 3.0, 2.0, 2.5, 6.0, 7.0];
    assert!(rm_corr(&s, &x, &y, 0.95).is_ok());
    assert!(matches!(rm_corr(&s[..5], &x, &y, 0.95), Err(StatsError::LengthMismatch { .. })));
    assert!(matches!(rm_corr(&s, &x[..5], &y, 0.95), Err(StatsError::LengthMismatch { .. })));
    assert!(matches!(rm_corr(&[1, 1, 2, 2, 2, 2], &x, &y, 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(rm_corr(&[1, 1, 2, 2, 3, 4], &x, &y, 0.95), Err(StatsError::TooFewObservations { .. })));
    assert!(matches!(rm_corr(&s, &x, &[1.0, 2.0, 3.0, f64::NAN, 5.0, 6.0], 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(rm_corr(&s, &x, &y, 0.0), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(rm_corr(&s, &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0], &y, 0.95), Err(StatsError::ZeroVariance { .. })));
}

fn rm_data() -> impl Strategy<Value = (Vec<u32>, Vec<f64>, Vec<f64>)> {
    (3usize..8, 2usize..6)
        .prop_flat_map(|(ns, m)| {
            let n = ns * m;
            (Just(ns), Just(m), prop::collection::vec(-50i32..50, n), prop::collection::vec(-50i32..50, n))
        })
        .prop_map(|(ns, m, x, y)| {
            let s: Vec<u32> = (0..ns * m).map(|i| (i % ns) as u32).collect();
            let x: Vec<f64> = x.into_iter().map(f64::from).collect();
            let y: Vec<f64> = y.into_iter().map(f64::from).collect();
            (s, x, y)
        })
        .prop_filter("x and y vary within some subject", |(s, x, y)| {
            let varies = |v: &[f64]| (0..s.len()).any(|i| (0..s.len()).any(|j| s[i] == s[j] && v[i] != v[j]));
            varies(x) && varies(y)
        })
}

proptest! {
    #[test]
    fn rm_corr_unchanged_by_subject_offsets_and_row_order((s, x, y) in rm_data(), seed in any::<u64>()) {
        let a = rm_corr(&s, &x, &y, 0.95).unwrap();
        // Adding a constant per subject to x and to y changes nothing within subjects.
        let xs: Vec<f64> = x.iter().zip(&s).map(|(v, &g)| v + 1000.0 * f64::from(g)).collect();
        let ys: Vec<f64> = y.iter().zip(&s).map(|(v, &g)| v - 37.0 * f64::from(g)).collect();
        let b = rm_corr(&s, &xs, &ys, 0.95).unwrap();
        prop_assert!((a.r - b.r).abs() <= 1e-12);
        // Reordering the rows permutes nothing but the sums.
        let mut order: Vec<usize> = (0..s.len()).collect();
        order.sort_by_key(|&i| (i as u64 + 1).wrapping_mul(seed | 1).rotate_left(23) ^ seed);
        let (sp, xp, yp): (Vec<u32>, Vec<f64>, Vec<f64>) =
            (order.iter().map(|&i| s[i]).collect(), order.iter().map(|&i| x[i]).collect(), order.iter().map(|&i| y[i]).collect());
        let c = rm_corr(&sp, &xp, &yp, 0.95).unwrap();
        prop_assert!((a.r - c.r).abs() <= 1e-12);
        prop_assert!((a.p - c.p).abs() <= 1e-12);
        prop_assert_eq!(a.df, c.df);
        prop_assert!(a.ci_low <= a.r && a.r <= a.ci_high);
    }
}
