"""Generates tests/fixtures/rm_corr.json, the reference values for
src/stats/rm_corr.rs (checked by tests/it/stats_realdata.rs).

    python3 tests/reference/rm_corr.py      # from the crate root

Data: pingouin's `rm_corr` data set (Bakdash & Marusich 2017: pH and PaCO2) and
generated sets (fixed numpy seeds): few and many subjects, unequal rows per subject,
interleaved rows, Likert-like ties, negative and near-zero association, offsets of 1e6
and 1e9 with spreads of order 1, tiny and huge units (powers of two, 2^-40 to 2^1000).

Expected values:
  - r, t and the slope from exact rational sums of the subject-centred data
    (fractions.Fraction on the stored doubles), rounded once to double with mpmath at
    50 digits; df = N - n - 1;
  - p = 2 * scipy.stats.t.sf(|t|, df);
  - ci = tanh(atanh r -/+ norm.ppf((1 + c)/2) / sqrt(df - 1)), the interval of
    pingouin.rm_corr (compute_esci with n = df + 2), unrounded;
and every case is cross-checked here against pingouin.rm_corr (r, dof, pval, CI95 to
its 2 decimals) and pingouin.ancova(...).bw_ (slope): the script stops if they disagree
beyond 1e-9 relative (p: 1e-8). For the large-offset sets pingouin is given the data
with the offset subtracted (exact in doubles), because its least squares lose every
digit on 1e9 + O(1), and with units far from 1 divided out (powers of two, exact);
its r on the raw data is stored as `r_on_raw_data`.
"""

from fractions import Fraction

import mpmath
import numpy as np
import pandas as pd
import pingouin
import scipy
from scipy.stats import norm, t as tdist
from realdata_common import mp, write_fixture

mpmath.mp.dps = 50


def exact(subjects, x, y):
    groups = {}
    for s, a, b in zip(subjects, x, y):
        groups.setdefault(s, []).append((Fraction(a), Fraction(b)))
    sxx = syy = sxy = Fraction(0)
    for rows in groups.values():
        mx = sum(a for a, _ in rows) / len(rows)
        my = sum(b for _, b in rows) / len(rows)
        for a, b in rows:
            sxx += (a - mx) ** 2
            syy += (b - my) ** 2
            sxy += (a - mx) * (b - my)
    df = len(x) - len(groups) - 1
    r = mp(sxy) / mpmath.sqrt(mp(sxx) * mp(syy))
    t = r * mpmath.sqrt(df / (1 - r * r))
    slope = mp(sxy) / mp(sxx)
    return float(r), float(t), float(slope), df, len(groups)


def case(name, subjects, x, y, conf=0.95, shift=(0.0, 0.0), unit=(1.0, 1.0)):
    x = [float(v) for v in x]
    y = [float(v) for v in y]
    subjects = [str(s) for s in subjects]
    r, t, slope, df, ns = exact(subjects, x, y)
    p = float(2 * tdist.sf(abs(t), df))
    h = norm.ppf((1 + conf) / 2) / np.sqrt(df - 1)
    lo, hi = float(np.tanh(np.arctanh(r) - h)), float(np.tanh(np.arctanh(r) + h))
    # pingouin sees the data with the offsets subtracted (exact in double precision,
    # so r, p and the slope are unchanged): its least squares lose every digit on
    # values like 1e9 + O(1) otherwise. Its answer on the raw data is stored too.
    # Likewise for units far from 1, divided out exactly (powers of two).
    xs = [(v - shift[0]) / unit[0] for v in x]
    ys = [(v - shift[1]) / unit[1] for v in y]
    assert all(a * unit[0] + shift[0] == b for a, b in zip(xs, x))
    assert all(a * unit[1] + shift[1] == b for a, b in zip(ys, y))
    r2, t2, slope2, _, _ = exact(subjects, xs, ys)
    assert (r2, t2) == (r, t) and slope2 * unit[1] / unit[0] == slope
    data = pd.DataFrame({"s": subjects, "x": xs, "y": ys})
    pg = pingouin.rm_corr(data=data, x="x", y="y", subject="s")
    bw = pingouin.ancova(data=data, dv="y", covar="x", between="s").bw_
    try:
        raw = float(pingouin.rm_corr(data=pd.DataFrame({"s": subjects, "x": x, "y": y}), x="x", y="y",
                                     subject="s")["r"].iloc[0])
    except (AssertionError, ValueError, np.linalg.LinAlgError) as e:  # pingouin fails outright
        raw = f"error: {type(e).__name__}"
    rel = lambda a, b: abs(a - b) / abs(b)
    assert rel(pg["r"].iloc[0], r) <= 1e-9, (name, pg["r"].iloc[0], r)
    assert rel(pg["pval"].iloc[0], p) <= 1e-8, (name, pg["pval"].iloc[0], p)
    assert rel(bw, slope2) <= 1e-9, (name, bw, slope2)
    assert int(pg["dof"].iloc[0]) == df
    if conf == 0.95:
        assert np.allclose(np.round([lo, hi], 2), pg["CI95"].iloc[0], rtol=0, atol=1e-12), (name, lo, hi)
    return {
        "name": name, "subjects": subjects, "x": x, "y": y, "conf_level": conf,
        "expected": {"r": r, "df": float(df), "t": t, "p": p, "ci_low": lo, "ci_high": hi,
                     "slope": slope, "n_subjects": ns, "n": len(x)},
        "pingouin": {"r": float(pg["r"].iloc[0]), "pval": float(pg["pval"].iloc[0]),
                     "ci95_rounded": [float(v) for v in pg["CI95"].iloc[0]], "bw": float(bw),
                     "shift_removed": list(shift), "unit_divided_out": list(unit),
                     "r_on_raw_data": raw},
    }


def generated(rng, name, n_subj, rows, rho, conf=0.95, offset=(0.0, 0.0), scale=(1.0, 1.0),
              ties=None, shuffle=False, between=3.0):
    subjects, x, y = [], [], []
    for s in range(n_subj):
        m = rows if isinstance(rows, int) else int(rng.integers(rows[0], rows[1] + 1))
        bx, by = between * rng.standard_normal(2)
        e1 = rng.standard_normal(m)
        e2 = rho * e1 + np.sqrt(1 - rho * rho) * rng.standard_normal(m)
        xs, ys = bx + e1, by + e2
        if ties:
            xs, ys = np.clip(np.round(xs + 3), 1, ties), np.clip(np.round(ys + 3), 1, ties)
        else:
            xs, ys = np.round(xs, 3), np.round(ys, 3)
        subjects += [f"S{s + 1:02d}"] * m
        x += list(offset[0] + scale[0] * xs)
        y += list(offset[1] + scale[1] * ys)
    if shuffle:
        order = rng.permutation(len(x))
        subjects, x, y = [subjects[i] for i in order], [x[i] for i in order], [y[i] for i in order]
    return case(name, subjects, x, y, conf=conf, shift=offset, unit=scale)


def varies_within(c):
    groups = {}
    for s, a, b in zip(c["subjects"], c["x"], c["y"]):
        groups.setdefault(s, []).append((a, b))
    ok = lambda k: any(len({r[k] for r in g}) > 1 for g in groups.values())
    return ok(0) and ok(1)


def cases():
    out = []
    d = pingouin.read_dataset("rm_corr")
    out.append(case("pingouin_rm_corr_pH_PacO2", d["Subject"].tolist(), d["pH"].tolist(), d["PacO2"].tolist()))
    out.append(case("pingouin_rm_corr_PacO2_pH", d["Subject"].tolist(), d["PacO2"].tolist(), d["pH"].tolist()))
    out.append(case("pingouin_rm_corr_conf90", d["Subject"].tolist(), d["pH"].tolist(), d["PacO2"].tolist(),
                    conf=0.90))
    rng = np.random.default_rng(20261217)
    specs = [
        ("s3_r2_minimal", 3, 2, 0.5, {}),
        ("s3_r3", 3, 3, 0.7, {}),
        ("s4_r5_negative", 4, 5, -0.6, {}),
        ("s5_r4_near_zero", 5, 4, 0.0, {}),
        ("s6_unequal_2to8", 6, (2, 8), 0.4, {}),
        ("s8_r3_conf99", 8, 3, 0.5, {"conf": 0.99}),
        ("s10_r6", 10, 6, 0.3, {}),
        ("s12_unequal_shuffled", 12, (2, 6), -0.3, {"shuffle": True}),
        ("s15_r2_pairs", 15, 2, 0.6, {}),
        ("s20_r10", 20, 10, 0.2, {}),
        ("s30_unequal_3to12", 30, (3, 12), 0.5, {}),
        ("s50_r4", 50, 4, -0.1, {}),
        ("s8_likert5_ties", 8, 6, 0.6, {"ties": 5}),
        ("s12_likert7_ties_shuffled", 12, (3, 7), 0.4, {"ties": 7, "shuffle": True}),
        ("s5_likert5_ties_small", 5, 3, 0.7, {"ties": 5}),
        ("s6_strong_0.95", 6, 5, 0.95, {}),
        ("s6_strong_negative", 6, 5, -0.97, {}),
        ("s10_offset_1e6", 10, 5, 0.5, {"offset": (1e6, 1e6)}),
        ("s10_offset_1e6_x_only", 10, 5, -0.5, {"offset": (1e6, 0.0)}),
        ("s7_offset_1e9", 7, 4, 0.6, {"offset": (1e9, -1e9)}),
        ("s8_tiny_units", 8, 4, 0.5, {"scale": (2.0**-30, 2.0**-40)}),
        ("s8_huge_units", 8, 4, 0.5, {"scale": (2.0**40, 2.0**50)}),
        ("s8_mixed_units", 8, 4, -0.4, {"scale": (2.0**-20, 2.0**20)}),
        ("s6_units_1e300", 6, 4, 0.5, {"scale": (2.0**1000, 2.0**-1000)}),
        ("s4_between_dominant", 4, 4, 0.5, {"between": 100.0}),
        ("s6_no_between", 6, 4, 0.5, {"between": 0.0}),
        ("s9_conf80", 9, 3, 0.3, {"conf": 0.80}),
        ("s25_r3_shuffled", 25, 3, 0.25, {"shuffle": True}),
        ("s40_unequal_2to5", 40, (2, 5), 0.35, {}),
        ("s3_r12", 3, 12, -0.45, {}),
        ("s100_r2", 100, 2, 0.4, {}),
    ]
    for name, ns, rows, rho, kw in specs:
        while True:
            c = generated(rng, name, ns, rows, rho, **kw)
            if varies_within(c):
                break
        out.append(c)
    return out


def main():
    cs = cases()
    fixture = {
        "generated_by": "tests/reference/rm_corr.py",
        "references": {
            "pingouin": pingouin.__version__, "scipy": scipy.__version__, "mpmath": mpmath.__version__,
            "r, t, slope": "exact rational sums of subject-centred data (fractions), mpmath 50 digits",
            "p": "2 * scipy.stats.t.sf(|t|, df)",
            "ci": "pingouin.rm_corr interval (Fisher z with n = df + 2), unrounded",
            "pingouin": "pingouin.rm_corr r, pval, CI95 (2 decimals); pingouin.ancova bw_",
        },
        "tolerance": {"statistic_rel": 1e-10, "p_rel": 1e-8},
        "cases": cs,
    }
    write_fixture("rm_corr.json", fixture)


if __name__ == "__main__":
    main()
