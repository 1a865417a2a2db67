//! Long-format study data: one row per participant × level, a column naming
//! the participant, one naming the level of the factor, and metric columns.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::Table;
use crate::error::{StudyError, StudyResult};

/// How the factor varies: within participants (each one sees every level) or
/// between them (each one sees one level).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Design {
    /// Repeated measures: every participant contributes one row per level.
    Within,
    /// Independent groups: every participant contributes one row.
    Between,
}

/// Long-format data checked against its design.
#[derive(Debug, Clone)]
pub struct LongData {
    /// The design the data were checked against.
    pub design: Design,
    /// Factor levels in order of first appearance in the file.
    pub levels: Vec<String>,
    /// Participants kept for analysis, in order of first appearance.
    pub subjects: Vec<String>,
    /// Participants dropped (within design: not every level present).
    pub dropped_subjects: Vec<String>,
    /// Numeric columns read: name and, per kept row, its value.
    pub columns: Vec<(String, Vec<f64>)>,
    /// Per kept row: (subject index, level index).
    pub cells: Vec<(usize, usize)>,
}

impl LongData {
    /// Reads `subject`, `factor` and `metrics` columns of `table` and checks them
    /// against `design`: a participant × level pair may occur once; in a within
    /// design participants missing a level are dropped listwise (reported in
    /// [`LongData::dropped_subjects`]); at least two levels must remain.
    /// With `only_levels`, rows at other levels are left out and the levels
    /// keep the given order; otherwise levels are ordered by first appearance.
    pub fn from_table(
        table: &Table,
        design: Design,
        subject: &str,
        factor: &str,
        columns: &[String],
        only_levels: Option<&[String]>,
    ) -> StudyResult<LongData> {
        let path = table.source();
        let mut subject_cells = table.text_column(subject)?;
        let mut level_cells = table.text_column(factor)?;
        let mut metric_values = columns
            .iter()
            .map(|m| Ok((m.clone(), table.numeric_column(m)?)))
            .collect::<StudyResult<Vec<_>>>()?;

        let mut file_rows: Vec<usize> = (0..subject_cells.len()).collect();
        let levels = match only_levels {
            Some(wanted) => {
                if let Some(absent) = wanted.iter().find(|l| !level_cells.contains(l)) {
                    return Err(StudyError::data(path, format!("column '{factor}' has no rows at level '{absent}'")));
                }
                let keep: Vec<bool> = level_cells.iter().map(|l| wanted.contains(l)).collect();
                retain_rows(&mut subject_cells, &keep);
                retain_rows(&mut level_cells, &keep);
                retain_rows(&mut file_rows, &keep);
                for (_, values) in &mut metric_values {
                    retain_rows(values, &keep);
                }
                wanted.to_vec()
            }
            None => first_appearance(&level_cells),
        };
        let subjects_all = first_appearance(&subject_cells);
        if levels.len() < 2 {
            return Err(StudyError::data(
                path,
                format!("column '{factor}' has only one level ({}); a comparison needs at least two", levels.join(", ")),
            ));
        }
        let subject_index: HashMap<&str, usize> = subjects_all.iter().enumerate().map(|(i, s)| (s.as_str(), i)).collect();
        let level_index: HashMap<&str, usize> = levels.iter().enumerate().map(|(i, s)| (s.as_str(), i)).collect();

        // One row per participant × level (within) or per participant (between).
        let mut seen: HashMap<(usize, usize), usize> = HashMap::new();
        let mut cells = Vec::with_capacity(subject_cells.len());
        for (row, (s, l)) in subject_cells.iter().zip(&level_cells).enumerate() {
            let cell = (subject_index[s.as_str()], level_index[l.as_str()]);
            let key = match design {
                Design::Within => cell,
                Design::Between => (cell.0, 0),
            };
            if let Some(first) = seen.insert(key, file_rows[row]) {
                let row = file_rows[row];
                let what = match design {
                    Design::Within => format!("participant '{s}' at level '{l}'"),
                    Design::Between => format!("participant '{s}' (a between design has one row per participant)"),
                };
                return Err(StudyError::data(
                    path,
                    format!("{what} appears twice: rows {} and {} (lines {} and {})", first + 1, row + 1, first + 2, row + 2),
                ));
            }
            cells.push(cell);
        }

        // Listwise deletion of incomplete participants in a within design.
        let mut keep_subject = vec![true; subjects_all.len()];
        if design == Design::Within {
            let mut count = vec![0usize; subjects_all.len()];
            for &(s, _) in &cells {
                count[s] += 1;
            }
            for (s, c) in count.iter().enumerate() {
                keep_subject[s] = *c == levels.len();
            }
        }
        let mut new_index = vec![usize::MAX; subjects_all.len()];
        let mut subjects = Vec::new();
        let mut dropped_subjects = Vec::new();
        for (i, name) in subjects_all.iter().enumerate() {
            if keep_subject[i] {
                new_index[i] = subjects.len();
                subjects.push(name.clone());
            } else {
                dropped_subjects.push(name.clone());
            }
        }
        if design == Design::Within && subjects.len() < 2 {
            return Err(StudyError::data(
                path,
                format!(
                    "only {} of {} participants have a row for every level of '{factor}' ({}); a within analysis needs at least 2",
                    subjects.len(),
                    subjects_all.len(),
                    levels.join(", ")
                ),
            ));
        }
        let kept_rows: Vec<usize> = (0..cells.len()).filter(|&r| keep_subject[cells[r].0]).collect();
        let cells = kept_rows.iter().map(|&r| (new_index[cells[r].0], cells[r].1)).collect();
        let columns = metric_values
            .into_iter()
            .map(|(name, values)| (name, kept_rows.iter().map(|&r| values[r]).collect()))
            .collect();
        Ok(LongData { design, levels, subjects, dropped_subjects, columns, cells })
    }

    /// The values of column `name` over the kept rows, if it was read.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }

    /// The values of column `name` as a complete subject × level matrix,
    /// row-major (within design); empty if the column was not read.
    pub fn within_matrix(&self, name: &str) -> Vec<f64> {
        let Some(values) = self.column(name) else { return Vec::new() };
        let k = self.levels.len();
        let mut matrix = vec![f64::NAN; self.subjects.len() * k];
        for (&(s, l), &v) in self.cells.iter().zip(values) {
            matrix[s * k + l] = v;
        }
        matrix
    }

    /// The values of column `name` split by level, levels in order; empty
    /// groups if the column was not read.
    pub fn groups(&self, name: &str) -> Vec<Vec<f64>> {
        let mut groups = vec![Vec::new(); self.levels.len()];
        let values = self.column(name).unwrap_or(&[]);
        for (&(_, l), &v) in self.cells.iter().zip(values) {
            groups[l].push(v);
        }
        groups
    }
}

/// Keeps the elements of `values` whose `keep` flag is set.
fn retain_rows<T>(values: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    values.retain(|_| *flags.next().unwrap_or(&false));
}

/// Distinct values in order of first appearance.
fn first_appearance(cells: &[String]) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    cells.iter().filter(|c| seen.insert(c.as_str())).cloned().collect()
}
