//! Time-to-event and binary outcomes of a between design, run from the plan:
//! the study file's `[analysis] survival = [{ time = "COL", event = "COL" }]`
//! and `binary = ["COL", …]`, `study analyze`'s `--survival TIME:EVENT` and
//! `--binary COL,…`.
//!
//! For every grouping (today the plan's between `factor`; several factors
//! pass each factor, and their cells, through [`grouping`]):
//!
//! - per `survival` entry, the Kaplan–Meier curve of each group (R `survfit`,
//!   log limits) and the log-rank test over the groups (R `survdiff`);
//! - per `binary` column, Pearson's χ² of the groups × outcome table
//!   (Yates-corrected for 2 × 2, R `chisq.test`) and, for two groups,
//!   Fisher's exact test with the conditional MLE odds ratio (R
//!   `fisher.test`); a note says when an expected count is below 5.
//!
//! The time column holds times ≥ 0, the event column 1 (the event happened
//! at that time) or 0 (censored: it had not happened by then), a binary
//! column 0 or 1; anything else is an error naming the row, its line and the
//! column. A row with a missing cell in the columns of a test is left out of
//! that test (and a note says how many), or, with `missing = "fail"`, is an
//! error. These tests read the table itself: `study run` and `study
//! analyze` run them here, and the power sweep and `check --seeds` on each
//! simulated cohort's table (`crate::power::outcomes`). A within design's
//! `binary` columns are compared on the pairs ([`super::binary_within`]).

use serde::{Deserialize, Serialize};

use super::error::{AnalysisError, AnalysisResult};
use super::kinds::survival::WHY_SURVIVAL;
use super::plan::{AnalysisOutput, AnalysisPlan};
use super::survival_records::{ChiSquareRecord, FisherRecord, KaplanMeierRecord, LogRankRecord};
use super::AnalysisRecord;
use crate::data::shown::quoted;
use crate::data::{Design, Missing, Table};
use crate::stats::contingency::{chi_square, fisher_exact};
use crate::stats::survival::{kaplan_meier, log_rank, ConfType};
use crate::stats::{Alternative, StatsError};

/// One time-to-event analysis: `{ time = "COL", event = "COL" }`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SurvivalSpec {
    /// The column of the times (≥ 0): to the event, or to censoring.
    pub time: String,
    /// The column of the event indicator: 1 the event happened, 0 censored.
    pub event: String,
}

impl SurvivalSpec {
    /// Parses `TIME:EVENT` (the command line's form).
    pub fn parse(text: &str) -> Result<SurvivalSpec, String> {
        match text.split_once(':') {
            Some((t, e)) if !t.trim().is_empty() && !e.trim().is_empty() && !e.contains(':') => {
                Ok(SurvivalSpec { time: t.trim().to_string(), event: e.trim().to_string() })
            }
            _ => Err(format!("expected TIME:EVENT (two column names), got {}", quoted(text))),
        }
    }
}

/// The rows of a table in groups.
#[derive(Debug, Clone, PartialEq)]
pub struct Grouping {
    /// Its name: the column, or `A:B` for the cells of several.
    pub name: String,
    /// The group labels, in order: the levels of one column, or
    /// `A=a, B=b` for a cell of several.
    pub labels: Vec<String>,
    /// Each row's group; `None` when the row is in none (a missing level, or
    /// a level outside the analysed ones).
    pub group: Vec<Option<usize>>,
}

/// The rows of `table` grouped by `columns`: by the levels of one column
/// (`levels` when given, else in order of first appearance), or by the
/// cells of several (each column's levels in order of first appearance,
/// the cells that occur in the order of their combinations). A missing
/// level leaves the row out.
pub fn grouping(table: &Table, columns: &[&str], levels: Option<&[String]>) -> AnalysisResult<Grouping> {
    let orders: Vec<Option<&[String]>> = (0..columns.len()).map(|i| levels.filter(|_| i == 0)).collect();
    grouping_in_order(table, columns, &orders)
}

/// [`grouping`] with each column's levels in the order `levels[i]` gives
/// (only those levels), or in order of first appearance where it is `None`:
/// the cells of several factors follow their declared level orders.
pub fn grouping_in_order(table: &Table, columns: &[&str], levels: &[Option<&[String]>]) -> AnalysisResult<Grouping> {
    if columns.is_empty() {
        return Err(AnalysisError::Invalid("a grouping needs at least one column".into()));
    }
    let cells: Vec<Vec<Option<String>>> =
        columns.iter().map(|c| table.optional_text_column(c)).collect::<Result<_, _>>()?;
    let mut orders: Vec<Vec<String>> = Vec::new();
    for (i, column) in cells.iter().enumerate() {
        let given = levels.get(i).copied().flatten();
        let mut order: Vec<String> = given.map(<[String]>::to_vec).unwrap_or_default();
        if given.is_none() {
            for v in column.iter().flatten() {
                if !order.contains(v) {
                    order.push(v.clone());
                }
            }
        }
        orders.push(order);
    }
    let rows = table.height();
    let index: Vec<Option<Vec<usize>>> = (0..rows)
        .map(|r| {
            cells.iter().zip(&orders).map(|(c, o)| c[r].as_ref().and_then(|v| o.iter().position(|l| l == v))).collect()
        })
        .collect();
    let mut combos: Vec<Vec<usize>> = index.iter().flatten().cloned().collect();
    combos.sort();
    combos.dedup();
    let labels: Vec<String> = combos
        .iter()
        .map(|c| {
            if columns.len() == 1 {
                orders[0][c[0]].clone()
            } else {
                columns
                    .iter()
                    .zip(c)
                    .enumerate()
                    .map(|(i, (col, l))| format!("{col}={}", orders[i][*l]))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        })
        .collect();
    let group = index.iter().map(|c| c.as_ref().and_then(|c| combos.binary_search(c).ok())).collect();
    Ok(Grouping { name: columns.join(":"), labels, group })
}

/// The groupings of a design of several between factors: each factor in
/// the order given, its levels in the declared order (`None`: order of
/// first appearance, [`grouping_in_order`]), then, for two or more
/// factors, their cells (`A:B`). What `study run`, `study power` and
/// `study check --seeds` compare times to an event and binary outcomes over.
pub fn factor_groupings(table: &Table, factors: &[(&str, Option<&[String]>)]) -> AnalysisResult<Vec<Grouping>> {
    let mut groupings = Vec::with_capacity(factors.len() + 1);
    for (name, levels) in factors {
        groupings.push(grouping_in_order(table, &[name], &[*levels])?);
    }
    if factors.len() > 1 {
        let names: Vec<&str> = factors.iter().map(|(name, _)| *name).collect();
        let orders: Vec<Option<&[String]>> = factors.iter().map(|(_, levels)| *levels).collect();
        groupings.push(grouping_in_order(table, &names, &orders)?);
    }
    Ok(groupings)
}

/// Whether the plan asks for any of these tests.
pub fn asked(plan: &AnalysisPlan) -> bool {
    !plan.survival.is_empty() || !plan.binary.is_empty()
}

/// The first fault of the plan's `survival` and `binary` entries, as
/// (field, message): a within design, a column listed twice, the same
/// column as time and event.
pub fn fault(plan: &AnalysisPlan) -> Option<(String, String)> {
    if !plan.survival.is_empty() && plan.design == Design::Within {
        return Some((
            "survival".into(),
            "times to an event are compared between groups: they need the between design (a within design's \
             binary outcomes get McNemar's test or Cochran's Q)"
                .into(),
        ));
    }
    if !plan.binary.is_empty() && plan.design == Design::Within && plan.metrics.is_empty() {
        return Some((
            "binary".into(),
            "a within design's binary outcomes are analysed beside its metrics: name at least one metric".into(),
        ));
    }
    for (i, s) in plan.survival.iter().enumerate() {
        if s.time == s.event {
            return Some((format!("survival[{i}]"), format!("time and event are the same column {}", quoted(&s.time))));
        }
        if plan.survival[..i].contains(s) {
            return Some((format!("survival[{i}]"), "is listed twice".into()));
        }
    }
    if let Some(i) = (1..plan.binary.len()).find(|&i| plan.binary[..i].contains(&plan.binary[i])) {
        return Some((format!("binary[{i}]"), format!("{} is listed twice", quoted(&plan.binary[i]))));
    }
    None
}

/// The study-file fields naming columns, with the names: `survival[i].time`,
/// `survival[i].event`, `binary[i]`.
pub fn named_columns(plan: &AnalysisPlan) -> Vec<(String, &str)> {
    let mut out = Vec::new();
    for (i, s) in plan.survival.iter().enumerate() {
        out.push((format!("survival[{i}].time"), s.time.as_str()));
        out.push((format!("survival[{i}].event"), s.event.as_str()));
    }
    out.extend(plan.binary.iter().enumerate().map(|(i, b)| (format!("binary[{i}]"), b.as_str())));
    out
}

/// Runs the plan's survival and binary tests on `table`, grouped by the
/// plan's factor, appending records and notes to `out`. A within design's
/// binary outcomes are compared on the pairs instead
/// ([`super::binary_within`], run with the metrics).
pub fn run(table: &Table, plan: &AnalysisPlan, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    if !asked(plan) {
        return Ok(());
    }
    if let Some((field, message)) = fault(plan) {
        return Err(AnalysisError::Invalid(format!("the analysis `{field}`: {message}")));
    }
    if plan.design == Design::Within {
        return Ok(());
    }
    let g = grouping(table, &[plan.factor.as_str()], plan.levels.as_deref())?;
    run_groupings(table, plan, &[g], out)
}

/// Runs the plan's survival and binary tests for each of `groupings` (e.g.
/// each factor and their cells), in order.
pub fn run_groupings(
    table: &Table,
    plan: &AnalysisPlan,
    groupings: &[Grouping],
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let fail = plan.choices.missing == Missing::Fail;
    if !plan.survival.is_empty() {
        out.notes.push(WHY_SURVIVAL.to_string());
    }
    for spec in &plan.survival {
        let time = read(table, &spec.time, fail, Check::Time)?;
        let event = read(table, &spec.event, fail, Check::Binary)?;
        for g in groupings {
            survival_tests(spec, &time, &event, g, plan.conf_level, out)?;
        }
    }
    for column in &plan.binary {
        let values = read(table, column, fail, Check::Binary)?;
        for g in groupings {
            binary_tests(column, &values, g, plan.conf_level, out)?;
        }
    }
    Ok(())
}

/// What the cells of a column must be.
#[derive(Clone, Copy, PartialEq)]
enum Check {
    /// A time ≥ 0.
    Time,
    /// 0 or 1.
    Binary,
}

/// The cells of `column`, checked (`None`: missing).
fn read(table: &Table, column: &str, fail: bool, check: Check) -> AnalysisResult<Vec<Option<f64>>> {
    let cells: Vec<Option<f64>> = if fail {
        table.numeric_column(column)?.into_iter().map(Some).collect()
    } else {
        table.optional_numeric_column(column)?
    };
    for (row, v) in cells.iter().enumerate() {
        let Some(v) = v else { continue };
        let bad = match check {
            Check::Time => (*v < 0.0).then_some("a time must be ≥ 0"),
            Check::Binary => (*v != 0.0 && *v != 1.0)
                .then_some("must be 0 or 1 (1: the event or outcome happened, 0: it did not / censored)"),
        };
        if let Some(why) = bad {
            return Err(AnalysisError::data(
                table.source(),
                format!("row {} (line {}), column {}: value {v} {why}", row + 1, table.line(row), quoted(column)),
            ));
        }
    }
    Ok(cells)
}

/// The rows of `g` with every one of `columns` present, as (group, values).
fn complete(g: &Grouping, columns: &[&[Option<f64>]]) -> (Vec<usize>, Vec<Vec<f64>>, usize) {
    let mut groups = Vec::new();
    let mut values = vec![Vec::new(); columns.len()];
    let mut missing = 0;
    for (row, group) in g.group.iter().enumerate() {
        let Some(group) = group else { continue };
        if columns.iter().any(|c| c[row].is_none()) {
            missing += 1;
            continue;
        }
        groups.push(*group);
        for (v, c) in values.iter_mut().zip(columns) {
            v.push(c[row].unwrap_or(f64::NAN));
        }
    }
    (groups, values, missing)
}

/// The note of rows left out for missing cells.
fn missing_note(what: &str, missing: usize, out: &mut AnalysisOutput) {
    if missing > 0 {
        out.notes.push(format!("{what}: {missing} row(s) with a missing value were left out"));
    }
}

fn survival_tests(
    spec: &SurvivalSpec,
    time: &[Option<f64>],
    event: &[Option<f64>],
    g: &Grouping,
    conf: f64,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let (groups, values, missing) = complete(g, &[time, event]);
    let what = format!("{} (event {}) by {}", spec.time, spec.event, g.name);
    missing_note(&what, missing, out);
    let events: Vec<bool> = values[1].iter().map(|e| *e == 1.0).collect();
    let k = g.labels.len();
    for (i, label) in g.labels.iter().enumerate() {
        let rows: Vec<usize> = (0..groups.len()).filter(|&r| groups[r] == i).collect();
        if rows.is_empty() {
            continue;
        }
        let t: Vec<f64> = rows.iter().map(|&r| values[0][r]).collect();
        let e: Vec<bool> = rows.iter().map(|&r| events[r]).collect();
        let context = format!("Kaplan–Meier estimate of {what} at {}", quoted(label));
        let km = kaplan_meier(&t, &e, conf, ConfType::Log).map_err(|e| AnalysisError::stats(&context, e))?;
        let col = |f: fn(&crate::stats::survival::KmStep) -> f64| km.steps.iter().map(f).collect::<Vec<f64>>();
        out.analyses.push(AnalysisRecord::from(KaplanMeierRecord {
            metric: spec.time.clone(),
            event: spec.event.clone(),
            effect: g.name.clone(),
            level: label.clone(),
            n: km.n,
            n_events: km.events,
            time: col(|s| s.time),
            n_risk: km.steps.iter().map(|s| s.n_risk).collect(),
            events: km.steps.iter().map(|s| s.events).collect(),
            censored: km.steps.iter().map(|s| s.censored).collect(),
            survival: col(|s| s.survival),
            se: km.steps.iter().map(|s| s.se).collect(),
            ci_low: km.steps.iter().map(|s| s.ci_low).collect(),
            ci_high: km.steps.iter().map(|s| s.ci_high).collect(),
            median: km.median,
            median_ci_low: km.median_ci_low,
            median_ci_high: km.median_ci_high,
            conf_level: km.conf_level,
            conf_type: km.conf_type.name().into(),
        }));
    }
    match log_rank(&values[0], &events, &groups, k) {
        Ok(r) => out.analyses.push(AnalysisRecord::from(LogRankRecord {
            metric: spec.time.clone(),
            event: spec.event.clone(),
            effect: g.name.clone(),
            groups: g.labels.clone(),
            n: r.n,
            observed: r.observed,
            expected: r.expected,
            chi2: r.chi2,
            df: r.df,
            p: r.p,
        })),
        Err(
            e @ (StatsError::InvalidArgument(_) | StatsError::TooFewGroups { .. } | StatsError::ZeroVariance { .. }),
        ) => out.notes.push(format!("{what}: no log-rank test ({e})")),
        Err(e) => return Err(AnalysisError::stats(format!("log-rank test of {what}"), e)),
    }
    Ok(())
}

fn binary_tests(
    column: &str,
    values: &[Option<f64>],
    g: &Grouping,
    conf: f64,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let (groups, v, missing) = complete(g, &[values]);
    let what = format!("{column} by {}", g.name);
    missing_note(&what, missing, out);
    let k = g.labels.len();
    let mut table = vec![[0u64; 2]; k];
    for (group, x) in groups.iter().zip(&v[0]) {
        table[*group][usize::from(*x == 0.0)] += 1;
    }
    let used: Vec<usize> = (0..k).filter(|&i| table[i][0] + table[i][1] > 0).collect();
    let levels: Vec<String> = used.iter().map(|&i| g.labels[i].clone()).collect();
    let table: Vec<[u64; 2]> = used.iter().map(|&i| table[i]).collect();
    if table.len() < 2 {
        out.notes.push(format!("{what}: fewer than two groups have observations; not tested"));
        return Ok(());
    }
    let flat: Vec<u64> = table.iter().flatten().copied().collect();
    let chi = match chi_square(&flat, table.len(), 2, true) {
        Ok(c) => Some(c),
        Err(e) => {
            out.notes.push(format!("{what}: no χ² test ({e})"));
            None
        }
    };
    if table.len() == 2 {
        let f = fisher_exact([table[0], table[1]], Alternative::TwoSided, conf)
            .map_err(|e| AnalysisError::stats(format!("Fisher's exact test of {what}"), e))?;
        let finite = |x: f64| x.is_finite().then_some(x);
        out.analyses.push(AnalysisRecord::from(FisherRecord {
            metric: column.to_string(),
            effect: g.name.clone(),
            a: levels[0].clone(),
            b: levels[1].clone(),
            table: [table[0], table[1]],
            p: f.p,
            p_less: f.p_less,
            p_greater: f.p_greater,
            odds_ratio: finite(f.odds_ratio),
            ci_low: f.ci_low,
            ci_high: finite(f.ci_high),
            conf_level: conf,
            alternative: "two.sided".into(),
        }));
    }
    if let Some(c) = chi {
        if c.min_expected < 5.0 {
            out.notes.push(if table.len() == 2 {
                format!(
                    "{what}: an expected count is below 5 (smallest {:.2}), so the χ² approximation is poor; read Fisher's exact test",
                    c.min_expected
                )
            } else {
                format!(
                    "{what}: an expected count is below 5 (smallest {:.2}), so the χ² approximation is poor; interpret its p with care",
                    c.min_expected
                )
            });
        }
        out.analyses.push(AnalysisRecord::from(ChiSquareRecord {
            metric: column.to_string(),
            effect: g.name.clone(),
            levels,
            expected: c.expected.chunks(2).map(|e| [e[0], e[1]]).collect(),
            table,
            chi2: c.chi2,
            df: c.df,
            p: c.p,
            yates: c.yates,
            min_expected: c.min_expected,
            cramers_v: c.cramers_v,
            n: c.n,
        }));
    }
    Ok(())
}

/// The output of a plan that names no metric, only survival or binary
/// outcomes: the groups of the factor and the participants (rows) in them.
pub fn outcomes_only(table: &Table, plan: &AnalysisPlan) -> AnalysisResult<AnalysisOutput> {
    let g = grouping(table, &[plan.factor.as_str()], plan.levels.as_deref())?;
    let mut out = AnalysisOutput {
        design: plan.design,
        subject: plan.subject.clone(),
        factor: plan.factor.clone(),
        metrics: Vec::new(),
        table: None,
        levels: g.labels.clone(),
        n_subjects: g.group.iter().filter(|x| x.is_some()).count(),
        analyses: Vec::new(),
        notes: Vec::new(),
        factors: Vec::new(),
    };
    if let Some((field, message)) = fault(plan) {
        return Err(AnalysisError::Invalid(format!("the analysis `{field}`: {message}")));
    }
    run_groupings(table, plan, &[g], &mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse() {
        assert_eq!(SurvivalSpec::parse("t:e").unwrap(), SurvivalSpec { time: "t".into(), event: "e".into() });
        for bad in ["t", "t:", ":e", "a:b:c"] {
            assert!(SurvivalSpec::parse(bad).is_err(), "{bad}");
        }
    }
}
