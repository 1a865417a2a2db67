//! The per-level correlation kind of a within design
//! ([`crate::analysis::level_correlations`]): Pearson's r of two metrics
//! within one level of the within factor, one row per participant, with
//! the t test on n − 2 df and the Fisher-z interval (R's `cor.test` on the
//! level's rows), and p adjusted over the pair's levels when asked.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{ci, conf, count, has, of, p_cell, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed};
use crate::stats::correlation::Pearson;
use crate::stats::pairwise::PAdjust;

/// The `pearson_level` record: Pearson's r of `x` and `y` at one `level`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PearsonLevelRecord {
    /// The first variable.
    pub x: String,
    /// The second variable.
    pub y: String,
    /// The level of the within factor the rows are from.
    pub level: String,
    /// r, t, df, p, the interval and n (participants).
    #[serde(flatten)]
    pub result: Pearson,
    /// Confidence level of the interval.
    pub conf_level: f64,
    /// How `p_adj` adjusts p over the pair's levels; absent when not asked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adjust: Option<PAdjust>,
    /// p adjusted over the levels of the pair (the family is the pair's
    /// levels with a defined r); absent when not asked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_adj: Option<f64>,
}

impl KindRecord for PearsonLevelRecord {
    const KIND: &'static Kind = &PEARSON_LEVEL;
}

/// `r(df) = r, p = …` of one level.
fn apa(s: &Summary) -> String {
    format!("r({}) = {}, {}", fmt_fixed(s.df[0], 0), fmt_fixed(s.effect, 2), apa_p(s.p))
}

/// Pearson's r of a pair within one level of the within factor.
pub static PEARSON_LEVEL: Kind = Kind {
    name: "pearson_level",
    method: "Pearson's product-moment correlation within one level",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "r", field: "r" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["x", "y", "level"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<PearsonLevelRecord>,
};

/// The report's table of per-level correlations.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &PEARSON_LEVEL) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let adjust = of(records, &PEARSON_LEVEL).find_map(|x| x.fields.get("adjust").and_then(|a| a.as_str()));
    let rows = of(records, &PEARSON_LEVEL)
        .map(|x| {
            let mut row = vec![
                (ctx.metric)(x.text("x")),
                (ctx.metric)(x.text("y")),
                x.text("level").to_string(),
                count(x.num("n")),
                fmt_fixed(x.num("r"), 3),
                ci(x.num("ci_low"), x.num("ci_high")),
                fmt_fixed(x.num("df"), 0),
                p_cell(x.num("p")),
            ];
            if adjust.is_some() {
                row.push(p_cell(x.num("p_adj")));
            }
            row.push(apa(&PEARSON_LEVEL.summary_from(&x.fields)));
            row
        })
        .collect();
    let c = conf(records, &PEARSON_LEVEL);
    let ci_header = format!("{c} CI");
    let adjusted_header = adjust.map(|a| format!("p ({})", title(a)));
    let mut header = vec!["X", "Y", ctx.factor, "Participants", "r", ci_header.as_str(), "df", "p"];
    let mut align = vec![l, l, l, r, r, r, r, r];
    if let Some(h) = &adjusted_header {
        header.push(h);
        align.push(r);
    }
    header.push("APA");
    align.push(l);
    let table = KindTable::new(
        &["pearson_level"],
        format!("Per-level correlations: Pearson's r within each level of {}, one row per participant.", ctx.factor),
        &header,
        &align,
        rows,
        "Between-participant correlations at one level each (n = participants with both values there, \
         df = n − 2, Fisher-z interval); not the repeated-measures correlation r_rm, which is the \
         within-participant association across the levels.",
    );
    Some(Section { heading: "Per-level correlations", tables: vec![table] })
}

/// The adjustment's name as a table header says it ("Holm").
fn title(method: &str) -> String {
    let mut c = method.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}
