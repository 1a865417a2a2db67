#!/usr/bin/env python3
"""Reference values for the studentized range distribution (tests/stats_studentized_range.rs).

Writes tests/fixtures/studentized_range_grid.json with
  * "grid":  P(Q <= q) from scipy.stats.studentized_range.cdf on a grid of
             k x df x q (k 2..20, df 2..1000 and infinity, q 0..10 in steps of 0.25);
  * "extra": the same for k up to 100 and fractional df (1.5 to 2500);
  * "ppf":   scipy.stats.studentized_range.ppf at a handful of (p, k, df);
  * "tail":  upper-tail probabilities P(Q > q) far in the tail, computed from a
             cancellation-free integrand (mpmath for df = infinity, nested
             scipy.integrate.quad otherwise); SciPy's own sf is 1 - cdf and has
             no relative accuracy there.

df = infinity is written as the string "inf" (JSON has no infinity).
Run from the repository root:  python3 tests/reference/studentized_range.py
Needs scipy and mpmath.
"""
import json
import math
import os
import sys

import mpmath as mp
import numpy as np
import scipy
from scipy.integrate import quad
from scipy.special import gammaln, ndtr
from scipy.stats import norm, studentized_range

KS = [2, 3, 4, 5, 6, 8, 10, 15, 20]
DFS = [2, 3, 4, 5, 7, 10, 15, 20, 30, 50, 100, 200, 500, 1000, math.inf]
QS = [0.25 * i for i in range(41)]  # 0, 0.25, ..., 10

# Beyond the main grid: many means and fractional df (the endpoint correction
# with fractional powers for k > 2).
EXTRA_KS = [3, 5, 30, 50, 100]
EXTRA_DFS = [1.5, 2.5, 7.5, 33.3, 120.0, 2500.0, math.inf]
EXTRA_QS = [0.5, 1.5, 3.0, 5.0, 8.0, 12.0]

PPF_POINTS = [
    (0.5, 3, 10), (0.9, 4, 20), (0.95, 2, 5), (0.95, 3, 12), (0.95, 4, 30),
    (0.95, 5, 60), (0.95, 6, 2), (0.95, 10, 100), (0.99, 3, 3), (0.99, 4, 1000),
    (0.99, 6, 20), (0.95, 4, math.inf), (0.99, 20, 50),
]

# (q, k, df) far in the upper tail; df None means infinity.
TAIL_POINTS = [
    (8.0, 3, None), (10.0, 4, None), (12.0, 6, None),
    (9.0, 3, 1000), (10.0, 4, 200), (7.0, 3, 30),
]


def enc(df):
    return "inf" if math.isinf(df) else df


def mp_range_sf_inf(w, k):
    """P(R > w) for the range of k standard normals, by mpmath quadrature.

    1 - W(w) = k * int phi(z) [Phi(z)^(k-1) - (Phi(z) - Phi(z-w))^(k-1)] dz.
    """
    w = mp.mpf(w)
    m = k - 1

    def integrand(z):
        a = mp.ncdf(z)
        b = mp.ncdf(z - w)
        return k * mp.npdf(z) * (a**m - (a - b) ** m)

    # the mass sits around z = w/2 (largest term phi(z) phi(z - w)) and z ~ 0..2
    pts = [-mp.inf, -8, 0, w / 2 - 4, w / 2, w / 2 + 4, w + 8, mp.inf]
    pts = sorted(set(pts), key=lambda x: float(x))
    return mp.quad(integrand, pts)


def _v_integrand(z, w, k):
    """k phi(z) [Phi(z)^m - (Phi(z) - Phi(z-w))^m], written without cancellation."""
    a = ndtr(z)
    b = ndtr(z - w)
    c = a - b
    m = k - 1
    return k * norm.pdf(z) * b * sum(a ** (m - 1 - j) * c**j for j in range(m))


def _range_sf_quad(w, k):
    edges = sorted({-40.0, -8.0, 0.0, w / 2 - 4, w / 2, w / 2 + 4, w + 8, max(w + 40, 40.0)})
    return sum(
        quad(_v_integrand, lo, hi, args=(w, k), epsabs=0, epsrel=2e-14, limit=200)[0]
        for lo, hi in zip(edges[:-1], edges[1:])
    )


def tukey_sf(q, k, df):
    """P(Q > q) in the far upper tail.

    df = None (infinity): mpmath at 30 digits.  Finite df: nested adaptive
    Gauss-Kronrod (scipy.integrate.quad, relative tolerance 2e-14) of
    int f_df(s) P(R > q s) ds over the scaled-chi density f_df, with the
    positive integrand above, so the result keeps its relative accuracy.
    (Checked against a 30-digit mpmath double integral at q=9, k=3, df=1000:
    8.96569880792197e-10, agreement 1e-12 relative.)
    """
    if df is None:
        mp.mp.dps = 30
        return float(mp_range_sf_inf(q, k))
    nu = float(df)
    logc = math.log(2) + (nu / 2) * math.log(nu / 2) - gammaln(nu / 2)

    def f(s):
        return math.exp(logc + (nu - 1) * math.log(s) - nu * s * s / 2) * _range_sf_quad(q * s, k)

    sd = 1 / math.sqrt(2 * nu)
    edges = [1e-300] + [1 + j * sd for j in range(-12, 13) if 1 + j * sd > 0] + [1 + 40 * sd]
    return sum(
        quad(f, lo, hi, epsabs=0, epsrel=2e-14, limit=200)[0] for lo, hi in zip(edges[:-1], edges[1:])
    )


def main():
    out = {
        "generator": "tests/reference/studentized_range.py",
        "scipy_version": scipy.__version__,
        "mpmath_version": mp.__version__,
        "grid": [],
        "extra": [],
        "ppf": [],
        "tail": [],
    }
    for k in KS:
        for df in DFS:
            cdf = [float(studentized_range.cdf(q, k, df)) if q > 0 else 0.0 for q in QS]
            out["grid"].append({"k": k, "df": enc(df), "q": QS, "cdf": cdf})
        print(f"k={k} done", file=sys.stderr)
    for k in EXTRA_KS:
        for df in EXTRA_DFS:
            cdf = [float(studentized_range.cdf(q, k, df)) for q in EXTRA_QS]
            out["extra"].append({"k": k, "df": enc(df), "q": EXTRA_QS, "cdf": cdf})
    for p, k, df in PPF_POINTS:
        out["ppf"].append({"p": p, "k": k, "df": enc(df), "q": float(studentized_range.ppf(p, k, df))})
    for q, k, df in TAIL_POINTS:
        sf = tukey_sf(q, k, df)
        out["tail"].append({"q": q, "k": k, "df": "inf" if df is None else df, "sf": sf})
        print(f"tail q={q} k={k} df={df}: {sf!r}", file=sys.stderr)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.path.join(root, "fixtures", "studentized_range_grid.json")
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
