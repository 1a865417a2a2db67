"""Generates tests/fixtures/paired_effsize.json, the reference values for
`paired_effect_sizes` in src/stats/ttest.rs (checked by tests/it/stats_realdata.rs).

    python3 tests/reference/paired_effsize.py      # from the crate root

Data: the paired example of pingouin's documentation, the complete pairs of
`Before` and `1 week` in pingouin's `rm_anova_wide` data set, and generated pairs (fixed numpy seeds): n = 2 to
500, small and large, positive and negative effects, Likert ties, offsets of 1e6 and
1e9 with spreads of order 1, tiny and huge units (powers of two).

Expected values (for the stored doubles):
  - d_z = mean(a - b) / sd(a - b), d_av = (mean a - mean b) / sqrt((var a + var b) / 2),
    g_av = d_av * (1 - 3 / (8 n - 9)), from exact rational means and variances
    (fractions.Fraction) with mpmath at 50 digits;
  - d_z interval: d_z -/+ t.ppf((1 + c)/2, n - 1) * sqrt(1/n + d_z^2 / (2 n)) (pingouin's
    compute_esci for paired / one-sample d), the quantile from scipy, the rest mpmath.
Every case is cross-checked against pingouin.compute_effsize(paired=True) with eftype
"cohen_dz", "cohen" (d_av) and "hedges" (g_av), and pingouin.compute_esci(stat=d_z,
nx=n, ny=n, paired=True, eftype="cohen", decimals=15): the script stops on a relative
difference above 1e-9. pingouin is given the data with any offset subtracted and unit
divided out (exact), as its float arithmetic loses digits on 1e9 + O(1).
"""

from fractions import Fraction

import mpmath
import numpy as np
import pingouin
import scipy
from scipy.stats import t as tdist
from realdata_common import mp, write_fixture

mpmath.mp.dps = 50


def var(xs):
    m = sum(xs) / len(xs)
    return sum((x - m) ** 2 for x in xs) / (len(xs) - 1)


def exact(a, b, conf):
    fa, fb = [Fraction(v) for v in a], [Fraction(v) for v in b]
    d = [x - y for x, y in zip(fa, fb)]
    n = len(d)
    mean_d = sum(d) / n
    d_z = mp(mean_d) / mpmath.sqrt(mp(var(d)))
    d_av = mp(mean_d) / mpmath.sqrt(mp((var(fa) + var(fb)) / 2))
    g_av = d_av * (1 - mpmath.mpf(3) / (8 * n - 9))
    crit = mpmath.mpf(float(tdist.ppf((1 + conf) / 2, n - 1)))
    se = mpmath.sqrt(mpmath.mpf(1) / n + d_z**2 / (2 * n))
    return {"n": n, "d_z": float(d_z), "d_z_ci_low": float(d_z - crit * se), "d_z_ci_high": float(d_z + crit * se),
            "d_av": float(d_av), "g_av": float(g_av)}


def cases():
    out = []

    def add(name, a, b, conf=0.95, shift=0.0, unit=1.0):
        a = [float(v) * unit + shift for v in a]
        b = [float(v) * unit + shift for v in b]
        for v in a + b:
            assert ((v - shift) / unit) * unit + shift == v, name
        out.append({"name": name, "a": a, "b": b, "conf_level": conf, "shift": shift, "unit": unit})

    add("pingouin_doc_example", [3, 4, 6, 7, 5, 6, 7, 3, 5, 4, 2], [4, 6, 6, 7, 6, 5, 5, 2, 3, 4, 1])
    wide = pingouin.read_dataset("rm_anova_wide")[["Before", "1 week"]].dropna()
    add("pingouin_rm_anova_wide_before_1week", wide["Before"].tolist(), wide["1 week"].tolist())
    rng = np.random.default_rng(2013)

    def gen(n, effect, rho=0.5, likert=None, decimals=2):
        while True:
            z1 = rng.standard_normal(n)
            z2 = rho * z1 + np.sqrt(1 - rho * rho) * rng.standard_normal(n)
            a, b = z1 + effect, z2
            if likert:
                a = np.clip(np.round(a + (likert + 1) / 2), 1, likert)
                b = np.clip(np.round(b + (likert + 1) / 2), 1, likert)
            else:
                a, b = np.round(a, decimals), np.round(b, decimals)
            if np.ptp(a - b) > 0:
                return a.tolist(), b.tolist()

    specs = [
        ("n2_minimal", 2, 0.5, {}), ("n3", 3, 0.8, {}), ("n4_negative", 4, -0.7, {}), ("n5", 5, 0.2, {}),
        ("n8_zero_effect", 8, 0.0, {}), ("n10", 10, 0.5, {}), ("n12_high_corr", 12, 0.3, {"rho": 0.95}),
        ("n15_negative_corr", 15, 0.4, {"rho": -0.6}), ("n20", 20, 1.0, {}), ("n30", 30, 0.3, {}),
        ("n50_large", 50, 2.0, {}), ("n100", 100, -0.25, {}), ("n500", 500, 0.1, {}),
        ("n6_huge_effect", 6, 8.0, {"rho": 0.9}), ("n25_uncorrelated", 25, 0.5, {"rho": 0.0}),
        ("n7_likert5", 7, 0.8, {"likert": 5}), ("n20_likert5", 20, 0.5, {"likert": 5}),
        ("n40_likert7", 40, -0.4, {"likert": 7}), ("n9_integers", 9, 1.5, {"decimals": 0}),
        ("n11_small_effect", 11, 0.05, {}), ("n60_likert5_negative", 60, -0.3, {"likert": 5}),
        ("n3_likert7", 3, 1.0, {"likert": 7}),
    ]
    for name, n, eff, kw in specs:
        a, b = gen(n, eff, **kw)
        add(name, a, b)
    for conf in (0.80, 0.90, 0.99):
        a, b = gen(14, 0.6)
        add(f"n14_conf{int(conf * 100)}", a, b, conf=conf)
    a, b = gen(12, 0.5)
    add("n12_offset_1e6", a, b, shift=1e6)
    a, b = gen(10, -0.8)
    add("n10_offset_1e9", a, b, shift=1e9)
    a, b = gen(15, 0.4, likert=5)
    add("n15_likert_offset_minus_1e6", a, b, shift=-1e6)
    a, b = gen(10, 0.5)
    add("n10_tiny_units", a, b, unit=2.0**-40)
    a, b = gen(10, 0.5)
    add("n10_huge_units", a, b, unit=2.0**50)
    a, b = gen(8, 0.7)
    add("n8_units_1e300", a, b, unit=2.0**1000)
    a, b = gen(8, 0.7)
    add("n8_units_1e-300", a, b, unit=2.0**-1000)
    return out


def main():
    cs = cases()
    fixture_cases = []
    rel = lambda x, y: abs(x - y) / abs(y) if y != 0 else abs(x)
    for case in cs:
        name, conf = case["name"], case["conf_level"]
        exp = exact(case["a"], case["b"], conf)
        a = (np.array(case["a"]) - case["shift"]) / case["unit"]
        b = (np.array(case["b"]) - case["shift"]) / case["unit"]
        dz = pingouin.compute_effsize(a, b, paired=True, eftype="cohen_dz")
        dav = pingouin.compute_effsize(a, b, paired=True, eftype="cohen")
        gav = pingouin.compute_effsize(a, b, paired=True, eftype="hedges")
        ci = pingouin.compute_esci(stat=exp["d_z"], nx=len(a), ny=len(b), paired=True, eftype="cohen",
                                   confidence=conf, decimals=15)
        for got, key in [(dz, "d_z"), (dav, "d_av"), (gav, "g_av"), (ci[0], "d_z_ci_low"), (ci[1], "d_z_ci_high")]:
            assert rel(got, exp[key]) <= 1e-9, (name, key, got, exp[key])
        fixture_cases.append({**case, "expected": exp,
                              "pingouin": {"cohen_dz": float(dz), "cohen": float(dav), "hedges": float(gav),
                                           "esci": [float(v) for v in ci]}})
    fixture = {
        "generated_by": "tests/reference/paired_effsize.py",
        "references": {
            "pingouin": pingouin.__version__, "scipy": scipy.__version__, "mpmath": mpmath.__version__,
            "expected": "exact rational means / variances, mpmath 50 digits, scipy t.ppf",
            "pingouin": "compute_effsize(paired=True, eftype=cohen_dz|cohen|hedges), compute_esci(paired=True)"
                        " on (x - shift) / unit",
        },
        "tolerance": {"statistic_rel": 1e-10},
        "cases": fixture_cases,
    }
    write_fixture("paired_effsize.json", fixture)


if __name__ == "__main__":
    main()
