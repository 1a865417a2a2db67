//! Kinds of the assumption checks beside the parametric tests
//! ([`crate::analysis::assumptions`] decides what they are run on):
//!
//! - `shapiro`: the Shapiro–Wilk W with Royston's p (R `shapiro.test`), of
//!   the residuals at one level (`of = "residuals"`) or of the paired
//!   differences of two within levels (`of = "differences"`);
//! - `levene`: Levene's test (`center = "mean"`, Levene 1960) and the
//!   Brown–Forsythe test (`center = "median"`, Brown & Forsythe 1974): the
//!   one-way ANOVA F of the absolute deviations from the group centres (R
//!   `car::leveneTest(center = mean / median)`);
//! - `games_howell`: the Games–Howell pairwise comparisons for unequal
//!   variances, t = (ȳ_a − ȳ_b)/√(s²_a/n_a + s²_b/n_b) with the
//!   Welch–Satterthwaite df and p_adj from the studentized range at q = √2 |t|
//!   (Games & Howell 1976; pingouin `pairwise_gameshowell`), the post-hoc
//!   test that goes with Welch's ANOVA.

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed;
use super::Record;
use crate::analysis::nonpar_records::{GamesHowellRecord, LeveneRecord, ShapiroRecord};
use crate::stats::apa::{apa_f, apa_p, apa_t, fmt_fixed, sig};

/// `W = 0.93, p = .210`.
fn apa_shapiro(s: &Summary) -> String {
    format!("W = {}, {}", fmt_fixed(s.statistic, 2), apa_p(s.p))
}

/// `F(2, 27) = 1.20, p = .317`.
fn apa_levene(s: &Summary) -> String {
    apa_f(s.statistic, s.df[0], s.df[1], s.p)
}

/// `t(17.32) = 2.10, p(Games–Howell) = .036`.
fn apa_games_howell(s: &Summary) -> String {
    apa_t(s.statistic, s.df[0], s.p).replacen(", p", ", p(Games–Howell)", 1)
}

/// The Shapiro–Wilk test of normality.
pub static SHAPIRO: Kind = Kind {
    name: "shapiro",
    method: "Shapiro–Wilk normality test",
    statistic: Some(Named { label: "W", field: "W" }),
    df: &[],
    p: Some("p"),
    effect: None,
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "level"],
    apa: Some(apa_shapiro),
    omnibus: false,
    read: typed::read::<ShapiroRecord>,
};

/// Levene's and the Brown–Forsythe test of equal variances.
pub static LEVENE: Kind = Kind {
    name: "levene",
    method: "Levene's test of equal variances (center mean: Levene; median: Brown–Forsythe)",
    statistic: Some(Named { label: "F", field: "F" }),
    df: &["df1", "df2"],
    p: Some("p"),
    effect: None,
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "center"],
    apa: Some(apa_levene),
    omnibus: false,
    read: typed::read::<LeveneRecord>,
};

/// One Games–Howell pairwise comparison.
pub static GAMES_HOWELL: Kind = Kind {
    name: "games_howell",
    method: "Games–Howell pairwise comparison (unequal variances)",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p_adj"),
    effect: Some(Named { label: "difference", field: "diff" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_games_howell),
    omnibus: false,
    read: typed::read::<GamesHowellRecord>,
};

/// The report's tables of the assumption checks and the Games–Howell comparisons.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if ![&SHAPIRO, &LEVENE, &GAMES_HOWELL].iter().any(|k| has(records, k)) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    let apa = |x: &Record| x.summary().and_then(|s| s.apa()).unwrap_or_default();
    let shapiro: Vec<Vec<String>> = of(records, &SHAPIRO)
        .map(|x| {
            vec![
                (ctx.metric)(x.text("metric")),
                x.text("level").to_string(),
                x.text("of").to_string(),
                fmt_fixed(x.num("n"), 0),
                fmt_fixed(x.num("W"), 3),
                p_cell(x.num("p")),
                apa(x),
            ]
        })
        .collect();
    if !shapiro.is_empty() {
        tables.push(KindTable::new(
            &["shapiro"],
            "Shapiro–Wilk tests of normality.",
            &["Metric", "Level", "Of", "n", "W", "p", "APA"],
            &[l, l, l, r, r, r, l],
            shapiro,
            if ctx.within {
                "Within design: for two levels the paired differences first − second (the paired test's assumption); \
                 for more, the residuals of the additive participant + level model at each level."
            } else {
                "Between design: the residuals (values minus the level mean) at each level."
            },
        ));
    }
    let levene: Vec<Vec<String>> = of(records, &LEVENE)
        .map(|x| {
            let median = x.text("center") == "median";
            vec![
                (ctx.metric)(x.text("metric")),
                if median { "Brown–Forsythe (median)" } else { "Levene (mean)" }.to_string(),
                fmt_fixed(x.num("F"), 2),
                df_cell(x.num("df1")),
                df_cell(x.num("df2")),
                p_cell(x.num("p")),
                apa(x),
            ]
        })
        .collect();
    if !levene.is_empty() {
        tables.push(KindTable::new(
            &["levene"],
            format!("Tests of equal variances across the levels of {}.", ctx.factor),
            &["Metric", "Test", "F", "df1", "df2", "p", "APA"],
            &[l, l, r, r, r, r, l],
            levene,
            "The one-way ANOVA of the absolute deviations from the level means (Levene) or medians (Brown–Forsythe).",
        ));
    }
    let gh: Vec<Vec<String>> = of(records, &GAMES_HOWELL)
        .map(|x| {
            let se = x.num("se");
            vec![
                (ctx.metric)(x.text("metric")),
                format!("{} − {}", x.text("a"), x.text("b")),
                at(x.num("diff"), se),
                at(se, se),
                df_cell(x.num("df")),
                fmt_fixed(x.num("t"), 2),
                p_cell(x.num("p_adj")),
                format!("[{}, {}]", at(x.num("ci_low"), se), at(x.num("ci_high"), se)),
                stat(x.num("hedges_g")),
                sig(x.num("p_adj")).into(),
            ]
        })
        .collect();
    if !gh.is_empty() {
        tables.push(KindTable::new(
            &["games_howell"],
            "Games–Howell pairwise comparisons of the levels (unequal variances).",
            &["Metric", "Comparison", "Difference", "SE", "df", "t", "p (adj.)", "95 % CI", "Hedges' g", "Sig."],
            &[l, l, r, r, r, r, r, r, r, l],
            gh,
            "Welch–Satterthwaite df per pair; p and the simultaneous interval from the studentized range (Games & Howell 1976).",
        ));
    }
    Some(Section { heading: "Assumption checks", tables })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apa_layout() {
        let s = Summary {
            kind: &SHAPIRO,
            statistic: 0.9312,
            df: [f64::NAN; 2],
            df_len: 0,
            p: 0.21,
            effect: f64::NAN,
            ci: [f64::NAN; 2],
        };
        assert_eq!(s.apa().unwrap(), "W = 0.93, p = .210");
        let g = Summary { kind: &GAMES_HOWELL, statistic: 2.1, df: [17.321, f64::NAN], df_len: 1, p: 0.036, ..s };
        assert_eq!(g.apa().unwrap(), "t(17.32) = 2.10, p(Games–Howell) = .036");
    }
}
