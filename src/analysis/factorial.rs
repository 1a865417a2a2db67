//! The analysis of a design with several factors (within, between or both):
//! per metric the descriptives of every cell, the factorial ANOVA of every
//! effect (main effects and interactions) with its sphericity tests and
//! corrections, the estimated marginal means of every factor and their
//! pairwise contrasts, main effects and simple effects (the pairs of a factor
//! within each combination of the levels of the others), as `afex::aov_ez`
//! and `emmeans` report them.
//!
//! The kernels are [`crate::stats::factorial`]; the data are laid out by
//! [`crate::data::factorial::FactorialData`]. Records: `factorial_anova`,
//! `emmean`, `emmeans_contrast` ([`super::kinds::factorial`]).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::error::{AnalysisError, AnalysisResult};
use super::kinds::{self, describe};
use super::units::representable;
use super::{AnalysisOutput, AnalysisRecord};
use crate::data::factorial::{Aggregate, FactorLevels, FactorSpec, FactorialData, Role};
use crate::data::{Design, Table};
use crate::stats::factorial::{
    between_anova, levene_test, marginal_means, mixed_anova, pairwise_contrasts, univariate_contrasts,
    univariate_means, EmmAdjust, EmmContrasts, LeveneCenter, MarginalMeans, SsType,
};
use crate::stats::{self, apa};

/// The model of the estimated marginal means and their contrasts when a
/// factor varies within subjects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PosthocModel {
    /// The multivariate model (`emmeans(…, model = "multivariate")`, afex's
    /// default): each contrast has its own standard error from the
    /// covariance of the within cells, so it stays valid when sphericity
    /// fails. The default.
    Multivariate,
    /// The univariate model (`model = "univariate"`): the pooled error terms
    /// of the ANOVA strata, valid under sphericity only.
    Univariate,
}

impl PosthocModel {
    /// The name written in records and reports.
    pub fn name(self) -> &'static str {
        match self {
            PosthocModel::Multivariate => "multivariate",
            PosthocModel::Univariate => "univariate",
        }
    }
}

/// The adjustment of the pairwise contrasts for multiplicity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Adjust {
    /// Tukey's studentized range over the means of each family (the default).
    Tukey,
    /// Holm's step-down adjustment.
    Holm,
    /// Bonferroni's adjustment.
    Bonferroni,
}

impl Adjust {
    /// The name written in records and reports (emmeans' `adjust`).
    pub fn name(self) -> &'static str {
        match self {
            Adjust::Tukey => "tukey",
            Adjust::Holm => "holm",
            Adjust::Bonferroni => "bonferroni",
        }
    }

    fn kernel(self) -> EmmAdjust {
        match self {
            Adjust::Tukey => EmmAdjust::Tukey,
            Adjust::Holm => EmmAdjust::Holm,
            Adjust::Bonferroni => EmmAdjust::Bonferroni,
        }
    }
}

/// What to analyse in a factorial design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FactorialPlan {
    /// Column naming the participant.
    pub subject: String,
    /// The factors, each within or between with its levels.
    pub factors: Vec<FactorSpec>,
    /// Metric columns, each analysed on its own.
    pub metrics: Vec<String>,
    /// Several rows of one participant in one within cell: an error, or averaged.
    #[serde(default = "no_aggregate")]
    pub aggregate: Aggregate,
    /// Type of the sums of squares: 3 (sum-to-zero contrasts, afex's and SPSS's
    /// default) or 2 (car's default; between-subjects designs only).
    #[serde(default = "type_three")]
    pub ss_type: u8,
    /// The model of the post-hoc contrasts.
    #[serde(default = "multivariate")]
    pub posthoc_model: PosthocModel,
    /// Their adjustment.
    #[serde(default = "tukey")]
    pub adjust: Adjust,
    /// Confidence level of every interval.
    #[serde(default = "conf95")]
    pub conf_level: f64,
    /// Numeric covariates of a between-subjects design (an ANCOVA, see
    /// [`super::ancova`]); empty for none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub covariates: Vec<String>,
}

fn no_aggregate() -> Aggregate {
    Aggregate::None
}
fn type_three() -> u8 {
    3
}
fn multivariate() -> PosthocModel {
    PosthocModel::Multivariate
}
fn tukey() -> Adjust {
    Adjust::Tukey
}
fn conf95() -> f64 {
    0.95
}

/// The levels of the conditioning factors of a mean or contrast, written as
/// an object `{"factor": "level", …}` in factor order (empty for a main
/// effect).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct By(pub Vec<(String, String)>);

impl Serialize for By {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// An object of `(key, value)` entries in the order they are read (a
/// [`By`] or [`CovariatesAt`] read back from `results.json`).
fn entries<'de, D: Deserializer<'de>, V: Deserialize<'de>>(deserializer: D) -> Result<Vec<(String, V)>, D::Error> {
    struct Entries<V>(std::marker::PhantomData<V>);
    impl<'de, V: Deserialize<'de>> serde::de::Visitor<'de> for Entries<V> {
        type Value = Vec<(String, V)>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut out = Vec::new();
            while let Some(entry) = map.next_entry()? {
                out.push(entry);
            }
            Ok(out)
        }
    }
    deserializer.deserialize_map(Entries(std::marker::PhantomData))
}

impl<'de> Deserialize<'de> for By {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<By, D::Error> {
        entries(deserializer).map(By)
    }
}

impl<'de> Deserialize<'de> for CovariatesAt {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<CovariatesAt, D::Error> {
        entries(deserializer).map(CovariatesAt)
    }
}

/// The sphericity test and corrections of an effect with a within part.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct WithinCorrections {
    /// Mauchly's W of the effect's within stratum (null with one df).
    #[serde(default, deserialize_with = "crate::stats::nan_as_none")]
    pub mauchly_w: Option<f64>,
    /// Its p-value (null with one df, or when the test is undefined).
    #[serde(default, deserialize_with = "crate::stats::nan_as_none")]
    pub mauchly_p: Option<f64>,
    /// Greenhouse–Geisser ε (1 with one df).
    pub eps_gg: f64,
    /// Huynh–Feldt ε as car computes it, uncapped (null when unbounded); the
    /// HF df and p use it capped at 1.
    #[serde(default, deserialize_with = "crate::stats::nan_as_none")]
    pub eps_hf: Option<f64>,
    /// ε_GG · df1.
    pub df1_gg: f64,
    /// ε_GG · df2.
    pub df2_gg: f64,
    /// p at the Greenhouse–Geisser df.
    pub p_gg: f64,
    /// p at the Huynh–Feldt df.
    pub p_hf: f64,
}

/// One effect of a factorial ANOVA (a `factorial_anova` record without its metric).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct FactorialAnovaRow {
    /// The factor names joined by `:` (between factors first).
    pub effect: String,
    /// F = MS_effect / MSE.
    #[serde(rename = "F")]
    pub f: f64,
    /// Numerator df.
    pub df1: f64,
    /// Denominator df.
    pub df2: f64,
    /// Uncorrected p.
    pub p: f64,
    /// Mean square of the effect's error term.
    pub mse: f64,
    /// Sum of squares of the effect.
    pub ss: f64,
    /// Sum of squares of its error term.
    pub ss_error: f64,
    /// Partial η².
    pub partial_eta_sq: f64,
    /// Generalised η² (Olejnik & Algina 2003, every factor manipulated).
    pub generalized_eta_sq: f64,
    /// 3 or 2.
    pub ss_type: u8,
    /// Sphericity and corrections, for effects with a within part.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub within: Option<WithinCorrections>,
}

/// One estimated marginal mean (an `emmean` record without its metric).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct EmmeanRow {
    /// The factors whose levels the mean is of, joined by `:`.
    pub effect: String,
    /// The levels of the conditioning factors (empty: averaged over them).
    pub by: By,
    /// The level (levels joined by ` × ` for several factors).
    pub level: String,
    /// The mean.
    pub emmean: f64,
    /// Its standard error.
    pub se: f64,
    /// Its df.
    pub df: f64,
    /// Lower confidence limit.
    pub ci_low: f64,
    /// Upper confidence limit.
    pub ci_high: f64,
    /// `multivariate` or `univariate`.
    pub model: String,
    /// The covariates the mean is adjusted for, at their means (an ANCOVA;
    /// absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adjusted_for: Option<CovariatesAt>,
}

/// The covariates of an ANCOVA at the values the means are adjusted to,
/// written as an object `{"covariate": mean, …}` in plan order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CovariatesAt(pub Vec<(String, f64)>);

impl Serialize for CovariatesAt {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// One pairwise contrast (an `emmeans_contrast` record without its metric).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct EmmContrastRow {
    /// The factor whose levels are compared.
    pub effect: String,
    /// The levels of the other factors it is compared within (empty: main effect).
    pub by: By,
    /// First level.
    pub a: String,
    /// Second level.
    pub b: String,
    /// emmean(a) − emmean(b).
    pub estimate: f64,
    /// Standard error of the difference.
    pub se: f64,
    /// df.
    pub df: f64,
    /// t = estimate / se.
    pub t: f64,
    /// Two-sided p, adjusted within the family of its `by` group.
    pub p_adj: f64,
    /// Lower confidence limit (adjusted as emmeans' `confint`).
    pub ci_low: f64,
    /// Upper confidence limit.
    pub ci_high: f64,
    /// `tukey`, `holm` or `bonferroni`.
    pub adjust: String,
    /// `multivariate` or `univariate`.
    pub model: String,
    /// The covariates the means compared are adjusted for (an ANCOVA).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adjusted_for: Option<CovariatesAt>,
}

/// Checks of a plan before any data are read.
pub(super) fn check_plan(plan: &FactorialPlan) -> AnalysisResult<()> {
    if plan.metrics.is_empty() {
        return Err(AnalysisError::Invalid("the analysis names no metric".into()));
    }
    if plan.factors.is_empty() {
        return Err(AnalysisError::Invalid("a factorial analysis needs at least one factor".into()));
    }
    if plan.ss_type != 2 && plan.ss_type != 3 {
        return Err(AnalysisError::Invalid(format!(
            "sums of squares of type {} are not defined; use 2 or 3",
            plan.ss_type
        )));
    }
    if plan.ss_type == 2 && plan.factors.iter().any(|f| f.role == Role::Within) {
        return Err(AnalysisError::Invalid(
            "type II sums of squares are computed for between-subjects designs only; a design with a within factor \
             uses type III (which equals type II for balanced between groups)"
                .into(),
        ));
    }
    if !(plan.conf_level > 0.0 && plan.conf_level < 1.0) {
        return Err(AnalysisError::Invalid(format!("the confidence level must be in (0, 1), got {}", plan.conf_level)));
    }
    for (i, m) in plan.metrics.iter().enumerate() {
        if plan.metrics[..i].contains(m) {
            return Err(AnalysisError::Invalid(format!("metric '{m}' is named twice")));
        }
        if *m == plan.subject || plan.factors.iter().any(|f| f.name == *m) {
            return Err(AnalysisError::Invalid(format!(
                "column '{m}' cannot be both a metric and a factor or the subject"
            )));
        }
    }
    Ok(())
}

/// Runs `plan` on `table` (see the module documentation).
pub fn run_factorial(table: &Table, plan: &FactorialPlan) -> AnalysisResult<AnalysisOutput> {
    check_plan(plan)?;
    super::ancova::check_covariates(plan)?;
    // the covariates are read as the metrics are: one value per participant
    let columns: Vec<String> = plan.metrics.iter().chain(&plan.covariates).cloned().collect();
    let data = FactorialData::from_table(table, &plan.subject, &plan.factors, &columns, plan.aggregate)?;
    analyse(&data, plan)
}

/// Runs `plan` on factorial data already laid out (a simulated cohort).
pub fn analyse_factorial(data: &FactorialData, plan: &FactorialPlan) -> AnalysisResult<AnalysisOutput> {
    check_plan(plan)?;
    super::ancova::check_covariates(plan)?;
    analyse(data, plan)
}

/// The factors in report order: between factors first, then within (the
/// order of afex's effect names).
pub fn report_order(factors: &[FactorLevels]) -> Vec<&FactorLevels> {
    factors
        .iter()
        .filter(|f| f.role == Role::Between)
        .chain(factors.iter().filter(|f| f.role == Role::Within))
        .collect()
}

/// The name of each cell of `factors` (levels joined by ` × `, the last
/// factor varying fastest).
pub fn cell_names(factors: &[&FactorLevels]) -> Vec<String> {
    let mut names = vec![String::new()];
    for f in factors {
        names = names
            .iter()
            .flat_map(|prefix| {
                f.levels.iter().map(move |l| if prefix.is_empty() { l.clone() } else { format!("{prefix} × {l}") })
            })
            .collect();
    }
    names
}

fn analyse(data: &FactorialData, plan: &FactorialPlan) -> AnalysisResult<AnalysisOutput> {
    let order = report_order(&data.factors);
    let within: Vec<&FactorLevels> = order.iter().copied().filter(|f| f.role == Role::Within).collect();
    let between: Vec<&FactorLevels> = order.iter().copied().filter(|f| f.role == Role::Between).collect();
    let design = data.design();
    let w = design.within_cells();
    let g = design.between_cells();
    let mut out = AnalysisOutput {
        design: if within.is_empty() { Design::Between } else { Design::Within },
        subject: plan.subject.clone(),
        factor: order.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(" × "),
        metrics: plan.metrics.clone(),
        table: None,
        levels: cell_names(&order),
        n_subjects: data.subjects.len(),
        analyses: Vec::new(),
        notes: Vec::new(),
        factors: order.iter().map(|f| (*f).clone()).collect(),
    };
    if !data.dropped.is_empty() {
        let named: Vec<String> =
            data.dropped.iter().map(|d| format!("{} (no row at {})", d.subject, d.missing.join(", "))).collect();
        out.notes.push(format!(
            "{} participant(s) without a row in every within cell were left out (listwise deletion): {}",
            data.dropped.len(),
            named.join("; ")
        ));
    }
    if data.aggregated_cells > 0 {
        out.notes.push(format!(
            "{} participant × cell combinations had several rows; each is analysed as the mean of its rows",
            data.aggregated_cells
        ));
    }
    if plan.posthoc_model == PosthocModel::Univariate && !within.is_empty() {
        out.notes.push(
            "post-hoc contrasts use the univariate model (pooled error terms, valid under sphericity only); the \
             multivariate model (the default) gives each contrast its own standard error"
                .into(),
        );
    }
    let cells = cell_names(&order);
    for metric in &plan.metrics {
        let values =
            data.values(metric).ok_or_else(|| AnalysisError::Invalid(format!("metric '{metric}' was not read")))?;
        // Descriptives per cell: between cells outer, within cells inner.
        for c in 0..g {
            for j in 0..w {
                let xs: Vec<f64> =
                    (0..data.groups.len()).filter(|&s| data.groups[s] == c).map(|s| values[s * w + j]).collect();
                let name = &cells[c * w + j];
                let context = format!("{metric} in cell {name}");
                let result = stats::descriptive::describe(&xs, plan.conf_level)
                    .map_err(|e| AnalysisError::stats(&context, e))?;
                representable(&context, metric, &[result.mean, result.sd, result.ci_low, result.ci_high])?;
                out.analyses.push(AnalysisRecord::from(describe::DescriptivesRecord {
                    metric: metric.clone(),
                    level: name.clone(),
                    result,
                }));
            }
        }
        let fit = if plan.covariates.is_empty() {
            anova(data, plan, metric, values, &mut out)?;
            None
        } else {
            Some(super::ancova::anova(data, plan, metric, values, &mut out)?)
        };
        levene_notes(metric, values, &data.groups, w, g, &within, &between, &mut out)?;
        posthocs(data, plan, metric, values, &order, fit.as_ref(), &mut out)?;
    }
    Ok(out)
}

fn anova(
    data: &FactorialData,
    plan: &FactorialPlan,
    metric: &str,
    values: &[f64],
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let design = data.design();
    let context = format!("factorial ANOVA of {metric}");
    if plan.ss_type == 2 {
        let result = between_anova(&design.between, values, &data.groups, SsType::Two)
            .map_err(|e| AnalysisError::stats(&context, e))?;
        for e in result.effects {
            representable(&context, metric, &[e.ss, e.mse])?;
            let row = FactorialAnovaRow {
                effect: e.effect,
                f: e.f,
                df1: e.df1,
                df2: e.df2,
                p: e.p,
                mse: e.mse,
                ss: e.ss,
                ss_error: result.ss_error,
                partial_eta_sq: e.partial_eta_sq,
                // every factor manipulated, one error term: η²G = η²p
                generalized_eta_sq: e.ss / (e.ss + result.ss_error),
                ss_type: 2,
                within: None,
            };
            out.analyses.push(AnalysisRecord::from(kinds::factorial::FactorialAnovaRecord {
                metric: metric.to_string(),
                result: row,
            }));
        }
        return Ok(());
    }
    let result = mixed_anova(&design, values, &data.groups).map_err(|e| AnalysisError::stats(&context, e))?;
    for e in &result.effects {
        representable(&context, metric, &[e.ss, e.ss_error, e.mse])?;
        let within = (!e.within.is_empty()).then(|| {
            let stratum = e.within.join(":");
            let test = result.sphericity.iter().find(|t| t.effect == stratum);
            WithinCorrections {
                mauchly_w: test.map(|t| t.mauchly_w),
                mauchly_p: test.and_then(|t| t.mauchly_p),
                eps_gg: e.eps_gg,
                eps_hf: match test {
                    Some(t) => t.eps_hf,
                    None => Some(1.0),
                },
                df1_gg: e.df1_gg,
                df2_gg: e.df2_gg,
                p_gg: e.p_gg,
                p_hf: e.p_hf,
            }
        });
        out.analyses.push(AnalysisRecord::from(kinds::factorial::FactorialAnovaRecord {
            metric: metric.to_string(),
            result: FactorialAnovaRow {
                effect: e.effect.clone(),
                f: e.f,
                df1: e.df1,
                df2: e.df2,
                p: e.p,
                mse: e.mse,
                ss: e.ss,
                ss_error: e.ss_error,
                partial_eta_sq: e.partial_eta_sq,
                generalized_eta_sq: e.generalized_eta_sq,
                ss_type: 3,
                within,
            },
        }));
    }
    for t in &result.sphericity {
        if let Some(p) = t.mauchly_p.filter(|p| *p < 0.05) {
            out.notes.push(format!(
                "{metric}: Mauchly's test rejects sphericity for {} (W = {:.3}, {}); read the Greenhouse–Geisser \
                 corrected df and p of the effects with {} (ε = {:.3}); the post-hoc contrasts of the multivariate \
                 model do not assume sphericity",
                t.effect,
                t.mauchly_w,
                apa::apa_p(p),
                t.effect,
                t.eps_gg
            ));
        }
    }
    Ok(())
}

/// Levene's test (centred at the median, car's default) of equal variances
/// over the between cells, at each within cell; a note where it rejects.
#[allow(clippy::too_many_arguments)]
fn levene_notes(
    metric: &str,
    values: &[f64],
    groups: &[usize],
    w: usize,
    g: usize,
    within: &[&FactorLevels],
    between: &[&FactorLevels],
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    if between.is_empty() {
        return Ok(());
    }
    let within_cells = cell_names(within);
    for (j, cell) in within_cells.iter().enumerate().take(w) {
        let ys: Vec<f64> = (0..groups.len()).map(|s| values[s * w + j]).collect();
        let test = match levene_test(&ys, groups, g, LeveneCenter::Median) {
            Ok(t) => t,
            // No spread to compare (cells of one subject, or no deviation): nothing to note.
            Err(stats::StatsError::ZeroVariance { .. } | stats::StatsError::TooFewObservations { .. }) => continue,
            Err(e) => return Err(AnalysisError::stats(format!("Levene's test of {metric}"), e)),
        };
        if test.p < 0.05 {
            let at = if within.is_empty() { String::new() } else { format!(" at {cell}") };
            out.notes.push(format!(
                "{metric}{at}: Levene's test (median-centred) rejects equal variances across the between-subject \
                 cells ({}); the ANOVA's F assumes them",
                apa::apa_f(test.f, test.df1, test.df2, test.p)
            ));
        }
    }
    Ok(())
}

/// Marginal means and pairwise contrasts of every factor, averaged over the
/// others (main effects) and, with several factors, within each combination
/// of the levels of the others (simple effects); of an ANCOVA (`fit`), the
/// means adjusted to the covariates' means.
fn posthocs(
    data: &FactorialData,
    plan: &FactorialPlan,
    metric: &str,
    values: &[f64],
    order: &[&FactorLevels],
    fit: Option<&stats::factorial::Ancova>,
    out: &mut AnalysisOutput,
) -> AnalysisResult<()> {
    let design = data.design();
    let model = plan.posthoc_model;
    let adjusted_for =
        fit.map(|a| CovariatesAt(a.covariates.iter().cloned().zip(a.covariate_means.iter().copied()).collect()));
    for (i, f) in order.iter().enumerate() {
        let others: Vec<&FactorLevels> = order.iter().enumerate().filter(|(k, _)| *k != i).map(|(_, f)| *f).collect();
        let mut specs = vec![Vec::new()];
        if !others.is_empty() {
            specs.push(others);
        }
        for by in specs {
            let by_names: Vec<&str> = by.iter().map(|b| b.name.as_str()).collect();
            let context = format!("estimated marginal means and contrasts of {metric} by {}", f.name);
            let (mm, pairs) = match fit {
                None => means_and_pairs(
                    model,
                    &design,
                    values,
                    &data.groups,
                    &f.name,
                    &by_names,
                    plan.conf_level,
                    plan.adjust,
                ),
                Some(a) => stats::factorial::ancova_means(a, &[&f.name], &by_names, plan.conf_level)
                    .and_then(|mm| Ok((pairwise_contrasts(&mm, plan.adjust.kernel())?, mm)))
                    .map(|(pairs, mm)| (mm, pairs)),
            }
            .map_err(|e| AnalysisError::stats(&context, e))?;
            let by_of = |levels: &[usize]| {
                By(by.iter().zip(levels).map(|(b, &l)| (b.name.clone(), b.levels[l].clone())).collect())
            };
            if by.is_empty() {
                for m in &mm.means {
                    representable(&context, metric, &[m.emmean, m.se, m.lower, m.upper])?;
                    out.analyses.push(AnalysisRecord::from(kinds::factorial::EmmeanRecord {
                        metric: metric.to_string(),
                        result: EmmeanRow {
                            effect: f.name.clone(),
                            by: By::default(),
                            level: f.levels[m.levels[0]].clone(),
                            emmean: m.emmean,
                            se: m.se,
                            df: m.df,
                            ci_low: m.lower,
                            ci_high: m.upper,
                            model: model.name().into(),
                            adjusted_for: adjusted_for.clone(),
                        },
                    }));
                }
            }
            for c in pairs.contrasts {
                representable(&context, metric, &[c.estimate, c.se, c.lower, c.upper])?;
                out.analyses.push(AnalysisRecord::from(kinds::factorial::EmmeansContrastRecord {
                    metric: metric.to_string(),
                    result: EmmContrastRow {
                        effect: f.name.clone(),
                        by: by_of(&c.by_levels),
                        a: f.levels[c.a[0]].clone(),
                        b: f.levels[c.b[0]].clone(),
                        estimate: c.estimate,
                        se: c.se,
                        df: c.df,
                        t: c.t,
                        p_adj: c.p,
                        ci_low: c.lower,
                        ci_high: c.upper,
                        adjust: plan.adjust.name().into(),
                        model: model.name().into(),
                        adjusted_for: adjusted_for.clone(),
                    },
                }));
            }
        }
    }
    Ok(())
}

/// The marginal means of `spec` within `by` under `model`, and their pairwise contrasts.
#[allow(clippy::too_many_arguments)]
fn means_and_pairs(
    model: PosthocModel,
    design: &crate::stats::factorial::Design,
    values: &[f64],
    groups: &[usize],
    spec: &str,
    by: &[&str],
    conf: f64,
    adjust: Adjust,
) -> stats::StatsResult<(MarginalMeans, EmmContrasts)> {
    match model {
        PosthocModel::Multivariate => {
            let mm = marginal_means(design, values, groups, &[spec], by, conf)?;
            let pairs = pairwise_contrasts(&mm, adjust.kernel())?;
            Ok((mm, pairs))
        }
        PosthocModel::Univariate => {
            let um = univariate_means(design, values, groups, &[spec], by, conf)?;
            let pairs = univariate_contrasts(&um, adjust.kernel())?;
            Ok((um.means, pairs))
        }
    }
}
