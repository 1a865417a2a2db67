"""Reference values for tests/it/realdata_inputs.rs: real data sets with missing
values, other delimiters, wide layouts, paired designs and repeated measures, through
pingouin (0.7). Run from tests/fixtures/realdata/ after realdata_inputs.R:

    python3 ../../reference/realdata_inputs.py > ../realdata_inputs.json

Data sets written here (copies of pingouin's, with a participant column added where
they have none):
  rm_anova_wide.csv: pingouin's rm_anova_wide (12 participants x 4 weeks, 4 missing
    cells), columns participant, Before, 1 week, 2 week, 3 week;
  rm_corr_pingouin.csv: pingouin's rm_corr (Bakdash & Marusich 2017; 8 subjects,
    3 to 9 rows each, no factor);
  penguins.csv: pingouin's penguins (Palmer penguins, Gorman et al. 2014; 344 rows,
    19 missing cells), with an id column.
"""
import json

import numpy as np
import pandas as pd
import pingouin as pg

out = {}

# Paired t-test on sleep (R datasets::sleep): group 1 minus group 2.
sleep = pd.read_csv("sleep.csv")
a = sleep[sleep.group == 1].sort_values("ID").extra.to_numpy()
b = sleep[sleep.group == 2].sort_values("ID").extra.to_numpy()
t = pg.ttest(a, b, paired=True)
d = a - b
out["sleep"] = {
    "t": float(t["T"].iloc[0]),
    "df": float(t["dof"].iloc[0]),
    "p": float(t["p_val"].iloc[0]),
    "mean_diff": float(d.mean()),
    "dz": float(d.mean() / d.std(ddof=1)),
    "g_av": float(pg.compute_effsize(a, b, paired=True, eftype="hedges")),
    "n": int(len(d)),
}
# The RM-ANOVA of the same two levels: F = t^2.
out["sleep"]["F"] = float(pg.rm_anova(data=sleep, dv="extra", within="group", subject="ID")["F"].iloc[0])

# rm_anova_wide: listwise deletion of the 4 participants with a missing week.
wide = pg.read_dataset("rm_anova_wide")
wide.insert(0, "participant", [f"p{i + 1}" for i in range(len(wide))])
wide.to_csv("rm_anova_wide.csv", index=False, na_rep="NA")
aov = pg.rm_anova(wide[["Before", "1 week", "2 week", "3 week"]])
out["rm_anova_wide"] = {
    "F": float(aov["F"].iloc[0]),
    "df1": float(aov["ddof1"].iloc[0]),
    "df2": float(aov["ddof2"].iloc[0]),
    "p": float(aov["p_unc"].iloc[0]),
    "dropped": [p for p, row in zip(wide.participant, wide.isna().any(axis=1)) if row],
}

# penguins: one-way ANOVA of body mass by species, rows with a missing mass left out.
peng = pg.read_dataset("penguins")
peng.insert(0, "id", [f"b{i + 1}" for i in range(len(peng))])
peng[["id", "species", "body_mass_g", "flipper_length_mm", "bill_length_mm"]].to_csv(
    "penguins.csv", index=False, na_rep="NA"
)
a1 = pg.anova(data=peng.dropna(subset=["body_mass_g"]), dv="body_mass_g", between="species", detailed=True)
out["penguins"] = {
    "F": float(a1["F"].iloc[0]),
    "df1": float(a1["DF"].iloc[0]),
    "df2": float(a1["DF"].iloc[1]),
    "p": float(a1["p_unc"].iloc[0]),
    "dropped": [i for i, v in zip(peng.id, peng.body_mass_g.isna()) if v],
}
# Pairwise-deletion Pearson r of flipper length and bill length (pandas' pairwise corr).
pair = peng[["flipper_length_mm", "bill_length_mm"]].dropna()
r = pg.corr(pair.flipper_length_mm, pair.bill_length_mm)
out["penguins"]["r_flipper_bill"] = float(r["r"].iloc[0])
out["penguins"]["n_flipper_bill"] = int(r["n"].iloc[0])

# Stroop (afex, study 1): repeated-measures vs pooled correlation of rt and accuracy.
st = pd.read_csv("stroop_means.csv")
rm = pg.rm_corr(st, x="rt", y="acc", subject="pno")
pooled = pg.corr(st.rt, st.acc)
out["stroop"] = {
    "r": float(rm["r"].iloc[0]),
    "df": float(rm["dof"].iloc[0]),
    "p": float(rm["pval"].iloc[0]),
    "ci_low": float(rm["CI95"].iloc[0][0]),
    "ci_high": float(rm["CI95"].iloc[0][1]),
    "pooled_r": float(pooled["r"].iloc[0]),
    "n_rows": int(len(st)),
}
pg.read_dataset("rm_corr").to_csv("rm_corr_pingouin.csv", index=False)
print(json.dumps(out, indent=1))
