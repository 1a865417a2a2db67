//! How kinds are tabulated in the report: a family of kinds turns its
//! records into [`KindTable`]s under one heading ([`Section`]); the report
//! numbers the tables and renders them. The number formats shared by every
//! table live here once.

use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed};

/// Horizontal alignment of a table column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text columns.
    Left,
    /// Number columns.
    Right,
}

/// One table of a family's section (the report prefixes "Table N. " to the
/// caption).
#[derive(Debug, Clone, PartialEq)]
pub struct KindTable {
    /// The kinds whose records the table shows.
    pub tests: Vec<String>,
    /// The caption, without the table number.
    pub caption: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Alignment per column (missing entries are left-aligned).
    pub align: Vec<Align>,
    /// Rows of cells.
    pub rows: Vec<Vec<String>>,
    /// Explanation under the table; may be empty.
    pub note: String,
}

impl KindTable {
    /// A table of `tests` with the given layout.
    pub fn new(
        tests: &[&str],
        caption: impl Into<String>,
        header: &[&str],
        align: &[Align],
        rows: Vec<Vec<String>>,
        note: &str,
    ) -> KindTable {
        KindTable {
            tests: tests.iter().map(|t| t.to_string()).collect(),
            caption: caption.into(),
            header: header.iter().map(|h| h.to_string()).collect(),
            align: align.to_vec(),
            rows,
            note: note.to_string(),
        }
    }
}

/// A family's part of the report: a heading and its tables.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The subsection heading.
    pub heading: &'static str,
    /// The tables, in order.
    pub tables: Vec<KindTable>,
}

/// What a tabulation knows of the run besides the records.
pub struct TableContext<'a> {
    /// The factor's column name.
    pub factor: &'a str,
    /// Whether the factor varies within participants.
    pub within: bool,
    /// The analysed levels, in analysis order.
    pub levels: &'a [String],
    /// The label of a metric (column name → short label).
    pub metric: &'a dyn Fn(&str) -> String,
    /// The label of an interaction pattern code.
    pub pattern: &'a dyn Fn(&str) -> String,
}

/// A family's tabulation: the section of its records, `None` when the
/// results hold none of them.
pub type Tabulate = fn(&[Record], &TableContext) -> Option<Section>;

/// The records of `kind` among `records`, in file order.
pub fn of<'r>(records: &'r [Record], kind: &'r super::Kind) -> impl Iterator<Item = &'r Record> + 'r {
    records.iter().filter(move |r| r.is(kind))
}

/// Whether `records` hold a record of `kind`.
pub fn has(records: &[Record], kind: &super::Kind) -> bool {
    records.iter().any(|r| r.is(kind))
}

// ---------------------------------------------------------------------------
// Number formats

/// A statistic with two decimals, or three significant digits below 1
/// (so that small mean squares do not print as 0.00).
pub fn stat(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        return "NA".into();
    }
    if a == 0.0 || a >= 0.995 {
        return fmt_fixed(x, 2);
    }
    let decimals = ((-a.log10()).floor() as i64 + 3).clamp(2, 8) as usize;
    fmt_fixed(x, decimals)
}

/// Decimals that give `reference` about three significant digits (at least
/// two decimals), so a row's estimate, bounds and spread print alike.
fn decimals(reference: f64) -> usize {
    let a = reference.abs();
    if !a.is_finite() || a == 0.0 || a >= 0.995 {
        2
    } else {
        ((-a.log10()).floor() as i64 + 3).clamp(2, 8) as usize
    }
}

/// `x` with [`decimals`] of `reference`.
pub fn at(x: f64, reference: f64) -> String {
    fmt_fixed(x, decimals(reference))
}

/// p without the "p": ".165", "< .001", "> .999".
pub fn p_cell(p: f64) -> String {
    let s = apa_p(p);
    s.strip_prefix("p = ").map(str::to_string).unwrap_or_else(|| s.trim_start_matches("p ").to_string())
}

/// Degrees of freedom: whole numbers without decimals, others with two.
pub fn df_cell(df: f64) -> String {
    if df.is_finite() && (df - df.round()).abs() < 1e-8 {
        fmt_fixed(df, 0)
    } else {
        fmt_fixed(df, 2)
    }
}

/// A count: a whole number, or "NA".
pub fn count(x: f64) -> String {
    if x.is_finite() {
        fmt_fixed(x, 0)
    } else {
        "NA".into()
    }
}

/// "[lo, hi]".
pub fn ci(lo: f64, hi: f64) -> String {
    format!("[{}, {}]", stat(lo), stat(hi))
}

/// The confidence level of the records of `kind` as a percentage ("95 %").
pub fn conf(records: &[Record], kind: &super::Kind) -> String {
    let c = of(records, kind).map(|r| r.num("conf_level")).find(|c| c.is_finite()).unwrap_or(0.95);
    format!("{} %", fmt_fixed(100.0 * c, if (100.0 * c).fract() == 0.0 { 0 } else { 1 }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_cells() {
        assert_eq!(stat(33081.371), "33081.37");
        assert_eq!(stat(0.0312), "0.0312");
        assert_eq!(stat(0.5), "0.500");
        assert_eq!(stat(-1.234), "\u{2212}1.23");
        assert_eq!(stat(f64::NAN), "NA");
        assert_eq!(p_cell(0.1654), ".165");
        assert_eq!(p_cell(0.0001), "< .001");
        assert_eq!(p_cell(0.99999), "> .999");
        assert_eq!(df_cell(42.0), "42");
        assert_eq!(df_cell(37.0037), "37.00");
    }
}
