"""Effect sizes for the t-test fixture, from pingouin's compute_effsize,
written to tests/fixtures/ttest_effsize.json.

Run from the crate root after tests/reference/ttest.R (which writes the data):
    python3 tests/reference/ttest_effsize.py

Definitions (pingouin 0.7):
* two samples: compute_effsize(a, b, paired=False, eftype="cohen" / "hedges"),
  pooled-SD d and g = d (1 - 3 / (4 (na + nb) - 9));
* paired: eftype="cohen_dz" (mean(a - b) / sd(a - b)); Hedges' g of d_z from
  the one-sample form compute_effsize(a - b, 0, eftype="hedges"), i.e.
  d_z (1 - 3 / (4 n - 5));
* one sample: compute_effsize(x, mu, eftype="cohen" / "hedges").
"""

import json
import os

import numpy as np
import pingouin as pg

here = os.path.dirname(os.path.abspath(__file__))
fixtures = os.path.join(here, "..", "fixtures")
with open(os.path.join(fixtures, "ttest.json")) as fh:
    data = json.load(fh)

out = {"generated_by": "tests/reference/ttest_effsize.py", "pingouin_version": pg.__version__,
       "two_sample": [], "paired": [], "one_sample": []}
for case in data["two_sample"]:
    a, b = np.array(case["a"]), np.array(case["b"])
    out["two_sample"].append({
        "id": case["id"],
        "cohen_d": float(pg.compute_effsize(a, b, paired=False, eftype="cohen")),
        "hedges_g": float(pg.compute_effsize(a, b, paired=False, eftype="hedges")),
    })
for case in data["paired"]:
    a, b = np.array(case["a"]), np.array(case["b"])
    out["paired"].append({
        "id": case["id"],
        "cohen_d": float(pg.compute_effsize(a, b, paired=True, eftype="cohen_dz")),
        "hedges_g": float(pg.compute_effsize(a - b, 0.0, eftype="hedges")),
    })
for case in data["one_sample"]:
    x = np.array(case["x"])
    out["one_sample"].append({
        "id": case["id"],
        "cohen_d": float(pg.compute_effsize(x, case["mu"], eftype="cohen")),
        "hedges_g": float(pg.compute_effsize(x, case["mu"], eftype="hedges")),
    })

with open(os.path.join(fixtures, "ttest_effsize.json"), "w") as fh:
    json.dump(out, fh, indent=1)
    fh.write("\n")
print({k: len(v) for k, v in out.items() if isinstance(v, list)})
