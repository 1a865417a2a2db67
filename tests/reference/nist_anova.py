"""Digits SciPy's f_oneway gets on the NIST StRD one-way ANOVA datasets.

Run from the crate root:  python3 tests/reference/nist_anova.py

Parses tests/fixtures/nist_strd/*.dat (certified values and data) and prints, per
dataset, the log relative error LRE = -log10(|x - c| / |c|) (capped at 15; the NIST
measure of correct significant digits) of
  * scipy.stats.f_oneway's F statistic (SciPy returns F and p only, so its sums of
    squares cannot be measured), and
  * F, SS_between and SS_within computed in exact rational arithmetic on the
    double-precision data, i.e. the best any double-precision input allows (the
    decimal data such as 1000000000000.4 are not exactly representable).
The figures are quoted in tests/stats_nist_anova.rs.
"""
import math
import re
from fractions import Fraction

import numpy as np
import scipy
import scipy.stats

DATASETS = ["SiRstv", "SmLs01", "SmLs02", "SmLs03", "AtmWtAg", "SmLs04", "SmLs05", "SmLs06",
            "SmLs07", "SmLs08", "SmLs09"]


def parse(path):
    lines = open(path).read().splitlines()
    first, last = map(int, re.search(r"Data\s+\(lines (\d+) to (\d+)\)", "\n".join(lines)).groups())
    cert = {}
    for line in lines[:first - 1]:
        tok = line.split()
        if tok and tok[0] == "Between":
            cert["df1"], cert["ss_between"], cert["ms_between"], cert["F"] = (float(t) for t in tok[-4:])
        elif tok and tok[0] == "Within":
            cert["df2"], cert["ss_within"], cert["ms_within"] = (float(t) for t in tok[-3:])
    groups = {}
    for line in lines[first - 1:last]:
        g, y = line.split()
        groups.setdefault(int(float(g)), []).append(y)
    return cert, [groups[g] for g in sorted(groups)]


def lre(x, c):
    if x == c:
        return 15.0
    return min(15.0, -math.log10(abs(x - c) / abs(c)))


def exact(groups):
    gs = [[Fraction(float(y)) for y in g] for g in groups]
    allv = [y for g in gs for y in g]
    grand = sum(allv) / len(allv)
    means = [sum(g) / len(g) for g in gs]
    ssb = sum(len(g) * (m - grand) ** 2 for g, m in zip(gs, means))
    ssw = sum((y - m) ** 2 for g, m in zip(gs, means) for y in g)
    k, n = len(gs), len(allv)
    return float((ssb / (k - 1)) / (ssw / (n - k))), float(ssb), float(ssw)


print(f"SciPy {scipy.__version__}")
print(f"{'dataset':8} {'scipy F':>8} {'exact F':>8} {'exact SSb':>9} {'exact SSw':>9}")
for name in DATASETS:
    cert, groups = parse(f"tests/fixtures/nist_strd/{name}.dat")
    f, _ = scipy.stats.f_oneway(*[np.array([float(y) for y in g]) for g in groups])
    ef, essb, essw = exact(groups)
    print(f"{name:8} {lre(f, cert['F']):8.2f} {lre(ef, cert['F']):8.2f} "
          f"{lre(essb, cert['ss_between']):9.2f} {lre(essw, cert['ss_within']):9.2f}")
