//! The power sweep's hook of the factorial analysis: the tracked tests of
//! a plan of several factors are its effects ([`crate::analysis::design`]:
//! per metric every main effect and interaction, a `factorial_anova` test
//! whose `a` names the effect readably, `gaze × undo`), computed on a
//! simulated cohort's analysed table laid out by the one factorial builder
//! ([`FactorialData::from_table`], as `study run` and `study analyze` lay
//! it out) with the kernel `study run` calls
//! ([`crate::stats::factorial::mixed_anova`]; for type II sums of squares
//! [`crate::stats::factorial::between_anova`]) and read through the kind's
//! contract ([`FACTORIAL_ANOVA`]): p is the uncorrected `p`, the effect size
//! generalised η², the statistic F. The descriptives, Levene's test and
//! the marginal means, which track no hypothesis, are not computed.

use serde::Serialize;

use super::cohort::PowerCohort;
use super::fast::{Outcome, PowerTest};
use crate::analysis::design::tracked_tests;
use crate::analysis::kinds::factorial::FACTORIAL_ANOVA;
use crate::analysis::FactorialPlan;
use crate::data::factorial::FactorialData;
use crate::data::Table;
use crate::power::error::{PowerError, PowerResult};
use crate::stats::factorial::{between_anova, mixed_anova, SsType};

/// The tests [`evaluate`] fills, in its order ([`tracked_tests`]).
pub fn tests(plan: &FactorialPlan) -> Vec<PowerTest> {
    tracked_tests(plan)
}

/// The analysed rows of the cohort of `n` participants simulated with
/// `seed`, laid out for `plan` ([`FactorialData::from_table`]).
pub fn cohort_data(model: &PowerCohort, plan: &FactorialPlan, seed: u64, n: usize) -> PowerResult<FactorialData> {
    Ok(cohort(model, plan, seed, n)?.1)
}

/// The analysed table of the cohort of `n` participants simulated with
/// `seed`, and its rows laid out for `plan` ([`cohort_data`]).
pub fn cohort(model: &PowerCohort, plan: &FactorialPlan, seed: u64, n: usize) -> PowerResult<(Table, FactorialData)> {
    let table = model.table(seed, n)?;
    let data = FactorialData::from_table(&table, &plan.subject, &plan.factors, &plan.metrics, plan.aggregate)?;
    Ok((table, data))
}

/// The factorial layout of a cohort's analysed table, or `None` when this
/// cohort cannot be laid out (say a between cell without participants).
pub fn layout(table: &Table, plan: &FactorialPlan) -> Option<FactorialData> {
    FactorialData::from_table(table, &plan.subject, &plan.factors, &plan.metrics, plan.aggregate).ok()
}

/// Checks that `table` has every column `plan` reads (the subject, the
/// factors and the metrics).
pub fn check_columns(table: &Table, plan: &FactorialPlan) -> PowerResult<()> {
    let names = table.column_names();
    let wanted = std::iter::once(&plan.subject).chain(plan.factors.iter().map(|f| &f.name)).chain(&plan.metrics);
    for column in wanted {
        if !names.contains(column) {
            return Err(PowerError::data(
                table.source(),
                format!("has no column '{column}' (columns: {})", names.join(", ")),
            ));
        }
    }
    Ok(())
}

/// The fields of a `factorial_anova` record its kind's contract reads.
#[derive(Serialize)]
struct Effect {
    #[serde(rename = "F")]
    f: f64,
    df1: f64,
    df2: f64,
    p: f64,
    generalized_eta_sq: f64,
}

/// Computes the outcomes of [`tests`]`(plan)` on `data` into `out` (cleared
/// first), in that order: per metric the kernel's effects. A metric whose
/// kernel fails (say no error variance) gets [`Outcome::FAILED`] for every
/// effect.
pub fn evaluate(data: &FactorialData, plan: &FactorialPlan, out: &mut Vec<Outcome>) {
    out.clear();
    let design = data.design();
    let effects = crate::analysis::design::effects(&plan.factors).len();
    for metric in &plan.metrics {
        let Some(values) = data.values(metric) else {
            out.extend(std::iter::repeat_n(Outcome::FAILED, effects));
            continue;
        };
        let rows: Result<Vec<Effect>, _> = if plan.ss_type == 2 {
            between_anova(&design.between, values, &data.groups, SsType::Two).map(|r| {
                r.effects
                    .iter()
                    .map(|e| Effect {
                        f: e.f,
                        df1: e.df1,
                        df2: e.df2,
                        p: e.p,
                        // every factor manipulated, one error term: η²G = η²p (as the analysis)
                        generalized_eta_sq: e.ss / (e.ss + r.ss_error),
                    })
                    .collect()
            })
        } else {
            mixed_anova(&design, values, &data.groups).map(|r| {
                r.effects
                    .iter()
                    .map(|e| Effect {
                        f: e.f,
                        df1: e.df1,
                        df2: e.df2,
                        p: e.p,
                        generalized_eta_sq: e.generalized_eta_sq,
                    })
                    .collect()
            })
        };
        match rows {
            Ok(rows) if rows.len() == effects => {
                out.extend(rows.iter().map(|r| Outcome::of(FACTORIAL_ANOVA.summary_of(r))));
            }
            _ => out.extend(std::iter::repeat_n(Outcome::FAILED, effects)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{run_factorial, AnalysisRecord};
    use crate::data::factorial::{Aggregate, FactorSpec, Role};

    fn table(csv: &str) -> (tempfile::TempDir, Table) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rows.csv");
        std::fs::write(&path, csv).unwrap();
        let table = Table::read_csv(&path).unwrap();
        (dir, table)
    }

    fn plan(factors: Vec<FactorSpec>, ss_type: u8) -> FactorialPlan {
        FactorialPlan {
            subject: "participant".into(),
            factors,
            metrics: vec!["y".into(), "z".into()],
            aggregate: Aggregate::None,
            ss_type,
            posthoc_model: crate::analysis::factorial::PosthocModel::Multivariate,
            adjust: crate::analysis::factorial::Adjust::Tukey,
            conf_level: 0.95,
            covariates: Vec::new(),
        }
    }

    fn factor(name: &str, role: Role) -> FactorSpec {
        FactorSpec { name: name.into(), role, levels: None }
    }

    /// The fast path's F and p of every effect are bit-identical to the
    /// `factorial_anova` records of the analysis `study run` and `study
    /// analyze` run on the same table.
    fn same_as_the_analysis(csv: &str, plan: &FactorialPlan) {
        let (_dir, table) = table(csv);
        let output = run_factorial(&table, plan).unwrap();
        let records: Vec<_> = output
            .analyses
            .iter()
            .filter_map(AnalysisRecord::get::<crate::analysis::kinds::factorial::FactorialAnovaRecord>)
            .map(|r| (r.metric.clone(), r.result.clone()))
            .collect();
        let data =
            FactorialData::from_table(&table, &plan.subject, &plan.factors, &plan.metrics, plan.aggregate).unwrap();
        let mut out = Vec::new();
        evaluate(&data, plan, &mut out);
        let planned = tests(plan);
        assert_eq!(out.len(), planned.len());
        assert_eq!(records.len(), planned.len());
        for ((o, t), (metric, row)) in out.iter().zip(&planned).zip(&records) {
            assert_eq!(&t.metric, metric);
            assert_eq!(t.a, crate::analysis::design::readable(&row.effect));
            assert_eq!(o.statistic.to_bits(), row.f.to_bits(), "F of {metric} {}", row.effect);
            assert_eq!(o.p.to_bits(), row.p.to_bits(), "p of {metric} {}", row.effect);
            assert_eq!(o.effect.to_bits(), row.generalized_eta_sq.to_bits());
        }
    }

    const BETWEEN: &str = "participant,condition,gender,y,z\n\
        1,C1,female,3.1,10\n2,C1,male,2.4,12\n3,C2,female,4.0,9\n4,C2,male,3.2,15\n\
        5,C1,female,2.9,11\n6,C1,male,2.2,14\n7,C2,female,4.4,8\n8,C2,male,3.9,13\n\
        9,C1,male,2.8,10\n10,C2,female,3.7,12\n11,C2,male,3.0,16\n";

    #[test]
    fn two_between_factors_type_three_and_two() {
        let factors = vec![factor("condition", Role::Between), factor("gender", Role::Between)];
        same_as_the_analysis(BETWEEN, &plan(factors.clone(), 3));
        same_as_the_analysis(BETWEEN, &plan(factors, 2));
    }

    #[test]
    fn between_by_within() {
        let mut csv = String::from("participant,group,time,y,z\n");
        let ys = [[1.0, 2.5, 2.0], [2.0, 2.2, 3.5], [1.5, 3.0, 2.4], [3.0, 3.1, 5.0], [2.2, 4.0, 4.1], [1.1, 1.9, 3.3]];
        for (s, row) in ys.iter().enumerate() {
            let group = if s % 2 == 0 { "a" } else { "b" };
            for (t, y) in row.iter().enumerate() {
                csv.push_str(&format!("{s},{group},t{t},{y},{}\n", y * y + s as f64));
            }
        }
        let factors = vec![factor("time", Role::Within), factor("group", Role::Between)];
        same_as_the_analysis(&csv, &plan(factors, 3));
    }
}
