//! Correlation kinds: Pearson's r with its t test (t = r √(n−2) / √(1−r²))
//! and Fisher-z interval, Spearman's ρ with the same large-sample t (as R's
//! `cor.test(method = "pearson" / "spearman", exact = FALSE)`), and the
//! exploratory Pearson matrix of all metrics (one p per pair, no single
//! statistic: it is tabulated, not summarised).

use serde::{Deserialize, Serialize};

use super::contract::{Kind, Named, Summary};
use super::table::{ci, count, has, of, p_cell, Align, KindTable, Section, TableContext};
use super::typed::{self, KindRecord};
use super::Record;
use crate::stats::apa::{apa_p, fmt_fixed, stars};
use crate::stats::correlation::{Pearson, Spearman};

/// Pearson's r of a `correlate` pair: `{"test": "pearson", "x", "y", …the
/// fields of [`Pearson`]…}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PearsonRecord {
    pub x: String,
    pub y: String,
    #[serde(flatten)]
    pub result: Pearson,
}

impl KindRecord for PearsonRecord {
    const KIND: &'static Kind = &PEARSON;
}

/// Spearman's ρ of a `correlate` pair: `{"test": "spearman", "x", "y",
/// "rho", "p", "n", "t", "df"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpearmanRecord {
    pub x: String,
    pub y: String,
    #[serde(flatten)]
    pub result: Spearman,
}

impl KindRecord for SpearmanRecord {
    const KIND: &'static Kind = &SPEARMAN;
}

/// `r(df) = r, p = …` with the symbol of the kind's effect.
fn apa(s: &Summary) -> String {
    let symbol = s.kind.effect.map_or("r", |e| e.label);
    format!("{symbol}({}) = {}, {}", fmt_fixed(s.df[0], 0), fmt_fixed(s.effect, 2), apa_p(s.p))
}

/// Pearson's product-moment correlation of a `correlate` pair.
pub static PEARSON: Kind = Kind {
    name: "pearson",
    method: "Pearson's product-moment correlation",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "r", field: "r" }),
    ci: Some(["ci_low", "ci_high"]),
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["x", "y"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<PearsonRecord>,
};

/// Spearman's rank correlation of a `correlate` pair.
pub static SPEARMAN: Kind = Kind {
    name: "spearman",
    method: "Spearman's rank correlation rho",
    statistic: Some(Named { label: "t", field: "t" }),
    df: &["df"],
    p: Some("p"),
    effect: Some(Named { label: "ρ", field: "rho" }),
    ci: None,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["x", "y"],
    apa: Some(apa),
    omnibus: false,
    read: typed::read::<SpearmanRecord>,
};

/// The Pearson correlation matrix of the metrics; its pairs are read with
/// [`matrix_pairs`].
pub static CORRELATION_MATRIX: Kind = Kind {
    name: "correlation_matrix",
    method: "Pearson correlation matrix",
    statistic: None,
    df: &[],
    p: None,
    effect: None,
    ci: None,
    alternative: Some("two.sided"),
    alternative_field: None,
    identity: &["variables"],
    apa: None,
    omnibus: false,
    read: typed::read::<MatrixRecord>,
};

/// A matrix of pairwise Pearson correlations with their p-values:
/// `{"test": "correlation_matrix", "variables", "r", "p", "n", "adjust"?,
/// "p_adjusted"?}` (`null` for an r that is not defined).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MatrixRecord {
    pub variables: Vec<String>,
    pub r: Vec<Vec<f64>>,
    pub p: Vec<Vec<f64>>,
    /// The rows used (the pair with the fewest under pairwise deletion).
    pub n: usize,
    /// The multiplicity adjustment of `p_adjusted`, when one was asked for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adjust: Option<crate::stats::pairwise::PAdjust>,
    /// `p` adjusted over the k(k − 1)/2 pairs (the diagonal stays 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p_adjusted: Option<Vec<Vec<f64>>>,
}

impl super::typed::KindRecord for MatrixRecord {
    const KIND: &'static Kind = &CORRELATION_MATRIX;
}

impl MatrixRecord {
    /// Entry (i, j) of `m`, NaN outside it.
    pub fn cell(m: &[Vec<f64>], i: usize, j: usize) -> f64 {
        m.get(i).and_then(|row| row.get(j)).copied().unwrap_or(f64::NAN)
    }
}

/// One pair `i < j` of a correlation matrix record.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixPair {
    /// The two variables.
    pub x: String,
    /// The second variable.
    pub y: String,
    /// r of the pair (NaN when absent).
    pub r: f64,
    /// Its p-value (NaN when absent).
    pub p: f64,
}

/// The variables of a correlation matrix record (empty when absent).
pub fn matrix_variables(fields: &serde_json::Map<String, serde_json::Value>) -> Vec<String> {
    fields
        .get("variables")
        .and_then(serde_json::Value::as_array)
        .map(|v| v.iter().map(|s| s.as_str().map_or_else(|| s.to_string(), str::to_string)).collect())
        .unwrap_or_default()
}

/// Cell (i, j) of the matrix `field` (`"r"` or `"p"`) of a correlation
/// matrix record, NaN when absent.
pub fn matrix_cell(fields: &serde_json::Map<String, serde_json::Value>, field: &str, i: usize, j: usize) -> f64 {
    fields
        .get(field)
        .and_then(|m| m.get(i))
        .and_then(|row| row.get(j))
        .and_then(serde_json::Value::as_f64)
        .unwrap_or(f64::NAN)
}

/// Every pair `i < j` of a correlation matrix record, row by row.
pub fn matrix_pairs(fields: &serde_json::Map<String, serde_json::Value>) -> Vec<MatrixPair> {
    let names = matrix_variables(fields);
    let mut out = Vec::new();
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            out.push(MatrixPair {
                x: names[i].clone(),
                y: names[j].clone(),
                r: matrix_cell(fields, "r", i, j),
                p: matrix_cell(fields, "p", i, j),
            });
        }
    }
    out
}

/// The report's table of the requested correlations: Pearson and Spearman
/// of each pair side by side.
pub fn tabulate_pairs(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &PEARSON) && !has(records, &SPEARMAN) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let metric = |m: &str| (ctx.metric)(m);
    let mut rows = Vec::new();
    for x in of(records, &PEARSON) {
        let (vx, vy) = (x.text("x"), x.text("y"));
        let s = of(records, &SPEARMAN).find(|s| s.text("x") == vx && s.text("y") == vy);
        rows.push(vec![
            metric(vx),
            metric(vy),
            count(x.num("n")),
            fmt_fixed(x.num("r"), 3),
            ci(x.num("ci_low"), x.num("ci_high")),
            p_cell(x.num("p")),
            s.map(|s| fmt_fixed(s.num("rho"), 3)).unwrap_or_else(|| "—".into()),
            s.map(|s| p_cell(s.num("p"))).unwrap_or_else(|| "—".into()),
        ]);
    }
    for s in of(records, &SPEARMAN) {
        let (vx, vy) = (s.text("x"), s.text("y"));
        if of(records, &PEARSON).any(|x| x.text("x") == vx && x.text("y") == vy) {
            continue;
        }
        rows.push(vec![
            metric(vx),
            metric(vy),
            count(s.num("n")),
            "—".into(),
            "—".into(),
            "—".into(),
            fmt_fixed(s.num("rho"), 3),
            p_cell(s.num("p")),
        ]);
    }
    let over = if ctx.within { " over participant × level rows" } else { "" };
    let table = KindTable::new(
        &["pearson", "spearman"],
        format!("Correlations of the requested pairs{over}."),
        &["X", "Y", "n", "Pearson r", "95 % CI", "p", "Spearman ρ", "p (ρ)"],
        &[l, l, r, r, r, r, r, r],
        rows,
        "Pearson's r with its Fisher-z confidence interval; Spearman's rank correlation ρ. Two-sided p.",
    );
    Some(Section { heading: "Correlations", tables: vec![table] })
}

/// The report's correlation matrices: the lower triangle with stars.
pub fn tabulate_matrix(records: &[Record], ctx: &TableContext) -> Option<Section> {
    if !has(records, &CORRELATION_MATRIX) {
        return None;
    }
    let (l, r) = (Align::Left, Align::Right);
    let mut tables = Vec::new();
    for x in records.iter().filter_map(Record::get::<MatrixRecord>) {
        let vars = &x.variables;
        let cell = |key: &str, i: usize, j: usize| MatrixRecord::cell(if key == "r" { &x.r } else { &x.p }, i, j);
        let mut header: Vec<String> = vec!["Metric".into()];
        header.extend((1..=vars.len()).map(|k| k.to_string()));
        let rows = (0..vars.len())
            .map(|i| {
                let mut row = vec![format!("{}. {}", i + 1, (ctx.metric)(&vars[i]))];
                for j in 0..vars.len() {
                    row.push(match j.cmp(&i) {
                        std::cmp::Ordering::Less => {
                            format!("{}{}", fmt_fixed(cell("r", i, j), 2), stars(cell("p", i, j)))
                        }
                        std::cmp::Ordering::Equal => "—".into(),
                        std::cmp::Ordering::Greater => String::new(),
                    });
                }
                row
            })
            .collect();
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut align = vec![l];
        align.extend(std::iter::repeat_n(r, vars.len()));
        tables.push(KindTable::new(
            &["correlation_matrix"],
            format!("Pearson correlation matrix of the metrics (n = {}), lower triangle.", count(x.n as f64)),
            &header_refs,
            &align,
            rows,
            "Column numbers refer to the numbered rows. * p < .05, ** p < .01, *** p < .001 (two-sided, not adjusted for multiple comparisons).",
        ));
    }
    Some(Section { heading: "Correlation matrix", tables })
}
