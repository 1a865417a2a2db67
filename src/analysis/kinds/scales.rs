//! Kinds of questionnaire scales and raters: McDonald's ω total of a scale
//! (one-factor minres model, [`crate::stats::omega`]; psych `omega`) and the
//! six Shrout–Fleiss (1979) intraclass correlations of one metric rated by
//! several raters ([`crate::stats::icc`]; pingouin `intraclass_corr`, psych
//! `ICC`), each with its F test and interval.

use super::contract::{Kind, Named, Summary};
use super::table::{ci, conf, count, df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::Record;
use crate::stats::apa::{apa_f, fmt_fixed};

/// McDonald's ω total of a scale (no test).
pub static MCDONALD_OMEGA: Kind = Kind {
    name: "mcdonald_omega",
    method: "McDonald's omega total (one-factor minres model)",
    statistic: None,
    df: &[],
    p: None,
    effect: Some(Named { label: "ω", field: "omega_total" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["scale"],
    apa: None,
    omnibus: false,
};

/// `F(df1, df2) = F, p = …`.
fn apa(s: &Summary) -> String {
    apa_f(s.statistic, s.df[0], s.df[1], s.p)
}

/// One of the six intraclass correlations of a metric.
pub static ICC: Kind = Kind {
    name: "icc",
    method: "Intraclass correlation (Shrout & Fleiss 1979)",
    statistic: Some(Named { label: "F", field: "F" }),
    df: &["df1", "df2"],
    p: Some("p"),
    effect: Some(Named { label: "ICC", field: "icc" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("greater"),
    alternative_field: None,
    identity: &["metric", "type"],
    apa: Some(apa),
    omnibus: false,
};

/// The report's tables of ω and of the intraclass correlations.
pub fn tabulate(records: &[Record], _: &TableContext) -> Option<Section> {
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    if has(records, &MCDONALD_OMEGA) {
        let rows = of(records, &MCDONALD_OMEGA)
            .map(|x| {
                vec![
                    x.text("scale").to_string(),
                    count(x.num("k")),
                    count(x.num("n")),
                    fmt_fixed(x.num("omega_total"), 3),
                    fmt_fixed(x.num("omega_h"), 3),
                ]
            })
            .collect();
        tables.push(KindTable::new(
            &["mcdonald_omega"],
            "McDonald's ω total of each scale (one-factor model).",
            &["Scale", "k", "n", "ω total", "ω_h"],
            &[l, r, r, r, r],
            rows,
            "ω total = (Σλ)² / ((Σλ)² + Σ(1 − λ²)) from the loadings λ of a one-factor minres model \
             (McDonald 1999; psych::omega with one factor).",
        ));
    }
    if has(records, &ICC) {
        let c = conf(records, &ICC);
        let rows = of(records, &ICC)
            .map(|x| {
                vec![
                    x.text("metric").to_string(),
                    x.text("type").to_string(),
                    stat(x.num("icc")),
                    ci(x.num("ci_low"), x.num("ci_high")),
                    fmt_fixed(x.num("F"), 2),
                    df_cell(x.num("df1")),
                    df_cell(x.num("df2")),
                    p_cell(x.num("p")),
                ]
            })
            .collect();
        tables.push(KindTable::new(
            &["icc"],
            "Intraclass correlations of the ratings (Shrout & Fleiss 1979).",
            &["Metric", "Type", "ICC", &format!("{c} CI"), "F", "df1", "df2", "p"],
            &[l, l, r, r, r, r, r, r],
            rows,
            "ICC1: one-way random, single rater; ICC2: two-way random, absolute agreement; ICC3: two-way mixed, \
             consistency; k: the mean of the k raters (as pingouin's intraclass_corr and psych's ICC).",
        ));
    }
    if tables.is_empty() {
        return None;
    }
    Some(Section { heading: "Scales and raters", tables })
}
