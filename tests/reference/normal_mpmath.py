"""Reference values of the standard normal CDF for src/stats/distributions.rs
(`normal_cdf`), written to tests/fixtures/normal_mpmath.json.

Run from the crate root:  python3 tests/reference/normal_mpmath.py

mpmath's ncdf at 50 significant digits, at the doubles x = i/10 for
|x| <= 38 (down to Phi(-38) ~ 2.9e-316, a subnormal) and at points near the
branch boundaries of Cody's erfc (y = -x/sqrt(2) at 0.46875, 4 and the
underflow near 27.3). Each x is the exact double written (mpf of a float is
exact), so the only error the test measures is normal_cdf's.
"""

import json
import math
import os

import mpmath as mp

mp.mp.dps = 50

xs = {i / 10 for i in range(-380, 381)}
for y in (0.46875, 4.0, 26.5, 27.0):
    for s in (-1, 1):
        for d in (-1e-9, 0.0, 1e-9):
            xs.add(s * (y + d) * math.sqrt(2))
xs |= {1e-3, -1e-8, 2.3e-5, 8.3, -8.3, -37.5, -37.9, 0.6629, -5.656854}

rows = []
for x in sorted(xs):
    rows.append({"x": x, "cdf": mp.nstr(mp.ncdf(mp.mpf(x)), 25)})

out = {
    "generated_by": "tests/reference/normal_mpmath.py",
    "mpmath_version": mp.__version__,
    "normal_cdf": rows,
}
path = os.path.join("tests", "fixtures", "normal_mpmath.json")
with open(path, "w") as f:
    json.dump(out, f, indent=1)
    f.write("\n")
print(f"wrote {len(rows)} rows to {path}")
