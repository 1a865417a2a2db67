"""Reference ICCs for tests/it/realdata_inputs.rs. Run from tests/fixtures/realdata/:

    python3 ../../reference/realdata_icc.py

Writes wine_icc.csv (pingouin's `icc` data set: 8 wines, each scored by 4 judges) and
../realdata_icc.json (pingouin 0.7 `intraclass_corr`, rows keyed by its Type).
"""
import json

import pingouin as pg

d = pg.read_dataset("icc")
d.to_csv("wine_icc.csv", index=False)
r = pg.intraclass_corr(d, targets="Wine", raters="Judge", ratings="Scores")
out = {row.Type: {"ICC": row.ICC, "F": row.F, "df1": row.df1, "df2": row.df2, "p": row.pval} for row in r.itertuples()}
with open("../realdata_icc.json", "w") as f:
    json.dump(out, f, indent=1)
