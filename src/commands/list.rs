//! `study list`: the shipped studies, one line each (name, design, n, the
//! paper it reproduces), so a user can run or copy one by name.

use crate::commands::validate::design_name;
use crate::error::StudyResult;
use crate::models::registry::{shipped, CATALOG};

/// The shipped studies as an aligned table: `NAME  MODEL  DESIGN  n  TITLE`
/// with the reference below each title.
pub fn list() -> StudyResult<String> {
    let mut rows = Vec::new();
    for study in shipped() {
        let file = study.parse(&CATALOG)?;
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
    use super::*;

    #[test]
    fn every_shipped_study_parses_is_named_after_its_file_and_has_a_line() {
        let text = list().unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + shipped().len(), "{text}");
        assert!(lines[0].starts_with("study"));
        for (line, study) in lines[1..].iter().zip(shipped()) {
            assert!(line.starts_with(study.name), "{line}");
            assert_eq!(study.parse(&CATALOG).unwrap().study.name, study.name);
        }
    }

    #[test]
    fn an_unknown_name_lists_the_shipped_studies_and_the_closest() {
        let message = crate::models::load_study(std::path::Path::new("handovr.toml")).unwrap_err().to_string();
        assert!(message.contains("did you mean \"handover\""), "{message}");
        assert!(message.contains("shipped studies: handover, transparency"), "{message}");
    }
}
