//! The transparency study file: the shipped study parses and carries the
//! paper's values; errors name the file, the field and the line.

use std::path::Path;

use study::config::{ConfigError, Design, StudyFile};
use study::models::parse_study;
use study::models::transparency::config::TransparencyModel;
use study::models::transparency::config::{EC_ITEMS, PARTICIPANT_METRICS};

const SHIPPED: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/studies/transparency.toml"));

fn parse(text: &str) -> Result<StudyFile, ConfigError> {
    parse_study(text, Path::new("studies/transparency.toml"))
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).unwrap_or_else(|| panic!("`{needle}` is not in the text"));
    text[..at].matches('\n').count() + 1
}

#[test]
fn shipped_study_carries_the_papers_values() {
    let file = parse(SHIPPED).unwrap_or_else(|e| panic!("the shipped study parses: {e}"));
    assert_eq!(file.study.name, "transparency");
    assert_eq!(file.study.model, "transparency");
    assert_eq!(file.study.design, Design::Between);
    assert_eq!(file.study.n, 28);
    assert_eq!(file.study.conditions.factor, "condition");
    assert_eq!(file.study.conditions.levels, ["C1", "C2"]);
    let t = file.model_table::<TransparencyModel>().expect("a [transparency] table");
    // Sections 3.1–3.3: thresholds of eq. 2 and tables 1 and 2, feedback range.
    let r = &t.robot;
    assert_eq!(r.valence_threshold, 0.1);
    assert_eq!(r.pointing_thresholds, [0.25, 0.5]);
    assert_eq!(r.feedback_thresholds, [0.25, 0.5]);
    assert_eq!(r.reward_range, [-3, 3]);
    assert!(r.alpha > 0.0 && r.alpha < 0.25, "α below 0.25 so that a steady feedback ends in hope_high");
    // C1 feedback emotions only, C2 both.
    let c1 = t.conditions["C1"];
    let c2 = t.conditions["C2"];
    assert!(!c1.pointing_emotions && c1.feedback_emotions);
    assert!(c2.pointing_emotions && c2.feedback_emotions);
    // 14 / 14: the block size divides n into complete balanced blocks.
    assert_eq!(file.study.n % t.allocation.block_size, 0);
    // Section 5: demographics.
    let d = &t.population.demographics;
    assert_eq!((d.age_mean, d.age_sd, d.age_min, d.age_max), (28.0, 9.0, 18.0, 60.0));
    assert!((d.male_share - 19.0 / 28.0).abs() < 0.001);
    assert_eq!(d.robot_experience_share, 0.75);
    // Section 4.2: 7 EC items on a 5-point scale, IRI items 4, 14, 18 reversed.
    let ec = &file.questionnaires["empathic_concern"];
    assert_eq!(ec.scale, [1, 5]);
    let ids: Vec<&str> = ec.items.iter().map(|i| i.id.as_str()).collect();
    assert_eq!(ids, EC_ITEMS);
    let reversed: Vec<&str> = ec.items.iter().filter(|i| i.reverse).map(|i| i.id.as_str()).collect();
    assert_eq!(reversed, ["ec2", "ec4", "ec5"]);
    for (id, iri) in [("ec2", "IRI 4"), ("ec4", "IRI 14"), ("ec5", "IRI 18")] {
        assert!(ec.items.iter().any(|i| i.id == id && i.text.contains(iri)), "{id} is {iri}");
    }
    assert_eq!(file.questionnaires["meets_expectations"].scale, [1, 5]);
    assert_eq!(file.questionnaires["learned"].scale, [0, 2]);
    assert_eq!(file.questionnaires["expectation"].scale, [0, 1]);
    // The analysis plan.
    let a = &file.analysis;
    assert_eq!(a.design, Design::Between);
    assert_eq!(a.subject, "participant");
    assert_eq!(a.factor, "condition");
    assert_eq!(a.levels.as_deref(), Some(&["C1".to_string(), "C2".to_string()][..]));
    assert_eq!(
        a.metrics,
        [
            "empathic_concern",
            "believed_learned",
            "understood_next_move",
            "meets_expectations",
            "mean_reward",
            "switched_strategy"
        ]
    );
    assert_eq!(a.items, EC_ITEMS);
    assert_eq!(a.conf_level, 0.95);
    assert!(a.metrics.iter().all(|m| PARTICIPANT_METRICS.contains(&m.as_str())));
    assert_eq!(file.metric_columns(), &PARTICIPANT_METRICS[..]);
    assert_eq!(file.source_text(), SHIPPED);
}

#[test]
fn unknown_key_names_the_key_and_its_line() {
    let text = SHIPPED.replacen("valence_threshold = 0.1", "valence_threshold = 0.1\nvalence_treshold = 0.2", 1);
    let err = parse(&text).expect_err("an unknown key is an error");
    let msg = err.to_string();
    assert!(matches!(err, ConfigError::Parse { .. }), "{msg}");
    assert!(msg.contains("valence_treshold"), "message names the key: {msg}");
    assert!(msg.contains("studies/transparency.toml"), "message names the file: {msg}");
    assert_eq!(err.line(), Some(line_of(&text, "valence_treshold")), "{msg}");
    assert_eq!(err.field(), Some("transparency.robot.valence_treshold"), "{msg}");
}

#[test]
fn out_of_range_values_name_the_field_and_line() {
    for (from, to, field, line_text) in [
        (
            "valence_threshold = 0.1",
            "valence_threshold = -0.1",
            "transparency.robot.valence_threshold",
            "valence_threshold = -0.1",
        ),
        (
            "pointing_thresholds = [0.25, 0.5]",
            "pointing_thresholds = [0.5, 0.25]",
            "transparency.robot.pointing_thresholds",
            "pointing_thresholds = [0.5, 0.25]",
        ),
        (
            "feedback_thresholds = [0.25, 0.5]",
            "feedback_thresholds = [-0.25, 0.5]",
            "transparency.robot.feedback_thresholds[0]",
            "-0.25",
        ),
        ("alpha = 0.2", "alpha = 1.5", "transparency.robot.alpha", "alpha = 1.5"),
        ("epsilon = 0.2", "epsilon = 2.0", "transparency.robot.epsilon", "epsilon = 2.0"),
        ("reward_range = [-3, 3]", "reward_range = [1, 3]", "transparency.robot.reward_range", "reward_range = [1, 3]"),
        ("max_attempts = 20", "max_attempts = 0", "transparency.robot.max_attempts", "max_attempts = 0"),
        ("block_size = 4", "block_size = 3", "transparency.allocation.block_size", "block_size = 3"),
        (
            "male_share = 0.679",
            "male_share = 1.679",
            "transparency.population.demographics.male_share",
            "male_share = 1.679",
        ),
        (
            "retained_bias = 0.0",
            "retained_bias = 2.0",
            "transparency.population.switching.retained_bias",
            "retained_bias = 2.0",
        ),
    ] {
        assert!(SHIPPED.contains(from), "fixture text `{from}`");
        let text = SHIPPED.replacen(from, to, 1);
        let Err(err) = parse(&text) else { panic!("{field}: a value out of range must be rejected") };
        assert!(matches!(err, ConfigError::Invalid { .. }), "{err}");
        assert_eq!(err.field(), Some(field), "{err}");
        assert_eq!(err.line(), Some(line_of(&text, line_text)), "{err}");
        assert!(err.to_string().contains(field), "{err}");
    }
}

#[test]
fn conditions_questionnaires_and_items_are_checked() {
    let text = SHIPPED.replacen("[transparency.conditions.C2]", "[transparency.conditions.C3]", 1);
    let err = parse(&text).expect_err("no entry for C2");
    assert_eq!(err.field(), Some("transparency.conditions"), "{err}");
    assert!(err.to_string().contains("C2"), "{err}");

    let text = SHIPPED.replacen("{ id = \"ec7\"", "{ id = \"ec8\"", 1);
    let err = parse(&text).expect_err("EC items must be ec1..ec7");
    assert_eq!(err.field(), Some("questionnaires.empathic_concern.items"), "{err}");

    let text = SHIPPED.replacen("items = [\"ec1\", \"ec2\"", "items = [\"ec0\", \"ec2\"", 1);
    let err = parse(&text).expect_err("analysis item not a column");
    assert_eq!(err.field(), Some("analysis.items[0]"), "{err}");

    let text = SHIPPED.replacen("\"switched_strategy\",\n]", "\"switched\",\n]", 1);
    let err = parse(&text).expect_err("unknown metric");
    assert_eq!(err.field(), Some("analysis.metrics[5]"), "{err}");

    let text = SHIPPED.replacen("scale = [0, 2]", "scale = [1, 5]", 1).replacen(
        "anchors = [\"No\", \"Unsure\", \"Yes\"]\n",
        "",
        1,
    );
    let err = parse(&text).expect_err("the learned item needs three options");
    assert_eq!(err.field(), Some("questionnaires.learned.scale"), "{err}");

    let text = SHIPPED.replacen("design = \"between\"\nn = 28", "design = \"within\"\nn = 28", 1);
    assert!(parse(&text).is_err(), "a within design is rejected");
}

#[test]
fn model_tables_must_match_the_model() {
    let text = SHIPPED.replacen("model = \"transparency\"", "model = \"handover\"", 1);
    let err = parse(&text).expect_err("no handover table");
    assert_eq!(err.field(), Some("handover"), "{err}");
    let start = SHIPPED.find("[transparency.allocation]").expect("allocation table");
    let end = SHIPPED
        .find("# ---------------------------------------------------------------------------\n# Questionnaires")
        .expect("questionnaires");
    let mut text = SHIPPED.to_string();
    text.replace_range(start..end, "");
    let err = parse(&text).expect_err("no transparency table");
    assert_eq!(err.field(), Some("transparency"), "{err}");
}
