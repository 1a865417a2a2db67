//! The repeated-measures correlation kind (Bakdash & Marusich 2017; pingouin
//! `rm_corr`, R `rmcorr`): the common within-participant association of two
//! measures taken at every level, r_rm with df = N − n − 1 (N rows, n
//! participants), t = r √(df / (1 − r²)) and the Fisher-z interval of
//! [`crate::stats::rm_corr`]. In a within design it is the correlation
//! between metrics that respects the repeated measures; Pearson's r over
//! participant × level rows treats them as independent.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{ci, conf, count, has, of, p_cell, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed};
use crate::stats::rm_corr::RmCorr;

/// The repeated-measures correlation of `x` and `y`: `{"test": "rm_corr",
/// "x", "y", …the fields of [`RmCorr`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RmCorrRecord {
    pub x: String,
    pub y: String,
    #[serde(flatten)]
    pub result: RmCorr,
}

impl KindRecord for RmCorrRecord {
    const KIND: &'static Kind = &RM_CORR;
}

/// `r_rm(df) = r, p = …`.
fn apa(s: &Summary) -> String {
    format!("r_rm({}) = {}, {}", fmt_fixed(s.df[0], 0), fmt_fixed(s.effect, 2), apa_p(s.p))
}

/// The repeated-measures correlation of two metrics.
pub static RM_CORR: Kind = Kind {
    name: "rm_corr",
    method: "Repeated-measures correlation",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "r_rm", field: "r" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["x", "y"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<RmCorrRecord>,
};

/// The report's table of repeated-measures correlations.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &RM_CORR) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = of(records, &RM_CORR)
        .map(|x| {
            vec![
                (ctx.metric)(x.text("x")),
                (ctx.metric)(x.text("y")),
                count(x.num("n_subjects")),
                count(x.num("n")),
                fmt_fixed(x.num("r"), 3),
                ci(x.num("ci_low"), x.num("ci_high")),
                fmt_fixed(x.num("df"), 0),
                p_cell(x.num("p")),
                apa(&RM_CORR.summary_from(&x.fields)),
            ]
        })
        .collect();
    let c = conf(records, &RM_CORR);
    let table = KindTable::new(
        &["rm_corr"],
        format!("Repeated-measures correlations across the levels of {}.", ctx.factor),
        &["X", "Y", "Participants", "Rows", "r_rm", &format!("{c} CI"), "df", "p", "APA"],
        &[l, l, r, r, r, r, r, r, l],
        rows,
        "r_rm: the common within-participant correlation (Bakdash & Marusich 2017), df = rows − participants − 1; \
         it does not treat a participant's rows as independent, as Pearson's r over all rows does.",
    );
    Some(Section { heading: "Repeated-measures correlations", tables: vec![table] })
}
