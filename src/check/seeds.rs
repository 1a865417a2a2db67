//! Seed sensitivity: the same study over many seeds, summarised per result
//! as how often it was significant and the spread of its statistic, so a
//! robust finding can be told from a lucky seed.
//!
//! Each result with a p-value contributes one row: its kind's statistic and
//! p-value, as the kind's contract names them ([`crate::analysis::kinds`]):
//! F and the Greenhouse–Geisser corrected `p_gg` for repeated-measures
//! ANOVAs (as in the papers' tables), the studentized range q and `p_adj`
//! for Tukey comparisons, t and `p` for t-tests and correlations. A
//! correlation matrix contributes one row per pair of variables (r and p).
//! Quantiles are of type 7 (R's default).

use crate::data::csv_text::csv_cell;
use std::collections::{HashMap, HashSet};

use serde_json::{Map, Value};

use super::key::record_key;
use crate::analysis::kinds::correlation::{matrix_pairs, CORRELATION_MATRIX};
use crate::analysis::kinds::Record;
use crate::stats::descriptive::quantile_type7;

/// The significance level the share of significant seeds is counted at.
pub const ALPHA: f64 = 0.05;

/// The most seeds one `--seeds` may name.
pub const MAX_SEEDS: u64 = 100_000;

/// Parses a seed list: `A..B` (A inclusive, B exclusive), a comma list
/// `1,5,9`, or one seed. Errors name what is wrong: an empty range, a seed
/// that is not a non-negative integer, a seed listed twice, more than
/// [`MAX_SEEDS`] seeds.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, String> {
    let text = text.trim();
    let number = |s: &str| -> Result<u64, String> {
        s.trim().parse::<u64>().map_err(|_| format!("\"{}\" is not a seed (a non-negative integer)", s.trim()))
    };
    if let Some((a, b)) = text.split_once("..") {
        let (a, b) = (number(a)?, number(b)?);
        if a >= b {
            return Err(format!("the range {a}..{b} is empty (A..B runs from A up to B − 1)"));
        }
        if b - a > MAX_SEEDS {
            return Err(format!("{a}..{b} has {} seeds; at most {MAX_SEEDS} at once", b - a));
        }
        return Ok((a..b).collect());
    }
    if text.is_empty() {
        return Err("no seeds given: write A..B or a comma list".into());
    }
    let mut seeds = Vec::new();
    let mut seen = HashSet::new();
    for part in text.split(',') {
        let seed = number(part)?;
        if !seen.insert(seed) {
            return Err(format!("seed {seed} is listed twice"));
        }
        seeds.push(seed);
    }
    if seeds.len() as u64 > MAX_SEEDS {
        return Err(format!("{} seeds; at most {MAX_SEEDS} at once", seeds.len()));
    }
    Ok(seeds)
}

/// One result summarised over the seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct SeedRow {
    /// The result's key (e.g. `rm_anova[stability]`).
    pub analysis: String,
    /// The key shortened for display.
    pub label: String,
    /// The field summarised as the statistic (`F`, `q`, `t`; `r` for a pair of a
    /// correlation matrix).
    pub statistic: String,
    /// The field counted as the p-value (`p_gg`, `p_adj`, `p`).
    pub p_field: String,
    /// Seeds at which the result had a finite p-value.
    pub seeds: usize,
    /// Of those, seeds with p < [`ALPHA`].
    pub significant: usize,
    /// Median of the statistic over the seeds (finite values only).
    pub median: Option<f64>,
    /// 2.5 % quantile of the statistic.
    pub q025: Option<f64>,
    /// 97.5 % quantile of the statistic.
    pub q975: Option<f64>,
}

impl SeedRow {
    /// The share of seeds at which the result was significant, in [0, 1]
    /// (`None` without any finite p-value).
    pub fn share(&self) -> Option<f64> {
        (self.seeds > 0).then(|| self.significant as f64 / self.seeds as f64)
    }
}

/// One observation of a result at one seed: what [`Summary`] keeps of a
/// document, and what a shard of `--seeds` writes per seed
/// ([`super::seeds_partial`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observation {
    /// The result's key.
    pub key: String,
    /// The key shortened for display.
    pub label: String,
    /// The field summarised as the statistic.
    pub statistic: String,
    /// The field counted as the p-value.
    pub p_field: String,
    /// The statistic, when finite.
    pub stat: Option<f64>,
    /// The p-value, when finite.
    pub p: Option<f64>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The results with a p-value in one document (`{"analyses": [ … ]}`),
/// each read through its kind's contract: the kind's statistic and p-value.
pub fn observations(doc: &Value) -> Vec<Observation> {
    let mut out = Vec::new();
    for record in Record::all(doc) {
        let Some(kind) = record.kind else { continue };
        if record.is(&CORRELATION_MATRIX) {
            out.extend(matrix_observations(&record.fields));
            continue;
        }
        let (Some(p_field), Some(statistic)) = (kind.p, kind.statistic) else { continue };
        let summary = kind.summary_from(&record.fields);
        out.push(Observation {
            key: record_key(&record.fields, false),
            label: record_key(&record.fields, true),
            statistic: statistic.field.to_string(),
            p_field: p_field.to_string(),
            stat: finite(summary.statistic),
            p: finite(summary.p),
        });
    }
    out
}

/// One observation per pair `i < j` of a correlation matrix: its r and p.
fn matrix_observations(record: &Map<String, Value>) -> Vec<Observation> {
    matrix_pairs(record)
        .into_iter()
        .map(|pair| {
            let key = format!("correlation_matrix[{} ~ {}]", pair.x, pair.y);
            Observation {
                label: key.clone(),
                key,
                statistic: "r".to_string(),
                p_field: "p".to_string(),
                stat: finite(pair.r),
                p: finite(pair.p),
            }
        })
        .collect()
}

/// The summary of many seeds, built one document at a time so that only
/// the numbers the quantiles need are kept (one statistic per seed and
/// result), never the documents themselves.
#[derive(Default)]
pub struct Summary {
    rows: Vec<(SeedRow, Vec<f64>)>,
    index: HashMap<String, usize>,
}

impl Summary {
    /// An empty summary.
    pub fn new() -> Summary {
        Summary::default()
    }

    /// Adds the document of the next seed (`{"analyses": [ … ]}`).
    pub fn add(&mut self, doc: &Value) {
        self.add_observations(observations(doc));
    }

    /// Adds the observations of the next seed ([`observations`] of its
    /// document).
    pub fn add_observations(&mut self, observations: Vec<Observation>) {
        for obs in observations {
            let i = match self.index.get(&obs.key) {
                Some(&i) => i,
                None => {
                    let row = SeedRow {
                        analysis: obs.key.clone(),
                        label: obs.label.clone(),
                        statistic: obs.statistic.clone(),
                        p_field: obs.p_field.clone(),
                        seeds: 0,
                        significant: 0,
                        median: None,
                        q025: None,
                        q975: None,
                    };
                    self.rows.push((row, Vec::new()));
                    self.index.insert(obs.key.clone(), self.rows.len() - 1);
                    self.rows.len() - 1
                }
            };
            let (row, stats) = &mut self.rows[i];
            if let Some(p) = obs.p {
                row.seeds += 1;
                if p < ALPHA {
                    row.significant += 1;
                }
            }
            if let Some(s) = obs.stat {
                stats.push(s);
            }
        }
    }

    /// One row per result with a p-value, in order of first appearance.
    pub fn rows(self) -> Vec<SeedRow> {
        self.rows
            .into_iter()
            .map(|(mut row, mut stats)| {
                stats.sort_by(f64::total_cmp);
                let q = |p: f64| quantile_type7(&stats, p).ok();
                row.median = q(0.5);
                row.q025 = q(0.025);
                row.q975 = q(0.975);
                row
            })
            .collect()
    }
}

/// Summarises the documents of many seeds (each `{"analyses": [ … ]}`, in
/// seed order) into one row per result with a p-value, in order of first
/// appearance (see [`Summary`]).
pub fn summarise(docs: &[Value]) -> Vec<SeedRow> {
    let mut summary = Summary::new();
    for doc in docs {
        summary.add(doc);
    }
    summary.rows()
}

/// The rows as CSV: `analysis,statistic,p_field,seeds,significant,
/// share_significant,median,q2_5,q97_5` (empty cells for missing values).
pub fn seeds_csv(rows: &[SeedRow]) -> String {
    let mut out = String::from("analysis,statistic,p_field,seeds,significant,share_significant,median,q2_5,q97_5\n");
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for r in rows {
        let cells = [
            csv_cell(&r.analysis),
            csv_cell(&r.statistic),
            csv_cell(&r.p_field),
            r.seeds.to_string(),
            r.significant.to_string(),
            opt(r.share()),
            opt(r.median),
            opt(r.q025),
            opt(r.q975),
        ];
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn seed_lists() {
        assert_eq!(parse_seeds("1..5").unwrap(), vec![1, 2, 3, 4]);
        assert_eq!(parse_seeds(" 3, 9 ,1").unwrap(), vec![3, 9, 1]);
        assert_eq!(parse_seeds("42").unwrap(), vec![42]);
        assert!(parse_seeds("5..5").unwrap_err().contains("empty"));
        assert!(parse_seeds("9..2").is_err());
        assert!(parse_seeds("1..x").unwrap_err().contains("\"x\""));
        assert!(parse_seeds("1,-2").unwrap_err().contains("-2"));
        assert!(parse_seeds("1,1").unwrap_err().contains("twice"));
        assert!(parse_seeds("").is_err());
        assert!(parse_seeds("0..1000000").unwrap_err().contains("at most"));
    }

    fn doc(f: f64, p: f64, q: f64, p_adj: f64) -> Value {
        json!({"analyses": [
            {"test": "descriptives", "metric": "m", "level": "a", "mean": 1.0},
            {"test": "rm_anova", "metric": "m", "F": f, "p": 0.5, "p_gg": p},
            {"test": "tukey", "metric": "m", "a": "x", "b": "y", "diff": -q, "q": q, "p_adj": p_adj},
            {"test": "correlation_matrix", "variables": ["u", "v"], "r": [[1.0, 0.3], [0.3, 1.0]], "p": [[0.0, 0.01], [0.01, 0.0]]},
        ]})
    }

    #[test]
    fn summary_counts_significance_and_takes_quantiles() {
        // F = 1 … 5 with p_gg < .05 at three seeds; the uncorrected p is never significant.
        let docs: Vec<Value> = (1..=5)
            .map(|i| doc(i as f64, if i >= 3 { 0.01 } else { 0.2 }, i as f64, if i == 5 { f64::NAN } else { 0.5 }))
            .collect();
        let rows = summarise(&docs);
        assert_eq!(rows.len(), 3, "descriptives have no p-value");
        let anova = &rows[0];
        assert_eq!(anova.analysis, "rm_anova[m]");
        assert_eq!((anova.statistic.as_str(), anova.p_field.as_str()), ("F", "p_gg"));
        assert_eq!((anova.seeds, anova.significant), (5, 3));
        assert_eq!(anova.share(), Some(0.6));
        assert_eq!(anova.median, Some(3.0));
        // Type 7: h = 4 · 0.025 = 0.1 → 1 + 0.1 · (2 − 1); h = 3.9 → 4 + 0.9 · (5 − 4).
        assert!((anova.q025.unwrap() - 1.1).abs() < 1e-12);
        assert!((anova.q975.unwrap() - 4.9).abs() < 1e-12);
        let tukey = &rows[1];
        assert_eq!((tukey.statistic.as_str(), tukey.p_field.as_str()), ("q", "p_adj"));
        // json! turns NaN into null: that seed has no p-value.
        assert_eq!((tukey.seeds, tukey.significant), (4, 0));
        assert_eq!(tukey.median, Some(3.0));
        let pair = &rows[2];
        assert_eq!(pair.analysis, "correlation_matrix[u ~ v]");
        assert_eq!((pair.seeds, pair.significant), (5, 5));
        assert_eq!(pair.median, Some(0.3));
    }

    #[test]
    fn csv_quotes_keys_with_commas() {
        let rows = summarise(&[
            json!({"analyses": [{"test": "pearson", "x": "a,b", "y": "c", "r": 0.5, "t": 0.5, "p": 0.01}]}),
        ]);
        let csv = seeds_csv(&rows);
        let mut lines = csv.lines();
        assert_eq!(
            lines.next(),
            Some("analysis,statistic,p_field,seeds,significant,share_significant,median,q2_5,q97_5")
        );
        assert_eq!(lines.next(), Some("\"pearson[a,b ~ c]\",t,p,1,1,1,0.5,0.5,0.5"));
    }

    #[test]
    fn no_documents_no_rows() {
        assert!(summarise(&[]).is_empty());
    }
}
