//! Spreadsheet workbooks as `study analyze` input: a sheet of an `.xlsx` or
//! `.ods` file gives the results.json of the CSV file it was made from
//! (tests/reference/workbooks.py writes the workbooks from the CSV fixtures),
//! `--sheet` picks the sheet, and faults name the sheet, the row and the
//! column.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common::study;

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/realdata").join(name).display().to_string()
}

fn run(args: &[&str]) -> (Output, PathBuf, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let out_text = out.display().to_string();
    let mut all: Vec<&str> = vec!["analyze"];
    all.extend_from_slice(args);
    all.extend(["--out", &out_text, "--no-figures", "--quiet"]);
    (study(&all), out, tmp)
}

/// results.json without the name of the input file (the one field in
/// which a workbook's report and its CSV file's report may differ).
fn results(o: &Output, dir: &Path) -> Value {
    assert!(o.status.success(), "failed: {}", String::from_utf8_lossy(&o.stderr));
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let input = v["run"]["input"].take();
    assert!(input.is_string() || v["input"].is_string(), "results.json names its input: {v}");
    v["input"].take();
    v
}

fn error(o: &Output) -> String {
    assert!(!o.status.success(), "should fail: {}", String::from_utf8_lossy(&o.stdout));
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!e.contains("panicked"), "{e}");
    e
}

const PENGUINS: [&str; 10] = [
    "--design",
    "between",
    "--subject",
    "id",
    "--factor",
    "species",
    "--metrics",
    "body_mass_g,flipper_length_mm",
    "--correlate",
    "flipper_length_mm,bill_length_mm",
];

const SLEEP: [&str; 8] = ["--design", "within", "--subject", "ID", "--factor", "group", "--metrics", "extra"];

/// Palmer penguins as an .xlsx sheet (numbers stored as numbers, missing
/// cells empty or "NA"): the same results.json as the CSV file, the
/// listwise-deletion notes included; the report keeps the sheet as CSV.
#[test]
fn an_xlsx_sheet_gives_the_results_of_its_csv_file() {
    let (o, csv_out, _a) = run(&[&[data("penguins.csv").as_str()][..], &PENGUINS].concat());
    let from_csv = results(&o, &csv_out);
    let (o, xlsx_out, _b) = run(&[&[data("penguins.xlsx").as_str()][..], &PENGUINS].concat());
    let from_xlsx = results(&o, &xlsx_out);
    assert_eq!(from_xlsx, from_csv);
    assert!(from_xlsx["notes"].to_string().contains("listwise"), "{}", from_xlsx["notes"]);
    let copy = std::fs::read_to_string(xlsx_out.join("data/input.csv")).unwrap();
    assert!(copy.starts_with("id,species,body_mass_g"), "{copy}");
    let again = study(&["report", xlsx_out.to_str().unwrap(), "--quiet"]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
}

/// `sleep` in the second sheet of an .xlsx (the first is a note) and as an
/// .ods: `--sheet` picks it; both give the CSV file's paired t-test.
#[test]
fn the_sheet_is_picked_by_name_and_ods_reads_too() {
    let (o, out, _a) = run(&[&[data("sleep.csv").as_str()][..], &SLEEP].concat());
    let from_csv = results(&o, &out);
    let (o, out, _b) = run(&[&[data("sleep.xlsx").as_str(), "--sheet", "sleep"][..], &SLEEP].concat());
    assert_eq!(results(&o, &out), from_csv);
    let (o, out, _c) = run(&[&[data("sleep.ods").as_str()][..], &SLEEP].concat());
    assert_eq!(results(&o, &out), from_csv);

    // the first sheet is the note: it has no data rows, and the message names it
    let e = error(&run(&[&[data("sleep.xlsx").as_str()][..], &SLEEP].concat()).0);
    assert!(e.contains("sheet 'About': the sheet has a header (row 1) but no data rows"), "{e}");
    let e = error(&run(&[&[data("sleep.xlsx").as_str(), "--sheet", "Sleep"][..], &SLEEP].concat()).0);
    assert!(e.contains("no sheet 'Sleep'; the sheets are: 'About', 'sleep'; did you mean 'sleep'?"), "{e}");
}

/// Faults name the sheet, its row and the column: an error cell, a date
/// where a number belongs, a header naming a column twice (by its cells),
/// a header without rows, an empty sheet; flags of text files are refused.
#[test]
fn workbook_faults_name_the_sheet_row_and_column() {
    let faults = data("faults.xlsx");
    let design = ["--design", "within", "--subject", "participant", "--factor", "condition", "--metrics", "rt"];
    let with_sheet = |sheet: &str| run(&[&[faults.as_str(), "--sheet", sheet][..], &design].concat()).0;
    let e = error(&with_sheet("trials"));
    assert!(e.contains("row 2 (sheet 'trials', row 3), column 'rt': '#DIV/0!' is not a number"), "{e}");
    let e = error(&with_sheet("dates"));
    assert!(e.contains("row 4 (sheet 'dates', row 5), column 'rt': '2024-03-05' is a date, not a number"), "{e}");
    let e = error(&with_sheet("twice"));
    assert!(e.contains("sheet 'twice': the header names column 'rt' twice (cells B1 and D1)"), "{e}");
    let e = error(&with_sheet("header_only"));
    assert!(e.contains("sheet 'header_only': the sheet has a header (row 1) but no data rows"), "{e}");
    let e = error(&with_sheet("empty"));
    assert!(e.contains("sheet 'empty': the sheet is empty"), "{e}");

    let e = error(&run(&[&[faults.as_str(), "--decimal-comma"][..], &design].concat()).0);
    assert!(e.contains("--decimal-comma describes a text file"), "{e}");
    let e = error(&run(&[&[data("sleep.csv").as_str(), "--sheet", "sleep"][..], &SLEEP].concat()).0);
    assert!(e.contains("--sheet picks a sheet of a workbook"), "{e}");
    // a workbook under another name is named by its first bytes, with the way out
    let tmp = tempfile::tempdir().unwrap();
    let renamed = tmp.path().join("sleep.csv");
    std::fs::copy(data("sleep.xlsx"), &renamed).unwrap();
    let e = error(&run(&[&[renamed.to_str().unwrap()][..], &SLEEP].concat()).0);
    assert!(e.contains("a zip archive") && e.contains("name it .xlsx or .ods"), "{e}");
    // a file named .xlsx that is not one
    let fake = tmp.path().join("fake.xlsx");
    std::fs::write(&fake, "participant,condition,rt\n").unwrap();
    let e = error(&run(&[&[fake.to_str().unwrap()][..], &design].concat()).0);
    assert!(e.contains("cannot read as an Excel workbook (.xlsx)"), "{e}");
}
