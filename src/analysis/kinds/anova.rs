//! ANOVA kinds: the one-way repeated-measures ANOVA (reported with its
//! Greenhouse–Geisser correction, as in the papers' tables), the classical
//! one-way ANOVA and Welch's one-way ANOVA.
//!
//! F = MS_effect / MS_error; for the RM-ANOVA p is read at the
//! ε̂-corrected df (ε̂·(k−1), ε̂·(n−1)(k−1); Greenhouse & Geisser 1959),
//! as `afex::aov_car(…)$anova_table`; Welch (1951) for unequal variances as
//! R's `oneway.test(var.equal = FALSE)`.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::anova::{OneWayAnova, WelchAnova};
use crate::stats::apa::{apa_f, fmt_fixed, sig};
use crate::stats::rm_anova::RmAnova;

/// The repeated-measures ANOVA of one metric: `{"test": "rm_anova",
/// "metric", …the fields of [`RmAnova`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RmAnovaRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: RmAnova,
}

impl KindRecord for RmAnovaRecord {
    const KIND: &'static Kind = &RM_ANOVA;
}

/// The one-way ANOVA of one metric: `{"test": "anova", "metric", …the
/// fields of [`OneWayAnova`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnovaRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: OneWayAnova,
}

impl KindRecord for AnovaRecord {
    const KIND: &'static Kind = &ANOVA;
}

/// Welch's one-way ANOVA of one metric: `{"test": "welch_anova", "metric",
/// "F", "df1", "df2", "p"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WelchAnovaRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: WelchAnova,
}

impl KindRecord for WelchAnovaRecord {
    const KIND: &'static Kind = &WELCH_ANOVA;
}

/// `F(df1, df2) = F, p = …` of a summary with two df.
fn apa(s: &Summary) -> String {
    apa_f(s.statistic, s.df[0], s.df[1], s.p)
}

const F: Option<Named> = Some(Named { label: "F", field: "F" });

/// One-way repeated-measures ANOVA of one metric.
pub static RM_ANOVA: Kind = Kind {
    name: "rm_anova",
    method: "One-way repeated-measures ANOVA, Greenhouse–Geisser corrected",
    statistic: F,
    df: &["df1_gg", "df2_gg"],
    p: Some("p_gg"),
    effect: Some(Named { label: "η²p", field: "partial_eta_sq" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa),
    omnibus: true,
    read: typed::read::<RmAnovaRecord>,
};

/// Classical (Fisher) one-way between-subjects ANOVA.
pub static ANOVA: Kind = Kind {
    name: "anova",
    method: "One-way ANOVA",
    statistic: F,
    df: &["df1", "df2"],
    p: Some("p"),
    effect: Some(Named { label: "η²", field: "eta_sq" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa),
    omnibus: true,
    read: typed::read::<AnovaRecord>,
};

/// Welch's one-way ANOVA for unequal variances.
pub static WELCH_ANOVA: Kind = Kind {
    name: "welch_anova",
    method: "Welch's one-way ANOVA (not assuming equal variances)",
    statistic: F,
    df: &["df1", "df2"],
    p: Some("p"),
    effect: None,
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<WelchAnovaRecord>,
};

/// The report's repeated-measures ANOVA tables (the layout of the handover
/// paper's table III, then sphericity, corrections and effect sizes).
pub fn tabulate_rm(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &RM_ANOVA) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let recs: Vec<&Record> = of(records, &RM_ANOVA).collect();
    let metric = |x: &Record| (ctx.metric)(x.text("metric"));
    let rows = recs
        .iter()
        .map(|x| {
            vec![
                metric(x),
                format!("({}, {})", fmt_fixed(x.num("df1_gg"), 2), fmt_fixed(x.num("df2_gg"), 2)),
                stat(x.num("mse")),
                fmt_fixed(x.num("F"), 2),
                p_cell(x.num("p_gg")),
                sig(x.num("p_gg")).into(),
            ]
        })
        .collect();
    let n =
        recs.first().map(|x| x.num("n")).filter(|n| n.is_finite()).map(|n| format!(", n = {n}")).unwrap_or_default();
    let main = KindTable::new(
        &["rm_anova"],
        format!(
            "Repeated-measures ANOVA of each metric with {} as the within factor{n} (layout of table III).",
            ctx.factor
        ),
        &["Metric", "df (GG)", "MSE", "F", "p", "Sig."],
        &[l, r, r, r, r, l],
        rows,
        "df (GG): Greenhouse–Geisser corrected degrees of freedom; p is the corrected p. MSE: mean square of the error term. Sig.: * p < .05, ** p < .01, *** p < .001, ns not significant.",
    );
    let rows = recs
        .iter()
        .map(|x| {
            vec![
                metric(x),
                apa_f(x.num("F"), x.num("df1"), x.num("df2"), x.num("p")),
                stat(x.num("mauchly_w")),
                p_cell(x.num("mauchly_p")),
                stat(x.num("eps_gg")),
                stat(x.num("eps_hf")),
                p_cell(x.num("p_gg")),
                p_cell(x.num("p_hf")),
                stat(x.num("partial_eta_sq")),
                stat(x.num("generalized_eta_sq")),
            ]
        })
        .collect();
    let sphericity = KindTable::new(
        &["rm_anova"],
        "Sphericity, corrections and effect sizes of the repeated-measures ANOVAs.",
        &["Metric", "Uncorrected test", "Mauchly W", "p (Mauchly)", "ε (GG)", "ε (HF)", "p (GG)", "p (HF)", "η²p", "η²G"],
        &[l, l, r, r, r, r, r, r, r, r],
        rows,
        "Mauchly's test of sphericity; where it rejects (p < .05), read the Greenhouse–Geisser (GG) or Huynh–Feldt (HF) corrected p. η²p: partial eta squared; η²G: generalised eta squared.",
    );
    Some(Section { heading: "Repeated-measures ANOVA", tables: vec![main, sphericity] })
}

/// The report's one-way ANOVA table: the classical and Welch's ANOVA of
/// each metric.
pub fn tabulate_one_way(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &ANOVA) && !has(records, &WELCH_ANOVA) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = records
        .iter()
        .filter_map(|x| {
            let kind = if x.is(&ANOVA) {
                "Fisher"
            } else if x.is(&WELCH_ANOVA) {
                "Welch"
            } else {
                return None;
            };
            let (f, df1, df2, p) = (x.num("F"), x.num("df1"), x.num("df2"), x.num("p"));
            Some(vec![
                (ctx.metric)(x.text("metric")),
                kind.to_string(),
                fmt_fixed(f, 2),
                df_cell(df1),
                df_cell(df2),
                p_cell(p),
                stat(x.num("eta_sq")),
                stat(x.num("omega_sq")),
                apa_f(f, df1, df2, p),
            ])
        })
        .collect();
    let table = KindTable::new(
        &["anova", "welch_anova"],
        format!("One-way ANOVA of each metric across the levels of {}.", ctx.factor),
        &["Metric", "Test", "F", "df1", "df2", "p", "η²", "ω²", "APA"],
        &[l, l, r, r, r, r, r, r, l],
        rows,
        "Fisher: classical one-way ANOVA; Welch: Welch's ANOVA for unequal variances (no η², ω²: NA).",
    );
    Some(Section { heading: "One-way ANOVA", tables: vec![table] })
}
