//! Two-sample t-test kinds: Welch's (unequal variances, Welch–Satterthwaite
//! df) and Student's (pooled variance), as R's `t.test(x, y, var.equal =
//! FALSE / TRUE)`. t = (x̄ − ȳ) / SE; the effect size is Hedges' g (Cohen's
//! d with the small-sample correction J = 1 − 3 / (4 df − 1); Hedges 1981),
//! the interval that of the difference of means.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{at, conf, df_cell, has, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_t, fmt_fixed};
use crate::stats::ttest::TwoSampleT;

/// A two-sample t-test of levels `a` and `b` of a metric: `{"test":
/// "welch_t" or "student_t", "metric", "a", "b", …the fields of
/// [`TwoSampleT`]…}`; `POOLED` says which (Student's pooled variance, or
/// Welch's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TTestRecord<const POOLED: bool> {
    pub metric: String,
    pub a: String,
    pub b: String,
    #[serde(flatten)]
    pub result: TwoSampleT,
}

/// Welch's t-test record.
pub type WelchTRecord = TTestRecord<false>;
/// Student's t-test record.
pub type StudentTRecord = TTestRecord<true>;

impl<const POOLED: bool> TTestRecord<POOLED> {
    /// The record's metric, levels and result.
    pub fn fields(&self) -> (&String, &String, &String, &TwoSampleT) {
        (&self.metric, &self.a, &self.b, &self.result)
    }
}

impl KindRecord for WelchTRecord {
    const KIND: &'static Kind = &WELCH_T;
}

impl KindRecord for StudentTRecord {
    const KIND: &'static Kind = &STUDENT_T;
}

/// `t(df) = t, p = …`.
fn apa(s: &Summary) -> String {
    apa_t(s.statistic, s.df[0], s.p)
}

/// Welch's two-sample t-test.
pub static WELCH_T: Kind = Kind {
    name: "welch_t",
    method: "Welch two-sample t-test",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "g", field: "hedges_g" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: Some("alternative"),
    identity: &["metric", "a", "b"],
    apa: Some(apa),
    omnibus: true,
    read: typed::read::<WelchTRecord>,
};

/// Student's (pooled-variance) two-sample t-test.
pub static STUDENT_T: Kind = Kind {
    name: "student_t",
    method: "Two-sample t-test (pooled variance)",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "g", field: "hedges_g" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: Some("alternative"),
    identity: &["metric", "a", "b"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<StudentTRecord>,
};

/// The report's t-test table: Welch's and Student's test of each metric.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &WELCH_T) && !has(records, &STUDENT_T) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = records
        .iter()
        .filter_map(|x| {
            let kind = if x.is(&WELCH_T) {
                "Welch"
            } else if x.is(&STUDENT_T) {
                "Student"
            } else {
                return None;
            };
            let r = x.num("sd_a").min(x.num("sd_b"));
            Some(vec![
                (ctx.metric)(x.text("metric")),
                kind.to_string(),
                format!("{} vs {}", x.text("a"), x.text("b")),
                format!("{} ({})", at(x.num("mean_a"), r), at(x.num("sd_a"), r)),
                format!("{} ({})", at(x.num("mean_b"), r), at(x.num("sd_b"), r)),
                format!("{} [{}, {}]", at(x.num("diff"), r), at(x.num("ci_low"), r), at(x.num("ci_high"), r)),
                fmt_fixed(x.num("t"), 2),
                df_cell(x.num("df")),
                p_cell(x.num("p")),
                stat(x.num("hedges_g")),
                apa_t(x.num("t"), x.num("df"), x.num("p")),
            ])
        })
        .collect();
    let c = conf(records, &WELCH_T);
    let table = KindTable::new(
        &["welch_t", "student_t"],
        format!("Two-sample t-tests of each metric between the levels of {} (two-sided).", ctx.factor),
        &[
            "Metric",
            "Test",
            "Comparison",
            "M (SD), first",
            "M (SD), second",
            &format!("Difference [{c} CI]"),
            "t",
            "df",
            "p",
            "Hedges' g",
            "APA",
        ],
        &[l, l, l, r, r, r, r, r, r, r, l],
        rows,
        "Welch: unequal variances (Welch–Satterthwaite df); Student: pooled variance. Difference: first minus second level.",
    );
    Some(Section { heading: "t-tests", tables: vec![table] })
}
