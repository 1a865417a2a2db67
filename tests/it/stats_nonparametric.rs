//! Nonparametric tests (Wilcoxon signed-rank, Mann–Whitney, Friedman,
//! Kruskal–Wallis, their post-hoc comparisons, Cochran's Q, McNemar) and the
//! assumption checks and robust comparisons beside them (Shapiro–Wilk, Levene /
//! Brown–Forsythe, Games–Howell) against R (`tests/reference/nonparametric.R` →
//! `tests/fixtures/nonparametric.json`, `tests/reference/nonparametric_assumptions.R`
//! → `tests/fixtures/nonparametric_assumptions.json`) and SciPy / pingouin /
//! scikit-posthocs (`tests/reference/nonparametric.py` →
//! `tests/fixtures/nonparametric_scipy.json`).
//!
//! Tolerances: relative 1e-10 on statistics, estimates, interval limits and
//! effect sizes; relative 1e-8 on p-values, or absolute 1e-12 when the
//! reference p is below 1e-4. Looser only against SciPy's own approximations:
//! its Shapiro–Wilk (single-precision constants) and studentized range (see
//! the tests concerned).

use crate::common;
use common::vec_f64;
use serde_json::Value;
use study::stats::games_howell::games_howell;
use study::stats::nonparametric::cochran::{cochran_q, mcnemar};
use study::stats::nonparametric::exact::RANKSUM_MAX_MN;
use study::stats::nonparametric::friedman::{friedman, pairwise_wilcoxon_paired};
use study::stats::nonparametric::kruskal::{dunn, kruskal_wallis, pairwise_mann_whitney};
use study::stats::nonparametric::mann_whitney::{mann_whitney, MannWhitney};
use study::stats::nonparametric::wilcoxon::{wilcoxon_paired, wilcoxon_signed_rank, SignedRank, ZeroMethod};
use study::stats::nonparametric::{LocationInterval, MethodChoice, RankTestOptions, TestMethod};
use study::stats::normality::shapiro_wilk;
use study::stats::pairwise::PAdjust;
use study::stats::variance::{levene, LeveneCenter};
use study::stats::Alternative;

/// What a reference number is, which sets the tolerance (module documentation).
#[derive(Clone, Copy)]
enum Kind {
    Stat,
    P,
}

fn alt_of(v: &Value) -> Alternative {
    serde_json::from_value(v.clone()).expect("two_sided, less or greater")
}

/// Compares `got` with the reference `want` (a JSON null stands for an
/// infinite limit; an exact zero statistic must be matched to 1e-14).
#[track_caller]
fn check(got: f64, want: &Value, kind: Kind, ctx: &str) {
    let Some(w) = want.as_f64() else {
        assert!(got.is_infinite(), "{ctx}: want ±inf (null), got {got}");
        return;
    };
    let rel = common::rel_err(got, w);
    let ok = match kind {
        Kind::Stat if w == 0.0 => got.abs() <= 1e-14,
        Kind::Stat => rel <= 1e-10,
        Kind::P => rel <= 1e-8 || (w < 1e-4 && (got - w).abs() <= 1e-12) || got == w,
    };
    assert!(ok, "{ctx}: got {got:e}, want {w:e}, rel err {rel:.2e}");
}

#[track_caller]
fn assert_stat(got: f64, want: &Value, ctx: &str) {
    check(got, want, Kind::Stat, ctx)
}

#[track_caller]
fn assert_p(got: f64, want: &Value, ctx: &str) {
    check(got, want, Kind::P, ctx)
}

/// The interval and estimate of an R `wilcox.test(conf.int = TRUE)` result,
/// when R gave one.
#[track_caller]
fn assert_location(got: &Option<LocationInterval>, want: &Value, ctx: &str) {
    if want.get("estimate").is_none() {
        return;
    }
    let l = got.as_ref().unwrap_or_else(|| panic!("{ctx}: R has an estimate, we have none"));
    assert_stat(l.estimate, &want["estimate"], &format!("{ctx} estimate"));
    assert_stat(l.ci_low, &want["ci_low"], &format!("{ctx} ci_low"));
    assert_stat(l.ci_high, &want["ci_high"], &format!("{ctx} ci_high"));
    assert_stat(l.conf_level, &want["conf_level"], &format!("{ctx} conf_level"));
}

fn signed_rank_of(c: &Value, zero_method: ZeroMethod, opts: &RankTestOptions) -> SignedRank {
    if c["paired"].as_bool().unwrap() {
        wilcoxon_paired(&vec_f64(&c["a"]), &vec_f64(&c["b"]), zero_method, opts).expect("valid paired data")
    } else {
        wilcoxon_signed_rank(&vec_f64(&c["x"]), zero_method, opts).expect("valid data")
    }
}

/// The three R calls of a case: R's defaults (`exact = NULL`), `exact = FALSE`,
/// and `exact = FALSE, correct = FALSE`, with the case's μ, alternative and level.
fn r_calls(c: &Value) -> [(&'static str, RankTestOptions); 3] {
    let base = RankTestOptions {
        mu: c["mu"].as_f64().unwrap(),
        alternative: alt_of(&c["alternative"]),
        conf_level: Some(c["conf_level"].as_f64().unwrap()),
        ..RankTestOptions::default()
    };
    let asymptotic = RankTestOptions { method: MethodChoice::Asymptotic, ..base };
    [
        ("auto", base),
        ("asymptotic", asymptotic),
        ("asymptotic_uncorrected", RankTestOptions { correct: false, ..asymptotic }),
    ]
}

/// Checks a result against one R call; returns whether R's p-value was exact.
#[track_caller]
fn check_r_call(
    want: &Value,
    statistic: f64,
    p: f64,
    method: TestMethod,
    location: &Option<LocationInterval>,
    ctx: &str,
) -> bool {
    assert_stat(statistic, &want["statistic"], ctx);
    assert_p(p, &want["p"], ctx);
    let is_exact = want["exact"].as_bool().unwrap();
    assert_eq!(method == TestMethod::Exact, is_exact, "{ctx}: method");
    assert_location(location, want, ctx);
    is_exact
}

#[test]
fn signed_rank_matches_r() {
    let fx = common::fixture_json("nonparametric.json");
    let cases = fx["signed_rank"].as_array().unwrap();
    assert!(cases.len() >= 30);
    let mut exact = 0;
    for c in cases {
        for (key, opts) in r_calls(c) {
            let ctx = format!("signed-rank case {} {key}", c["id"]);
            let r = signed_rank_of(c, ZeroMethod::Wilcox, &opts);
            assert_eq!(r.statistic, r.w_plus);
            let is_exact = check_r_call(&c[key], r.w_plus, r.p, r.method, &r.location, &ctx);
            assert_eq!(r.z.is_some(), !is_exact, "{ctx}: z only when asymptotic");
            exact += is_exact as usize;
        }
    }
    assert!(exact >= 8, "only {exact} exact cases");
}

#[test]
fn mann_whitney_matches_r() {
    let fx = common::fixture_json("nonparametric.json");
    let cases = fx["mann_whitney"].as_array().unwrap();
    assert!(cases.len() >= 30);
    let mut exact = 0;
    for c in cases {
        let (x, y) = (vec_f64(&c["x"]), vec_f64(&c["y"]));
        for (key, opts) in r_calls(c) {
            let ctx = format!("Mann–Whitney case {} {key}", c["id"]);
            let r = mann_whitney(&x, &y, &opts).expect("valid data");
            assert_eq!(r.u1 + r.u2, (x.len() * y.len()) as f64);
            exact += check_r_call(&c[key], r.u1, r.p, r.method, &r.location, &ctx) as usize;
        }
    }
    assert!(exact >= 8, "only {exact} exact cases");
}

fn zero_method_of(v: &Value) -> ZeroMethod {
    match v.as_str().expect("zero_method") {
        "wilcox" => ZeroMethod::Wilcox,
        "pratt" => ZeroMethod::Pratt,
        "zsplit" => ZeroMethod::Zsplit,
        other => panic!("unknown zero method {other}"),
    }
}

/// SciPy's `wilcoxon`: two-sided statistic min(W+, W−), one-sided W+; its z
/// is −|z| for the two-sided test.
#[test]
fn signed_rank_matches_scipy_zero_methods_and_pingouin() {
    let fx = common::fixture_json("nonparametric.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    let mut checked = 0;
    for (c, s) in fx["signed_rank"].as_array().unwrap().iter().zip(sp["signed_rank"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let alt = alt_of(&c["alternative"]);
        let base =
            RankTestOptions { mu: c["mu"].as_f64().unwrap(), alternative: alt, conf_level: None, ..Default::default() };
        for a in s["asymptotic"].as_array().unwrap() {
            let opts = RankTestOptions {
                correct: a["correction"].as_bool().unwrap(),
                method: MethodChoice::Asymptotic,
                ..base
            };
            let ctx = format!("signed-rank case {} {} correction {}", c["id"], a["zero_method"], a["correction"]);
            let r = signed_rank_of(c, zero_method_of(&a["zero_method"]), &opts);
            let statistic = if alt == Alternative::TwoSided { r.w_min } else { r.w_plus };
            assert_stat(statistic, &a["statistic"], &ctx);
            assert_p(r.p, &a["p"], &ctx);
            let z = r.z.expect("asymptotic z");
            let z = if alt == Alternative::TwoSided { -z.abs() } else { z };
            assert_stat(z, &a["z"], &format!("{ctx} z"));
            checked += 1;
        }
        if let Some(e) = s.get("exact") {
            let r = signed_rank_of(c, ZeroMethod::Wilcox, &RankTestOptions { method: MethodChoice::Exact, ..base });
            let ctx = format!("signed-rank case {} exact", c["id"]);
            assert_stat(if alt == Alternative::TwoSided { r.w_min } else { r.w_plus }, &e["statistic"], &ctx);
            assert_p(r.p, &e["p"], &ctx);
        }
        if let Some(rbc) = s.get("rbc") {
            let r = signed_rank_of(c, ZeroMethod::Wilcox, &base);
            assert_stat(r.rank_biserial, rbc, &format!("signed-rank case {} rank-biserial", c["id"]));
        }
    }
    assert!(checked >= 150, "{checked}");
}

#[test]
fn mann_whitney_matches_scipy_and_pingouin() {
    let fx = common::fixture_json("nonparametric.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    for (c, s) in fx["mann_whitney"].as_array().unwrap().iter().zip(sp["mann_whitney"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let (x, y) = (vec_f64(&c["x"]), vec_f64(&c["y"]));
        let base = RankTestOptions {
            mu: c["mu"].as_f64().unwrap(),
            alternative: alt_of(&c["alternative"]),
            conf_level: None,
            ..Default::default()
        };
        for (key, method, correct) in [
            ("asymptotic", MethodChoice::Asymptotic, true),
            ("asymptotic_uncorrected", MethodChoice::Asymptotic, false),
            ("exact", MethodChoice::Exact, true),
        ] {
            let Some(want) = s.get(key) else { continue };
            let ctx = format!("Mann–Whitney case {} {key}", c["id"]);
            if method == MethodChoice::Exact && x.len() * y.len() > RANKSUM_MAX_MN {
                assert!(mann_whitney(&x, &y, &RankTestOptions { method, ..base }).is_err(), "{ctx}");
                continue;
            }
            let r = mann_whitney(&x, &y, &RankTestOptions { method, correct, ..base }).expect("valid data");
            assert_stat(r.statistic, &want["statistic"], &ctx);
            assert_p(r.p, &want["p"], &ctx);
        }
        let r = mann_whitney(&x, &y, &base).unwrap();
        assert_stat(r.rank_biserial, &s["rbc"], &format!("case {} rbc", c["id"]));
        assert_stat(r.cles, &s["cles"], &format!("case {} cles", c["id"]));
    }
}

#[test]
fn results_round_trip_through_json() {
    let opts = RankTestOptions { alternative: Alternative::Greater, ..Default::default() };
    let r = wilcoxon_signed_rank(&[1.5, -0.3, 2.2, 0.8, 3.1, -1.2, 0.4], ZeroMethod::Wilcox, &opts).unwrap();
    assert_eq!(r.location.as_ref().unwrap().ci_high, f64::INFINITY);
    let text = serde_json::to_string(&r).unwrap();
    assert_eq!(serde_json::from_str::<SignedRank>(&text).unwrap(), r);
    let m = mann_whitney(&[1.0, 2.5, 3.0, 4.5], &[0.5, 2.0, 2.2], &opts).unwrap();
    let text = serde_json::to_string(&m).unwrap();
    assert_eq!(serde_json::from_str::<MannWhitney>(&text).unwrap(), m);
}

#[test]
fn friedman_matches_r_and_pingouin() {
    let fx = common::fixture_json("nonparametric.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    let cases = fx["friedman"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for (c, s) in cases.iter().zip(sp["friedman"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let (n, k) = (c["n"].as_u64().unwrap() as usize, c["k"].as_u64().unwrap() as usize);
        let values = vec_f64(&c["values"]);
        let ctx = format!("Friedman case {}", c["id"]);
        let r = friedman(&values, n, k).expect("valid data");
        assert_stat(r.statistic, &c["chisq"], &ctx);
        assert_stat(r.df, &c["df"], &ctx);
        assert_p(r.p, &c["p"], &ctx);
        assert_stat(r.kendall_w, &c["kendall_w"], &ctx);
        assert_stat(r.kendall_w, &s["W"], &format!("{ctx} pingouin W"));
        assert_stat(r.statistic, &s["Q"], &format!("{ctx} pingouin Q"));
        let id = &c["iman_davenport"];
        assert_stat(r.iman_davenport_f, &id["f"], &format!("{ctx} F"));
        assert_stat(r.iman_davenport_f, &s["F"], &format!("{ctx} pingouin F"));
        assert_stat(r.iman_davenport_df2, &id["df2"], &ctx);
        assert_p(r.iman_davenport_p, &id["p"], &format!("{ctx} F"));
        let levels: Vec<Vec<f64>> = (0..k).map(|j| (0..n).map(|i| values[i * k + j]).collect()).collect();
        let refs: Vec<&[f64]> = levels.iter().map(|v| v.as_slice()).collect();
        for (key, method) in [("pairwise_holm", PAdjust::Holm), ("pairwise_none", PAdjust::None)] {
            let got = pairwise_wilcoxon_paired(&refs, method).expect("pairs with non-zero differences");
            let want = c[key].as_array().unwrap();
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(want) {
                assert_p(g.p_adj, w, &format!("{ctx} {key} ({}, {})", g.a, g.b));
            }
        }
    }
}

#[test]
fn kruskal_wallis_and_dunn_match_r_scipy_and_scikit_posthocs() {
    let fx = common::fixture_json("nonparametric.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    let cases = fx["kruskal"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for (c, s) in cases.iter().zip(sp["kruskal"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let groups: Vec<Vec<f64>> = c["groups"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|v| v.as_slice()).collect();
        let ctx = format!("Kruskal–Wallis case {}", c["id"]);
        let r = kruskal_wallis(&refs).expect("valid data");
        assert_stat(r.statistic, &c["h"], &ctx);
        assert_stat(r.statistic, &s["h"], &format!("{ctx} SciPy"));
        assert_stat(r.df, &c["df"], &ctx);
        assert_p(r.p, &c["p"], &ctx);
        assert_p(r.p, &s["p"], &format!("{ctx} SciPy"));
        assert_stat(r.epsilon_sq, &c["epsilon_sq"], &ctx);
        for (key, method) in [("pairwise_holm", PAdjust::Holm), ("pairwise_none", PAdjust::None)] {
            let got = pairwise_mann_whitney(&refs, method).expect("valid data");
            for (g, w) in got.iter().zip(c[key].as_array().unwrap()) {
                assert_p(g.p_adj, w, &format!("{ctx} {key} ({}, {})", g.a, g.b));
            }
        }
        for (key, method) in
            [("dunn_none", PAdjust::None), ("dunn_holm", PAdjust::Holm), ("dunn_bonferroni", PAdjust::Bonferroni)]
        {
            let got = dunn(&refs, method).expect("valid data");
            let want = s[key].as_array().unwrap();
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(want) {
                assert_p(g.p_adj, w, &format!("{ctx} {key} ({}, {})", g.a, g.b));
            }
        }
    }
}

#[test]
fn shapiro_wilk_matches_r() {
    let fx = common::fixture_json("nonparametric_assumptions.json");
    let cases = fx["shapiro"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for c in cases {
        let x = vec_f64(&c["x"]);
        let ctx = format!("Shapiro–Wilk case {} (n = {})", c["id"], x.len());
        let r = shapiro_wilk(&x).expect("valid data");
        assert_stat(r.statistic, &c["w"], &ctx);
        assert_p(r.p, &c["p"], &ctx);
        assert_eq!(r.n, x.len());
    }
}

#[test]
fn levene_and_brown_forsythe_match_car() {
    let fx = common::fixture_json("nonparametric_assumptions.json");
    let cases = fx["levene"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for c in cases {
        let groups: Vec<Vec<f64>> = c["groups"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|v| v.as_slice()).collect();
        for (key, center) in [("mean", LeveneCenter::Mean), ("median", LeveneCenter::Median)] {
            let want = &c[key];
            let ctx = format!("Levene case {} center {key}", c["id"]);
            let r = levene(&refs, center).expect("valid data");
            assert_stat(r.statistic, &want["f"], &ctx);
            assert_stat(r.df1, &want["df1"], &ctx);
            assert_stat(r.df2, &want["df2"], &ctx);
            assert_p(r.p, &want["p"], &ctx);
        }
    }
}

/// SciPy's `shapiro` runs the same algorithm (AS R94) in its Fortran `swilk`,
/// with some constants in single precision: W agrees to 1e-8 and p to 1e-7 relative (checked
/// here at 1e-7 and 1e-6).
#[test]
fn shapiro_wilk_and_levene_agree_with_scipy() {
    let fx = common::fixture_json("nonparametric_assumptions.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    for (c, s) in fx["shapiro"].as_array().unwrap().iter().zip(sp["shapiro"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let r = shapiro_wilk(&vec_f64(&c["x"])).unwrap();
        let (w, p) = (s["w"].as_f64().unwrap(), s["p"].as_f64().unwrap());
        assert!(common::rel_err(r.statistic, w) < 1e-7, "case {}: W {} vs SciPy {w}", c["id"], r.statistic);
        assert!(common::rel_err(r.p, p) < 1e-6 || (r.p - p).abs() < 1e-12, "case {}: p {} vs SciPy {p}", c["id"], r.p);
    }
    for (c, s) in fx["levene"].as_array().unwrap().iter().zip(sp["levene"].as_array().unwrap()) {
        let groups: Vec<Vec<f64>> = c["groups"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|v| v.as_slice()).collect();
        for (key, center) in [("mean", LeveneCenter::Mean), ("median", LeveneCenter::Median)] {
            let r = levene(&refs, center).unwrap();
            let ctx = format!("Levene case {} center {key} (SciPy)", c["id"]);
            assert_stat(r.statistic, &s[key]["f"], &ctx);
            assert_p(r.p, &s[key]["p"], &ctx);
        }
    }
}

/// Games–Howell against pingouin: t, df, se, diff and Hedges' g to 1e-10
/// relative; p (SciPy's `studentized_range.sf`) to 1e-9 absolute and the
/// interval (from SciPy's `studentized_range.ppf`) to 1e-9 of its half-width,
/// the accuracy of SciPy's studentized range (as in `stats_tukey`).
#[test]
fn games_howell_matches_pingouin() {
    let fx = common::fixture_json("nonparametric_assumptions.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    let cases = fx["games_howell"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for (c, s) in cases.iter().zip(sp["games_howell"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let groups: Vec<Vec<f64>> = c["groups"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|v| v.as_slice()).collect();
        let r = games_howell(&refs, c["conf_level"].as_f64().unwrap()).expect("valid data");
        assert_eq!(r.pairs.len(), s["t"].as_array().unwrap().len());
        for (i, pair) in r.pairs.iter().enumerate() {
            let ctx = format!("Games–Howell case {} pair ({}, {})", c["id"], pair.a, pair.b);
            assert_stat(pair.diff, &s["diff"][i], &format!("{ctx} diff"));
            assert_stat(pair.se, &s["se"][i], &format!("{ctx} se"));
            assert_stat(pair.statistic, &s["t"][i], &format!("{ctx} t"));
            assert_stat(pair.df, &s["df"][i], &format!("{ctx} df"));
            assert_stat(pair.hedges_g, &s["hedges"][i], &format!("{ctx} hedges"));
            let p = s["p"][i].as_f64().unwrap();
            assert!((pair.p_adj - p).abs() <= 1e-9, "{ctx}: p {} vs {p}", pair.p_adj);
            let half = (pair.ci_high - pair.ci_low) / 2.0;
            for (got, key) in [(pair.ci_low, "ci_low"), (pair.ci_high, "ci_high")] {
                let want = s[key][i].as_f64().unwrap();
                assert!((got - want).abs() <= 1e-9 * half, "{ctx}: {key} {got} vs {want}");
            }
        }
    }
}

#[test]
fn cochran_q_matches_pingouin_and_mcnemar_matches_r() {
    let fx = common::fixture_json("nonparametric_assumptions.json");
    let sp = common::fixture_json("nonparametric_scipy.json");
    let cases = fx["binary"].as_array().unwrap();
    assert!(cases.len() >= 30);
    for (c, s) in cases.iter().zip(sp["cochran"].as_array().unwrap()) {
        assert_eq!(c["id"], s["id"]);
        let (n, k) = (c["n"].as_u64().unwrap() as usize, c["k"].as_u64().unwrap() as usize);
        let ctx = format!("binary case {}", c["id"]);
        let q = cochran_q(&vec_f64(&c["values"]), n, k).expect("valid data");
        assert_stat(q.statistic, &s["q"], &format!("{ctx} Q"));
        assert_p(q.p, &s["p"], &format!("{ctx} Q"));
        let (b, cc) = (c["b"].as_u64().unwrap(), c["c"].as_u64().unwrap());
        for (key, correct) in [("mcnemar", true), ("mcnemar_uncorrected", false)] {
            let m = mcnemar(b, cc, correct).expect("discordant pairs");
            assert_stat(m.statistic, &c[key]["statistic"], &format!("{ctx} {key}"));
            assert_p(m.p, &c[key]["p"], &format!("{ctx} {key}"));
        }
    }
}

/// Symmetries of the rank tests on the fixture data: swapping the samples of
/// Mann–Whitney swaps U₁ and U₂ and negates the shift; negating the
/// differences of the signed-rank test swaps W+ and W− and the one-sided
/// p-values; rank statistics do not change under an order-preserving transform
/// (a power-of-two scaling, exact in floating point).
#[test]
fn rank_tests_have_their_symmetries() {
    let fx = common::fixture_json("nonparametric.json");
    for c in fx["mann_whitney"].as_array().unwrap() {
        let (x, y) = (vec_f64(&c["x"]), vec_f64(&c["y"]));
        let o = RankTestOptions { conf_level: None, ..Default::default() };
        let (r, s) = (mann_whitney(&x, &y, &o).unwrap(), mann_whitney(&y, &x, &o).unwrap());
        assert_eq!((r.u1, r.u2), (s.u2, s.u1), "case {}", c["id"]);
        assert!(common::rel_err(r.p, s.p) < 1e-12, "case {}", c["id"]);
        let f = |v: &f64| 4.0 * v;
        let (ex, ey): (Vec<f64>, Vec<f64>) = (x.iter().map(f).collect(), y.iter().map(f).collect());
        let t = mann_whitney(&ex, &ey, &o).unwrap();
        assert_eq!(t.u1, r.u1, "case {}: monotone transform", c["id"]);
    }
    for c in fx["signed_rank"].as_array().unwrap() {
        let x = if c["paired"].as_bool().unwrap() {
            vec_f64(&c["a"]).iter().zip(vec_f64(&c["b"])).map(|(a, b)| a - b).collect::<Vec<_>>()
        } else {
            vec_f64(&c["x"])
        };
        let neg: Vec<f64> = x.iter().map(|v| -v).collect();
        for alt in [Alternative::TwoSided, Alternative::Less] {
            let o = RankTestOptions { alternative: alt, conf_level: Some(0.95), ..Default::default() };
            let flipped = if alt == Alternative::Less { Alternative::Greater } else { alt };
            let r = wilcoxon_signed_rank(&x, ZeroMethod::Wilcox, &o).unwrap();
            let s =
                wilcoxon_signed_rank(&neg, ZeroMethod::Wilcox, &RankTestOptions { alternative: flipped, ..o }).unwrap();
            assert_eq!((r.w_plus, r.w_minus), (s.w_minus, s.w_plus), "case {}", c["id"]);
            assert!(common::rel_err(r.p, s.p) < 1e-12, "case {} {alt:?}: {} vs {}", c["id"], r.p, s.p);
            assert_eq!(r.rank_biserial, -s.rank_biserial);
        }
    }
    for c in fx["kruskal"].as_array().unwrap() {
        let groups: Vec<Vec<f64>> = c["groups"].as_array().unwrap().iter().map(vec_f64).collect();
        let refs: Vec<&[f64]> = groups.iter().map(|v| v.as_slice()).collect();
        let shifted: Vec<Vec<f64>> = groups.iter().map(|g| g.iter().map(|v| 0.25 * v).collect()).collect();
        let srefs: Vec<&[f64]> = shifted.iter().map(|v| v.as_slice()).collect();
        let (r, s) = (kruskal_wallis(&refs).unwrap(), kruskal_wallis(&srefs).unwrap());
        assert_eq!(r.statistic, s.statistic, "case {}", c["id"]);
    }
}
