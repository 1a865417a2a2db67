"""The wide file rm_anova_wide.csv (pingouin's rm_anova_wide, 4 missing cells) in the
layouts other programs write, for tests/it/realdata_wide_variants.rs. Run from
tests/fixtures/realdata/:

    python3 ../../reference/wide_variants.py

Writes:
  rm_anova_wide_comma.csv: ';' between fields and decimal commas, text quoted, missing
    cells empty (as R's write.csv2(na = "") and spreadsheets in many locales export);
  rm_anova_wide.tsv: tab-separated with every text field quoted and missing cells NA
    (as R's write.table(sep = "\\t") writes);
  rm_anova_wide_quoted.csv: commas, every field quoted (as Python's
    csv.QUOTE_ALL writes), missing cells empty.
The numbers are the CSV file's; each must give its results.
"""
import csv

with open("rm_anova_wide.csv", newline="") as f:
    rows = list(csv.reader(f))
header, body = rows[0], rows[1:]


def quote(text):
    return '"' + text.replace('"', '""') + '"'


with open("rm_anova_wide_comma.csv", "w", newline="") as f:
    f.write(";".join(quote(h) for h in header) + "\r\n")
    for row in body:
        cells = [quote(row[0])] + ["" if c == "NA" else c.replace(".", ",") for c in row[1:]]
        f.write(";".join(cells) + "\r\n")

with open("rm_anova_wide.tsv", "w", newline="") as f:
    f.write("\t".join(quote(h) for h in header) + "\n")
    for row in body:
        f.write("\t".join([quote(row[0])] + row[1:]) + "\n")

with open("rm_anova_wide_quoted.csv", "w", newline="") as f:
    w = csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n")
    w.writerow(header)
    for row in body:
        w.writerow([row[0]] + ["" if c == "NA" else c for c in row[1:]])
