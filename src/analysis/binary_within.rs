//! Binary (0/1) outcomes of a within design, `[analysis] binary = ["COL",
//! …]` with `design = "within"`: every participant has the outcome at
//! every level, so the levels are compared on the pairs — McNemar's test
//! for two levels (the exact binomial test of the discordant pairs below
//! [`super::nonparametric::MCNEMAR_EXACT_BELOW`] of them, else the
//! continuity-corrected χ²; R `mcnemar.test`, `binom.test`) and Cochran's Q
//! for three or more (Cochran 1950) — by the kernels and records of the
//! rank tests ([`super::nonparametric::paired_binary`]). A between design's
//! binary columns get Fisher's exact test and χ² instead
//! ([`super::survival`]).
//!
//! `study run`, `study analyze` and `check --seeds` run these tests from
//! the long-format data of the plan (its columns include the binary ones,
//! [`columns`]); the power sweep tracks them ([`track`], [`compute`]). A
//! binary column that is also a metric analysed with the rank tests gets
//! its test there once, not twice.

use super::error::{AnalysisError, AnalysisResult};
use super::kinds::nonparametric::{COCHRAN_Q, MCNEMAR};
use super::plan::{AnalysisOutput, AnalysisPlan, PlannedTest};
use super::AnalysisRecord;
use crate::data::shown::quoted;
use crate::data::{Design, LongData};

/// The binary columns analysed on the pairs: the plan's `binary` columns
/// in a within design, none in a between design.
pub fn columns(plan: &AnalysisPlan) -> &[String] {
    match plan.design {
        Design::Within => &plan.binary,
        Design::Between => &[],
    }
}

/// Appends the tracked test of each binary column ([`columns`]) to `out`:
/// McNemar's test of levels 0 and 1 (two levels), Cochran's Q (three or
/// more; `a` and `b` empty).
pub fn track(plan: &AnalysisPlan, levels: &[String], out: &mut Vec<PlannedTest>) {
    for column in columns(plan) {
        let (analysis, a, b) = match levels {
            [a, b] => (&MCNEMAR, a.clone(), b.clone()),
            _ => (&COCHRAN_Q, String::new(), String::new()),
        };
        out.push(PlannedTest { analysis, metric: column.clone(), a, b });
    }
}

/// The test of the binary `column` on `data`: an error naming the
/// participant and level of a value that is not 0 or 1; `Ok(None)` with a
/// note where the test is undefined.
pub fn compute(data: &LongData, column: &str, notes: &mut Vec<String>) -> AnalysisResult<Option<AnalysisRecord>> {
    let matrix = data.within_matrix(column);
    let k = data.levels.len();
    if let Some(i) = matrix.iter().position(|&v| v != 0.0 && v != 1.0) {
        return Err(AnalysisError::Invalid(format!(
            "the binary column {}: participant {} at level {} has the value {}; a binary outcome must be 0 or 1",
            quoted(column),
            quoted(&data.subjects[i / k]),
            quoted(&data.levels[i % k]),
            matrix[i]
        )));
    }
    Ok(super::nonparametric::paired_binary(data, column, &matrix, notes))
}

/// Runs the test of every binary column of a within plan on `data`,
/// appending records and notes to `out`.
pub fn run(data: &LongData, plan: &AnalysisPlan, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    for column in columns(plan) {
        let kept = super::realdata::complete(data, &[column], column, &mut out.notes)?;
        let record = compute(&kept, column, &mut out.notes)?;
        // a metric analysed with the rank tests has had this test there
        if plan.tests.nonparametric && plan.metrics.contains(column) {
            continue;
        }
        out.analyses.extend(record);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(k: usize, values: &[f64]) -> LongData {
        let n = values.len() / k;
        LongData {
            design: Design::Within,
            levels: (0..k).map(|l| format!("l{l}")).collect(),
            subjects: (0..n).map(|s| format!("s{s}")).collect(),
            dropped_subjects: Vec::new(),
            columns: vec![("y".into(), values.to_vec())],
            cells: (0..n).flat_map(|s| (0..k).map(move |l| (s, l))).collect(),
        }
    }

    #[test]
    fn two_levels_mcnemar_three_cochran_and_bad_values_refused() {
        let two = data(2, &[1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0]);
        let mut notes = Vec::new();
        let r = compute(&two, "y", &mut notes).unwrap().unwrap();
        assert_eq!(r.kind(), &MCNEMAR);
        let three = data(3, &[1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0]);
        assert_eq!(compute(&three, "y", &mut notes).unwrap().unwrap().kind(), &COCHRAN_Q);
        let bad = data(2, &[1.0, 0.5, 0.0, 1.0]);
        let e = compute(&bad, "y", &mut notes).unwrap_err().to_string();
        assert!(e.contains("'s0'") && e.contains("'l1'") && e.contains("0.5"), "{e}");
    }
}
