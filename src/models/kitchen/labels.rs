//! The labels and units of the kitchen study's measures (the columns of
//! `data/sessions.csv`, section 4 of the study's spec, and the latency of
//! the sweep), declared once: the report labels the kitchen's metrics from
//! [`MEASURES`] (through the model's [`crate::models::ModelReport`]), and the
//! kitchen's own figures take their titles and axes from the same list.

use crate::report::render::labels::find;
use crate::report::render::{Measure, MeasureLabel};

/// Every metric of [`super::config::SESSION_METRICS`] and the sweep's latency.
pub static MEASURES: &[Measure] = &[
    Measure::new("actions", "Actions executed", "count", None, "at most 600 in a 30-minute session"),
    Measure::new("episodes", "Episodes begun", "count", None, ""),
    Measure::new("goals", "Goals reached", "count", None, ""),
    Measure::new("disasters", "Disasters", "count", None, "an object other than the Tray put down in the Oven"),
    Measure::new(
        "first_goal_reached",
        "Reached a first goal",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = the agent reached the goal in the session",
    ),
    Measure::new(
        "actions_to_first_goal",
        "Actions to the first goal",
        "actions",
        None,
        "censored: actions + 1 when no goal was reached",
    ),
    Measure::new(
        "learned",
        "Learned the task",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = the final greedy policy reaches the goal within 56 actions",
    ),
    Measure::new("greedy_length", "Greedy path length", "actions", None, "57 = the greedy policy does not reach the goal"),
    Measure::new("rewards_given", "Rewards sent", "count", None, ""),
    Measure::new("feedback_rate", "Feedback rate", "rewards per action", None, ""),
    Measure::new(
        "habituation",
        "Habituation",
        "rewards per action",
        None,
        "feedback rate of the last third minus the first; < 0 = falls",
    ),
    Measure::new("mean_reward", "Mean human reward", "−1 … 1", Some((-1.0, 1.0)), "the slider's range"),
    Measure::new("positive_share", "Positive rewards", "share, 0–1", Some((0.0, 1.0)), ""),
    Measure::new(
        "anticipatory_share",
        "Anticipatory rewards",
        "share, 0–1",
        Some((0.0, 1.0)),
        "sent on the gaze, before the action",
    ),
    Measure::new(
        "misattributed_share",
        "Misattributed rewards",
        "share, 0–1",
        Some((0.0, 1.0)),
        "credited to another action than the one judged",
    ),
    Measure::new("undos", "Undos", "count", None, ""),
    Measure::new("vetoes", "Vetoed actions", "count", None, ""),
    Measure::new("asks", "Requests for encouragement", "count", None, ""),
    Measure::new(
        "quit",
        "Teacher quit",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = the teacher gave up before the session's end",
    ),
    Measure::new("session_seconds", "Session length", "s", None, ""),
    Measure::new("latency", "Median teacher latency", "s", None, "from the action (or the gaze) to the reward's arrival"),
];

/// The label of kitchen column `name`; `None` for a column it does not know.
pub fn label(name: &str) -> Option<MeasureLabel> {
    find(MEASURES, name).map(|m| m.label())
}

/// The axis text of kitchen column `name` ("Misattributed rewards (share,
/// 0–1)"), the column's name itself when unknown.
pub fn axis(name: &str) -> String {
    label(name).map_or_else(|| name.to_string(), |l| l.axis())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_session_metric_has_a_label_with_a_unit() {
        for m in super::super::config::SESSION_METRICS {
            let l = label(m).unwrap_or_else(|| panic!("{m} has no label"));
            assert!(!l.short.is_empty() && !l.unit.is_empty(), "{m}");
            assert_ne!(l.short, m, "{m} is labelled by its column name");
            assert_eq!(MEASURES.iter().filter(|d| d.name == m).count(), 1, "{m} is declared once");
        }
        assert_eq!(axis("misattributed_share"), "Misattributed rewards (share, 0–1)");
        assert_eq!(axis("no_such_column"), "no_such_column");
    }
}
