"""Pieces shared by the reference scripts of the real-data kernels (rm_corr.py,
icc.py, paired_effsize.py, omega.py): exact rationals to mpmath, calling an R script
on a JSON payload, and writing a fixture.
"""

import json
import os
import subprocess
import sys
import tempfile

import mpmath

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
