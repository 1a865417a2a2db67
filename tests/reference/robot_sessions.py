"""Adds SciPy's Tukey p-values to tests/fixtures/robot_sessions.json.

R's ptukey is accurate to about 1e-5 relative in the far tail (p near 1e-8), so
the Tukey-adjusted p-values of the emmeans contrasts are also computed with
SciPy's studentized_range (p = P(Q > |t| sqrt 2) for the k means of the family,
on the contrast's df), the reference the Tukey tests use elsewhere.

Run from the crate root after tests/reference/robot_sessions.R:
    python3 tests/reference/robot_sessions.py
"""
import json
import math

import scipy
from scipy.stats import studentized_range

PATH = "tests/fixtures/robot_sessions.json"
with open(PATH) as f:
    doc = json.load(f)
for m in doc["metrics"] + doc["one_factor"]:
    contrasts = m["contrasts"]
    for c in contrasts:
        if c.get("adjust") != "tukey":
            continue
        family = [d for d in contrasts
                  if d.get("adjust") == "tukey" and d["model"] == c["model"]
                  and d["effect"] == c["effect"] and d["by"] == c["by"]]
        levels = {d["a"] for d in family} | {d["b"] for d in family}
        c["p_adj_scipy"] = float(studentized_range.sf(abs(c["t"]) * math.sqrt(2), len(levels), c["df"]))
doc["scipy"] = scipy.__version__
with open(PATH, "w") as f:
    json.dump(doc, f, separators=(",", ":"))
    f.write("\n")
