//! Values printed in the handover paper, reproduced from the reported statistics.

/// Table III (within-subjects, n = 15, k = 4): per metric the Greenhouse–Geisser
/// corrected df, F and p. The test checks that `f_sf(F, df1, df2)` reproduces each
/// printed p as closely as the rounding of the printed numbers allows.
///
/// Tolerance and why: F and both df are printed with two decimals, so the true values
/// lie within ±0.005 of the printed ones, and p is printed with three decimals, so the
/// true p lies within ±0.0005 of the printed one. For each row the test evaluates
/// f_sf on an 11 × 11 × 11 grid over F ± 0.005, df1 ± 0.005, df2 ± 0.005 (corners
/// included; p changes by at most a few 1e-3 over the box, smoothly) and requires the
/// printed p within [min − 0.0005, max + 0.0005].
/// df1 and df2 are treated as independent although both are ε_GG times (3, 42).
///
/// All eleven rows reproduce. The tightest is metric 4, (2.44, 34.13) F = 5.76,
/// printed p = .005: the attainable range is [0.00445, 0.00453], so the printed value
/// is consistent only through its own rounding (0.0045 rounds half up to .005).
mod within_subjects_f {
    use study::stats::distributions::f_sf;

    /// (df1_gg, df2_gg, F, p) as printed, in table order.
    const TABLE_III: [(f64, f64, f64, f64); 11] = [
        (2.28, 31.98, 1.64, 0.208),
        (2.20, 30.77, 1.54, 0.230),
        (2.40, 33.58, 4.97, 0.009),
        (2.44, 34.13, 5.76, 0.005),
        (2.31, 32.34, 0.46, 0.664),
        (2.16, 30.22, 4.94, 0.012),
        (2.04, 28.51, 2.06, 0.145),
        (2.59, 36.22, 2.59, 0.075),
        (2.41, 33.74, 2.87, 0.061),
        (1.61, 22.56, 0.30, 0.697),
        (2.41, 33.75, 3.35, 0.039),
    ];

    /// Half a unit of the last printed digit of F and df (two decimals).
    const HALF_STAT: f64 = 0.005;
    /// Half a unit of the last printed digit of p (three decimals).
    const HALF_P: f64 = 0.0005;

    fn p_range(df1: f64, df2: f64, f: f64) -> (f64, f64) {
        const STEPS: i32 = 10;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=STEPS {
            for j in 0..=STEPS {
                for l in 0..=STEPS {
                    let at = |s: i32| HALF_STAT * (2.0 * s as f64 / STEPS as f64 - 1.0);
                    let p = f_sf(f + at(i), df1 + at(j), df2 + at(l)).unwrap();
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        (lo, hi)
    }

    #[test]
    fn table_iii_gg_corrected_p_values() {
        let mut bad = Vec::new();
        for (row, &(df1, df2, f, p)) in TABLE_III.iter().enumerate() {
            let (lo, hi) = p_range(df1, df2, f);
            let at = f_sf(f, df1, df2).unwrap();
            println!("row {:2}: F({df1}, {df2}) = {f}: p = {at:.5}, range [{lo:.5}, {hi:.5}], printed {p}", row + 1);
            if !(lo - HALF_P <= p && p <= hi + HALF_P) {
                bad.push(format!("row {}: printed p {p} outside [{lo:.5}, {hi:.5}] ± {HALF_P}", row + 1));
            }
        }
        assert!(bad.is_empty(), "{}", bad.join("\n"));
    }
}
