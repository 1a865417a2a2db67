"""SciPy and pingouin reference values for src/stats/nonparametric/, written
to tests/fixtures/nonparametric_scipy.json.

Run from the crate root after tests/reference/nonparametric.R and
tests/reference/nonparametric_assumptions.R (it reads the data sets from
tests/fixtures/nonparametric.json and tests/fixtures/nonparametric_assumptions.json;
it needs scipy, pandas, pingouin and scikit-posthocs):

    python3 tests/reference/nonparametric.py

Reference functions: scipy.stats.wilcoxon (zero_method wilcox / pratt /
zsplit, correction False / True, method "asymptotic"; method "exact" on data
without ties and zeros), scipy.stats.mannwhitneyu (asymptotic with and
without continuity correction; exact without ties), pingouin.wilcoxon (RBC),
pingouin.mwu (RBC, CLES), pingouin.friedman (W, Q; F), pingouin.kruskal (H),
scikit_posthocs.posthoc_dunn (no adjustment, Holm, Bonferroni); and on the data of
tests/fixtures/nonparametric_assumptions.json (from nonparametric_assumptions.R)
scipy.stats.shapiro, scipy.stats.levene (center mean / median),
pingouin.pairwise_gameshowell (T, df, p, Hedges' g; the interval from
scipy.stats.studentized_range.ppf) and pingouin.cochran (Q, p).
"""

import json
import os

import numpy as np
import pandas as pd
import pingouin as pg
import scikit_posthocs as sp
import scipy
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(HERE, "..", "fixtures")

ALT = {"two_sided": "two-sided", "less": "less", "greater": "greater"}


def f(x):
    return float(x)


def has_ties(v):
    return len(np.unique(v)) != len(v)


def main():
    with open(os.path.join(FIXTURES, "nonparametric.json")) as fh:
        fx = json.load(fh)
    out = {"scipy_version": scipy.__version__, "pingouin_version": pg.__version__}

    signed = []
    for c in fx["signed_rank"]:
        if c["paired"]:
            a, b = np.array(c["a"]), np.array(c["b"])
            d = a - b - c["mu"]
        else:
            d = np.array(c["x"]) - c["mu"]
        alt = ALT[c["alternative"]]
        case = {"id": c["id"], "alternative": c["alternative"], "asymptotic": []}
        for zm in ["wilcox", "pratt", "zsplit"]:
            if zm != "wilcox" and not np.any(d == 0) and c["id"] % 2 == 1:
                continue
            for corr in [False, True]:
                r = stats.wilcoxon(d, zero_method=zm, correction=corr, alternative=alt, method="asymptotic")
                case["asymptotic"].append({"zero_method": zm, "correction": corr, "statistic": f(r.statistic),
                                           "p": f(r.pvalue), "z": f(r.zstatistic)})
        nz = d[d != 0]
        if len(nz) == len(d) and not has_ties(np.abs(d)):
            r = stats.wilcoxon(d, alternative=alt, method="exact")
            case["exact"] = {"statistic": f(r.statistic), "p": f(r.pvalue)}
        if len(nz) > 0:
            # pingouin's RBC, on the non-zero differences (two-sided orientation)
            case["rbc"] = f(pg.wilcoxon(d, alternative="two-sided")["RBC"].iloc[0])
        signed.append(case)
    out["signed_rank"] = signed

    mw = []
    for c in fx["mann_whitney"]:
        x, y = np.array(c["x"]), np.array(c["y"])
        xs = x - c["mu"]
        alt = ALT[c["alternative"]]
        case = {"id": c["id"], "alternative": c["alternative"]}
        for key, corr in [("asymptotic", True), ("asymptotic_uncorrected", False)]:
            r = stats.mannwhitneyu(xs, y, use_continuity=corr, alternative=alt, method="asymptotic")
            case[key] = {"statistic": f(r.statistic), "p": f(r.pvalue)}
        if not has_ties(np.concatenate([xs, y])):
            r = stats.mannwhitneyu(xs, y, alternative=alt, method="exact")
            case["exact"] = {"statistic": f(r.statistic), "p": f(r.pvalue)}
        e = pg.mwu(x, y, alternative="two-sided")
        case["rbc"] = f(e["RBC"].iloc[0])
        case["cles"] = f(e["CLES"].iloc[0])
        mw.append(case)
    out["mann_whitney"] = mw

    fr = []
    for c in fx["friedman"]:
        n, k = c["n"], c["k"]
        m = np.array(c["values"]).reshape(n, k)
        df = pd.DataFrame(m, columns=[f"c{j}" for j in range(k)])
        q = pg.friedman(df)
        ff = pg.friedman(df, method="f")
        fr.append({"id": c["id"], "W": f(q["W"].iloc[0]), "Q": f(q["Q"].iloc[0]), "p": f(q["p_unc"].iloc[0]),
                   "F": f(ff["F"].iloc[0]),
                   "scipy_statistic": f(stats.friedmanchisquare(*m.T).statistic) if k >= 3 else None})
    out["friedman"] = fr

    kw = []
    for c in fx["kruskal"]:
        groups = [np.array(g) for g in c["groups"]]
        r = stats.kruskal(*groups)
        y = np.concatenate(groups)
        g = np.concatenate([[j] * len(v) for j, v in enumerate(groups)])
        h = pg.kruskal(pd.DataFrame({"y": y, "g": g}), dv="y", between="g")
        case = {"id": c["id"], "h": f(r.statistic), "p": f(r.pvalue), "pingouin_h": f(h["H"].iloc[0])}
        k = len(groups)
        for adj in [None, "holm", "bonferroni"]:
            m = sp.posthoc_dunn(pd.DataFrame({"y": y, "g": g}), val_col="y", group_col="g", p_adjust=adj,
                                sort=False).to_numpy()
            case["dunn_" + (adj or "none")] = [f(m[a, b]) for a in range(k) for b in range(a + 1, k)]
        kw.append(case)
    out["kruskal"] = kw

    with open(os.path.join(FIXTURES, "nonparametric_assumptions.json")) as fh:
        fa = json.load(fh)
    out["shapiro"] = [{"id": c["id"], "w": f(stats.shapiro(c["x"]).statistic), "p": f(stats.shapiro(c["x"]).pvalue)}
                      for c in fa["shapiro"]]
    lv = []
    for c in fa["levene"]:
        case = {"id": c["id"]}
        for center in ["mean", "median"]:
            r = stats.levene(*c["groups"], center=center)
            case[center] = {"f": f(r.statistic), "p": f(r.pvalue)}
        lv.append(case)
    out["levene"] = lv

    gh = []
    for c in fa["games_howell"]:
        groups = c["groups"]
        y = np.concatenate(groups)
        g = np.concatenate([[j] * len(v) for j, v in enumerate(groups)])
        r = pg.pairwise_gameshowell(pd.DataFrame({"y": y, "g": g}), dv="y", between="g")
        k = len(groups)
        q = stats.studentized_range.ppf(c["conf_level"], k, r["df"].to_numpy())
        half = q * r["se"].to_numpy() / np.sqrt(2)
        gh.append({"id": c["id"], "diff": [f(v) for v in r["diff"]], "se": [f(v) for v in r["se"]],
                   "t": [f(v) for v in r["T"]], "df": [f(v) for v in r["df"]], "p": [f(v) for v in r["pval"]],
                   "hedges": [f(v) for v in r["hedges"]],
                   "ci_low": [f(v) for v in r["diff"].to_numpy() - half],
                   "ci_high": [f(v) for v in r["diff"].to_numpy() + half]})
    out["games_howell"] = gh

    cq = []
    for c in fa["binary"]:
        n, k = c["n"], c["k"]
        m = np.array(c["values"]).reshape(n, k)
        df = pd.DataFrame({"subject": np.repeat(np.arange(n), k), "cond": np.tile(np.arange(k), n),
                           "y": m.ravel()})
        r = pg.cochran(df, dv="y", within="cond", subject="subject")
        cq.append({"id": c["id"], "q": f(r["Q"].iloc[0]), "p": f(r["p_unc"].iloc[0])})
    out["cochran"] = cq

    with open(os.path.join(FIXTURES, "nonparametric_scipy.json"), "w") as fh:
        json.dump(out, fh, indent=None)
        fh.write("\n")
    print("wrote tests/fixtures/nonparametric_scipy.json (scikit-posthocs", sp.__version__ + ")")


if __name__ == "__main__":
    main()
