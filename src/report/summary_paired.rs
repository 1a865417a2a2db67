//! The terminal summary of the results real data add: the paired t-tests
//! of a design with two within levels and the repeated-measures
//! correlations ([`super::summary`] calls these).

use super::summary::TextTable;
use crate::analysis::kinds::describe::DescriptivesRecord;
use crate::analysis::kinds::paired::PairedTRecord;
use crate::analysis::kinds::rm_corr::RmCorrRecord;
use crate::analysis::kinds::scales::{IccRecord, OmegaRecord};
use crate::analysis::{AnalysisOutput, AnalysisRecord};
use crate::stats::apa;

/// The summary's head and table of the paired t-tests, `None` when the
/// output has none.
pub(crate) fn paired_tests(output: &AnalysisOutput) -> Option<String> {
    let rows: Vec<Vec<String>> = output
        .analyses
        .iter()
        .filter_map(AnalysisRecord::get::<PairedTRecord>)
        .map(|PairedTRecord { metric, result: x, .. }| {
            vec![
                metric.clone(),
                x.n.to_string(),
                apa::fmt_fixed(x.mean_diff, 3),
                apa::apa_t(x.t, x.df, x.p),
                format!(
                    "{} [{}, {}]",
                    apa::fmt_fixed(x.dz, 2),
                    apa::fmt_fixed(x.dz_ci_low, 2),
                    apa::fmt_fixed(x.dz_ci_high, 2)
                ),
                apa::fmt_fixed(x.g_av, 2),
            ]
        })
        .collect();
    if rows.is_empty() {
        return None;
    }
    let levels = &output.levels;
    let mut text = format!(
        "Paired t-test ({} − {}), n = {} participants\n\
         Difference: first minus second level; d_z: mean difference / SD of the differences\n\n",
        levels[0], levels[1], output.n_subjects
    );
    let mut table = TextTable::new(&["Metric", "n", "Difference", "Result", "d_z [CI]", "g_av"]);
    rows.into_iter().for_each(|row| table.push(row));
    text.push_str(&table.render());
    Some(text)
}

/// The head of the summary of an analysis without a factor.
pub(crate) fn unit_head(output: &AnalysisOutput) -> String {
    let mut text = format!("One row per unit (no factor), n = {}\n", output.n_subjects);
    let described: Vec<String> = output
        .analyses
        .iter()
        .filter_map(AnalysisRecord::get::<DescriptivesRecord>)
        .map(|DescriptivesRecord { metric, result, .. }| {
            format!(
                "  {metric}: M = {}, SD = {}, n = {}",
                apa::fmt_fixed(result.mean, 2),
                apa::fmt_fixed(result.sd, 2),
                result.n
            )
        })
        .collect();
    if !described.is_empty() {
        text.push_str(&described.join("\n"));
        text.push('\n');
    }
    text
}

/// The line of a repeated-measures correlation, an ω or an ICC.
pub(crate) fn extra_line(record: &AnalysisRecord) -> Option<String> {
    if let Some(OmegaRecord { scale, omega_total, k, n, .. }) = record.get() {
        return Some(format!(
            "McDonald's ω total of {scale} ({k} items, n = {n}): ω = {}\n",
            apa::fmt_fixed(*omega_total, 3)
        ));
    }
    if let Some(r) = record.get::<IccRecord>() {
        let IccRecord { metric, icc, f, df1, df2, p, ci_low, ci_high, .. } = r;
        let value = |x: &Option<f64>| x.map_or_else(|| "NA".to_string(), |v| apa::fmt_fixed(v, 3));
        return Some(format!(
            "{metric}: {} = {} [{}, {}], {}\n",
            r.form_name(),
            value(icc),
            value(ci_low),
            value(ci_high),
            apa::apa_f(*f, *df1, *df2, *p)
        ));
    }
    let RmCorrRecord { x, y, result } = record.get()?;
    Some(format!(
        "\n{x} vs {y}: repeated-measures r_rm({}) = {} [{}, {}], {}, {} participants\n",
        apa::fmt_fixed(result.df, 0),
        apa::fmt_fixed(result.r, 3),
        apa::fmt_fixed(result.ci_low, 3),
        apa::fmt_fixed(result.ci_high, 3),
        apa::apa_p(result.p),
        result.n_subjects
    ))
}
