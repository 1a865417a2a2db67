//! Kinds of questionnaire scales and raters: McDonald's ω total of a scale
//! (one-factor minres model, [`crate::stats::omega`]; psych `omega`) and the
//! six Shrout–Fleiss (1979) intraclass correlations of one metric rated by
//! several raters ([`crate::stats::icc`]; pingouin `intraclass_corr`, psych
//! `ICC`), each with its F test and interval.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{ci, conf, count, df_cell, has, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_f, fmt_fixed};
use crate::stats::icc::IccKind;

/// McDonald's ω total of a scale: `{"test": "mcdonald_omega", "scale",
/// "items", "omega_total", "omega_h", "k", "n"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OmegaRecord {
    /// The scale's name, or its items joined by ", ".
    pub scale: String,
    pub items: Vec<String>,
    pub omega_total: f64,
    pub omega_h: f64,
    /// Items and participants with every item.
    pub k: usize,
    pub n: usize,
}

impl KindRecord for OmegaRecord {
    const KIND: &'static Kind = &MCDONALD_OMEGA;
}

/// One of the six intraclass correlations of a metric: `{"test": "icc",
/// "metric", "type" (`ICC1` … `ICC3k`), "icc", "F", "df1", "df2", "p",
/// "ci_low", "ci_high", "n_targets", "k_raters", "conf_level"}` (`icc` and
/// the limits `null` where psych gives none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IccRecord {
    pub metric: String,
    #[serde(rename = "type")]
    pub form: IccKind,
    pub icc: Option<f64>,
    #[serde(rename = "F")]
    pub f: f64,
    pub df1: f64,
    pub df2: f64,
    pub p: f64,
    pub ci_low: Option<f64>,
    pub ci_high: Option<f64>,
    pub n_targets: usize,
    pub k_raters: usize,
    pub conf_level: f64,
}

impl KindRecord for IccRecord {
    const KIND: &'static Kind = &ICC;
}

impl IccRecord {
    /// The form's name as written in `"type"` (`ICC2k`).
    pub fn form_name(&self) -> String {
        serde_json::to_value(self.form).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
    }
}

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
    read: typed::read::<OmegaRecord>,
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
    read: typed::read::<IccRecord>,
};

/// The report's tables of ω and of the intraclass correlations.
pub fn tabulate(records: &[Record], _: &TableContext) -> Option<Section> {
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    if has(records, &MCDONALD_OMEGA) {
        let rows = records
            .iter()
            .filter_map(Record::get::<OmegaRecord>)
            .map(|x| {
                vec![
                    x.scale.clone(),
                    count(x.k as f64),
                    count(x.n as f64),
                    fmt_fixed(x.omega_total, 3),
                    fmt_fixed(x.omega_h, 3),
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
        let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
        let rows = records
            .iter()
            .filter_map(Record::get::<IccRecord>)
            .map(|x| {
                vec![
                    x.metric.clone(),
                    x.form_name(),
                    stat(nan(x.icc)),
                    ci(nan(x.ci_low), nan(x.ci_high)),
                    fmt_fixed(x.f, 2),
                    df_cell(x.df1),
                    df_cell(x.df2),
                    p_cell(x.p),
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
