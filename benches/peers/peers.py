"""Times pingouin on the dataset the Rust benchmarks use and prints the
ratios of pingouin's and R's times to study's.

Usage (peers.sh runs this): python3 peers.py DATA.csv R_RESULTS.json CRITERION_DIR

- pingouin: rm_anova(dv, within, subject, correction=True) (Mauchly, GG, HF)
  and pairwise_tukey(dv, between=within factor) (pingouin has no
  within-subject Tukey; this is the call of the same shape);
- the rank tests and Shapiro-Wilk on the data of benches/stats.rs
  (benches/data/np_*.csv, make_data.py): pingouin friedman, wilcoxon, mwu,
  normality and SciPy friedmanchisquare, wilcoxon, mannwhitneyu, shapiro;
- the factorial designs (benches/data/factorial_*.csv): pingouin rm_anova
  with two within factors and mixed_anova;
- R_RESULTS.json: what peers.R printed;
- CRITERION_DIR: criterion's output folder (target/criterion); each Rust
  figure is the median point estimate of <id>/new/estimates.json.

Each peer figure is the median over 7 rounds of the mean time per call in a
round (timeit, rounds of at least 0.2 s).
"""

import json
import os
import sys
import timeit
import warnings

import numpy as np
import pandas as pd
import pingouin as pg
import scipy
from scipy import stats

warnings.filterwarnings("ignore")


def per_call(fn, rounds=7, min_time=0.2):
    """Median over rounds of the mean seconds per call."""
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    number = max(1, int(number * min_time / 0.2))
    times = sorted(t / number for t in timer.repeat(repeat=rounds, number=number))
    return times[len(times) // 2]


def rust_seconds(criterion_dir, bench_id):
    path = os.path.join(criterion_dir, bench_id, "new", "estimates.json")
    try:
        with open(path) as f:
            return json.load(f)["median"]["point_estimate"] * 1e-9
    except OSError:
        return None


def fmt(seconds):
    if seconds is None:
        return "–"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} µs"
    return f"{seconds * 1e3:.2f} ms"


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    data_path, r_json, criterion_dir = sys.argv[1:]
    df = pd.read_csv(data_path)
    aov = pg.rm_anova(data=df, dv="value", within="level", subject="subject", correction=True)
    row = aov.iloc[0]
    print(
        f"pingouin {pg.__version__}: F = {row['F']:.6f}, p GG = {row['p_GG_corr']:.6g}, "
        f"Mauchly W = {row['W_spher']:.6f}, GG eps = {row['eps']:.6f}"
    )
    t_rm = per_call(lambda: pg.rm_anova(data=df, dv="value", within="level", subject="subject", correction=True))
    t_tk = per_call(lambda: pg.pairwise_tukey(data=df, dv="value", between="level"))
    with open(r_json) as f:
        r = json.load(f)
    print(f"R {r['version']} afex {r['afex']}: F = {r['F']:.6f}, p GG = {r['p_gg']:.6g}")

    data_dir = os.path.dirname(os.path.abspath(data_path))
    pairs = pd.read_csv(os.path.join(data_dir, "np_pairs_n30.csv"))
    a, b = pairs["a"].to_numpy(), pairs["b"].to_numpy()
    ex = pd.read_csv(os.path.join(data_dir, "np_exact_n50.csv"))["x"].to_numpy()
    sw = pd.read_csv(os.path.join(data_dir, "np_shapiro_n60.csv"))["x"].to_numpy()
    wide = df.pivot(index="subject", columns="level", values="value")
    cols = [wide[c].to_numpy() for c in wide.columns]
    w22 = pd.read_csv(os.path.join(data_dir, "factorial_within_2x2_n20.csv"))
    m23 = pd.read_csv(os.path.join(data_dir, "factorial_mixed_2x3_n30.csv"))

    rows = [
        ("RM-ANOVA + Mauchly + GG + HF, n = 15, k = 4", "rm_anova_n15_k4",
         [("pingouin rm_anova(correction=True)", t_rm),
          ("R afex aov_ez + summary", r["afex_seconds"]),
          ("R base summary(aov(y ~ f + Error(s/f)))", r["aov_seconds"])]),
        ("Tukey, k = 4 (6 pairs)", "tukey_within_k4",
         [("pingouin pairwise_tukey", t_tk)]),
        ("Tukey, k = 4, critical value solved every call", "tukey_within_k4_uncached",
         [("pingouin pairwise_tukey", t_tk)]),
        ("Friedman, n = 15, k = 4", "friedman_n15_k4",
         [("pingouin friedman", per_call(lambda: pg.friedman(data=df, dv="value", within="level", subject="subject"))),
          ("SciPy friedmanchisquare", per_call(lambda: stats.friedmanchisquare(*cols))),
          ("R friedman.test", r["friedman_seconds"])]),
        ("Wilcoxon paired, n = 30, ties (+ HL CI)", "wilcoxon_paired_n30_ties",
         [("pingouin wilcoxon (no HL CI)", per_call(lambda: pg.wilcoxon(a, b))),
          ("SciPy wilcoxon (no HL CI)", per_call(lambda: stats.wilcoxon(a, b))),
          ("R wilcox.test(paired, conf.int = TRUE)", r["wilcox_paired_seconds"])]),
        ("Mann-Whitney, n = 30 + 30, ties (+ HL CI)", "mann_whitney_n30_ties",
         [("pingouin mwu (no HL CI)", per_call(lambda: pg.mwu(a, b))),
          ("SciPy mannwhitneyu (no HL CI)", per_call(lambda: stats.mannwhitneyu(a, b))),
          ("R wilcox.test(conf.int = TRUE)", r["mann_whitney_seconds"])]),
        ("Wilcoxon paired, n = 30, ties (test only)", "wilcoxon_paired_n30_ties_test",
         [("pingouin wilcoxon", per_call(lambda: pg.wilcoxon(a, b))),
          ("SciPy wilcoxon", per_call(lambda: stats.wilcoxon(a, b))),
          ("R wilcox.test(paired)", r["wilcox_paired_test_seconds"])]),
        ("Mann-Whitney, n = 30 + 30, ties (test only)", "mann_whitney_n30_ties_test",
         [("pingouin mwu", per_call(lambda: pg.mwu(a, b))),
          ("SciPy mannwhitneyu", per_call(lambda: stats.mannwhitneyu(a, b))),
          ("R wilcox.test", r["mann_whitney_test_seconds"])]),
        ("Wilcoxon exact, n = 50 (+ exact HL CI)", "wilcoxon_exact_n50",
         [("SciPy wilcoxon(method='exact')", per_call(lambda: stats.wilcoxon(ex, method="exact"))),
          ("R wilcox.test(exact = TRUE, conf.int = TRUE)", r["wilcox_exact_seconds"])]),
        ("Shapiro-Wilk, n = 60", "shapiro_wilk_n60",
         [("pingouin normality", per_call(lambda: pg.normality(sw))),
          ("SciPy shapiro", per_call(lambda: stats.shapiro(sw))),
          ("R shapiro.test", r["shapiro_seconds"])]),
        ("ANOVA 2 x 2 within, n = 20", "mixed_anova_within_2x2_n20",
         [("pingouin rm_anova(within=[a, b])",
           per_call(lambda: pg.rm_anova(data=w22, dv="value", within=["a", "b"], subject="subject"))),
          ("R afex aov_ez + summary", r["afex_within_2x2_seconds"])]),
        ("ANOVA 2 between x 3 within, n = 30", "mixed_anova_2between_3within_n30",
         [("pingouin mixed_anova",
           per_call(lambda: pg.mixed_anova(data=m23, dv="value", within="time", between="group", subject="subject"))),
          ("R afex aov_ez + summary", r["afex_mixed_2x3_seconds"])]),
    ]
    print(f"numpy {np.__version__}, SciPy {scipy.__version__}")
    print()
    print(f"{'analysis':<48} {'study':>10}  {'peer':<42} {'peer time':>10} {'peer / study':>13}")
    for what, bench_id, peers in rows:
        ours = rust_seconds(criterion_dir, bench_id)
        for name, theirs in peers:
            ratio = f"{theirs / ours:,.0f}×" if ours else "–"
            print(f"{what:<48} {fmt(ours):>10}  {name:<42} {fmt(theirs):>10} {ratio:>13}")
            what = ""


if __name__ == "__main__":
    main()
