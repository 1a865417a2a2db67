//! Post-hoc comparison kinds: one Tukey-adjusted pairwise comparison, on the
//! repeated-measures error term (within, as `emmeans(…, model =
//! "univariate")` with `adjust = "tukey"`) or Tukey HSD (between; Tukey–Kramer
//! for unequal n, as R's `TukeyHSD`). The statistic is the studentized range
//! q = |ȳ_a − ȳ_b| / SE · √2 with p_adj = P(Q(k, df) > q); the effect is the
//! difference of means a − b with its simultaneous interval.

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, p_cell, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::data::Design;
use crate::stats::apa::{apa_p, fmt_fixed, sig};

/// One Tukey-adjusted comparison of levels `a` and `b` of a metric:
/// `{"test": "tukey", "metric", "design", "a", "b", "diff" (a − b), "se",
/// "df", "q", "p_adj", "ci_low", "ci_high"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TukeyRecord {
    pub metric: String,
    /// Whether the levels are within (the repeated-measures error term) or
    /// between participants (Tukey HSD).
    pub design: Design,
    pub a: String,
    pub b: String,
    pub diff: f64,
    pub se: f64,
    pub df: f64,
    pub q: f64,
    pub p_adj: f64,
    pub ci_low: f64,
    pub ci_high: f64,
}

impl KindRecord for TukeyRecord {
    const KIND: &'static Kind = &TUKEY;
}

/// `q(df) = q, p(Tukey) = …`.
fn apa(s: &Summary) -> String {
    let df = if (s.df[0] - s.df[0].round()).abs() < 1e-8 { fmt_fixed(s.df[0], 0) } else { fmt_fixed(s.df[0], 2) };
    let p = apa_p(s.p);
    format!("q({df}) = {}, {}", fmt_fixed(s.statistic, 2), p.replacen('p', "p(Tukey)", 1))
}

/// One Tukey-adjusted pairwise comparison of two levels.
pub static TUKEY: Kind = Kind {
    name: "tukey",
    method: "Tukey-adjusted pairwise comparison",
    statistic: Some(Named { label: "q", field: "q" }),
    df: &["df"],
    p: Some("p_adj"),
    effect: Some(Named { label: "difference", field: "diff" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "effect", "a", "b", "by"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<TukeyRecord>,
};

/// The report's table of the Tukey-adjusted comparisons.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &TUKEY) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = records
        .iter()
        .filter_map(Record::get::<TukeyRecord>)
        .map(|x| {
            let se = x.se;
            vec![
                (ctx.metric)(&x.metric),
                format!("{} − {}", x.a, x.b),
                at(x.diff, se),
                at(se, se),
                df_cell(x.df),
                fmt_fixed(x.q, 2),
                p_cell(x.p_adj),
                format!("[{}, {}]", at(x.ci_low, se), at(x.ci_high, se)),
                sig(x.p_adj).into(),
            ]
        })
        .collect();
    let table = KindTable::new(
        &["tukey"],
        "Tukey-adjusted pairwise comparisons of the levels.",
        &["Metric", "Comparison", "Difference", "SE", "df", "q", "p (Tukey)", "95 % CI", "Sig."],
        &[l, l, r, r, r, r, r, r, l],
        rows,
        if ctx.within {
            "Within design: on the repeated-measures error term (as emmeans with model = \"univariate\"); q: studentized range statistic."
        } else {
            "Between design: Tukey HSD (Tukey–Kramer for unequal n); q: studentized range statistic."
        },
    );
    Some(Section { heading: "Tukey-adjusted pairwise comparisons", tables: vec![table] })
}
