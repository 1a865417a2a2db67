//! The integration tests, in one binary: each module is one area (the
//! former `tests/NAME.rs` is `tests/it/NAME.rs`, its tests are
//! `NAME::TEST`), so polars and plotters are linked once for the whole
//! suite instead of once per area. `common` holds the shared helpers.
//!
//! Run one area with `cargo test --release --test it NAME::`, one test with
//! `cargo test --release --test it NAME::TEST`. A new area is a file here
//! and a `mod` line below; `every_test_file_is_a_module_of_this_binary`
//! fails on a file that is not declared, which would otherwise never be
//! compiled, and on a `tests/*.rs` file, which would build a binary of its own.

mod common;

mod check;
mod cli_analyze;
mod cli_ancova;
mod cli_cluster;
mod cli_factorial;
mod cli_factorial3;
mod cli_factors;
mod cli_install;
mod cli_mcnemar;
mod cli_nonparametric;
mod cli_profile;
mod cli_run;
mod cli_schema;
mod cli_survival;
mod emotion_calibration;
mod emotion_experiments;
mod emotion_model;
mod emotion_shard;
mod handover_calibration;
mod handover_config;
mod handover_determinism;
mod handover_model;
mod hostile_consistency;
mod hostile_csv;
mod hostile_fuzz;
mod hostile_input_files;
mod hostile_large;
mod hostile_limits;
mod hostile_numerics;
mod hostile_output;
mod hostile_ownership;
mod hostile_study_file;
mod kitchen_calibration;
mod kitchen_model;
mod kitchen_sweep;
mod plots;
mod power;
mod power_binary_within;
mod power_outcomes;
mod realdata_inputs;
mod realdata_levels;
mod realdata_wide_variants;
mod realdata_workbooks;
mod report_render;
mod stats_anova;
mod stats_cluster;
mod stats_correlation;
mod stats_distributions;
mod stats_factorial;
mod stats_nist_anova;
mod stats_nonparametric;
mod stats_normal;
mod stats_paper_values;
mod stats_realdata;
mod stats_regression;
mod stats_reliability;
mod stats_rm_anova;
mod stats_studentized_range;
mod stats_survival;
mod stats_ttest;
mod stats_tukey;
mod study_extends;
mod transparency_calibration;
mod transparency_config;
mod transparency_determinism;
mod transparency_model;

use std::collections::BTreeSet;
use std::path::Path;

/// The names in `dir` of the `.rs` files (without the extension) and of the
/// folders that hold a file `inner` (`mod.rs` for a module, `main.rs` for
/// a test binary).
fn rust_files_in(dir: &Path, inner: &str) -> BTreeSet<String> {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("read {}: {e}", dir.display()));
    entries
        .map(|e| e.expect("a folder entry").path())
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?.to_string();
            if p.is_dir() {
                p.join(inner).is_file().then_some(name)
            } else {
                name.strip_suffix(".rs").map(String::from)
            }
        })
        .collect()
}

#[test]
fn every_test_file_is_a_module_of_this_binary() {
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let main = std::fs::read_to_string(tests.join("it/main.rs")).expect("tests/it/main.rs reads");
    let declared: BTreeSet<String> =
        main.lines().filter_map(|l| l.strip_prefix("mod ")?.strip_suffix(';').map(String::from)).collect();
    let mut files = rust_files_in(&tests.join("it"), "mod.rs");
    files.remove("main");
    let undeclared: Vec<&String> = files.difference(&declared).collect();
    assert!(
        undeclared.is_empty(),
        "not declared with `mod NAME;` in tests/it/main.rs, so never compiled: {undeclared:?}"
    );
    let mut binaries = rust_files_in(&tests, "main.rs");
    binaries.remove("it");
    assert!(
        binaries.is_empty(),
        "in tests/, each would build a test binary of its own (make it a module in tests/it/): {binaries:?}"
    );
}
