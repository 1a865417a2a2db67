//! The survival and contingency kernels against R (`tests/reference/survival.R`
//! → `tests/fixtures/survival.json`): `survfit` (Kaplan–Meier with Greenwood's
//! standard error, the log, log-log and plain limits, the median with its
//! interval as `print(survfit)` gives it), `survdiff` (log-rank), `fisher.test`
//! (p-values of the three alternatives, the conditional MLE odds ratio and its
//! intervals) and `chisq.test` (with and without Yates' correction).
//!
//! Tolerances: relative 1e-10 on statistics, estimates and limits; relative
//! 1e-8 on p-values (absolute 1e-12 below 1e-4). A JSON null is R's NA or an
//! infinite limit.

use crate::common::{self, vec_f64};
use serde_json::Value;
use study::stats::contingency::{chi_square, fisher_exact};
use study::stats::survival::{kaplan_meier, log_rank, ConfType};
use study::stats::Alternative;

#[track_caller]
fn stat(got: Option<f64>, want: &Value, ctx: &str) {
    match (got, want.as_f64()) {
        (None, None) => {}
        (Some(g), None) => assert!(g.is_infinite() || g.is_nan(), "{ctx}: want NA/inf, got {g}"),
        (None, Some(w)) => panic!("{ctx}: want {w}, got none"),
        (Some(g), Some(w)) => {
            let ok = if w == 0.0 { g.abs() <= 1e-14 } else { common::rel_err(g, w) <= 1e-10 };
            assert!(ok, "{ctx}: got {g:e}, want {w:e}");
        }
    }
}

#[track_caller]
fn p(got: f64, want: &Value, ctx: &str) {
    let w = want.as_f64().unwrap();
    let ok = common::rel_err(got, w) <= 1e-8 || (w < 1e-4 && (got - w).abs() <= 1e-12) || got == w;
    assert!(ok, "{ctx}: got {got:e}, want {w:e}");
}

fn events(v: &Value) -> Vec<bool> {
    vec_f64(v).iter().map(|e| *e == 1.0).collect()
}

fn conf_type(name: &str) -> ConfType {
    match name {
        "log" => ConfType::Log,
        "log-log" => ConfType::LogLog,
        _ => ConfType::Plain,
    }
}

#[test]
fn kaplan_meier_matches_survfit() {
    let f = common::fixture_json("survival.json");
    let cases = f["kaplan_meier"].as_array().unwrap();
    assert!(cases.len() >= 27);
    for c in cases {
        let ct = c["conf_type"].as_str().unwrap();
        let ctx = format!("{} ({ct})", c["name"].as_str().unwrap());
        let km = kaplan_meier(&vec_f64(&c["input_time"]), &events(&c["input_event"]), 0.95, conf_type(ct)).unwrap();
        assert_eq!(km.steps.len(), c["time"].as_array().unwrap().len(), "{ctx}: steps");
        for (i, s) in km.steps.iter().enumerate() {
            let ctx = format!("{ctx} step {i}");
            stat(Some(s.time), &c["time"][i], &ctx);
            assert_eq!(s.n_risk as f64, c["n_risk"][i].as_f64().unwrap(), "{ctx}: n_risk");
            assert_eq!(s.events as f64, c["events"][i].as_f64().unwrap(), "{ctx}: events");
            assert_eq!(s.censored as f64, c["censored"][i].as_f64().unwrap(), "{ctx}: censored");
            stat(Some(s.survival), &c["survival"][i], &format!("{ctx} survival"));
            stat(s.se, &c["se"][i], &format!("{ctx} se"));
            stat(s.ci_low, &c["ci_low"][i], &format!("{ctx} ci_low"));
            stat(s.ci_high, &c["ci_high"][i], &format!("{ctx} ci_high"));
        }
        stat(km.median, &c["median"], &format!("{ctx} median"));
        stat(km.median_ci_low, &c["median_ci_low"], &format!("{ctx} median LCL"));
        stat(km.median_ci_high, &c["median_ci_high"], &format!("{ctx} median UCL"));
    }
}

#[test]
fn log_rank_matches_survdiff() {
    let f = common::fixture_json("survival.json");
    for (i, c) in f["logrank"].as_array().unwrap().iter().enumerate() {
        let group: Vec<usize> = vec_f64(&c["group"]).iter().map(|g| *g as usize).collect();
        let k = c["k"].as_u64().unwrap() as usize;
        let r = log_rank(&vec_f64(&c["time"]), &events(&c["event"]), &group, k).unwrap();
        let ctx = format!("log-rank case {i}");
        for g in 0..k {
            stat(Some(r.observed[g]), &c["observed"][g], &format!("{ctx} O[{g}]"));
            stat(Some(r.expected[g]), &c["expected"][g], &format!("{ctx} E[{g}]"));
        }
        stat(Some(r.chi2), &c["chi2"], &format!("{ctx} chi2"));
        assert_eq!(r.df, c["df"].as_f64().unwrap(), "{ctx}: df");
        p(r.p, &c["p"], &format!("{ctx} p"));
    }
}

fn table(c: &Value) -> [[u64; 2]; 2] {
    let t = |i: usize, j: usize| c["table"][i][j].as_u64().unwrap();
    [[t(0, 0), t(0, 1)], [t(1, 0), t(1, 1)]]
}

#[test]
fn fisher_matches_fisher_test() {
    let f = common::fixture_json("survival.json");
    for c in f["fisher"].as_array().unwrap() {
        let t = table(c);
        let ctx = format!("Fisher {t:?}");
        let two = fisher_exact(t, Alternative::TwoSided, 0.95).unwrap();
        p(two.p, &c["p"], &format!("{ctx} p"));
        p(two.p_less, &c["p_less"], &format!("{ctx} p less"));
        p(two.p_greater, &c["p_greater"], &format!("{ctx} p greater"));
        stat(Some(two.odds_ratio), &c["odds_ratio"], &format!("{ctx} OR"));
        stat(Some(two.ci_low), &c["ci"][0], &format!("{ctx} CI low"));
        stat(Some(two.ci_high), &c["ci"][1], &format!("{ctx} CI high"));
        let less = fisher_exact(t, Alternative::Less, 0.95).unwrap();
        p(less.p, &c["p_less"], &format!("{ctx} less p"));
        stat(Some(less.ci_low), &c["ci_less"][0], &format!("{ctx} less CI low"));
        stat(Some(less.ci_high), &c["ci_less"][1], &format!("{ctx} less CI high"));
        let greater = fisher_exact(t, Alternative::Greater, 0.95).unwrap();
        p(greater.p, &c["p_greater"], &format!("{ctx} greater p"));
        stat(Some(greater.ci_low), &c["ci_greater"][0], &format!("{ctx} greater CI low"));
        stat(Some(greater.ci_high), &c["ci_greater"][1], &format!("{ctx} greater CI high"));
        let ninety = fisher_exact(t, Alternative::TwoSided, 0.9).unwrap();
        stat(Some(ninety.ci_low), &c["ci_90"][0], &format!("{ctx} 90 % CI low"));
        stat(Some(ninety.ci_high), &c["ci_90"][1], &format!("{ctx} 90 % CI high"));
    }
}

#[test]
fn chi_square_matches_chisq_test() {
    let f = common::fixture_json("survival.json");
    for c in f["chisq"].as_array().unwrap() {
        let counts: Vec<u64> = vec_f64(&c["table"]).iter().map(|x| *x as u64).collect();
        let (rows, cols) = (c["rows"].as_u64().unwrap() as usize, c["cols"].as_u64().unwrap() as usize);
        let correct = c["correct"].as_bool().unwrap();
        let ctx = format!("chi-squared {counts:?} correct = {correct}");
        let r = chi_square(&counts, rows, cols, correct).unwrap();
        stat(Some(r.chi2), &c["chi2"], &format!("{ctx} chi2"));
        assert_eq!(r.df, c["df"].as_f64().unwrap(), "{ctx}: df");
        p(r.p, &c["p"], &format!("{ctx} p"));
        for (i, e) in r.expected.iter().enumerate() {
            stat(Some(*e), &c["expected"][i], &format!("{ctx} E[{i}]"));
        }
    }
}
