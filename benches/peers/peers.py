"""Times pingouin on the dataset the Rust benchmarks use and prints the
ratios of pingouin's and R's times to study's.

Usage (peers.sh runs this): python3 peers.py DATA.csv R_RESULTS.json CRITERION_DIR

- pingouin: rm_anova(dv, within, subject, correction=True) (Mauchly, GG, HF)
  and pairwise_tukey(dv, between=within factor) (pingouin has no
  within-subject Tukey; this is the call of the same shape);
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

import pandas as pd
import pingouin as pg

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

    rows = [
        ("RM-ANOVA + Mauchly + GG + HF, n = 15, k = 4", "rm_anova_n15_k4",
         [("pingouin rm_anova(correction=True)", t_rm),
          ("R afex aov_ez + summary", r["afex_seconds"]),
          ("R base summary(aov(y ~ f + Error(s/f)))", r["aov_seconds"])]),
        ("Tukey, k = 4 (6 pairs)", "tukey_within_k4",
         [("pingouin pairwise_tukey", t_tk)]),
        ("Tukey, k = 4, critical value solved every call", "tukey_within_k4_uncached",
         [("pingouin pairwise_tukey", t_tk)]),
    ]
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
