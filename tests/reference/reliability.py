"""Generates tests/fixtures/reliability.json, the reference values for
src/stats/reliability.rs (checked by tests/stats_reliability.rs).

    python3 tests/reference/reliability.py      # from the crate root; needs Rscript

Item scores are simulated here with fixed seeds (numpy's PCG64) from a one-factor
model and rounded onto Likert scales (or kept continuous, rounded to 2 decimals).
Items listed in a case's `reverse` are negatively worded: the stored data are the raw
answers and every reference reverse-keys them (min + max - x) before computing.

References:
  - alpha, alpha_std, alpha_if_deleted, item_total_corrected: R psych::alpha
    (tests/reference/reliability.R);
  - alpha is cross-checked against pingouin.cronbach_alpha;
  - ci_low, ci_high: pingouin's Feldt interval,
        lower = 1 - (1 - alpha) * f.isf((1 - c)/2, n - 1, (n - 1)(k - 1))
        upper = 1 - (1 - alpha) * f.isf((1 + c)/2, n - 1, (n - 1)(k - 1)),
    evaluated here unrounded with scipy.stats.f (pingouin rounds it to 3 decimals;
    the script asserts the rounded values equal pingouin's output).
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import pandas as pd
import pingouin
import scipy
from scipy.stats import f

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "fixtures", "reliability.json")


def simulate(rng, n, loadings, scale, noise=1.0, continuous=False):
    """One-factor items; a negative loading makes a negatively worded item."""
    lo, hi = scale
    mid, spread = (lo + hi) / 2, (hi - lo) / 4
    while True:
        f_ = rng.standard_normal(n)
        items = []
        for lam in loadings:
            raw = mid + spread * (lam * f_ + noise * rng.standard_normal(n))
            items.append(np.round(raw, 2) if continuous else np.clip(np.round(raw), lo, hi))
        if all(np.ptp(v) > 0 for v in items) and np.ptp(np.sum(items, axis=0)) > 0:
            return [[float(x) for x in v] for v in items]


def cases():
    rng = np.random.default_rng(20240614)
    out = []

    def add(name, n, loadings, scale, conf=0.95, reverse=(), **kw):
        out.append({"name": name, "items": simulate(rng, n, loadings, scale, **kw),
                    "scale": [float(scale[0]), float(scale[1])], "reverse": list(reverse),
                    "conf_level": conf})

    add("k2_n10_likert5", 10, [1.0, 0.8], (1, 5))
    add("k3_n4_likert5", 4, [1.0, 1.0, 0.8], (1, 5), noise=0.7)
    add("k3_n6_likert5_conf90", 6, [0.9, 0.7, 1.1], (1, 5), conf=0.90)
    add("k4_n20_likert5", 20, [0.8, 0.9, 0.6, 1.0], (1, 5))
    add("k5_n30_likert7", 30, [0.7, 0.8, 0.9, 0.5, 0.6], (1, 7))
    add("k6_n50_likert5_reverse_keyed", 50, [0.8, -0.7, 0.9, 0.6, -0.8, 0.7], (1, 5), reverse=(1, 4))
    add("k8_n100_likert7_reverse_keyed", 100, [0.6, 0.7, -0.6, 0.8, 0.5, -0.7, 0.6, 0.9], (1, 7), reverse=(2, 5))
    add("k10_n200_continuous", 200, [0.5 + 0.05 * j for j in range(10)], (0, 10), continuous=True)
    add("k4_n15_negative_item_not_reversed", 15, [0.9, 0.8, -0.8, 0.7], (1, 5))
    add("k5_n40_likert5_conf99", 40, [0.9, 0.9, 0.8, 0.8, 0.3], (1, 5), conf=0.99)
    add("k12_n80_likert5", 80, [0.6] * 12, (1, 5))
    add("k3_n25_negative_alpha", 25, [1.0, -1.0, 0.1], (1, 7), noise=0.5)
    add("k7_n12_likert7_mixed", 12, [0.9, -0.6, 0.8, 0.2, 0.7, -0.9, 0.5], (1, 7), reverse=(1, 5))
    return out


def run_r(payload):
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.json")
        dst = os.path.join(tmp, "out.json")
        with open(src, "w") as fh:
            json.dump(payload, fh)
        subprocess.run(["Rscript", os.path.join(HERE, "reliability.R"), src, dst], check=True)
        with open(dst) as fh:
            return json.load(fh)


def main():
    cs = cases()
    r_out = run_r({"cases": cs})
    fixture_cases = []
    for case, ref in zip(cs, r_out["cases"]):
        assert case["name"] == ref["name"]
        lo, hi = case["scale"]
        items = [np.array(v) for v in case["items"]]
        for j in case["reverse"]:
            items[j] = lo + hi - items[j]
        df = pd.DataFrame({f"item{j + 1}": v for j, v in enumerate(items)})
        n, k = df.shape
        c = case["conf_level"]
        a_pg, ci_pg = pingouin.cronbach_alpha(data=df, ci=c)
        assert abs(a_pg - ref["alpha"]) <= 1e-12 * abs(ref["alpha"]), (case["name"], a_pg, ref["alpha"])
        df1, df2 = n - 1, (n - 1) * (k - 1)
        # The same expressions as pingouin.cronbach_alpha, before its rounding.
        lower = 1 - (1 - a_pg) * f.isf((1 - c) / 2, df1, df2)
        upper = 1 - (1 - a_pg) * f.isf((1 + c) / 2, df1, df2)
        assert np.allclose(np.round([lower, upper], 3), ci_pg, rtol=0, atol=1e-12), (case["name"], lower, upper, ci_pg)
        expected = {
            "alpha": ref["alpha"], "alpha_std": ref["alpha_std"], "k": k, "n": n,
            "ci_low": float(lower), "ci_high": float(upper),
            "alpha_if_deleted": ref["alpha_if_deleted"],
            "item_total_corrected": ref["item_total_corrected"],
            "pingouin_alpha": float(a_pg), "pingouin_ci_rounded": [float(v) for v in ci_pg],
        }
        fixture_cases.append({**case, "expected": expected})
    fixture = {
        "generated_by": "tests/reference/reliability.py (calls tests/reference/reliability.R)",
        "references": {
            "R": r_out["R_version"], "psych": r_out["psych_version"],
            "pingouin": pingouin.__version__, "scipy": scipy.__version__,
            "alpha, alpha_std, alpha_if_deleted, item_total_corrected": "R psych::alpha(check.keys = FALSE)",
            "ci_low, ci_high": "pingouin.cronbach_alpha Feldt formula, unrounded (scipy.stats.f.isf)",
            "reverse": "0-based indices of items reverse-keyed (min + max - x on `scale`) before analysis",
        },
        "tolerance": {"statistic_rel": 1e-10},
        "cases": fixture_cases,
    }
    with open(OUT, "w") as fh:
        json.dump(fixture, fh, indent=1)
        fh.write("\n")
    print(f"wrote {OUT}: {len(fixture_cases)} datasets", file=sys.stderr)


if __name__ == "__main__":
    main()
