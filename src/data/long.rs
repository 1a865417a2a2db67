//! Long-format study data: one row per participant × level, a column naming
//! the participant, one naming the level of the factor, and metric columns.
//!
//! One builder checks it against the design, with one set of error
//! messages, whatever the source: a table read from CSV or simulated
//! ([`LongData::from_table`]) or a simulator's row structs read field by
//! field ([`RowReader`], the power sweep's and `check --seeds`' cohorts).

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::flat_rows::{scalar, visit_fields, FieldVisitor, RowError, Scalar};
use super::missing::{LongRead, Missing, SkippedRow};
use super::shown::{quoted, shown};
use super::Table;
use crate::data::error::{DataError, DataResult};

/// How the factor varies: within participants (each one sees every level) or
/// between them (each one sees one level).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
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
        let read = LongData::from_table_with(table, design, subject, factor, columns, only_levels, Missing::Fail)?;
        Ok(read.data)
    }

    /// [`LongData::from_table`] with missing cells handled by `missing`:
    /// with [`Missing::Fail`] an empty or missing cell (`NA`, …) is an error
    /// naming its row and line; otherwise a missing metric value is kept as
    /// NaN (each analysis then leaves out what it cannot use,
    /// [`LongData::complete`]) and a row without a participant or a level
    /// is left out, listed in [`LongRead::skipped_rows`].
    pub fn from_table_with(
        table: &Table,
        design: Design,
        subject: &str,
        factor: &str,
        columns: &[String],
        only_levels: Option<&[String]>,
        missing: Missing,
    ) -> DataResult<LongRead> {
        let path = table.source();
        let strict = missing == Missing::Fail;
        let coded = |name: &str| -> DataResult<(Vec<String>, Vec<Option<u32>>)> {
            if strict {
                let (names, codes) = table.coded_column(name)?;
                Ok((names, codes.into_iter().map(Some).collect()))
            } else {
                table.optional_coded_column(name)
            }
        };
        let (subject_names, subject_codes) = coded(subject)?;
        let (level_names, level_codes) = coded(factor)?;
        let metric_values = columns
            .iter()
            .map(|m| {
                let values = if strict {
                    table.numeric_column(m)?
                } else {
                    table.optional_numeric_column(m)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect()
                };
                Ok((m.clone(), values))
            })
            .collect::<DataResult<Vec<_>>>()?;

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
                            format!(
                                "column '{factor}' has no rows at level {}{}",
                                quoted(l),
                                super::hints::other_levels(l, &level_names)
                            ),
                        ));
                    }
                }
                let slots = level_names.iter().map(|name| wanted.iter().position(|w| w == name)).collect();
                (wanted.to_vec(), slots)
            }
            None => (level_names.clone(), (0..level_names.len()).map(Some).collect()),
        };
        if levels.len() < 2 {
            return Err(DataError::data(path, one_level(factor, &levels)));
        }

        // Rows at analysed levels, with participants renumbered in order of
        // first appearance among them. Every index below is a code of
        // `coded_column` (below the number of names it returned) or a
        // position built from them, so indexing cannot go out of range.
        let mut subject_slot: Vec<Option<usize>> = vec![None; subject_names.len()];
        let mut subjects: Vec<String> = Vec::new();
        let mut rows: Vec<usize> = Vec::new();
        let mut cells: Vec<(usize, usize)> = Vec::with_capacity(subject_codes.len());
        let mut skipped_rows = Vec::new();
        for (row, (&s, &l)) in subject_codes.iter().zip(&level_codes).enumerate() {
            let (Some(s), Some(l)) = (s, l) else {
                skipped_rows.push(SkippedRow {
                    row,
                    line: table.line(row),
                    column: if s.is_none() { subject.to_string() } else { factor.to_string() },
                });
                continue;
            };
            let Some(level) = level_slot[l as usize] else { continue };
            let slot = &mut subject_slot[s as usize];
            let subj = *slot.get_or_insert_with(|| {
                subjects.push(subject_names[s as usize].clone());
                subjects.len() - 1
            });
            cells.push((subj, level));
            rows.push(row);
        }
        let source_rows = subject_codes.len();
        drop((subject_codes, level_codes, subject_slot));
        let lines = |first: usize, second: usize| {
            format!(
                " (lines {} and {}){}",
                table.line(first),
                table.line(second),
                super::hints::differing(table, first, second)
            )
        };
        let data = assemble(
            Analysed { design, factor, levels, subjects, cells, rows, source_rows, columns: metric_values },
            &|message| DataError::data(path, message),
            &lines,
        )?;
        Ok(LongRead { data, skipped_rows })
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

/// The analysed rows of a source (a table or a simulator's rows) before
/// the design's checks: per analysed row its participant and level, and
/// every numeric column indexed by the row's number in the source.
struct Analysed<'a> {
    design: Design,
    factor: &'a str,
    levels: Vec<String>,
    /// Participants in order of first appearance among the analysed rows.
    subjects: Vec<String>,
    /// Per analysed row: (participant index, level index).
    cells: Vec<(usize, usize)>,
    /// Per analysed row: its row number in the source (0-based).
    rows: Vec<usize>,
    /// Rows in the source, analysed or not.
    source_rows: usize,
    /// Name and values of each numeric column, one value per source row.
    columns: Vec<(String, Vec<f64>)>,
}

/// The one set of design checks and errors of long-format data, whatever
/// its source: a participant × level pair (within) or a participant
/// (between) occurs once; in a within design participants without a row
/// for every level are dropped listwise and at least two must remain.
/// `error` names the source; `lines(a, b)` adds where rows a and b are in
/// it (e.g. " (lines 2 and 4)" of a CSV file), or nothing.
fn assemble(
    a: Analysed,
    error: &dyn Fn(String) -> DataError,
    lines: &dyn Fn(usize, usize) -> String,
) -> DataResult<LongData> {
    let Analysed { design, factor, levels, subjects: subjects_all, cells, rows, source_rows, columns } = a;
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
        if let Some(first) = seen.insert(key, rows[k]) {
            let row = rows[k];
            let name = &subjects_all[s];
            let what = match design {
                Design::Within => format!("participant {} at level {}", quoted(name), quoted(&levels[l])),
                Design::Between => {
                    format!("participant {} (a between design has one row per participant)", quoted(name))
                }
            };
            let hint = match design {
                Design::Between => super::hints::looks_within(&cells, subjects_all.len(), levels.len()),
                Design::Within => String::new(),
            };
            return Err(error(format!(
                "{what} appears twice: rows {} and {}{}{hint}",
                first + 1,
                row + 1,
                lines(first, row)
            )));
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
    let all_subjects = subjects_all.len();
    let mut new_index = vec![usize::MAX; all_subjects];
    let mut subjects = Vec::new();
    let mut dropped_subjects = Vec::new();
    for (i, name) in subjects_all.into_iter().enumerate() {
        if keep_subject[i] {
            new_index[i] = subjects.len();
            subjects.push(name);
        } else {
            dropped_subjects.push(name);
        }
    }
    if design == Design::Within && subjects.len() < 2 {
        return Err(error(format!(
            "only {} of {all_subjects} participants have a row for every level of '{factor}' ({}); a within analysis needs at least 2{}",
            subjects.len(),
            levels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", "),
            super::hints::looks_between(&cells, all_subjects)
        )));
    }
    if design == Design::Between {
        if let Some(message) = super::hints::one_row_per_level(&cells, factor, levels.len()) {
            return Err(error(message));
        }
    }

    // The values of the kept rows; a column is moved, not copied, when
    // every row of the source is kept.
    let all_rows_kept = dropped_subjects.is_empty() && rows.len() == source_rows;
    let mut columns = columns;
    if !all_rows_kept {
        let kept: Vec<usize> = (0..cells.len()).filter(|&k| keep_subject[cells[k].0]).map(|k| rows[k]).collect();
        for (_, values) in &mut columns {
            *values = kept.iter().map(|&r| values[r]).collect();
        }
    }
    let cells = cells.into_iter().filter(|&(s, _)| keep_subject[s]).map(|(s, l)| (new_index[s], l)).collect();
    Ok(LongData { design, levels, subjects, dropped_subjects, columns, cells })
}

/// The error of a level list with fewer than two levels.
fn one_level(factor: &str, levels: &[String]) -> String {
    format!(
        "column '{factor}' has only one level ({}); a comparison needs at least two",
        levels.iter().map(|l| shown(l)).collect::<Vec<_>>().join(", ")
    )
}

// ---------------------------------------------------------------------------
// Long-format data straight from a simulator's row structs
//
// Without a polars frame: the named fields of every row are read through
// `serde` (the same `Serialize` derive that builds the tidy tables), and
// checked by the same builder as a table ([`assemble`]). Field values map
// as the table path maps columns: integers and floats become `f64` metric
// values; any scalar (integer, float, bool, string) can serve as the
// subject or factor column and is compared as text (an integer participant
// `3` is the subject `"3"`, as in the CSV). A metric field that is not a
// number is an error, as `Table::numeric_column` makes it one.

/// Which fields of a row struct to read, and where each one goes.
#[derive(Debug, Clone)]
pub struct RowSpec {
    /// Field naming the participant.
    pub subject: String,
    /// Field naming the level of the factor.
    pub factor: String,
    /// Numeric fields, in the order [`LongData::columns`] will hold them.
    pub columns: Vec<String>,
    /// Levels kept, in this order (rows at other levels are left out).
    pub levels: Vec<String>,
    /// Within or between participants.
    pub design: Design,
}

/// Where a field of the row goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Skip,
    Subject,
    Factor,
    Column(usize),
}

/// Reads [`RowSpec`] fields from rows of one struct type. The field layout
/// is learnt from the first row and reused, so reading a row costs one
/// `serialize` call and no name comparisons.
#[derive(Debug, Clone)]
pub struct RowReader {
    spec: RowSpec,
    /// The slot of each field position, learnt from the first row.
    slots: Vec<Slot>,
    /// Per wanted name: whether a field of that name exists.
    found: Vec<bool>,
    what: String,
}

impl RowReader {
    /// A reader for `spec`; `what` names the rows in error messages (e.g.
    /// `"simulated table 'runs'"`).
    pub fn new(spec: RowSpec, what: impl Into<String>) -> RowReader {
        RowReader { spec, slots: Vec::new(), found: Vec::new(), what: what.into() }
    }

    /// The specification read.
    pub fn spec(&self) -> &RowSpec {
        &self.spec
    }

    /// Builds the long-format data of `rows`: rows at levels outside
    /// `spec.levels` are left out; participants are ordered by first
    /// appearance; then the checks and errors of [`LongData::from_table`]
    /// (the one builder behind both, [`assemble`]). The error is a
    /// [`DataError`], converted into the caller's error type.
    pub fn long_data<T: Serialize, E: From<DataError>>(&mut self, rows: &[T]) -> Result<LongData, E> {
        self.build(rows).map_err(E::from)
    }

    fn build<T: Serialize>(&mut self, rows: &[T]) -> DataResult<LongData> {
        let k = self.spec.levels.len();
        if k < 2 {
            return Err(self.error(one_level(&self.spec.factor, &self.spec.levels)));
        }
        let width = self.spec.columns.len();
        let mut subjects: Vec<String> = Vec::new();
        let mut subject_index: HashMap<String, usize> = HashMap::new();
        let mut cells: Vec<(usize, usize)> = Vec::with_capacity(rows.len());
        let mut analysed: Vec<usize> = Vec::with_capacity(rows.len());
        let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); width];
        let mut level_seen = vec![false; k];
        let mut scratch = RowValues::new(width);

        for (row_number, row) in rows.iter().enumerate() {
            self.read(row, &mut scratch)?;
            let Some(l) = self.spec.levels.iter().position(|x| *x == scratch.factor) else {
                // a row outside the analysis keeps its place in the columns
                values.iter_mut().for_each(|column| column.push(f64::NAN));
                continue;
            };
            level_seen[l] = true;
            let s = match subject_index.get(scratch.subject.as_str()) {
                Some(&s) => s,
                None => {
                    subjects.push(scratch.subject.clone());
                    subject_index.insert(scratch.subject.clone(), subjects.len() - 1);
                    subjects.len() - 1
                }
            };
            for (column, slot) in values.iter_mut().zip(&scratch.columns) {
                match slot {
                    Some(v) => column.push(*v),
                    None => return Err(self.error(format!("row {}: a metric field is not a number", row_number + 1))),
                }
            }
            cells.push((s, l));
            analysed.push(row_number);
        }
        let spec = &self.spec;
        if let Some(absent) = level_seen.iter().position(|s| !s) {
            return Err(self.error(format!(
                "column '{}' has no rows at level {}",
                spec.factor,
                quoted(&spec.levels[absent])
            )));
        }
        let columns = spec.columns.iter().cloned().zip(values).collect();
        let what = self.what.clone();
        assemble(
            Analysed {
                design: spec.design,
                factor: &spec.factor,
                levels: spec.levels.clone(),
                subjects,
                cells,
                rows: analysed,
                source_rows: rows.len(),
                columns,
            },
            &|message| DataError::data(&what, message),
            &|_, _| String::new(),
        )
    }

    fn error(&self, message: String) -> DataError {
        DataError::data(&self.what, message)
    }

    /// Reads one row into `out`, learning the field layout on the first call.
    fn read<T: Serialize>(&mut self, row: &T, out: &mut RowValues) -> DataResult<()> {
        if self.slots.is_empty() {
            self.learn(row)?;
        }
        out.clear();
        let mut collector = Collector { slots: &self.slots, index: 0, out };
        visit_fields(row, &mut collector).map_err(|e| self.error(e.0))?;
        if collector.index != self.slots.len() {
            return Err(self.error("rows have different fields".into()));
        }
        Ok(())
    }

    /// Finds the position of every wanted field; a missing field is an
    /// error naming the fields there are.
    fn learn<T: Serialize>(&mut self, row: &T) -> DataResult<()> {
        let mut names = NameCollector::default();
        visit_fields(row, &mut names).map_err(|e| self.error(e.0))?;
        let spec = &self.spec;
        self.found = vec![false; spec.columns.len() + 2];
        let mut slots = Vec::with_capacity(names.names.len());
        for name in &names.names {
            let slot = if *name == spec.subject {
                self.found[0] = true;
                Slot::Subject
            } else if *name == spec.factor {
                self.found[1] = true;
                Slot::Factor
            } else if let Some(c) = spec.columns.iter().position(|c| c == name) {
                self.found[c + 2] = true;
                Slot::Column(c)
            } else {
                Slot::Skip
            };
            slots.push(slot);
        }
        let wanted = [&spec.subject, &spec.factor].into_iter().chain(spec.columns.iter());
        if let Some((name, _)) = wanted.zip(&self.found).find(|(_, f)| !**f) {
            return Err(self.error(format!("no column '{name}'; the columns are: {}", names.names.join(", "))));
        }
        self.slots = slots;
        Ok(())
    }
}

/// The wanted fields of one row.
struct RowValues {
    subject: String,
    factor: String,
    columns: Vec<Option<f64>>,
    /// Text of a metric field (only ever an error).
    scratch: String,
}

impl RowValues {
    fn new(n: usize) -> Self {
        RowValues { subject: String::new(), factor: String::new(), columns: vec![None; n], scratch: String::new() }
    }

    fn clear(&mut self) {
        self.subject.clear();
        self.factor.clear();
        self.scratch.clear();
        self.columns.iter_mut().for_each(|c| *c = None);
    }
}

/// Collects the field names of a row.
#[derive(Default)]
struct NameCollector {
    names: Vec<&'static str>,
}

impl FieldVisitor for NameCollector {
    fn field<V: ?Sized + Serialize>(&mut self, name: &'static str, _: &V) -> Result<(), RowError> {
        self.names.push(name);
        Ok(())
    }
}

/// Reads the wanted fields of a row into [`RowValues`].
struct Collector<'s, 'o> {
    slots: &'s [Slot],
    index: usize,
    out: &'o mut RowValues,
}

impl FieldVisitor for Collector<'_, '_> {
    fn field<V: ?Sized + Serialize>(&mut self, key: &'static str, value: &V) -> Result<(), RowError> {
        let slot = self.slots.get(self.index).copied().ok_or_else(|| RowError("rows have different fields".into()))?;
        self.index += 1;
        match slot {
            Slot::Skip => {}
            Slot::Subject => read_text(value, &mut self.out.subject)?,
            Slot::Factor => read_text(value, &mut self.out.factor)?,
            Slot::Column(c) => match scalar(value, &mut self.out.scratch)? {
                Scalar::Int(x) => self.out.columns[c] = Some(x as f64),
                Scalar::Float(x) if x.is_finite() => self.out.columns[c] = Some(x),
                Scalar::Float(_) => return Err(RowError(format!("column '{key}': missing or non-finite value"))),
                Scalar::Bool(_) | Scalar::Text | Scalar::Null => {
                    return Err(RowError(format!("column '{key}' holds text or flags, not numbers")))
                }
            },
        }
        Ok(())
    }
}

/// Appends a subject or factor field to `buffer` as text, the way the CSV
/// path reads the cell: numbers in their shortest decimal form (an id
/// prints as its digits), bools as `true`/`false`, strings trimmed, `None`
/// as empty text. The buffers are reused across rows: no allocation per row.
fn read_text<V: ?Sized + Serialize>(value: &V, buffer: &mut String) -> Result<(), RowError> {
    use std::fmt::Write;
    let from = buffer.len();
    match scalar(value, buffer)? {
        Scalar::Int(x) => {
            let _ = write!(buffer, "{x}");
        }
        Scalar::Float(x) => {
            let _ = write!(buffer, "{x}");
        }
        Scalar::Bool(x) => buffer.push_str(if x { "true" } else { "false" }),
        Scalar::Text => {
            let end = from + buffer[from..].trim_end().len();
            buffer.truncate(end);
            let lead = buffer[from..].len() - buffer[from..].trim_start().len();
            if lead > 0 {
                buffer.drain(from..from + lead);
            }
        }
        Scalar::Null => {}
    }
    Ok(())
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

#[cfg(test)]
mod row_tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Row {
        participant: usize,
        order: usize,
        level: &'static str,
        x: f64,
        count: usize,
        flag: bool,
    }

    fn row(participant: usize, level: &'static str, x: f64) -> Row {
        Row { participant, order: 0, level, x, count: participant * 2, flag: true }
    }

    fn reader(columns: &[&str], levels: &[&str], design: Design) -> RowReader {
        RowReader::new(
            RowSpec {
                subject: "participant".into(),
                factor: "level".into(),
                columns: columns.iter().map(|c| c.to_string()).collect(),
                levels: levels.iter().map(|l| l.to_string()).collect(),
                design,
            },
            "rows",
        )
    }

    #[test]
    fn rows_become_long_data_with_levels_filtered_and_incomplete_subjects_dropped() {
        let rows = [
            row(1, "base", 9.0),
            row(1, "b", 2.0),
            row(1, "a", 1.0),
            row(0, "a", 3.0),
            row(0, "b", 4.0),
            row(2, "a", 5.0),
            row(3, "b", 6.0),
            row(3, "a", 7.0),
        ];
        let data = reader(&["x", "count"], &["a", "b"], Design::Within).build(&rows).expect("valid rows");
        assert_eq!(data.levels, ["a", "b"]);
        assert_eq!(data.subjects, ["1", "0", "3"]);
        assert_eq!(data.dropped_subjects, ["2"]);
        assert_eq!(data.within_matrix("x"), [1.0, 2.0, 3.0, 4.0, 7.0, 6.0]);
        assert_eq!(data.column("count"), Some(&[2.0, 2.0, 0.0, 0.0, 6.0, 6.0][..]));
    }

    #[test]
    fn subject_and_factor_fields_are_read_as_trimmed_text() {
        #[derive(serde::Serialize)]
        struct Named {
            participant: &'static str,
            level: bool,
            x: i32,
        }
        let rows = [
            Named { participant: " p1 ", level: true, x: 1 },
            Named { participant: "p1", level: false, x: 2 },
            Named { participant: "\tp2", level: false, x: 3 },
            Named { participant: "p2 ", level: true, x: 4 },
        ];
        let data = reader(&["x"], &["false", "true"], Design::Within).build(&rows).expect("valid rows");
        assert_eq!(data.subjects, ["p1", "p2"]);
        assert_eq!(data.within_matrix("x"), [2.0, 1.0, 3.0, 4.0]);
    }

    #[test]
    fn bad_rows_are_errors() {
        let twice = [row(0, "a", 1.0), row(0, "a", 2.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Within).build(&twice).unwrap_err().to_string();
        assert!(e.contains("participant '0' at level 'a' appears twice: rows 1 and 2"), "{e}");
        assert!(!e.contains("lines"), "simulated rows have no lines: {e}");
        let e = reader(&["y"], &["a", "b"], Design::Within).build(&twice).unwrap_err().to_string();
        assert!(e.contains("no column 'y'") && e.contains("participant, order, level, x, count, flag"), "{e}");
        let e = reader(&["flag"], &["a", "b"], Design::Within).build(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("not numbers"), "{e}");
        let e = reader(&["x"], &["a", "c"], Design::Within).build(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("no rows at level 'c'"), "{e}");
        let one_each = [row(0, "a", 1.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Between).build(&one_each).unwrap_err().to_string();
        assert!(e.contains("a between design has one row per participant"), "{e}");
        let e = reader(&["x"], &["a", "b"], Design::Within).build(&one_each).unwrap_err().to_string();
        assert!(e.contains("only 1 of 1 participants have a row for every level of 'level' (a, b)"), "{e}");
    }
}
