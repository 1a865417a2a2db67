//! `study list`: the shipped studies, one line each (name, design, n, the
//! paper it reproduces), so a user can run or copy one by name.

use crate::commands::validate::design_name;
use crate::config::shipped::SHIPPED;
use crate::error::StudyResult;

/// The shipped studies as an aligned table: `NAME  MODEL  DESIGN  n  TITLE`
/// with the reference below each title.
pub fn list() -> StudyResult<String> {
    let mut rows = Vec::new();
    for shipped in SHIPPED {
        let file = shipped.parse()?;
        let s = &file.study;
        let paper = s.reference.clone().or_else(|| s.title.clone()).unwrap_or_default();
        rows.push([s.name.clone(), design_name(s.design).to_string(), s.n.to_string(), paper]);
    }
    let width = |i: usize| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0).max(HEADER[i].len());
    let widths = [width(0), width(1), width(2)];
    let mut out = String::new();
    for row in std::iter::once(HEADER.map(String::from)).chain(rows) {
        out.push_str(&format!(
            "{:<w0$}  {:<w1$}  {:>w2$}  {}\n",
            row[0],
            row[1],
            row[2],
            row[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        ));
    }
    Ok(out)
}

const HEADER: [&str; 4] = ["study", "design", "n", "paper"];

#[cfg(test)]
mod tests {
    #[test]
    fn every_shipped_study_has_a_line() {
        let text = super::list().unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + super::SHIPPED.len(), "{text}");
        assert!(lines[0].starts_with("study"));
        for (line, shipped) in lines[1..].iter().zip(super::SHIPPED) {
            assert!(line.starts_with(shipped.name), "{line}");
        }
    }
}
