"""Generates tests/fixtures/correlation.json, the reference values for
src/stats/correlation.rs (checked by tests/stats_correlation.rs).

    python3 tests/reference/correlation.py      # from the crate root; needs Rscript

The data are drawn here with fixed seeds (numpy's PCG64) and rounded to a few
decimals, so they are exactly representable in the JSON. Reference values:
  - Pearson r, t, df, p and the Fisher-z CI: R `cor.test` (tests/reference/correlation.R),
    cross-checked against SciPy `pearsonr`;
  - Spearman rho: R `cor(method = "spearman")`, cross-checked against SciPy;
    Spearman p (and t): SciPy `spearmanr` (t approximation on n - 2 df);
  - matrices: R `cor` for r, R `cor.test` per pair for Pearson p, SciPy `spearmanr`
    for Spearman p.
"""

import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "fixtures", "correlation.json")


def rnd(a, d):
    return [float(v) for v in np.round(np.asarray(a, dtype=float), d)]


def likert(latent, lo, hi):
    return np.clip(np.round(latent), lo, hi)


def bivariate_cases():
    rng = np.random.default_rng(20240611)
    cases = []

    def add(name, x, y, conf=0.95, d=3):
        cases.append({"name": name, "x": rnd(x, d), "y": rnd(y, d), "conf_level": conf})

    def corr_normal(n, rho):
        z1 = rng.standard_normal(n)
        z2 = rng.standard_normal(n)
        return z1, rho * z1 + np.sqrt(1 - rho**2) * z2

    x, y = corr_normal(3, 0.5)
    add("n3_no_ci", x, y)
    x, y = corr_normal(4, 0.6)
    add("n4_positive", x, y)
    x, y = corr_normal(5, -0.7)
    add("n5_negative", x, y)
    z = rng.standard_normal(7)
    add("n7_likert5_ties", likert(3 + 1.2 * z, 1, 5),
        likert(3 + 0.8 * z + 0.9 * rng.standard_normal(7), 1, 5), d=0)
    x, y = corr_normal(10, 0.4)
    add("n10_conf90", 50 + 10 * x, 100 + 15 * y, conf=0.90, d=2)
    x, y = corr_normal(12, 0.99)
    add("n12_strong_positive", x, y, d=4)
    x, y = corr_normal(15, 0.0)
    add("n15_near_zero", x, y)
    x, y = corr_normal(20, -0.95)
    add("n20_strong_negative", x, y)
    z = rng.standard_normal(25)
    add("n25_likert7_ties_conf99", likert(4 + 1.5 * z, 1, 7),
        likert(4 - 1.0 * z + 1.2 * rng.standard_normal(25), 1, 7), conf=0.99, d=0)
    x, y = corr_normal(30, 0.5)
    add("n30_large_offset", 1e6 + x, 5e5 + 0.01 * y, d=3)
    b = rng.integers(0, 2, 50)
    add("n50_binary_x", b, 0.6 * b + rng.standard_normal(50), d=3)
    x, y = corr_normal(100, 0.3)
    add("n100_moderate", x, y)
    x, y = corr_normal(200, -0.15)
    add("n200_weak_negative", x, y)
    x = rng.uniform(0, 3, 40)
    add("n40_monotone_nonlinear", x, np.exp(2 * x) + rng.normal(0, 5, 40), d=3)
    x = rng.permutation(np.arange(-4, 4))
    add("n8_rank_perfect", x, x.astype(float) ** 3, d=0)
    x, y = corr_normal(60, 0.7)
    add("n60_small_scale", 1e-6 * x, 1e-5 * y, d=10)
    x, y = corr_normal(150, 0.8)
    add("n150_strong_ties", np.round(2 * x) / 2, np.round(y), d=1)
    return cases


def matrix_cases():
    rng = np.random.default_rng(20240612)
    cases = []
    n = 30
    f = rng.standard_normal(n)
    vs = [f + 0.8 * rng.standard_normal(n) for _ in range(3)] + [-f + rng.standard_normal(n)]
    cases.append({"name": "pearson_4vars_n30", "method": "pearson", "vars": [rnd(v, 3) for v in vs]})
    n = 50
    f = rng.standard_normal(n)
    vs = [likert(3 + f + 0.9 * rng.standard_normal(n), 1, 5) for _ in range(4)]
    vs.append(likert(3 - f + 0.9 * rng.standard_normal(n), 1, 5))
    cases.append({"name": "spearman_likert5_5items_n50", "method": "spearman", "vars": [rnd(v, 0) for v in vs]})
    n = 200
    f = rng.standard_normal(n)
    vs = [f + rng.standard_normal(n), -0.5 * f + rng.standard_normal(n), rng.standard_normal(n)]
    cases.append({"name": "pearson_3vars_n200", "method": "pearson", "vars": [rnd(v, 3) for v in vs]})
    n = 10
    f = rng.standard_normal(n)
    vs = [f + 0.5 * rng.standard_normal(n), np.exp(f) + 0.3 * rng.standard_normal(n), rng.standard_normal(n)]
    cases.append({"name": "spearman_3vars_n10", "method": "spearman", "vars": [rnd(v, 3) for v in vs]})
    return cases


def run_r(payload):
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.json")
        dst = os.path.join(tmp, "out.json")
        with open(src, "w") as fh:
            json.dump(payload, fh)
        subprocess.run(["Rscript", os.path.join(HERE, "correlation.R"), src, dst], check=True)
        with open(dst) as fh:
            return json.load(fh)


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(b), 1e-300)


def main():
    pairs = bivariate_cases()
    mats = matrix_cases()
    r_out = run_r({"pairs": pairs, "matrices": mats})

    pearson_cases, spearman_cases = [], []
    for case, ref in zip(pairs, r_out["pairs"]):
        assert case["name"] == ref["name"]
        x, y = np.array(case["x"]), np.array(case["y"])
        pe = ref["pearson"]
        sp_r = stats.pearsonr(x, y)
        assert close(sp_r.statistic, pe["r"], 1e-12), case["name"]
        assert close(sp_r.pvalue, pe["p"], 1e-8) or abs(sp_r.pvalue - pe["p"]) < 1e-14, case["name"]
        pearson_cases.append({"name": case["name"], "x": case["x"], "y": case["y"],
                              "conf_level": case["conf_level"], "expected": pe})
        ss = stats.spearmanr(x, y)
        rho_r = ref["spearman_rho"]
        assert close(ss.statistic, rho_r, 1e-12), case["name"]
        n = len(x)
        dof = n - 2
        rs = rho_r
        with np.errstate(divide="ignore"):
            t = rs * np.sqrt(max(dof / ((rs + 1.0) * (1.0 - rs)), 0.0)) if abs(rs) < 1 else np.copysign(np.inf, rs)
        spearman_cases.append({"name": case["name"], "x": case["x"], "y": case["y"],
                               "expected": {"rho": rho_r, "p": float(ss.pvalue),
                                            "t": None if not np.isfinite(t) else float(t),
                                            "df": float(dof), "n": n}})

    matrix_out = []
    for case, ref in zip(mats, r_out["matrices"]):
        assert case["name"] == ref["name"]
        m = np.column_stack(case["vars"])
        if case["method"] == "pearson":
            p = ref["p_pearson"]
        else:
            p = stats.spearmanr(m).pvalue.tolist()
            for i in range(len(p)):
                p[i][i] = 0.0
            rs = stats.spearmanr(m).statistic
            assert np.allclose(rs, np.array(ref["r"]), rtol=1e-12, atol=0), case["name"]
        matrix_out.append({"name": case["name"], "method": case["method"], "vars": case["vars"],
                           "expected": {"r": ref["r"], "p": p, "n": m.shape[0]}})

    fixture = {
        "generated_by": "tests/reference/correlation.py (calls tests/reference/correlation.R)",
        "references": {
            "R": r_out["R_version"],
            "scipy": scipy.__version__,
            "pearson": "R cor.test(method = 'pearson'); ci null when n = 3",
            "spearman_rho": "R cor(method = 'spearman')",
            "spearman_p": "scipy.stats.spearmanr (t approximation, n - 2 df); t null when |rho| = 1",
            "matrix_r": "R cor()",
            "matrix_p": "pearson: R cor.test per pair; spearman: scipy.stats.spearmanr",
        },
        "tolerance": {"statistic_rel": 1e-10, "p_rel": 1e-8, "p_abs_floor_below_1e-4": 1e-12},
        "pearson": pearson_cases,
        "spearman": spearman_cases,
        "matrix": matrix_out,
    }
    with open(OUT, "w") as fh:
        json.dump(fixture, fh, indent=1)
        fh.write("\n")
    print(f"wrote {OUT}: {len(pearson_cases)} bivariate datasets, {len(matrix_out)} matrices", file=sys.stderr)


if __name__ == "__main__":
    main()
