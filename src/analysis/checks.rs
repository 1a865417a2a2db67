//! Checks of an analysis plan that the study file's `[analysis]` table and the
//! command line of `study analyze` share: a column listed twice, a correlation of a
//! column with itself, a reliability analysis of one item, a confidence level that
//! is not a usable probability. Each is found here once; the study file reports it
//! with its field and line, the command line with its flag.

use super::AnalysisPlan;

/// The largest confidence level accepted: beyond it, (1 + c)/2 rounds to 1 and no
/// interval has finite limits.
pub const MAX_CONF_LEVEL: f64 = 1.0 - 1e-12;

/// What is wrong with a plan's lists or its confidence level.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanFault {
    /// `list[index]` repeats an earlier entry.
    ListedTwice {
        /// `metrics` or `items`.
        list: &'static str,
        /// Position of the repeat (0-based).
        index: usize,
        /// The column named twice.
        name: String,
    },
    /// `correlate[index]` pairs a column with itself.
    WithItself {
        /// Position of the pair (0-based).
        index: usize,
        /// The column.
        name: String,
    },
    /// Cronbach's α of fewer than two items.
    TooFewItems {
        /// Number of items given.
        got: usize,
    },
    /// A confidence level outside (0, 1) or too close to 1 to compute with.
    ConfLevel(String),
}

impl PlanFault {
    /// The plan's field the fault is in: `metrics`, `items`, `correlate` or `conf_level`.
    pub fn list(&self) -> &'static str {
        match self {
            PlanFault::ListedTwice { list, .. } => list,
            PlanFault::WithItself { .. } => "correlate",
            PlanFault::TooFewItems { .. } => "items",
            PlanFault::ConfLevel(_) => "conf_level",
        }
    }

    /// The field with the entry's position, e.g. `metrics[1]` (a study file's dotted path
    /// below `analysis`).
    pub fn field(&self) -> String {
        match self {
            PlanFault::ListedTwice { list, index, .. } => format!("{list}[{index}]"),
            PlanFault::WithItself { index, .. } => format!("correlate[{index}]"),
            PlanFault::TooFewItems { .. } | PlanFault::ConfLevel(_) => self.list().to_string(),
        }
    }

    /// What is wrong, without the field.
    pub fn message(&self) -> String {
        match self {
            PlanFault::ListedTwice { name, .. } => format!("\"{name}\" is listed twice"),
            PlanFault::WithItself { name, .. } => format!("correlates \"{name}\" with itself"),
            PlanFault::TooFewItems { got } => {
                format!("Cronbach's alpha needs at least 2 items, got {got}")
            }
            PlanFault::ConfLevel(message) => message.clone(),
        }
    }
}

/// `Err(message)` unless 0 < `c` ≤ [`MAX_CONF_LEVEL`].
fn check_conf_level(c: f64) -> Result<(), String> {
    if c > 0.0 && c <= MAX_CONF_LEVEL {
        Ok(())
    } else {
        Err(format!("the confidence level must be in (0, 1) and at most 1 − 1e-12 (0.999999999999) to be computed with, got {c}"))
    }
}

/// The first position of `list` that repeats an earlier entry.
fn first_repeat(list: &[String]) -> Option<usize> {
    (1..list.len()).find(|&i| list[..i].contains(&list[i]))
}

impl AnalysisPlan {
    /// The first fault of the plan's metrics, items, correlations and confidence level.
    pub fn fault(&self) -> Option<PlanFault> {
        for (list, names) in [("metrics", &self.metrics), ("items", &self.items)] {
            if let Some(index) = first_repeat(names) {
                return Some(PlanFault::ListedTwice { list, index, name: names[index].clone() });
            }
        }
        if self.items.len() == 1 {
            return Some(PlanFault::TooFewItems { got: 1 });
        }
        if let Some(index) = self.correlate.iter().position(|(x, y)| x == y) {
            return Some(PlanFault::WithItself { index, name: self.correlate[index].0.clone() });
        }
        check_conf_level(self.conf_level).err().map(PlanFault::ConfLevel)
    }
}
