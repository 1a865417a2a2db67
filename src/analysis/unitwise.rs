//! Analyses without a factor: one row per unit (a participant, a rated
//! target), as a questionnaire or a correlational study is laid out.
//!
//! - `--items`: Cronbach's α with its Feldt interval, α if deleted and the
//!   corrected item–total correlations, McDonald's ω total (k ≥ 3);
//! - `--scale NAME=i1,i2,-i3` (several): the same per scale, the items
//!   marked `-` reverse-keyed on the scale's range (min + max − x, the
//!   smallest and largest value of the scale's items, as `psych::alpha`
//!   with `keys` does), and each participant's scale score (the mean of
//!   the keyed items, psych's `scoreItems` without imputation);
//! - `--correlate X,Y`: Pearson and Spearman over the rows; when a
//!   participant (`--subject`) has several rows, the repeated-measures
//!   correlation first, the pooled ones labelled as such;
//! - `--metrics` (two or more): descriptives and the Pearson matrix;
//! - `--icc RATER --subject S --metrics M`: the six intraclass
//!   correlations of the ratings of M, targets S by raters RATER.
//!
//! A note follows every item whose corrected item–total correlation is
//! negative (psych: "some items … probably should be reversed").

use super::kinds::{self, correlation, describe};
use super::{AnalysisOutput, AnalysisRecord};
use crate::analysis::error::{AnalysisError, AnalysisResult};
use crate::data::shown::quoted;
use crate::data::{Design, Missing, Table};
use crate::stats;

/// One questionnaire scale: its name and items, each with whether it is
/// reverse-keyed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scale {
    /// The scale's name (the column of its scores).
    pub name: String,
    /// Item columns and whether each is reverse-keyed.
    pub items: Vec<(String, bool)>,
}

impl Scale {
    /// Parses `NAME=i1,i2,-i3`: a `-` before an item reverse-keys it.
    pub fn parse(text: &str) -> Result<Scale, String> {
        let Some((name, list)) = text.split_once('=') else {
            return Err(format!(
                "--scale {}: write NAME=ITEM1,ITEM2,-ITEM3 (a '-' reverse-keys an item)",
                quoted(text)
            ));
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("--scale {}: the scale has no name before '='", quoted(text)));
        }
        let mut items: Vec<(String, bool)> = Vec::new();
        for raw in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (item, reversed) = match raw.strip_prefix('-') {
                Some(rest) => (rest.trim(), true),
                None => (raw, false),
            };
            if items.iter().any(|(i, _)| i == item) {
                return Err(format!("--scale {name}: item {} is listed twice", quoted(item)));
            }
            items.push((item.to_string(), reversed));
        }
        if items.len() < 2 {
            return Err(format!("--scale {name}: a scale needs at least two items, got {}", items.len()));
        }
        Ok(Scale { name: name.to_string(), items })
    }
}

/// What to analyse without a factor.
#[derive(Debug, Clone, Default)]
pub struct UnitPlan {
    /// The participant (or target) column, if named.
    pub subject: Option<String>,
    /// Metric columns: described, correlated as a matrix (two or more).
    pub metrics: Vec<String>,
    /// Items of one scale for α (empty: none).
    pub items: Vec<String>,
    /// Scales.
    pub scales: Vec<Scale>,
    /// Pairs to correlate.
    pub correlate: Vec<(String, String)>,
    /// The rater column of an ICC of the one metric (targets: `subject`).
    pub icc_rater: Option<String>,
    /// Confidence level.
    pub conf_level: f64,
    /// Missing values.
    pub missing: Missing,
    /// The multiplicity adjustment of the correlation matrix's p-values.
    pub correlation_adjust: Option<crate::stats::pairwise::PAdjust>,
}

/// Each participant's scores on the scales: a column per scale.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleScores {
    /// The participant of each row (its row number when no column names it).
    pub units: Vec<String>,
    /// Per scale: its name and score per row (NaN when an item is missing).
    pub scores: Vec<(String, Vec<f64>)>,
}

/// The numeric cells of `column`, NaN for a missing one ([`Missing::Fail`]:
/// an error naming the cell).
fn values(table: &Table, column: &str, missing: Missing) -> AnalysisResult<Vec<f64>> {
    Ok(match missing {
        Missing::Fail => table.numeric_column(column)?,
        _ => table.optional_numeric_column(column)?.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
    })
}

/// The rows complete in every column of `columns`.
fn complete_rows(columns: &[&[f64]]) -> Vec<usize> {
    let n = columns.first().map_or(0, |c| c.len());
    (0..n).filter(|&i| columns.iter().all(|c| !c[i].is_nan())).collect()
}

/// Runs `plan` on the rows of `table`: the output of a design without a
/// factor (no levels) and the scale scores, if scales were asked for.
pub fn run_units(table: &Table, plan: &UnitPlan) -> AnalysisResult<(AnalysisOutput, Option<ScaleScores>)> {
    let units: Vec<String> = match &plan.subject {
        Some(s) => table.optional_text_column(s)?.into_iter().map(Option::unwrap_or_default).collect(),
        None => (1..=table.height()).map(|i| format!("row {i}")).collect(),
    };
    let mut out = AnalysisOutput {
        design: Design::Between,
        subject: plan.subject.clone().unwrap_or_default(),
        factor: String::new(),
        metrics: plan.metrics.clone(),
        table: None,
        // the report reads one level: every row
        levels: vec!["all".into()],
        n_subjects: distinct(&units),
        analyses: Vec::new(),
        notes: Vec::new(),
        factors: Vec::new(),
    };
    let conf = plan.conf_level;
    for metric in &plan.metrics {
        let v = values(table, metric, plan.missing)?;
        let kept: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
        drop_note(&mut out, metric, v.len() - kept.len());
        let result = stats::descriptive::describe(&kept, conf).map_err(|e| AnalysisError::stats(metric.clone(), e))?;
        out.analyses.push(AnalysisRecord::from(describe::DescriptivesRecord {
            metric: metric.clone(),
            level: "all".into(),
            result,
        }));
    }
    if plan.metrics.len() >= 2 && plan.icc_rater.is_none() {
        matrix(table, plan, &mut out)?;
    }
    if !plan.items.is_empty() {
        let scale = Scale { name: String::new(), items: plan.items.iter().map(|i| (i.clone(), false)).collect() };
        scale_analysis(table, &scale, plan, &units, &mut out)?;
    }
    let mut scores = ScaleScores { units: units.clone(), scores: Vec::new() };
    for scale in &plan.scales {
        let score = scale_analysis(table, scale, plan, &units, &mut out)?;
        scores.scores.push((scale.name.clone(), score));
    }
    for (x, y) in &plan.correlate {
        correlate(table, x, y, plan, &units, &mut out)?;
    }
    if let Some(rater) = &plan.icc_rater {
        icc(table, rater, plan, &mut out)?;
    }
    Ok((out, (!plan.scales.is_empty()).then_some(scores)))
}

fn distinct(units: &[String]) -> usize {
    let mut seen: Vec<&String> = units.iter().collect();
    seen.sort();
    seen.dedup();
    seen.len()
}

fn drop_note(out: &mut AnalysisOutput, what: &str, dropped: usize) {
    if dropped > 0 {
        out.notes.push(format!("{what}: {dropped} row(s) with a missing value were left out (listwise deletion)"));
    }
}

/// The Pearson matrix of the metrics (listwise or pairwise).
fn matrix(table: &Table, plan: &UnitPlan, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let cols = plan.metrics.iter().map(|m| values(table, m, plan.missing)).collect::<AnalysisResult<Vec<_>>>()?;
    let cells: Vec<(usize, usize)> = (0..table.height()).map(|i| (i, 0)).collect();
    let data = crate::data::LongData {
        design: Design::Between,
        levels: vec!["all".into()],
        subjects: (0..table.height()).map(|i| i.to_string()).collect(),
        dropped_subjects: Vec::new(),
        columns: plan.metrics.iter().cloned().zip(cols).collect(),
        cells,
    };
    super::realdata::correlation_matrix(&data, &plan.metrics, plan.missing, plan.correlation_adjust, out)
}

/// α (with the scale's name and reversed items), ω and the item notes of a
/// scale; returns each row's scale score (the mean of its keyed items).
fn scale_analysis(
    table: &Table,
    scale: &Scale,
    plan: &UnitPlan,
    units: &[String],
    out: &mut AnalysisOutput,
) -> AnalysisResult<Vec<f64>> {
    let raw = scale.items.iter().map(|(i, _)| values(table, i, plan.missing)).collect::<AnalysisResult<Vec<_>>>()?;
    // the scale's range: the smallest and largest value of its items
    let (lo, hi) = raw
        .iter()
        .flatten()
        .filter(|x| !x.is_nan())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let keyed: Vec<Vec<f64>> = raw
        .iter()
        .zip(&scale.items)
        .map(|(v, (_, rev))| if *rev { stats::reliability::reverse_key(v, lo, hi) } else { v.clone() })
        .collect();
    let slices: Vec<&[f64]> = keyed.iter().map(Vec::as_slice).collect();
    let rows = complete_rows(&slices);
    let label = if scale.name.is_empty() { "Cronbach's α".to_string() } else { format!("scale {}", scale.name) };
    if rows.len() < slices.first().map_or(0, |s| s.len()) {
        let left: Vec<String> = (0..units.len()).filter(|i| !rows.contains(i)).map(|i| quoted(&units[i])).collect();
        out.notes.push(format!(
            "{label}: {} participant(s) with a missing item were left out (listwise deletion): {}",
            left.len(),
            left.join(", ")
        ));
    }
    let complete: Vec<Vec<f64>> = keyed.iter().map(|v| rows.iter().map(|&i| v[i]).collect()).collect();
    let complete_slices: Vec<&[f64]> = complete.iter().map(Vec::as_slice).collect();
    let items: Vec<String> = scale.items.iter().map(|(i, _)| i.clone()).collect();
    let result = stats::reliability::cronbach_alpha(&complete_slices, plan.conf_level)
        .map_err(|e| AnalysisError::stats(format!("{label} ({})", items.join(", ")), e))?;
    for (item, r) in items.iter().zip(&result.item_total_corrected) {
        if *r < 0.0 {
            out.notes.push(format!(
                "{label}: item {item} correlates negatively with the rest (corrected item–total r = {}); it \
                 probably should be reverse-keyed (mark it -{item} in --scale)",
                stats::apa::fmt_fixed(*r, 2)
            ));
        }
    }
    let name = (!scale.name.is_empty()).then(|| scale.name.clone());
    let reversed = scale.items.iter().filter(|(_, r)| *r).map(|(i, _)| i.clone()).collect();
    if complete_slices.len() >= 3 {
        match stats::omega::omega_total(&complete_slices) {
            Ok(w) => out.analyses.push(AnalysisRecord::from(crate::analysis::kinds::scales::OmegaRecord {
                scale: name.clone().unwrap_or_else(|| items.join(", ")),
                items: items.clone(),
                omega_total: w.omega_total,
                omega_h: w.omega_h,
                k: w.k,
                n: w.n,
            })),
            Err(e) => out.notes.push(format!("{label}: McDonald's ω is not computed: {e}")),
        }
    }
    out.analyses.push(AnalysisRecord::from(describe::CronbachAlphaRecord { scale: name, items, reversed, result }));
    let k = keyed.len() as f64;
    Ok((0..units.len()).map(|i| keyed.iter().map(|v| v[i]).sum::<f64>() / k).collect())
}

/// Pearson and Spearman of `x` and `y` over the complete rows; first the
/// repeated-measures correlation when a participant has several rows.
fn correlate(
    table: &Table,
    x: &str,
    y: &str,
    plan: &UnitPlan,
    units: &[String],
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let (xs, ys) = (values(table, x, plan.missing)?, values(table, y, plan.missing)?);
    let rows = complete_rows(&[&xs, &ys]);
    drop_note(out, &format!("{x} vs {y}"), xs.len() - rows.len());
    let (a, b): (Vec<f64>, Vec<f64>) = rows.iter().map(|&i| (xs[i], ys[i])).unzip();
    let who: Vec<&String> = rows.iter().map(|&i| &units[i]).collect();
    if plan.subject.is_some() && distinct(&who.iter().map(|s| s.to_string()).collect::<Vec<_>>()) < who.len() {
        match stats::rm_corr::rm_corr(&who, &a, &b, plan.conf_level) {
            Ok(result) => out.analyses.push(AnalysisRecord::from(kinds::rm_corr::RmCorrRecord {
                x: x.into(),
                y: y.into(),
                result,
            })),
            Err(e) => out.notes.push(format!("{x} vs {y}: the repeated-measures correlation is not computed: {e}")),
        }
        out.notes.push(format!(
            "{x} vs {y}: participants have several rows, so the repeated-measures correlation is the one to read; \
             Pearson's r and Spearman's ρ pool the rows as if independent"
        ));
    }
    let pearson = stats::correlation::pearson(&a, &b, plan.conf_level)
        .map_err(|e| AnalysisError::stats(format!("Pearson correlation of {x} and {y}"), e))?;
    let spearman = stats::correlation::spearman(&a, &b)
        .map_err(|e| AnalysisError::stats(format!("Spearman correlation of {x} and {y}"), e))?;
    out.analyses.push(AnalysisRecord::from(correlation::PearsonRecord { x: x.into(), y: y.into(), result: pearson }));
    out.analyses.push(AnalysisRecord::from(correlation::SpearmanRecord { x: x.into(), y: y.into(), result: spearman }));
    Ok(())
}

/// The six ICCs of the one metric: targets from `--subject`, raters from
/// `rater`; targets without a rating by every rater are left out.
fn icc(table: &Table, rater: &str, plan: &UnitPlan, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let (Some(subject), [metric]) = (&plan.subject, plan.metrics.as_slice()) else {
        return Err(AnalysisError::Invalid(
            "--icc RATER needs --subject (the rated targets) and one metric (--metrics, the rating)".into(),
        ));
    };
    let data = crate::data::LongData::from_table_with(
        table,
        Design::Within,
        subject,
        rater,
        std::slice::from_ref(metric),
        None,
        plan.missing,
    )?;
    let data = super::realdata::complete(&data.data, &[metric], metric, &mut out.notes)?;
    let (n, k) = (data.subjects.len(), data.levels.len());
    let result = stats::icc::icc(&data.within_matrix(metric), n, k, plan.conf_level)
        .map_err(|e| AnalysisError::stats(format!("intraclass correlation of {metric}"), e))?;
    out.levels = data.levels.clone();
    out.n_subjects = n;
    for form in &result.forms {
        out.analyses.push(AnalysisRecord::from(crate::analysis::kinds::scales::IccRecord {
            metric: metric.clone(),
            form: form.kind,
            icc: form.icc,
            f: form.f,
            df1: form.df1,
            df2: form.df2,
            p: form.p,
            ci_low: form.ci_low,
            ci_high: form.ci_high,
            n_targets: result.n_targets,
            k_raters: result.k_raters,
            conf_level: result.conf_level,
        }));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales_parse() {
        let s = Scale::parse("E=e1, -e2,e3").unwrap();
        assert_eq!(s.name, "E");
        assert_eq!(s.items, [("e1".to_string(), false), ("e2".to_string(), true), ("e3".to_string(), false)]);
        assert!(Scale::parse("E").unwrap_err().contains("NAME=ITEM1"));
        assert!(Scale::parse("E=a").unwrap_err().contains("at least two"));
        assert!(Scale::parse("E=a,-a").unwrap_err().contains("twice"));
        assert!(Scale::parse("=a,b").unwrap_err().contains("no name"));
    }
}
