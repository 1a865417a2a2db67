//! Factorial-design kinds: one effect of a factorial ANOVA
//! (`factorial_anova`: F = MS_effect / MS_error of its stratum, type III sums
//! of squares by default, with Mauchly's test and the Greenhouse–Geisser and
//! Huynh–Feldt corrections for effects with a within part, as
//! `afex::aov_ez`), an estimated marginal mean (`emmean`) and a pairwise
//! contrast of marginal means (`emmeans_contrast`: t = estimate / SE on the
//! model's df, p adjusted by Tukey, Holm or Bonferroni within its family, as
//! `emmeans` + `pairs`).
//!
//! The kind's p-value of a `factorial_anova` record is the uncorrected `p`
//! (every effect has one); the report's ANOVA table prints the
//! Greenhouse–Geisser df and p of effects with a within part beside it.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::contract::{Kind, Named, Summary};
use super::table::{at, df_cell, has, of, p_cell, stat, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::analysis::factorial::{EmmContrastRow, EmmeanRow, FactorialAnovaRow};
use crate::stats::apa::{apa_f, apa_p, fmt_fixed, sig};

/// One effect of a factorial ANOVA of a metric: `{"test":
/// "factorial_anova", "metric", …the fields of [`FactorialAnovaRow`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorialAnovaRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: FactorialAnovaRow,
}

impl KindRecord for FactorialAnovaRecord {
    const KIND: &'static Kind = &FACTORIAL_ANOVA;
}

/// One estimated marginal mean of a metric: `{"test": "emmean", "metric",
/// …the fields of [`EmmeanRow`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmmeanRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: EmmeanRow,
}

impl KindRecord for EmmeanRecord {
    const KIND: &'static Kind = &EMMEAN;
}

/// One pairwise contrast of marginal means of a metric: `{"test":
/// "emmeans_contrast", "metric", …the fields of [`EmmContrastRow`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmmeansContrastRecord {
    pub metric: String,
    #[serde(flatten)]
    pub result: EmmContrastRow,
}

impl KindRecord for EmmeansContrastRecord {
    const KIND: &'static Kind = &EMMEANS_CONTRAST;
}

fn apa_anova(s: &Summary) -> String {
    apa_f(s.statistic, s.df[0], s.df[1], s.p)
}

fn apa_contrast(s: &Summary) -> String {
    format!("t({}) = {}, {}", df_cell(s.df[0]), fmt_fixed(s.statistic, 2), apa_p(s.p).replacen('p', "p(adj.)", 1))
}

/// One effect (main effect or interaction) of a factorial ANOVA.
pub static FACTORIAL_ANOVA: Kind = Kind {
    name: "factorial_anova",
    method:
        "Factorial ANOVA (univariate approach to repeated measures, type III sums of squares unless type II was asked)",
    statistic: Some(Named { label: "F", field: "F" }),
    df: &["df1", "df2"],
    p: Some("p"),
    effect: Some(Named { label: "η²G", field: "generalized_eta_sq" }),
    ci: None,
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect"],
    apa: Some(apa_anova),
    omnibus: false,
    read: typed::read::<FactorialAnovaRecord>,
};

/// One estimated marginal mean.
pub static EMMEAN: Kind = Kind {
    name: "emmean",
    method: "Estimated marginal mean (equal weights over the cells, as emmeans)",
    statistic: None,
    df: &["df"],
    p: None,
    effect: Some(Named { label: "mean", field: "emmean" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: None,
    alternative_field: None,
    identity: &["metric", "effect", "by", "level"],
    apa: None,
    omnibus: false,
    read: typed::read::<EmmeanRecord>,
};

/// One pairwise contrast of estimated marginal means.
pub static EMMEANS_CONTRAST: Kind = Kind {
    name: "emmeans_contrast",
    method: "Pairwise contrast of estimated marginal means, adjusted for multiplicity within its family",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p_adj"),
    effect: Some(Named { label: "difference", field: "estimate" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["metric", "effect", "by", "a", "b"],
    apa: Some(apa_contrast),
    omnibus: false,
    read: typed::read::<EmmeansContrastRecord>,
};

/// `factor = level, …` of a record's `by` object (empty for a main effect).
pub fn by_text(record: &Record) -> String {
    match record.fields.get("by") {
        Some(Value::Object(map)) => {
            map.iter().map(|(k, v)| format!("{k} = {}", v.as_str().unwrap_or_default())).collect::<Vec<_>>().join(", ")
        }
        _ => String::new(),
    }
}

/// Whether the record's effect has a within part with a sphericity test.
fn has_mauchly(x: &Record) -> bool {
    x.fields.get("mauchly_w").is_some_and(|v| !v.is_null())
}

/// The metrics of the records of `kind`, in order of first appearance.
fn metrics_of(records: &[Record], kind: &Kind) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for x in of(records, kind) {
        if !out.iter().any(|m| m == x.text("metric")) {
            out.push(x.text("metric").to_string());
        }
    }
    out
}

/// The covariates (name, value the means are adjusted to) of an ANCOVA of
/// `metric`, read from its marginal means (`adjusted_for`); empty otherwise.
/// In the order of their rows in the ANOVA table (the plan's order).
fn covariates_of(records: &[Record], metric: &str) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = of(records, &EMMEAN)
        .find(|x| x.text("metric") == metric)
        .and_then(|x| x.fields.get("adjusted_for"))
        .and_then(|v| v.as_object())
        .map(|o| o.iter().map(|(k, v)| (k.clone(), v.as_f64().unwrap_or(f64::NAN))).collect())
        .unwrap_or_default();
    let row =
        |name: &str| of(records, &FACTORIAL_ANOVA).position(|x| x.text("metric") == metric && x.text("effect") == name);
    out.sort_by_key(|(name, _)| row(name));
    out
}

/// `pre, age` of the covariates.
fn covariate_names(covariates: &[(String, f64)]) -> String {
    covariates.iter().map(|(c, _)| c.as_str()).collect::<Vec<_>>().join(", ")
}

/// The report's factorial section: per metric the ANOVA table in APA layout,
/// the sphericity tests of the within effects, the marginal means and the
/// pairwise contrasts.
pub fn tabulate(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &FACTORIAL_ANOVA) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    for metric in metrics_of(records, &FACTORIAL_ANOVA) {
        let recs: Vec<&Record> = of(records, &FACTORIAL_ANOVA).filter(|x| x.text("metric") == metric).collect();
        let ss_type = recs.first().map(|x| x.num("ss_type")).unwrap_or(3.0);
        let rows = recs
            .iter()
            .map(|x| {
                let corrected = x.fields.contains_key("p_gg");
                let (df1, df2, p) = if corrected {
                    (x.num("df1_gg"), x.num("df2_gg"), x.num("p_gg"))
                } else {
                    (x.num("df1"), x.num("df2"), x.num("p"))
                };
                vec![
                    x.text("effect").to_string(),
                    format!("({}, {})", df_cell(df1), df_cell(df2)),
                    stat(x.num("mse")),
                    fmt_fixed(x.num("F"), 2),
                    stat(x.num("generalized_eta_sq")),
                    p_cell(p),
                    sig(p).into(),
                ]
            })
            .collect();
        let covariates = covariates_of(records, &metric);
        let (kind, with) = if covariates.is_empty() {
            ("ANOVA", String::new())
        } else {
            ("ANCOVA", format!("; covariates {} entered additively", covariate_names(&covariates)))
        };
        tables.push(KindTable::new(
            &["factorial_anova"],
            format!(
                "{kind} of {} ({} design, type {} sums of squares{with}).",
                (ctx.metric)(&metric),
                ctx.factor,
                if ss_type == 2.0 { "II" } else { "III" }
            ),
            &["Effect", "df", "MSE", "F", "η²G", "p", "Sig."],
            &[l, r, r, r, r, r, l],
            rows,
            "df and p of effects with a within-subject part are Greenhouse–Geisser corrected (afex's default); \
             the uncorrected and Huynh–Feldt values are in results.json. MSE: mean square of the effect's error \
             term. η²G: generalised eta squared. Sig.: * p < .05, ** p < .01, *** p < .001, ns not significant.",
        ));
    }
    let rows: Vec<Vec<String>> = of(records, &FACTORIAL_ANOVA)
        .filter(|x| has_mauchly(x))
        .map(|x| {
            vec![
                (ctx.metric)(x.text("metric")),
                x.text("effect").to_string(),
                stat(x.num("mauchly_w")),
                p_cell(x.num("mauchly_p")),
                stat(x.num("eps_gg")),
                stat(x.num("eps_hf")),
                apa_f(x.num("F"), x.num("df1"), x.num("df2"), x.num("p")),
                p_cell(x.num("p_gg")),
                p_cell(x.num("p_hf")),
            ]
        })
        .collect();
    if !rows.is_empty() {
        tables.push(KindTable::new(
            &["factorial_anova"],
            "Sphericity of the within-subject effects with more than one df, and the corrected tests.",
            &[
                "Metric",
                "Effect",
                "Mauchly W",
                "p (Mauchly)",
                "ε (GG)",
                "ε (HF)",
                "Uncorrected test",
                "p (GG)",
                "p (HF)",
            ],
            &[l, l, r, r, r, r, l, r, r],
            rows,
            "Mauchly's test of sphericity; where it rejects (p < .05), read the Greenhouse–Geisser (GG) or \
             Huynh–Feldt (HF) corrected p. ε (HF) as computed (it may exceed 1); the HF df and p use it capped at 1.",
        ));
    }
    if has(records, &EMMEAN) {
        let model = of(records, &EMMEAN).next().map(|x| x.text("model").to_string()).unwrap_or_default();
        let first = of(records, &EMMEAN).next().map(|x| x.text("metric").to_string()).unwrap_or_default();
        let covariates = covariates_of(records, &first);
        let adjusted = if covariates.is_empty() {
            String::new()
        } else {
            format!(", adjusted to the covariates' means ({})", covariate_names(&covariates))
        };
        let rows = of(records, &EMMEAN)
            .map(|x| {
                let se = x.num("se");
                vec![
                    (ctx.metric)(x.text("metric")),
                    x.text("effect").to_string(),
                    x.text("level").to_string(),
                    at(x.num("emmean"), se),
                    at(se, se),
                    df_cell(x.num("df")),
                    format!("[{}, {}]", at(x.num("ci_low"), se), at(x.num("ci_high"), se)),
                ]
            })
            .collect();
        tables.push(KindTable::new(
            &["emmean"],
            format!("Estimated marginal means of each factor, averaged over the others{adjusted} ({model} model)."),
            &["Metric", "Factor", "Level", "Mean", "SE", "df", "95 % CI"],
            &[l, l, l, r, r, r, r],
            rows,
            &if covariates.is_empty() {
                "Equally weighted means of the cell means (emmeans' default); the cell means are under Descriptive \
                 statistics."
                    .to_string()
            } else {
                let at: Vec<String> = covariates.iter().map(|(c, x)| format!("{c} = {}", stat(*x))).collect();
                format!(
                    "Equally weighted means of the adjusted cell means, each cell's mean predicted at {} (the \
                     covariates' means; emmeans' reference grid); the unadjusted cell means are under Descriptive \
                     statistics.",
                    at.join(", ")
                )
            },
        ));
    }
    for metric in metrics_of(records, &EMMEANS_CONTRAST) {
        let recs: Vec<&Record> = of(records, &EMMEANS_CONTRAST).filter(|x| x.text("metric") == metric).collect();
        let (model, adjust) =
            recs.first().map(|x| (x.text("model").to_string(), x.text("adjust").to_string())).unwrap_or_default();
        let rows = recs
            .iter()
            .map(|x| {
                let se = x.num("se");
                let by = by_text(x);
                vec![
                    x.text("effect").to_string(),
                    if by.is_empty() { "—".into() } else { by },
                    format!("{} − {}", x.text("a"), x.text("b")),
                    at(x.num("estimate"), se),
                    at(se, se),
                    df_cell(x.num("df")),
                    fmt_fixed(x.num("t"), 2),
                    p_cell(x.num("p_adj")),
                    format!("[{}, {}]", at(x.num("ci_low"), se), at(x.num("ci_high"), se)),
                    sig(x.num("p_adj")).into(),
                ]
            })
            .collect();
        let model_note = if model == "univariate" {
            "Univariate model: pooled error terms of the ANOVA strata with Satterthwaite df (valid under sphericity)."
        } else {
            "Multivariate model (afex's default): each contrast has its own standard error from the covariance of \
             the within cells, so the comparisons stay valid when sphericity fails."
        };
        tables.push(KindTable {
            tests: vec!["emmeans_contrast".into()],
            caption: format!(
                "Pairwise comparisons of {}{}: main effects (within —) and simple effects within each level of the \
                 other factors ({adjust}-adjusted within each family).",
                (ctx.metric)(&metric),
                match covariates_of(records, &metric) {
                    c if c.is_empty() => String::new(),
                    c => format!(" (means adjusted to the covariates' means: {})", covariate_names(&c)),
                }
            ),
            header: ["Factor", "Within", "Comparison", "Difference", "SE", "df", "t", "p (adj.)", "CI", "Sig."]
                .iter()
                .map(|h| h.to_string())
                .collect(),
            align: vec![l, l, l, r, r, r, r, r, r, l],
            rows,
            note: format!(
                "{model_note} A family is one factor's pairs within one combination of the other factors' levels; CI: \
                 simultaneous for Tukey, Bonferroni for Holm and Bonferroni (as emmeans)."
            ),
        });
    }
    Some(Section { heading: "Factorial ANOVA", tables })
}
