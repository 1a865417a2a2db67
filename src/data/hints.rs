//! Hints that name the cause of a long-format error where the data show it:
//! the column in which two rows of the same cell differ, the other design
//! when the data fit it, the levels there are, a factor with one row per
//! level.

use super::shown::{quoted, shown};
use super::Table;

/// The most columns a "they differ in" hint names.
const NAMED_COLUMNS: usize = 3;

/// `"; the rows differ in column 'trial': …"` for two rows of one
/// participant × level cell (nothing when they are identical, or when no
/// column can be read).
pub(crate) fn differing(table: &Table, first: usize, second: usize) -> String {
    let mut differ = Vec::new();
    for name in table.column_names() {
        let mut cells: Vec<Option<String>> = Vec::new();
        let mut row = 0usize;
        let read = table.visit_text(&name, |cell| {
            if row == first || row == second {
                cells.push(cell.map(str::to_string));
            }
            row += 1;
        });
        if read.is_ok() && cells.len() == 2 && cells[0] != cells[1] {
            differ.push(name);
        }
    }
    match differ.len() {
        0 => "; the two rows are identical (a row written twice?): remove one".into(),
        n => {
            let named: Vec<String> = differ.iter().take(NAMED_COLUMNS).map(|c| quoted(c)).collect();
            let more = if n > NAMED_COLUMNS { format!(" and {} more", n - NAMED_COLUMNS) } else { String::new() };
            format!(
                "; the rows differ in column{} {}{more}: is that a second factor or a trial number? \
                 Aggregate the rows first (one row per participant × level, e.g. their mean) or analyse that \
                 column as the factor",
                if n == 1 { "" } else { "s" },
                named.join(", ")
            )
        }
    }
}

/// `"; the levels are: a, b; did you mean 'a'?"`.
pub(crate) fn other_levels(wanted: &str, levels: &[String]) -> String {
    let listed: Vec<String> = levels.iter().take(20).map(|l| shown(l)).collect();
    let more = if levels.len() > 20 { format!(", … ({} levels)", levels.len()) } else { String::new() };
    let mut hint = format!("; the levels are: {}{more}", listed.join(", "));
    if let Some(close) = super::suggest::closest(wanted, levels.iter().map(String::as_str)) {
        hint.push_str(&format!("; did you mean {}?", quoted(close)));
    }
    hint
}

/// Rows per participant.
fn rows_per_subject(cells: &[(usize, usize)], subjects: usize) -> Vec<usize> {
    let mut count = vec![0usize; subjects];
    for &(s, _) in cells {
        count[s] += 1;
    }
    count
}

/// For a within analysis that found too few complete participants: the
/// hint to use `--design between` when every participant has one row.
pub(crate) fn looks_between(cells: &[(usize, usize)], subjects: usize) -> String {
    let count = rows_per_subject(cells, subjects);
    if subjects > 0 && count.iter().all(|&c| c == 1) {
        " (every participant has one row: for independent groups use --design between)".into()
    } else {
        String::new()
    }
}

/// For a between analysis that found a participant twice: the hint to use
/// `--design within` when every participant has one row at every level.
pub(crate) fn looks_within(cells: &[(usize, usize)], subjects: usize, levels: usize) -> String {
    let count = rows_per_subject(cells, subjects);
    let mut sorted = cells.to_vec();
    sorted.sort_unstable();
    let distinct = sorted.windows(2).all(|w| w[0] != w[1]);
    if levels >= 2 && distinct && count.iter().all(|&c| c == levels) {
        "; every participant has one row at every level: for repeated measures use --design within".into()
    } else {
        String::new()
    }
}

/// The error of a between analysis whose every level has a single row
/// (`--factor` naming the participant column, say), `None` otherwise.
pub(crate) fn one_row_per_level(cells: &[(usize, usize)], factor: &str, levels: usize) -> Option<String> {
    let mut count = vec![0usize; levels];
    for &(_, l) in cells {
        count[l] += 1;
    }
    if levels < 2 || count.iter().any(|&c| c != 1) {
        return None;
    }
    Some(format!(
        "every level of {} has exactly one row ({levels} levels, {levels} rows): a comparison needs several \
         participants per level. Is {} the participant column? Name the factor with --factor (for Cronbach's α \
         of the items alone, see --items)",
        quoted(factor),
        quoted(factor)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_hints() {
        assert!(looks_between(&[(0, 0), (1, 1)], 2).contains("--design between"));
        assert!(looks_between(&[(0, 0), (0, 1), (1, 1)], 2).is_empty());
        assert!(looks_within(&[(0, 0), (0, 1), (1, 0), (1, 1)], 2, 2).contains("--design within"));
        assert!(looks_within(&[(0, 0), (0, 0)], 1, 2).is_empty());
        assert!(one_row_per_level(&[(0, 0), (1, 1), (2, 2)], "id", 3).unwrap().contains("'id' the participant"));
        assert!(one_row_per_level(&[(0, 0), (1, 0), (2, 1)], "g", 2).is_none());
        let h = other_levels("hig", &["low".into(), "high".into()]);
        assert!(h.contains("the levels are: low, high") && h.contains("did you mean 'high'?"), "{h}");
    }
}
