//! APA-style result strings (Publication Manual of the American
//! Psychological Association, 7th ed., §6.36–6.46): `t(22.41) = −1.38, p = .183`.
//!
//! Conventions used throughout:
//! * negative numbers carry the minus sign U+2212 (−), not a hyphen; a value
//!   that rounds to zero is printed without sign;
//! * statistics have two decimals, rounded half away from zero;
//! * degrees of freedom are printed as integers when whole (within 1e-8) and
//!   with two decimals otherwise (Welch, Greenhouse–Geisser);
//! * p has three decimals and no leading zero; p < .001 is printed as
//!   `p < .001` and p ≥ .9995 (which would round to 1.000) as `p > .999`;
//! * non-finite numbers are printed as `NA`.

/// `t(df) = t, p = …`, e.g. `t(22.41) = −1.38, p = .183` or `t(14) = 2.10, p = .054`.
pub fn apa_t(t: f64, df: f64, p: f64) -> String {
    format!("t({}) = {}, {}", fmt_df(df), fmt_fixed(t, 2), apa_p(p))
}

/// `F(df1, df2) = F, p = …`, e.g. `F(2.28, 31.98) = 1.64, p = .208` or `F(3, 42) = 4.97, p = .005`.
pub fn apa_f(f: f64, df1: f64, df2: f64, p: f64) -> String {
    format!("F({}, {}) = {}, {}", fmt_df(df1), fmt_df(df2), fmt_fixed(f, 2), apa_p(p))
}

/// `p = .183`, `p < .001` or `p > .999` (see the module documentation).
pub fn apa_p(p: f64) -> String {
    if !p.is_finite() {
        return "p = NA".to_string();
    }
    if p < 0.001 {
        return "p < .001".to_string();
    }
    let k = (p * 1000.0).round();
    if k >= 1000.0 {
        return "p > .999".to_string();
    }
    format!("p = .{:03}", k as u32)
}

/// Significance stars: `***` for p < .001, `**` for p < .01, `*` for p < .05,
/// and the empty string otherwise (callers print `ns` where they want it).
pub fn stars(p: f64) -> &'static str {
    if p < 0.001 {
        "***"
    } else if p < 0.01 {
        "**"
    } else if p < 0.05 {
        "*"
    } else {
        ""
    }
}

/// The significance column of a table: [`stars`] for p < .05, `ns` for a
/// p ≥ .05, and `NA` for a p that is not a number (a test that could not be
/// computed is not "not significant"). The CSV tables, the console summary
/// and the report all print this.
pub fn sig(p: f64) -> &'static str {
    match stars(p) {
        "" if p.is_finite() => "ns",
        "" => "NA",
        s => s,
    }
}

/// Degrees of freedom: integer when whole (relative tolerance 1e-8), else two decimals.
fn fmt_df(df: f64) -> String {
    if !df.is_finite() {
        return "NA".to_string();
    }
    let r = df.round();
    if (df - r).abs() <= 1e-8 * r.abs().max(1.0) {
        fmt_fixed(r, 0)
    } else {
        fmt_fixed(df, 2)
    }
}

/// `x` with `decimals` decimals, rounded half away from zero, U+2212 for
/// negative values, no sign when the rounded value is zero.
pub fn fmt_fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return "NA".to_string();
    }
    let scale = 10f64.powi(decimals as i32);
    let r = (x.abs() * scale).round() / scale;
    let body = format!("{r:.decimals$}");
    if x < 0.0 && r != 0.0 {
        format!("\u{2212}{body}")
    } else {
        body
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_strings() {
        assert_eq!(apa_t(-1.375, 22.414, 0.1827), "t(22.41) = \u{2212}1.38, p = .183");
        assert_eq!(apa_t(2.1, 14.0, 0.0543), "t(14) = 2.10, p = .054");
        assert_eq!(apa_t(0.456, 13.999_999_999_9, 0.65), "t(14) = 0.46, p = .650");
        assert_eq!(apa_t(-0.004, 10.5, 0.99), "t(10.50) = 0.00, p = .990");
        assert_eq!(apa_t(f64::NAN, 3.0, f64::NAN), "t(3) = NA, p = NA");
    }

    #[test]
    fn f_strings() {
        assert_eq!(apa_f(1.64, 2.28, 31.98, 0.208), "F(2.28, 31.98) = 1.64, p = .208");
        assert_eq!(apa_f(4.97, 3.0, 42.0, 0.0049), "F(3, 42) = 4.97, p = .005");
        assert_eq!(apa_f(25.3, 1.0, 14.0, 0.000_17), "F(1, 14) = 25.30, p < .001");
    }

    #[test]
    fn p_rounding_edges() {
        assert_eq!(apa_p(0.0005), "p < .001");
        assert_eq!(apa_p(0.000_999_9), "p < .001");
        assert_eq!(apa_p(0.001), "p = .001");
        assert_eq!(apa_p(0.0015), "p = .002");
        assert_eq!(apa_p(0.0625), "p = .063"); // exact binary tie, rounded up
        assert_eq!(apa_p(0.04999), "p = .050");
        assert_eq!(apa_p(0.9994), "p = .999");
        assert_eq!(apa_p(0.9995), "p > .999");
        assert_eq!(apa_p(0.9999), "p > .999");
        assert_eq!(apa_p(1.0), "p > .999");
        assert_eq!(apa_p(0.0), "p < .001");
    }

    #[test]
    fn stars_thresholds() {
        assert_eq!(stars(0.0009), "***");
        assert_eq!(stars(0.001), "**");
        assert_eq!(stars(0.0099), "**");
        assert_eq!(stars(0.01), "*");
        assert_eq!(stars(0.0499), "*");
        assert_eq!(stars(0.05), "");
        assert_eq!(stars(0.5), "");
        assert_eq!(stars(f64::NAN), "");
    }

    #[test]
    fn sig_column() {
        assert_eq!(sig(0.2), "ns");
        assert_eq!(sig(1.0), "ns");
        assert_eq!(sig(0.004), "**");
        assert_eq!(sig(f64::NAN), "NA");
        assert_eq!(sig(f64::INFINITY), "NA");
    }

    #[test]
    fn two_decimal_rounding() {
        assert_eq!(fmt_fixed(2.125, 2), "2.13"); // exact tie in binary, away from zero
        assert_eq!(fmt_fixed(-2.125, 2), "\u{2212}2.13");
        assert_eq!(fmt_fixed(1.005, 2), "1.00"); // 1.005 is 1.00499999… in binary
        assert_eq!(fmt_fixed(-0.0, 2), "0.00");
    }
}
