#!/usr/bin/env python3
"""Step 2 of 2 for tests/fixtures/tukey.json (step 1: tests/reference/tukey.R).

Adds SciPy's values to the datasets that tukey.R wrote:

* between subjects: scipy.stats.tukey_hsd(*groups) -> statistic (mean_i -
  mean_j), p-value and confidence interval at the dataset's level; and the
  group means and pooled MSE in exact rational arithmetic (R's QR-based
  residuals lose ~1e-10 relative on the large-offset dataset);
* within subjects (no SciPy routine for the repeated-measures error term):
  the p-value P(Q > q) and the critical value from
  scipy.stats.studentized_range for q = |diff| / sqrt(MSE / n), with the MSE
  and df that R computed from the data. This pins the distribution functions;
  the statistics themselves are pinned by the emmeans output.

SciPy's studentized range values are accurate to ~1e-12 here, unlike R's
ptukey/qtukey (see tests/stats_tukey.rs for the tolerances).

Run from the repository root after the R script:
    Rscript tests/reference/tukey.R && python3 tests/reference/tukey.py
"""
import json
import math
import os
from fractions import Fraction

import numpy as np
import scipy
from scipy.stats import studentized_range, tukey_hsd


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.path.join(root, "fixtures", "tukey.json")
    with open(path) as fh:
        fx = json.load(fh)
    fx["scipy_version"] = scipy.__version__

    for ds in fx["between"]:
        groups = [np.asarray(g, dtype=float) for g in ds["groups"]]
        res = tukey_hsd(*groups)
        ci = res.confidence_interval(confidence_level=ds["conf_level"])
        k = len(groups)
        pairs = []
        for a in range(k):
            for b in range(a + 1, k):
                pairs.append({
                    "a": a,
                    "b": b,
                    "diff": float(res.statistic[a, b]),
                    "p_adj": float(res.pvalue[a, b]),
                    "ci_low": float(ci.low[a, b]),
                    "ci_high": float(ci.high[a, b]),
                })
        ds["scipy"] = {"pairs": pairs}
        # exact means and pooled within-group MSE (the JSON values are exact binary doubles)
        exact = [[Fraction(v) for v in g] for g in ds["groups"]]
        means = [sum(g) / len(g) for g in exact]
        ss = sum(sum((v - m) ** 2 for v in g) for g, m in zip(exact, means))
        dfe = sum(len(g) for g in exact) - k
        diffs = [float(means[a] - means[b]) for a in range(k) for b in range(a + 1, k)]
        ds["exact"] = {"means": [float(m) for m in means], "diffs": diffs, "mse": float(ss / dfe)}

    for ds in fx["within"]:
        k, n, mse, df = ds["k"], ds["n"], ds["mse"], ds["df"]
        means = ds["means"]
        half_se = math.sqrt(mse / n)  # se / sqrt(2), se = sqrt(2 MSE / n)
        crit = float(studentized_range.ppf(ds["conf_level"], k, df))
        pairs = []
        for a in range(k):
            for b in range(a + 1, k):
                diff = means[a] - means[b]
                q = abs(diff) / half_se
                pairs.append({
                    "a": a,
                    "b": b,
                    "q": q,
                    "p_adj": float(studentized_range.sf(q, k, df)),
                    "ci_low": diff - crit * half_se,
                    "ci_high": diff + crit * half_se,
                })
        ds["scipy"] = {"q_crit": crit, "pairs": pairs}

    with open(path, "w") as fh:
        json.dump(fx, fh, indent=1)
        fh.write("\n")
    print(f"added SciPy values to {path}")


if __name__ == "__main__":
    main()
