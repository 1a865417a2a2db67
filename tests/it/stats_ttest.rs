//! Descriptives, t-tests, pairwise paired t-tests and p-value adjustment
//! against R (`tests/reference/ttest.R` → `tests/fixtures/ttest.json`) and
//! pingouin (`tests/reference/ttest_effsize.py` → `tests/fixtures/ttest_effsize.json`),
//! the values reported in the transparency paper, and invariance properties.
//!
//! Tolerances: relative 1e-10 on statistics, df, CI limits, descriptives and
//! effect sizes; relative 1e-8 on p-values, or absolute 1e-12 when the
//! reference p is below 1e-4.

use crate::common;
use common::vec_f64;
use proptest::prelude::*;
use serde_json::Value;
use study::stats::descriptive::describe;
use study::stats::distributions::t_sf;
use study::stats::pairwise::{p_adjust, pairwise_paired_t, PAdjust};
use study::stats::ttest::{one_sample_t, paired_t, student_t, welch_t};
use study::stats::Alternative;

const STAT_TOL: f64 = 1e-10;
const P_TOL: f64 = 1e-8;
const P_ABS_FLOOR: f64 = 1e-12;

fn alt_of(v: &Value) -> Alternative {
    match v.as_str().expect("alternative") {
        "two_sided" => Alternative::TwoSided,
        "less" => Alternative::Less,
        "greater" => Alternative::Greater,
        other => panic!("unknown alternative {other}"),
    }
}

/// Relative comparison; a JSON null stands for an infinite CI limit, an
/// exact zero must be matched to 1e-14.
#[track_caller]
fn assert_stat(got: f64, want: &Value, ctx: &str) {
    match want.as_f64() {
        None => assert!(got.is_infinite(), "{ctx}: want ±inf (null), got {got}"),
        Some(w) => {
            if w == 0.0 {
                assert!(got.abs() <= 1e-14, "{ctx}: want 0, got {got:e}");
            } else {
                let e = ((got - w) / w).abs();
                assert!(e <= STAT_TOL, "{ctx}: got {got:e}, want {w:e}, rel err {e:.2e}");
            }
        }
    }
}

#[track_caller]
fn assert_p(got: f64, want: &Value, ctx: &str) {
    let w = want.as_f64().expect("p is a number");
    let ok = ((got - w) / w).abs() <= P_TOL || (w < 1e-4 && (got - w).abs() <= P_ABS_FLOOR);
    assert!(ok, "{ctx}: p got {got:e}, want {w:e}");
}

#[test]
fn two_sample_tests_match_r() {
    let fx = common::fixture_json("ttest.json");
    let cases = fx["two_sample"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for c in cases {
        let (a, b) = (vec_f64(&c["a"]), vec_f64(&c["b"]));
        let alt = alt_of(&c["alternative"]);
        let cl = c["conf_level"].as_f64().unwrap();
        for (key, r) in [("welch", welch_t(&a, &b, alt, cl).unwrap()), ("student", student_t(&a, &b, alt, cl).unwrap())]
        {
            let want = &c[key];
            let ctx = format!("case {} {key}", c["id"]);
            assert_stat(r.t, &want["t"], &ctx);
            assert_stat(r.df, &want["df"], &ctx);
            assert_p(r.p, &want["p"], &ctx);
            assert_stat(r.ci_low, &want["ci_low"], &format!("{ctx} ci_low"));
            assert_stat(r.ci_high, &want["ci_high"], &format!("{ctx} ci_high"));
            assert_stat(r.se, &want["se"], &format!("{ctx} se"));
            assert_eq!((r.n_a, r.n_b), (a.len(), b.len()));
            assert_eq!(r.alternative, alt);
            assert_stat(r.mean_a, &c["desc_a"]["mean"], &ctx);
            assert_stat(r.mean_b, &c["desc_b"]["mean"], &ctx);
            assert_stat(r.sd_a, &c["desc_a"]["sd"], &ctx);
            assert_stat(r.sd_b, &c["desc_b"]["sd"], &ctx);
            if alt == Alternative::Less {
                assert_eq!(r.ci_low, f64::NEG_INFINITY);
            }
            if alt == Alternative::Greater {
                assert_eq!(r.ci_high, f64::INFINITY);
            }
        }
    }
}

#[test]
fn descriptives_match_r() {
    let fx = common::fixture_json("ttest.json");
    for c in fx["two_sample"].as_array().unwrap() {
        let cl = c["conf_level"].as_f64().unwrap();
        for key in ["a", "b"] {
            let d = describe(&vec_f64(&c[key]), cl).unwrap();
            let want = &c[format!("desc_{key}").as_str()];
            let ctx = format!("case {} desc_{key}", c["id"]);
            assert_eq!(d.n as u64, want["n"].as_u64().unwrap(), "{ctx}");
            for (field, got) in [
                ("mean", d.mean),
                ("sd", d.sd),
                ("se", d.se),
                ("median", d.median),
                ("q1", d.q1),
                ("q3", d.q3),
                ("min", d.min),
                ("max", d.max),
                ("ci_low", d.ci_low),
                ("ci_high", d.ci_high),
            ] {
                assert_stat(got, &want[field], &format!("{ctx} {field}"));
            }
        }
    }
}

#[test]
fn paired_and_one_sample_tests_match_r() {
    let fx = common::fixture_json("ttest.json");
    for c in fx["paired"].as_array().unwrap() {
        let r = paired_t(
            &vec_f64(&c["a"]),
            &vec_f64(&c["b"]),
            alt_of(&c["alternative"]),
            c["conf_level"].as_f64().unwrap(),
        )
        .unwrap();
        let ctx = format!("paired case {}", c["id"]);
        for (field, got) in [
            ("t", r.t),
            ("df", r.df),
            ("ci_low", r.ci_low),
            ("ci_high", r.ci_high),
            ("mean_diff", r.mean_diff),
            ("sd", r.sd),
            ("se", r.se),
        ] {
            assert_stat(got, &c[field], &format!("{ctx} {field}"));
        }
        assert_p(r.p, &c["p"], &ctx);
    }
    for c in fx["one_sample"].as_array().unwrap() {
        let r = one_sample_t(
            &vec_f64(&c["x"]),
            c["mu"].as_f64().unwrap(),
            alt_of(&c["alternative"]),
            c["conf_level"].as_f64().unwrap(),
        )
        .unwrap();
        let ctx = format!("one-sample case {}", c["id"]);
        for (field, got) in [
            ("t", r.t),
            ("df", r.df),
            ("ci_low", r.ci_low),
            ("ci_high", r.ci_high),
            ("mean", r.mean),
            ("sd", r.sd),
            ("se", r.se),
        ] {
            assert_stat(got, &c[field], &format!("{ctx} {field}"));
        }
        assert_p(r.p, &c["p"], &ctx);
    }
}

#[test]
fn effect_sizes_match_pingouin() {
    let fx = common::fixture_json("ttest.json");
    let es = common::fixture_json("ttest_effsize.json");
    let by_id = |table: &str, id: &Value| -> Value {
        es[table].as_array().unwrap().iter().find(|e| &e["id"] == id).expect("effect size for case").clone()
    };
    for c in fx["two_sample"].as_array().unwrap() {
        let (a, b) = (vec_f64(&c["a"]), vec_f64(&c["b"]));
        let want = by_id("two_sample", &c["id"]);
        for r in [
            welch_t(&a, &b, Alternative::TwoSided, 0.95).unwrap(),
            student_t(&a, &b, Alternative::TwoSided, 0.95).unwrap(),
        ] {
            let ctx = format!("two-sample case {}", c["id"]);
            assert_stat(r.cohen_d, &want["cohen_d"], &ctx);
            assert_stat(r.hedges_g, &want["hedges_g"], &ctx);
        }
    }
    for c in fx["paired"].as_array().unwrap() {
        let r = paired_t(&vec_f64(&c["a"]), &vec_f64(&c["b"]), Alternative::TwoSided, 0.95).unwrap();
        let want = by_id("paired", &c["id"]);
        let ctx = format!("paired case {}", c["id"]);
        assert_stat(r.cohen_d, &want["cohen_d"], &ctx);
        assert_stat(r.hedges_g, &want["hedges_g"], &ctx);
    }
    for c in fx["one_sample"].as_array().unwrap() {
        let r = one_sample_t(&vec_f64(&c["x"]), c["mu"].as_f64().unwrap(), Alternative::TwoSided, 0.95).unwrap();
        let want = by_id("one_sample", &c["id"]);
        let ctx = format!("one-sample case {}", c["id"]);
        assert_stat(r.cohen_d, &want["cohen_d"], &ctx);
        assert_stat(r.hedges_g, &want["hedges_g"], &ctx);
    }
}

#[test]
fn pairwise_paired_t_matches_r() {
    let fx = common::fixture_json("ttest.json");
    for c in fx["pairwise"].as_array().unwrap() {
        let levels: Vec<Vec<f64>> = c["levels"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = levels.iter().map(|l| l.as_slice()).collect();
        let method = match c["method"].as_str().unwrap() {
            "holm" => PAdjust::Holm,
            "bonferroni" => PAdjust::Bonferroni,
            _ => PAdjust::None,
        };
        let got = pairwise_paired_t(&refs, method).unwrap();
        let want = c["pairs"].as_array().unwrap();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            let ctx = format!("pairwise set {} pair ({}, {})", c["id"], g.a, g.b);
            assert_eq!((g.a as u64, g.b as u64), (w["a"].as_u64().unwrap(), w["b"].as_u64().unwrap()), "{ctx}");
            for (field, v) in
                [("t", g.t), ("df", g.df), ("mean_diff", g.mean_diff), ("ci_low", g.ci_low), ("ci_high", g.ci_high)]
            {
                assert_stat(v, &w[field], &format!("{ctx} {field}"));
            }
            assert_p(g.p, &w["p"], &ctx);
            assert_p(g.p_adj, &w["p_adj"], &format!("{ctx} p_adj"));
        }
    }
}

#[test]
fn p_adjust_matches_r() {
    let fx = common::fixture_json("ttest.json");
    for c in fx["p_adjust"].as_array().unwrap() {
        let p = vec_f64(&c["p"]);
        for (key, method) in [("holm", PAdjust::Holm), ("bonferroni", PAdjust::Bonferroni)] {
            let got = p_adjust(&p, method);
            for (g, w) in got.iter().zip(c[key].as_array().unwrap()) {
                assert_p(*g, w, &format!("{key} {p:?}"));
            }
        }
    }
}

/// Section 5 of the transparency paper (between subjects, n = 14 + 14)
/// reports Welch tests as t(df) = t, p with t and df to three decimals and p
/// to one or two decimals. The two-sided p is recomputed as 2 P(T > |t|)
/// over the box t ± 0.0005, df ± 0.0005 (the rounding of the printed t and
/// df; p is monotone in both, so the corners bound it), and the printed p
/// must lie within half a unit of its last digit of that range.
///
/// Four of the five rows reproduce. The fourth, t(22.907) = −1.847, gives
/// p ∈ [0.07763, 0.07778], which rounds to .08; the printed ".07" matches only
/// truncation (the second row, p ∈ [0.6491, 0.6498] printed as .65, shows the
/// paper rounds otherwise). That row is checked against the recomputed range.
#[test]
fn transparency_paper_welch_tests_reproduce() {
    // (t, df, printed p, decimals of the printed p)
    const ROWS: [(f64, f64, f64, i32); 5] = [
        (-1.375, 22.414, 0.18, 2),
        (-0.460, 25.194, 0.65, 2),
        (-1.858, 25.181, 0.07, 2),
        (-1.847, 22.907, 0.07, 2),
        (-1.700, 23.400, 0.1, 1),
    ];
    const HALF_STAT: f64 = 0.0005;
    for (i, &(t, df, printed, decimals)) in ROWS.iter().enumerate() {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for dt in [-HALF_STAT, HALF_STAT] {
            for ddf in [-HALF_STAT, HALF_STAT] {
                let p = 2.0 * t_sf((t + dt).abs(), df + ddf).unwrap();
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        let half_p = 0.5 * 10f64.powi(-decimals);
        let reproduces = printed + half_p >= lo && printed - half_p <= hi;
        if i == 3 {
            assert!(!reproduces && lo > 0.0776 && hi < 0.0778, "row 4: range [{lo}, {hi}]");
        } else {
            assert!(reproduces, "row {}: t({df}) = {t}: p range [{lo:.5}, {hi:.5}] vs printed {printed}", i + 1);
        }
    }
}

// ---------------------------------------------------------------------------
// Properties
// ---------------------------------------------------------------------------

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-8 * a.abs().max(b.abs()) + 1e-9
}

/// A sample of 2–25 values on a coarse grid, not all equal.
fn sample() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((-1000i32..1000).prop_map(|v| v as f64 / 10.0), 2..25)
        .prop_filter("non-constant", |v| v.iter().any(|x| *x != v[0]))
}

fn pair_samples() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (2usize..25).prop_flat_map(|n| {
        let col = || prop::collection::vec((-1000i32..1000).prop_map(|v| v as f64 / 10.0), n);
        (col(), col()).prop_filter("non-constant differences", |(a, b)| {
            let d0 = a[0] - b[0];
            a.iter().zip(b).any(|(x, y)| x - y != d0)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn two_sample_t_is_affine_invariant(a in sample(), b in sample(), c in -1e3f64..1e3, k in 0.01f64..100.0, neg in any::<bool>()) {
        let k = if neg { -k } else { k };
        let sign = k.signum();
        let tr = |v: &[f64]| v.iter().map(|x| k * (x + c)).collect::<Vec<_>>();
        let (ta, tb) = (tr(&a), tr(&b));
        for test in [welch_t, student_t] {
            let r = test(&a, &b, Alternative::TwoSided, 0.95).unwrap();
            let s = test(&ta, &tb, Alternative::TwoSided, 0.95).unwrap();
            prop_assert!(close(s.t, sign * r.t), "t {} vs {}", s.t, r.t);
            prop_assert!(close(s.df, r.df));
            prop_assert!(close(s.p, r.p));
            prop_assert!(close(s.cohen_d, sign * r.cohen_d));
        }
    }

    #[test]
    fn paired_t_is_affine_invariant((a, b) in pair_samples(), c in -1e3f64..1e3, k in 0.01f64..100.0, neg in any::<bool>()) {
        let k = if neg { -k } else { k };
        let tr = |v: &[f64]| v.iter().map(|x| k * (x + c)).collect::<Vec<_>>();
        let r = paired_t(&a, &b, Alternative::Greater, 0.9).unwrap();
        let s = paired_t(&tr(&a), &tr(&b), Alternative::Greater, 0.9).unwrap();
        prop_assert!(close(s.t, k.signum() * r.t), "t {} vs {}", s.t, r.t);
        prop_assert!(close(s.df, r.df));
        prop_assert!(close(s.cohen_d, k.signum() * r.cohen_d));
    }

    #[test]
    fn one_sample_t_is_affine_invariant(x in sample(), mu in -100f64..100.0, c in -1e3f64..1e3, k in 0.01f64..100.0, neg in any::<bool>()) {
        let k = if neg { -k } else { k };
        let tx: Vec<f64> = x.iter().map(|v| k * (v + c)).collect();
        let r = one_sample_t(&x, mu, Alternative::Less, 0.99).unwrap();
        let s = one_sample_t(&tx, k * (mu + c), Alternative::Less, 0.99).unwrap();
        prop_assert!(close(s.t, k.signum() * r.t), "t {} vs {}", s.t, r.t);
        prop_assert!(close(s.df, r.df));
    }

    #[test]
    fn results_do_not_depend_on_order(
        (a, pa) in sample().prop_flat_map(|v| (Just(v.clone()), Just(v).prop_shuffle())),
        (b, pb) in sample().prop_flat_map(|v| (Just(v.clone()), Just(v).prop_shuffle())),
    ) {
        for test in [welch_t, student_t] {
            let r = test(&a, &b, Alternative::TwoSided, 0.95).unwrap();
            let s = test(&pa, &pb, Alternative::TwoSided, 0.95).unwrap();
            for (x, y) in [(r.t, s.t), (r.df, s.df), (r.p, s.p), (r.ci_low, s.ci_low), (r.ci_high, s.ci_high), (r.hedges_g, s.hedges_g)] {
                prop_assert!(close(x, y), "{x} vs {y}");
            }
        }
        let r = one_sample_t(&a, 1.0, Alternative::TwoSided, 0.95).unwrap();
        let s = one_sample_t(&pa, 1.0, Alternative::TwoSided, 0.95).unwrap();
        prop_assert!(close(r.t, s.t) && close(r.p, s.p));
        let d = describe(&a, 0.95).unwrap();
        let e = describe(&pa, 0.95).unwrap();
        prop_assert_eq!((d.median, d.q1, d.q3, d.min, d.max), (e.median, e.q1, e.q3, e.min, e.max));
        prop_assert!(close(d.sd, e.sd));
    }

    #[test]
    fn paired_t_ignores_the_order_of_pairs((a, b) in pair_samples(), seed in any::<u64>()) {
        // Permute the pairs (the same permutation for both levels).
        let n = a.len();
        let mut idx: Vec<usize> = (0..n).collect();
        let mut state = seed | 1;
        for i in (1..n).rev() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            idx.swap(i, (state % (i as u64 + 1)) as usize);
        }
        let pa: Vec<f64> = idx.iter().map(|&i| a[i]).collect();
        let pb: Vec<f64> = idx.iter().map(|&i| b[i]).collect();
        let r = paired_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
        let s = paired_t(&pa, &pb, Alternative::TwoSided, 0.95).unwrap();
        prop_assert!(close(r.t, s.t) && close(r.p, s.p) && close(r.ci_low, s.ci_low));
    }

    #[test]
    fn holm_lies_between_raw_and_bonferroni(p in prop::collection::vec(0.0f64..1.0, 1..20)) {
        let holm = p_adjust(&p, PAdjust::Holm);
        let bonf = p_adjust(&p, PAdjust::Bonferroni);
        for i in 0..p.len() {
            prop_assert!(p[i] <= holm[i] && holm[i] <= bonf[i] && bonf[i] <= 1.0);
        }
    }
}
