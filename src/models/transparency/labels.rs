//! The labels and units of the transparency study's measures, as the
//! report shows them (a [`Measure`] per column; see
//! `crate::report::render::labels`): the metrics of a participant
//! (`data/participants.csv`). The covariates `age` and `robot_experience`
//! keep their column names.

use crate::report::render::Measure;

/// Every measure the transparency model writes that its report labels.
pub static MEASURES: &[Measure] = &[
    Measure::new("believed_learned", "Believed it learned", "0–1", Some((0.0, 1.0)), "yes = 1, unsure = 0.5, no = 0"),
    Measure::new(
        "understood_next_move",
        "Understood next move",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = expected the robot to have understood its next move",
    ),
    Measure::new("meets_expectations", "Meets expectations", "1–5", Some((1.0, 5.0)), ""),
    Measure::new("mean_reward", "Mean feedback", "−3 … 3", Some((-3.0, 3.0)), ""),
    Measure::new(
        "switched_strategy",
        "Switched feedback strategy",
        "share, 0–1",
        Some((0.0, 1.0)),
        "1 = switched from high to smaller feedback",
    ),
    Measure::new("empathic_concern", "Empathic concern", "1–5", Some((1.0, 5.0)), ""),
    Measure::new("attempts_to_solve", "Attempts to find the code", "count", None, ""),
    Measure::new("fear_of_machines", "Fear of machines", "1–5", Some((1.0, 5.0)), ""),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_measure_is_a_participant_metric() {
        for m in MEASURES {
            assert!(super::super::config::PARTICIPANT_METRICS.contains(&m.name), "{}", m.name);
        }
    }
}
