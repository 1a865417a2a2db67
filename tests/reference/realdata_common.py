"""Pieces shared by the reference scripts of the real-data kernels (rm_corr.py,
icc.py, paired_effsize.py, omega.py, alpha_realdata.py): exact rationals to mpmath,
one-factor item data, calling an R script on a JSON payload, and writing a fixture.
"""

import json
import os
import subprocess
import sys
import tempfile

import mpmath
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def mp(q):
    """A fractions.Fraction as an mpmath number (at the current precision)."""
    return mpmath.mpf(q.numerator) / q.denominator


def run_r(script, payload):
    """Runs `Rscript tests/reference/SCRIPT in.json out.json` on `payload`; its output."""
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = os.path.join(tmp, "in.json"), os.path.join(tmp, "out.json")
        with open(src, "w") as fh:
            json.dump(payload, fh)
        subprocess.run(["Rscript", os.path.join(HERE, script), src, dst], check=True)
        with open(dst) as fh:
            return json.load(fh)


def write_fixture(name, fixture):
    """Writes tests/fixtures/NAME (indented JSON, final newline) and says so on stderr."""
    out = os.path.join(HERE, "..", "fixtures", name)
    with open(out, "w") as fh:
        json.dump(fixture, fh, indent=1)
        fh.write("\n")
    print(f"wrote {out}: {len(fixture['cases'])} datasets", file=sys.stderr)


def one_factor_items(rng, n, loadings, likert=None, decimals=2, accept=None):
    """Items x_j = l_j f + sqrt(1 - l_j^2) e_j of n participants (f, e standard
    normal), rounded to `decimals` or onto a 1..`likert` scale; drawn again until every
    item varies and `accept(items)` (if given) holds. Lists of floats, one per item."""
    while True:
        f = rng.standard_normal(n)
        items = []
        for lam in loadings:
            x = lam * f + np.sqrt(1 - lam * lam) * rng.standard_normal(n)
            items.append(np.clip(np.round(x + (likert + 1) / 2), 1, likert) if likert else np.round(x, decimals))
        if all(np.ptp(v) > 0 for v in items) and (accept is None or accept(items)):
            return [[float(v) for v in item] for item in items]
