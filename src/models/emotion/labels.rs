//! The labels, units and scales of the emotion study's measures (the
//! metric columns of `data/trials.csv` and `data/periods.csv`, section 4 of
//! the study's spec), declared once: the report labels the emotion model's
//! metrics from [`MEASURES`] (through the model's
//! [`crate::models::ModelReport`]), and the model's own figures (the
//! learning curves of figures 5, 6 and 8) take their titles, axes and the
//! ranges their ribbons are clipped to from the same list.
//!
//! Reinforcement is the dominant emotion's signed intensity (appendix,
//! eq. 9: positive for happiness, negative for the other emotions, 0 when
//! no emotion passes the selection threshold), so it lies in −1 … 1; energy
//! is the battery level in 0 … 1; collisions and events are counted per
//! step and reported "as a percentage over the total number of steps".

use crate::report::render::labels::find;
use crate::report::render::{Measure, MeasureLabel};

/// Every metric of [`super::config::TRIAL_METRICS`].
pub static MEASURES: &[Measure] = &[
    Measure::new(
        "reinforcement",
        "Reinforcement",
        "−1 … 1",
        Some((-1.0, 1.0)),
        "mean over steps of the dominant emotion's reinforcement (eq. 9); < 0 = a negative emotion dominates",
    ),
    Measure::new(
        "event_reinforcement",
        "Event reinforcement",
        "−1 … 1",
        Some((-1.0, 1.0)),
        "mean reinforcement at the steps the controller was triggered (what the learner receives)",
    ),
    Measure::new("energy", "Energy", "level, 0–1", Some((0.0, 1.0)), "1 = a full battery, 0 = empty"),
    Measure::new(
        "collisions_pct",
        "Collisions",
        "% of steps",
        Some((0.0, 100.0)),
        "steps with a bump, food-source bumps included",
    ),
    Measure::new("events_pct", "Events", "% of steps", Some((0.0, 100.0)), "steps on which the controller was triggered"),
    Measure::new(
        "still_share",
        "Time still",
        "share of steps, 0–1",
        Some((0.0, 1.0)),
        "steps the robot moved less than robot.still_mm",
    ),
    Measure::new("sources_used", "Food sources used", "sources per period", None, "distinct sources the robot ate from"),
    Measure::new("steps_per_event", "Steps per event", "steps", None, ""),
    Measure::new(
        "converged_period",
        "Converged from",
        "period (1-based)",
        None,
        "the first period (event interval in the events experiment) from which the trailing mean reinforcement stays \
         within the convergence band of the trial's summary level",
    ),
    Measure::new("total_steps", "Steps run", "steps", None, "table 2: the steps a trial took for its events"),
];

/// The label of emotion column `name`; `None` for a column it does not know.
pub fn label(name: &str) -> Option<MeasureLabel> {
    find(MEASURES, name).map(|m| m.label())
}

/// The short name of emotion column `name` ("Collisions"), the column's
/// name itself when unknown.
pub fn short(name: &str) -> String {
    label(name).map_or_else(|| name.to_string(), |l| l.short)
}

/// The axis text of emotion column `name` ("Collisions (% of steps)"), the
/// column's name itself when unknown.
pub fn axis(name: &str) -> String {
    label(name).map_or_else(|| name.to_string(), |l| l.axis())
}

/// The range emotion column `name` can take, where it is bounded.
pub fn scale(name: &str) -> Option<(f64, f64)> {
    find(MEASURES, name).and_then(|m| m.scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_trial_metric_has_one_label_with_a_unit() {
        for m in super::super::config::TRIAL_METRICS {
            let l = label(m).unwrap_or_else(|| panic!("{m} has no label"));
            assert!(!l.short.is_empty() && !l.unit.is_empty(), "{m}");
            assert_ne!(l.short, m, "{m} is labelled by its column name");
            assert_eq!(MEASURES.iter().filter(|d| d.name == m).count(), 1, "{m} is declared once");
        }
        assert_eq!(MEASURES.len(), super::super::config::TRIAL_METRICS.len(), "no label of a column the model lacks");
        assert_eq!(axis("collisions_pct"), "Collisions (% of steps)");
        assert_eq!(scale("energy"), Some((0.0, 1.0)));
        assert_eq!(scale("reinforcement"), Some((-1.0, 1.0)));
        assert_eq!(scale("sources_used"), None);
        assert_eq!(axis("no_such_column"), "no_such_column");
    }
}
