//! Rank-test kinds, the alternatives of the parametric tests
//! ([`crate::analysis::nonparametric`] decides which run):
//!
//! - `friedman`: Friedman's χ² with the tie correction, df = k − 1, and
//!   Kendall's W = χ² / (n (k − 1)) (R `friedman.test`);
//! - `wilcoxon`: the signed-rank W+ (R's V) of a − b, exact without ties and
//!   zeros for n < 50, else the normal approximation with tie and continuity
//!   correction; the matched-pairs rank-biserial r = (W+ − W−)/(W+ + W−) and
//!   the Hodges–Lehmann pseudomedian with its interval (R `wilcox.test(a, b,
//!   paired = TRUE, conf.int = TRUE)`);
//! - `pairwise_wilcoxon`: the same on each pair of levels after Friedman's
//!   test, p adjusted by Holm's method over the pairs (R
//!   `pairwise.wilcox.test(paired = TRUE)`);
//! - `mann_whitney`: U of the first level (R's W), the rank-biserial r = 2A −
//!   1 with A = P(X > Y) + ½P(X = Y) (the common-language effect size) and
//!   the Hodges–Lehmann shift with its interval (R `wilcox.test(x, y,
//!   conf.int = TRUE)`);
//! - `kruskal`: H with the tie correction, df = k − 1, ε² = H (n + 1)/(n² − 1)
//!   (R `kruskal.test`); `dunn`: Dunn's z of the mean-rank difference with
//!   the tie-corrected variance, p Holm-adjusted (Dunn 1964);
//! - `cochran_q`: Cochran's Q of a binary metric, df = k − 1 (Cochran 1950);
//! - `mcnemar`: McNemar's test of a binary metric at two levels: the exact
//!   binomial test of the discordant pairs when there are fewer than 25 of
//!   them, else the continuity-corrected χ² (R `binom.test`, `mcnemar.test`);
//!   the effect is the odds ratio of the discordant pairs.

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed;
use super::Record;
use crate::analysis::nonpar_records::{
    CochranQRecord, DunnRecord, FriedmanRecord, KruskalRecord, MannWhitneyRecord, McNemarRecord,
    PairwiseWilcoxonRecord, SignedRankRecord,
};
use crate::stats::apa::{apa_f, apa_p, fmt_fixed, sig};

/// A correlation-like effect bounded by 1 in APA style: two decimals, no
/// leading zero (`.37`, `−.05`).
pub fn bounded(x: f64) -> String {
    let s = fmt_fixed(x, 2);
    s.replacen("0.", ".", 1)
}

/// A rank sum or U: whole numbers without decimals, halves with one.
pub fn rank_sum(x: f64) -> String {
    if x.is_finite() && x.fract() == 0.0 {
        fmt_fixed(x, 0)
    } else {
        fmt_fixed(x, 1)
    }
}

/// `χ²(3) = 9.12, p = .028, W = 0.20`.
fn apa_friedman(s: &Summary) -> String {
    format!("χ²({}) = {}, {}, W = {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p), fmt_fixed(s.effect, 2))
}

/// The Iman–Davenport F of a Friedman record, F = (n − 1)χ² / (n(k − 1) − χ²)
/// on k − 1 and (k − 1)(n − 1) df (Iman & Davenport 1980), in APA layout:
/// `F(3, 42) = 3.45, p = .024`; `None` for other records or when F is undefined.
fn iman_davenport(x: &Record) -> Option<String> {
    if !x.is(&FRIEDMAN) {
        return None;
    }
    let (f, p, n, k) = (x.num("iman_davenport_f"), x.num("iman_davenport_p"), x.num("n"), x.num("k"));
    if !f.is_finite() {
        return None;
    }
    Some(apa_f(f, k - 1.0, (k - 1.0) * (n - 1.0), p))
}

/// `V = 61.5, p = .034, r = .37`.
fn apa_wilcoxon(s: &Summary) -> String {
    format!("V = {}, {}, r = {}", rank_sum(s.statistic), apa_p(s.p), bounded(s.effect))
}

/// `V = 61.5, p(Holm) = .034, r = .37`.
fn apa_pairwise_wilcoxon(s: &Summary) -> String {
    format!("V = {}, {}, r = {}", rank_sum(s.statistic), apa_p(s.p).replacen('p', "p(Holm)", 1), bounded(s.effect))
}

/// `U = 61.5, p = .034, r = .37`.
fn apa_mann_whitney(s: &Summary) -> String {
    format!("U = {}, {}, r = {}", rank_sum(s.statistic), apa_p(s.p), bounded(s.effect))
}

/// `H(2) = 5.43, p = .066, ε² = 0.12`.
fn apa_kruskal(s: &Summary) -> String {
    format!("H({}) = {}, {}, ε² = {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p), fmt_fixed(s.effect, 2))
}

/// `z = 2.10, p(Holm) = .036`.
fn apa_dunn(s: &Summary) -> String {
    format!("z = {}, {}", fmt_fixed(s.statistic, 2), apa_p(s.p).replacen('p', "p(Holm)", 1))
}

/// `Q(2) = 6.20, p = .045`.
fn apa_cochran(s: &Summary) -> String {
    format!("Q({}) = {}, {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p))
}

/// `χ²(1) = 4.17, p = .041, OR = 3.00`.
fn apa_mcnemar(s: &Summary) -> String {
    let or = if s.effect.is_finite() { fmt_fixed(s.effect, 2) } else { "∞".into() };
    format!("χ²({}) = {}, {}, OR = {or}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p))
}

const HL_CI: Option<[&str; 2]> = Some(["hl_ci_low", "hl_ci_high"]);
const RBC: Option<Named> = Some(Named { label: "r", field: "rbc" });

/// Friedman's rank test of one metric over the within levels.
pub static FRIEDMAN: Kind = Kind {
    name: "friedman",
    method: "Friedman rank sum test",
    statistic: Some(Named { label: "χ²", field: "chi2" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "W", field: "kendall_w" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric"],
    apa: Some(apa_friedman),
    omnibus: false,
    read: typed::read::<FriedmanRecord>,
};

/// Wilcoxon's signed-rank test of two within levels.
pub static WILCOXON: Kind = Kind {
    name: "wilcoxon",
    method: "Wilcoxon signed rank test (paired)",
    statistic: Some(Named { label: "V", field: "w_plus" }),
    df: &[],
    p: Some("p"),
    effect: RBC,
    ci: HL_CI,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_wilcoxon),
    omnibus: false,
    read: typed::read::<SignedRankRecord>,
};

/// One pairwise signed-rank test after Friedman's, Holm-adjusted.
pub static PAIRWISE_WILCOXON: Kind = Kind {
    name: "pairwise_wilcoxon",
    method: "Pairwise Wilcoxon signed rank tests (paired), Holm-adjusted",
    statistic: Some(Named { label: "V", field: "w_plus" }),
    df: &[],
    p: Some("p_adj"),
    effect: RBC,
    ci: HL_CI,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_pairwise_wilcoxon),
    omnibus: false,
    read: typed::read::<PairwiseWilcoxonRecord>,
};

/// The Mann–Whitney U test of two between levels.
pub static MANN_WHITNEY: Kind = Kind {
    name: "mann_whitney",
    method: "Wilcoxon rank sum test (Mann–Whitney U)",
    statistic: Some(Named { label: "U", field: "u" }),
    df: &[],
    p: Some("p"),
    effect: RBC,
    ci: HL_CI,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_mann_whitney),
    omnibus: false,
    read: typed::read::<MannWhitneyRecord>,
};

/// The Kruskal–Wallis H test of a between factor.
pub static KRUSKAL: Kind = Kind {
    name: "kruskal",
    method: "Kruskal–Wallis rank sum test",
    statistic: Some(Named { label: "H", field: "H" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "ε²", field: "eps_sq" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric"],
    apa: Some(apa_kruskal),
    omnibus: false,
    read: typed::read::<KruskalRecord>,
};

/// One of Dunn's pairwise comparisons after Kruskal–Wallis, Holm-adjusted.
pub static DUNN: Kind = Kind {
    name: "dunn",
    method: "Dunn's pairwise comparisons of mean ranks, Holm-adjusted",
    statistic: Some(Named { label: "z", field: "z" }),
    df: &[],
    p: Some("p_adj"),
    effect: None,
    ci: None,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_dunn),
    omnibus: false,
    read: typed::read::<DunnRecord>,
};

/// Cochran's Q test of a binary metric over within levels.
pub static COCHRAN_Q: Kind = Kind {
    name: "cochran_q",
    method: "Cochran's Q test",
    statistic: Some(Named { label: "Q", field: "Q" }),
    df: &["df"],
    p: Some("p"),
    effect: None,
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric"],
    apa: Some(apa_cochran),
    omnibus: false,
    read: typed::read::<CochranQRecord>,
};

/// McNemar's test of a binary metric at two within levels.
pub static MCNEMAR: Kind = Kind {
    name: "mcnemar",
    method: "McNemar's test (exact binomial below 25 discordant pairs)",
    statistic: Some(Named { label: "χ²", field: "chi2" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "OR", field: "odds_ratio" }),
    ci: None,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "a", "b"],
    apa: Some(apa_mcnemar),
    omnibus: false,
    read: typed::read::<McNemarRecord>,
};

/// An APA cell of a record of a registered kind.
fn apa_of(x: &Record) -> String {
    x.summary().and_then(|s| s.apa()).unwrap_or_default()
}

/// `[lo, hi]` of a Hodges–Lehmann interval (one-sided limits are `null`).
fn hl(x: &Record) -> String {
    let (e, lo, hi) = (x.num("hl_estimate"), x.num("hl_ci_low"), x.num("hl_ci_high"));
    if !e.is_finite() {
        return "NA".into();
    }
    let r = if e != 0.0 { e } else { hi - lo };
    format!("{} [{}, {}]", at(e, r), at(lo, r), at(hi, r))
}

/// The report's tables of the rank tests: the omnibus tests (Friedman,
/// Kruskal–Wallis, Cochran's Q), the two-level tests (Wilcoxon,
/// Mann–Whitney) and the pairwise comparisons (Wilcoxon, Dunn).
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    let kinds = [&FRIEDMAN, &KRUSKAL, &COCHRAN_Q, &MCNEMAR, &WILCOXON, &MANN_WHITNEY, &PAIRWISE_WILCOXON, &DUNN];
    if !kinds.iter().any(|k| has(records, k)) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    let omnibus: Vec<Vec<String>> = records
        .iter()
        .filter(|x| x.is(&FRIEDMAN) || x.is(&KRUSKAL) || x.is(&COCHRAN_Q))
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let name = if x.is(&FRIEDMAN) {
                "Friedman"
            } else if x.is(&KRUSKAL) {
                "Kruskal–Wallis"
            } else {
                "Cochran's Q"
            };
            vec![
                (ctx.metric)(x.text("metric")),
                name.to_string(),
                fmt_fixed(s.statistic, 2),
                df_cell(s.df[0]),
                p_cell(s.p),
                if s.effect.is_finite() {
                    format!("{} = {}", s.kind.effect.map_or("", |e| e.label), stat(s.effect))
                } else {
                    "—".into()
                },
                iman_davenport(x).unwrap_or_else(|| "—".into()),
                match iman_davenport(x) {
                    Some(id) => format!("{}; {id}", apa_of(x)),
                    None => apa_of(x),
                },
            ]
        })
        .collect();
    if !omnibus.is_empty() {
        tables.push(KindTable::new(
            &["friedman", "kruskal", "cochran_q"],
            format!("Rank tests of each metric over the levels of {}.", ctx.factor),
            &["Metric", "Test", "Statistic", "df", "p", "Effect size", "Iman–Davenport F", "APA"],
            &[l, l, r, r, r, r, r, l],
            omnibus,
            "Friedman: χ² with the tie correction, W Kendall's coefficient of concordance, and the Iman–Davenport \
             F = (n − 1)χ² / (n(k − 1) − χ²) on k − 1 and (k − 1)(n − 1) df (less conservative than χ²); \
             Kruskal–Wallis: H with the tie correction, ε² = H(n + 1)/(n² − 1); Cochran's Q for a binary (0/1) \
             metric.",
        ));
    }
    if let Some(t) = mcnemar_table(records, ctx) {
        tables.push(t);
    }
    let two: Vec<Vec<String>> = records
        .iter()
        .filter(|x| x.is(&WILCOXON) || x.is(&MANN_WHITNEY))
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let within = x.is(&WILCOXON);
            vec![
                (ctx.metric)(x.text("metric")),
                if within { "Wilcoxon signed-rank" } else { "Mann–Whitney" }.to_string(),
                format!("{} vs {}", x.text("a"), x.text("b")),
                format!("{} = {}", if within { "V" } else { "U" }, rank_sum(s.statistic)),
                stat(x.num("z")),
                p_cell(s.p),
                x.text("method").to_string(),
                bounded(s.effect),
                hl(x),
                apa_of(x),
            ]
        })
        .collect();
    if !two.is_empty() {
        tables.push(KindTable::new(
            &["wilcoxon", "mann_whitney"],
            format!("Rank tests of each metric between two levels of {} (two-sided).", ctx.factor),
            &["Metric", "Test", "Comparison", "Statistic", "z", "p", "Method", "r", "Hodges–Lehmann [95 % CI]", "APA"],
            &[l, l, l, r, r, r, l, r, r, l],
            two,
            "V: sum of the ranks of the positive differences first − second (R's V); U: Mann–Whitney U of the first \
             level (R's W); exact: the exact null distribution (no ties or zeros, n < 50), approx: the normal \
             approximation with tie and continuity correction; r: rank-biserial correlation; Hodges–Lehmann: the \
             pseudomedian of the differences (paired) or the location shift first − second.",
        ));
    }
    let pairs: Vec<Vec<String>> = records
        .iter()
        .filter(|x| x.is(&PAIRWISE_WILCOXON) || x.is(&DUNN))
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let wilcoxon = x.is(&PAIRWISE_WILCOXON);
            vec![
                (ctx.metric)(x.text("metric")),
                if wilcoxon { "Wilcoxon signed-rank" } else { "Dunn" }.to_string(),
                format!("{} − {}", x.text("a"), x.text("b")),
                if wilcoxon {
                    format!("V = {}", rank_sum(s.statistic))
                } else {
                    format!("z = {}", fmt_fixed(s.statistic, 2))
                },
                p_cell(x.num("p")),
                p_cell(s.p),
                if wilcoxon { bounded(s.effect) } else { "—".into() },
                sig(s.p).into(),
            ]
        })
        .collect();
    if !pairs.is_empty() {
        tables.push(KindTable::new(
            &["pairwise_wilcoxon", "dunn"],
            "Pairwise rank comparisons of the levels (Holm-adjusted).",
            &["Metric", "Test", "Comparison", "Statistic", "p", "p (Holm)", "r", "Sig."],
            &[l, l, l, r, r, r, r, l],
            pairs,
            if ctx.within {
                "Within design: Wilcoxon signed-rank tests of each pair of levels after Friedman's test; r: rank-biserial correlation."
            } else {
                "Between design: Dunn's z of the difference of mean ranks (pooled ranks, tie-corrected variance) after the Kruskal–Wallis test."
            },
        ));
    }
    Some(Section { heading: "Rank tests (nonparametric)", tables })
}

/// McNemar's test of each binary metric between the two levels.
fn mcnemar_table(records: &[Record], ctx: &TableContext) -> Option<KindTable> {
    let (l, r) = (Align::Left, Align::Right);
    let rows: Vec<Vec<String>> = records
        .iter()
        .filter(|x| x.is(&MCNEMAR))
        .map(|x| {
            let s = x.summary().expect("a registered kind");
            let or = x.num("odds_ratio");
            vec![
                (ctx.metric)(x.text("metric")),
                format!("{} vs {}", x.text("a"), x.text("b")),
                fmt_fixed(x.num("n10"), 0),
                fmt_fixed(x.num("n01"), 0),
                fmt_fixed(s.statistic, 2),
                p_cell(x.num("p_chi2")),
                p_cell(x.num("p_exact")),
                x.text("method").to_string(),
                if or.is_finite() { fmt_fixed(or, 2) } else { "∞".into() },
                apa_of(x),
            ]
        })
        .collect();
    (!rows.is_empty()).then(|| {
        KindTable::new(
            &["mcnemar"],
            format!("McNemar's test of each binary (0/1) metric between the two levels of {}.", ctx.factor),
            &["Metric", "Comparison", "1→0", "0→1", "χ²", "p (χ²)", "p (exact)", "Method", "OR", "APA"],
            &[l, l, r, r, r, r, r, l, r, l],
            rows,
            "1→0, 0→1: the discordant pairs (1 at the first level and 0 at the second, and the reverse); χ² with the \
             continuity correction (R's mcnemar.test); exact: the binomial test of the discordant pairs (R's \
             binom.test), the reported p when there are fewer than 25 of them; OR: the odds ratio of the discordant \
             pairs (1→0)/(0→1).",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apa_layout() {
        let mut s = Summary {
            kind: &FRIEDMAN,
            statistic: 9.1234,
            df: [3.0, f64::NAN],
            df_len: 1,
            p: 0.0281,
            effect: 0.2031,
            ci: [f64::NAN; 2],
        };
        assert_eq!(s.apa().unwrap(), "χ²(3) = 9.12, p = .028, W = 0.20");
        s.kind = &MANN_WHITNEY;
        s.statistic = 61.5;
        s.p = 0.034;
        s.effect = 0.3712;
        assert_eq!(s.apa().unwrap(), "U = 61.5, p = .034, r = .37");
        s.effect = -0.05;
        s.statistic = 12.0;
        s.kind = &WILCOXON;
        assert_eq!(s.apa().unwrap(), "V = 12, p = .034, r = \u{2212}.05");
        s.kind = &DUNN;
        s.statistic = 2.1;
        assert_eq!(s.apa().unwrap(), "z = 2.10, p(Holm) = .034");
    }
}
