//! Kernels for analyses of real participants' data against pingouin and R psych:
//! - repeated-measures correlation: tests/fixtures/rm_corr.json, written by
//!   tests/reference/rm_corr.py;
//! - the six intraclass correlations: tests/fixtures/icc.json, tests/reference/icc.py
//!   (which calls icc.R);
//! - the paired effect sizes d_z (with its interval), d_av and g_av:
//!   tests/fixtures/paired_effsize.json, tests/reference/paired_effsize.py;
//! - McDonald's ω total from a one-factor minres model: tests/fixtures/omega.json,
//!   tests/reference/omega.py (which calls omega.R). psych's own values are met to
//!   1e-4 only (its optimiser's tolerance), the converged reference to 1e-10;
//! - Cronbach's α, its Feldt interval and the item statistics on more real-data shapes
//!   (tiny n, ties, offsets, units): tests/fixtures/alpha_realdata.json,
//!   tests/reference/alpha_realdata.py.
//!
//! Tolerances: statistics 1e-10 relative, p 1e-8 relative (1e-12 absolute below 1e-4).

use crate::common;
use common::{num, rel_err, vec_f64};
use proptest::prelude::*;
use serde_json::Value;
use study::stats::icc::{icc, Icc, IccKind};
use study::stats::omega::{omega_total, OmegaTotal};
use study::stats::reliability::cronbach_alpha;
use study::stats::rm_corr::{rm_corr, RmCorr};
use study::stats::ttest::{paired_effect_sizes, paired_t, PairedEffectSizes};
use study::stats::{Alternative, StatsError};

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

/// The result survives a JSON round trip.
fn round_trip<T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug>(name: &str, res: &T) {
    let back: T = serde_json::from_str(&serde_json::to_string(res).unwrap()).unwrap();
    assert_eq!(&back, res, "{name}: serde round trip");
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
        round_trip::<RmCorr>(name, &res);
    }
    assert!(cases.len() >= 30);
    println!("rm_corr: {} cases, max rel err r/t/slope {max_r:e}, p {max_p:e}, CI {max_ci:e}", cases.len());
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
        let sp: Vec<u32> = order.iter().map(|&i| s[i]).collect();
        let xp: Vec<f64> = order.iter().map(|&i| x[i]).collect();
        let yp: Vec<f64> = order.iter().map(|&i| y[i]).collect();
        let c = rm_corr(&sp, &xp, &yp, 0.95).unwrap();
        prop_assert!((a.r - c.r).abs() <= 1e-12);
        prop_assert!((a.p - c.p).abs() <= 1e-12);
        prop_assert_eq!(a.df, c.df);
        prop_assert!(a.ci_low <= a.r && a.r <= a.ci_high);
    }
}

// ---------------------------------------------------------------------------
// Intraclass correlation
// ---------------------------------------------------------------------------

const ICC_KINDS: [(IccKind, &str); 6] = [
    (IccKind::Icc1, "ICC1"),
    (IccKind::Icc2, "ICC2"),
    (IccKind::Icc3, "ICC3"),
    (IccKind::Icc1k, "ICC1k"),
    (IccKind::Icc2k, "ICC2k"),
    (IccKind::Icc3k, "ICC3k"),
];

#[test]
fn icc_matches_psych_and_pingouin() {
    let fx = common::fixture_json("icc.json");
    let cases = fx["cases"].as_array().unwrap();
    let (mut max_icc, mut max_p, mut max_ci, mut max_ms) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let ratings = vec_f64(&case["ratings"]);
        let (n, k) = (case["n"].as_u64().unwrap() as usize, case["k"].as_u64().unwrap() as usize);
        let res = icc(&ratings, n, k, num(case, "conf_level")).unwrap();
        let exp = &case["expected"];
        assert_eq!((res.n_targets, res.k_raters), (n, k), "{name}");
        for (key, actual) in [
            ("ms_targets", res.ms_targets),
            ("ms_raters", res.ms_raters),
            ("ms_error", res.ms_error),
            ("ms_within", res.ms_within),
        ] {
            check_stat(name, key, actual, num(exp, key), &mut max_ms);
        }
        let forms = exp["forms"].as_array().unwrap();
        let psych = &case["psych"];
        for (j, ((kind, label), e)) in ICC_KINDS.iter().zip(forms).enumerate() {
            assert_eq!(e["kind"].as_str().unwrap(), *label);
            let got = res.get(*kind);
            assert_eq!(got.kind, res.forms[j].kind, "{name}: form order");
            let what = |s: &str| format!("{label} {s}");
            let value = got.icc.unwrap_or_else(|| panic!("{name}: {label} has no value"));
            check_stat(name, &what("icc"), value, num(e, "icc"), &mut max_icc);
            check_stat(name, &what("F"), got.f, num(e, "F"), &mut max_icc);
            assert_eq!((got.df1, got.df2), (num(e, "df1"), num(e, "df2")), "{name}: {label} df");
            check_p(name, &what("p"), got.p, num(e, "p"), &mut max_p);
            let lo = got.ci_low.unwrap_or_else(|| panic!("{name}: {label} has no lower limit"));
            let hi = got.ci_high.unwrap_or_else(|| panic!("{name}: {label} has no upper limit"));
            check_stat(name, &what("ci_low"), lo, num(e, "ci_low"), &mut max_ci);
            check_stat(name, &what("ci_high"), hi, num(e, "ci_high"), &mut max_ci);
            // psych::ICC's own numbers (on the data with offset and unit removed).
            assert!(rel_err(value, vec_f64(&psych["icc"])[j]) <= 1e-9, "{name}: psych {label}");
            assert!(rel_err(got.p, vec_f64(&psych["p"])[j]) <= 1e-8, "{name}: psych {label} p");
            assert!((lo - vec_f64(&psych["lower"])[j]).abs() <= 1e-9, "{name}: psych {label} lower");
            assert!((hi - vec_f64(&psych["upper"])[j]).abs() <= 1e-9, "{name}: psych {label} upper");
        }
        round_trip::<Icc>(name, &res);
    }
    assert!(cases.len() >= 30);
    println!(
        "icc: {} cases, max rel err ICC/F {max_icc:e}, p {max_p:e}, CI {max_ci:e}, mean squares {max_ms:e}",
        cases.len()
    );
}

#[test]
fn icc_invalid_inputs_are_errors() {
    let x = [1.0, 2.0, 2.0, 4.0, 4.0, 3.0];
    assert!(icc(&x, 3, 2, 0.95).is_ok());
    assert!(matches!(icc(&x[..2], 1, 2, 0.95), Err(StatsError::TooFewObservations { .. })));
    assert!(matches!(icc(&x[..3], 3, 1, 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(icc(&x, 2, 2, 0.95), Err(StatsError::LengthMismatch { .. })));
    assert!(matches!(icc(&x, usize::MAX, 2, 0.95), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(icc(&x, 3, 2, 1.0), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(icc(&[1.0, 2.0, f64::NAN, 3.0], 2, 2, 0.95), Err(StatsError::NonFinite { .. })));
    // Raters differ by a constant: zero residual.
    assert!(matches!(icc(&[1.0, 3.0, 2.0, 4.0, 7.0, 9.0], 3, 2, 0.95), Err(StatsError::ZeroVariance { .. })));
    // A constant table.
    assert!(matches!(icc(&[5.0; 6], 3, 2, 0.95), Err(StatsError::ZeroVariance { .. })));
}

fn tables() -> impl Strategy<Value = (usize, usize, Vec<f64>)> {
    (2usize..10, 2usize..6)
        .prop_flat_map(|(n, k)| (Just(n), Just(k), prop::collection::vec(1u8..=7, n * k)))
        .prop_map(|(n, k, v)| (n, k, v.into_iter().map(f64::from).collect::<Vec<f64>>()))
        .prop_filter("the ICCs are defined", |(n, k, v)| icc(v, *n, *k, 0.95).is_ok())
}

proptest! {
    #[test]
    fn icc_unchanged_by_offset_units_and_target_order((n, k, v) in tables(), seed in any::<u64>()) {
        let a = icc(&v, n, k, 0.95).unwrap();
        let moved: Vec<f64> = v.iter().map(|x| x * 2f64.powi(900)).collect();
        let b = icc(&moved, n, k, 0.95).unwrap();
        prop_assert_eq!(&a.forms, &b.forms);
        let shifted: Vec<f64> = v.iter().map(|x| x + 1e6).collect();
        let c = icc(&shifted, n, k, 0.95).unwrap();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| (i as u64 + 1).wrapping_mul(seed | 1).rotate_left(29) ^ seed);
        let permuted: Vec<f64> = order.iter().flat_map(|&i| v[i * k..(i + 1) * k].iter().copied()).collect();
        let d = icc(&permuted, n, k, 0.95).unwrap();
        for (fa, (fc, fd)) in a.forms.iter().zip(c.forms.iter().zip(&d.forms)) {
            for other in [fc, fd] {
                prop_assert_eq!(fa.icc.is_some(), other.icc.is_some());
                if let (Some(a), Some(b)) = (fa.icc, other.icc) {
                    prop_assert!((a - b).abs() <= 1e-10 * (1.0 + a.abs()), "{:?}: {} vs {}", fa.kind, a, b);
                }
                prop_assert!((fa.p - other.p).abs() <= 1e-9);
                prop_assert_eq!(fa.ci_low.is_some(), other.ci_low.is_some());
                if let (Some(a), Some(b)) = (fa.ci_low, other.ci_low) {
                    // ICC2k's lower limit can be ill-conditioned (a step-up near its pole).
                    let tol = if fa.kind == IccKind::Icc2k { 1e-6 } else { 1e-9 };
                    prop_assert!((a - b).abs() <= tol * (1.0 + a.abs()), "{:?}: {} vs {}", fa.kind, a, b);
                }
            }
            // The exact F intervals contain the estimate (F_L ≤ F ≤ F_U); the ICC2 forms'
            // Satterthwaite interval is approximate and need not.
            if !matches!(fa.kind, IccKind::Icc2 | IccKind::Icc2k) {
                let (lo, hi) = (fa.ci_low.unwrap(), fa.ci_high.unwrap());
                let v = fa.icc.unwrap();
                prop_assert!(lo <= v && v <= hi);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Paired effect sizes
// ---------------------------------------------------------------------------

#[test]
fn paired_effect_sizes_match_pingouin() {
    let fx = common::fixture_json("paired_effsize.json");
    let cases = fx["cases"].as_array().unwrap();
    let mut max = 0.0_f64;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let (a, b) = (vec_f64(&case["a"]), vec_f64(&case["b"]));
        let res = paired_effect_sizes(&a, &b, num(case, "conf_level")).unwrap();
        let exp = &case["expected"];
        assert_eq!(res.n as u64, exp["n"].as_u64().unwrap(), "{name}: n");
        for (key, actual) in [
            ("d_z", res.d_z),
            ("d_z_ci_low", res.d_z_ci_low),
            ("d_z_ci_high", res.d_z_ci_high),
            ("d_av", res.d_av),
            ("g_av", res.g_av),
        ] {
            check_stat(name, key, actual, num(exp, key), &mut max);
        }
        let pg = &case["pingouin"];
        assert!(rel_err(res.d_z, num(pg, "cohen_dz")) <= 1e-9, "{name}: pingouin cohen_dz");
        assert!(rel_err(res.d_av, num(pg, "cohen")) <= 1e-9, "{name}: pingouin cohen (d_av)");
        assert!(rel_err(res.g_av, num(pg, "hedges")) <= 1e-9, "{name}: pingouin hedges (g_av)");
        // d_z is the paired t-test's cohen_d.
        let t = paired_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
        assert!(rel_err(res.d_z, t.cohen_d) <= 1e-13, "{name}: d_z vs paired_t");
        round_trip::<PairedEffectSizes>(name, &res);
    }
    assert!(cases.len() >= 30);
    println!("paired effect sizes: {} cases, max rel err {max:e}", cases.len());
}

#[test]
fn paired_effect_sizes_invalid_inputs_are_errors() {
    let a = [1.0, 2.0, 4.0];
    assert!(paired_effect_sizes(&a, &[1.5, 1.0, 3.0], 0.95).is_ok());
    assert!(matches!(paired_effect_sizes(&a, &[1.0, 2.0], 0.95), Err(StatsError::LengthMismatch { .. })));
    assert!(matches!(paired_effect_sizes(&[1.0], &[2.0], 0.95), Err(StatsError::TooFewObservations { .. })));
    assert!(matches!(paired_effect_sizes(&a, &[1.0, f64::NAN, 2.0], 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(paired_effect_sizes(&a, &[0.0, 1.0, 3.0], 0.95), Err(StatsError::ZeroVariance { .. })));
    assert!(matches!(paired_effect_sizes(&a, &[1.5, 1.0, 3.0], 1.5), Err(StatsError::InvalidArgument(_))));
}

// ---------------------------------------------------------------------------
// McDonald's omega
// ---------------------------------------------------------------------------

#[test]
fn omega_matches_converged_minres_and_psych() {
    let fx = common::fixture_json("omega.json");
    let psych_rel = num(&fx["tolerance"], "psych_rel");
    let cases = fx["cases"].as_array().unwrap();
    let (mut max, mut max_psych) = (0.0_f64, 0.0_f64);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let items: Vec<Vec<f64>> = case["items"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
        let res = omega_total(&refs).unwrap();
        let exp = &case["expected"];
        assert_eq!((res.k as u64, res.n as u64), (exp["k"].as_u64().unwrap(), exp["n"].as_u64().unwrap()));
        check_stat(name, "omega_total", res.omega_total, num(exp, "omega_total"), &mut max);
        check_stat(name, "omega_h", res.omega_h, num(exp, "omega_h"), &mut max);
        let lam = vec_f64(&exp["loadings"]);
        assert_eq!(res.loadings.len(), lam.len());
        for (i, (&a, &e)) in res.loadings.iter().zip(&lam).enumerate() {
            check_stat(name, &format!("loading {i}"), a, e, &mut max);
        }
        let rev: Vec<bool> = exp["reversed"].as_array().unwrap().iter().map(|b| b.as_bool().unwrap()).collect();
        assert_eq!(res.reversed, rev, "{name}: reversed items");
        let psych = &case["psych"];
        let mut diffs =
            vec![rel_err(res.omega_total, num(psych, "omega_total")), rel_err(res.omega_h, num(psych, "omega_h"))];
        diffs.extend(res.loadings.iter().zip(vec_f64(&psych["loadings"])).map(|(&a, e)| rel_err(a, e)));
        let worst = diffs.iter().copied().fold(0.0, f64::max);
        max_psych = max_psych.max(worst);
        assert!(worst <= psych_rel, "{name}: psych differs by {worst:e}");
        round_trip::<OmegaTotal>(name, &res);
    }
    assert!(cases.len() >= 30);
    println!("omega: {} cases, max rel err {max:e} (psych: {max_psych:e})", cases.len());
}

#[test]
fn omega_invalid_inputs_are_errors() {
    let a = [8.0, 3.0, 3.0, 4.0, 9.0, 2.0, 3.0, 4.0];
    let b = [6.0, 6.0, 3.0, 1.0, 5.0, 0.0, -1.0, 6.0];
    let c = [9.0, 4.0, 3.0, 4.0, 5.0, 2.0, -1.0, 7.0];
    let d = [8.0, 7.0, 6.0, 4.0, 6.0, 3.0, -1.0, 3.0];
    assert!(omega_total(&[&a, &b, &c, &d]).is_ok());
    assert!(matches!(omega_total(&[&a, &b]), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(omega_total(&[&a, &b, &c[..4]]), Err(StatsError::LengthMismatch { .. })));
    let mut bad = d;
    bad[2] = f64::INFINITY;
    assert!(matches!(omega_total(&[&a, &b, &bad]), Err(StatsError::NonFinite { .. })));
    assert!(matches!(omega_total(&[&a, &b, &[3.0; 8]]), Err(StatsError::ZeroVariance { .. })));
    // Three items that fit only with a communality above 1 (a Heywood case).
    let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let y = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0];
    let z = [1.0, 3.0, 2.0, 5.0, 4.0, 6.0];
    assert!(matches!(omega_total(&[&x, &y, &z]), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(omega_total(&[&a[..2], &b[..2], &c[..2]]), Err(StatsError::TooFewObservations { .. })));
}

proptest! {
    #[test]
    fn omega_unchanged_by_item_units_and_order(items in omega_items(), seed in any::<u64>()) {
        let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
        let Ok(a) = omega_total(&refs) else { return Ok(()) };
        let k = items.len();
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by_key(|&i| (i as u64 + 1).wrapping_mul(seed | 1).rotate_left(31) ^ seed);
        let moved: Vec<Vec<f64>> = order.iter().enumerate()
            .map(|(p, &i)| items[i].iter().map(|x| x * 10f64.powi(p as i32 - 2) + 1e3).collect())
            .collect();
        let mrefs: Vec<&[f64]> = moved.iter().map(|v| v.as_slice()).collect();
        let b = omega_total(&mrefs).unwrap();
        prop_assert!((a.omega_total - b.omega_total).abs() <= 1e-9);
        prop_assert!((a.omega_h - b.omega_h).abs() <= 1e-9);
        for (p, &i) in order.iter().enumerate() {
            prop_assert!((a.loadings[i] - b.loadings[p]).abs() <= 1e-8);
        }
        prop_assert!(a.omega_total <= 1.0 + 1e-12);
    }
}

fn omega_items() -> impl Strategy<Value = Vec<Vec<f64>>> {
    (3usize..7, 8usize..40)
        .prop_flat_map(|(k, n)| {
            (prop::collection::vec(-3i32..=3, n), prop::collection::vec(prop::collection::vec(-2i32..=2, n), k))
        })
        .prop_map(|(f, noise)| {
            noise.iter().map(|e| f.iter().zip(e).map(|(&f, &e)| f64::from(2 * f + e)).collect()).collect()
        })
}

// ---------------------------------------------------------------------------
// Cronbach's alpha on more data shapes
// ---------------------------------------------------------------------------

#[test]
fn alpha_matches_exact_psych_and_pingouin_on_more_shapes() {
    let fx = common::fixture_json("alpha_realdata.json");
    let cases = fx["cases"].as_array().unwrap();
    let mut max = 0.0_f64;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let items: Vec<Vec<f64>> = case["items"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = items.iter().map(|v| v.as_slice()).collect();
        let res = cronbach_alpha(&refs, num(case, "conf_level")).unwrap();
        let exp = &case["expected"];
        assert_eq!((res.k as u64, res.n as u64), (exp["k"].as_u64().unwrap(), exp["n"].as_u64().unwrap()));
        for (key, actual) in
            [("alpha", res.alpha), ("alpha_std", res.alpha_std), ("ci_low", res.ci_low), ("ci_high", res.ci_high)]
        {
            check_stat(name, key, actual, num(exp, key), &mut max);
        }
        for (key, actual) in
            [("alpha_if_deleted", &res.alpha_if_deleted), ("item_total_corrected", &res.item_total_corrected)]
        {
            let e = vec_f64(&exp[key]);
            assert_eq!(actual.len(), e.len(), "{name}: {key} length");
            for (i, (&a, &e)) in actual.iter().zip(&e).enumerate() {
                check_stat(name, &format!("{key}[{i}]"), a, e, &mut max);
            }
        }
        assert!(rel_err(res.alpha, num(&case["psych"], "alpha")) <= 1e-9, "{name}: psych alpha");
        assert!(rel_err(res.alpha, num(&case["pingouin"], "alpha")) <= 1e-9, "{name}: pingouin alpha");
    }
    assert!(cases.len() >= 30);
    println!("alpha (more shapes): {} cases, max rel err {max:e}", cases.len());
}
