//! Long-format data of a design with several factors: one row per subject ×
//! within cell (or several, averaged when asked), a column per factor, and
//! metric columns, checked against the design and laid out as the
//! factorial kernels take it ([`crate::stats::factorial`]): per subject, its
//! within cells in row-major order (the last within factor varying fastest),
//! and per subject the number of its between cell (row-major as well).
//!
//! The checks say what is wrong in the data's own terms:
//! - a between factor whose value changes within one subject names the
//!   subject, the two values and their lines;
//! - two rows for one subject × within cell name the rows and, when the
//!   rows differ in another column, that column (a factor left out, or
//!   trial-level rows to average);
//! - a subject without a row in every within cell is dropped listwise, and
//!   named with the cells it lacks ([`FactorialData::dropped`]);
//! - a factor with one level, or a between cell without subjects, is an error.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::shown::{quoted, shown};
use super::Table;
use crate::data::error::{DataError, DataResult};
use crate::stats::factorial::{Design as KernelDesign, Factor as KernelFactor};

/// How a factor varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Every subject is measured at every level.
    Within,
    /// Every subject is at one level.
    Between,
}

/// One factor as a study file or the command line declares it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// The column naming the factor's level.
    pub name: String,
    /// Within or between subjects.
    pub role: Role,
    /// The levels to analyse, in this order; every level of the column, in
    /// order of first appearance, when absent.
    #[serde(default)]
    pub levels: Option<Vec<String>>,
}

/// What to do with several rows of one subject in one within cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// They are an error (the default: a factor may be missing).
    None,
    /// Their mean is the cell's value (afex's `fun_aggregate = mean`).
    Mean,
}

/// A factor with the levels found for it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FactorLevels {
    /// The factor's column.
    pub name: String,
    /// Within or between.
    pub role: Role,
    /// Its levels, in analysis order.
    pub levels: Vec<String>,
}

/// A subject left out because it lacks a row in some within cells.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dropped {
    /// The subject.
    pub subject: String,
    /// The within cells it has no row in, each as `level × level`.
    pub missing: Vec<String>,
}

/// Factorial long-format data checked against its design.
#[derive(Debug, Clone)]
pub struct FactorialData {
    /// The within factors, then the between factors, each with its levels.
    pub factors: Vec<FactorLevels>,
    /// The subjects kept, in order of first appearance.
    pub subjects: Vec<String>,
    /// The subjects dropped listwise.
    pub dropped: Vec<Dropped>,
    /// Per metric, its values: subject-major, within cells row-major.
    pub metrics: Vec<(String, Vec<f64>)>,
    /// Per kept subject, the number of its between cell.
    pub groups: Vec<usize>,
    /// How many within cells were the mean of several rows.
    pub aggregated_cells: usize,
}

impl FactorialData {
    /// Reads `subject`, the `factors` and the `metrics` columns of `table`
    /// and checks them against the design (see the module documentation).
    /// Rows at levels not listed in a factor's `levels` are left out.
    pub fn from_table(
        table: &Table,
        subject: &str,
        factors: &[FactorSpec],
        metrics: &[String],
        aggregate: Aggregate,
    ) -> DataResult<FactorialData> {
        let path = table.source();
        if factors.is_empty() {
            return Err(DataError::Invalid("a factorial design needs at least one factor".into()));
        }
        for (i, f) in factors.iter().enumerate() {
            if f.name == subject {
                return Err(DataError::Invalid(format!("column '{subject}' cannot be both the subject and a factor")));
            }
            if factors[..i].iter().any(|g| g.name == f.name) {
                return Err(DataError::Invalid(format!("factor '{}' is named twice", f.name)));
            }
        }
        // Within factors first, as the kernels number cells.
        let ordered: Vec<&FactorSpec> = factors
            .iter()
            .filter(|f| f.role == Role::Within)
            .chain(factors.iter().filter(|f| f.role == Role::Between))
            .collect();
        let (subject_names, subject_codes) = table.coded_column(subject)?;
        let mut levels_of = Vec::with_capacity(ordered.len());
        let mut slot_of = Vec::with_capacity(ordered.len());
        let mut codes_of = Vec::with_capacity(ordered.len());
        let mut names_of = Vec::with_capacity(ordered.len());
        for f in &ordered {
            let (names, codes) = table.coded_column(&f.name)?;
            let (levels, slots) = analysed_levels(path, f, &names)?;
            names_of.push(names);
            if levels.len() < 2 {
                return Err(DataError::data(
                    path,
                    format!(
                        "factor '{}' has only one level ({}); a factor needs at least two",
                        f.name,
                        levels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", ")
                    ),
                ));
            }
            levels_of.push(levels);
            slot_of.push(slots);
            codes_of.push(codes);
        }
        let n_within = ordered.iter().filter(|f| f.role == Role::Within).count();
        let within_sizes: Vec<usize> = levels_of[..n_within].iter().map(Vec::len).collect();
        let between_sizes: Vec<usize> = levels_of[n_within..].iter().map(Vec::len).collect();
        let w: usize = within_sizes.iter().product();
        let g: usize = between_sizes.iter().product();
        let metric_values =
            metrics.iter().map(|m| Ok((m.clone(), table.numeric_column(m)?))).collect::<DataResult<Vec<_>>>()?;

        // Per analysed row: subject (renumbered by first appearance), within
        // cell, between cell.
        let mut subject_slot: Vec<Option<usize>> = vec![None; subject_names.len()];
        let mut subjects_all: Vec<usize> = Vec::new();
        let mut group_of: Vec<(usize, usize)> = Vec::new(); // (between cell, first row)
        let mut rows_in_cell: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
        'rows: for (row, &s) in subject_codes.iter().enumerate() {
            let mut level = Vec::with_capacity(ordered.len());
            for (k, codes) in codes_of.iter().enumerate() {
                match slot_of[k][codes[row] as usize] {
                    Some(l) => level.push(l),
                    None => continue 'rows,
                }
            }
            let within = row_major(&level[..n_within], &within_sizes);
            let between = row_major(&level[n_within..], &between_sizes);
            let subj = *subject_slot[s as usize].get_or_insert_with(|| {
                subjects_all.push(s as usize);
                group_of.push((between, row));
                subjects_all.len() - 1
            });
            let (group, first) = group_of[subj];
            if group != between {
                let k = (n_within..ordered.len()).find(|&k| codes_of[k][row] != codes_of[k][first]).unwrap_or(n_within);
                let f = &ordered[k].name;
                let names = &names_of[k];
                return Err(DataError::data(
                    path,
                    format!(
                        "between factor '{f}' changes within subject {}: {} on line {} but {} on line {}; \
                         a factor that varies within subjects is a within factor",
                        quoted(&subject_names[s as usize]),
                        quoted(&names[codes_of[k][first] as usize]),
                        table.line(first),
                        quoted(&names[codes_of[k][row] as usize]),
                        table.line(row)
                    ),
                ));
            }
            rows_in_cell.entry((subj, within)).or_default().push(row);
        }
        if subjects_all.is_empty() {
            return Err(DataError::data(path, "no row is at the levels to analyse"));
        }

        // Several rows in one subject × within cell.
        let mut aggregated_cells = 0;
        let mut first_repeat: Option<(usize, usize)> = None;
        for rows in rows_in_cell.values() {
            if rows.len() > 1 {
                aggregated_cells += 1;
                let pair = (rows[0], rows[1]);
                if first_repeat.is_none_or(|p| pair.1 < p.1) {
                    first_repeat = Some(pair);
                }
            }
        }
        if let (Aggregate::None, Some((a, b))) = (aggregate, first_repeat) {
            let subj = &subject_names[subject_codes[a] as usize];
            let cell: Vec<String> = (0..n_within)
                .map(|k| format!("{} = {}", ordered[k].name, quoted(&names_of[k][codes_of[k][a] as usize])))
                .collect();
            let cell = if cell.is_empty() { String::new() } else { format!(" at {}", cell.join(", ")) };
            let hint = match differing_column(table, a, b, subject, factors, metrics)? {
                Some(col) => format!(
                    "; they differ in column '{col}': add it as a factor, or average the rows per cell (aggregate by mean)"
                ),
                None => "; average the rows per cell (aggregate by mean) if they are repeated trials".into(),
            };
            return Err(DataError::data(
                path,
                format!(
                    "subject {}{cell} has more than one row: lines {} and {}{hint}",
                    quoted(subj),
                    table.line(a),
                    table.line(b)
                ),
            ));
        }

        // Listwise deletion of subjects lacking a within cell.
        let mut subjects = Vec::new();
        let mut dropped = Vec::new();
        let mut kept = Vec::new();
        for (i, &code) in subjects_all.iter().enumerate() {
            let missing: Vec<usize> = (0..w).filter(|c| !rows_in_cell.contains_key(&(i, *c))).collect();
            if missing.is_empty() {
                kept.push(i);
                subjects.push(subject_names[code].clone());
            } else {
                let missing = missing.iter().map(|&c| cell_name(c, &levels_of[..n_within])).collect();
                dropped.push(Dropped { subject: subject_names[code].clone(), missing });
            }
        }
        let groups: Vec<usize> = kept.iter().map(|&i| group_of[i].0).collect();
        let mut count = vec![0usize; g];
        for &grp in &groups {
            count[grp] += 1;
        }
        if let Some(empty) = count.iter().position(|&c| c == 0) {
            return Err(DataError::data(
                path,
                format!(
                    "no complete subject in between cell {}{}",
                    cell_name(empty, &levels_of[n_within..]),
                    if dropped.is_empty() {
                        String::new()
                    } else {
                        format!(" ({} dropped as incomplete)", dropped.len())
                    }
                ),
            ));
        }
        if subjects.len() <= g {
            return Err(DataError::data(
                path,
                format!(
                    "{} complete subjects in {g} between cells; the analysis needs more subjects than cells",
                    subjects.len()
                ),
            ));
        }

        let metrics = metric_values
            .into_iter()
            .map(|(name, column)| {
                let mut values = Vec::with_capacity(kept.len() * w);
                for &i in &kept {
                    for c in 0..w {
                        let rows = &rows_in_cell[&(i, c)];
                        let sum: f64 = rows.iter().map(|&r| column[r]).sum();
                        values.push(if rows.len() == 1 { sum } else { sum / rows.len() as f64 });
                    }
                }
                (name, values)
            })
            .collect();
        let factors = ordered
            .iter()
            .zip(levels_of)
            .map(|(f, levels)| FactorLevels { name: f.name.clone(), role: f.role, levels })
            .collect();
        Ok(FactorialData { factors, subjects, dropped, metrics, groups, aggregated_cells })
    }

    /// The design as the factorial kernels take it.
    pub fn design(&self) -> KernelDesign {
        let of = |role| {
            self.factors
                .iter()
                .filter(|f| f.role == role)
                .map(|f| KernelFactor::new(f.name.clone(), f.levels.len()))
                .collect()
        };
        KernelDesign::new(of(Role::Within), of(Role::Between))
    }

    /// The values of metric `name`, if it was read.
    pub fn values(&self, name: &str) -> Option<&[f64]> {
        self.metrics.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_slice())
    }
}

/// The levels of factor `f` to analyse and, per distinct value of its
/// column, its position among them (`None`: left out).
fn analysed_levels(
    path: &std::path::Path,
    f: &FactorSpec,
    names: &[String],
) -> DataResult<(Vec<String>, Vec<Option<usize>>)> {
    match &f.levels {
        None => Ok((names.to_vec(), (0..names.len()).map(Some).collect())),
        Some(wanted) => {
            for (i, l) in wanted.iter().enumerate() {
                if wanted[..i].contains(l) {
                    return Err(DataError::Invalid(format!(
                        "level {} of factor '{}' is listed twice",
                        quoted(l),
                        f.name
                    )));
                }
                if !names.contains(l) {
                    return Err(DataError::data(
                        path,
                        format!(
                            "column '{}' has no rows at level {}; its levels are {}",
                            f.name,
                            quoted(l),
                            names.iter().map(|n| shown(n)).collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
            }
            Ok((wanted.clone(), names.iter().map(|n| wanted.iter().position(|w| w == n)).collect()))
        }
    }
}

/// The row-major number of the cell at `levels` of factors with `sizes`.
fn row_major(levels: &[usize], sizes: &[usize]) -> usize {
    levels.iter().zip(sizes).fold(0, |acc, (&l, &size)| acc * size + l)
}

/// The cell numbered `cell` (row-major) of factors with these levels, as
/// `level × level` (`—` for no factors).
fn cell_name(mut cell: usize, levels: &[Vec<String>]) -> String {
    if levels.is_empty() {
        return "—".into();
    }
    let mut parts = vec![String::new(); levels.len()];
    for (k, l) in levels.iter().enumerate().rev() {
        parts[k] = shown(&l[cell % l.len()]).to_string();
        cell /= l.len();
    }
    parts.join(" × ")
}

/// The first column (other than the subject, the factors and the metrics)
/// in which rows `a` and `b` differ.
fn differing_column(
    table: &Table,
    a: usize,
    b: usize,
    subject: &str,
    factors: &[FactorSpec],
    metrics: &[String],
) -> DataResult<Option<String>> {
    for name in table.column_names() {
        if name == subject || factors.iter().any(|f| f.name == name) || metrics.contains(&name) {
            continue;
        }
        let mut cells = Vec::with_capacity(2);
        let mut row = 0;
        table.visit_text(&name, |cell| {
            if row == a || row == b {
                cells.push(cell.map(str::to_string));
            }
            row += 1;
        })?;
        if cells.len() == 2 && cells[0] != cells[1] {
            return Ok(Some(name));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::*;

    fn table(columns: Vec<Column>) -> Table {
        Table::from_frame("t.csv", DataFrame::new_infer_height(columns).unwrap())
    }

    fn spec(name: &str, role: Role) -> FactorSpec {
        FactorSpec { name: name.into(), role, levels: None }
    }

    /// Two subjects per group, groups g1/g2, within a × b (2 × 2), y = row number.
    fn mixed_rows() -> Table {
        let mut s = Vec::new();
        let mut grp = Vec::new();
        let mut a = Vec::new();
        let mut b = Vec::new();
        let mut y = Vec::new();
        for subj in 0..4 {
            for ai in ["a1", "a2"] {
                for bi in ["b1", "b2"] {
                    s.push(format!("s{subj}"));
                    grp.push(if subj < 2 { "g1" } else { "g2" });
                    a.push(ai);
                    b.push(bi);
                    y.push(y.len() as f64);
                }
            }
        }
        table(vec![
            Column::new("subject".into(), s),
            Column::new("group".into(), grp),
            Column::new("a".into(), a),
            Column::new("b".into(), b),
            Column::new("y".into(), y),
        ])
    }

    #[test]
    fn a_mixed_design_is_laid_out_subject_major_with_the_last_within_factor_fastest() {
        let t = mixed_rows();
        let factors = [spec("group", Role::Between), spec("a", Role::Within), spec("b", Role::Within)];
        let d = FactorialData::from_table(&t, "subject", &factors, &["y".into()], Aggregate::None).unwrap();
        assert_eq!(d.factors.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(), ["a", "b", "group"]);
        assert_eq!(d.subjects, ["s0", "s1", "s2", "s3"]);
        assert_eq!(d.groups, [0, 0, 1, 1]);
        assert_eq!(d.values("y").unwrap(), (0..16).map(f64::from).collect::<Vec<_>>().as_slice());
        let design = d.design();
        assert_eq!(design.within_cells(), 4);
        assert_eq!(design.between_cells(), 2);
    }

    #[test]
    fn an_incomplete_subject_is_dropped_and_named_with_its_missing_cells() {
        let mut t = mixed_rows();
        let keep = BooleanChunked::from_iter((0..16).map(|i| i != 5));
        t = Table::from_frame("t.csv", t.frame().filter(&keep).unwrap());
        let factors = [spec("group", Role::Between), spec("a", Role::Within), spec("b", Role::Within)];
        let d = FactorialData::from_table(&t, "subject", &factors, &["y".into()], Aggregate::None).unwrap();
        assert_eq!(d.dropped, [Dropped { subject: "s1".into(), missing: vec!["a1 × b2".into()] }]);
        assert_eq!(d.subjects, ["s0", "s2", "s3"]);
        assert_eq!(d.groups, [0, 1, 1]);
        assert_eq!(&d.values("y").unwrap()[4..8], [8.0, 9.0, 10.0, 11.0]);
        // Dropping s0 as well leaves g1 without a complete subject.
        let keep = BooleanChunked::from_iter((0..15).map(|i| i != 0));
        let t = Table::from_frame("t.csv", t.frame().filter(&keep).unwrap());
        let err =
            FactorialData::from_table(&t, "subject", &factors, &["y".into()], Aggregate::None).unwrap_err().to_string();
        assert!(err.contains("no complete subject in between cell g1 (2 dropped as incomplete)"), "{err}");
    }

    #[test]
    fn a_between_factor_that_changes_within_a_subject_is_named() {
        let t = table(vec![
            Column::new("subject".into(), ["s1", "s1", "s2", "s2"]),
            Column::new("group".into(), ["g1", "g2", "g1", "g1"]),
            Column::new("y".into(), [1.0, 2.0, 3.0, 4.0]),
        ]);
        let err =
            FactorialData::from_table(&t, "subject", &[spec("group", Role::Between)], &["y".into()], Aggregate::None)
                .unwrap_err()
                .to_string();
        assert!(err.contains("between factor 'group' changes within subject 's1'"), "{err}");
        assert!(err.contains("within factor"), "{err}");
    }

    #[test]
    fn repeated_rows_name_the_column_they_differ_in_or_are_averaged() {
        let t = table(vec![
            Column::new("subject".into(), ["s1", "s1", "s1", "s2", "s2", "s2"]),
            Column::new("a".into(), ["x", "x", "y", "x", "y", "y"]),
            Column::new("trial".into(), [1i64, 2, 1, 1, 1, 2]),
            Column::new("y".into(), [1.0, 3.0, 5.0, 2.0, 4.0, 8.0]),
        ]);
        let factors = [spec("a", Role::Within)];
        let err =
            FactorialData::from_table(&t, "subject", &factors, &["y".into()], Aggregate::None).unwrap_err().to_string();
        assert!(err.contains("subject 's1' at a = 'x' has more than one row"), "{err}");
        assert!(err.contains("differ in column 'trial'"), "{err}");
        let d = FactorialData::from_table(&t, "subject", &factors, &["y".into()], Aggregate::Mean).unwrap();
        assert_eq!(d.values("y").unwrap(), [2.0, 5.0, 2.0, 6.0]);
        assert_eq!(d.aggregated_cells, 2);
    }

    #[test]
    fn a_factor_with_one_level_and_an_empty_group_are_errors() {
        let t = table(vec![
            Column::new("subject".into(), ["s1", "s2", "s3"]),
            Column::new("group".into(), ["g1", "g1", "g1"]),
            Column::new("y".into(), [1.0, 2.0, 3.0]),
        ]);
        let err =
            FactorialData::from_table(&t, "subject", &[spec("group", Role::Between)], &["y".into()], Aggregate::None)
                .unwrap_err()
                .to_string();
        assert!(err.contains("factor 'group' has only one level"), "{err}");
    }
}
