//! Kinds of the tests of a binary (0/1) metric over the levels of a
//! grouping ([`crate::analysis::survival`] decides when they run,
//! [`crate::stats::contingency`] computes them):
//!
//! - `fisher_exact`: Fisher's exact test of the 2 × 2 table of two levels ×
//!   outcome (1, 0), the conditional MLE odds ratio (odds of a 1 in the first
//!   level over the second) with its exact interval (R `fisher.test`);
//! - `chi_square`: Pearson's χ² of the levels × outcome table, Yates-corrected
//!   for 2 × 2 (R `chisq.test`), with Cramér's V.

use serde_json::Value;

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, p_cell, Align, KindTable, Section, TableContext};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed};

/// An odds ratio (or limit): ∞ for a missing (infinite) value.
fn odds(x: f64, reference: f64) -> String {
    if x.is_finite() {
        at(x, reference)
    } else {
        "∞".into()
    }
}

/// `OR = 6.41 [0.21, 621.93], p = .486`: the record's JSON writes an
/// infinite odds ratio or limit as null, read as NaN here.
fn apa_fisher(s: &Summary) -> String {
    let r = if s.effect.is_finite() && s.effect != 0.0 { s.effect } else { 1.0 };
    format!("OR = {} [{}, {}], {}", odds(s.effect, r), odds(s.ci[0], r), odds(s.ci[1], r), apa_p(s.p))
}

/// `χ²(1) = 1.46, p = .228, V = 0.21`.
fn apa_chi_square(s: &Summary) -> String {
    format!("χ²({}) = {}, {}, V = {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p), fmt_fixed(s.effect, 2))
}

/// Fisher's exact test of two levels of a binary metric.
pub static FISHER_EXACT: Kind = Kind {
    name: "fisher_exact",
    method: "Fisher's exact test for count data (conditional MLE odds ratio)",
    statistic: Some(Named { label: "OR", field: "odds_ratio" }),
    df: &[],
    p: Some("p"),
    effect: Some(Named { label: "OR", field: "odds_ratio" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: Some("alternative"),
    identity: &["metric", "effect", "a", "b"],
    apa: Some(apa_fisher),
    omnibus: false,
    read: super::typed::read::<crate::analysis::survival_records::FisherRecord>,
};

/// Pearson's χ² test of a binary metric over the levels.
pub static CHI_SQUARE: Kind = Kind {
    name: "chi_square",
    method: "Pearson's chi-squared test (Yates' continuity correction for 2 × 2)",
    statistic: Some(Named { label: "χ²", field: "chi2" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "V", field: "cramers_v" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa_chi_square),
    omnibus: false,
    read: super::typed::read::<crate::analysis::survival_records::ChiSquareRecord>,
};

/// "a: 12/20 (60 %)" per level of a table field of [1, 0] rows.
fn counts(x: &Record, levels: &[String]) -> String {
    let Some(Value::Array(rows)) = x.fields.get("table") else { return String::new() };
    levels
        .iter()
        .zip(rows)
        .map(|(l, row)| {
            let c = |i: usize| row.get(i).and_then(Value::as_f64).unwrap_or(f64::NAN);
            let (yes, no) = (c(0), c(1));
            let share =
                if yes + no > 0.0 { format!(" ({} %)", fmt_fixed(100.0 * yes / (yes + no), 0)) } else { String::new() };
            format!("{l}: {}/{}{share}", fmt_fixed(yes, 0), fmt_fixed(yes + no, 0))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The report's table of the binary metrics: one row per test.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &FISHER_EXACT) && !has(records, &CHI_SQUARE) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows: Vec<Vec<String>> = records
        .iter()
        .filter(|x| x.is(&FISHER_EXACT) || x.is(&CHI_SQUARE))
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let fisher = x.is(&FISHER_EXACT);
            let levels: Vec<String> = if fisher {
                vec![x.text("a").to_string(), x.text("b").to_string()]
            } else {
                match x.fields.get("levels") {
                    Some(Value::Array(v)) => v.iter().map(|e| e.as_str().unwrap_or_default().to_string()).collect(),
                    _ => Vec::new(),
                }
            };
            vec![
                (ctx.metric)(x.text("metric")),
                x.text("effect").to_string(),
                if fisher {
                    "Fisher's exact"
                } else if x.fields.get("yates") == Some(&Value::Bool(true)) {
                    "χ² (Yates)"
                } else {
                    "χ²"
                }
                .to_string(),
                counts(x, &levels),
                if fisher { "—".into() } else { fmt_fixed(s.statistic, 2) },
                if fisher { "—".into() } else { df_cell(s.df[0]) },
                p_cell(s.p),
                if fisher {
                    let e = if s.effect.is_finite() && s.effect != 0.0 { s.effect } else { 1.0 };
                    format!("OR = {} [{}, {}]", odds(s.effect, e), odds(s.ci[0], e), odds(s.ci[1], e))
                } else {
                    format!("V = {}", fmt_fixed(s.effect, 2))
                },
                s.apa().unwrap_or_default(),
            ]
        })
        .collect();
    let table = KindTable::new(
        &["fisher_exact", "chi_square"],
        "Tests of the binary (0/1) metrics over the groups.",
        &["Metric", "Grouping", "Test", "1s per group", "χ²", "df", "p", "Effect size [95 % CI]", "APA"],
        &[l, l, l, l, r, r, r, r, l],
        rows,
        "Fisher's exact test (two-sided, R's fisher.test): OR the conditional maximum-likelihood odds ratio of a 1 in \
         the first group over the second, with its exact interval (∞: a zero cell). Pearson's χ² (R's chisq.test, \
         Yates' continuity correction for 2 × 2): V Cramér's V from the uncorrected statistic. When an expected count \
         is below 5 the χ² approximation is poor: read Fisher's exact test.",
    );
    Some(Section { heading: "Binary outcomes (Fisher's exact test, χ²)", tables: vec![table] })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apa_layout() {
        let mut s = Summary {
            kind: &FISHER_EXACT,
            statistic: 6.4083,
            df: [f64::NAN; 2],
            df_len: 0,
            p: 0.4857,
            effect: 6.4083,
            ci: [0.21173, 621.93375],
        };
        assert_eq!(s.apa().unwrap(), "OR = 6.41 [0.21, 621.93], p = .486");
        s.effect = f64::NAN;
        s.ci = [0.9258, f64::NAN];
        assert_eq!(s.apa().unwrap(), "OR = ∞ [0.93, ∞], p = .486");
        s.kind = &CHI_SQUARE;
        s.statistic = 1.456;
        s.df = [1.0, f64::NAN];
        s.df_len = 1;
        s.effect = 0.21;
        assert_eq!(s.apa().unwrap(), "χ²(1) = 1.46, p = .486, V = 0.21");
    }
}
