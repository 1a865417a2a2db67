//! The same checks everywhere, and messages that name the cause: the command line
//! rejects what the study file rejects ("listed twice", "with itself", one item), a
//! study file's `correlate` entry must be a pair, `study validate` accepts exactly what
//! `study run` accepts, a metric of any name gets its figures, and the confidence
//! level, a figure that cannot be written and a Welch ANOVA that is undefined are
//! reported by what they are.

use std::path::{Path, PathBuf};
use std::process::Output;

use crate::common;
use common::{analyze_args, study};

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cli").join(name).display().to_string()
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `args` and returns stderr, asserting exit code 2 and a one-line message.
fn fails(args: &[&str]) -> String {
    let o = study(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{args:?}: not one line: {e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

#[test]
fn the_command_line_applies_the_study_files_list_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let data = fixture("between2.csv");
    let base = || {
        let mut a = analyze_args(&data, "between", "participant", "condition", "meets");
        a.extend(["--out", out.as_str(), "--quiet"]);
        a
    };
    let with = |extra: &[&'static str], metrics: Option<&'static str>| {
        let mut a = base();
        if let Some(m) = metrics {
            let i = a.iter().position(|x| *x == "meets").unwrap();
            a[i] = m;
        }
        a.extend_from_slice(extra);
        fails(&a)
    };
    let e = with(&[], Some("meets,meets"));
    assert!(e.contains("--metrics") && e.contains("\"meets\" is listed twice"), "{e}");
    let e = with(&["--correlate", "meets,meets"], None);
    assert!(e.contains("--correlate") && e.contains("correlates \"meets\" with itself"), "{e}");
    let e = with(&["--items", "ec1,ec2,ec1"], None);
    assert!(e.contains("--items") && e.contains("\"ec1\" is listed twice"), "{e}");
    let e = with(&["--items", "ec1"], None);
    assert!(e.contains("--items") && e.contains("at least 2 items"), "{e}");
    assert!(!e.contains("groups"), "{e}");
    assert!(!dir.path().join("out").exists(), "a rejected command line wrote a report");
    // The study file says the same about the same lists (one check, two spellings of its place).
    let text = std::fs::read_to_string(shipped("handover.toml")).unwrap();
    let twice = text.replace("  \"avg_action_consistency\",\n]", "  \"avg_action_consistency\",\n  \"stability\",\n]");
    assert_ne!(twice, text);
    let file = dir.path().join("twice.toml");
    std::fs::write(&file, twice).unwrap();
    let e = fails(&["validate", file.to_str().unwrap()]);
    assert!(e.contains("`analysis.metrics[11]`") && e.contains("\"stability\" is listed twice"), "{e}");
}

#[test]
fn a_correlate_entry_of_three_columns_is_rejected_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(shipped("handover.toml")).unwrap();
    let line = text.lines().position(|l| l.starts_with("correlate = ")).unwrap() + 1;
    let bad = text.replace(
        "correlate = [[\"stability\", \"performance_rate\"]]",
        "correlate = [[\"stability\", \"performance_rate\", \"avg_qgap\"]]",
    );
    assert_ne!(bad, text);
    let file = dir.path().join("three.toml");
    std::fs::write(&file, bad).unwrap();
    for command in ["validate", "run"] {
        let e = fails(&[command, file.to_str().unwrap()]);
        assert!(e.contains(&format!("three.toml:{line}:")), "{command}: no line {line}: {e}");
        assert!(e.contains("correlate") && e.contains("two columns"), "{command}: {e}");
    }
}

/// The study file `name` with `key = old` (the first such line) set to `value`.
fn with_value(name: &str, key: &str, value: &str, dir: &Path) -> (PathBuf, usize) {
    let text = std::fs::read_to_string(shipped(name)).unwrap();
    let mut line_no = 0;
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if line_no == 0 && l.trim_start().starts_with(&format!("{key} = ")) {
                line_no = i + 1;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(line_no > 0, "{name} has no `{key} = …` line");
    let file = dir.join(format!("{}-{key}-{}.toml", name.trim_end_matches(".toml"), value.replace(['.', '-'], "_")));
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    (file, line_no)
}

#[test]
fn validate_accepts_exactly_what_run_accepts() {
    let dir = tempfile::tempdir().unwrap();
    // (study, key, value, accepted): parameter values at the edges of what the models build.
    let cases = [
        ("transparency.toml", "age_sd", "0.0", false),
        ("transparency.toml", "age_sd", "1e308", false),
        ("transparency.toml", "age_sd", "9.0", true),
        ("transparency.toml", "q_init_scale", "1e308", false),
        ("handover.toml", "time_limit", "1e308", false),
        ("handover.toml", "q_init_scale", "1e308", false),
        ("handover.toml", "q_init_scale", "0.01", true),
    ];
    for (name, key, value, accepted) in cases {
        let (file, line) = with_value(name, key, value, dir.path());
        let path = file.to_str().unwrap();
        let validate = study(&["validate", path]);
        let out = dir.path().join(format!("out-{key}-{value}")).display().to_string();
        let run = study(&["run", path, "--n", "16", "--out", &out, "--quiet"]);
        let (ve, re) = (stderr(&validate), stderr(&run));
        assert_eq!(validate.status.success(), accepted, "validate {name} {key} = {value}: {ve}");
        assert_eq!(run.status.success(), accepted, "run {name} {key} = {value}: {re}");
        if !accepted {
            assert_eq!(validate.status.code(), Some(2));
            assert_eq!(ve, re, "{name} {key} = {value}: validate and run disagree");
            let file_name = file.file_name().unwrap().to_str().unwrap();
            assert!(ve.contains(&format!("{file_name}:{line}:")), "{key} = {value}: no line {line}: {ve}");
            assert!(ve.contains(key) && ve.trim_end().lines().count() == 1, "{ve}");
        }
    }
}

#[test]
fn a_metric_with_a_300_character_name_gets_bounded_figure_names() {
    let dir = tempfile::tempdir().unwrap();
    let long = format!("score_{}", "x".repeat(294));
    let text = std::fs::read_to_string(fixture("within.csv")).unwrap();
    let data = dir.path().join("long.csv");
    std::fs::write(&data, text.replacen("score", &long, 1)).unwrap();
    let out = dir.path().join("out");
    let metrics = format!("{long},second");
    let mut args = analyze_args(data.to_str().unwrap(), "within", "participant", "personality", &metrics);
    args.extend(["--out", out.to_str().unwrap(), "--quiet"]);
    let o = study(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = std::fs::read_dir(out.join("figures"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| n.len() <= 80), "{names:?}");
    assert!(names.iter().filter(|n| n.contains("xxxx")).count() >= 1, "no figure of the long metric: {names:?}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains(&long), "the report does not name the metric in full");
}

#[test]
fn a_confidence_level_that_rounds_to_one_names_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let data = fixture("between2.csv");
    for level in ["0.9999999999999999", "1", "0", "-0.5", "NaN"] {
        let mut a = analyze_args(&data, "between", "participant", "condition", "meets");
        let flag = format!("--conf-level={level}");
        a.extend(["--out", out.as_str(), "--quiet", flag.as_str()]);
        let e = fails(&a);
        assert!(e.contains("--conf-level") && e.contains("(0, 1)") && e.contains("1e-12"), "{level}: {e}");
        assert!(!e.contains("probability"), "{level}: {e}");
    }
    // The study file's `conf_level` is checked the same way, at its line.
    let (file, line) = with_value("handover.toml", "conf_level", "0.9999999999999999", dir.path());
    let e = fails(&["validate", file.to_str().unwrap()]);
    assert!(e.contains(&format!(":{line}:")) && e.contains("analysis.conf_level") && e.contains("1e-12"), "{e}");
}

#[test]
fn a_figure_that_cannot_be_written_gives_its_path_and_the_cause() {
    use study::report::plots::{box_plot, BoxPlot, FigureStyle, Labels, Series};
    let dir = tempfile::tempdir().unwrap();
    // A folder where the PNG should go: the file cannot be created.
    let path = dir.path().join("box.png");
    std::fs::create_dir(&path).unwrap();
    let fig = BoxPlot {
        labels: Labels::new("t", "x", "y"),
        series: vec![Series::new("a", vec![1.0, 2.0, 3.0]), Series::new("b", vec![2.0, 3.0, 5.0])],
        profiles: false,
    };
    let e = box_plot(&path, &FigureStyle::new(&["a", "b"]).unwrap(), &fig).unwrap_err().to_string();
    assert_eq!(e.lines().count(), 1, "{e}");
    for internal in ["ImageError", "IoError", "Custom", "Os {", "kind:"] {
        assert!(!e.contains(internal), "internal type names in {e:?}");
    }
    assert!(e.to_lowercase().contains("directory"), "{e}");
}

#[test]
fn an_undefined_welch_anova_names_the_level_and_keeps_anova_and_tukey() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("id,group,y\n");
    let values = [("low", [3.0, 4.5, 5.1, 4.2]), ("mid", [6.0, 6.0, 6.0, 6.0]), ("high", [8.1, 9.4, 7.7, 8.8])];
    for (g, vs) in values {
        for (i, v) in vs.iter().enumerate() {
            csv += &format!("{g}{i},{g},{v}\n");
        }
    }
    let data = dir.path().join("welch.csv");
    std::fs::write(&data, csv).unwrap();
    let out = dir.path().join("out");
    let mut a = analyze_args(data.to_str().unwrap(), "between", "id", "group", "y");
    a.extend(["--out", out.to_str().unwrap(), "--quiet"]);
    let o = study(&a);
    assert!(o.status.success(), "{}", stderr(&o));
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let tests: Vec<&str> = results["analyses"].as_array().unwrap().iter().filter_map(|r| r["test"].as_str()).collect();
    assert!(tests.contains(&"anova") && tests.contains(&"tukey"), "{tests:?}");
    assert!(!tests.contains(&"welch_anova"), "{tests:?}");
    let notes = results["notes"].to_string();
    assert!(notes.contains("Welch") && notes.contains("'mid'") && notes.contains("zero variance"), "{notes}");
    assert!(!notes.contains("group 1"), "{notes}");
}
