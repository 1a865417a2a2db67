//! Hostile study files: `study validate` and the checks behind it. Unknown
//! keys get a did-you-mean suggestion; values out of range or inconsistent
//! name the field and its line; nothing panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use study::config::ConfigError;
use study::models::parse_study;

const HANDOVER: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/handover.toml"));
const TRANSPARENCY: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/transparency.toml"));

fn study(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_study")).args(args).output().expect("the binary runs")
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

/// `text` with the first `from` replaced by `to` (which must be there).
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "the shipped file contains {from:?}");
    text.replacen(from, to, 1)
}

/// 1-based line of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("{needle:?} is in the text"));
    text[..at].matches('\n').count() + 1
}

fn parse(text: &str) -> Result<study::config::StudyFile, ConfigError> {
    parse_study(text, Path::new("studies/x.toml"))
}

/// The error of `text`, which must fail.
fn error_of(text: &str) -> ConfigError {
    match parse(text) {
        Ok(_) => panic!("the edited file must be rejected"),
        Err(e) => e,
    }
}

#[test]
fn validate_prints_ok_for_the_shipped_studies() {
    for (name, line) in [
        ("handover.toml", "ok: handover (handover, within, n = 15)"),
        ("transparency.toml", "ok: transparency (transparency, between, n = 28)"),
    ] {
        let o = study(&["validate", shipped(name).to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), line);
    }
}

#[test]
fn validate_reports_the_error_with_file_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let text = edit(HANDOVER, "epsilon0 = 0.8 ", "epsilon0 = 1.5 ");
    let path = tmp.path().join("bad.toml");
    std::fs::write(&path, &text).unwrap();
    let o = study(&["validate", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    let line = line_of(&text, "epsilon0 = 1.5");
    assert!(e.contains(&format!("bad.toml:{line}:")), "{e}");
    assert!(e.contains("handover.personalities.leader.epsilon0") && e.contains("[0, 1]"), "{e}");
    assert!(o.stdout.is_empty(), "nothing on stdout for an invalid file");

    for (bytes, needle) in [
        (b"\xff\xfe[study]".to_vec(), "it is UTF-16 text"),
        (b"[study]\xff".to_vec(), "not UTF-8 text (byte 0xFF at offset 7)"),
        (Vec::new(), "missing field `study`"),
        (b"[study\n".to_vec(), "bad.toml:1:"),
    ] {
        std::fs::write(&path, &bytes).unwrap();
        let o = study(&["validate", path.to_str().unwrap()]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(e.contains(needle) && !e.contains("panicked"), "{needle}: {e}");
    }
    let o = study(&["validate", "no/such/study.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/study.toml"));
    let o = study(&["validate", tmp.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "a folder is not a study file");
}

#[test]
fn unknown_keys_suggest_the_closest_known_key() {
    for (from, to, key, suggestion) in [
        ("\nepisodes = 11\n", "\nepisodez = 11\n", "episodez", "did you mean `episodes`?"),
        ("[study]\n", "[studdy]\n", "studdy", "did you mean `study`?"),
        ("epsilon_decay = 0.20", "epsilon_dcay = 0.20", "epsilon_dcay", "did you mean `epsilon_decay`?"),
        ("[handover.robot]", "[handover.robott]", "robott", "did you mean `robot`?"),
        ("design = \"within\"", "design = \"withn\"", "withn", "did you mean `within`?"),
    ] {
        let text = edit(HANDOVER, from, to);
        let err = error_of(&text);
        let msg = err.to_string();
        assert!(matches!(err, ConfigError::Parse { .. }), "{msg}");
        assert!(msg.contains(key) && msg.contains(suggestion), "{key}: {msg}");
        assert_eq!(err.line(), Some(line_of(&text, to.trim())), "{msg}");
    }
    // A key unlike any known one gets no suggestion, but the list of keys.
    let err = error_of(&edit(HANDOVER, "\nepisodes = 11\n", "\nepisodes = 11\nbanana = 1\n"));
    assert!(err.to_string().contains("expected one of") && !err.to_string().contains("did you mean"), "{err}");
}

#[test]
fn out_of_range_and_inconsistent_values_name_the_field_and_line() {
    let square = "latin_square = [";
    for (base, from, to, field, needle) in [
        (HANDOVER, "epsilon0 = 0.8 ", "epsilon0 = -0.1 ", "handover.personalities.leader.epsilon0", "[0, 1]"),
        (TRANSPARENCY, "epsilon = 0.2", "epsilon = 1.5", "transparency.robot.epsilon", "[0, 1]"),
        (
            HANDOVER,
            "epsilon_decay = 0.20",
            "epsilon_decay = 1.0",
            "handover.personalities.follower.epsilon_decay",
            "[0, 1)",
        ),
        (
            HANDOVER,
            "epsilon_floor = 0.2",
            "epsilon_floor = 0.9",
            "handover.personalities.leader.epsilon_floor",
            "above the first ε",
        ),
        (HANDOVER, "\nn = 15\n", "\nn = 0\n", "study.n", "at least 1"),
        (HANDOVER, "\nn = 15\n", "\nn = 5000000\n", "study.n", "at most 1000000"),
        (
            TRANSPARENCY,
            "\nn = 28\n",
            "\nn = 3\n",
            "study.n",
            "3 participants over 2 levels leave a group with fewer than 2",
        ),
        (
            HANDOVER,
            "\nn = 15\n",
            "\nn = 1 # one participant\n",
            "study.n",
            "a within comparison needs at least 2 participants",
        ),
        (HANDOVER, "\nepisodes = 11\n", "\nepisodes = 1000000\n", "study.episodes", "at most 100000"),
        (
            TRANSPARENCY,
            "pointing_thresholds = [0.25, 0.5]",
            "pointing_thresholds = [0.5, 0.25]",
            "transparency.robot.pointing_thresholds",
            "first below the second",
        ),
        (
            TRANSPARENCY,
            "reward_range = [-3, 3]",
            "reward_range = [-3, 3000]",
            "transparency.robot.reward_range",
            "≤ 1000",
        ),
        (HANDOVER, "scale = [1, 7]", "scale = [1, 9999999]", "questionnaires.fluency.scale", "within ±1000"),
        (
            TRANSPARENCY,
            "block_size = 4",
            "block_size = 4577056886283323330",
            "transparency.allocation.block_size",
            "at most 10000",
        ),
        (HANDOVER, "\"avg_qgap\",", "\"avg_qgapp\",", "analysis.metrics[8]", "did you mean \"avg_qgap\"?"),
        (HANDOVER, "\"avg_qgap\",", "\"stability\", # again", "analysis.metrics[8]", "listed twice"),
        (HANDOVER, "subject = \"participant\"", "subject = \"subject\"", "analysis.subject", "\"participant\""),
        (
            HANDOVER,
            "correlate = [[\"stability\", \"performance_rate\"]]",
            "correlate = [[\"stability\", \"stability\"]]",
            "analysis.correlate[0]",
            "with itself",
        ),
        (
            HANDOVER,
            "correlate = [[\"stability\", \"performance_rate\"]]",
            "correlate = [[\"stability\", \"performance_rte\"]]",
            "analysis.correlate[0][1]",
            "did you mean \"performance_rate\"?",
        ),
        (HANDOVER, "model = \"handover\"", "model = \"handovr\"", "study.model", "did you mean \"handover\"?"),
        (
            HANDOVER,
            "[\"patient\",   \"impatient\", \"follower\",  \"leader\"]",
            "[\"patient\",   \"impatient\", \"follower\",  \"leeder\"]",
            "study.conditions.latin_square[0][3]",
            "did you mean \"leader\"?",
        ),
        (
            HANDOVER,
            square,
            "latin_square = [[\"patient\", \"impatient\", \"leader\", \"follower\"],\n",
            "study.conditions.latin_square",
            "multiple of 4 rows",
        ),
    ] {
        let text = edit(base, from, to);
        let err = error_of(&text);
        let msg = err.to_string();
        assert!(matches!(err, ConfigError::Invalid { .. }), "{field}: {msg}");
        assert_eq!(err.field(), Some(field), "{msg}");
        assert!(msg.contains(needle), "{field}: {needle:?} in {msg}");
        let first_line = to.trim().lines().next().unwrap_or(to);
        assert_eq!(err.line(), Some(line_of(&text, first_line)), "{field}: {msg}");
    }
}

#[test]
fn negative_and_malformed_numbers_are_parse_errors_with_a_line() {
    for (from, to) in [
        ("\nn = 15\n", "\nn = -1\n"),
        ("\nn = 15\n", "\nn = 1.5\n"),
        ("\nn = 15\n", "\nn = 99999999999999999999999\n"),
        ("seed = 20250315", "seed = -3"),
        ("epsilon0 = 0.8 ", "epsilon0 = \"high\" "),
        ("scale = [1, 7]", "scale = [1]"),
    ] {
        let text = edit(HANDOVER, from, to);
        let err = error_of(&text);
        assert!(matches!(err, ConfigError::Parse { .. }), "{to}: {err}");
        assert_eq!(err.line(), Some(line_of(&text, to.trim())), "{to}: {err}");
    }
}

#[test]
fn analysis_levels_are_checked() {
    let levels = "factor = \"personality\"\nlevels = [\"patient\", \"impatient\", \"leader\", \"follower\"]\n";
    let text = edit(HANDOVER, levels, "factor = \"personality\"\nlevels = [\"patient\", \"patient\"]\n");
    let err = error_of(&text);
    assert_eq!(err.field(), Some("analysis.levels[1]"), "{err}");
    assert!(err.to_string().contains("listed twice"), "{err}");

    let text = edit(HANDOVER, levels, "factor = \"personality\"\nlevels = [\"patient\", \"leadr\"]\n");
    let err = error_of(&text);
    assert_eq!(err.field(), Some("analysis.levels[1]"), "{err}");
    assert!(err.to_string().contains("did you mean \"leader\"?"), "{err}");

    let text = edit(HANDOVER, "[analysis]\n", "[analysis]\nitems = [\"q1\"]\n");
    let err = error_of(&text);
    assert_eq!(err.field(), Some("analysis.items[0]"), "{err}");
    assert!(err.to_string().contains("runs table"), "{err}");

    let text = edit(HANDOVER, "describe_levels = [\"baseline\"]", "describe_levels = [\"baseline\", \"leader\"]");
    let err = error_of(&text);
    assert_eq!(err.field(), Some("analysis.describe_levels[1]"), "{err}");
    assert!(err.to_string().contains("already compared"), "{err}");
}

#[test]
fn the_shipped_files_pass_every_added_check() {
    assert!(parse(HANDOVER).is_ok());
    assert!(parse(TRANSPARENCY).is_ok());
}

#[test]
fn duplicate_and_missing_keys_and_syntax_errors_are_named() {
    let text = edit(HANDOVER, "\nn = 15\n", "\nn = 15\nn = 16\n");
    let err = error_of(&text);
    assert!(err.to_string().contains("duplicate key `n`"), "{err}");
    assert_eq!(err.line(), Some(line_of(&text, "n = 16")), "{err}");

    let text = edit(HANDOVER, "\nn = 15\n", "\n");
    let err = error_of(&text);
    assert!(err.to_string().contains("missing field `n`"), "{err}");
    assert_eq!(err.field(), Some("study"), "{err}");

    // A truncated file: the parser's complaint, and no token taken for a field.
    let cut = &HANDOVER[..HANDOVER.find("latin_square = [").unwrap() + 30];
    let err = error_of(cut);
    assert!(matches!(err, ConfigError::Parse { .. }), "{err}");
    assert!(
        err.field().is_none_or(|f| f.chars().all(|c| c.is_alphanumeric() || "._[]".contains(c)) && f != "]"),
        "{err}"
    );
}
