//! The parts of an analysis that real data need: notes on what missing
//! values left out, the paired t-test of two within levels, the
//! repeated-measures correlation of a within design, and correlation
//! matrices with pairwise deletion. [`super::plan`] calls them.

use crate::stats::pairwise::PAdjust;
use std::borrow::Cow;

use super::kinds;
use super::kinds::correlation::MatrixRecord;
use super::kinds::paired::PairedResult;
use super::units::representable;
use super::{AnalysisOutput, AnalysisRecord};
use crate::analysis::error::{AnalysisError, AnalysisResult};
use crate::data::missing::{Dropped, SkippedRow};
use crate::data::shown::quoted;
use crate::data::{Design, LongData, Missing};
use crate::stats::{self, Alternative};

/// The complete cases of `columns` for the analysis `what`, with a note
/// naming every participant (and its missing cells) left out; an error
/// when fewer than two participants remain.
pub(crate) fn complete<'a>(
    data: &'a LongData,
    columns: &[&str],
    what: &str,
    notes: &mut Vec<String>,
) -> AnalysisResult<Cow<'a, LongData>> {
    let (kept, dropped) = data.complete(columns);
    if dropped.is_empty() {
        return Ok(kept);
    }
    let note = dropped_note(what, data.design, &dropped);
    if kept.subjects.len() < 2 {
        return Err(AnalysisError::Invalid(format!(
            "{note}, and only {} participant(s) remain, too few to analyse: fill the missing cells (--missing fail \
             names the first one with its line)",
            kept.subjects.len()
        )));
    }
    notes.push(note);
    Ok(kept)
}

/// "rt: 2 participant(s) with a missing value were left out (listwise
/// deletion): 'p3' (rt at 'b'), …".
fn dropped_note(what: &str, design: Design, dropped: &[Dropped]) -> String {
    let unit = match design {
        Design::Within => "participant(s) with a missing value at some level",
        Design::Between => "participant(s) with a missing value",
    };
    let list: Vec<String> = dropped.iter().map(Dropped::describe).collect();
    format!("{what}: {} {unit} were left out (listwise deletion): {}", dropped.len(), list.join(", "))
}

/// The note of rows left out for want of a participant or a level.
pub(crate) fn skipped_note(skipped: &[SkippedRow]) -> Option<String> {
    if skipped.is_empty() {
        return None;
    }
    let list: Vec<String> =
        skipped.iter().map(|s| format!("row {} (line {}, no {})", s.row + 1, s.line, quoted(&s.column))).collect();
    Some(format!("{} row(s) without a participant or a level were left out: {}", skipped.len(), list.join(", ")))
}

/// Whether a metric of `plan` is analysed by the paired t-test: a within
/// design with two levels.
pub(crate) fn paired(design: Design, levels: usize) -> bool {
    design == Design::Within && levels == 2
}

/// The paired t-test of `metric` between the two levels, first minus
/// second, with d_z and its interval and g_av.
pub(crate) fn paired_metric(data: &LongData, metric: &str, conf: f64, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let n = data.subjects.len();
    let matrix = data.within_matrix(metric);
    let a: Vec<f64> = (0..n).map(|s| matrix[s * 2]).collect();
    let b: Vec<f64> = (0..n).map(|s| matrix[s * 2 + 1]).collect();
    let context = format!("paired t-test of {metric}");
    let test = match stats::ttest::paired_t(&a, &b, Alternative::TwoSided, conf) {
        Ok(test) => test,
        Err(stats::StatsError::ZeroVariance { .. }) => {
            out.notes.push(format!(
                "{metric}: the paired t-test is undefined because every participant has the same difference \
                 between {} and {}; not tested",
                quoted(&data.levels[0]),
                quoted(&data.levels[1])
            ));
            return Ok(());
        }
        Err(e) => return Err(AnalysisError::stats(&context, e)),
    };
    let effect = stats::ttest::paired_effect_sizes(&a, &b, conf).map_err(|e| AnalysisError::stats(&context, e))?;
    representable(&context, metric, &[test.mean_diff, test.ci_low, test.ci_high])?;
    let mean = |v: &[f64]| stats::descriptive::describe(v, conf).map(|d| d.mean);
    let (mean_a, mean_b) = (
        mean(&a).map_err(|e| AnalysisError::stats(&context, e))?,
        mean(&b).map_err(|e| AnalysisError::stats(&context, e))?,
    );
    out.analyses.push(AnalysisRecord::from(kinds::paired::PairedTRecord {
        metric: metric.to_string(),
        a: data.levels[0].clone(),
        b: data.levels[1].clone(),
        result: PairedResult::new(&test, &effect, mean_a, mean_b),
    }));
    Ok(())
}

/// The repeated-measures correlation of `x` and `y` over the participants'
/// rows (complete cases), or a note saying why it is not defined (fewer
/// than three participants, a variable constant within every participant).
pub(crate) fn rm_corr(data: &LongData, x: &str, y: &str, conf: f64, out: &mut AnalysisOutput) {
    let subjects: Vec<usize> = data.cells.iter().map(|&(s, _)| s).collect();
    let (xs, ys) = (data.column(x).unwrap_or(&[]), data.column(y).unwrap_or(&[]));
    match stats::rm_corr::rm_corr(&subjects, xs, ys, conf) {
        Ok(result) => {
            out.analyses.push(AnalysisRecord::from(kinds::rm_corr::RmCorrRecord {
                x: x.to_string(),
                y: y.to_string(),
                result,
            }));
        }
        Err(e) => out.notes.push(format!("{x} vs {y}: the repeated-measures correlation is not computed: {e}")),
    }
}

/// The Pearson correlation matrix of `metrics` over the kept rows: with
/// [`Missing::Pairwise`] each pair over the rows complete in both (n is
/// then the smallest pair's), else over the rows complete in every metric.
/// The symmetric matrix of `p` adjusted by `method` over the family of its
/// k(k − 1)/2 pairs above the diagonal (R's `p.adjust(p[upper.tri(p)])`);
/// the diagonal is 0.
fn adjusted_matrix(p: &[Vec<f64>], method: PAdjust) -> Vec<Vec<f64>> {
    let k = p.len();
    let upper: Vec<(usize, usize)> = (0..k).flat_map(|i| (i + 1..k).map(move |j| (i, j))).collect();
    let adjusted = crate::stats::pairwise::p_adjust(&upper.iter().map(|&(i, j)| p[i][j]).collect::<Vec<_>>(), method);
    let mut out = vec![vec![0.0; k]; k];
    for (&(i, j), q) in upper.iter().zip(adjusted) {
        (out[i][j], out[j][i]) = (q, q);
    }
    out
}

pub(crate) fn correlation_matrix(
    data: &LongData,
    metrics: &[String],
    missing: Missing,
    adjust: Option<PAdjust>,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let names: Vec<&str> = metrics.iter().map(String::as_str).collect();
    if missing != Missing::Pairwise || !data.has_missing(&names) {
        let kept = complete(data, &names, "correlation matrix", &mut out.notes)?;
        let vars: Vec<&[f64]> = metrics.iter().map(|m| kept.column(m).unwrap_or(&[])).collect();
        let matrix = stats::correlation::correlation_matrix(&vars, stats::correlation::CorrMethod::Pearson)
            .map_err(|e| AnalysisError::stats("correlation matrix of the metrics", e))?;
        let p_adjusted = adjust.map(|method| adjusted_matrix(&matrix.p, method));
        out.analyses.push(AnalysisRecord::from(MatrixRecord {
            variables: metrics.to_vec(),
            r: matrix.r,
            p: matrix.p,
            n: matrix.n,
            adjust,
            p_adjusted,
        }));
        return Ok(());
    }
    let k = metrics.len();
    let mut r = vec![vec![1.0; k]; k];
    let mut p = vec![vec![0.0; k]; k];
    let mut n_min = usize::MAX;
    for i in 0..k {
        for j in i + 1..k {
            let (xs, ys) = (data.column(&metrics[i]).unwrap_or(&[]), data.column(&metrics[j]).unwrap_or(&[]));
            let (a, b): (Vec<f64>, Vec<f64>) =
                xs.iter().zip(ys).filter(|(x, y)| !x.is_nan() && !y.is_nan()).map(|(x, y)| (*x, *y)).unzip();
            n_min = n_min.min(a.len());
            let context = format!("correlation of {} and {} (pairwise deletion)", metrics[i], metrics[j]);
            let pair = stats::correlation::correlation_matrix(&[&a, &b], stats::correlation::CorrMethod::Pearson)
                .map_err(|e| AnalysisError::stats(context, e))?;
            (r[i][j], r[j][i]) = (pair.r[0][1], pair.r[0][1]);
            (p[i][j], p[j][i]) = (pair.p[0][1], pair.p[0][1]);
        }
    }
    out.notes.push(format!(
        "correlation matrix: pairwise deletion, each r over the rows complete in its two metrics (n = {n_min} \
         for the pair with the fewest)"
    ));
    let p_adjusted = adjust.map(|method| adjusted_matrix(&p, method));
    out.analyses.push(AnalysisRecord::from(MatrixRecord {
        variables: metrics.to_vec(),
        r,
        p,
        n: n_min,
        adjust,
        p_adjusted,
    }));
    Ok(())
}
