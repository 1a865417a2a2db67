"""Exact and pingouin reference values for the factorial (within x between) ANOVA.

Reads tests/fixtures/factorial.json (written by tests/reference/factorial.R) and adds
to every case:
  * exact: the type III univariate ANOVA in exact rational arithmetic on the double
    data (fractions.Fraction): integer Helmert contrasts C_W for each within term
    (Kronecker products with vectors of ones for the other factors) and K_B for each
    between term; z_s = C_W y_s; cell means Z; error SSCP E; hypothesis SSCP
    H = (K Z)' (K D K')^-1 (K Z), D = diag(1/n_c); SS = tr(H (C C')^-1),
    SS_error = tr(E (C C')^-1) (car's univariate tests). GG epsilon, HF epsilon
    ((nu+1) p gg - 2) / (p (nu - p gg)) and Mauchly's W = det(T) / (tr(T)/p)^p with
    T = E (C C')^-1 are exact; p-values from SciPy on the exact F and df, Mauchly's p
    from R's chi-square approximation on the exact log W. Generalised eta^2 as afex:
    SS / (SS + sum of the error SS of every stratum).
  * emmeans Tukey pairs: p_scipy = scipy.stats.studentized_range.sf(|t| sqrt 2, k, df) and
    lower_scipy / upper_scipy from its ppf, with R's t (accurate to 1e-13) and k the
    number of means in the by group: R's ptukey is accurate to only about 1e-8.
  * pingouin: pingouin.rm_anova (two within factors) and pingouin.mixed_anova (one
    between, one within factor), where pingouin defines the same quantities.
A source (r) that is more than 1e-11 relative off the exact value on a statistic is
flagged in the case (`inaccurate`), with its worst error, and not compared there.

Run from the crate root after factorial.R:  python3 tests/reference/factorial.py
"""

import json
import math
import warnings
from fractions import Fraction
from itertools import product

import numpy as np
import pandas as pd
import pingouin as pg
import scipy
from scipy import stats

PATH = "tests/fixtures/factorial.json"
# pingouin >= 0.6 names the uncorrected p-value `p_unc` (earlier `p-unc`).
P_UNC = "p_unc"


def terms(k):
    """Terms of the full factorial over k factors in R's order."""
    out = [tuple(i for i in range(k) if mask >> i & 1) for mask in range(1 << k)]
    return sorted(out, key=lambda t: (len(t), t))


def contrast(levels, term):
    """Integer contrast matrix (list of rows) of `term` over the cells (last factor fastest)."""
    rows = [[1]]
    for i, l in enumerate(levels):
        if i in term:
            f = [[1 if j <= a else (-(a + 1) if j == a + 1 else 0) for j in range(l)] for a in range(l - 1)]
        else:
            f = [[1] * l]
        rows = [[x * y for x in r for y in fr] for r in rows for fr in f]
    return rows


def matmul(a, b):
    return [[sum(x * y for x, y in zip(r, c)) for c in zip(*b)] for r in a]


def transpose(a):
    return [list(c) for c in zip(*a)]


def inverse(a):
    n = len(a)
    m = [list(r) + [Fraction(int(i == j)) for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        piv = next(r for r in range(c, n) if m[r][c] != 0)
        m[c], m[piv] = m[piv], m[c]
        pv = m[c][c]
        m[c] = [x / pv for x in m[c]]
        for r in range(n):
            if r != c and m[r][c] != 0:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [r[n:] for r in m]


def det(a):
    n = len(a)
    m = [list(r) for r in a]
    d = Fraction(1)
    for c in range(n):
        piv = next((r for r in range(c, n) if m[r][c] != 0), None)
        if piv is None:
            return Fraction(0)
        if piv != c:
            m[c], m[piv] = m[piv], m[c]
            d = -d
        d *= m[c][c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return d


def trace(a):
    return sum(a[i][i] for i in range(len(a)))


def flog(q):
    """log of a positive Fraction without overflow."""
    return math.log(q.numerator) - math.log(q.denominator)


def mauchly_p(log_w, nu, p, k):
    """R's chi-square approximation (car:::summary.Anova.mlm): k is the number of within
    cells (the rows of car's P), p the number of contrasts."""
    rho = 1 - (2 * p * p + p + 2) / (6 * p * nu)
    w2 = (p + 2) * (p - 1) * (p - 2) * (2 * p**3 + 6 * p * p + 3 * k + 2) / (288 * (nu * p * rho) ** 2)
    z = -nu * rho * log_w
    f = p * (p + 1) / 2 - 1
    p1 = stats.chi2.sf(z, f)
    p2 = stats.chi2.sf(z, f + 4)
    return p1 + w2 * (p2 - p1)


def name_of(case, b, w):
    return ":".join([case["between"][i]["name"] for i in b] + [case["within"][i]["name"] for i in w])


def exact(case):
    wl = [f["levels"] for f in case["within"]]
    bl = [f["levels"] for f in case["between"]]
    cells = math.prod(wl)
    g = math.prod(bl)
    groups = case["groups"]
    n = len(groups)
    y = [[Fraction(v) for v in case["values"][s * cells:(s + 1) * cells]] for s in range(n)]
    counts = [groups.count(c) for c in range(g)]
    nu = n - g
    strata = []
    for w in terms(len(wl)):
        c = contrast(wl, w)
        m = len(c)
        z = [[sum(ci * yi for ci, yi in zip(row, y[s])) for row in c] for s in range(n)]
        means = [[sum(z[s][a] for s in range(n) if groups[s] == cell) / counts[cell] for a in range(m)]
                 for cell in range(g)]
        e = [[Fraction(0)] * m for _ in range(m)]
        for s in range(n):
            r = [z[s][a] - means[groups[s]][a] for a in range(m)]
            for a in range(m):
                for b in range(m):
                    e[a][b] += r[a] * r[b]
        ptp_inv = inverse(matmul(c, transpose(c)))
        t = matmul(e, ptp_inv)
        strata.append((w, m, means, e, ptp_inv, t, trace(t)))
    sse_total = sum(s[6] for s in strata)
    effects = {}
    sph = {}
    for (w, m, means, e, ptp_inv, t, sse) in strata:
        eps = None
        if m > 1:
            tr = trace(t)
            gg = tr * tr / (m * trace(matmul(t, t)))
            den = m * (nu - m * gg)
            hf = ((nu + 1) * m * gg - 2) / den if den != 0 else None
            wq = det(t) / (tr / m) ** m
            entry = {"eps_gg": float(gg), "eps_hf": None if hf is None else float(hf),
                     "mauchly_w": float(wq)}
            if nu >= m and wq > 0:
                entry["mauchly_p"] = float(mauchly_p(flog(wq), nu, m, cells))
            sph[name_of(case, (), w)] = entry
            eps = (gg, hf)
        for b in terms(len(bl)):
            if not w and not b:
                continue
            k = contrast(bl, b)
            kz = matmul(k, means)
            kdk = [[sum(Fraction(ki[c] * kj[c], counts[c]) for c in range(g)) for kj in k] for ki in k]
            h = matmul(matmul(transpose(kz), inverse(kdk)), kz)
            ss = trace(matmul(h, ptp_inv))
            df1 = len(k) * m
            df2 = nu * m
            f = (ss / df1) / (sse / df2)
            ff = float(f)
            r = {"ss": float(ss), "ss_error": float(sse), "df1": df1, "df2": df2, "mse": float(sse / df2),
                 "F": ff, "p": float(stats.f.sf(ff, df1, df2)),
                 "partial_eta_sq": float(ss / (ss + sse)), "generalized_eta_sq": float(ss / (ss + sse_total))}
            if eps is not None:
                gg, hf = eps
                hfc = Fraction(1) if hf is None or hf > 1 else hf
                r["eps_gg"] = float(gg)
                r["eps_hf"] = None if hf is None else float(hf)
                r["p_gg"] = float(stats.f.sf(ff, float(gg * df1), float(gg * df2)))
                r["p_hf"] = float(stats.f.sf(ff, float(hfc * df1), float(hfc * df2)))
            effects[name_of(case, b, w)] = r
    return {"effects": effects, "sphericity": sph}


def rss_cells(x_cols, means, counts):
    """Sum over cells of n_c (mean_c - fitted_c)^2 of the weighted least-squares fit of
    the cell means on the columns `x_cols` (each a list over the cells), exactly."""
    a = [[sum(Fraction(n) * u * v for u, v, n in zip(ci, cj, counts)) for cj in x_cols] for ci in x_cols]
    b = [sum(Fraction(n) * u * m for u, m, n in zip(ci, means, counts)) for ci in x_cols]
    ainv = inverse(a)
    fit = sum(b[i] * ainv[i][j] * b[j] for i in range(len(b)) for j in range(len(b)))
    return sum(Fraction(n) * m * m for m, n in zip(means, counts)) - fit


def exact_between(case):
    """Type II and III sums of squares (as differences of exact residual sums of squares
    of the cell-level model), F, p and partial omega^2; Levene's test on the exact
    absolute deviations from cell means and medians."""
    bl = [f["levels"] for f in case["between"]]
    g = math.prod(bl)
    groups = case["groups"]
    y = [Fraction(v) for v in case["values"]]
    n = len(y)
    counts = [groups.count(c) for c in range(g)]
    means = [sum(v for v, c in zip(y, groups) if c == cell) / counts[cell] for cell in range(g)]
    sse = sum((v - means[c]) ** 2 for v, c in zip(y, groups))
    df2 = n - g
    mse = sse / df2
    all_terms = terms(len(bl))
    cols = {t: contrast(bl, t) for t in all_terms}  # each row is a column of X over the cells
    out = {}
    for kind in ("type2", "type3"):
        eff = {}
        for b in all_terms[1:]:
            m0 = [t for t in all_terms if t != b and (kind == "type3" or not set(b) <= set(t))]
            x0 = [c for t in m0 for c in cols[t]]
            ss = rss_cells(x0, means, counts) - rss_cells(x0 + cols[b], means, counts)
            df1 = len(cols[b])
            f = (ss / df1) / mse
            eff[name_of(case, b, ())] = {
                "ss": float(ss), "df1": df1, "df2": df2, "mse": float(mse), "F": float(f),
                "p": float(stats.f.sf(float(f), df1, df2)), "partial_eta_sq": float(ss / (ss + sse)),
                "partial_omega_sq": float((ss - df1 * mse) / (ss + (n - df1) * mse))}
        out[kind] = eff
    for center in ("mean", "median"):
        dev = []
        for v, c in zip(y, groups):
            cell = sorted(u for u, d in zip(y, groups) if d == c)
            if center == "mean":
                m = means[c]
            else:
                k = len(cell)
                m = cell[k // 2] if k % 2 else (cell[k // 2 - 1] + cell[k // 2]) / 2
            dev.append(abs(v - m))
        dm = [sum(v for v, c in zip(dev, groups) if c == cell) / counts[cell] for cell in range(g)]
        grand = sum(dev) / n
        ssb = sum(counts[c] * (dm[c] - grand) ** 2 for c in range(g))
        ssw = sum((v - dm[c]) ** 2 for v, c in zip(dev, groups))
        f = (ssb / (g - 1)) / (ssw / (n - g))
        out["levene_" + center] = {"F": float(f), "df1": g - 1, "df2": n - g,
                                   "p": float(stats.f.sf(float(f), g - 1, n - g))}
    return out


def long_frame(case):
    wl = [f["levels"] for f in case["within"]]
    bl = [f["levels"] for f in case["between"]]
    wcells = list(product(*[range(l) for l in wl]))
    bcells = list(product(*[range(l) for l in bl]))
    rows = []
    for s, grp in enumerate(case["groups"]):
        for c, lv in enumerate(wcells):
            row = {"id": s, "y": case["values"][s * len(wcells) + c]}
            for f, l in zip(case["within"], lv):
                row[f["name"]] = f"{f['name']}{l + 1}"
            for f, l in zip(case["between"], bcells[grp]):
                row[f["name"]] = f"{f['name']}{l + 1}"
            rows.append(row)
    return pd.DataFrame(rows)


def pingouin_values(case):
    nw, nb = len(case["within"]), len(case["between"])
    df = long_frame(case)
    out = {}
    if nw == 2 and nb == 0:
        a, b = case["within"][0]["name"], case["within"][1]["name"]
        t = pg.rm_anova(df, dv="y", within=[a, b], subject="id", detailed=True)
        for _, r in t.iterrows():
            name = r["Source"].replace(" * ", ":")
            out[name] = {"ss": r["SS"], "df1": r["ddof1"], "df2": r["ddof2"], "mse": r["SS"] / r["ddof1"] / r["F"],
                         "F": r["F"], "p": r[P_UNC], "generalized_eta_sq": r["ng2"]}
            if r["ddof1"] > 1:
                out[name].update({"eps_gg": r["eps"], "p_gg": r["p_GG_corr"], "mauchly_w": r["W_spher"],
                                  "mauchly_p": r["p_spher"]})
    elif nw == 1 and nb == 1:
        counts = [case["groups"].count(c) for c in range(case["between"][0]["levels"])]
        if len(set(counts)) != 1:
            return None  # pingouin's mixed_anova is not the type III analysis for unequal groups
        w, b = case["within"][0]["name"], case["between"][0]["name"]
        t = pg.mixed_anova(df, dv="y", within=w, between=b, subject="id", correction=False)
        for _, r in t.iterrows():
            name = {"Interaction": f"{b}:{w}"}.get(r["Source"], r["Source"])
            out[name] = {"ss": r["SS"], "df1": r["DF1"], "df2": r["DF2"], "F": r["F"], "p": r[P_UNC],
                         "partial_eta_sq": r["np2"]}
    else:
        return None
    return {k: {f: float(v) for f, v in d.items()} for k, d in out.items()}


def flag(case, source, ref):
    """Worst relative error of `source` against the exact values over the statistics."""
    worst = 0.0
    effects = case[source]["effects"] if source == "r" else case[source]
    for name, want in ref["effects"].items():
        got = effects.get(name, {})
        for f in ("ss", "ss_error", "F", "mse", "partial_eta_sq", "generalized_eta_sq", "eps_gg", "eps_hf"):
            if got.get(f) is None or want.get(f) is None:
                continue
            err = abs(got[f] - want[f]) / abs(want[f]) if want[f] != 0 else abs(got[f])
            worst = max(worst, err)
    return worst


def tukey_scipy(case):
    for entry in case.get("emmeans", []):
        pairs = entry["pairs"]["tukey"]
        groups = {}
        for pr in pairs:
            groups.setdefault(tuple(pr["by_levels"]), []).append(pr)
        for prs in groups.values():
            k = round((1 + math.sqrt(1 + 8 * len(prs))) / 2)  # m = k (k - 1) / 2 pairs
            for pr in prs:
                df = pr["df"]
                pr["p_scipy"] = float(stats.studentized_range.sf(abs(pr["t"]) * math.sqrt(2), k, df))
                half = float(stats.studentized_range.ppf(0.95, k, df)) / math.sqrt(2) * pr["se"]
                pr["lower_scipy"] = pr["estimate"] - half
                pr["upper_scipy"] = pr["estimate"] + half


def main():
    with open(PATH) as fh:
        fx = json.load(fh)
    warnings.simplefilter("ignore")
    flagged = []
    for case in fx["cases"]:
        ref = exact(case)
        case["exact"] = ref
        if not case["within"]:
            case["exact_between"] = exact_between(case)
        worst = flag(case, "r", ref)
        if worst > 1e-11:
            case.setdefault("inaccurate", {})["r"] = worst
            flagged.append((case["name"], worst))
        tukey_scipy(case)
        pv = pingouin_values(case)
        if pv is not None:
            case["pingouin"] = pv
            worst = flag(case, "pingouin", ref)
            if worst > 1e-11:
                case.setdefault("inaccurate", {})["pingouin"] = worst
                flagged.append((case["name"] + " (pingouin)", worst))
    fx["python_versions"] = {"python_scipy": scipy.__version__, "pingouin": pg.__version__, "numpy": np.__version__}
    with open(PATH, "w") as fh:
        json.dump(fx, fh, indent=1)
        fh.write("\n")
    print(len(fx["cases"]), "cases; R flagged as inaccurate:")
    for name, w in flagged:
        print(f"  {name}: {w:.2e}")


if __name__ == "__main__":
    main()
