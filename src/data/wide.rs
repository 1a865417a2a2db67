//! Wide repeated-measures files: one row per participant, one column per
//! level of the within factor (as pingouin's `rm_anova_wide` data or a
//! spreadsheet export), melted into the long format the analysis reads
//! (R's `tidyr::pivot_longer`, pandas' `melt`): per participant, one row
//! per listed column, the column's name as the level and its cell as the
//! value. A missing cell stays missing, so the listwise deletion of the
//! analysis names it.

use polars::prelude::{Column, DataFrame};

use super::shown::quoted;
use super::Table;
use crate::data::error::{DataError, DataResult};

/// What to melt: the participant column, the level columns (in level
/// order), and the names of the new factor and value columns.
#[derive(Debug, Clone)]
pub struct Wide<'a> {
    /// Column naming the participant (kept).
    pub subject: &'a str,
    /// The columns that are the levels, in this order.
    pub levels: &'a [String],
    /// Name of the factor column to create.
    pub factor: &'a str,
    /// Name of the value column to create.
    pub value: &'a str,
}

/// The long table of the wide `table`: columns `subject`, `factor` and
/// `value`, one row per participant × level, participants in file order.
/// Errors name the column: a level column listed twice or absent, fewer
/// than two level columns, a new column name that is already taken.
pub fn melt(table: &Table, wide: &Wide) -> DataResult<Table> {
    let path = table.source();
    if wide.levels.len() < 2 {
        return Err(DataError::Invalid(format!(
            "--wide lists {} column(s); a within factor needs at least two (the columns that are its levels)",
            wide.levels.len()
        )));
    }
    for (i, l) in wide.levels.iter().enumerate() {
        if wide.levels[..i].contains(l) {
            return Err(DataError::Invalid(format!("--wide lists column {} twice", quoted(l))));
        }
    }
    for name in [wide.factor, wide.value] {
        if name == wide.subject || wide.levels.iter().any(|l| l == name) {
            return Err(DataError::Invalid(format!(
                "the melted wide file would have column {} twice: name the factor (--factor) and the value \
                 (--metrics) differently from the participant and level columns",
                quoted(name)
            )));
        }
    }
    if wide.factor == wide.value {
        return Err(DataError::Invalid(format!(
            "--factor and --metrics both name {}; the melted file needs two columns",
            quoted(wide.factor)
        )));
    }
    let subjects = table.optional_text_column(wide.subject)?;
    let values = wide.levels.iter().map(|l| table.optional_text_column(l)).collect::<DataResult<Vec<_>>>()?;
    let (n, k) = (subjects.len(), wide.levels.len());
    let mut subject_cells = Vec::with_capacity(n * k);
    let mut level_cells = Vec::with_capacity(n * k);
    let mut value_cells = Vec::with_capacity(n * k);
    let mut lines = Vec::with_capacity(n * k);
    for (row, subject) in subjects.iter().enumerate() {
        for (level, column) in wide.levels.iter().zip(&values) {
            subject_cells.push(subject.clone());
            level_cells.push(Some(level.clone()));
            value_cells.push(column[row].clone());
            lines.push(table.line(row));
        }
    }
    let columns = vec![
        Column::new(wide.subject.into(), subject_cells),
        Column::new(wide.factor.into(), level_cells),
        Column::new(wide.value.into(), value_cells),
    ];
    let frame =
        DataFrame::new(n * k, columns).map_err(|e| DataError::data(path, format!("melting the wide file: {e}")))?;
    Ok(table.relined(frame, lines))
}
