//! The CSV tables of a factorial analysis: `factorial_anova.csv` (every
//! effect with its corrections), `emmeans.csv` (the marginal means) and
//! `emmeans_contrasts.csv` (the pairwise contrasts), one row per record.

use std::path::Path;

use crate::analysis::factorial::{By, EmmContrastRow, EmmeanRow, FactorialAnovaRow};
use crate::analysis::kinds::factorial::{EmmeanRecord, EmmeansContrastRecord, FactorialAnovaRecord};
use crate::analysis::AnalysisRecord;
use crate::report::error::ReportResult;
use crate::report::frame::{write_csv, FrameBuilder};

/// A column of a table: its name and how a row gives its value.
type Column<T> = (&'static str, fn(&T) -> f64);
/// A text column.
type TextColumn<T> = (&'static str, fn(&T) -> String);

/// `factor=level;…` of a `by` group (empty for a main effect).
fn by_cell(by: &By) -> String {
    by.0.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(";")
}

/// Writes `rows` (metric, record) as `dir/name` with the metric, the `text`
/// columns and the `numbers`; nothing when there are no rows.
fn table<T>(
    dir: &Path,
    name: &str,
    rows: &[(&String, &T)],
    text: &[TextColumn<T>],
    numbers: &[Column<T>],
) -> ReportResult<()> {
    if rows.is_empty() {
        return Ok(());
    }
    let mut b = FrameBuilder::new().text("metric", rows.iter().map(|r| r.0));
    for (column, f) in text {
        b = b.text(column, rows.iter().map(|r| f(r.1)));
    }
    for (column, f) in numbers {
        b = b.float(column, rows.iter().map(|r| f(r.1)));
    }
    write_csv(&mut b.build()?, &dir.join(name))
}

/// The records `pick` selects, with their metric.
fn rows<'a, T>(
    records: &'a [AnalysisRecord],
    pick: impl Fn(&'a AnalysisRecord) -> Option<(&'a String, &'a T)>,
) -> Vec<(&'a String, &'a T)> {
    records.iter().filter_map(pick).collect()
}

/// Writes the factorial tables that `records` have rows for into `dir`.
pub fn write(dir: &Path, records: &[AnalysisRecord]) -> ReportResult<()> {
    let anova = rows(records, |r| r.get::<FactorialAnovaRecord>().map(|x| (&x.metric, &x.result)));
    // the type of the sums of squares is a whole number (2 or 3), written as one
    let anova_text: [TextColumn<FactorialAnovaRow>; 2] =
        [("effect", |r| r.effect.clone()), ("ss_type", |r| r.ss_type.to_string())];
    let anova_numbers: [Column<FactorialAnovaRow>; 17] = [
        ("ss", |r| r.ss),
        ("ss_error", |r| r.ss_error),
        ("df1", |r| r.df1),
        ("df2", |r| r.df2),
        ("mse", |r| r.mse),
        ("F", |r| r.f),
        ("p", |r| r.p),
        ("partial_eta_sq", |r| r.partial_eta_sq),
        ("generalized_eta_sq", |r| r.generalized_eta_sq),
        ("mauchly_w", |r| r.within.as_ref().and_then(|w| w.mauchly_w).unwrap_or(f64::NAN)),
        ("mauchly_p", |r| r.within.as_ref().and_then(|w| w.mauchly_p).unwrap_or(f64::NAN)),
        ("eps_gg", |r| r.within.as_ref().map_or(f64::NAN, |w| w.eps_gg)),
        ("eps_hf", |r| r.within.as_ref().and_then(|w| w.eps_hf).unwrap_or(f64::NAN)),
        ("df1_gg", |r| r.within.as_ref().map_or(f64::NAN, |w| w.df1_gg)),
        ("df2_gg", |r| r.within.as_ref().map_or(f64::NAN, |w| w.df2_gg)),
        ("p_gg", |r| r.within.as_ref().map_or(f64::NAN, |w| w.p_gg)),
        ("p_hf", |r| r.within.as_ref().map_or(f64::NAN, |w| w.p_hf)),
    ];
    table(dir, "factorial_anova.csv", &anova, &anova_text, &anova_numbers)?;
    let means = rows(records, |r| r.get::<EmmeanRecord>().map(|x| (&x.metric, &x.result)));
    let mean_text: [TextColumn<EmmeanRow>; 4] = [
        ("effect", |r| r.effect.clone()),
        ("by", |r| by_cell(&r.by)),
        ("level", |r| r.level.clone()),
        ("model", |r| r.model.to_string()),
    ];
    let mean_numbers: [Column<EmmeanRow>; 5] = [
        ("emmean", |r| r.emmean),
        ("se", |r| r.se),
        ("df", |r| r.df),
        ("ci_low", |r| r.ci_low),
        ("ci_high", |r| r.ci_high),
    ];
    table(dir, "emmeans.csv", &means, &mean_text, &mean_numbers)?;
    let pairs = rows(records, |r| r.get::<EmmeansContrastRecord>().map(|x| (&x.metric, &x.result)));
    let pair_text: [TextColumn<EmmContrastRow>; 6] = [
        ("effect", |r| r.effect.clone()),
        ("by", |r| by_cell(&r.by)),
        ("a", |r| r.a.clone()),
        ("b", |r| r.b.clone()),
        ("adjust", |r| r.adjust.to_string()),
        ("model", |r| r.model.to_string()),
    ];
    let pair_numbers: [Column<EmmContrastRow>; 7] = [
        ("estimate", |r| r.estimate),
        ("se", |r| r.se),
        ("df", |r| r.df),
        ("t", |r| r.t),
        ("p_adj", |r| r.p_adj),
        ("ci_low", |r| r.ci_low),
        ("ci_high", |r| r.ci_high),
    ];
    table(dir, "emmeans_contrasts.csv", &pairs, &pair_text, &pair_numbers)
}
