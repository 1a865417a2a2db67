//! Long-format data straight from a simulator's row structs, without a
//! polars frame: the named fields of every row are read through `serde`
//! (the same `Serialize` derive that builds the tidy tables), and checked
//! against the design exactly as [`LongData::from_table`] checks a table.
//!
//! Field values map as the table path maps columns: integers and floats
//! become `f64` metric values; any scalar (integer, float, bool, string)
//! can serve as the subject or factor column and is compared as text (an
//! integer participant `3` is the subject `"3"`, as in the CSV). A metric
//! field that is not a number is an error, as `Table::numeric_column` makes
//! it one.

use std::collections::HashMap;

use serde::Serialize;

use crate::data::flat_rows::{scalar, visit_fields, FieldVisitor, RowError, Scalar};
use crate::data::{Design, LongData};
use crate::power::error::{PowerError, PowerResult};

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
    /// appearance; a participant × level pair (within) or a participant
    /// (between) may occur once; in a within design participants without a
    /// row for every level are dropped listwise. The same rules, errors and
    /// orders as [`LongData::from_table`] with `only_levels`.
    pub fn long_data<T: Serialize>(&mut self, rows: &[T]) -> PowerResult<LongData> {
        let spec = &self.spec;
        let k = spec.levels.len();
        if k < 2 {
            return Err(PowerError::data(
                self.what.clone(),
                format!(
                    "column '{}' has only one level ({}); a comparison needs at least two",
                    spec.factor,
                    spec.levels.join(", ")
                ),
            ));
        }
        let mut subjects_all: Vec<String> = Vec::new();
        let mut subject_index: HashMap<String, usize> = HashMap::new();
        let mut cells: Vec<(usize, usize)> = Vec::with_capacity(rows.len());
        let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(rows.len()); spec.columns.len()];
        let mut level_seen = vec![false; k];
        let mut row_numbers: Vec<usize> = Vec::with_capacity(rows.len());
        let mut seen: HashMap<(usize, usize), usize> = HashMap::with_capacity(rows.len());
        let mut scratch = RowValues::new(spec.columns.len());

        for (row_number, row) in rows.iter().enumerate() {
            self.read(row, &mut scratch)?;
            let spec = &self.spec;
            let level = &scratch.factor;
            let Some(l) = spec.levels.iter().position(|x| x == level) else { continue };
            level_seen[l] = true;
            let s = match subject_index.get(scratch.subject.as_str()) {
                Some(&s) => s,
                None => {
                    let s = subjects_all.len();
                    subjects_all.push(scratch.subject.clone());
                    subject_index.insert(scratch.subject.clone(), s);
                    s
                }
            };
            let key = match spec.design {
                Design::Within => (s, l),
                Design::Between => (s, 0),
            };
            if let Some(first) = seen.insert(key, row_number) {
                let who = &subjects_all[s];
                let what = match spec.design {
                    Design::Within => format!("participant '{who}' at level '{level}'"),
                    Design::Between => format!("participant '{who}' (a between design has one row per participant)"),
                };
                return Err(self.error(format!("{what} appears twice: rows {} and {}", first + 1, row_number + 1)));
            }
            for (column, slot) in values.iter_mut().zip(&scratch.columns) {
                match slot {
                    Some(v) => column.push(*v),
                    None => return Err(self.error(format!("row {}: a metric field is not a number", row_number + 1))),
                }
            }
            cells.push((s, l));
            row_numbers.push(row_number);
        }
        let spec = &self.spec;
        if let Some(absent) = level_seen.iter().position(|s| !s) {
            return Err(self.error(format!("column '{}' has no rows at level '{}'", spec.factor, spec.levels[absent])));
        }

        let mut keep_subject = vec![true; subjects_all.len()];
        if spec.design == Design::Within {
            let mut count = vec![0usize; subjects_all.len()];
            for &(s, _) in &cells {
                count[s] += 1;
            }
            for (keep, c) in keep_subject.iter_mut().zip(&count) {
                *keep = *c == k;
            }
        }
        let all_kept = keep_subject.iter().all(|&keep| keep);
        let (subjects, dropped_subjects, cells, columns) = if all_kept {
            (subjects_all, Vec::new(), cells, values)
        } else {
            let mut new_index = vec![usize::MAX; subjects_all.len()];
            let mut subjects = Vec::new();
            let mut dropped = Vec::new();
            for (i, name) in subjects_all.into_iter().enumerate() {
                if keep_subject[i] {
                    new_index[i] = subjects.len();
                    subjects.push(name);
                } else {
                    dropped.push(name);
                }
            }
            let kept: Vec<usize> = (0..cells.len()).filter(|&r| keep_subject[cells[r].0]).collect();
            let new_cells = kept.iter().map(|&r| (new_index[cells[r].0], cells[r].1)).collect();
            let new_values = values.into_iter().map(|v| kept.iter().map(|&r| v[r]).collect()).collect();
            (subjects, dropped, new_cells, new_values)
        };
        if spec.design == Design::Within && subjects.len() < 2 {
            return Err(self.error(format!(
                "only {} participant(s) have a row for every level of '{}' ({}); a within analysis needs at least 2",
                subjects.len(),
                spec.factor,
                spec.levels.join(", ")
            )));
        }
        let columns = spec.columns.iter().cloned().zip(columns).collect();
        Ok(LongData { design: spec.design, levels: spec.levels.clone(), subjects, dropped_subjects, columns, cells })
    }

    fn error(&self, message: String) -> PowerError {
        PowerError::data(self.what.clone(), message)
    }

    /// Reads one row into `out`, learning the field layout on the first call.
    fn read<T: Serialize>(&mut self, row: &T, out: &mut RowValues) -> PowerResult<()> {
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
    fn learn<T: Serialize>(&mut self, row: &T) -> PowerResult<()> {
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

#[cfg(test)]
mod tests {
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
        let data = reader(&["x", "count"], &["a", "b"], Design::Within).long_data(&rows).expect("valid rows");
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
        let data = reader(&["x"], &["false", "true"], Design::Within).long_data(&rows).expect("valid rows");
        assert_eq!(data.subjects, ["p1", "p2"]);
        assert_eq!(data.within_matrix("x"), [2.0, 1.0, 3.0, 4.0]);
    }

    #[test]
    fn bad_rows_are_errors() {
        let twice = [row(0, "a", 1.0), row(0, "a", 2.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Within).long_data(&twice).unwrap_err().to_string();
        assert!(e.contains("participant '0' at level 'a' appears twice: rows 1 and 2"), "{e}");
        let e = reader(&["y"], &["a", "b"], Design::Within).long_data(&twice).unwrap_err().to_string();
        assert!(e.contains("no column 'y'") && e.contains("participant, order, level, x, count, flag"), "{e}");
        let e = reader(&["flag"], &["a", "b"], Design::Within).long_data(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("not numbers"), "{e}");
        let e = reader(&["x"], &["a", "c"], Design::Within).long_data(&twice[..1]).unwrap_err().to_string();
        assert!(e.contains("no rows at level 'c'"), "{e}");
        let one_each = [row(0, "a", 1.0), row(0, "b", 3.0)];
        let e = reader(&["x"], &["a", "b"], Design::Between).long_data(&one_each).unwrap_err().to_string();
        assert!(e.contains("a between design has one row per participant"), "{e}");
        let e = reader(&["x"], &["a", "b"], Design::Within).long_data(&one_each).unwrap_err().to_string();
        assert!(e.contains("only 1 participant(s)"), "{e}");
    }
}
