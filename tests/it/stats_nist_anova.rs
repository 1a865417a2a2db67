//! NIST StRD one-way ANOVA datasets (SiRstv, SmLs01–09, AtmWtAg) against their
//! certified values. The .dat files are copied unchanged to tests/fixtures/nist_strd/
//! from https://www.itl.nist.gov/div898/strd/anova/anova.html and parsed here.
//!
//! Accuracy is the NIST log relative error LRE = −log10(|x − c|/|c|) (capped at 15),
//! i.e. the number of correct significant digits.
//!
//! * Lower and average difficulty (SiRstv, SmLs01–06, AtmWtAg): F, SS_between,
//!   SS_within (and MS, R² = η², residual SD = √MS_within) to at least 9 digits.
//! * Higher difficulty (SmLs07–09, 13 constant leading digits such as
//!   1000000000000.4): the decimal data are not representable in binary, so no
//!   double-precision program can get 9 digits. tests/reference/nist_anova.py measures
//!   (SciPy 1.17.1):
//!
//!   | dataset | SciPy f_oneway F | exact on the doubles: F / SS_between / SS_within |
//!   |---------|------------------|---------------------------------------------------|
//!   | SmLs07  | 4.41             | 4.41 / 4.03 / 4.26                                |
//!   | SmLs08  | 4.19             | 4.19 / 3.92 / 4.26                                |
//!   | SmLs09  | 4.17             | 4.17 / 3.91 / 4.26                                |
//!
//!   SciPy returns F only, so its sums of squares cannot be measured. Required here:
//!   F at least SciPy's LRE (above), and F and both sums of squares at least the LRE of
//!   exact rational arithmetic on the same doubles minus 0.01 digit, i.e. every digit
//!   the input carries.

use std::path::Path;
use study::stats::anova::one_way_anova;

struct Certified {
    df1: f64,
    df2: f64,
    ss_between: f64,
    ss_within: f64,
    ms_between: f64,
    ms_within: f64,
    f: f64,
    r_squared: f64,
    resid_sd: f64,
}

/// Parses a NIST StRD ANOVA .dat file: certified values from the "Between" / "Within" /
/// "Certified R-Squared" / "Standard Deviation" lines, data (group, response) from the
/// line range given in the header ("Data (lines A to B)").
fn parse(path: &Path) -> (Certified, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let header =
        lines.iter().find(|l| l.trim_start().starts_with("Data") && l.contains("(lines")).expect("data line range");
    let range: Vec<usize> =
        header.split(|c: char| !c.is_ascii_digit()).filter(|s| !s.is_empty()).map(|s| s.parse().unwrap()).collect();
    let (first, last) = (range[0], range[1]);
    let nums = |l: &str| -> Vec<f64> { l.split_whitespace().filter_map(|t| t.parse::<f64>().ok()).collect() };
    let mut between = None;
    let mut within = None;
    let mut r_squared = None;
    let mut resid_sd = None;
    for l in &lines[..first - 1] {
        let t = l.trim_start();
        if t.starts_with("Between") {
            between = Some(nums(t));
        } else if t.starts_with("Within") {
            within = Some(nums(t));
        } else if t.starts_with("Certified R-Squared") {
            r_squared = nums(t).last().copied();
        } else if t.starts_with("Standard Deviation") {
            resid_sd = nums(t).last().copied();
        }
    }
    let b = between.expect("Between line");
    let w = within.expect("Within line");
    let cert = Certified {
        df1: b[b.len() - 4],
        ss_between: b[b.len() - 3],
        ms_between: b[b.len() - 2],
        f: b[b.len() - 1],
        df2: w[w.len() - 3],
        ss_within: w[w.len() - 2],
        ms_within: w[w.len() - 1],
        r_squared: r_squared.expect("R-squared"),
        resid_sd: resid_sd.expect("residual SD"),
    };
    let mut groups: Vec<Vec<f64>> = Vec::new();
    for l in &lines[first - 1..last] {
        let v = nums(l);
        assert_eq!(v.len(), 2, "{}: bad data line {l:?}", path.display());
        let g = v[0] as usize;
        if groups.len() < g {
            groups.resize(g, Vec::new());
        }
        groups[g - 1].push(v[1]);
    }
    (cert, groups)
}

fn lre(x: f64, c: f64) -> f64 {
    if x == c {
        15.0
    } else {
        (-((x - c).abs() / c.abs()).log10()).min(15.0)
    }
}

fn dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/nist_strd"))
}

#[test]
fn lower_and_average_difficulty_nine_digits() {
    for name in ["SiRstv", "SmLs01", "SmLs02", "SmLs03", "AtmWtAg", "SmLs04", "SmLs05", "SmLs06"] {
        let (c, groups) = parse(&dir().join(format!("{name}.dat")));
        let refs: Vec<&[f64]> = groups.iter().map(|g| g.as_slice()).collect();
        let r = one_way_anova(&refs).unwrap();
        assert_eq!((r.df1, r.df2), (c.df1, c.df2), "{name} df");
        let digits = [
            ("F", lre(r.f, c.f)),
            ("SS_between", lre(r.ss_between, c.ss_between)),
            ("SS_within", lre(r.ss_within, c.ss_within)),
            ("MS_between", lre(r.ms_between, c.ms_between)),
            ("MS_within", lre(r.ms_within, c.ms_within)),
            ("R2", lre(r.eta_sq, c.r_squared)),
            ("resid_sd", lre(r.ms_within.sqrt(), c.resid_sd)),
        ];
        println!("{name:8} {}", digits.iter().map(|(k, d)| format!("{k} {d:.2}")).collect::<Vec<_>>().join("  "));
        for (what, d) in digits {
            assert!(d >= 9.0, "{name} {what}: only {d:.2} correct digits");
        }
    }
}

#[test]
fn higher_difficulty_as_good_as_scipy_and_the_input_allows() {
    // (dataset, SciPy's F LRE, exact-on-doubles LRE of F, SS_between, SS_within),
    // measured by tests/reference/nist_anova.py.
    let table =
        [("SmLs07", 4.41, 4.41, 4.03, 4.26), ("SmLs08", 4.19, 4.19, 3.92, 4.26), ("SmLs09", 4.17, 4.17, 3.91, 4.26)];
    for (name, scipy_f, exact_f, exact_ssb, exact_ssw) in table {
        let (c, groups) = parse(&dir().join(format!("{name}.dat")));
        let refs: Vec<&[f64]> = groups.iter().map(|g| g.as_slice()).collect();
        let r = one_way_anova(&refs).unwrap();
        let (f, ssb, ssw) = (lre(r.f, c.f), lre(r.ss_between, c.ss_between), lre(r.ss_within, c.ss_within));
        println!("{name}: F {f:.2} (SciPy {scipy_f}), SS_between {ssb:.2}, SS_within {ssw:.2}");
        assert!(f >= scipy_f - 0.005, "{name} F: {f:.2} digits < SciPy's {scipy_f}");
        assert!(f >= exact_f - 0.01, "{name} F: {f:.2} digits < {exact_f}");
        assert!(ssb >= exact_ssb - 0.01, "{name} SS_between: {ssb:.2} digits < {exact_ssb}");
        assert!(ssw >= exact_ssw - 0.01, "{name} SS_within: {ssw:.2} digits < {exact_ssw}");
    }
}
