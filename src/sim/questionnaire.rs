//! A questionnaire of the study file resolved for answering and scoring:
//! items by index, reverse keying, the composite and the category scores
//! (the mean of the scored items, reverse-keyed items scored `min + max − v`).

use super::likert::Scale;
use crate::config::{Questionnaire, ResponseKind};

/// A questionnaire with its items resolved to indices.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedQuestionnaire {
    /// Name (`[questionnaires.NAME]`).
    pub name: String,
    /// Rating scale.
    pub scale: Scale,
    /// Agreement items (acquiescence applies).
    pub agreement: bool,
    /// Item ids in order.
    pub items: Vec<String>,
    /// Reverse keying per item.
    pub reverse: Vec<bool>,
    /// Composite name, if any.
    pub composite: Option<String>,
    /// Category names and their item indices.
    pub categories: Vec<(String, Vec<usize>)>,
}

impl ResolvedQuestionnaire {
    /// Resolves `q` named `name` (item references were validated with the file).
    pub fn new(name: &str, q: &Questionnaire) -> Self {
        let items: Vec<String> = q.items.iter().map(|i| i.id.clone()).collect();
        let categories = q
            .categories
            .iter()
            .map(|c| (c.name.clone(), c.items.iter().filter_map(|id| items.iter().position(|x| x == id)).collect()))
            .collect();
        ResolvedQuestionnaire {
            name: name.to_string(),
            scale: Scale { min: q.scale[0], max: q.scale[1] },
            agreement: q.kind == ResponseKind::Agreement,
            reverse: q.items.iter().map(|i| i.reverse).collect(),
            items,
            composite: q.composite.clone(),
            categories,
        }
    }

    /// Index of item `id`.
    pub fn item(&self, id: &str) -> Option<usize> {
        self.items.iter().position(|x| x == id)
    }

    /// Mean of the items `idx` after reverse scoring (0 for none).
    pub fn mean_scored(&self, answers: &[i64], idx: impl Iterator<Item = usize>) -> f64 {
        let (sum, n) = idx
            .filter_map(|i| answers.get(i).map(|&v| self.scale.score(v, self.reverse.get(i).copied().unwrap_or(false))))
            .fold((0i64, 0usize), |(s, n), v| (s + v, n + 1));
        if n == 0 {
            0.0
        } else {
            sum as f64 / n as f64
        }
    }

    /// The composite: the mean of all items after reverse scoring.
    pub fn composite_score(&self, answers: &[i64]) -> f64 {
        self.mean_scored(answers, 0..self.items.len())
    }
}
