//! The tables `study check` prints: the values that moved, and the summary
//! over seeds.

use serde_json::Value;

use super::diff::{Difference, DifferenceKind};
use super::key::value_text;
use super::seeds::{SeedRow, ALPHA};

/// Lays out `rows` under `header` in columns separated by two spaces; the
/// columns listed in `right` are right-aligned.
fn table(header: &[&str], rows: &[Vec<String>], right: &[usize]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: Vec<String>| -> String {
        let mut out = String::new();
        for (i, (cell, w)) in cells.iter().zip(&widths).enumerate() {
            if i > 0 {
                out.push_str("  ");
            }
            let pad = " ".repeat(w.saturating_sub(cell.chars().count()));
            if right.contains(&i) {
                out.push_str(&pad);
                out.push_str(cell);
            } else {
                out.push_str(cell);
                if i + 1 < cells.len() {
                    out.push_str(&pad);
                }
            }
        }
        out.push('\n');
        out
    };
    let mut out = line(header.iter().map(|h| h.to_string()).collect());
    let total: usize = widths.iter().sum::<usize>() + 2 * widths.len().saturating_sub(1);
    out.push_str(&"-".repeat(total));
    out.push('\n');
    for row in rows {
        out.push_str(&line(row.clone()));
    }
    out
}

fn shown(v: &Option<Value>) -> String {
    v.as_ref().map(value_text).unwrap_or_else(|| "—".into())
}

/// The difference column: `now − baseline` and the relative change for
/// numbers, what happened otherwise.
fn change(d: &Difference) -> String {
    match d.kind {
        DifferenceKind::Missing if d.field.is_none() => "analysis missing".into(),
        DifferenceKind::Added if d.field.is_none() => "analysis added".into(),
        DifferenceKind::Missing => "field missing".into(),
        DifferenceKind::Added => "field added".into(),
        DifferenceKind::Changed => "changed".into(),
        DifferenceKind::Moved => {
            let (Some(b), Some(n)) =
                (d.baseline.as_ref().and_then(Value::as_f64), d.now.as_ref().and_then(Value::as_f64))
            else {
                return "changed".into();
            };
            let diff = n - b;
            let scale = b.abs().max(n.abs());
            let allowed = d.rule.map(|r| format!("allowed {}", r.describe())).unwrap_or_default();
            if scale > 0.0 {
                format!("{diff:+.3e} (rel {:.1e}; {allowed})", diff.abs() / scale)
            } else {
                format!("{diff:+.3e} ({allowed})")
            }
        }
    }
}

/// The table of differences: analysis, field, baseline, now, difference.
pub fn differences_table(differences: &[Difference]) -> String {
    let rows: Vec<Vec<String>> = differences
        .iter()
        .map(|d| {
            let (baseline, now) = match (d.kind, &d.field) {
                (DifferenceKind::Missing, None) => ("present".to_string(), "—".to_string()),
                (DifferenceKind::Added, None) => ("—".to_string(), "present".to_string()),
                _ => (shown(&d.baseline), shown(&d.now)),
            };
            vec![d.label.clone(), d.field.clone().unwrap_or_else(|| "—".into()), baseline, now, change(d)]
        })
        .collect();
    table(&["Analysis", "Field", "Baseline", "Now", "Difference"], &rows, &[])
}

/// A number for the seeds table: 3 significant decimals, scientific when
/// very small or large.
fn num(v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(x) if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) => format!("{x:.3e}"),
        Some(x) => format!("{x:.3}"),
    }
}

/// The seeds table: per result the statistic, the share of seeds with
/// p < α and the statistic's median and 95 % range.
pub fn seeds_table(rows: &[SeedRow], seeds: usize) -> String {
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.label.clone(),
                r.statistic.clone(),
                r.p_field.clone(),
                r.share().map(|s| format!("{:.1} %", 100.0 * s)).unwrap_or_else(|| "—".into()),
                format!("{}/{}", r.significant, r.seeds),
                num(r.median),
                num(r.q025),
                num(r.q975),
            ]
        })
        .collect();
    let mut out = format!(
        "Over {seeds} seeds: share of seeds with p < {ALPHA}, and the median and 2.5 % / 97.5 % quantiles of the statistic\n\n"
    );
    out.push_str(&table(
        &["Analysis", "Statistic", "p", &format!("p < {ALPHA}"), "seeds", "median", "2.5 %", "97.5 %"],
        &body,
        &[3, 4, 5, 6, 7],
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::tolerance::Rule;
    use serde_json::json;

    #[test]
    fn the_differences_table_names_analysis_field_and_change() {
        let moved = Difference {
            analysis: "rm_anova[stability]".into(),
            label: "rm_anova[stability]".into(),
            field: Some("F".into()),
            kind: DifferenceKind::Moved,
            baseline: Some(json!(8.0)),
            now: Some(json!(9.0)),
            rule: Some(Rule::Within { rel: 1e-9, abs: 0.0 }),
        };
        let missing = Difference {
            analysis: "tukey[m: a − b]".into(),
            label: "tukey[m: a − b]".into(),
            field: None,
            kind: DifferenceKind::Missing,
            baseline: None,
            now: None,
            rule: None,
        };
        let text = differences_table(&[moved, missing]);
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("Analysis"), "{text}");
        assert!(
            lines[2].contains("rm_anova[stability]")
                && lines[2].contains("+1.000e0")
                && lines[2].contains("rel 1.1e-1; allowed rel 1e-9"),
            "{text}"
        );
        assert!(
            lines[3].contains("tukey[m: a − b]")
                && lines[3].contains("analysis missing")
                && lines[3].contains("present"),
            "{text}"
        );
    }

    #[test]
    fn the_seeds_table_shows_shares() {
        let row = SeedRow {
            analysis: "rm_anova[m]".into(),
            label: "rm_anova[m]".into(),
            statistic: "F".into(),
            p_field: "p_gg".into(),
            seeds: 4,
            significant: 3,
            median: Some(8.5),
            q025: Some(0.00001),
            q975: None,
        };
        let text = seeds_table(&[row], 4);
        assert!(
            text.contains("75.0 %") && text.contains("3/4") && text.contains("8.500") && text.contains("1.000e-5"),
            "{text}"
        );
    }
}
