//! Long-format study data: one row per participant × level, a column naming
//! the participant, one naming the level of the factor, and metric columns.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::shown::{quoted, shown};
use super::Table;
use crate::data::error::{DataError, DataResult};

/// How the factor varies: within participants (each one sees every level) or
/// between them (each one sees one level).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
    ) -> DataResult<LongData> {
        let path = table.source();
        let (subject_names, subject_codes) = table.coded_column(subject)?;
        let (level_names, level_codes) = table.coded_column(factor)?;
        let mut metric_values =
            columns.iter().map(|m| Ok((m.clone(), table.numeric_column(m)?))).collect::<DataResult<Vec<_>>>()?;

        // Position of every level of the file in the analysis (None: left out).
        let (levels, level_slot): (Vec<String>, Vec<Option<usize>>) = match only_levels {
            Some(wanted) => {
                for (i, l) in wanted.iter().enumerate() {
                    if wanted[..i].contains(l) {
                        return Err(DataError::Invalid(format!(
                            "level {} is listed twice in the levels to analyse",
                            quoted(l)
                        )));
                    }
                    if !level_names.contains(l) {
                        return Err(DataError::data(
                            path,
                            format!("column '{factor}' has no rows at level {}", quoted(l)),
                        ));
                    }
                }
                let slots = level_names.iter().map(|name| wanted.iter().position(|w| w == name)).collect();
                (wanted.to_vec(), slots)
            }
            None => (level_names.clone(), (0..level_names.len()).map(Some).collect()),
        };
        if levels.len() < 2 {
            return Err(DataError::data(
                path,
                format!(
                    "column '{factor}' has only one level ({}); a comparison needs at least two",
                    levels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", ")
                ),
            ));
        }

        // Rows at analysed levels, with participants renumbered in order of
        // first appearance among them. Every index below is a code of
        // `coded_column` (below the number of names it returned) or a
        // position built from them, so indexing cannot go out of range.
        let mut subject_slot: Vec<Option<usize>> = vec![None; subject_names.len()];
        let mut subjects_all: Vec<usize> = Vec::new();
        let mut file_rows: Vec<usize> = Vec::new();
        let mut cells: Vec<(usize, usize)> = Vec::with_capacity(subject_codes.len());
        for (row, (&s, &l)) in subject_codes.iter().zip(&level_codes).enumerate() {
            let Some(level) = level_slot[l as usize] else { continue };
            let slot = &mut subject_slot[s as usize];
            let subj = *slot.get_or_insert_with(|| {
                subjects_all.push(s as usize);
                subjects_all.len() - 1
            });
            cells.push((subj, level));
            file_rows.push(row);
        }

        // One row per participant × level (within) or per participant (between).
        let width = match design {
            Design::Within => levels.len(),
            Design::Between => 1,
        };
        let mut seen = SeenCells::new(subjects_all.len(), width, cells.len());
        for (k, &(s, l)) in cells.iter().enumerate() {
            let key = match design {
                Design::Within => s * width + l,
                Design::Between => s,
            };
            if let Some(first) = seen.insert(key, file_rows[k]) {
                let row = file_rows[k];
                let name = &subject_names[subjects_all[s]];
                let what = match design {
                    Design::Within => format!("participant {} at level {}", quoted(name), quoted(&levels[l])),
                    Design::Between => {
                        format!("participant {} (a between design has one row per participant)", quoted(name))
                    }
                };
                return Err(DataError::data(
                    path,
                    format!(
                        "{what} appears twice: rows {} and {} (lines {} and {})",
                        first + 1,
                        row + 1,
                        table.line(first),
                        table.line(row)
                    ),
                ));
            }
        }
        drop(seen);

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
        for (i, &code) in subjects_all.iter().enumerate() {
            let name = subject_names[code].clone();
            if keep_subject[i] {
                new_index[i] = subjects.len();
                subjects.push(name);
            } else {
                dropped_subjects.push(name);
            }
        }
        if design == Design::Within && subjects.len() < 2 {
            return Err(DataError::data(
                path,
                format!(
                    "only {} of {} participants have a row for every level of '{factor}' ({}); a within analysis needs at least 2",
                    subjects.len(),
                    subjects_all.len(),
                    levels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", ")
                ),
            ));
        }

        // The values of the kept rows; a column is moved, not copied, when
        // every row of the file is kept.
        let all_rows_kept = dropped_subjects.is_empty() && file_rows.len() == subject_codes.len();
        let columns = if all_rows_kept {
            metric_values
        } else {
            let kept: Vec<usize> =
                (0..cells.len()).filter(|&k| keep_subject[cells[k].0]).map(|k| file_rows[k]).collect();
            for (_, values) in &mut metric_values {
                *values = kept.iter().map(|&r| values[r]).collect();
            }
            metric_values
        };
        let cells = cells.into_iter().filter(|&(s, _)| keep_subject[s]).map(|(s, l)| (new_index[s], l)).collect();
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

/// The file row of every participant × level cell seen so far: a dense table
/// when the number of cells is small next to the number of rows, a hash map
/// otherwise (many participants and many levels, each seen rarely).
enum SeenCells {
    Dense(Vec<usize>),
    Sparse(HashMap<usize, usize>),
}

impl SeenCells {
    fn new(subjects: usize, width: usize, rows: usize) -> SeenCells {
        match subjects.checked_mul(width) {
            Some(cells) if cells <= rows.saturating_mul(4).max(1 << 16) => SeenCells::Dense(vec![usize::MAX; cells]),
            _ => SeenCells::Sparse(HashMap::with_capacity(rows)),
        }
    }

    /// Records `row` for `key`; returns the row recorded before, if any.
    fn insert(&mut self, key: usize, row: usize) -> Option<usize> {
        match self {
            SeenCells::Dense(rows) => match rows.get_mut(key) {
                Some(slot) if *slot == usize::MAX => {
                    *slot = row;
                    None
                }
                Some(slot) => Some(*slot),
                // Keys are below subjects × width by construction.
                None => None,
            },
            SeenCells::Sparse(map) => match map.entry(key) {
                std::collections::hash_map::Entry::Occupied(e) => Some(*e.get()),
                std::collections::hash_map::Entry::Vacant(e) => {
                    e.insert(row);
                    None
                }
            },
        }
    }
}
