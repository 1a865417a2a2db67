//! Simple linear regression against exact-arithmetic and R (`lm`, `predict(...,
//! interval = "confidence")`) reference values from tests/fixtures/regression.json
//! (written by tests/reference/regression.py), and against the NIST StRD certified
//! values of the Norris dataset (tests/fixtures/nist_strd/Norris.dat, read directly).

use crate::common;
use common::{num, rel_err, vec_f64};
use proptest::prelude::*;
use serde_json::Value;
use study::stats::regression::linear_fit;

const STAT_REL: f64 = 1e-10;
/// Digits demanded on NIST Norris: relative 1e-12 (12 significant digits).
const NIST_REL: f64 = 1e-12;

fn fixture() -> Value {
    common::fixture_json("regression.json")
}

const FIELDS: [&str; 9] =
    ["intercept", "slope", "intercept_se", "slope_se", "residual_sd", "r_squared", "x_mean", "y_mean", "sxx"];

fn field(fit: &study::stats::regression::LinearFit, name: &str) -> f64 {
    match name {
        "intercept" => fit.intercept,
        "slope" => fit.slope,
        "intercept_se" => fit.intercept_se,
        "slope_se" => fit.slope_se,
        "residual_sd" => fit.residual_sd,
        "r_squared" => fit.r_squared,
        "x_mean" => fit.x_mean,
        "y_mean" => fit.y_mean,
        "sxx" => fit.sxx,
        _ => unreachable!(),
    }
}

/// Checks a fit and its band against one set of expected values; returns the max
/// relative error seen.
fn check_case(case: &Value, exp_key: &str, band_key: &str, tol: f64) -> f64 {
    let name = case["name"].as_str().unwrap();
    let x = vec_f64(&case["x"]);
    let y = vec_f64(&case["y"]);
    let conf = num(case, "conf_level");
    let fit = linear_fit(&x, &y).unwrap();
    let exp = &case[exp_key];
    let mut max = 0.0_f64;
    for f in FIELDS {
        let e = rel_err(field(&fit, f), num(exp, f));
        max = max.max(e);
        assert!(e <= tol, "{name} ({exp_key}): {f} = {:e}, expected {:e}, rel err {e:e}", field(&fit, f), num(exp, f));
    }
    assert_eq!(fit.df, num(exp, "df"));
    assert_eq!(fit.n as u64, exp["n"].as_u64().unwrap());

    let band = &case[band_key];
    let grid = vec_f64(&band["x"]);
    let (fits, lows, ups) = (vec_f64(&band["fit"]), vec_f64(&band["lower"]), vec_f64(&band["upper"]));
    let points = fit.band_over(&grid, conf).unwrap();
    for (i, &x0) in grid.iter().enumerate() {
        let (f, lo, up) = fit.confidence_band(x0, conf).unwrap();
        assert_eq!((points[i].x, points[i].fit, points[i].lower, points[i].upper), (x0, f, lo, up));
        // Limits are compared relative to the larger of |limit| and the half-width, so a
        // limit that happens to lie near zero is not held to an impossible standard.
        let half = (ups[i] - lows[i]) / 2.0;
        for (what, a, e) in [("fit", f, fits[i]), ("lower", lo, lows[i]), ("upper", up, ups[i])] {
            let err = (a - e).abs() / e.abs().max(half.abs()).max(f64::MIN_POSITIVE);
            max = max.max(err);
            assert!(err <= tol, "{name} ({band_key}) at x0 = {x0}: {what} = {a:e}, expected {e:e}, rel err {err:e}");
        }
    }
    max
}

#[test]
fn fits_and_bands_match_exact_arithmetic() {
    let fx = fixture();
    let cases = fx["cases"].as_array().unwrap();
    let max = cases.iter().map(|c| check_case(c, "expected", "band", STAT_REL)).fold(0.0, f64::max);
    assert!(cases.len() >= 10);
    println!("regression vs exact: {} cases, max rel err {max:e}", cases.len());
}

#[test]
fn fits_and_bands_match_r_lm() {
    let fx = fixture();
    let mut max = 0.0_f64;
    for case in fx["cases"].as_array().unwrap() {
        max = max.max(check_case(case, "expected_r", "band_r", num(case, "r_rel_tol")));
    }
    println!("regression vs R lm/predict: max rel err {max:e}");
}

/// Reads the NIST StRD Norris file: (x, y, certified values by name).
fn norris() -> (Vec<f64>, Vec<f64>, Vec<(String, f64)>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/nist_strd/Norris.dat");
    let text = std::fs::read_to_string(path).expect("read Norris.dat");
    let lines: Vec<&str> = text.lines().collect();
    let mut cert = Vec::new();
    let value = |line: &str, idx: usize| -> f64 { line.split_whitespace().nth(idx).unwrap().parse().unwrap() };
    for (i, line) in lines.iter().enumerate() {
        let t = line.trim_start();
        if t.starts_with("B0 ") {
            cert.push(("intercept".to_string(), value(t, 1)));
            cert.push(("intercept_se".to_string(), value(t, 2)));
        } else if t.starts_with("B1 ") {
            cert.push(("slope".to_string(), value(t, 1)));
            cert.push(("slope_se".to_string(), value(t, 2)));
        } else if t.starts_with("Standard Deviation") && lines[i - 1].trim() == "Residual" {
            cert.push(("residual_sd".to_string(), value(t, 2)));
        } else if t.starts_with("R-Squared") {
            cert.push(("r_squared".to_string(), value(t, 1)));
        }
    }
    let start = lines.iter().position(|l| l.split_whitespace().collect::<Vec<_>>() == ["Data:", "y", "x"]).unwrap();
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for line in &lines[start + 1..] {
        let v: Vec<f64> = line.split_whitespace().map(|s| s.parse().unwrap()).collect();
        if v.len() == 2 {
            y.push(v[0]);
            x.push(v[1]);
        }
    }
    (x, y, cert)
}

#[test]
fn nist_norris_certified_values() {
    let (x, y, cert) = norris();
    assert_eq!(x.len(), 36);
    assert_eq!(cert.len(), 6, "all six certified values parsed");
    let fit = linear_fit(&x, &y).unwrap();
    assert_eq!(fit.df, 34.0);
    for (name, want) in &cert {
        let got = field(&fit, name);
        let e = rel_err(got, *want);
        println!("Norris {name}: {got:.15e} certified {want:.15e} rel err {e:.2e}");
        assert!(e <= NIST_REL, "Norris {name}: {got:e} vs certified {want:e} (rel err {e:e})");
    }
}

proptest! {
    #[test]
    fn band_is_symmetric_and_narrowest_at_the_mean(
        xy in (3usize..30).prop_flat_map(|n| (prop::collection::vec(-10.0..10.0f64, n), prop::collection::vec(-10.0..10.0f64, n)))
            .prop_filter("x and y vary", |(x, y)| x.iter().any(|&v| (v - x[0]).abs() > 1e-3) && y.iter().any(|&v| (v - y[0]).abs() > 1e-3)),
        x0 in -20.0..20.0f64,
        conf in 0.5..0.999f64,
    ) {
        let (x, y) = xy;
        let fit = linear_fit(&x, &y).unwrap();
        let (f, lo, up) = fit.confidence_band(x0, conf).unwrap();
        let (_, lo_m, up_m) = fit.confidence_band(fit.x_mean, conf).unwrap();
        prop_assert!(lo <= f && f <= up);
        prop_assert!(((up - f) - (f - lo)).abs() <= 1e-9 * (1.0 + f.abs()));
        prop_assert!(up - lo >= (up_m - lo_m) * (1.0 - 1e-12));
        // A wider level gives a wider band.
        let (_, lo2, up2) = fit.confidence_band(x0, (conf + 1.0) / 2.0).unwrap();
        prop_assert!(up2 - lo2 >= up - lo);
    }
}
