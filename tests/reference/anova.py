"""Adds SciPy / pingouin reference values to tests/fixtures/anova.json.

Run after tests/reference/anova.R (which generates the datasets and R values), from
the crate root:  python3 tests/reference/anova.py

Per case it stores
  scipy:         scipy.stats.f_oneway (classical F and p),
  pingouin:      pingouin.anova(detailed=True) (SS, F, p, np2 = eta^2 for one factor),
  pingouin_welch pingouin.welch_anova (F, ddof1, ddof2, p), when every group has
                 two or more values and a non-zero variance;
  exact, exact_welch: the statistics in exact rational arithmetic on the
                 double-precision data (fractions.Fraction), rounded once to double,
                 with p-values from scipy.stats.f.sf on those exact statistics;
  inaccurate:    per reference source, a note when one of its statistics differs from
                 the exact value by more than 1e-11 relative (a tenth of the tests'
                 tolerance); the tests do not compare with a flagged source for that case.
"""
import json
from fractions import Fraction

import numpy as np
import pandas as pd
import pingouin as pg
import scipy
import scipy.stats

PATH = "tests/fixtures/anova.json"
FLAG = 1e-11


def exact(groups):
    gs = [[Fraction(v) for v in g] for g in groups]
    k = len(gs)
    n = sum(len(g) for g in gs)
    means = [sum(g) / len(g) for g in gs]
    grand = sum(sum(g) for g in gs) / n
    ssb = sum(len(g) * (m - grand) ** 2 for g, m in zip(gs, means))
    ssw = sum((y - m) ** 2 for g, m in zip(gs, means) for y in g)
    df1, df2 = k - 1, n - k
    msw = ssw / df2
    f = (ssb / df1) / msw
    out = {"F": f, "ss_between": ssb, "ss_within": ssw, "ss_total": ssb + ssw,
           "ms_between": ssb / df1, "ms_within": msw, "eta_sq": ssb / (ssb + ssw),
           "omega_sq": (ssb - df1 * msw) / (ssb + ssw + msw)}
    out = {key: float(v) for key, v in out.items()}
    out["p"] = float(scipy.stats.f.sf(out["F"], df1, df2))
    welch = None
    if all(len(g) >= 2 for g in gs):
        var = [sum((y - m) ** 2 for y in g) / (len(g) - 1) for g, m in zip(gs, means)]
        if all(v > 0 for v in var):
            w = [len(g) / v for g, v in zip(gs, var)]
            sw = sum(w)
            mw = sum(wi * m for wi, m in zip(w, means)) / sw
            a = sum((1 - wi / sw) ** 2 / (len(g) - 1) for wi, g in zip(w, gs)) / (k * k - 1)
            fw = sum(wi * (m - mw) ** 2 for wi, m in zip(w, means)) / (k - 1) / (1 + 2 * (k - 2) * a)
            df2w = 1 / (3 * a)
            welch = {"F": float(fw), "df1": float(k - 1), "df2": float(df2w)}
            welch["p"] = float(scipy.stats.f.sf(welch["F"], k - 1, welch["df2"]))
    return out, welch


def inaccuracy(ref, ex, keys):
    worst, field = 0.0, None
    for key in keys:
        if ref.get(key) is not None and key in ex:
            d = abs(ref[key] - ex[key]) / max(abs(ex[key]), 1e-300)
            if ex[key] == 0:
                d = abs(ref[key])
            if d > worst:
                worst, field = d, key
    return worst, field


with open(PATH) as fh:
    data = json.load(fh)

for case in data["cases"]:
    groups = [np.asarray(g, dtype=float) for g in case["groups"]]
    f, p = scipy.stats.f_oneway(*groups)
    case["scipy"] = {"F": float(f), "p": float(p)}
    long = pd.DataFrame(
        {"y": np.concatenate(groups), "g": np.repeat(np.arange(len(groups)), [len(g) for g in groups])}
    )
    aov = pg.anova(data=long, dv="y", between="g", detailed=True)
    case["pingouin"] = {
        "ss_between": float(aov["SS"][0]),
        "ss_within": float(aov["SS"][1]),
        "F": float(aov["F"][0]),
        "p": float(aov["p_unc"][0] if "p_unc" in aov else aov["p-unc"][0]),
        "eta_sq": float(aov["np2"][0]),
    }
    if "welch_error" not in case:
        w = pg.welch_anova(data=long, dv="y", between="g")
        case["pingouin_welch"] = {
            "F": float(w["F"][0]),
            "df1": float(w["ddof1"][0]),
            "df2": float(w["ddof2"][0]),
            "p": float(w["p_unc"][0] if "p_unc" in w else w["p-unc"][0]),
        }

    case["exact"], welch = exact(case["groups"])
    if welch is not None:
        case["exact_welch"] = welch
    flags = {}
    stats = ["F", "ss_between", "ss_within", "ss_total", "ms_between", "ms_within", "eta_sq", "omega_sq", "df2"]
    for source, ex in [("r", case["exact"]), ("scipy", case["exact"]), ("pingouin", case["exact"]),
                       ("r_welch", welch), ("pingouin_welch", welch)]:
        if source in case and ex is not None:
            worst, field = inaccuracy(case[source], ex, stats)
            if worst > FLAG:
                flags[source] = f"{field} differs from the exact value by {worst:.1e} (relative)"
    if flags:
        case["inaccurate"] = flags
        print(case["name"], flags)
    else:
        case.pop("inaccurate", None)

data["python_versions"] = {"scipy": scipy.__version__, "pingouin": pg.__version__}
with open(PATH, "w") as fh:
    json.dump(data, fh, indent=1)
    fh.write("\n")
print(f"added SciPy/pingouin values to {len(data['cases'])} cases in {PATH}")
