"""Generates tests/fixtures/omega.json, the reference values for src/stats/omega.rs
(checked by tests/it/stats_realdata.rs).

    python3 tests/reference/omega.py      # from the crate root; needs Rscript with psych

Data: the first five items (A1-A5, complete cases) of psych's `bfi` data set are not
available offline here, so the package data set used is pingouin's `cronbach_alpha`
questionnaire (complete cases, wide), plus generated one-factor item sets (fixed numpy
seeds): k = 3 to 12 items, n = 10 to 500, continuous and Likert (ties), negatively
loading items (reverse-keyed by omega), weak and strong factors, offsets of 1e6 and 1e9,
tiny and huge units (powers of two).

Expected values (for the stored doubles):
  - the correlation matrix from exact rational sums (fractions.Fraction), mpmath at 40
    digits;
  - the minres loadings: the stationary point of sum_{i<j} (r_ij - l_i l_j)^2, i.e.
    F_i(l) = sum_{j != i} (r_ij - l_i l_j) l_j = 0, found by iterated principal axes in
    numpy and polished by Newton's method (mpmath.findroot with the analytic Jacobian)
    at 40 digits; the sign makes sum(l) >= 0;
  - omega_total = (Vt - sum(1 - l^2)) / Vt and omega_h = (sum |l|)^2 / Vt, Vt the sum of
    the correlation matrix with negatively loading items reverse-keyed (psych::omega).
Every case is cross-checked against psych::omega(nfactors = 1) and psych::fa(fm =
"minres") (tests/reference/omega.R): psych's optimiser stops early, so the script
requires agreement to PSYCH_REL = 1e-4 only (relative, on omega_total, omega_h and every
loading; the largest differences seen are printed, about 1e-5) and stores psych's
values; the Rust test checks the tight values to 1e-10.
"""

import sys
from fractions import Fraction

import mpmath
import numpy as np
import pingouin
import scipy
from realdata_common import mp, one_factor_items, run_r, write_fixture

mpmath.mp.dps = 40
# psych's L-BFGS-B stops at its default tolerance: its loadings and omegas agree with
# the converged fixed point to about 1e-5.
PSYCH_REL = 1e-4


def correlations(items):
    k = len(items)
    fr = [[Fraction(v) for v in item] for item in items]
    cen = []
    for v in fr:
        m = sum(v) / len(v)
        cen.append([x - m for x in v])
    ss = [mp(sum(d * d for d in c)) for c in cen]
    r = mpmath.matrix(k, k)
    for i in range(k):
        r[i, i] = 1
        for j in range(i + 1, k):
            r[i, j] = r[j, i] = mp(sum(a * b for a, b in zip(cen[i], cen[j]))) / mpmath.sqrt(ss[i] * ss[j])
    return r


def minres(r):
    k = r.rows
    rf = np.array([[float(r[i, j]) for j in range(k)] for i in range(k)])
    h = np.array([max(abs(rf[i, j]) for j in range(k) if j != i) for i in range(k)])
    for _ in range(200000):
        s = rf.copy()
        np.fill_diagonal(s, h)
        w, v = np.linalg.eigh(s)
        lam = v[:, -1] * np.sqrt(max(w[-1], 0))
        if lam.sum() < 0:
            lam = -lam
        done = np.max(np.abs(lam**2 - h)) < 1e-14
        h = lam**2
        if done:
            break
    else:
        raise RuntimeError("principal axes did not converge")

    def f(*l):
        return [sum((r[i, j] - l[i] * l[j]) * l[j] for j in range(k) if j != i) for i in range(k)]

    def jac(*l):
        jm = mpmath.matrix(k, k)
        for i in range(k):
            for j in range(k):
                if i == j:
                    jm[i, i] = -sum(l[m] ** 2 for m in range(k) if m != i)
                else:
                    jm[i, j] = r[i, j] - 2 * l[i] * l[j]
        return jm

    sol = mpmath.findroot(f, [mpmath.mpf(float(v)) for v in lam], J=jac, tol=mpmath.mpf(10) ** -35)
    lam = [sol[i] for i in range(k)]
    assert max(abs(x) for x in f(*lam)) < mpmath.mpf(10) ** -30
    assert max(abs(float(a) - b) for a, b in zip(lam, h**0.5 * np.sign(lam))) < 1e-6
    return lam


def expected(items):
    r = correlations(items)
    k = r.rows
    lam = minres(r)
    key = [-1 if l < 0 else 1 for l in lam]
    vt = sum(key[i] * key[j] * r[i, j] for i in range(k) for j in range(k))
    uniq = sum(1 - l * l for l in lam)
    g = sum(abs(l) for l in lam)
    h2 = [float(l * l) for l in lam]
    return {"omega_total": float((vt - uniq) / vt), "omega_h": float(g * g / vt),
            "loadings": [float(l) for l in lam], "reversed": [k_ < 0 for k_ in key],
            "k": k, "n": len(items[0]), "max_communality": max(h2)}


def simulate(rng, n, loadings, **kw):
    return one_factor_items(rng, n, loadings, **kw)


def cases():
    out = []

    def add(name, items, shift=0.0, unit=1.0):
        items = [[v * unit + shift for v in item] for item in items]
        for item in items:
            for v in item:
                assert ((v - shift) / unit) * unit + shift == v, name
        out.append({"name": name, "items": items, "shift": shift, "unit": unit})

    ca = pingouin.read_dataset("cronbach_alpha").pivot(index="Subj", columns="Items", values="Scores").dropna()
    add("pingouin_cronbach_alpha_questionnaire", [ca[c].astype(float).tolist() for c in ca.columns])
    rng = np.random.default_rng(1999)
    specs = [
        ("k3_n10", 10, [0.8, 0.7, 0.6], {}),
        ("k3_n30", 30, [0.7, 0.6, 0.5], {}),
        ("k4_n20", 20, [0.8, 0.7, 0.6, 0.5], {}),
        ("k4_n50_one_negative", 50, [0.8, -0.7, 0.6, 0.5], {}),
        ("k5_n40", 40, [0.7, 0.6, 0.5, 0.6, 0.7], {}),
        ("k5_n100_weak", 100, [0.4, 0.3, 0.35, 0.45, 0.3], {}),
        ("k6_n200", 200, [0.8, 0.7, 0.6, 0.5, -0.4, 0.75], {}),
        ("k6_n60_two_negative", 60, [0.7, -0.6, 0.8, -0.5, 0.6, 0.7], {}),
        ("k8_n150", 150, [0.6, 0.7, 0.5, 0.8, 0.6, 0.4, 0.7, 0.5], {}),
        ("k10_n300", 300, [0.5 + 0.03 * j for j in range(10)], {}),
        ("k12_n500", 500, [0.6] * 12, {}),
        ("k12_n80_mixed", 80, [0.7, -0.6, 0.5, 0.4, -0.7, 0.6, 0.5, 0.3, 0.6, -0.5, 0.4, 0.7], {}),
        ("k4_n25_likert5", 25, [0.8, 0.7, 0.7, 0.6], {"likert": 5}),
        ("k5_n60_likert5", 60, [0.7, 0.6, 0.7, 0.5, 0.6], {"likert": 5}),
        ("k6_n120_likert7", 120, [0.7, 0.6, 0.5, 0.7, -0.6, 0.5], {"likert": 7}),
        ("k8_n40_likert5", 40, [0.6] * 8, {"likert": 5}),
        ("k3_n200_likert7", 200, [0.7, 0.7, 0.6], {"likert": 7}),
        ("k7_n35_integers", 35, [0.7, 0.6, 0.6, 0.5, 0.5, 0.4, 0.7], {"decimals": 0}),
        ("k5_n15_small", 15, [0.8, 0.7, 0.7, 0.6, 0.8], {}),
        ("k9_n90", 90, [0.75, 0.65, 0.55, 0.6, 0.7, 0.5, 0.45, 0.6, 0.8], {}),
        ("k4_n400_strong", 400, [0.9, 0.85, 0.8, 0.9], {}),
        ("k6_n45", 45, [0.5, 0.6, 0.7, 0.5, 0.6, 0.7], {}),
        ("k3_n80_negative_first", 80, [-0.7, 0.6, 0.7], {}),
        ("k10_n60_likert5", 60, [0.6, 0.5, 0.7, 0.6, 0.5, 0.4, 0.6, 0.7, 0.5, 0.6], {"likert": 5}),
        ("k5_n250", 250, [0.55, 0.65, 0.45, 0.7, 0.6], {}),
        ("k7_n70_two_negative", 70, [0.6, 0.7, -0.5, 0.6, 0.5, -0.6, 0.7], {}),
    ]
    for name, n, lam, kw in specs:
        add(name, simulate(rng, n, lam, **kw))
    add("k5_n50_offset_1e6", simulate(rng, 50, [0.7, 0.6, 0.8, 0.5, 0.6]), shift=1e6)
    add("k4_n40_offset_1e9", simulate(rng, 40, [0.8, 0.7, 0.6, 0.7]), shift=1e9)
    add("k6_n60_likert_offset_minus_1e6", simulate(rng, 60, [0.7, 0.6, 0.7, 0.5, 0.6, 0.6], likert=5), shift=-1e6)
    add("k5_n40_tiny_units", simulate(rng, 40, [0.7, 0.6, 0.8, 0.5, 0.6]), unit=2.0**-40)
    add("k5_n40_units_1e300", simulate(rng, 40, [0.7, 0.6, 0.8, 0.5, 0.6]), unit=2.0**1000)
    return out


def main():
    cs = cases()
    r_out = run_r("omega.R", {"cases": cs})
    rel = lambda a, b: abs(a - b) / abs(b)
    fixture_cases = []
    for case, ref in zip(cs, r_out["cases"]):
        name = case["name"]
        assert name == ref["name"]
        exp = expected(case["items"])
        assert exp["max_communality"] < 0.99, (name, "Heywood-like: psych's bounds would bind")
        diffs = [rel(ref[key], exp[key]) for key in ("omega_total", "omega_h")]
        diffs += [rel(a, b) for a, b in zip(ref["loadings"], exp["loadings"])]
        print(f"{name}: max rel difference to psych {max(diffs):.2e}", file=sys.stderr)
        # The same criterion, not another solution: psych's loadings fit no better.
        r = correlations(case["items"])
        obj = lambda l: sum((r[i, j] - l[i] * l[j]) ** 2 for i in range(r.rows) for j in range(i + 1, r.rows))
        assert obj(ref["loadings"]) >= obj(exp["loadings"]) - mpmath.mpf(10) ** -15, name
        assert max(diffs) <= PSYCH_REL, (name, diffs)
        fixture_cases.append({**case, "expected": exp,
                              "psych": {"omega_total": ref["omega_total"], "omega_h": ref["omega_h"],
                                        "loadings": ref["loadings"]}})
    fixture = {
        "generated_by": "tests/reference/omega.py (calls tests/reference/omega.R)",
        "references": {
            "R": r_out["R_version"], "psych": r_out["psych_version"], "pingouin": pingouin.__version__,
            "scipy": scipy.__version__, "mpmath": mpmath.__version__,
            "expected": "minres stationary point polished by Newton at 40 digits on exact correlations",
            "psych": "psych::omega(nfactors = 1) omega.tot / omega_h and psych::fa(fm = 'minres') loadings on"
                     " (items - shift) / unit; agree with `expected` to 1e-4 (psych's optimiser tolerance)",
        },
        "tolerance": {"statistic_rel": 1e-10, "psych_rel": PSYCH_REL},
        "cases": fixture_cases,
    }
    write_fixture("omega.json", fixture)


if __name__ == "__main__":
    main()
