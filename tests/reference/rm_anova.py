"""Adds pingouin and exact reference values to tests/fixtures/rm_anova.json.

Run after tests/reference/rm_anova.R (which generates the datasets and R values),
from the crate root:  python3 tests/reference/rm_anova.py

Per case it stores
  pingouin: pingouin.rm_anova(correction=True, detailed=True) (SS, F, p, GG eps and p,
            Mauchly W and p, generalized eta^2) and pingouin.epsilon(correction="hf")
            (pingouin caps HF at 1; afex/car do not);
  exact:    the statistics in exact rational arithmetic on the double-precision data
            (fractions.Fraction), rounded once to double: SS_effect, SS_subject,
            SS_error, F, MSE, eta^2s, GG and HF epsilon (tr(S) = tr(V)/(n-1),
            tr(S^2) = tr(V^2)/(n-1)^2 for the double-centred cross-product V) and
            Mauchly's W (det S from the integer Helmert contrasts H: det(C V C') =
            det(H V H') / prod j(j+1)); the p-values are then scipy.stats on those
            exact statistics (f.sf, chi2.sf; Mauchly's chi^2 approximation as R / car);
  inaccurate: per reference source ("r", "r_hand", "r_stats_mauchly", "pingouin"), a note when one of its
            statistics differs from the exact value by more than 1e-11 relative, a tenth of
            the tests' tolerance (afex/car and pingouin lose digits under large subject
            offsets); the tests do not compare with a flagged source for that case.
"""
import json
import math
from fractions import Fraction

import numpy as np
import pandas as pd
import pingouin as pg
import scipy.stats

PATH = "tests/fixtures/rm_anova.json"
FLAG = 1e-11


def det(a):
    a = [row[:] for row in a]
    m = len(a)
    d = Fraction(1)
    for j in range(m):
        piv = next((i for i in range(j, m) if a[i][j] != 0), None)
        if piv is None:
            return Fraction(0)
        if piv != j:
            a[j], a[piv] = a[piv], a[j]
            d = -d
        d *= a[j][j]
        for i in range(j + 1, m):
            r = a[i][j] / a[j][j]
            for l in range(j, m):
                a[i][l] -= r * a[j][l]
    return d


def exact(values, n, k):
    x = [Fraction(v) for v in values]
    rows = [x[i * k:(i + 1) * k] for i in range(n)]
    g = sum(x) / (n * k)
    rm = [sum(r) / k for r in rows]
    cm = [sum(rows[i][j] for i in range(n)) / n for j in range(k)]
    e = [[rows[i][j] - rm[i] - cm[j] + g for j in range(k)] for i in range(n)]
    ss_effect = n * sum((c - g) ** 2 for c in cm)
    ss_subject = k * sum((r - g) ** 2 for r in rm)
    ss_error = sum(v * v for row in e for v in row)
    p = k - 1
    df1, df2 = p, (n - 1) * p
    f = (ss_effect / df1) / (ss_error / df2)
    out = {"ss_effect": ss_effect, "ss_subject": ss_subject, "ss_error": ss_error, "F": f,
           "mse": ss_error / df2, "partial_eta_sq": ss_effect / (ss_effect + ss_error),
           "generalized_eta_sq": ss_effect / (ss_effect + ss_subject + ss_error)}
    out = {key: float(v) for key, v in out.items()}
    fl = float(f)
    out["p"] = float(scipy.stats.f.sf(fl, df1, df2))
    if k > 2:
        nu = n - 1
        V = [[sum(e[i][a] * e[i][b] for i in range(n)) for b in range(k)] for a in range(k)]
        tr = sum(V[a][a] for a in range(k)) / nu
        tr2 = sum(V[a][b] ** 2 for a in range(k) for b in range(k)) / nu ** 2
        gg = tr * tr / (p * tr2)
        hf_den = p * (nu - p * gg)
        hf = (n * p * gg - 2) / hf_den
        out["eps_gg"] = float(gg)
        out["eps_hf"] = float(hf)
        hfc = min(1.0, float(hf))
        out["p_gg"] = float(scipy.stats.f.sf(fl, float(gg) * df1, float(gg) * df2))
        out["p_hf"] = float(scipy.stats.f.sf(fl, hfc * df1, hfc * df2))
        if nu >= p:
            # Integer Helmert rows h_a = (1, ..., 1, -(a+1), 0, ...), |h_a|^2 = (a+1)(a+2).
            H = [[1 if j <= a else (-(a + 1) if j == a + 1 else 0) for j in range(k)] for a in range(p)]
            HV = [[sum(H[a][j] * V[j][l] for j in range(k)) for l in range(k)] for a in range(p)]
            HVH = [[sum(HV[a][l] * H[b][l] for l in range(k)) for b in range(p)] for a in range(p)]
            norm = math.prod((a + 1) * (a + 2) for a in range(p))
            det_s = det(HVH) / norm / Fraction(nu) ** p
            w = det_s / (tr / p) ** p
            out["mauchly_w"] = float(w)
            log_w = math.log(w)  # the exact W rounded once, then its log in double
            rho = 1 - (2 * p * p + p + 2) / (6 * p * nu)
            w2 = (p + 2) * (p - 1) * (p - 2) * (2 * p ** 3 + 6 * p * p + 3 * k + 2) / (288 * (nu * p * rho) ** 2)
            z = -nu * rho * log_w
            df = p * (p + 1) / 2 - 1
            p1, p2 = scipy.stats.chi2.sf(z, df), scipy.stats.chi2.sf(z, df + 4)
            out["mauchly_p"] = float(p1 + w2 * (p2 - p1))
    return out


STATS = ["F", "ss_effect", "ss_subject", "ss_error", "mse", "partial_eta_sq", "generalized_eta_sq",
         "eps_gg", "eps_hf", "mauchly_w"]


def inaccuracy(ref, ex):
    worst, field = 0.0, None
    for key in STATS:
        if ref.get(key) is not None and key in ex:
            d = abs(ref[key] - ex[key]) / max(abs(ex[key]), 1e-300)
            if d > worst:
                worst, field = d, key
    return worst, field


with open(PATH) as fh:
    data = json.load(fh)

for case in data["cases"]:
    n, k = case["n"], case["k"]
    m = np.asarray(case["values"], dtype=float).reshape(n, k)
    long = pd.DataFrame({"id": np.repeat(np.arange(n), k), "cond": np.tile(np.arange(k), n), "y": m.ravel()})
    a = pg.rm_anova(data=long, dv="y", within="cond", subject="id", correction=True, detailed=True)
    row = a.iloc[0]
    pgv = {"ss_effect": float(row["SS"]), "ss_error": float(a.iloc[1]["SS"]), "F": float(row["F"]),
           "p": float(row["p_unc"]), "generalized_eta_sq": float(row["ng2"]), "eps_gg": float(row["eps"])}
    if "p_GG_corr" in a.columns:
        pgv["p_gg"] = float(row["p_GG_corr"])
    if "W_spher" in a.columns and np.isfinite(row["W_spher"]):
        pgv["mauchly_w"] = float(row["W_spher"])
        # With n - 1 < k - 1 the contrast covariance is singular by construction:
        # pingouin then reports p = 0, where the test is undefined (rm_anova: NaN).
        if n - 1 >= k - 1:
            pgv["mauchly_p"] = float(row["p_spher"])
    pgv["eps_hf_capped"] = float(pg.epsilon(long, dv="y", within="cond", subject="id", correction="hf"))
    case["pingouin"] = pgv
    case["exact"] = exact(case["values"], n, k)
    flags = {}
    for source in ["r", "r_hand", "r_stats_mauchly", "pingouin"]:
        if source not in case:
            continue
        worst, field = inaccuracy(case[source], case["exact"])
        if worst > FLAG:
            flags[source] = f"{field} differs from the exact value by {worst:.1e} (relative)"
    if flags:
        case["inaccurate"] = flags
        print(case["name"], flags)
    else:
        case.pop("inaccurate", None)

data["python_versions"] = {"pingouin": pg.__version__, "scipy": scipy.__version__}
with open(PATH, "w") as fh:
    json.dump(data, fh, indent=1)
    fh.write("\n")
print(f"added pingouin/exact values to {len(data['cases'])} cases in {PATH}")
