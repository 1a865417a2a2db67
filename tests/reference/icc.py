"""Generates tests/fixtures/icc.json, the reference values for src/stats/icc.rs
(checked by tests/it/stats_realdata.rs).

    python3 tests/reference/icc.py      # from the crate root; needs Rscript with psych

Data: the Shrout & Fleiss (1979) table (6 targets x 4 judges), pingouin's `icc` data
set (8 wines x 4 judges), and generated targets x raters tables (fixed numpy seeds):
from 2 x 2 up to 200 x 3 and 10 x 12, continuous and Likert-rounded (ties), high and
near-zero / negative ICCs, rater bias, offsets of 1e6 and 1e9 with spreads of order 1,
tiny and huge units (powers of two).

Expected values (for the stored doubles):
  - mean squares MSB, MSJ, MSE, MSW from exact rational sums (fractions.Fraction);
    the six ICCs and the F ratios from them with mpmath at 50 digits;
  - p = scipy.stats.f.sf(F, df1, df2);
  - interval limits: the formulas of psych::ICC / pingouin.intraclass_corr (see
    src/stats/icc.rs) with mpmath arithmetic on scipy.stats.f.ppf quantiles, including
    the Satterthwaite df of the ICC2 interval.
Every case is cross-checked here against R psych::ICC(lmer = FALSE) (tests/reference/
icc.R) and pingouin.intraclass_corr: the script stops if ICC, F or p disagree beyond
1e-9 relative or an interval limit beyond 1e-9 (absolute; pingouin's are rounded to 2
decimals, checked to 0.005). psych and pingouin are given the data with any offset
subtracted and any power-of-two unit divided out (exact), since their least squares lose
digits on 1e9 + O(1).
"""

from fractions import Fraction

import mpmath
import numpy as np
import pandas as pd
import pingouin
import scipy
from scipy.stats import f as fdist
from realdata_common import mp, run_r, write_fixture

mpmath.mp.dps = 50
KINDS = ["ICC1", "ICC2", "ICC3", "ICC1k", "ICC2k", "ICC3k"]
# pingouin 0.7 labels the same six rows in McGraw & Wong's notation.
PINGOUIN_NAMES = ["ICC(1,1)", "ICC(A,1)", "ICC(C,1)", "ICC(1,k)", "ICC(A,k)", "ICC(C,k)"]


def exact(ratings, n, k, conf):
    x = [[Fraction(ratings[i * k + j]) for j in range(k)] for i in range(n)]
    g = sum(sum(r) for r in x) / (n * k)
    rm = [sum(r) / k for r in x]
    cm = [sum(x[i][j] for i in range(n)) / n for j in range(k)]
    ssb = k * sum((r - g) ** 2 for r in rm)
    ssj = n * sum((c - g) ** 2 for c in cm)
    sse = sum((x[i][j] - rm[i] - cm[j] + g) ** 2 for i in range(n) for j in range(k))
    dfb, dfj, dfe, dfw = n - 1, k - 1, (n - 1) * (k - 1), n * (k - 1)
    msb, msj, mse, msw = mp(ssb / dfb), mp(ssj / dfj), mp(sse / dfe), mp((ssj + sse) / dfw)
    icc = [
        (msb - msw) / (msb + (k - 1) * msw),
        (msb - mse) / (msb + (k - 1) * mse + k * (msj - mse) / n),
        (msb - mse) / (msb + (k - 1) * mse),
        (msb - msw) / msb,
        (msb - mse) / (msb + (msj - mse) / n),
        (msb - mse) / msb,
    ]
    f1, f3 = msb / msw, msb / mse
    p1, p3 = float(fdist.sf(float(f1), dfb, dfw)), float(fdist.sf(float(f3), dfb, dfe))
    q = 1 - (1 - conf) / 2
    def ppf(d1, d2):
        # scipy caps quantiles that overflow near 4.5e305 instead of returning inf (R's
        # qf gives Inf): beyond 1e300 the quantile is taken as +inf.
        v = float(fdist.ppf(q, d1, d2))
        return mpmath.inf if v > 1e300 else mpmath.mpf(v)
    f1l, f1u = f1 / ppf(dfb, dfw), f1 * ppf(dfw, dfb)
    f3l, f3u = f3 / ppf(dfb, dfe), f3 * ppf(dfe, dfb)
    lo = [None] * 6
    hi = [None] * 6
    lo[0], hi[0] = (f1l - 1) / (f1l + k - 1), (f1u - 1) / (f1u + k - 1)
    lo[2], hi[2] = (f3l - 1) / (f3l + k - 1), (f3u - 1) / (f3u + k - 1)
    lo[3], hi[3] = 1 - 1 / f1l, 1 - 1 / f1u
    lo[5], hi[5] = 1 - 1 / f3l, 1 - 1 / f3u
    icc2 = icc[1]
    fj = msj / mse
    a = n * (1 + (k - 1) * icc2) - k * icc2
    v = (k - 1) * (n - 1) * (k * icc2 * fj + a) ** 2 / ((n - 1) * k**2 * icc2**2 * fj**2 + a**2)
    fs, fss = ppf(n - 1, float(v)), ppf(float(v), n - 1)
    mix = k * msj + (k * n - k - n) * mse
    # psych's L and U divided through by the quantiles, so that an infinite quantile
    # (a tiny v, where R's qf gives Inf and psych NaN) gives the limit.
    lo[1] = n * (msb / fs - mse) / (mix + n * msb / fs)
    hi[1] = n * (msb - mse / fss) / (mix / fss + n * msb)
    step_up = lambda r: None if r is None or not mpmath.isfinite(r) or 1 + r * (k - 1) == 0 else r * k / (1 + r * (k - 1))
    lo[4], hi[4] = step_up(lo[1]), step_up(hi[1])
    def finite(v):
        return float(v) if v is not None and mpmath.isfinite(v) else None

    forms = []
    for j, kind in enumerate(KINDS):
        one = kind == "ICC1" or kind == "ICC1k"
        forms.append({"kind": kind, "icc": float(icc[j]), "F": float(f1 if one else f3),
                      "df1": float(dfb), "df2": float(dfw if one else dfe), "p": p1 if one else p3,
                      "ci_low": finite(lo[j]), "ci_high": finite(hi[j])})
    return {"forms": forms, "n_targets": n, "k_raters": k, "ms_targets": float(msb), "ms_raters": float(msj),
            "ms_error": float(mse), "ms_within": float(msw), "satterthwaite_df": float(v)}


def simulate(rng, n, k, target_sd=1.0, rater_sd=0.3, noise=1.0, likert=None, decimals=2):
    while True:
        t = target_sd * rng.standard_normal(n)
        b = rater_sd * rng.standard_normal(k)
        x = t[:, None] + b[None, :] + noise * rng.standard_normal((n, k))
        if likert:
            x = np.clip(np.round(x + (likert + 1) / 2), 1, likert)
        else:
            x = np.round(x, decimals)
        rows, cols = x.mean(axis=1), x.mean(axis=0)
        resid = x - rows[:, None] - cols[None, :] + x.mean()
        if np.ptp(rows) > 0 and np.abs(resid).max() > 1e-9:
            return [float(v) for v in x.ravel()]


def cases():
    out = []

    def add(name, ratings, n, k, conf=0.95, shift=0.0, unit=1.0):
        ratings = [float(v) * unit + shift for v in ratings]
        back = [(v - shift) / unit for v in ratings]
        assert all(b * unit + shift == v for b, v in zip(back, ratings)), name
        out.append({"name": name, "ratings": ratings, "n": n, "k": k, "conf_level": conf,
                    "shift": shift, "unit": unit})

    sf = [9, 2, 5, 8, 6, 1, 3, 2, 8, 4, 6, 8, 7, 1, 2, 6, 10, 5, 6, 9, 6, 2, 4, 7]
    add("shrout_fleiss_1979_table2", sf, 6, 4)
    add("shrout_fleiss_1979_conf90", sf, 6, 4, conf=0.90)
    wine = pingouin.read_dataset("icc").pivot_table(index="Wine", columns="Judge", values="Scores")
    add("pingouin_icc_wine", wine.to_numpy().ravel().tolist(), wine.shape[0], wine.shape[1])

    rng = np.random.default_rng(19791979)
    specs = [
        ("n2_k2_minimal", 2, 2, {}),
        ("n3_k2", 3, 2, {}),
        ("n5_k3", 5, 3, {}),
        ("n8_k4_high", 8, 4, {"target_sd": 3.0, "noise": 0.5}),
        ("n10_k3_near_zero", 10, 3, {"target_sd": 0.05}),
        ("n6_k5_negative", 6, 5, {"target_sd": 0.0}),
        ("n12_k2_rater_bias", 12, 2, {"rater_sd": 2.0}),
        ("n15_k6", 15, 6, {}),
        ("n20_k3_conf99", 20, 3, {}, 0.99),
        ("n30_k4", 30, 4, {}),
        ("n50_k2", 50, 2, {"target_sd": 2.0}),
        ("n200_k3", 200, 3, {}),
        ("n10_k12_many_raters", 10, 12, {}),
        ("n4_k8", 4, 8, {"target_sd": 2.0}),
        ("n7_k3_likert5", 7, 3, {"likert": 5}),
        ("n25_k4_likert5", 25, 4, {"likert": 5}),
        ("n12_k5_likert7", 12, 5, {"likert": 7, "target_sd": 1.5}),
        ("n40_k2_likert7", 40, 2, {"likert": 7}),
        ("n9_k3_integers", 9, 3, {"decimals": 0, "target_sd": 3.0}),
        ("n11_k4_conf80", 11, 4, {}, 0.80),
        ("n6_k3_no_rater_effect", 6, 3, {"rater_sd": 0.0}),
        ("n16_k4_large_rater_effect", 16, 4, {"rater_sd": 5.0}),
        ("n5_k2_strong", 5, 2, {"target_sd": 10.0, "noise": 0.2}),
        ("n100_k5", 100, 5, {"target_sd": 0.7}),
        ("n3_k10", 3, 10, {}),
    ]
    for spec in specs:
        name, n, k, kw = spec[:4]
        conf = spec[4] if len(spec) > 4 else 0.95
        add(name, simulate(rng, n, k, **kw), n, k, conf=conf)
    add("n10_k3_offset_1e6", simulate(rng, 10, 3), 10, 3, shift=1e6)
    add("n8_k4_offset_1e9", simulate(rng, 8, 4, target_sd=2.0), 8, 4, shift=1e9)
    add("n12_k3_offset_minus_1e6_likert", simulate(rng, 12, 3, likert=5), 12, 3, shift=-1e6)
    add("n10_k3_tiny_units", simulate(rng, 10, 3), 10, 3, unit=2.0**-40)
    add("n10_k3_huge_units", simulate(rng, 10, 3), 10, 3, unit=2.0**50)
    add("n6_k3_units_1e150", simulate(rng, 6, 3), 6, 3, unit=2.0**500)
    return out


def main():
    cs = cases()
    r_out = run_r("icc.R", {"cases": cs})
    fixture_cases = []
    for case, ref in zip(cs, r_out["cases"]):
        name = case["name"]
        assert name == ref["name"]
        n, k, conf = case["n"], case["k"], case["conf_level"]
        exp = exact(case["ratings"], n, k, conf)
        rel = lambda a, b: abs(a - b) / abs(b) if b != 0 else abs(a)
        unit2 = case["unit"] ** 2
        for j, form in enumerate(exp["forms"]):
            for key, rk in [("icc", "icc"), ("F", "F"), ("p", "p")]:
                assert rel(ref[rk][j], form[key]) <= 1e-9, (name, form["kind"], key, ref[rk][j], form[key])
            assert ref["df1"][j] == form["df1"] and ref["df2"][j] == form["df2"], name
            for lim, rk in [("ci_low", "lower"), ("ci_high", "upper")]:
                rv = ref[rk][j]
                if form[lim] is None or not isinstance(rv, (int, float)):
                    # psych: NaN / Inf (jsonlite writes them as strings). Allowed only for
                    # the ICC2 forms' lower limit when R's qf overflowed (v tiny): there
                    # the expected value is the limit (ICC2) or undefined (ICC2k).
                    assert form["kind"] in ("ICC2", "ICC2k") and lim == "ci_low", (name, form["kind"], lim, rv)
                    assert exp["satterthwaite_df"] < 0.01 and not isinstance(rv, (int, float)), (name, rv)
                else:
                    assert isinstance(rv, (int, float)), (name, form["kind"], lim, rv, form[lim])
                    assert abs(rv - form[lim]) <= 1e-9, (name, form["kind"], lim, rv, form[lim])
        for v, key in zip(ref["ms"], ["ms_targets", "ms_raters", "ms_error"]):
            assert rel(v * unit2, exp[key]) <= 1e-9, (name, key, v * unit2, exp[key])
        # pingouin, on the same shifted / unit-free data as psych.
        x = (np.array(case["ratings"]) - case["shift"]) / case["unit"]
        long = pd.DataFrame({"t": np.repeat(np.arange(n), k), "r": np.tile(np.arange(k), n), "y": x})
        if n * k < 5:  # pingouin's anova needs 5 values; psych and the exact values still apply
            pingouin_checked = False
        else:
            pingouin_checked = True
            pg = pingouin.intraclass_corr(data=long, targets="t", raters="r", ratings="y").set_index("Type")
            ci_col = [c for c in pg.columns if c.startswith("CI")][0]
            for form, pg_name in zip(exp["forms"], PINGOUIN_NAMES):
                row = pg.loc[pg_name]
                assert rel(row["ICC"], form["icc"]) <= 1e-9, (name, "pingouin", form["kind"], row["ICC"], form["icc"])
                assert rel(row["F"], form["F"]) <= 1e-9, (name, "pingouin F", form["kind"])
                assert rel(row["pval"], form["p"]) <= 1e-8, (name, "pingouin p", form["kind"])
                if conf == 0.95 and form["ci_low"] is not None and form["ci_high"] is not None:
                    lo, hi = row[ci_col]
                    assert abs(lo - form["ci_low"]) <= 0.005 + 1e-12 and abs(hi - form["ci_high"]) <= 0.005 + 1e-12, (
                        name, "pingouin CI", form["kind"], row[ci_col], form["ci_low"], form["ci_high"])
        fixture_cases.append({**case, "expected": exp, "pingouin_checked": pingouin_checked,
                              "psych": {"icc": ref["icc"], "F": ref["F"], "p": ref["p"],
                                        "lower": ref["lower"], "upper": ref["upper"]}})
    fixture = {
        "generated_by": "tests/reference/icc.py (calls tests/reference/icc.R)",
        "references": {
            "R": r_out["R_version"], "psych": r_out["psych_version"], "pingouin": pingouin.__version__,
            "scipy": scipy.__version__, "mpmath": mpmath.__version__,
            "expected": "exact rational mean squares, mpmath ICC/F/limits on scipy f.ppf quantiles, scipy f.sf p",
            "psych": "psych::ICC(x, lmer = FALSE, alpha = 1 - conf_level) on (ratings - shift) / unit",
            "layout": "ratings row-major: n targets (rows) x k raters (columns)",
        },
        "tolerance": {"statistic_rel": 1e-10, "p_rel": 1e-8},
        "cases": fixture_cases,
    }
    write_fixture("icc.json", fixture)


if __name__ == "__main__":
    main()
