//! Tukey post-hoc comparisons against R and SciPy.
//!
//! Fixture: tests/fixtures/tukey.json, written by tests/reference/tukey.R
//! (datasets with a fixed seed; R `TukeyHSD(aov(y ~ g))` for independent
//! groups, `emmeans(afex::aov_ez(...), ~ level, model = "univariate")` +
//! `pairs(adjust = "tukey")` for within-subject levels) and completed by
//! tests/reference/tukey.py (SciPy `tukey_hsd`, and the studentized range
//! distribution for the within-subject p-values and critical values).
//!
//! Tolerances:
//! * diff, se, q, MSE: 1e-10 relative against exact rational arithmetic
//!   (between) or emmeans (within); diff and q are also allowed 1e-14 of the
//!   data magnitude (the rounding of the means themselves, which matters for
//!   data with a large common offset); against R's MSE 1e-9,
//!   since its QR residuals lose ~3e-10 on the large-offset dataset;
//! * p-values: 1e-9 absolute against SciPy; 5e-9 absolute against R, whose
//!   `ptukey` is accurate to about 1e-9 at these df;
//! * confidence limits: 1e-9 of the half-width against SciPy; 1e-4 of the
//!   half-width against R, whose `qtukey` stops at a 1e-4 tolerance.

use crate::common;
use serde_json::Value;
use study::stats::tukey::{tukey_hsd, tukey_within, TukeyResult};
use study::stats::StatsError;

fn fixture() -> Value {
    common::fixture_json("tukey.json")
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

/// |got − expect| ≤ tol · max(|expect|, floor): relative, with an absolute
/// floor for values that are zero up to rounding (equal means).
fn close(got: f64, expect: f64, tol: f64, floor: f64, what: &str) {
    let scale = expect.abs().max(floor);
    assert!((got - expect).abs() <= tol * scale, "{what}: got {got:e}, expected {expect:e}");
}

fn rel_close(got: f64, expect: f64, tol: f64, what: &str) {
    close(got, expect, tol, 1e-300, what)
}

struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn note(&mut self, what: &'static str, err: f64) {
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some(e) => e.1 = e.1.max(err),
            None => self.0.push((what, err)),
        }
    }
}

fn check_pair_order(res: &TukeyResult) {
    let k = res.k;
    let mut it = res.pairs.iter();
    for a in 0..k {
        for b in a + 1..k {
            let p = it.next().expect("pair present");
            assert_eq!((p.a, p.b), (a, b));
        }
    }
    assert!(it.next().is_none());
}

#[test]
fn between_subjects_matches_r_and_scipy() {
    let fx = fixture();
    let sets = fx["between"].as_array().unwrap();
    let mut worst = Worst(vec![]);
    for ds in sets {
        let name = ds["name"].as_str().unwrap();
        let conf = f(&ds["conf_level"]);
        let groups: Vec<Vec<f64>> =
            ds["groups"].as_array().unwrap().iter().map(|g| g.as_array().unwrap().iter().map(f).collect()).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|g| g.as_slice()).collect();
        let res = tukey_hsd(&refs, conf).unwrap();
        check_pair_order(&res);
        assert_eq!(res.k, groups.len());
        assert_eq!(res.conf_level, conf);
        let r = &ds["r"];
        let exact = &ds["exact"];
        let mse = f(&exact["mse"]);
        let diffs: Vec<f64> = exact["diffs"].as_array().unwrap().iter().map(f).collect();
        let magnitude = groups.iter().flatten().fold(0.0f64, |m, y| m.max(y.abs()));
        rel_close(res.mse, mse, 1e-10, &format!("{name}: mse"));
        rel_close(res.mse, f(&r["mse"]), 1e-9, &format!("{name}: mse vs R"));
        assert_eq!(res.df, f(&r["df"]), "{name}: df");
        let rp = r["pairs"].as_array().unwrap();
        let sp = ds["scipy"]["pairs"].as_array().unwrap();
        for (((pair, rr), ss), &diff) in res.pairs.iter().zip(rp).zip(sp).zip(&diffs) {
            let tag = format!("{name} ({}, {})", pair.a, pair.b);
            let (na, nb) = (groups[pair.a].len() as f64, groups[pair.b].len() as f64);
            // statistics against exact arithmetic, R (TukeyHSD reports b − a) and SciPy
            let se = (mse * (1.0 / na + 1.0 / nb)).sqrt();
            let q = diff.abs() / (se / std::f64::consts::SQRT_2);
            let slack = 1e-14 * magnitude;
            assert!((pair.diff - diff).abs() <= 1e-10 * diff.abs() + slack, "{tag}: diff {} vs {diff}", pair.diff);
            let r_diff = -f(&rr["diff_b_minus_a"]);
            assert!((pair.diff - r_diff).abs() <= 1e-10 * diff.abs() + slack, "{tag}: diff vs R {r_diff}");
            let s_diff = f(&ss["diff"]);
            assert!((pair.diff - s_diff).abs() <= 1e-10 * diff.abs() + slack, "{tag}: diff vs SciPy {s_diff}");
            rel_close(pair.se, se, 1e-10, &format!("{tag}: se"));
            let q_slack = slack / (se / std::f64::consts::SQRT_2);
            assert!((pair.q - q).abs() <= 1e-10 * q + q_slack, "{tag}: q {} vs {q}", pair.q);
            assert_eq!(pair.df, res.df);
            // p-values
            let e_sp = (pair.p_adj - f(&ss["p_adj"])).abs();
            let e_r = (pair.p_adj - f(&rr["p_adj"])).abs();
            assert!(e_sp <= 1e-9, "{tag}: p {} vs SciPy {}", pair.p_adj, f(&ss["p_adj"]));
            assert!(e_r <= 5e-9, "{tag}: p {} vs R {}", pair.p_adj, f(&rr["p_adj"]));
            worst.note("between p vs SciPy (abs)", e_sp);
            worst.note("between p vs R (abs)", e_r);
            // confidence limits, relative to the half-width
            let half = 0.5 * (pair.ci_high - pair.ci_low);
            let e_sp = (pair.ci_low - f(&ss["ci_low"])).abs().max((pair.ci_high - f(&ss["ci_high"])).abs()) / half;
            let e_r = (pair.ci_low + f(&rr["upr"])).abs().max((pair.ci_high + f(&rr["lwr"])).abs()) / half;
            assert!(e_sp <= 1e-9, "{tag}: CI vs SciPy off by {e_sp:e} of the half-width");
            assert!(e_r <= 1e-4, "{tag}: CI vs R off by {e_r:e} of the half-width");
            worst.note("between CI vs SciPy (rel. half-width)", e_sp);
            worst.note("between CI vs R (rel. half-width)", e_r);
        }
    }
    assert!(sets.len() >= 15);
    eprintln!("{:?}", worst.0);
}

#[test]
fn within_subjects_matches_emmeans() {
    let fx = fixture();
    let sets = fx["within"].as_array().unwrap();
    let mut worst = Worst(vec![]);
    for ds in sets {
        let name = ds["name"].as_str().unwrap();
        let conf = f(&ds["conf_level"]);
        let n = ds["n"].as_u64().unwrap() as usize;
        let k = ds["k"].as_u64().unwrap() as usize;
        let rows: Vec<Vec<f64>> =
            ds["data"].as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(f).collect()).collect();
        // level means from the data, against R's
        let means: Vec<f64> = (0..k).map(|j| rows.iter().map(|r| r[j]).sum::<f64>() / n as f64).collect();
        for (m, e) in means.iter().zip(ds["means"].as_array().unwrap()) {
            rel_close(*m, f(e), 1e-12, &format!("{name}: level mean"));
        }
        let mse = f(&ds["mse"]);
        let df = f(&ds["df"]);
        assert_eq!(df, ((n - 1) * (k - 1)) as f64);
        rel_close(mse, f(&ds["afex_mse"]), 1e-10, &format!("{name}: MSE vs afex"));
        let res = tukey_within(&means, n, mse, df, conf).unwrap();
        check_pair_order(&res);
        let em = ds["emmeans"].as_array().unwrap();
        let sp = ds["scipy"]["pairs"].as_array().unwrap();
        for ((pair, ee), ss) in res.pairs.iter().zip(em).zip(sp) {
            let tag = format!("{name} ({}, {})", pair.a, pair.b);
            close(pair.diff, f(&ee["estimate"]), 1e-10, pair.se, &format!("{tag}: diff vs emmeans"));
            rel_close(pair.se, f(&ee["se"]), 1e-10, &format!("{tag}: se vs emmeans"));
            close(pair.q, f(&ee["t_ratio"]).abs() * std::f64::consts::SQRT_2, 1e-10, 1.0, &format!("{tag}: q"));
            close(pair.q, f(&ss["q"]), 1e-10, 1.0, &format!("{tag}: q vs SciPy script"));
            assert_eq!(pair.df, f(&ee["df"]), "{tag}: df");
            let e_sp = (pair.p_adj - f(&ss["p_adj"])).abs();
            let e_em = (pair.p_adj - f(&ee["p_value"])).abs();
            assert!(e_sp <= 1e-9, "{tag}: p {} vs SciPy {}", pair.p_adj, f(&ss["p_adj"]));
            assert!(e_em <= 5e-9, "{tag}: p {} vs emmeans {}", pair.p_adj, f(&ee["p_value"]));
            worst.note("within p vs SciPy (abs)", e_sp);
            worst.note("within p vs emmeans (abs)", e_em);
            let half = 0.5 * (pair.ci_high - pair.ci_low);
            let e_sp = (pair.ci_low - f(&ss["ci_low"])).abs().max((pair.ci_high - f(&ss["ci_high"])).abs()) / half;
            let e_em = (pair.ci_low - f(&ee["lower"])).abs().max((pair.ci_high - f(&ee["upper"])).abs()) / half;
            assert!(e_sp <= 1e-9, "{tag}: CI vs SciPy off by {e_sp:e} of the half-width");
            assert!(e_em <= 1e-4, "{tag}: CI vs emmeans off by {e_em:e} of the half-width");
            worst.note("within CI vs SciPy (rel. half-width)", e_sp);
            worst.note("within CI vs emmeans (rel. half-width)", e_em);
        }
    }
    assert!(sets.len() >= 15);
    eprintln!("{:?}", worst.0);
}

#[test]
fn orientation_and_structure() {
    let g0 = [1.0, 2.0, 3.0];
    let g1 = [4.0, 5.0, 6.0, 7.0];
    let g2 = [0.0, 1.0];
    let res = tukey_hsd(&[&g0, &g1, &g2], 0.95).unwrap();
    assert_eq!(res.pairs.len(), 3);
    assert_eq!((res.pairs[0].a, res.pairs[0].b), (0, 1));
    assert!((res.pairs[0].diff - (2.0 - 5.5)).abs() < 1e-15);
    assert!((res.pairs[2].diff - (5.5 - 0.5)).abs() < 1e-15);
    for p in &res.pairs {
        assert!(p.ci_low < p.diff && p.diff < p.ci_high);
        assert!(p.p_adj > 0.0 && p.p_adj <= 1.0);
    }
    // identical means: q = 0, p = 1
    let res = tukey_within(&[3.0, 3.0, 4.0], 10, 1.5, 18.0, 0.95).unwrap();
    assert_eq!(res.pairs[0].q, 0.0);
    assert_eq!(res.pairs[0].p_adj, 1.0);
    assert_eq!(res.k, 3);
    assert_eq!(res.mse, 1.5);
    // serialises with the field names of the JSON contract
    let json = serde_json::to_value(&res).unwrap();
    for key in ["pairs", "k", "df", "mse", "conf_level"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    for key in ["a", "b", "diff", "se", "df", "q", "p_adj", "ci_low", "ci_high"] {
        assert!(json["pairs"][0].get(key).is_some(), "{key}");
    }
}

#[test]
fn invalid_input_is_an_error() {
    let g = [1.0, 2.0, 3.0];
    assert!(matches!(tukey_hsd(&[&g], 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(tukey_hsd(&[], 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(tukey_hsd(&[&g, &[1.0]], 0.95), Err(StatsError::TooFewObservations { .. })));
    assert!(matches!(tukey_hsd(&[&g, &[1.0, f64::NAN]], 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(tukey_hsd(&[&[2.0, 2.0], &[3.0, 3.0]], 0.95), Err(StatsError::ZeroVariance { .. })));
    for c in [0.0, 1.0, -0.5, f64::NAN] {
        assert!(matches!(tukey_hsd(&[&g, &[4.0, 5.0]], c), Err(StatsError::InvalidArgument(_))));
    }
    assert!(matches!(tukey_within(&[1.0], 10, 1.0, 9.0, 0.95), Err(StatsError::TooFewGroups { .. })));
    assert!(matches!(tukey_within(&[1.0, 2.0], 1, 1.0, 1.0, 0.95), Err(StatsError::TooFewObservations { .. })));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, 0.0, 9.0, 0.95), Err(StatsError::ZeroVariance { .. })));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, -1.0, 9.0, 0.95), Err(StatsError::ZeroVariance { .. })));
    assert!(matches!(tukey_within(&[1.0, f64::NAN], 10, 1.0, 9.0, 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, f64::NAN, 9.0, 0.95), Err(StatsError::NonFinite { .. })));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, 1.0, 0.0, 0.95), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, 1.0, f64::NAN, 0.95), Err(StatsError::InvalidArgument(_))));
    assert!(matches!(tukey_within(&[1.0, 2.0], 10, 1.0, 9.0, 1.0), Err(StatsError::InvalidArgument(_))));
}
