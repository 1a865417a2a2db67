//! Readable names and units of the kitchen study's metrics (the columns of
//! `data/sessions.csv`, section 4 of the study's spec), in the form of the
//! report's measure labels (`crate::report::render::labels::MeasureLabel`):
//! a short name, its unit or scale, the scale's range when bounded, and what
//! its values mean. The kitchen's figures take their titles and axes from here.

use crate::report::render::labels::MeasureLabel;

/// `(column, short name, unit, bounded range, anchors)`.
type Entry = (&'static str, &'static str, &'static str, Option<(f64, f64)>, &'static str);

/// Every metric of [`super::config::SESSION_METRICS`] and the sweep's latency.
pub const LABELS: &[Entry] = &[
    ("actions", "Actions executed", "count", None, "at most 600 in a 30-minute session"),
    ("episodes", "Episodes begun", "count", None, ""),
    ("goals", "Goals reached", "count", None, ""),
    ("disasters", "Disasters", "count", None, "an object other than the Tray put down in the Oven"),
    ("first_goal_reached", "Reached a first goal", "share, 0–1", Some((0.0, 1.0)), "1 = the agent reached the goal in the session"),
    (
        "actions_to_first_goal",
        "Actions to the first goal",
        "actions",
        None,
        "censored: actions + 1 when no goal was reached",
    ),
    ("learned", "Learned the task", "share, 0–1", Some((0.0, 1.0)), "1 = the final greedy policy reaches the goal within 56 actions"),
    ("greedy_length", "Greedy path length", "actions", None, "57 = the greedy policy does not reach the goal"),
    ("rewards_given", "Rewards sent", "count", None, ""),
    ("feedback_rate", "Feedback rate", "rewards per action", None, ""),
    ("habituation", "Habituation", "rewards per action", None, "feedback rate of the last third minus the first; < 0 = falls"),
    ("mean_reward", "Mean human reward", "−1 … 1", Some((-1.0, 1.0)), "the slider's range"),
    ("positive_share", "Positive rewards", "share, 0–1", Some((0.0, 1.0)), ""),
    ("anticipatory_share", "Anticipatory rewards", "share, 0–1", Some((0.0, 1.0)), "sent on the gaze, before the action"),
    (
        "misattributed_share",
        "Misattributed rewards",
        "share, 0–1",
        Some((0.0, 1.0)),
        "credited to another action than the one judged",
    ),
    ("undos", "Undos", "count", None, ""),
    ("vetoes", "Vetoed actions", "count", None, ""),
    ("asks", "Requests for encouragement", "count", None, ""),
    ("quit", "Teacher quit", "share, 0–1", Some((0.0, 1.0)), "1 = the teacher gave up before the session's end"),
    ("session_seconds", "Session length", "s", None, ""),
    ("latency", "Median teacher latency", "s", None, "from the action (or the gaze) to the reward's arrival"),
];

/// The label of kitchen column `name`; `None` for a column it does not know.
pub fn label(name: &str) -> Option<MeasureLabel> {
    LABELS.iter().find(|e| e.0 == name).map(|&(_, short, unit, scale, anchors)| MeasureLabel {
        short: short.into(),
        unit: unit.into(),
        scale,
        anchors: anchors.into(),
    })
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
        }
        assert_eq!(axis("misattributed_share"), "Misattributed rewards (share, 0–1)");
        assert_eq!(axis("no_such_column"), "no_such_column");
    }
}
