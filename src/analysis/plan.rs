//! Executing an analysis plan over long-format data, and the one place
//! that decides which tests run for a design ([`metric_tests`],
//! [`AnalysisPlan::tracked_tests`]): `study run`, `study analyze` and the
//! power sweep all ask here.

use serde::{Deserialize, Serialize};

use super::families::Tests;
use super::kinds::{anova, correlation, describe, posthoc, ttest, Kind};
use super::realdata;
use super::units::representable;
use super::AnalysisRecord;
use crate::analysis::error::{AnalysisError, AnalysisResult};
use crate::data::shown::quoted;
use crate::data::{Design, LongData, Table};
use crate::stats::{self, Alternative};

/// What to analyse: the design, the columns and the optional extras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalysisPlan {
    /// Within or between participants.
    pub design: Design,
    /// Column naming the participant.
    pub subject: String,
    /// Column naming the level of the factor.
    pub factor: String,
    /// Levels to analyse, in this order; all levels (in order of first
    /// appearance) when absent.
    #[serde(default)]
    pub levels: Option<Vec<String>>,
    /// Levels only described (descriptive statistics per metric), not
    /// tested: e.g. a baseline run outside the comparison.
    #[serde(default)]
    pub describe_levels: Vec<String>,
    /// Metric columns, each analysed on its own.
    pub metrics: Vec<String>,
    /// Questionnaire item columns for Cronbach's α (empty: no α).
    #[serde(default)]
    pub items: Vec<String>,
    /// Pairs of columns for Pearson and Spearman correlations (in a study file
    /// `[[X, Y], …]`: an entry of another length is an error, see [`super::pairs`]).
    #[serde(default, deserialize_with = "super::pairs::deserialize")]
    pub correlate: Vec<(String, String)>,
    /// Confidence level of every interval.
    #[serde(default = "default_conf_level")]
    pub conf_level: f64,
    /// Also compute the Pearson correlation matrix of all metrics (within
    /// design, over participant × level rows).
    #[serde(default)]
    pub correlation_matrix: bool,
    /// Count the observable events per level (interaction patterns); needs
    /// an episodes table with an `events` column, so only `study run` does it.
    #[serde(default)]
    pub event_counts: bool,
    /// The families of tests: parametric (the default), nonparametric, and
    /// the assumption checks (see [`super::families`]).
    #[serde(default, skip_serializing_if = "Tests::is_default")]
    #[schemars(with = "Vec<super::families::TestFamily>")]
    pub tests: Tests,
    /// Missing values and the paired design ([`super::choices::Choices`]).
    #[serde(default)]
    pub choices: super::choices::Choices,
    /// Times to an event, each `{ time = "COL", event = "COL" }`: Kaplan–Meier
    /// curves and the log-rank test over the groups ([`super::survival`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub survival: Vec<super::survival::SurvivalSpec>,
    /// Binary (0/1) outcome columns: Fisher's exact test and χ² over the
    /// groups ([`super::survival`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub binary: Vec<String>,
}

/// The most levels a factor may have. Every test is linear in the levels
/// except the repeated-measures ANOVA's sphericity statistics, which need
/// k × k matrices (k³ work for their determinant): at this bound a within
/// analysis takes about a second and 40 MB per metric.
pub const MAX_LEVELS: usize = 1000;

/// The most levels whose pairs are compared post hoc (Tukey). The pairs
/// grow as k², each with its own studentized-range integral, and so do the
/// tables and reports that list them: 50 levels give 1225 pairs per metric
/// (a fraction of a second). Above it the omnibus test and the descriptives
/// still run, and a note says the comparisons were left out.
pub const MAX_POSTHOC_LEVELS: usize = 50;

/// Checks the number of levels of `factor` against [`MAX_LEVELS`].
pub fn check_level_count(factor: &str, levels: usize) -> AnalysisResult<()> {
    if levels > MAX_LEVELS {
        return Err(AnalysisError::Invalid(format!(
            "factor '{factor}' has {levels} levels; at most {MAX_LEVELS} levels of a factor can be analysed \
             (choose some with --levels, or check that '{factor}' is the factor and not, say, the participant)"
        )));
    }
    Ok(())
}

/// Whether the pairs of `levels` levels are compared post hoc (at most
/// [`MAX_POSTHOC_LEVELS`]); `run_plan` and the power sweep decide alike.
pub fn compares_pairs(levels: usize) -> bool {
    levels <= MAX_POSTHOC_LEVELS
}

/// The tests of one metric, decided here for [`run_plan`] and the power
/// sweep alike.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricTests {
    /// The omnibus test: the repeated-measures ANOVA (within), Welch's
    /// t-test (between, two levels) or the one-way ANOVA (three or more).
    pub omnibus: &'static Kind,
    /// The companion of the omnibus test, reported beside it and not
    /// tracked by the power sweep (it tests the same hypothesis): Student's
    /// t-test beside Welch's, Welch's ANOVA beside the classical one.
    pub companion: Option<&'static Kind>,
    /// The pairwise comparisons of every pair of levels (Tukey), when there
    /// are more than two levels or the design is within, and at most
    /// [`MAX_POSTHOC_LEVELS`] levels.
    pub pairs: Option<&'static Kind>,
}

/// The tests of each metric for `design` with `levels` levels.
pub fn metric_tests(design: Design, levels: usize) -> MetricTests {
    let pairs = compares_pairs(levels).then_some(&posthoc::TUKEY);
    match (design, levels) {
        (Design::Within, 2) => MetricTests { omnibus: &super::kinds::paired::PAIRED_T, companion: None, pairs: None },
        (Design::Within, _) => MetricTests { omnibus: &anova::RM_ANOVA, companion: None, pairs },
        (Design::Between, 2) => {
            MetricTests { omnibus: &ttest::WELCH_T, companion: Some(&ttest::STUDENT_T), pairs: None }
        }
        (Design::Between, _) => MetricTests { omnibus: &anova::ANOVA, companion: Some(&anova::WELCH_ANOVA), pairs },
    }
}

/// One tracked test of a plan (a test with a p-value that is not a
/// companion): its kind, the metric and, for a pairwise comparison, the
/// two levels (for a correlation the two variables).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannedTest {
    /// The kind of test (written as its name).
    #[serde(with = "crate::analysis::kinds::by_name")]
    pub analysis: &'static Kind,
    /// The metric; for a correlation `"X vs Y"`.
    pub metric: String,
    /// First level of a comparison (first variable of a correlation); empty
    /// for an omnibus test.
    pub a: String,
    /// Second level (second variable); empty for an omnibus test.
    pub b: String,
}

impl AnalysisPlan {
    /// The tracked tests of the plan on data with `levels` (in analysis
    /// order): per metric in plan order its omnibus test then its pairs
    /// ((0,1), (0,2), …, (k−2,k−1)); then per `correlate` pair Pearson and
    /// Spearman. The descriptives, Cronbach's α and the exploratory
    /// correlation matrix have no hypothesis and are not tracked, nor are
    /// the companions.
    pub fn tracked_tests(&self, levels: &[String]) -> Vec<PlannedTest> {
        let k = levels.len();
        let tests = metric_tests(self.design, k);
        let mut out = Vec::new();
        let test = |analysis, metric: &str, a: &str, b: &str| PlannedTest {
            analysis,
            metric: metric.to_string(),
            a: a.to_string(),
            b: b.to_string(),
        };
        for metric in &self.metrics {
            if self.tests.parametric {
                if tests.omnibus == &ttest::WELCH_T || tests.omnibus == &super::kinds::paired::PAIRED_T {
                    out.push(test(tests.omnibus, metric, &levels[0], &levels[1]));
                } else {
                    out.push(test(tests.omnibus, metric, "", ""));
                    if let Some(pairs) = tests.pairs {
                        for a in 0..k {
                            for b in a + 1..k {
                                out.push(test(pairs, metric, &levels[a], &levels[b]));
                            }
                        }
                    }
                }
            }
            if self.tests.nonparametric {
                super::nonparametric::track(self.design, levels, metric, &mut out);
            }
        }
        for (x, y) in &self.correlate {
            let name = format!("{x} vs {y}");
            out.push(test(&correlation::PEARSON, &name, x, y));
            out.push(test(&correlation::SPEARMAN, &name, x, y));
        }
        out
    }

    /// The numeric columns the analysis reads: the metrics, then the items
    /// and the `correlate` variables not among them.
    pub fn columns(&self) -> Vec<String> {
        let mut columns: Vec<String> = self.metrics.clone();
        let paired_binary = super::binary_within::columns(self);
        for name in self.items.iter().chain(self.correlate.iter().flat_map(|(x, y)| [x, y])).chain(paired_binary) {
            if !columns.contains(name) {
                columns.push(name.clone());
            }
        }
        columns
    }
}

/// The note of a report whose post-hoc comparisons were left out.
fn posthoc_note(factor: &str, levels: usize) -> String {
    format!(
        "'{factor}' has {levels} levels, so the {} pairwise (Tukey) comparisons were left out: they are computed \
         for at most {MAX_POSTHOC_LEVELS} levels; the omnibus test and the descriptives use every level (choose \
         the levels to compare with --levels)",
        levels * (levels - 1) / 2
    )
}

fn default_conf_level() -> f64 {
    0.95
}

/// Everything a plan produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisOutput {
    /// The design analysed.
    pub design: Design,
    /// The participant column's name.
    pub subject: String,
    /// The factor's column name.
    pub factor: String,
    /// The metrics analysed, in plan order.
    pub metrics: Vec<String>,
    /// The analysed table inside the report folder (e.g. `data/runs.csv`),
    /// set by the command that writes the report.
    pub table: Option<String>,
    /// The factor's levels, in analysis order.
    pub levels: Vec<String>,
    /// Participants analysed.
    pub n_subjects: usize,
    /// Results, in a fixed order: per metric descriptives, omnibus test,
    /// comparisons; then reliability and correlations.
    pub analyses: Vec<AnalysisRecord>,
    /// Things a reader must know: deleted participants, failed assumptions.
    pub notes: Vec<String>,
    /// The factors of a factorial design, between factors first (empty, and
    /// not written, for the one-factor design of `factor` and `levels`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub factors: Vec<crate::data::factorial::FactorLevels>,
}

/// Runs `plan` on `table`: the long-format data of the plan's columns
/// ([`LongData::from_table`]), analysed by [`analyse_long`], with the
/// descriptives of `plan.describe_levels` read from the table.
pub fn run_plan(table: &Table, plan: &AnalysisPlan) -> AnalysisResult<AnalysisOutput> {
    if plan.metrics.is_empty() && super::survival::asked(plan) {
        return super::survival::outcomes_only(table, plan);
    }
    check_plan(plan)?;
    let (subject, factor, columns) = (&plan.subject, &plan.factor, plan.columns());
    let read = LongData::from_table_with(
        table,
        plan.design,
        subject,
        factor,
        &columns,
        plan.levels.as_deref(),
        plan.choices.missing,
    )?;
    let mut out = analyse(&read.data, plan, Some(table))?;
    if let Some(note) = realdata::skipped_note(&read.skipped_rows) {
        out.notes.insert(0, note);
    }
    super::survival::run(table, plan, &mut out)?;
    Ok(out)
}

/// Runs `plan` on long-format data already built (the power sweep's and
/// `check --seeds`' cohorts, from [`crate::data::RowReader`]): every test
/// [`run_plan`] runs, in its order; `plan.describe_levels`, which need the
/// rows outside the analysed levels, are left out.
pub fn analyse_long(data: &LongData, plan: &AnalysisPlan) -> AnalysisResult<AnalysisOutput> {
    check_plan(plan)?;
    analyse(data, plan, None)
}

/// The checks of a plan before any data are read.
fn check_plan(plan: &AnalysisPlan) -> AnalysisResult<()> {
    if plan.metrics.is_empty() {
        return Err(AnalysisError::Invalid("the analysis names no metric".into()));
    }
    if let Some(fault) = plan.fault() {
        return Err(AnalysisError::Invalid(format!("the analysis `{}`: {}", fault.field(), fault.message())));
    }
    if let Some(levels) = &plan.levels {
        check_level_count(&plan.factor, levels.len())?;
    }
    Ok(())
}

fn analyse(data: &LongData, plan: &AnalysisPlan, table: Option<&Table>) -> AnalysisResult<AnalysisOutput> {
    check_level_count(&plan.factor, data.levels.len())?;
    let mut out = AnalysisOutput {
        design: plan.design,
        subject: plan.subject.clone(),
        factor: plan.factor.clone(),
        metrics: plan.metrics.clone(),
        table: None,
        levels: data.levels.clone(),
        n_subjects: data.subjects.len(),
        analyses: Vec::new(),
        notes: Vec::new(),
        factors: Vec::new(),
    };
    if !data.dropped_subjects.is_empty() {
        out.notes.push(format!(
            "{} participant(s) without a row for every level of '{}' were left out (listwise deletion): {}",
            data.dropped_subjects.len(),
            plan.factor,
            data.dropped_subjects.join(", ")
        ));
    }
    let k = data.levels.len();
    let tests = metric_tests(plan.design, k);
    let pairs = tests.pairs.is_some();
    if plan.tests.parametric && !compares_pairs(k) {
        out.notes.push(posthoc_note(&plan.factor, k));
    }
    for metric in &plan.metrics {
        let kept = realdata::complete(data, &[metric], metric, &mut out.notes)?;
        let data = kept.as_ref();
        describe_levels(data, metric, plan.conf_level, &mut out)?;
        if plan.tests.parametric {
            if realdata::paired(plan.design, k) {
                realdata::paired_metric(data, metric, plan.conf_level, &mut out)?;
                if plan.choices.paired_anova {
                    within_metric(data, metric, plan.conf_level, false, &mut out)?;
                }
            } else if tests.omnibus == &anova::RM_ANOVA {
                within_metric(data, metric, plan.conf_level, pairs, &mut out)?;
            } else {
                between_metric(data, metric, plan.conf_level, tests, &mut out)?;
            }
        }
        super::nonparametric::run_metric(data, plan, metric, &mut out);
    }
    if let Some(table) = table.filter(|_| !plan.describe_levels.is_empty()) {
        describe_extra_levels(table, plan, &mut out)?;
    }
    if plan.correlation_matrix && plan.design == Design::Within && plan.metrics.len() >= 2 {
        realdata::correlation_matrix(
            data,
            &plan.metrics,
            plan.choices.missing,
            plan.choices.correlation_adjust,
            &mut out,
        )?;
    }
    if !plan.items.is_empty() {
        let items: Vec<&str> = plan.items.iter().map(String::as_str).collect();
        let kept = realdata::complete(data, &items, "Cronbach's α", &mut out.notes)?;
        reliability(&kept, &plan.items, plan.conf_level, &mut out)?;
    }
    for (x, y) in &plan.correlate {
        let kept = realdata::complete(data, &[x, y], &format!("{x} vs {y}"), &mut out.notes)?;
        if plan.design == Design::Within {
            realdata::rm_corr(&kept, x, y, plan.conf_level, &mut out);
            if plan.choices.per_level_correlations {
                let adjust = plan.choices.correlation_adjust;
                super::level_correlations::per_level(&kept, x, y, plan.conf_level, adjust, &mut out);
            }
        }
        correlate(&kept, x, y, plan.conf_level, &mut out)?;
    }
    super::binary_within::run(data, plan, &mut out)?;
    Ok(out)
}

fn describe_levels(data: &LongData, metric: &str, conf: f64, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    for (level, values) in data.levels.iter().zip(data.groups(metric)) {
        let context = format!("{metric} at level {}", quoted(level));
        let result = stats::descriptive::describe(&values, conf).map_err(|e| AnalysisError::stats(&context, e))?;
        let r = &result;
        representable(&context, metric, &[r.mean, r.sd, r.ci_low, r.ci_high])?;
        out.analyses.push(AnalysisRecord::from(describe::DescriptivesRecord {
            metric: metric.to_string(),
            level: level.clone(),
            result,
        }));
    }
    Ok(())
}

/// Descriptives of every metric at each of `plan.describe_levels`, levels
/// outside the comparison (each column is read once).
fn describe_extra_levels(table: &Table, plan: &AnalysisPlan, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let factor = table.text_column(&plan.factor)?;
    let metrics =
        plan.metrics.iter().map(|m| table.numeric_column(m)).collect::<crate::data::error::DataResult<Vec<_>>>()?;
    for level in &plan.describe_levels {
        let rows: Vec<usize> = (0..factor.len()).filter(|&i| factor[i] == *level).collect();
        if rows.is_empty() {
            return Err(AnalysisError::data(
                table.source(),
                format!("column {} has no rows at level {}", quoted(&plan.factor), quoted(level)),
            ));
        }
        for (metric, column) in plan.metrics.iter().zip(&metrics) {
            let values: Vec<f64> = rows.iter().map(|&i| column[i]).collect();
            let context = format!("{metric} at level {}", quoted(level));
            let result = stats::descriptive::describe(&values, plan.conf_level)
                .map_err(|e| AnalysisError::stats(&context, e))?;
            representable(&context, metric, &[result.mean, result.sd, result.ci_low, result.ci_high])?;
            out.analyses.push(AnalysisRecord::from(describe::DescriptivesRecord {
                metric: metric.clone(),
                level: level.clone(),
                result,
            }));
        }
    }
    Ok(())
}

fn within_metric(
    data: &LongData,
    metric: &str,
    conf: f64,
    pairs: bool,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let (n, k) = (data.subjects.len(), data.levels.len());
    let matrix = data.within_matrix(metric);
    let context = format!("repeated-measures ANOVA of {metric}");
    let anova = stats::rm_anova::rm_anova(&matrix, n, k).map_err(|e| AnalysisError::stats(&context, e))?;
    representable(&context, metric, &[anova.ss_effect, anova.ss_subject, anova.ss_error, anova.mse])?;
    if k > 2 && anova.mauchly_p < 0.05 {
        out.notes.push(format!(
            "{metric}: Mauchly's test rejects sphericity (W = {:.3}, {}); read the Greenhouse–Geisser corrected df and p (ε = {:.3})",
            anova.mauchly_w,
            stats::apa::apa_p(anova.mauchly_p),
            anova.eps_gg
        ));
    }
    if !pairs {
        out.analyses.push(AnalysisRecord::from(anova::RmAnovaRecord { metric: metric.to_string(), result: anova }));
        return Ok(());
    }
    // The comparisons take level means and the error mean square, not the data: they
    // are computed from the data scaled by a power of two (exact) and scaled back, so
    // that neither underflows for data in tiny units.
    let sc = stats::unit_scale(&matrix);
    let scaled: Vec<f64> = matrix.iter().map(|x| x * sc).collect();
    let mse = stats::rm_anova::rm_anova(&scaled, n, k).map_err(|e| AnalysisError::stats(&context, e))?.mse;
    let means: Vec<f64> = (0..k).map(|l| (0..n).map(|s| scaled[s * k + l]).sum::<f64>() / n as f64).collect();
    let context = format!("within-subject Tukey comparisons of {metric}");
    let tukey = stats::tukey::tukey_within(&means, n, mse, anova.df2, conf)
        .map_err(|e| AnalysisError::stats(&context, e))?
        .rescaled(1.0 / sc);
    let ends: Vec<f64> = tukey.pairs.iter().flat_map(|p| [p.diff, p.ci_low, p.ci_high]).collect();
    representable(&context, metric, &ends)?;
    out.analyses.push(AnalysisRecord::from(anova::RmAnovaRecord { metric: metric.to_string(), result: anova }));
    push_tukey(metric, Design::Within, &data.levels, tukey, out);
    Ok(())
}

fn between_metric(
    data: &LongData,
    metric: &str,
    conf: f64,
    tests: MetricTests,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let pairs = tests.pairs.is_some();
    let groups = data.groups(metric);
    let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
    if tests.omnibus == &ttest::WELCH_T {
        let (a, b) = (data.levels[0].clone(), data.levels[1].clone());
        let context = format!("Welch t-test of {metric}");
        let welch = match stats::ttest::welch_t(slices[0], slices[1], Alternative::TwoSided, conf) {
            Ok(welch) => welch,
            // Both groups constant: no t-test is defined (a pilot cohort
            // can have a metric at its floor in both groups); the report
            // says so instead of failing as a whole.
            Err(stats::StatsError::ZeroVariance { .. }) => {
                out.notes.push(format!(
                    "{metric}: the t-tests are undefined because both levels ({} and {}) have zero variance; not tested",
                    quoted(&a),
                    quoted(&b)
                ));
                return Ok(());
            }
            Err(e) => return Err(AnalysisError::stats(&context, e)),
        };
        representable(&context, metric, &[welch.diff, welch.ci_low, welch.ci_high])?;
        let context = format!("Student t-test of {metric}");
        let student = stats::ttest::student_t(slices[0], slices[1], Alternative::TwoSided, conf)
            .map_err(|e| AnalysisError::stats(&context, e))?;
        representable(&context, metric, &[student.diff, student.ci_low, student.ci_high])?;
        out.analyses.push(AnalysisRecord::from(ttest::WelchTRecord {
            metric: metric.to_string(),
            a: a.clone(),
            b: b.clone(),
            result: welch,
        }));
        out.analyses.push(AnalysisRecord::from(ttest::StudentTRecord {
            metric: metric.to_string(),
            a,
            b,
            result: student,
        }));
        return Ok(());
    }
    let context = format!("ANOVA of {metric}");
    let anova = match stats::anova::one_way_anova(&slices) {
        Ok(anova) => anova,
        // Every level constant (a short run with no collision at all): the
        // F ratio is undefined; the report says so instead of failing as a whole.
        Err(stats::StatsError::ZeroVariance { .. }) => {
            out.notes.push(format!(
                "{metric}: the ANOVAs and pairwise comparisons are undefined because every level has zero variance; not tested"
            ));
            return Ok(());
        }
        Err(e) => return Err(AnalysisError::stats(&context, e)),
    };
    representable(&context, metric, &[anova.ss_between, anova.ss_within, anova.ss_total])?;
    let welch = welch_anova(data, metric, &slices, out)?;
    if !pairs {
        out.analyses.push(AnalysisRecord::from(anova::AnovaRecord { metric: metric.to_string(), result: anova }));
        if let Some(welch) = welch {
            out.analyses
                .push(AnalysisRecord::from(anova::WelchAnovaRecord { metric: metric.to_string(), result: welch }));
        }
        return Ok(());
    }
    let context = format!("Tukey HSD of {metric}");
    let tukey = stats::tukey::tukey_hsd(&slices, conf).map_err(|e| AnalysisError::stats(&context, e))?;
    let ends: Vec<f64> = tukey.pairs.iter().flat_map(|p| [p.diff, p.ci_low, p.ci_high]).collect();
    representable(&context, metric, &ends)?;
    out.analyses.push(AnalysisRecord::from(anova::AnovaRecord { metric: metric.to_string(), result: anova }));
    if let Some(welch) = welch {
        out.analyses.push(AnalysisRecord::from(anova::WelchAnovaRecord { metric: metric.to_string(), result: welch }));
    }
    push_tukey(metric, Design::Between, &data.levels, tukey, out);
    Ok(())
}

/// Welch's ANOVA of the groups of `metric`, or `None` with a note when it is undefined
/// because a level has zero variance (its weight n/s² is infinite); the classical ANOVA
/// and Tukey HSD, which pool the variances, are reported all the same. Other faults
/// name the level too.
fn welch_anova(
    data: &LongData,
    metric: &str,
    slices: &[&[f64]],
    out: &mut AnalysisOutput,
) -> AnalysisResult<Option<stats::anova::WelchAnova>> {
    let level = |i: usize| data.levels.get(i).map(String::as_str).unwrap_or("?");
    match stats::anova::welch_anova(slices) {
        Ok(welch) => Ok(Some(welch)),
        Err(stats::StatsError::ZeroVariance { .. }) => {
            let constant = stats::anova::first_constant_group(slices).map_or("?", level);
            out.notes.push(format!(
                "{metric}: Welch's ANOVA is undefined because level {} has zero variance; \
                 the classical ANOVA and Tukey HSD (pooled variance) are reported",
                quoted(constant)
            ));
            Ok(None)
        }
        Err(stats::StatsError::TooFewObservations { needed, got, .. }) => {
            let small = slices.iter().position(|g| g.len() < needed).map_or("?", level);
            Err(AnalysisError::stats(
                format!("Welch ANOVA of {metric}"),
                stats::StatsError::TooFewObservations { what: format!("level {}", quoted(small)), needed, got },
            ))
        }
        Err(e) => Err(AnalysisError::stats(format!("Welch ANOVA of {metric}"), e)),
    }
}

fn push_tukey(
    metric: &str,
    design: Design,
    levels: &[String],
    tukey: stats::tukey::TukeyResult,
    out: &mut AnalysisOutput,
) {
    for pair in tukey.pairs {
        out.analyses.push(AnalysisRecord::from(posthoc::TukeyRecord {
            metric: metric.to_string(),
            design,
            a: levels[pair.a].clone(),
            b: levels[pair.b].clone(),
            diff: pair.diff,
            se: pair.se,
            df: pair.df,
            q: pair.q,
            p_adj: pair.p_adj,
            ci_low: pair.ci_low,
            ci_high: pair.ci_high,
        }));
    }
}

fn reliability(data: &LongData, items: &[String], conf: f64, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let slices: Vec<&[f64]> = items.iter().map(|c| data.column(c).unwrap_or(&[])).collect();
    let result = stats::reliability::cronbach_alpha(&slices, conf)
        .map_err(|e| AnalysisError::stats(format!("Cronbach's alpha of {}", items.join(", ")), e))?;
    out.analyses.push(AnalysisRecord::from(describe::CronbachAlphaRecord {
        scale: None,
        items: items.to_vec(),
        reversed: Vec::new(),
        result,
    }));
    Ok(())
}

fn correlate(data: &LongData, x: &str, y: &str, conf: f64, out: &mut AnalysisOutput) -> AnalysisResult<()> {
    let xs = data.column(x).unwrap_or(&[]);
    let ys = data.column(y).unwrap_or(&[]);
    let pearson = stats::correlation::pearson(xs, ys, conf)
        .map_err(|e| AnalysisError::stats(format!("Pearson correlation of {x} and {y}"), e))?;
    let spearman = stats::correlation::spearman(xs, ys)
        .map_err(|e| AnalysisError::stats(format!("Spearman correlation of {x} and {y}"), e))?;
    out.analyses.push(AnalysisRecord::from(correlation::PearsonRecord {
        x: x.to_string(),
        y: y.to_string(),
        result: pearson,
    }));
    out.analyses.push(AnalysisRecord::from(correlation::SpearmanRecord {
        x: x.to_string(),
        y: y.to_string(),
        result: spearman,
    }));
    Ok(())
}
