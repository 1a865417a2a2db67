"""Generates tests/fixtures/alpha_realdata.json: more data sets for Cronbach's alpha
(src/stats/reliability.rs), beyond tests/fixtures/reliability.json, on the kinds of
data real questionnaires give: very small n, many ties, a single Likert point apart,
offsets of 1e6 and 1e9, tiny and huge units (powers of two), pingouin's
`cronbach_alpha` questionnaire. Checked by tests/it/stats_realdata.rs.

    python3 tests/reference/alpha_realdata.py      # from the crate root; needs Rscript

Expected values (for the stored doubles), from the exact rational covariance matrix
(fractions.Fraction) with mpmath at 40 digits: alpha, standardised alpha, alpha if
each item is deleted, corrected item-total correlations; the Feldt interval
1 - (1 - alpha) * F quantiles (scipy.stats.f.isf) as pingouin.cronbach_alpha, unrounded.
Cross-checks (the script stops beyond 1e-9 relative): R psych::alpha through
tests/reference/reliability.R, and pingouin.cronbach_alpha (alpha, and its interval to
its 3 decimals). Both are given the items with any offset subtracted and unit divided
out (exact in doubles), because their sums of squares lose digits on 1e9 + O(1).
"""

from fractions import Fraction

import mpmath
import numpy as np
import pandas as pd
import pingouin
import scipy
from scipy.stats import f as fdist
from realdata_common import mp, one_factor_items, run_r, write_fixture

mpmath.mp.dps = 40


def exact(items, conf):
    k, n = len(items), len(items[0])
    fr = [[Fraction(v) for v in item] for item in items]
    cen = []
    for v in fr:
        m = sum(v) / n
        cen.append([x - m for x in v])
    c = [[mp(sum(a * b for a, b in zip(cen[i], cen[j])) / (n - 1)) for j in range(k)] for i in range(k)]

    def alpha_of(keep):
        kk = len(keep)
        total = sum(c[i][j] for i in keep for j in keep)
        return kk / mpmath.mpf(kk - 1) * (1 - sum(c[i][i] for i in keep) / total)

    allk = list(range(k))
    alpha = alpha_of(allk)
    rbar = sum(c[i][j] / mpmath.sqrt(c[i][i] * c[j][j]) for i in range(k) for j in range(i + 1, k)) / (k * (k - 1) / 2)
    alpha_std = k * rbar / (1 + (k - 1) * rbar)
    aid, itc = [], []
    for i in allk:
        rest = [j for j in allk if j != i]
        v_rest = sum(c[a][b] for a in rest for b in rest)
        itc.append(float(sum(c[i][j] for j in rest) / mpmath.sqrt(c[i][i] * v_rest)))
        if k > 2:
            aid.append(float(alpha_of(rest)))
    df1, df2 = n - 1, (n - 1) * (k - 1)
    lo = 1 - (1 - alpha) * mpmath.mpf(float(fdist.isf((1 - conf) / 2, df1, df2)))
    hi = 1 - (1 - alpha) * mpmath.mpf(float(fdist.isf((1 + conf) / 2, df1, df2)))
    return {"alpha": float(alpha), "alpha_std": float(alpha_std), "k": k, "n": n, "ci_low": float(lo),
            "ci_high": float(hi), "alpha_if_deleted": aid, "item_total_corrected": itc}


def totals_vary(items):
    """The total and every leave-one-out total vary (alpha and r.drop are defined)."""
    total = np.sum(items, axis=0)
    return np.ptp(total) > 0 and all(np.ptp(total - v) > 0 for v in items)


def simulate(rng, n, loadings, **kw):
    return one_factor_items(rng, n, loadings, accept=totals_vary, **kw)


def cases():
    out = []

    def add(name, items, conf=0.95, shift=0.0, unit=1.0):
        items = [[v * unit + shift for v in item] for item in items]
        for item in items:
            assert all(((v - shift) / unit) * unit + shift == v for v in item), name
        out.append({"name": name, "items": items, "conf_level": conf, "shift": shift, "unit": unit})

    ca = pingouin.read_dataset("cronbach_alpha").pivot(index="Subj", columns="Items", values="Scores").dropna()
    add("pingouin_cronbach_alpha_questionnaire", [ca[c].astype(float).tolist() for c in ca.columns])
    rng = np.random.default_rng(1951)
    specs = [
        ("k2_n3_minimal", 3, [0.8, 0.8], {"likert": 5}), ("k3_n3", 3, [0.7, 0.7, 0.7], {}),
        ("k3_n4_likert5", 4, [0.8, 0.7, 0.8], {"likert": 5}), ("k4_n5_likert3", 5, [0.8, 0.8, 0.7, 0.8], {"likert": 3}),
        ("k5_n6_likert5", 6, [0.7] * 5, {"likert": 5}), ("k2_n50", 50, [0.6, 0.7], {}),
        ("k3_n20_likert2_binary", 20, [0.8, 0.7, 0.8], {"likert": 2}), ("k4_n30_likert4", 30, [0.6] * 4, {"likert": 4}),
        ("k6_n40_likert5", 40, [0.7, 0.6, 0.5, 0.6, 0.7, 0.5], {"likert": 5}),
        ("k8_n60_likert7", 60, [0.6] * 8, {"likert": 7}), ("k10_n100_likert5", 100, [0.5] * 10, {"likert": 5}),
        ("k15_n150_likert5", 150, [0.55] * 15, {"likert": 5}), ("k20_n300", 300, [0.5] * 20, {}),
        ("k3_n500_continuous", 500, [0.7, 0.6, 0.5], {}), ("k4_n25_weak", 25, [0.3, 0.2, 0.3, 0.25], {}),
        ("k5_n30_strong", 30, [0.95, 0.9, 0.92, 0.9, 0.93], {}), ("k4_n12_integers", 12, [0.8] * 4, {"decimals": 0}),
        ("k6_n18_likert7", 18, [0.8, 0.7, 0.6, 0.7, 0.8, 0.6], {"likert": 7}),
        ("k3_n40_one_negative", 40, [0.8, 0.7, -0.5], {}), ("k5_n45_likert5_conf90", 45, [0.6] * 5, {"likert": 5}),
    ]
    for name, n, lam, kw in specs:
        conf = 0.90 if name.endswith("conf90") else 0.95
        add(name, simulate(rng, n, lam, **kw), conf=conf)
    add("k4_n20_conf99", simulate(rng, 20, [0.7] * 4), conf=0.99)
    add("k4_n20_conf80", simulate(rng, 20, [0.7] * 4), conf=0.80)
    add("k5_n30_offset_1e6", simulate(rng, 30, [0.7] * 5), shift=1e6)
    add("k4_n25_offset_1e9", simulate(rng, 25, [0.7, 0.6, 0.8, 0.7]), shift=1e9)
    add("k6_n40_likert_offset_minus_1e6", simulate(rng, 40, [0.6] * 6, likert=5), shift=-1e6)
    add("k4_n20_tiny_units", simulate(rng, 20, [0.7] * 4), unit=2.0**-40)
    add("k4_n20_huge_units", simulate(rng, 20, [0.7] * 4), unit=2.0**50)
    add("k4_n20_units_1e300", simulate(rng, 20, [0.7] * 4), unit=2.0**1000)
    add("k4_n20_units_1e-300", simulate(rng, 20, [0.7] * 4), unit=2.0**-1000)
    return out


def main():
    cs = cases()
    unit_free = [{"name": c["name"], "items": [[(v - c["shift"]) / c["unit"] for v in item] for item in c["items"]],
                  "scale": [1.0, 5.0], "reverse": []} for c in cs]
    r_out = run_r("reliability.R", {"cases": unit_free})
    rel = lambda a, b: abs(a - b) / abs(b) if b != 0 else abs(a)
    fixture_cases = []
    for case, uf, ref in zip(cs, unit_free, r_out["cases"]):
        name, conf = case["name"], case["conf_level"]
        assert name == ref["name"]
        exp = exact(case["items"], conf)
        for key in ("alpha", "alpha_std"):
            assert rel(ref[key], exp[key]) <= 1e-9, (name, key, ref[key], exp[key])
        for key in ("alpha_if_deleted", "item_total_corrected"):
            assert len(ref[key]) == len(exp[key]), (name, key)
            for a, b in zip(ref[key], exp[key]):
                assert rel(a, b) <= 1e-9, (name, key, a, b)
        df = pd.DataFrame({f"item{j + 1}": v for j, v in enumerate(uf["items"])})
        a_pg, ci_pg = pingouin.cronbach_alpha(data=df, ci=conf)
        assert rel(a_pg, exp["alpha"]) <= 1e-9, (name, a_pg, exp["alpha"])
        assert np.allclose(np.round([exp["ci_low"], exp["ci_high"]], 3), ci_pg, rtol=0, atol=1e-12), (name, ci_pg)
        fixture_cases.append({**case, "expected": exp,
                              "psych": {k_: ref[k_] for k_ in ("alpha", "alpha_std", "alpha_if_deleted",
                                                               "item_total_corrected")},
                              "pingouin": {"alpha": float(a_pg), "ci_rounded": [float(v) for v in ci_pg]}})
    write_fixture("alpha_realdata.json", {
        "generated_by": "tests/reference/alpha_realdata.py (calls tests/reference/reliability.R)",
        "references": {
            "R": r_out["R_version"], "psych": r_out["psych_version"], "pingouin": pingouin.__version__,
            "scipy": scipy.__version__, "mpmath": mpmath.__version__,
            "expected": "exact rational covariances, mpmath 40 digits; Feldt interval on scipy f.isf quantiles",
            "psych": "psych::alpha(check.keys = FALSE) on (items - shift) / unit",
        },
        "tolerance": {"statistic_rel": 1e-10},
        "cases": fixture_cases,
    })


if __name__ == "__main__":
    main()
