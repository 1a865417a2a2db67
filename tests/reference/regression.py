"""Generates tests/fixtures/regression.json, the reference values for
src/stats/regression.rs (checked by tests/stats_regression.rs).

    python3 tests/reference/regression.py      # from the crate root; needs Rscript

Data are drawn here with fixed seeds (numpy's PCG64) and rounded so that they are
exactly representable in the JSON; tests/reference/regression.R fits them with R's
`lm` and computes the confidence band with `predict(..., interval = "confidence")`.
The coefficients and SEs are cross-checked against SciPy `linregress`.

Because `lm` solves the least-squares problem by QR on the uncentred design, its
results lose accuracy in proportion to the condition number: with x near 1e6 and a
spread of 10 (case n30_large_offset_x) R is only good to about 2e-10. The primary
reference ("expected", "band") is therefore computed here in exact rational arithmetic
(fractions.Fraction), with square roots taken to 50 digits (decimal) and the t quantile
from R's `qt`; R's own values are kept as "expected_r"/"band_r" with a per-case
tolerance "r_rel_tol" (1e-10, or 1e-9 for that ill-conditioned case). The NIST StRD
Norris dataset (tests/fixtures/nist_strd/Norris.dat) is included as one case (its
certified values are checked separately by the Rust test, straight from the file).
"""

import json
import os
from decimal import Decimal, getcontext
from fractions import Fraction
import subprocess
import sys
import tempfile

import numpy as np
import scipy
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "fixtures", "regression.json")
NORRIS = os.path.join(HERE, "..", "fixtures", "nist_strd", "Norris.dat")


def rnd(a, d):
    return [float(v) for v in np.round(np.asarray(a, dtype=float), d)]


def norris():
    lines = open(NORRIS).read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.strip().startswith("Data:") and "y" in l and "x" in l)
    ys, xs = [], []
    for l in lines[start + 1:]:
        parts = l.split()
        if len(parts) == 2:
            ys.append(float(parts[0]))
            xs.append(float(parts[1]))
    return xs, ys


def grid_for(x, extra):
    x = np.asarray(x)
    lo, hi = x.min(), x.max()
    span = hi - lo
    pts = [lo - 0.5 * span, lo, float(np.mean(x)), float(np.median(x)), hi, hi + 0.5 * span] + extra
    return [float(v) for v in pts]


def cases():
    rng = np.random.default_rng(20240613)
    out = []

    def add(name, x, y, conf=0.95, dx=3, dy=3, extra=()):
        x, y = rnd(x, dx), rnd(y, dy)
        out.append({"name": name, "x": x, "y": y, "conf_level": conf, "grid": grid_for(x, list(extra))})

    x = rng.uniform(0, 10, 3)
    add("n3_minimal", x, 1 + 0.5 * x + rng.normal(0, 1, 3))
    x = rng.uniform(0, 10, 5)
    add("n5_negative_slope", x, 20 - 1.5 * x + rng.normal(0, 2, 5))
    x = rng.integers(1, 6, 8).astype(float)
    add("n8_likert_predictor_ties", x, 2 + 0.8 * x + rng.normal(0, 1, 8), dx=0, extra=(3.0,))
    x = rng.normal(50, 10, 10)
    add("n10_conf90", x, 10 + 0.3 * x + rng.normal(0, 3, 10), conf=0.90)
    x = rng.normal(0, 1, 20)
    add("n20_near_zero_slope", x, 5 + 0.01 * x + rng.normal(0, 1, 20))
    x = 1e6 + rng.uniform(0, 10, 30)
    add("n30_large_offset_x", x, 3 + 2 * (x - 1e6) + rng.normal(0, 0.5, 30), extra=(1e6,))
    x = rng.uniform(-5, 5, 50)
    add("n50_strong_fit", x, -4 + 3 * x + rng.normal(0, 0.1, 50))
    x = rng.exponential(2, 100)
    add("n100_skewed_x", x, 1 + 0.4 * x + rng.normal(0, 1, 100) * (1 + x / 4))
    x = rng.normal(0, 1, 200)
    add("n200_conf99", x, -0.3 * x + rng.normal(0, 1, 200), conf=0.99)
    x = rng.uniform(0, 1, 12)
    add("n12_tiny_scale", 1e-4 * x, 1e-6 * (2 + 5 * x + rng.normal(0, 0.5, 12)), dx=9, dy=11)
    xs, ys = norris()
    out.append({"name": "nist_norris", "x": xs, "y": ys, "conf_level": 0.95, "grid": grid_for(xs, [500.0])})
    return out


getcontext().prec = 50
ILL_CONDITIONED_FOR_QR = {"n30_large_offset_x"}


def dec(q):
    return Decimal(q.numerator) / Decimal(q.denominator)


def exact_fit(xs, ys, grid, t_crit):
    """OLS in exact rational arithmetic; square roots to 50 significant digits."""
    x = [Fraction(v) for v in xs]
    y = [Fraction(v) for v in ys]
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    slope = sxy / sxx
    intercept = my - slope * mx
    sse = syy - slope * sxy
    s2 = sse / (n - 2)
    fit = {
        "intercept": float(intercept), "slope": float(slope),
        "intercept_se": float(dec(s2 * (Fraction(1, n) + mx * mx / sxx)).sqrt()),
        "slope_se": float(dec(s2 / sxx).sqrt()),
        "residual_sd": float(dec(s2).sqrt()),
        "r_squared": float(1 - sse / syy),
        "df": n - 2, "n": n, "x_mean": float(mx), "y_mean": float(my), "sxx": float(sxx),
    }
    q = Decimal(repr(t_crit))
    band = {"x": grid, "fit": [], "lower": [], "upper": []}
    for g in grid:
        g = Fraction(g)
        f = intercept + slope * g
        h = q * dec(s2 * (Fraction(1, n) + (g - mx) ** 2 / sxx)).sqrt()
        band["fit"].append(float(f))
        band["lower"].append(float(dec(f) - h))
        band["upper"].append(float(dec(f) + h))
    return fit, band


def run_r(payload):
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.json")
        dst = os.path.join(tmp, "out.json")
        with open(src, "w") as fh:
            json.dump(payload, fh)
        subprocess.run(["Rscript", os.path.join(HERE, "regression.R"), src, dst], check=True)
        with open(dst) as fh:
            return json.load(fh)


def main():
    cs = cases()
    r_out = run_r({"cases": cs})
    fixture_cases = []
    for case, ref in zip(cs, r_out["cases"]):
        assert case["name"] == ref["name"]
        lr = stats.linregress(case["x"], case["y"])
        for got, want in [(lr.slope, ref["slope"]), (lr.intercept, ref["intercept"]),
                          (lr.stderr, ref["slope_se"]), (lr.intercept_stderr, ref["intercept_se"]),
                          (lr.rvalue**2, ref["r_squared"])]:
            assert abs(got - want) <= 1e-9 * abs(want), (case["name"], got, want)
        exp_r = {k: v for k, v in ref.items() if k not in ("name", "band", "t_crit")}
        exp, band = exact_fit(case["x"], case["y"], case["grid"], ref["t_crit"])
        r_tol = 1e-9 if case["name"] in ILL_CONDITIONED_FOR_QR else 1e-10
        for k, v in exp_r.items():
            assert abs(v - exp[k]) <= r_tol * abs(exp[k]), (case["name"], k, v, exp[k])
        fixture_cases.append({"name": case["name"], "x": case["x"], "y": case["y"],
                              "conf_level": case["conf_level"], "t_crit": ref["t_crit"],
                              "expected": exp, "band": band,
                              "expected_r": exp_r, "band_r": ref["band"], "r_rel_tol": r_tol})
    fixture = {
        "generated_by": "tests/reference/regression.py (calls tests/reference/regression.R)",
        "references": {
            "R": r_out["R_version"],
            "scipy": scipy.__version__,
            "expected": "exact rational OLS (fractions), square roots to 50 digits",
            "band": "exact fit +- qt((1 + conf_level)/2, n - 2) * se, qt from R",
            "expected_r": "R summary(lm(y ~ x)): coefficients, SEs, sigma, r.squared",
            "band_r": "R predict(lm, interval = 'confidence', level = conf_level)",
        },
        "tolerance": {"statistic_rel": 1e-10, "r_values": "per case r_rel_tol"},
        "cases": fixture_cases,
    }
    with open(OUT, "w") as fh:
        json.dump(fixture, fh, indent=1)
        fh.write("\n")
    print(f"wrote {OUT}: {len(fixture_cases)} datasets", file=sys.stderr)


if __name__ == "__main__":
    main()
