"""Writes the benchmark datasets of benches/stats.rs that are not
rm_n15_k4.csv, so that study (criterion), pingouin, SciPy and R time the
same numbers:

- np_pairs_n30.csv: two samples a, b of 30 values with ties (the logit of a
  golden-ratio sequence rounded to 0.5), for the paired Wilcoxon and the
  Mann-Whitney test;
- np_exact_n50.csv: 50 distinct values (exact signed-rank test);
- np_shapiro_n60.csv: 60 values (Shapiro-Wilk);
- factorial_within_2x2_n20.csv: subject, a, b, value (2 x 2 within, n = 20);
- factorial_mixed_2x3_n30.csv: subject, group, time, value (2 between x 3
  within, n = 30), from a fixed linear congruential sequence.

Usage: python3 benches/peers/make_data.py  (from the repository root)
"""

import math
import os

OUT = os.path.join(os.path.dirname(__file__), "..", "data")


def sample(n, seed, step):
    out = []
    for i in range(n):
        u = math.fmod((i + 1.0) * 0.6180339887498949 + seed, 1.0)
        v = math.log(u / (1.0 - u))
        out.append(round(v / step) * step if step > 0 else v)
    return out


def lcg():
    state = 0x2545F4914F6CDD1D
    mask = (1 << 64) - 1
    while True:
        state = (state * 6364136223846793005 + 1442695040888963407) & mask
        yield (state >> 11) / float(1 << 53)


def factorial(n, cells):
    unit = lcg()
    return [next(unit) * 2.0 + 0.3 * (i % cells) for i in range(n * cells)]


def write(name, header, rows):
    with open(os.path.join(OUT, name), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(x if isinstance(x, str) else repr(x) for x in r) + "\n")


def main():
    a, b = sample(30, 0.1, 0.5), sample(30, 0.35, 0.5)
    write("np_pairs_n30.csv", ["a", "b"], zip(a, b))
    write("np_exact_n50.csv", ["x"], [[x] for x in sample(50, 0.2, 0.0)])
    write("np_shapiro_n60.csv", ["x"], [[x] for x in sample(60, 0.7, 0.0)])
    v = factorial(20, 4)
    write("factorial_within_2x2_n20.csv", ["subject", "a", "b", "value"],
          [[f"s{s:02d}", f"a{c // 2 + 1}", f"b{c % 2 + 1}", v[s * 4 + c]] for s in range(20) for c in range(4)])
    v = factorial(30, 3)
    write("factorial_mixed_2x3_n30.csv", ["subject", "group", "time", "value"],
          [[f"s{s:02d}", f"g{s % 2 + 1}", f"t{c + 1}", v[s * 3 + c]] for s in range(30) for c in range(3)])


if __name__ == "__main__":
    main()
