//! The paired t-test kind: two levels of a within factor compared on the
//! differences a − b of each participant, as R's `t.test(a, b, paired =
//! TRUE)` and pingouin's `ttest(a, b, paired=True)`: t = d̄ / (s_d / √n),
//! df = n − 1, the interval that of the mean difference; the effect size is
//! Cohen's d_z = d̄ / s_d with its large-sample interval (Hedges & Olkin
//! 1985), beside Hedges' g_av (Cumming 2012; pingouin's paired `hedges`).
//! With two levels the repeated-measures ANOVA's F is t² and its p the
//! same; it is reported only where asked for.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{at, conf, count, df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_t, fmt_fixed};
use crate::stats::ttest::{PairedEffectSizes, PairedT};

/// `t(df) = t, p = …`.
fn apa(s: &Summary) -> String {
    apa_t(s.statistic, s.df[0], s.p)
}

/// The paired t-test of a metric between the two levels of a within factor.
pub static PAIRED_T: Kind = Kind {
    name: "paired_t",
    method: "Paired t-test",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "d_z", field: "dz" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa),
    omnibus: true,
    read: typed::read::<PairedTRecord>,
};

/// The paired t-test of levels `a` and `b` of a metric: `{"test":
/// "paired_t", "metric", "a", "b", …the fields of [`PairedResult`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedTRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    #[serde(flatten)]
    pub result: PairedResult,
}

impl KindRecord for PairedTRecord {
    const KIND: &'static Kind = &PAIRED_T;
}

/// The fields of a `paired_t` record after `metric`, `a` and `b`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedResult {
    /// t = d̄ / (s_d / √n).
    pub t: f64,
    /// n − 1.
    pub df: f64,
    /// Two-sided p.
    pub p: f64,
    /// Mean of the differences a − b.
    pub mean_diff: f64,
    /// Lower limit of the interval of the mean difference.
    pub ci_low: f64,
    /// Upper limit.
    pub ci_high: f64,
    /// Standard deviation of the differences.
    pub sd_diff: f64,
    /// Standard error of the mean difference.
    pub se: f64,
    /// Cohen's d_z = d̄ / s_d.
    pub dz: f64,
    /// Lower limit of the interval of d_z.
    pub dz_ci_low: f64,
    /// Upper limit.
    pub dz_ci_high: f64,
    /// Hedges' g_av (the mean difference over the average SD of the two levels, corrected).
    pub g_av: f64,
    /// Mean at the first level.
    pub mean_a: f64,
    /// Mean at the second level.
    pub mean_b: f64,
    /// Participants (pairs).
    pub n: usize,
    /// Confidence level of both intervals.
    pub conf_level: f64,
}

impl PairedResult {
    /// The record fields of a test and its effect sizes, with the level means.
    pub fn new(t: &PairedT, e: &PairedEffectSizes, mean_a: f64, mean_b: f64) -> PairedResult {
        PairedResult {
            t: t.t,
            df: t.df,
            p: t.p,
            mean_diff: t.mean_diff,
            ci_low: t.ci_low,
            ci_high: t.ci_high,
            sd_diff: t.sd,
            se: t.se,
            dz: e.d_z,
            dz_ci_low: e.d_z_ci_low,
            dz_ci_high: e.d_z_ci_high,
            g_av: e.g_av,
            mean_a,
            mean_b,
            n: t.n,
            conf_level: t.conf_level,
        }
    }
}

/// The report's paired t-test table.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &PAIRED_T) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = of(records, &PAIRED_T)
        .map(|x| {
            let reference = x.num("sd_diff");
            vec![
                (ctx.metric)(x.text("metric")),
                format!("{} vs {}", x.text("a"), x.text("b")),
                count(x.num("n")),
                at(x.num("mean_a"), reference),
                at(x.num("mean_b"), reference),
                format!(
                    "{} [{}, {}]",
                    at(x.num("mean_diff"), reference),
                    at(x.num("ci_low"), reference),
                    at(x.num("ci_high"), reference)
                ),
                fmt_fixed(x.num("t"), 2),
                df_cell(x.num("df")),
                p_cell(x.num("p")),
                format!("{} [{}, {}]", stat(x.num("dz")), stat(x.num("dz_ci_low")), stat(x.num("dz_ci_high"))),
                stat(x.num("g_av")),
                apa_t(x.num("t"), x.num("df"), x.num("p")),
            ]
        })
        .collect();
    let c = conf(records, &PAIRED_T);
    let table = KindTable::new(
        &["paired_t"],
        format!("Paired t-tests of each metric between the two levels of {} (two-sided).", ctx.factor),
        &[
            "Metric",
            "Comparison",
            "n",
            "M, first",
            "M, second",
            &format!("Difference [{c} CI]"),
            "t",
            "df",
            "p",
            &format!("d_z [{c} CI]"),
            "g_av",
            "APA",
        ],
        &[l, l, r, r, r, r, r, r, r, r, r, l],
        rows,
        "Paired t-test on each participant's difference, first minus second level (R's t.test(paired = TRUE)). \
         d_z: mean difference over the SD of the differences; g_av: over the average SD of the two levels, \
         small-sample corrected (pingouin). The repeated-measures ANOVA of two levels is F = t² with the same p.",
    );
    Some(Section { heading: "Paired t-tests", tables: vec![table] })
}
