//! Wide files as other programs write them (tests/reference/wide_variants.py
//! from pingouin's rm_anova_wide): `;` with decimal commas, tab-separated
//! with quoted text and `NA`, every field quoted; each melts with `--wide`
//! into the results of the comma-separated file, missing cells included.

use std::path::{Path, PathBuf};
use std::process::Output;

use serde_json::Value;

use crate::common::study;

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/realdata").join(name).display().to_string()
}

const WIDE: [&str; 10] = [
    "--design",
    "within",
    "--subject",
    "participant",
    "--wide",
    "Before,1 week,2 week,3 week",
    "--factor",
    "week",
    "--metrics",
    "score",
];

fn run(file: &str, extra: &[&str]) -> (Output, PathBuf, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let (path, out_text) = (data(file), out.display().to_string());
    let mut args: Vec<&str> = vec!["analyze", &path];
    args.extend(WIDE);
    args.extend_from_slice(extra);
    args.extend(["--out", &out_text, "--no-figures", "--quiet"]);
    (study(&args), out, tmp)
}

/// The analyses and notes of a report (not the name of its input).
fn analyses(o: &Output, dir: &Path) -> (Value, Value) {
    assert!(o.status.success(), "failed: {}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    (v["analyses"].clone(), v["notes"].clone())
}

#[test]
fn wide_files_with_decimal_commas_tabs_and_quotes_give_the_csv_results() {
    let (o, out, _a) = run("rm_anova_wide.csv", &[]);
    let want = analyses(&o, &out);
    assert!(want.1.to_string().contains("'p7' (score at '2 week', score at '3 week')"), "{}", want.1);
    for (file, extra) in [
        ("rm_anova_wide_comma.csv", &["--decimal-comma"][..]),
        ("rm_anova_wide_comma.csv", &["--decimal-comma", "--delimiter", ";"][..]),
        ("rm_anova_wide.tsv", &[][..]),
        ("rm_anova_wide.tsv", &["--delimiter", "tab"][..]),
        ("rm_anova_wide_quoted.csv", &[][..]),
    ] {
        let (o, out, _b) = run(file, extra);
        assert_eq!(analyses(&o, &out), want, "{file} {extra:?}");
        // the report folder renders again from its copy of the melted data
        let again = study(&["report", out.to_str().unwrap(), "--quiet"]);
        assert!(again.status.success(), "{file}: {}", String::from_utf8_lossy(&again.stderr));
    }
}

/// A file with decimal commas read without `--decimal-comma` (its `;` is
/// detected) names the first cell and says what to pass.
#[test]
fn decimal_commas_without_the_flag_name_the_cell_and_the_flag() {
    let (o, _out, _tmp) = run("rm_anova_wide_comma.csv", &[]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("(line 2), column 'score'") && e.contains("'4,3'") && e.contains("--decimal-comma"), "{e}");
}
