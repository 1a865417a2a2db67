//! Hostile CSV input to `study analyze` and the reader behind it: every
//! class of bad input gives a clear message naming the line (and the row and
//! column where there is one) and exit code 2; inputs that are merely
//! unusual (BOM, CRLF, quotes, blank lines, extra columns, decimal commas
//! with `--decimal-comma`) give the same results as the plain file.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;
use study::data::{CsvFormat, Design, LongData, Table};

use crate::common;
use common::{analyze_args, study};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A plain within-design file: 3 participants × 2 levels, metric y.
const GOOD: &str = "s,f,y\n1,a,1\n1,b,2.5\n2,a,2\n2,b,2\n3,a,3\n3,b,5\n";

/// Writes `bytes` as `data.csv` in `dir` and runs a within analysis of `y`
/// on it with `extra` arguments; returns the output and the report folder.
fn analyze(dir: &Path, bytes: &[u8], extra: &[&str]) -> (Output, PathBuf) {
    let data = dir.join("data.csv");
    std::fs::write(&data, bytes).unwrap();
    let out = dir.join("out");
    let mut args = analyze_args(data.to_str().unwrap(), "within", "s", "f", "y");
    args.extend(["--out", out.to_str().unwrap(), "--force", "--quiet"]);
    args.extend_from_slice(extra);
    (study(&args), out)
}

/// The F of the RM-ANOVA of `y` in the report at `out`.
fn f_of(out: &Path) -> f64 {
    let results: Value = serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    results["analyses"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|r| match r["test"].as_str() {
            Some("rm_anova") => r["F"].as_f64(),
            // two within levels: the paired t-test, whose t² is the RM-ANOVA's F
            Some("paired_t") => r["t"].as_f64().map(|t| t * t),
            _ => None,
        })
        .expect("an rm_anova or paired_t record")
}

/// The F of the plain file, computed by hand: with two levels the RM-ANOVA F
/// is the squared paired t of the differences b − a = (1.5, 0, 2): mean 7/6,
/// variance 13/12, n = 3, so F = (7/6)² · 3 / (13/12) = 49/13.
const GOOD_F: f64 = 49.0 / 13.0;

fn assert_ok_with_good_f(o: &Output, out: &Path, what: &str) {
    assert!(o.status.success(), "{what}: {}", stderr(o));
    let f = f_of(out);
    assert!((f - GOOD_F).abs() < 1e-9, "{what}: F = {f}, expected {GOOD_F}");
}

fn assert_fails_with(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit code 2; stderr: {e}");
    for needle in needles {
        assert!(e.contains(needle), "message names {needle:?}: {e}");
    }
    assert!(!e.contains("panicked"), "no panic: {e}");
}

#[test]
fn unusual_but_valid_files_give_the_plain_result() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let (o, out) = analyze(d, GOOD.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "plain");

    let bom = format!("\u{feff}{GOOD}");
    let (o, out) = analyze(d, bom.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "UTF-8 BOM");

    let crlf = GOOD.replace('\n', "\r\n");
    let (o, out) = analyze(d, crlf.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "CRLF");

    let quoted = "\"s\",\"f\",\"y\",\"note\"\n\"1\",\"a\",\"1\",\"x, y\"\n1,b,2.5,\"said \"\"hi\"\"\"\n2,a,2,\"two\nlines\"\n2,b,2,\n3,a,3,\n3,b,5,\"\"\n";
    let (o, out) = analyze(d, quoted.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "quoted fields, a field with a line break, empty cells in an unused column");

    let blank = "\n\ns,f,y\n1,a,1\n\n1,b,2.5\n2,a,2\n\n\n2,b,2\n3,a,3\n3,b,5\n\n\n";
    let (o, out) = analyze(d, blank.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "blank lines");

    let extra = "s,extra,f,y,more\n1,x,a,1,\n1,x,b,2.5,NA\n2,x,a,2,?\n2,x,b,2,\n3,x,a,3,\n3,x,b,5,\n";
    let (o, out) = analyze(d, extra.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "extra columns");

    let no_final_newline = GOOD.trim_end();
    let (o, out) = analyze(d, no_final_newline.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "no line end after the last row");

    let padded = "s,f,y\n 1 , a , 1 \n1,b,2.5\n2,a,2\n2,b,2\n3,a,3\n3,b,5\n";
    let (o, out) = analyze(d, padded.as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "spaces around cells");
}

#[test]
fn decimal_commas_are_read_with_the_flag_only() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let german = "s;f;y\n1;a;1\n1;b;2,5\n2;a;2\n2;b;2\n3;a;3\n3;b;5\n";
    let (o, out) = analyze(d, german.as_bytes(), &["--decimal-comma"]);
    assert_ok_with_good_f(&o, &out, "--decimal-comma");

    let quoted_comma = "s,f,y\n1,a,1\n1,b,\"2,5\"\n";
    let (o, _) = analyze(d, quoted_comma.as_bytes(), &[]);
    assert_fails_with(&o, &["row 2 (line 3), column 'y'", "'2,5' is not a number", "write 2.5", "--decimal-comma"]);

    // ';' between fields is detected; its decimal commas need the flag
    let (o, _) = analyze(d, german.as_bytes(), &[]);
    assert_fails_with(&o, &["row 2 (line 3), column 'y'", "'2,5' is not a number", "--decimal-comma"]);

    let (o, out) = analyze(d, "s;f;y\n1;a;1\n1;b;2.5\n2;a;2\n2;b;2\n3;a;3\n3;b;5\n".as_bytes(), &[]);
    assert_ok_with_good_f(&o, &out, "';' with decimal points");

    let (o, _) = analyze(d, GOOD.as_bytes(), &["--decimal-comma"]);
    assert_fails_with(&o, &["--decimal-comma", "separated by ';'"]);

    let (o, _) = analyze(d, "s;f;y\n1;a;1\n1;b;2.500\n".as_bytes(), &["--decimal-comma"]);
    assert_fails_with(&o, &["row 2 (line 3), column 'y'", "'2.500' contains '.'", "thousands separator"]);
}

#[test]
fn structural_faults_name_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for (bytes, needles) in [
        (
            &b"s,f,y\n1,a,1\n1,b,2.5,7\n2,a,2\n"[..],
            &["cannot read as CSV", "line 3 has 4 field(s), the header has 3"][..],
        ),
        (b"s,f,y\n1,a,1\n1,b\n2,a,2\n", &["cannot read as CSV", "line 3 has 2 field(s), the header has 3"]),
        (b"s,f,y\n1,a,1\n\n1,b,2.5\n2,a\n", &["line 5 has 2 field(s)"]),
        (b"s,f,y\n1,a,\"1\n1,b,2\n", &["line 2: a quoted field opened here is never closed"]),
        (b"s,f,y\n1,a,1\n1,b,2\"5\n", &["line 3, column 6", "'\"' inside an unquoted field"]),
        (b"s,f,y\n1,a,\"1\" \n", &["line 2, column 8", "after the closing quote"]),
        (b"s,f,y\n1,a,1\n1,b\xe9,2\n", &["line 3, column 4", "byte 0xE9 is not UTF-8", "Latin-1"]),
        (b"s,f,\xffy\n1,a,1\n", &["line 1, column 5", "0xFF"]),
        (b"s,f,y,y\n1,a,1,2\n", &["line 1", "column 'y' twice (columns 3 and 4)"]),
        (b"s,f,y\r1,a,1\r1,b,2\r", &["old Mac line ends"]),
        (b"\xff\xfes\0,\0f\0,\0y\0\n\0", &["line 1: the file is UTF-16"]),
        (b"", &["the file is empty"]),
        (b"\n\n", &["the file is empty"]),
        (b"s,f,y\n", &["the file has a header but no data rows"]),
        (b"s,f,y\n\n\n", &["the file has a header but no data rows"]),
    ] {
        let (o, _) = analyze(d, bytes, &[]);
        assert_fails_with(&o, needles);
    }
}

#[test]
fn cell_faults_name_the_row_the_line_and_the_column() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    for (text, needles) in [
        ("s,f,y\n1,a,1\n1,b,x2\n", &["row 2 (line 3), column 'y'", "'x2' is not a number"][..]),
        ("s,f,y\n1,a,1\n1,b,\n", &["row 2 (line 3), column 'y'", "empty value", "--missing fail"]),
        ("s,f,y\n1,a,1\n1,b,NA\n", &["row 2 (line 3)", "missing value 'NA'"]),
        ("s,f,y\n1,a,1\n1,b,NaN\n", &["row 2 (line 3)", "missing value 'NaN'"]),
        ("s,f,y\n1,a,1\n1,b,#N/A\n", &["row 2 (line 3)", "missing value '#N/A'"]),
        ("s,f,y\n1,a,1\n1,b,inf\n", &["row 2 (line 3)", "'inf' is not a finite number"]),
        ("s,f,y\n1,a,1\n1,b,1e400\n", &["row 2 (line 3)", "'1e400' is not a finite number"]),
        ("s,f,y\n1,a,1\n,b,2\n", &["row 2 (line 3), column 's'", "empty value"]),
        // Lines, not rows: a quoted line break and blank lines shift them.
        ("s,f,y,note\n1,a,1,\"two\nlines\"\n1,b,oops,\n", &["row 2 (line 4), column 'y'", "'oops'"]),
        ("s,f,y,note\n1,a,1,\"two\nlines\"\n\n1,b,oops,\n", &["row 2 (line 5), column 'y'", "'oops'"]),
        ("s,f,y,note\n1,a,1,\"a\n\nb\"\n1,b,2,\n2,a,x,\n", &["row 3 (line 6), column 'y'", "'x'"]),
    ] {
        // with --missing fail, as without it for cells that are not missing
        let (o, _) = analyze(d, text.as_bytes(), &["--missing", "fail"]);
        assert_fails_with(&o, needles);
    }
}

#[test]
fn design_faults_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let (o, _) = analyze(d, b"s,f,y\n1,a,1\n\n1,a,2\n1,b,2\n", &[]);
    assert_fails_with(&o, &["participant '1' at level 'a' appears twice", "rows 1 and 2 (lines 2 and 4)"]);
    let (o, _) = analyze(d, GOOD.as_bytes(), &["--levels", "a,a"]);
    assert_fails_with(&o, &["level 'a' is listed twice"]);
    let (o, _) = analyze(d, GOOD.as_bytes(), &["--levels", "a,c"]);
    assert_fails_with(&o, &["no rows at level 'c'"]);
}

#[test]
fn a_missing_column_gets_a_hint() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let (o, _) = analyze(d, b"s,f,Y\n1,a,1\n1,b,2\n", &[]);
    assert_fails_with(&o, &["no column 'y'; the columns are: s, f, Y", "did you mean 'Y'?"]);
    let (o, _) = analyze(d, b"s,f, y\n1,a,1\n1,b,2\n", &[]);
    assert_fails_with(&o, &["no column 'y'", "' y' has spaces around its name"]);
    // a tab-separated file is detected and read
    let (o, _) = analyze(d, b"s\tf\ty\n1\ta\t1\n", &[]);
    assert_fails_with(&o, &["column 'f' has only one level"]);
}

#[test]
fn files_that_are_not_files() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let out = d.join("o");
    let mut args = analyze_args(d.to_str().unwrap(), "within", "s", "f", "y");
    args.extend(["--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert_fails_with(&o, &["is a folder, not a CSV file"]);
    let missing = d.join("nope.csv");
    let mut args = analyze_args(missing.to_str().unwrap(), "within", "s", "f", "y");
    args.extend(["--out", out.to_str().unwrap()]);
    let o = study(&args);
    assert_fails_with(&o, &["nope.csv", "no such file"]);
}

#[test]
fn the_reader_strips_the_bom_and_maps_rows_to_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("t.csv");
    std::fs::write(&path, "\u{feff}participant,f,y\r\n1,a,\"x\r\ny\"\r\n\r\n2,b,3\r\n").unwrap();
    let t = Table::read_csv(&path).unwrap();
    assert_eq!(t.column_names(), ["participant", "f", "y"], "the BOM is not part of the first name");
    assert_eq!(t.height(), 2, "the blank line is not a row");
    assert_eq!((t.line(0), t.line(1)), (2, 5));
    assert_eq!(t.text_column("participant").unwrap(), ["1", "2"]);

    std::fs::write(&path, "a;b\n1;2,5\n").unwrap();
    let t = Table::read_csv_with(&path, CsvFormat { decimal_comma: true, ..CsvFormat::default() }).unwrap();
    assert_eq!(t.numeric_column("b").unwrap(), [2.5]);
    assert_eq!(CsvFormat::default().separator(), b',');
}

/// The long format against an independent reading of the fixture: split by
/// hand, complete participants only, levels in the order asked.
#[test]
fn long_format_matches_a_hand_reading_of_the_fixture() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli/within.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let levels = ["follower", "leader", "impatient"].map(String::from);
    let table = Table::read_csv(&path).unwrap();
    let data = LongData::from_table(
        &table,
        Design::Within,
        "participant",
        "personality",
        &["score".to_string()],
        Some(&levels),
    )
    .unwrap();
    assert_eq!(data.levels, levels);
    // Participants in order of first appearance with a row at each of the levels.
    let mut expected: Vec<&str> = Vec::new();
    for r in &rows {
        if !expected.contains(&r[0]) {
            expected.push(r[0]);
        }
    }
    let complete = |p: &str| levels.iter().all(|l| rows.iter().any(|r| r[0] == p && r[1] == l));
    let (kept, dropped): (Vec<&str>, Vec<&str>) = expected.iter().partition(|p| complete(p));
    assert_eq!(data.subjects, kept);
    assert_eq!(data.dropped_subjects, dropped);
    let matrix = data.within_matrix("score");
    for (i, p) in kept.iter().enumerate() {
        for (j, l) in levels.iter().enumerate() {
            let cell = rows.iter().find(|r| r[0] == *p && r[1] == l).unwrap()[2];
            assert_eq!(matrix[i * levels.len() + j], cell.parse::<f64>().unwrap(), "{p} at {l}");
        }
    }
}
