//! The labels and units of the handover study's measures, as the report
//! shows them (a [`Measure`] per column; see `crate::report::render::labels`):
//! the metrics of a run (`data/runs.csv`, table III of the paper) and of an
//! episode (`data/episode_metrics.csv`).

use crate::report::render::Measure;

/// Every measure the handover model writes that its report labels.
pub static MEASURES: &[Measure] = &[
    // per run (data/runs.csv)
    Measure::new("performance_rate", "Performance rate", "%", Some((0.0, 100.0)), ""),
    Measure::new("cumulative_reward", "Cumulative reward", "points", None, ""),
    Measure::new("total_strategy_changes", "Strategy changes", "count", None, ""),
    Measure::new("stability", "Stability", "0–1", Some((0.0, 1.0)), ""),
    Measure::new(
        "fluency_score",
        "Fluency score",
        "1–7",
        Some((1.0, 7.0)),
        "mean of 15 agreement items, 1 = strongly disagree, 7 = strongly agree",
    ),
    Measure::new(
        "patient_impatient_score",
        "Patient–impatient score",
        "1–7",
        Some((1.0, 7.0)),
        "1 = very patient, 7 = very impatient",
    ),
    Measure::new(
        "leader_follower_score",
        "Leader–follower score",
        "1–7",
        Some((1.0, 7.0)),
        "1 = strong follower, 7 = strong leader",
    ),
    Measure::new("avg_entropy", "Mean policy entropy", "nats", None, ""),
    Measure::new("avg_qgap", "Mean Q-gap", "Q-value units", None, ""),
    Measure::new("avg_convergence", "Mean Q-table change", "L1 distance", None, ""),
    Measure::new("avg_action_consistency", "Mean action consistency", "0–1", Some((0.0, 1.0)), ""),
    // per episode (data/episode_metrics.csv)
    Measure::new("entropy", "Policy entropy", "nats", None, ""),
    Measure::new("qgap", "Q-gap", "Q-value units", None, ""),
    Measure::new(
        "convergence",
        "Q-table change",
        "L1 distance",
        None,
        "between the Q-tables before and after the episode",
    ),
    Measure::new("action_consistency", "Action consistency", "0–1", Some((0.0, 1.0)), ""),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_run_metric_is_labelled_once() {
        for m in super::super::config::RUN_METRICS {
            assert_eq!(MEASURES.iter().filter(|d| d.name == m).count(), 1, "{m}");
        }
    }
}
