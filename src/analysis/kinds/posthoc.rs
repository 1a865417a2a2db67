//! Post-hoc comparison kinds: one Tukey-adjusted pairwise comparison, on the
//! repeated-measures error term (within, as `emmeans(…, model =
//! "univariate")` with `adjust = "tukey"`) or Tukey HSD (between; Tukey–Kramer
//! for unequal n, as R's `TukeyHSD`). The statistic is the studentized range
//! q = |ȳ_a − ȳ_b| / SE · √2 with p_adj = P(Q(k, df) > q); the effect is the
//! difference of means a − b with its simultaneous interval.

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, of, p_cell, Align, KindTable, Section, TableContext};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed, sig};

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
};

/// The report's table of the Tukey-adjusted comparisons.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &TUKEY) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let rows = of(records, &TUKEY)
        .map(|x| {
            let se = x.num("se");
            vec![
                (ctx.metric)(x.text("metric")),
                format!("{} − {}", x.text("a"), x.text("b")),
                at(x.num("diff"), se),
                at(se, se),
                df_cell(x.num("df")),
                fmt_fixed(x.num("q"), 2),
                p_cell(x.num("p_adj")),
                format!("[{}, {}]", at(x.num("ci_low"), se), at(x.num("ci_high"), se)),
                sig(x.num("p_adj")).into(),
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
