//! `study check` driven as a user runs it: every shipped study against its
//! committed baseline, the exit codes (0 same, 1 differences, 2 bad input),
//! `--update`, `--run`, the `[check]` table, `--seeds`, and the determinism
//! the baselines rely on.
//!
//! The committed baselines were written by a release build; the suite
//! checks them with whichever profile it is built in (`cargo test` or
//! `cargo test --release`), so a result that depended on the build profile
//! fails here. Determinism already covered by `tests/it/cli_run.rs` (1 and 2
//! threads give the same bytes, a rerun gives the same bytes) is not
//! repeated.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary from the repository root (where the default baseline
/// folder `tests/baselines/` is).
fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).current_dir(root()).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn expect_code(o: &Output, code: i32, what: &str) {
    assert_eq!(o.status.code(), Some(code), "{what}\nstdout:\n{}\nstderr:\n{}", stdout(o), stderr(o));
    assert!(!stderr(o).contains("panicked"), "{what}: {}", stderr(o));
}

/// The shipped study files, `studies/*.toml`.
fn shipped_studies() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("studies"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    out.sort();
    out
}

fn handover() -> PathBuf {
    root().join("studies/handover.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A copy of the handover study in `dir` with `from` replaced by `to`.
fn edited_handover(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(handover()).unwrap();
    assert!(text.contains(from), "the shipped file contains {from:?}");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

/// A copy of the handover study in `dir` with `extra` appended.
fn appended_handover(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(handover()).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, format!("{text}\n{extra}")).unwrap();
    path
}

/// The 1-based line of `path` that contains `needle`.
fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path).unwrap().lines().position(|l| l.contains(needle)).unwrap() + 1
}

/// Runs the handover study into `dir` and returns its results.json path.
fn run_into(dir: &Path, extra: &[&str]) -> PathBuf {
    let file = handover();
    let mut args = vec!["run", s(&file), "--quiet", "--out", s(dir)];
    args.extend_from_slice(extra);
    expect_code(&study(&args), 0, "study run");
    dir.join("results.json")
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn every_shipped_study_matches_its_committed_baseline() {
    let studies = shipped_studies();
    assert!(studies.len() >= 2, "handover and transparency are shipped");
    for path in studies {
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let relative = format!("studies/{name}.toml");
        // A study too long to run in the suite at full size (emotion: 360 M
        // simulated steps) is checked at its quick profile, against
        // NAME-quick.json (the name `study check --profile quick` looks for).
        let quick = root().join("tests/baselines").join(format!("{name}-quick.json"));
        let (baseline, args) = if quick.is_file() {
            (quick, vec!["check", &relative, "--profile", "quick"])
        } else {
            (root().join("tests/baselines").join(format!("{name}.json")), vec!["check", &relative])
        };
        assert!(baseline.is_file(), "{name} has a committed baseline at {}", baseline.display());
        let o = study(&args);
        expect_code(&o, 0, &format!("study check {relative}"));
        assert!(stdout(&o).contains("within tolerance"), "{}", stdout(&o));
        // The baseline holds results of the default seed and n, and every one of them.
        let doc = read_json(&baseline);
        let text = std::fs::read_to_string(&path).unwrap();
        let seed =
            text.lines().find_map(|l| l.trim().strip_prefix("seed = ")).unwrap().split_whitespace().next().unwrap();
        assert_eq!(doc["seed"].to_string(), seed, "{name}: the baseline is at the default seed");
        assert!(doc["analyses"].as_array().unwrap().len() >= 20, "{name}: the baseline has every analysis");
    }
}

#[test]
fn a_baseline_compared_with_itself_passes_and_update_writes_one_that_passes() {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("report");
    run_into(&report, &[]);
    let baseline = tmp.path().join("nested/mine.json");
    let o = study(&["check", s(&handover()), "--run", s(&report), "--baseline", s(&baseline), "--update"]);
    expect_code(&o, 0, "--update without a previous baseline");
    assert!(stdout(&o).contains("baseline written"), "{}", stdout(&o));
    let doc = read_json(&baseline);
    let results = read_json(&report.join("results.json"));
    assert_eq!(doc["analyses"], results["analyses"], "the baseline holds the run's analyses");
    assert_eq!(doc["seed"], results["run"]["seed"]);
    assert_eq!(doc["study_sha256"], results["run"]["study_sha256"]);

    let o = study(&["check", s(&handover()), "--run", s(&report), "--baseline", s(&baseline)]);
    expect_code(&o, 0, "a baseline against the run it was written from");
    // The same baseline against a fresh run of the study (no --run).
    let o = study(&["check", s(&handover()), "--baseline", s(&baseline), "--threads", "2"]);
    expect_code(&o, 0, "a fresh run against the baseline");
}

#[test]
fn the_study_files_baseline_key_names_the_baseline_relative_to_the_study_file() {
    let tmp = tempfile::tempdir().unwrap();
    let copy =
        edited_handover(tmp.path(), "copy.toml", "seed = 20250315\n", "seed = 20250315\nbaseline = \"b/copy.json\"\n");
    let o = study(&["check", s(&copy)]);
    expect_code(&o, 2, "no baseline yet");
    assert!(stderr(&o).contains("copy.json") && stderr(&o).contains("--update"), "{}", stderr(&o));
    expect_code(&study(&["check", s(&copy), "--update"]), 0, "--update");
    assert!(tmp.path().join("b/copy.json").is_file());
    expect_code(&study(&["check", s(&copy)]), 0, "the written baseline passes");
}

#[test]
fn a_changed_parameter_fails_and_names_the_analyses_that_moved() {
    let tmp = tempfile::tempdir().unwrap();
    let copy = edited_handover(tmp.path(), "alpha.toml", "alpha = 0.5 ", "alpha = 0.4 ");
    let o = study(&["check", s(&copy), "--baseline", "tests/baselines/handover.json"]);
    expect_code(&o, 1, "the follower's α changed");
    let out = stdout(&o);
    assert!(
        out.contains("Analysis") && out.contains("Field") && out.contains("Baseline") && out.contains("Now"),
        "{out}"
    );
    assert!(out.contains("rm_anova[avg_qgap]"), "the Q-gap ANOVA moved: {out}");
    assert!(out.contains("tukey[avg_qgap: "), "{out}");
    assert!(out.contains("the study file changed"), "the hash change is noted: {out}");
    // --update shows the same differences, then writes the baseline and exits 0.
    let mine = tmp.path().join("alpha.json");
    std::fs::copy(root().join("tests/baselines/handover.json"), &mine).unwrap();
    let o = study(&["check", s(&copy), "--baseline", s(&mine), "--update"]);
    expect_code(&o, 0, "--update after differences");
    assert!(stdout(&o).contains("rm_anova[avg_qgap]") && stdout(&o).contains("baseline written"), "{}", stdout(&o));
    expect_code(&study(&["check", s(&copy), "--baseline", s(&mine)]), 0, "the updated baseline passes");
}

#[test]
fn another_seed_changes_the_results_and_the_check_reports_it() {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("r");
    run_into(&report, &["--seed", "20250316"]);
    let o = study(&["check", s(&handover()), "--run", s(&report)]);
    expect_code(&o, 1, "another seed");
    let out = stdout(&o);
    assert!(out.contains("seed = 20250315") && out.contains("seed = 20250316"), "{out}");
    assert!(out.contains("rm_anova[stability]"), "{out}");
}

#[test]
fn values_within_tolerance_pass_and_beyond_it_fail() {
    let tmp = tempfile::tempdir().unwrap();
    let report = tmp.path().join("r");
    let results_path = run_into(&report, &[]);
    let original = read_json(&results_path);
    let perturb = |factor: f64| {
        let mut doc = original.clone();
        let record = doc["analyses"]
            .as_array_mut()
            .unwrap()
            .iter_mut()
            .find(|a| a["test"] == "rm_anova" && a["metric"] == "stability")
            .unwrap();
        let f = record["F"].as_f64().unwrap();
        record["F"] = serde_json::json!(f * factor);
        std::fs::write(&results_path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    };
    perturb(1.0 + 1e-12);
    expect_code(&study(&["check", s(&handover()), "--run", s(&report)]), 0, "a change of 1e-12 relative");
    perturb(1.0 + 1e-6);
    let o = study(&["check", s(&handover()), "--run", s(&report)]);
    expect_code(&o, 1, "a change of 1e-6 relative");
    let line = stdout(&o).lines().find(|l| l.contains("rm_anova[stability]")).map(str::to_string).unwrap_or_default();
    assert!(line.contains(" F ") && line.contains("rel 1.0e-6"), "{}", stdout(&o));
    assert_eq!(stdout(&o).matches("rm_anova[").count(), 1, "only that value moved: {}", stdout(&o));

    // A `[check]` rule for F lets it pass.
    let loose = appended_handover(tmp.path(), "loose.toml", "[check.fields]\nF = { rel = 1e-5 }\n");
    let o = study(&["check", s(&loose), "--run", s(&report), "--baseline", "tests/baselines/handover.json"]);
    expect_code(&o, 0, "F within its own tolerance");
    let per_test = appended_handover(tmp.path(), "per_test.toml", "[check.tests.rm_anova]\nF = { ignore = true }\n");
    let o = study(&["check", s(&per_test), "--run", s(&report), "--baseline", "tests/baselines/handover.json"]);
    expect_code(&o, 0, "F ignored in rm_anova");
}

#[test]
fn a_missing_or_corrupted_baseline_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("none.json");
    let o = study(&["check", s(&handover()), "--baseline", s(&missing)]);
    expect_code(&o, 2, "missing baseline");
    assert!(stderr(&o).contains("none.json") && stderr(&o).contains("--update"), "{}", stderr(&o));

    let full = std::fs::read_to_string(root().join("tests/baselines/handover.json")).unwrap();
    let truncated = tmp.path().join("truncated.json");
    std::fs::write(&truncated, &full[..full.len() / 2]).unwrap();
    let o = study(&["check", s(&handover()), "--baseline", s(&truncated)]);
    expect_code(&o, 2, "truncated baseline");
    assert!(stderr(&o).contains("truncated.json") && stderr(&o).contains("not valid JSON"), "{}", stderr(&o));

    for (name, text, needle) in [
        ("object.json", "{\"x\": 1}", "analyses"),
        ("array.json", "[1, 2]", "object"),
        ("record.json", "{\"analyses\": [{\"metric\": \"m\"}]}", "analyses[0]"),
        ("binary.json", "\u{0}\u{1}garbage", "not valid JSON"),
    ] {
        let path = tmp.path().join(name);
        std::fs::write(&path, text).unwrap();
        let o = study(&["check", s(&handover()), "--baseline", s(&path)]);
        expect_code(&o, 2, name);
        assert!(stderr(&o).contains(name) && stderr(&o).contains(needle), "{name}: {}", stderr(&o));
    }

    // A folder given as the baseline, a report folder without results.json.
    let o = study(&["check", s(&handover()), "--baseline", s(tmp.path())]);
    expect_code(&o, 2, "a folder as baseline");
    let o = study(&["check", s(&handover()), "--run", s(tmp.path())]);
    expect_code(&o, 2, "--run without results.json");
    assert!(stderr(&o).contains("results.json"), "{}", stderr(&o));
}

#[test]
fn a_bad_check_table_names_the_field_and_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    let negative = appended_handover(tmp.path(), "negative.toml", "[check]\nrel = -1.0\n");
    let o = study(&["check", s(&negative), "--baseline", "tests/baselines/handover.json"]);
    expect_code(&o, 2, "negative tolerance");
    let at = format!("negative.toml:{}:", line_of(&negative, "rel = -1.0"));
    assert!(stderr(&o).contains("check.rel") && stderr(&o).contains(&at), "{}", stderr(&o));

    let unknown = appended_handover(tmp.path(), "unknown.toml", "[check]\nrelative = 1e-9\n");
    let o = study(&["check", s(&unknown)]);
    expect_code(&o, 2, "unknown key");
    let at = format!("unknown.toml:{}:", line_of(&unknown, "relative = "));
    assert!(stderr(&o).contains("relative") && stderr(&o).contains(&at), "{}", stderr(&o));

    let test = appended_handover(tmp.path(), "test.toml", "[check.tests.tukee]\nq = { ignore = true }\n");
    let o = study(&["check", s(&test)]);
    expect_code(&o, 2, "unknown test");
    let at = format!("test.toml:{}:", line_of(&test, "[check.tests.tukee]"));
    assert!(stderr(&o).contains("check.tests.tukee") && stderr(&o).contains(&at), "{}", stderr(&o));

    let empty = appended_handover(tmp.path(), "empty.toml", "[check.fields]\nF = {}\n");
    let o = study(&["check", s(&empty)]);
    expect_code(&o, 2, "a field rule that says nothing");
    assert!(stderr(&o).contains("check.fields.F"), "{}", stderr(&o));
}

#[test]
fn seeds_print_the_robustness_table_and_do_not_depend_on_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("seeds");
    let o = study(&["check", s(&handover()), "--seeds", "1..5", "--threads", "1", "--out", s(&out)]);
    expect_code(&o, 0, "--seeds 1..5");
    let text = stdout(&o);
    assert!(text.contains("Over 4 seeds"), "{text}");
    for needle in [
        "rm_anova[stability]",
        "tukey[stability: patient − follower]",
        "pearson[stability ~ performance_rate]",
        "p_gg",
        "97.5 %",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let csv = std::fs::read_to_string(out.join("seeds.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("analysis,statistic,p_field,seeds,significant,share_significant,median,q2_5,q97_5"));
    let stability = csv.lines().find(|l| l.starts_with("rm_anova[stability],")).unwrap();
    let cells: Vec<&str> = stability.split(',').collect();
    assert_eq!(&cells[1..4], &["F", "p_gg", "4"], "{stability}");
    let (sig, share): (usize, f64) = (cells[4].parse().unwrap(), cells[5].parse().unwrap());
    assert!(sig <= 4 && (share - sig as f64 / 4.0).abs() < 1e-12, "{stability}");
    let (median, lo, hi): (f64, f64, f64) =
        (cells[6].parse().unwrap(), cells[7].parse().unwrap(), cells[8].parse().unwrap());
    assert!(lo <= median && median <= hi && lo > 0.0, "F quantiles are ordered: {stability}");

    let o8 = study(&["check", s(&handover()), "--seeds", "1..5", "--threads", "8"]);
    expect_code(&o8, 0, "--seeds with 8 threads");
    assert_eq!(text.split("\nWritten to").next().unwrap(), stdout(&o8), "the same table for 1 and 8 threads");

    let o = study(&["check", s(&handover()), "--seeds", "3,1,4"]);
    expect_code(&o, 0, "a comma list");
    assert!(stdout(&o).contains("Over 3 seeds"));
    for bad in ["5..5", "1..x", "1,1"] {
        let o = study(&["check", s(&handover()), "--seeds", bad]);
        expect_code(&o, 2, bad);
        assert!(stderr(&o).contains("--seeds"), "{bad}: {}", stderr(&o));
    }
    let o = study(&["check", s(&handover()), "--seeds", "1..3", "--update"]);
    expect_code(&o, 2, "--seeds with --update is a usage error");
}

#[test]
fn eight_threads_give_the_bytes_of_one() {
    for name in ["handover.toml", "transparency.toml"] {
        let tmp = tempfile::tempdir().unwrap();
        let file = root().join("studies").join(name);
        let mut results = Vec::new();
        for threads in ["1", "8"] {
            let out = tmp.path().join(threads);
            let o = study(&["run", s(&file), "--threads", threads, "--quiet", "--out", s(&out)]);
            expect_code(&o, 0, "study run");
            results.push(std::fs::read(out.join("results.json")).unwrap());
            let o = study(&["check", s(&file), "--run", s(&out)]);
            expect_code(&o, 0, &format!("{name} with {threads} thread(s) against its baseline"));
        }
        assert!(results[0] == results[1], "{name}: results.json differs between 1 and 8 threads");
    }
}

/// Output must not depend on the iteration order of hash containers: it
/// changes from process to process, so a result that depended on it would
/// not match its baseline. Every file of `src/` that uses one is listed here
/// after checking that it only looks values up (never iterates into
/// output); a new use fails this test until it is reviewed the same way (or
/// replaced by a `BTreeMap`, whose order is fixed).
#[test]
fn hash_containers_in_src_are_only_used_for_lookups() {
    const REVIEWED: &[&str] = &[
        // Index maps from participant / level names to positions, seen-sets
        // of participant × level cells and of header names.
        "src/data/long.rs",
        "src/data/scan.rs",
        "src/data/table.rs",
        // A workbook header's names seen so far (a name twice is an error).
        "src/data/workbook.rs",
        // Glyph side bearings and rasterised glyphs looked up by character.
        "src/report/plots/font.rs",
        "src/report/plots/glyphs.rs",
        // Positions of results, levels, patterns and conditions looked up by
        // name, and seen-sets of names; the output follows Vecs in order.
        "src/analysis/kinds/describe.rs",
        "src/check/seeds.rs",
        "src/report/render/figures.rs",
        "src/report/render/results.rs",
        "src/report/plots/style.rs",
    ];
    let mut found = Vec::new();
    let mut stack = vec![root().join("src")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                if text.contains("HashMap") || text.contains("HashSet") {
                    let rel = path.strip_prefix(root()).unwrap().to_string_lossy().replace('\\', "/");
                    found.push(rel);
                }
            }
        }
    }
    let unreviewed: Vec<&String> = found.iter().filter(|f| !REVIEWED.contains(&f.as_str())).collect();
    assert!(
        unreviewed.is_empty(),
        "these files use a HashMap/HashSet: check that no iteration over it reaches the output (or use a BTreeMap), then list them in REVIEWED: {unreviewed:?}"
    );
}
