//! Human-readable names for columns, levels and interaction patterns, with
//! the unit or scale of each known measure, so that every figure axis and
//! table row of a report says what it shows and in which unit.
//!
//! Known names (the measures of the shipped studies) get a fixed label; any
//! other measure keeps the name its data give it (`rt` stays `rt`: a
//! researcher's column names are often abbreviations that recasing would
//! garble), with no unit, since none can be inferred. Pattern codes and
//! questionnaire stems are prettified (`avg_reaction_time` → "Mean reaction
//! time").

/// How a measure is labelled.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureLabel {
    /// Short name for titles and table rows, e.g. "Performance rate".
    pub short: String,
    /// Unit or scale, e.g. "%", "1–7", "count"; empty when unknown.
    pub unit: String,
    /// The range of the scale when it is bounded, e.g. `(1.0, 7.0)`.
    pub scale: Option<(f64, f64)>,
    /// What the ends or codes of the scale mean, e.g. "1 = very patient, 7 =
    /// very impatient"; empty when there is nothing to add to the unit.
    pub anchors: String,
}

impl MeasureLabel {
    /// The unit with its anchors, for tables and captions, e.g. "1–7; 1 =
    /// very patient, 7 = very impatient".
    pub fn unit_long(&self) -> String {
        match (self.unit.is_empty(), self.anchors.is_empty()) {
            (true, true) => String::new(),
            (false, true) => self.unit.clone(),
            (true, false) => self.anchors.clone(),
            (false, false) => format!("{}; {}", self.unit, self.anchors),
        }
    }

    /// Axis label: the short name with its unit in parentheses, e.g.
    /// "Performance rate (%)"; the short name alone when the unit is unknown.
    pub fn axis(&self) -> String {
        if self.unit.is_empty() {
            self.short.clone()
        } else {
            format!("{} ({})", self.short, self.unit)
        }
    }
}

/// `(name, short label, unit, scale, anchors)` of the measures the shipped
/// studies produce.
type Known = (&'static str, &'static str, &'static str, Option<(f64, f64)>, &'static str);

const KNOWN: &[Known] = &[
    // handover: per run (data/runs.csv)
    ("performance_rate", "Performance rate", "%", Some((0.0, 100.0)), ""),
    ("cumulative_reward", "Cumulative reward", "points", None, ""),
    ("total_strategy_changes", "Strategy changes", "count", None, ""),
    ("stability", "Stability", "0–1", Some((0.0, 1.0)), ""),
    (
        "fluency_score",
        "Fluency score",
        "1–7",
        Some((1.0, 7.0)),
        "mean of 15 agreement items, 1 = strongly disagree, 7 = strongly agree",
    ),
    (
        "patient_impatient_score",
        "Patient–impatient score",
        "1–7",
        Some((1.0, 7.0)),
        "1 = very patient, 7 = very impatient",
    ),
    (
        "leader_follower_score",
        "Leader–follower score",
        "1–7",
        Some((1.0, 7.0)),
        "1 = strong follower, 7 = strong leader",
    ),
    ("avg_entropy", "Mean policy entropy", "nats", None, ""),
    ("avg_qgap", "Mean Q-gap", "Q-value units", None, ""),
    ("avg_convergence", "Mean Q-table change", "L1 distance", None, ""),
    ("avg_action_consistency", "Mean action consistency", "0–1", Some((0.0, 1.0)), ""),
    // handover: per episode (data/episode_metrics.csv)
    ("entropy", "Policy entropy", "nats", None, ""),
    ("qgap", "Q-gap", "Q-value units", None, ""),
    ("convergence", "Q-table change", "L1 distance", None, "between the Q-tables before and after the episode"),
    ("action_consistency", "Action consistency", "0–1", Some((0.0, 1.0)), ""),
    // transparency: per participant (data/participants.csv)
    ("believed_learned", "Believed it learned", "0–1", Some((0.0, 1.0)), "yes = 1, unsure = 0.5, no = 0"),
    (
        "understood_next_move",
        "Understood next move",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = expected the robot to have understood its next move",
    ),
    ("meets_expectations", "Meets expectations", "1–5", Some((1.0, 5.0)), ""),
    ("mean_reward", "Mean feedback", "−3 … 3", Some((-3.0, 3.0)), ""),
    (
        "switched_strategy",
        "Switched feedback strategy",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = switched from high to smaller feedback",
    ),
    ("empathic_concern", "Empathic concern", "1–5", Some((1.0, 5.0)), ""),
    ("attempts_to_solve", "Attempts to find the code", "count", None, ""),
    ("fear_of_machines", "Fear of machines", "1–5", Some((1.0, 5.0)), ""),
];

/// The label of measure `name` (see the module documentation).
pub fn measure(name: &str) -> MeasureLabel {
    match KNOWN.iter().find(|k| k.0 == name) {
        Some(&(_, short, unit, scale, anchors)) => {
            MeasureLabel { short: short.into(), unit: unit.into(), scale, anchors: anchors.into() }
        }
        None => {
            MeasureLabel { short: name.trim().to_string(), unit: String::new(), scale: None, anchors: String::new() }
        }
    }
}

/// A snake_case name as words: underscores become spaces, a leading `avg_`
/// becomes "Mean", the first letter is capitalised. `"avg_qgap"` →
/// `"Mean qgap"`, `"personality"` → `"Personality"`.
pub fn prettify(name: &str) -> String {
    let name = name.trim();
    let body = match name.strip_prefix("avg_") {
        Some(rest) => format!("mean {}", rest.replace('_', " ")),
        None => name.replace('_', " "),
    };
    capitalise(body.trim())
}

/// `s` with its first character in upper case.
pub fn capitalise(s: &str) -> String {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// Wording of the interaction patterns the handover model codes, as the
/// paper names them (tables IV, V and VIII).
const PATTERNS: &[(&str, &str)] = &[
    ("human_holds_item_until_robot_releases", "Human holds item until the robot releases"),
    ("human_moves_towards_robot", "Human moves towards robot"),
    ("human_takes_object_with_force", "Human takes object from robot with force"),
    ("human_touches_hand_unnecessarily", "Human touches hand unnecessarily"),
    ("human_waits_for_robot_to_open_hand", "Human waits for robot to open hand"),
    ("meet_in_the_middle", "Robot and human meet in the middle"),
    ("misalignment", "Misalignment"),
    ("robot_drops_object", "Robot drops object"),
    ("robot_moves_away", "Robot moves away"),
    ("robot_moves_towards_human", "Robot moves towards human"),
    ("time_limit_exceeded", "Time limit exceeded"),
];

/// The name of interaction pattern `code` (prettified when unknown).
pub fn pattern(code: &str) -> String {
    PATTERNS.iter().find(|p| p.0 == code).map(|p| p.1.to_string()).unwrap_or_else(|| prettify(code))
}

/// A categorical answer column: the question it records and the order and
/// wording of its answers.
#[derive(Debug, Clone, PartialEq)]
pub struct AnswerLabel {
    /// The question as asked, or the prettified column name.
    pub question: String,
    /// Known answers in display order with their wording; answers not listed
    /// follow in order of first appearance.
    pub answers: Vec<(String, String)>,
}

/// The label of answer column `name` (e.g. `believed_learned_answer`).
pub fn answer(name: &str) -> AnswerLabel {
    let pairs = |v: &[(&str, &str)]| v.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    match name {
        "believed_learned_answer" => AnswerLabel {
            question: "Did the robot learn from your feedback?".into(),
            answers: pairs(&[("yes", "Yes"), ("unsure", "Unsure"), ("no", "No")]),
        },
        "understood_next_move_answer" => AnswerLabel {
            question: "What was your expectation of the robot after your feedback?".into(),
            answers: pairs(&[("understood", "Understood its next move"), ("not_understood", "Did not understand it")]),
        },
        other => {
            let stem = other.strip_suffix("_answer").unwrap_or(other);
            AnswerLabel {
                question: prettify(stem),
                answers: pairs(&[("yes", "Yes"), ("unsure", "Unsure"), ("no", "No")]),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_measures_carry_units() {
        assert_eq!(measure("performance_rate").axis(), "Performance rate (%)");
        assert_eq!(measure("fluency_score").scale, Some((1.0, 7.0)));
    }

    #[test]
    fn unknown_names_are_kept_as_written() {
        assert_eq!(measure("reaction_time").axis(), "reaction_time");
        assert_eq!(measure("rt").axis(), "rt");
        assert_eq!(prettify("avg_reaction_time"), "Mean reaction time");
        assert_eq!(pattern("robot_waves"), "Robot waves");
        assert_eq!(prettify(""), "");
    }
}
