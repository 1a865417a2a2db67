"""Workbook fixtures for tests/it/realdata_workbooks.rs: spreadsheets made from the
CSV data sets the tests already use, so that a workbook and the CSV file it came
from must give the same results.json. Run from tests/fixtures/realdata/:

    python3 ../../reference/workbooks.py

Needs openpyxl (3.1) and, for the .ods file, pandas with odfpy. Writes:
  penguins.xlsx: penguins.csv as one sheet "penguins"; numbers as numbers, the
    "NA" cells as empty cells except the first row's, kept as the text "NA";
  sleep.xlsx: a first sheet "About" (a line of text) and the sheet "sleep" with
    sleep.csv (so --sheet is needed, and the first sheet is the wrong one);
  sleep.ods: sleep.csv as the one sheet of an OpenDocument spreadsheet;
  faults.xlsx: sheets with the faults the reader names: "trials" (an error cell
    #DIV/0! in row 3 of the rt column, an empty cell in row 5), "dates" (as trials,
    with a number in row 3 and a date in row 5), "twice" (a header
    naming rt twice), "header_only" (no data rows), "empty" (no cells).
"""
import csv
import datetime

import openpyxl
import pandas as pd


def typed(cell):
    """A CSV cell as a spreadsheet holds it: a number, empty (missing) or text."""
    if cell == "" or cell == "NA":
        return None
    try:
        return float(cell)
    except ValueError:
        return cell


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def sheet_from_csv(ws, path, keep_first_na=False):
    rows = rows_of(path)
    ws.append(rows[0])
    first_na = keep_first_na
    for row in rows[1:]:
        cells = []
        for c in row:
            if c == "NA" and first_na:
                cells.append("NA")
                first_na = False
            else:
                cells.append(typed(c))
        ws.append(cells)


wb = openpyxl.Workbook()
ws = wb.active
ws.title = "penguins"
sheet_from_csv(ws, "penguins.csv", keep_first_na=True)
wb.save("penguins.xlsx")

wb = openpyxl.Workbook()
about = wb.active
about.title = "About"
about.append(["R's datasets::sleep (Student 1908), extra hours of sleep under two drugs"])
sheet_from_csv(wb.create_sheet("sleep"), "sleep.csv")
wb.save("sleep.xlsx")

sleep = pd.read_csv("sleep.csv", dtype={"group": str})
sleep.to_excel("sleep.ods", sheet_name="sleep", index=False, engine="odf")

wb = openpyxl.Workbook()
trials = wb.active
trials.title = "trials"
trials.append(["participant", "condition", "rt"])
for p, c, rt in (
    [("p1", "a", 0.51), ("p1", "b", None), ("p2", "a", 0.48), ("p2", "b", None), ("p3", "a", 0.62), ("p3", "b", 0.58)]
):
    trials.append([p, c, rt])
# an error value as the spreadsheet stores a failed formula's result
trials["C3"] = "#DIV/0!"
trials["C3"].data_type = "e"
dates = wb.create_sheet("dates")
for row in trials.iter_rows(values_only=True):
    dates.append(row)
dates["C3"] = 0.55
dates["C5"] = datetime.date(2024, 3, 5)
twice = wb.create_sheet("twice")
twice.append(["participant", "rt", "condition", "rt"])
twice.append(["p1", 0.5, "a", 0.6])
header_only = wb.create_sheet("header_only")
header_only.append(["participant", "condition", "rt"])
wb.create_sheet("empty")
wb.save("faults.xlsx")
