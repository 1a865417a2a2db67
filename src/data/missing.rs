//! Missing values of real data: how they are read and what each analysis
//! leaves out.
//!
//! A cell is missing when it is empty or one of the usual spellings (`NA`,
//! `NaN`, `N/A`, `#N/A`, `NULL`, …). Read with [`Missing::Listwise`] or
//! [`Missing::Pairwise`], a missing metric value is kept as NaN and every
//! analysis takes the complete cases of the columns it uses
//! ([`LongData::complete`]): in a within design a participant with a
//! missing value of the metric at any level is left out of that metric's
//! analysis (listwise deletion, as pingouin's `rm_anova` and afex's
//! `aov_ez` do), in a between design the row. [`Missing::Pairwise`]
//! computes each entry of a correlation matrix (and the covariances of
//! Cronbach's α) from the rows complete in its two columns, as
//! `psych::corr.test(use = "pairwise")` and pingouin's `rcorr` do.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use super::shown::quoted;
use super::LongData;

/// What to do with missing values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Missing {
    /// Each analysis leaves out the participants (within) or rows (between)
    /// with a missing value in its columns, and says which.
    #[default]
    Listwise,
    /// As listwise, except that correlation matrices and α use every pair
    /// of columns' complete rows.
    Pairwise,
    /// A missing value is an error naming its row and line.
    Fail,
}

/// A row left out because it names no participant or no level.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedRow {
    /// The row (0-based data row).
    pub row: usize,
    /// Its line in the file.
    pub line: usize,
    /// The column whose cell is missing.
    pub column: String,
}

/// Long-format data read from a table that may have missing cells.
#[derive(Debug, Clone)]
pub struct LongRead {
    /// The data; missing metric values are NaN.
    pub data: LongData,
    /// Rows left out for want of a participant or a level.
    pub skipped_rows: Vec<SkippedRow>,
}

/// One participant left out of an analysis, with the cells that were
/// missing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dropped {
    /// The participant.
    pub subject: String,
    /// The missing cells: (column, level).
    pub cells: Vec<(String, String)>,
}

impl Dropped {
    /// `'p3' (rt at 'b', acc at 'a')`.
    pub fn describe(&self) -> String {
        let cells: Vec<String> =
            self.cells.iter().map(|(column, level)| format!("{column} at {}", quoted(level))).collect();
        format!("{} ({})", quoted(&self.subject), cells.join(", "))
    }
}

impl LongData {
    /// Whether any value of `columns` is missing (NaN).
    pub fn has_missing(&self, columns: &[&str]) -> bool {
        columns.iter().any(|c| self.column(c).is_some_and(|v| v.iter().any(|x| x.is_nan())))
    }

    /// The complete cases of `columns`: the data themselves when no value
    /// is missing, else a copy without the participants (within design) or
    /// rows (between) that have a missing value in one of `columns`, and
    /// who was left out and why. Only `columns` are kept in the copy.
    pub fn complete(&self, columns: &[&str]) -> (Cow<'_, LongData>, Vec<Dropped>) {
        if !self.has_missing(columns) {
            return (Cow::Borrowed(self), Vec::new());
        }
        let mut missing_cells: Vec<Vec<(String, String)>> = vec![Vec::new(); self.subjects.len()];
        for name in columns {
            let Some(values) = self.column(name) else { continue };
            for (&(s, l), v) in self.cells.iter().zip(values) {
                if v.is_nan() {
                    missing_cells[s].push((name.to_string(), self.levels[l].clone()));
                }
            }
        }
        let drop_subject: Vec<bool> = missing_cells.iter().map(|c| !c.is_empty()).collect();
        // one row per participant in a between design: dropping the
        // participant drops the row
        let keep_row: Vec<bool> = self.cells.iter().map(|&(s, _)| !drop_subject[s]).collect();
        let mut new_index = vec![usize::MAX; self.subjects.len()];
        let mut subjects = Vec::new();
        let mut dropped = Vec::new();
        let mut dropped_subjects = self.dropped_subjects.clone();
        for (s, name) in self.subjects.iter().enumerate() {
            if drop_subject[s] {
                dropped.push(Dropped { subject: name.clone(), cells: std::mem::take(&mut missing_cells[s]) });
                dropped_subjects.push(name.clone());
            } else {
                new_index[s] = subjects.len();
                subjects.push(name.clone());
            }
        }
        let kept: Vec<usize> = (0..self.cells.len()).filter(|&r| keep_row[r]).collect();
        let cells = kept.iter().map(|&r| (new_index[self.cells[r].0], self.cells[r].1)).collect();
        let columns = columns
            .iter()
            .filter_map(|name| self.column(name).map(|v| (name.to_string(), kept.iter().map(|&r| v[r]).collect())))
            .collect();
        let data =
            LongData { design: self.design, levels: self.levels.clone(), subjects, dropped_subjects, columns, cells };
        (Cow::Owned(data), dropped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Design;

    fn data(design: Design, values: Vec<f64>) -> LongData {
        LongData {
            design,
            levels: vec!["a".into(), "b".into()],
            subjects: vec!["p1".into(), "p2".into(), "p3".into()],
            dropped_subjects: Vec::new(),
            columns: vec![("y".into(), values), ("z".into(), vec![1.0; 6])],
            cells: vec![(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)],
        }
    }

    #[test]
    fn within_drops_the_participant_between_the_row() {
        let d = data(Design::Within, vec![1.0, 2.0, f64::NAN, 4.0, 5.0, 6.0]);
        let (kept, dropped) = d.complete(&["y"]);
        assert_eq!(kept.subjects, ["p1", "p3"]);
        assert_eq!(kept.within_matrix("y"), [1.0, 2.0, 5.0, 6.0]);
        assert_eq!(dropped.len(), 1);
        assert_eq!(dropped[0].describe(), "'p2' (y at 'a')");
        let (same, none) = d.complete(&["z"]);
        assert!(matches!(same, Cow::Borrowed(_)) && none.is_empty());

        let mut d = data(Design::Between, vec![1.0, f64::NAN, 5.0]);
        d.cells = vec![(0, 0), (1, 1), (2, 1)];
        d.columns.truncate(1);
        let (kept, _) = d.complete(&["y"]);
        assert_eq!(kept.groups("y"), [vec![1.0], vec![5.0]]);
    }
}
