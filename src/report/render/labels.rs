//! Human-readable names for columns, levels and interaction patterns, with
//! the unit or scale of each measure a model declares, so that every figure
//! axis and table row of a report says what it shows and in which unit.
//!
//! The measures are the models' own: each model declares its columns'
//! labels ([`Measure`]) in its folder and hands them to the report through
//! its [`super::ModelReport`]; a report looks a metric up in the
//! declarations of the model of its run ([`Measures`]), and any other name
//! (every name of a `study analyze` run, which has no model) keeps the name
//! its data give it (`rt` stays `rt`: a researcher's column names are often
//! abbreviations that recasing would garble), with no unit, since none can
//! be inferred. Pattern codes and questionnaire stems are prettified
//! (`avg_reaction_time` → "Mean reaction time").

use super::model::ModelReport;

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
    /// The label of a name nobody declared: the name as written (trimmed),
    /// no unit, no scale.
    pub fn as_written(name: &str) -> MeasureLabel {
        MeasureLabel { short: name.trim().to_string(), unit: String::new(), scale: None, anchors: String::new() }
    }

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

/// A measure as a model declares it: its column and how it is labelled
/// (the static form of [`MeasureLabel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measure {
    /// The column name, e.g. `performance_rate`.
    pub name: &'static str,
    /// Short name for titles and table rows.
    pub short: &'static str,
    /// Unit or scale, e.g. "%", "1–7", "count".
    pub unit: &'static str,
    /// The range of the scale when it is bounded.
    pub scale: Option<(f64, f64)>,
    /// What the ends or codes of the scale mean; empty when nothing to add.
    pub anchors: &'static str,
}

impl Measure {
    /// The measure `name` labelled `short`, in `unit`, on `scale`, with `anchors`.
    pub const fn new(
        name: &'static str,
        short: &'static str,
        unit: &'static str,
        scale: Option<(f64, f64)>,
        anchors: &'static str,
    ) -> Measure {
        Measure { name, short, unit, scale, anchors }
    }

    /// The measure's label.
    pub fn label(&self) -> MeasureLabel {
        MeasureLabel {
            short: self.short.into(),
            unit: self.unit.into(),
            scale: self.scale,
            anchors: self.anchors.into(),
        }
    }
}

/// The declared measure called `name` in `declared`, if any.
pub fn find(declared: &[Measure], name: &str) -> Option<Measure> {
    declared.iter().find(|m| m.name == name).copied()
}

/// The labels of a report's measures: the declarations of the run's model,
/// then the name as written ([`MeasureLabel::as_written`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Measures {
    declared: &'static [Measure],
}

impl Measures {
    /// No declarations: every name as written (`study analyze`).
    pub const AS_WRITTEN: Measures = Measures { declared: &[] };

    /// The labels `declared` gives.
    pub const fn new(declared: &'static [Measure]) -> Measures {
        Measures { declared }
    }

    /// The labels of the run's `model` (none: every name as written).
    pub fn of(model: Option<&ModelReport>) -> Measures {
        model.map_or(Measures::AS_WRITTEN, |m| Measures::new(m.measures))
    }

    /// The label of measure `name`.
    pub fn measure(&self, name: &str) -> MeasureLabel {
        find(self.declared, name).map_or_else(|| MeasureLabel::as_written(name), |m| m.label())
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

    const DECLARED: &[Measure] = &[
        Measure::new("performance_rate", "Performance rate", "%", Some((0.0, 100.0)), ""),
        Measure::new("fluency_score", "Fluency score", "1–7", Some((1.0, 7.0)), "1 = strongly disagree"),
    ];

    #[test]
    fn declared_measures_carry_units() {
        let m = Measures::new(DECLARED);
        assert_eq!(m.measure("performance_rate").axis(), "Performance rate (%)");
        assert_eq!(m.measure("fluency_score").scale, Some((1.0, 7.0)));
        assert_eq!(m.measure("fluency_score").unit_long(), "1–7; 1 = strongly disagree");
    }

    #[test]
    fn undeclared_names_are_kept_as_written() {
        let m = Measures::new(DECLARED);
        assert_eq!(m.measure("reaction_time").axis(), "reaction_time");
        assert_eq!(m.measure(" rt ").axis(), "rt");
        // without a model nothing is declared, not even another model's measure
        assert_eq!(Measures::AS_WRITTEN.measure("performance_rate").axis(), "performance_rate");
        assert_eq!(Measures::of(None), Measures::AS_WRITTEN);
        assert_eq!(prettify("avg_reaction_time"), "Mean reaction time");
        assert_eq!(pattern("robot_waves"), "Robot waves");
        assert_eq!(prettify(""), "");
    }
}
