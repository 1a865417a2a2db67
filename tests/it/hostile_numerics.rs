//! Numerics that do not depend on the units: every kernel the CLI runs gives the same
//! scale-free results (t, F, p, ε, W, r, α, q) for data multiplied by 1e-300 … 1e300 as
//! for the data themselves (whose results are pinned against R by `tests/stats_*.rs`),
//! and results in the data's units that a double cannot hold are refused with "values
//! too large", naming the column, instead of "argument is NaN" or "zero variance".

use std::path::Path;

use serde_json::Value;
use study::stats::anova::{one_way_anova, welch_anova};
use study::stats::correlation::{correlation_matrix, pearson, spearman, CorrMethod};
use study::stats::descriptive::describe;
use study::stats::regression::linear_fit;
use study::stats::reliability::cronbach_alpha;
use study::stats::rm_anova::rm_anova;
use study::stats::ttest::{one_sample_t, paired_t, student_t, welch_t};
use study::stats::tukey::tukey_hsd;
use study::stats::Alternative;

use crate::common;
use common::{analyze_args, rel_err, study, SplitMix64};

/// The factors the data are multiplied by.
const SCALES: [f64; 7] = [1e-300, 1e-150, 1e-80, 1.0, 1e80, 1e150, 1e300];

/// Relative agreement required of scale-free results.
const REL: f64 = 1e-12;

fn same(got: f64, want: f64, what: &str, scale: f64) {
    same_within(got, want, what, scale, REL)
}

fn same_within(got: f64, want: f64, what: &str, scale: f64, rel: f64) {
    let ok = if want.is_nan() {
        got.is_nan()
    } else if want.is_infinite() {
        got == want
    } else {
        rel_err(got, want) <= rel || (got - want).abs() <= 1e-300
    };
    assert!(ok, "{what} at scale {scale:e}: {got} vs {want} unscaled (relative error {:e})", rel_err(got, want));
}

/// `same` for a value in the data's units: `want` × `scale` when that is a normal double.
fn same_in_units(got: f64, want: f64, scale: f64, what: &str) {
    let expected = want * scale;
    if expected.is_normal() && got.is_normal() {
        same(got, expected, what, scale);
    }
}

fn noise(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = SplitMix64(seed);
    (0..n).map(|_| rng.unit() * 10.0 - 3.0).collect()
}

fn times(xs: &[f64], s: f64) -> Vec<f64> {
    xs.iter().map(|x| x * s).collect()
}

#[test]
fn rm_anova_is_scale_invariant_from_1e_minus_300_to_1e300() {
    let (n, k) = (12, 4);
    // Columns with different means and spreads, so that sphericity is violated.
    let mut values = noise(7, n * k);
    for (i, v) in values.iter_mut().enumerate() {
        let level = i % k;
        *v = *v * (1.0 + level as f64) + 2.0 * level as f64;
    }
    let base = rm_anova(&values, n, k).unwrap();
    for s in SCALES {
        let r = rm_anova(&times(&values, s), n, k).unwrap_or_else(|e| panic!("scale {s:e}: {e}"));
        for (what, got, want) in [
            ("F", r.f, base.f),
            ("p", r.p, base.p),
            ("eps_gg", r.eps_gg, base.eps_gg),
            ("eps_hf", r.eps_hf, base.eps_hf),
            ("p_gg", r.p_gg, base.p_gg),
            ("p_hf", r.p_hf, base.p_hf),
            ("mauchly_w", r.mauchly_w, base.mauchly_w),
            ("mauchly_p", r.mauchly_p, base.mauchly_p),
            ("partial_eta_sq", r.partial_eta_sq, base.partial_eta_sq),
            ("generalized_eta_sq", r.generalized_eta_sq, base.generalized_eta_sq),
        ] {
            same(got, want, what, s);
        }
        same_in_units(r.mse, base.mse, s * s, "mse");
    }
}

#[test]
fn two_sample_and_paired_t_tests_are_scale_invariant() {
    let (a, b) = (noise(1, 9), times(&noise(2, 11), 1.7));
    let (pa, pb) = (noise(3, 10), noise(4, 10));
    let base_w = welch_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
    let base_s = student_t(&a, &b, Alternative::TwoSided, 0.95).unwrap();
    let base_p = paired_t(&pa, &pb, Alternative::TwoSided, 0.95).unwrap();
    let base_o = one_sample_t(&a, 1.5, Alternative::Greater, 0.9).unwrap();
    for s in SCALES {
        let (sa, sb) = (times(&a, s), times(&b, s));
        let w = welch_t(&sa, &sb, Alternative::TwoSided, 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        for (what, got, want) in
            [("t", w.t, base_w.t), ("df", w.df, base_w.df), ("p", w.p, base_w.p), ("d", w.cohen_d, base_w.cohen_d)]
        {
            same(got, want, &format!("Welch {what}"), s);
        }
        same_in_units(w.diff, base_w.diff, s, "Welch diff");
        same_in_units(w.ci_low, base_w.ci_low, s, "Welch ci_low");
        let st = student_t(&sa, &sb, Alternative::TwoSided, 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(st.t, base_s.t, "Student t", s);
        same(st.p, base_s.p, "Student p", s);
        let p = paired_t(&times(&pa, s), &times(&pb, s), Alternative::TwoSided, 0.95)
            .unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(p.t, base_p.t, "paired t", s);
        same(p.p, base_p.p, "paired p", s);
        same_in_units(p.sd, base_p.sd, s, "paired sd");
        let o = one_sample_t(&sa, 1.5 * s, Alternative::Greater, 0.9).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(o.t, base_o.t, "one-sample t", s);
        same(o.p, base_o.p, "one-sample p", s);
        same_in_units(o.ci_low, base_o.ci_low, s, "one-sample ci_low");
    }
}

#[test]
fn one_way_anova_welch_anova_and_tukey_are_scale_invariant() {
    let groups = [noise(11, 8), times(&noise(12, 9), 2.0), noise(13, 7).iter().map(|x| x + 2.5).collect()];
    let refs: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
    let (base_a, base_w, base_t) =
        (one_way_anova(&refs).unwrap(), welch_anova(&refs).unwrap(), tukey_hsd(&refs, 0.95).unwrap());
    for s in SCALES {
        let scaled: Vec<Vec<f64>> = groups.iter().map(|g| times(g, s)).collect();
        let refs: Vec<&[f64]> = scaled.iter().map(Vec::as_slice).collect();
        let a = one_way_anova(&refs).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        for (what, got, want) in [
            ("F", a.f, base_a.f),
            ("p", a.p, base_a.p),
            ("eta_sq", a.eta_sq, base_a.eta_sq),
            ("omega_sq", a.omega_sq, base_a.omega_sq),
        ] {
            same(got, want, &format!("ANOVA {what}"), s);
        }
        same_in_units(a.ss_within, base_a.ss_within, s * s, "ANOVA ss_within");
        let w = welch_anova(&refs).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        for (what, got, want) in [("F", w.f, base_w.f), ("df2", w.df2, base_w.df2), ("p", w.p, base_w.p)] {
            same(got, want, &format!("Welch ANOVA {what}"), s);
        }
        let t = tukey_hsd(&refs, 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        for (p, bp) in t.pairs.iter().zip(&base_t.pairs) {
            same(p.q, bp.q, "Tukey q", s);
            same(p.p_adj, bp.p_adj, "Tukey p_adj", s);
            same_in_units(p.diff, bp.diff, s, "Tukey diff");
            same_in_units(p.ci_high, bp.ci_high, s, "Tukey ci_high");
        }
    }
}

#[test]
fn correlation_regression_reliability_and_descriptives_are_scale_invariant() {
    let x = noise(21, 15);
    let y: Vec<f64> = x.iter().zip(noise(22, 15)).map(|(a, e)| 0.6 * a + e).collect();
    let z: Vec<f64> = x.iter().zip(noise(23, 15)).map(|(a, e)| 0.3 * a + e).collect();
    let (bp, bs) = (pearson(&x, &y, 0.95).unwrap(), spearman(&x, &y).unwrap());
    let bm = correlation_matrix(&[&x, &y, &z], CorrMethod::Pearson).unwrap();
    let bf = linear_fit(&x, &y).unwrap();
    let ba = cronbach_alpha(&[&x, &y, &z], 0.95).unwrap();
    let bd = describe(&y, 0.95).unwrap();
    for s in SCALES {
        // x and y in different units: r and R² do not care.
        let (sx, sy, sz) = (times(&x, s), times(&y, 1.0 / s), times(&z, s));
        let p = pearson(&sx, &sy, 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(p.r, bp.r, "Pearson r", s);
        same(p.p, bp.p, "Pearson p", s);
        same(spearman(&sx, &sy).unwrap().rho, bs.rho, "Spearman rho", s);
        let m = correlation_matrix(&[&sx, &sy, &sz], CorrMethod::Pearson).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(m.r[0][2], bm.r[0][2], "matrix r", s);
        same(m.p[1][2], bm.p[1][2], "matrix p", s);
        let f = linear_fit(&sx, &sy).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(f.r_squared, bf.r_squared, "R²", s);
        same_in_units(f.slope, bf.slope, 1.0 / (s * s), "slope");
        // Cronbach's α needs the items in the same units.
        let a = cronbach_alpha(&[&sx, &times(&y, s), &sz], 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same(a.alpha, ba.alpha, "alpha", s);
        same(a.alpha_std, ba.alpha_std, "alpha_std", s);
        same(a.ci_low, ba.ci_low, "alpha ci_low", s);
        let d = describe(&times(&y, s), 0.95).unwrap_or_else(|e| panic!("{s:e}: {e}"));
        same_in_units(d.sd, bd.sd, s, "sd");
        same_in_units(d.ci_high, bd.ci_high, s, "mean's ci_high");
    }
}

// ---------------------------------------------------------------------------
// Through the command line

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli").join(name).display().to_string()
}

/// `fixture` with every number of the columns `columns` multiplied by `scale`.
fn scaled_csv(name: &str, columns: &[&str], scale: f64, dir: &Path) -> String {
    let text = std::fs::read_to_string(fixture(name)).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut out = header.join(",") + "\n";
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let cells: Vec<String> = line
            .split(',')
            .zip(&header)
            .map(|(c, h)| match columns.contains(h) {
                true => format!("{:e}", c.trim().parse::<f64>().unwrap() * scale),
                false => c.to_string(),
            })
            .collect();
        out += &(cells.join(",") + "\n");
    }
    let path = dir.join(format!("{}-{scale:e}.csv", name.trim_end_matches(".csv")));
    std::fs::write(&path, out).unwrap();
    path.display().to_string()
}

fn analyze(args: &[&str]) -> Result<Value, String> {
    let o = study(args);
    if o.status.success() {
        let out = args[args.iter().position(|a| *a == "--out").unwrap() + 1];
        Ok(serde_json::from_str(&std::fs::read_to_string(Path::new(out).join("results.json")).unwrap()).unwrap())
    } else {
        assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
        Err(String::from_utf8_lossy(&o.stderr).into_owned())
    }
}

/// The scale-free numbers of every record: test, key and value.
fn scale_free(results: &Value) -> Vec<(String, f64)> {
    const KEYS: [&str; 17] = [
        "F",
        "p",
        "eps_gg",
        "eps_hf",
        "p_gg",
        "p_hf",
        "mauchly_w",
        "mauchly_p",
        "q",
        "p_adj",
        "t",
        "df",
        "df2",
        "r",
        "rho",
        "alpha",
        "cohen_d",
    ];
    let mut out = Vec::new();
    for (i, rec) in results["analyses"].as_array().unwrap().iter().enumerate() {
        let mut flat = vec![rec];
        if let Some(r) = rec.get("result") {
            flat.push(r);
        }
        for obj in flat {
            for key in KEYS {
                if let Some(v) = obj.get(key).and_then(Value::as_f64) {
                    out.push((format!("record {i} ({}) {key}", rec["test"]), v));
                }
            }
        }
        if let Some(rows) = rec.get("r").and_then(Value::as_array) {
            for (j, v) in rows.iter().flat_map(|row| row.as_array().unwrap()).enumerate() {
                out.push((format!("record {i} r[{j}]"), v.as_f64().unwrap()));
            }
        }
    }
    out
}

fn same_analysis(got: &Value, want: &Value, scale: f64) {
    let (g, w) = (scale_free(got), scale_free(want));
    assert_eq!(g.len(), w.len(), "scale {scale:e}: the records differ");
    // The scaled CSV holds each value × scale rounded to a double (a relative change
    // of 1e-16), and a statistic near 0 such as the q of two nearly equal means
    // amplifies that up to 1e4-fold: the CLI comparison allows 1e-10.
    for ((what, a), (_, b)) in g.iter().zip(&w) {
        same_within(*a, *b, what, scale, 1e-10);
    }
}

#[test]
fn the_cli_gives_the_same_statistics_for_data_in_any_units() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str, &str, &[&str]); 3] = [
        ("within.csv", "within", "participant", "personality", &["score", "second"]),
        ("between2.csv", "between", "participant", "condition", &["meets"]),
        ("between3.csv", "between", "id", "group", &["y"]),
    ];
    for (name, design, subject, factor, columns) in cases {
        let metrics = columns.join(",");
        let run = |data: &str, out: &str| {
            let out = dir.path().join(out).display().to_string();
            let mut args = vec!["analyze", data, "--design", design, "--subject", subject, "--factor", factor];
            args.extend(["--metrics", &metrics, "--out", &out, "--quiet"]);
            if name == "within.csv" {
                args.extend(["--correlate", "score,second"]);
            }
            analyze(&args)
        };
        let base = run(&fixture(name), &format!("{name}-base")).unwrap();
        for s in SCALES.into_iter().filter(|&s| s != 1.0 && s != 1e300) {
            let data = scaled_csv(name, columns, s, dir.path());
            let got = run(&data, &format!("{name}-{s:e}")).unwrap_or_else(|e| panic!("{name} × {s:e}: {e}"));
            same_analysis(&got, &base, s);
        }
        // × 1e300: two-group tests report only first-order values and still work; sums
        // of squares (~1e600) do not fit in a double and are refused by name.
        let data = scaled_csv(name, columns, 1e300, dir.path());
        match run(&data, &format!("{name}-1e300")) {
            Ok(got) => {
                assert_eq!(name, "between2.csv", "{name} × 1e300 reported sums of squares it cannot hold");
                same_analysis(&got, &base, 1e300);
            }
            Err(e) => {
                assert!(e.contains("values too large") && e.contains(&format!("'{}'", columns[0])), "{name}: {e}");
                assert!(!e.contains("NaN") && !e.contains("zero variance") && e.lines().count() == 1, "{e}");
            }
        }
    }
}

#[test]
fn values_near_the_largest_double_are_too_large_not_nan_or_zero_variance() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    // Two groups 3.4e308 apart: their difference, and every interval, overflow.
    let mut two = String::from("s,g,y\n");
    for i in 0..6 {
        let v = if i < 3 { 1.7e308 - i as f64 * 1e306 } else { -1.7e308 + i as f64 * 1e306 };
        two += &format!("s{i},{},{v:e}\n", if i < 3 { "a" } else { "b" });
    }
    let data = write("two.csv", &two);
    let out = dir.path().join("two").display().to_string();
    let mut args = analyze_args(&data, "between", "s", "g", "y");
    args.extend(["--out", out.as_str()]);
    let e = analyze(&args).unwrap_err();
    assert!(e.contains("values too large") && e.contains("'y'"), "{e}");
    assert!(!e.contains("NaN") && !e.contains("zero variance"), "{e}");

    // A within design with values near 1e308: sums of squares overflow.
    let mut within = String::from("s,c,y\n");
    for i in 0..5 {
        for (j, c) in ["a", "b", "c"].iter().enumerate() {
            within +=
                &format!("s{i},{c},{:e}\n", 1.0e308 * (0.3 + 0.1 * j as f64 + 0.05 * ((i * 7 + j * 3) % 5) as f64));
        }
    }
    let data = write("within.csv", &within);
    let out = dir.path().join("within").display().to_string();
    let mut args = analyze_args(&data, "within", "s", "c", "y");
    args.extend(["--out", out.as_str()]);
    let e = analyze(&args).unwrap_err();
    assert!(e.contains("values too large") && e.contains("'y'"), "{e}");
    assert!(!e.contains("NaN") && !e.contains("zero variance") && !e.contains("degrees of freedom"), "{e}");
}
