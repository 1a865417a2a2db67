//! The study file: the shipped handover study parses and carries the paper's
//! values; errors name the file, the field and the line.

use std::path::Path;

use study::config::{ConfigError, Design};
use study::models::handover::config::{HandoverModel, RUN_METRICS};
use study::models::{self, parse_study};

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/handover.toml"));

fn parse(text: &str) -> Result<study::config::StudyFile, ConfigError> {
    parse_study(text, Path::new("studies/handover.toml"))
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` is not in the text"));
    text[..at].matches('\n').count() + 1
}

#[test]
fn shipped_study_carries_the_papers_values() {
    let file = parse(SHIPPED).expect("the shipped study parses");
    assert_eq!(file.study.name, "handover");
    assert_eq!(file.study.model, "handover");
    assert_eq!(file.study.design, Design::Within);
    assert_eq!(file.study.n, 15);
    assert_eq!(file.study.episodes, 11);
    assert_eq!(file.study.conditions.baseline.as_deref(), Some("baseline"));
    assert_eq!(file.study.conditions.levels, ["patient", "impatient", "leader", "follower"]);
    let h = file.model_table::<HandoverModel>().expect("a [handover] table");
    let p = |n: &str| h.personalities.get(n).unwrap_or_else(|| panic!("personality {n}"));
    // Section III-C6 and III-D.
    for (name, eps0, decay, floor, alpha, bonus, mv, hand) in [
        ("baseline", 0.9, 0.05, 0.1, 0.15, 0.0, 5.0, 2.0),
        ("leader", 0.8, 0.10, 0.2, 0.15, 10.0, 5.0, 2.0),
        ("follower", 0.6, 0.20, 0.1, 0.5, 0.0, 5.0, 2.0),
        ("impatient", 0.9, 0.05, 0.1, 0.15, 0.0, 2.0, 1.0),
        ("patient", 0.9, 0.05, 0.1, 0.15, 0.0, 7.0, 3.0),
    ] {
        let q = p(name);
        assert_eq!((q.epsilon0, q.epsilon_decay, q.epsilon_floor), (eps0, decay, floor), "{name} ε schedule");
        assert_eq!((q.alpha, q.gamma), (alpha, 0.8), "{name} α, γ");
        assert_eq!(q.serve_bonus, bonus, "{name} serve bonus");
        assert_eq!((q.move_time, q.hand_time), (mv, hand), "{name} timings");
    }
    // Section III-C5 and algorithm 2.
    assert_eq!(h.reward.success_per_phase, 10.0);
    assert_eq!(h.reward.failure_per_phase, -10.0);
    assert_eq!(h.reward.unused_second, 2.0);
    assert_eq!(h.reward.closing_penalty, -2.0);
    assert_eq!(h.robot.q_init_scale, 0.01);
    // Appendix C: 15 items, 9 and 13 reversed, six categories.
    let f = &file.questionnaires["fluency"];
    assert_eq!(f.scale, [1, 7]);
    assert_eq!(f.items.len(), 15);
    let reversed: Vec<&str> = f.items.iter().filter(|i| i.reverse).map(|i| i.id.as_str()).collect();
    assert_eq!(reversed, ["q9", "q13"]);
    assert_eq!(f.categories.len(), 6);
    // The analysis plan names the eleven metrics of table III.
    assert_eq!(file.analysis.metrics, RUN_METRICS);
    assert_eq!(file.analysis.correlate, [("stability".to_string(), "performance_rate".to_string())]);
    assert!(file.analysis.correlation_matrix);
    // The raw text is kept for hashing.
    assert_eq!(file.source_text(), SHIPPED);
    // The sequence of participant 5 is the baseline then Latin-square row 1.
    assert_eq!(file.sequence(5), ["baseline", "impatient", "leader", "patient", "follower"]);
}

#[test]
fn embedded_copy_is_the_shipped_file() {
    let file = models::handover::shipped::handover().expect("embedded study parses");
    assert_eq!(file.source_text(), SHIPPED);
}

#[test]
fn unknown_key_names_the_key_and_its_line() {
    let text = SHIPPED.replace("hand_time = 3.0", "hand_time = 3.0\nhand_speed = 2.0");
    let err = parse(&text).expect_err("an unknown key is an error");
    let msg = err.to_string();
    assert!(matches!(err, ConfigError::Parse { .. }), "{msg}");
    assert!(msg.contains("hand_speed"), "message names the key: {msg}");
    assert!(msg.contains("studies/handover.toml"), "message names the file: {msg}");
    assert_eq!(err.line(), Some(line_of(&text, "hand_speed")), "{msg}");
    assert_eq!(err.field(), Some("handover.personalities.patient.hand_speed"), "{msg}");
}

#[test]
fn unknown_top_level_table_is_an_error() {
    let text = format!("{SHIPPED}\n[extras]\nfoo = 1\n");
    let err = parse(&text).expect_err("unknown table");
    assert!(err.to_string().contains("extras"), "{err}");
    assert_eq!(err.line(), Some(line_of(&text, "[extras]")), "{err}");
}

#[test]
fn wrong_type_names_the_line() {
    let text = SHIPPED.replacen("\nn = 15\n", "\nn = \"fifteen\"\n", 1);
    let err = parse(&text).expect_err("a string for n");
    assert_eq!(err.line(), Some(line_of(&text, "n = \"fifteen\"")), "{err}");
}

#[test]
fn out_of_range_values_name_the_field_and_line() {
    for (from, to, field) in [
        ("epsilon0 = 0.8 ", "epsilon0 = 1.5 ", "handover.personalities.leader.epsilon0"),
        ("epsilon_decay = 0.20", "epsilon_decay = 1.0", "handover.personalities.follower.epsilon_decay"),
        ("\nn = 15\n", "\nn = 0\n", "study.n"),
        ("\nepisodes = 11\n", "\nepisodes = 0\n", "study.episodes"),
        ("alpha = 0.5 ", "alpha = 0.0 ", "handover.personalities.follower.alpha"),
        ("time_limit = 60.0", "time_limit = -1.0", "handover.task.time_limit"),
        ("run_pace_log_sd = 0.8", "run_pace_log_sd = -0.1", "handover.population.secondary_task.run_pace_log_sd"),
        ("switcher_share = 0.25", "switcher_share = 1.25", "handover.population.adaptation.switcher_share"),
    ] {
        assert!(SHIPPED.contains(from), "fixture text `{from}`");
        let text = SHIPPED.replacen(from, to, 1);
        let Err(err) = parse(&text) else { panic!("{field}: a value out of range must be rejected") };
        assert!(matches!(err, ConfigError::Invalid { .. }), "{err}");
        assert_eq!(err.field(), Some(field), "{err}");
        assert_eq!(err.line(), Some(line_of(&text, to.trim())), "{err}");
        assert!(err.to_string().contains(field), "{err}");
    }
}

#[test]
fn latin_square_must_be_balanced() {
    // A cyclic square is Latin but not carry-over balanced.
    let rows = "latin_square = [\n  [\"patient\", \"impatient\", \"leader\", \"follower\"],\n  [\"impatient\", \"leader\", \"follower\", \"patient\"],\n  [\"leader\", \"follower\", \"patient\", \"impatient\"],\n  [\"follower\", \"patient\", \"impatient\", \"leader\"],\n]";
    let start = SHIPPED.find("latin_square = [").expect("square in file");
    let end = start + SHIPPED[start..].find("\n]").expect("end of square") + 2;
    let text = format!("{}{}{}", &SHIPPED[..start], rows, &SHIPPED[end..]);
    let err = parse(&text).expect_err("a cyclic square is not balanced");
    assert_eq!(err.field(), Some("study.conditions.latin_square"), "{err}");
    assert!(err.to_string().contains("not balanced"), "{err}");

    // A repeated level in a row.
    let text = SHIPPED.replacen(
        "[\"patient\",   \"impatient\", \"follower\",  \"leader\"]",
        "[\"patient\", \"patient\", \"follower\", \"leader\"]",
        1,
    );
    let err = parse(&text).expect_err("repeated level");
    assert_eq!(err.field(), Some("study.conditions.latin_square[0]"), "{err}");

    // An unknown level.
    let text = SHIPPED.replacen(
        "[\"patient\",   \"impatient\", \"follower\",  \"leader\"]",
        "[\"patient\", \"grumpy\", \"follower\", \"leader\"]",
        1,
    );
    let err = parse(&text).expect_err("unknown level");
    assert_eq!(err.field(), Some("study.conditions.latin_square[0][1]"), "{err}");
}

#[test]
fn analysis_metrics_must_exist() {
    let text = SHIPPED.replacen("  \"avg_qgap\",", "  \"avg_qgapp\",", 1);
    let err = parse(&text).expect_err("unknown metric");
    assert_eq!(err.field(), Some("analysis.metrics[8]"), "{err}");
    assert_eq!(err.line(), Some(line_of(&text, "\"avg_qgapp\"")), "{err}");
    let text = SHIPPED.replacen(
        "correlate = [[\"stability\", \"performance_rate\"]]",
        "correlate = [[\"stability\", \"speed\"]]",
        1,
    );
    let err = parse(&text).expect_err("unknown correlate metric");
    assert_eq!(err.field(), Some("analysis.correlate[0][1]"), "{err}");
}

#[test]
fn missing_personality_and_unknown_model_are_errors() {
    let text = SHIPPED.replacen("[handover.personalities.patient]", "[handover.personalities.calm]", 1);
    let err = parse(&text).expect_err("no patient personality");
    assert_eq!(err.field(), Some("handover.personalities"), "{err}");
    assert!(err.to_string().contains("patient"), "{err}");
    let text = SHIPPED.replacen("model = \"handover\"", "model = \"bakery\"", 1);
    let err = parse(&text).expect_err("unknown model");
    assert_eq!(err.field(), Some("study.model"), "{err}");
}

#[test]
fn absent_file_names_the_path_and_the_shipped_studies() {
    let err = models::load_study(Path::new("/nonexistent/handover.toml")).expect_err("no such file");
    assert!(matches!(err, ConfigError::NotFound { .. }));
    let message = err.to_string();
    assert!(message.contains("/nonexistent/handover.toml") && message.contains("no such file"), "{message}");
    assert!(message.contains("shipped studies: handover, transparency"), "{message}");
}

#[test]
fn unreadable_file_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let err = models::load_study(dir.path()).expect_err("a folder is not a study file");
    assert!(matches!(err, ConfigError::Io { .. }));
    assert!(err.to_string().contains(&dir.path().display().to_string()));
}

#[test]
fn syntax_error_has_a_line() {
    let text = SHIPPED.replacen("seed = 20250315", "seed = = 3", 1);
    let err = parse(&text).expect_err("syntax error");
    assert_eq!(err.line(), Some(line_of(&text, "seed = = 3")), "{err}");
}
