//! `[analysis]` in one of two forms.
//!
//! - The one-factor form: `design`, `factor`, `levels = [...]` and the rest
//!   of [`crate::analysis::AnalysisPlan`] (the plan `study analyze
//!   --design/--factor` builds).
//! - The form of several factors, its successor: `within = ["A", …]` and/or
//!   `between = ["G", …]` name factor columns of the analysed table, and
//!   `[analysis.levels]` may fix a factor's level order (`A = ["a1", "a2"]`;
//!   otherwise every level in order of first appearance). It runs the
//!   factorial plan ([`crate::analysis::FactorialPlan`], the plan of `study
//!   analyze --within/--between`): per metric the factorial ANOVA of every
//!   effect, the estimated marginal means and their contrasts
//!   ([`FactorialSection`]). One factor in either list is the factorial
//!   analysis of that factor.
//!
//! A table with `within` or `between` is of the second form; `design` or
//! `factor` beside them is an error at its line, as is a key of the first
//! form that the factorial analysis does not run (`items`, `correlate`, …).

use std::collections::BTreeMap;
use std::ops::Deref;

use serde::{Deserialize, Serialize};
use toml::de::{DeValue, ValueDeserializer};
use toml::Spanned;

use super::origin::Origin;
use super::ConfigError;
use crate::analysis::design::{common_plan, factor_specs};
use crate::analysis::factorial::{Adjust, PosthocModel};
use crate::analysis::{AnalysisPlan, FactorialPlan};
use crate::data::factorial::Aggregate;
use crate::stats::factorial::design::{MAX_CELLS, MAX_FACTORS};

/// `[analysis]` with several factors (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorialSection {
    /// Column naming the participant.
    pub subject: String,
    /// Factor columns that vary within participants (every participant has
    /// a row in every combination of their levels).
    #[serde(default)]
    pub within: Vec<String>,
    /// Factor columns that vary between participants (one level per
    /// participant).
    #[serde(default)]
    pub between: Vec<String>,
    /// Per factor, the levels to analyse in this order (`[analysis.levels]
    /// A = ["a1", "a2"]`); a factor not listed has every level of its column,
    /// in order of first appearance.
    #[serde(default)]
    pub levels: BTreeMap<String, Vec<String>>,
    /// Metric columns, each analysed on its own.
    pub metrics: Vec<String>,
    /// Confidence level of every interval.
    #[serde(default = "conf95")]
    pub conf_level: f64,
    /// Type of the sums of squares: 3 (the default, as afex and SPSS) or 2
    /// (as `car::Anova`; between-subjects designs only).
    #[serde(default = "type_three")]
    pub ss_type: u8,
    /// The model of the post-hoc contrasts: `multivariate` (the default) or
    /// `univariate`.
    #[serde(default = "multivariate")]
    #[schemars(with = "PosthocModelName")]
    pub posthoc_model: PosthocModel,
    /// Adjustment of the contrasts: `tukey` (the default), `holm` or
    /// `bonferroni`.
    #[serde(default = "tukey")]
    #[schemars(with = "AdjustName")]
    pub adjust: Adjust,
    /// Several rows of one participant in one within cell: `none` (an
    /// error, the default) or `mean` (their mean is the cell's value).
    #[serde(default = "no_aggregate")]
    #[schemars(with = "AggregateName")]
    pub aggregate: Aggregate,
    /// Pairs of metric columns for Pearson and Spearman correlations over
    /// the participants' rows (`[[X, Y], …]`); with a within factor the
    /// repeated-measures correlation as well.
    #[serde(default, deserialize_with = "crate::analysis::pairs::deserialize")]
    pub correlate: Vec<(String, String)>,
    /// Times to an event, each `{ time = "COL", event = "COL" }`: Kaplan–Meier
    /// curves and the log-rank test per between factor and over their cells.
    #[serde(default)]
    pub survival: Vec<crate::analysis::survival::SurvivalSpec>,
    /// Binary (0/1) outcome columns: Fisher's exact test (two groups) and χ²
    /// per between factor and over their cells.
    #[serde(default)]
    pub binary: Vec<String>,
    /// Covariates of an ANCOVA (metric columns entered additively, the
    /// marginal means adjusted to their means); between designs only.
    #[serde(default)]
    pub covariates: Vec<String>,
}

/// The names of [`PosthocModel`] in a study file (for the schema).
#[allow(dead_code)]
#[derive(schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
enum PosthocModelName {
    Multivariate,
    Univariate,
}

/// The names of [`Adjust`] in a study file (for the schema).
#[allow(dead_code)]
#[derive(schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
enum AdjustName {
    Tukey,
    Holm,
    Bonferroni,
}

/// The names of [`Aggregate`] in a study file (for the schema).
#[allow(dead_code)]
#[derive(schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
enum AggregateName {
    None,
    Mean,
}

fn conf95() -> f64 {
    0.95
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
fn no_aggregate() -> Aggregate {
    Aggregate::None
}

impl FactorialSection {
    /// The factorial plan of the section.
    pub fn plan(&self) -> FactorialPlan {
        FactorialPlan {
            subject: self.subject.clone(),
            factors: factor_specs(&self.within, &self.between, &self.levels),
            metrics: self.metrics.clone(),
            aggregate: self.aggregate,
            ss_type: self.ss_type,
            posthoc_model: self.posthoc_model,
            adjust: self.adjust,
            conf_level: self.conf_level,
            covariates: self.covariates.clone(),
        }
    }
}

/// `[analysis]`: the analysis plan, in either form. It reads as the
/// one-factor plan ([`AnalysisPlan`], through `Deref`): for the form of
/// several factors that is the plan's common part
/// ([`crate::analysis::design::common_plan`]: subject, metrics, confidence
/// level), and [`AnalysisSection::factorial`] is the factorial plan.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisSection {
    plan: AnalysisPlan,
    factorial: Option<(FactorialSection, FactorialPlan)>,
}

impl Deref for AnalysisSection {
    type Target = AnalysisPlan;
    fn deref(&self) -> &AnalysisPlan {
        &self.plan
    }
}

impl AnalysisSection {
    /// The one-factor form.
    pub fn one_factor(plan: AnalysisPlan) -> AnalysisSection {
        AnalysisSection { plan, factorial: None }
    }

    /// The form of several factors.
    pub fn several(section: FactorialSection) -> AnalysisSection {
        let factorial = section.plan();
        AnalysisSection { plan: common_plan(&factorial), factorial: Some((section, factorial)) }
    }

    /// The factorial plan, for the form of several factors.
    pub fn factorial(&self) -> Option<&FactorialPlan> {
        self.factorial.as_ref().map(|(_, plan)| plan)
    }

    /// The section as the file wrote it, for the form of several factors.
    pub fn factorial_section(&self) -> Option<&FactorialSection> {
        self.factorial.as_ref().map(|(section, _)| section)
    }
}

impl schemars::JsonSchema for AnalysisSection {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "AnalysisSection".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let one = generator.subschema_for::<AnalysisPlan>();
        let several = generator.subschema_for::<FactorialSection>();
        schemars::json_schema!({
            "description": "[analysis]: one factor (`design`, `factor`, `levels`) or several \
                            (`within`, `between`, [analysis.levels])",
            "anyOf": [one, several]
        })
    }
}

/// Keys of the one-factor form that the form of several factors does not
/// take, with what to do instead.
const ONE_FACTOR_ONLY: [(&str, &str); 8] = [
    ("design", "list the factor in `within` or `between` instead"),
    ("factor", "list the factor in `within` or `between` instead"),
    ("describe_levels", "the factorial analysis describes every cell"),
    ("items", "Cronbach's α is computed by the one-factor form only"),
    ("correlation_matrix", "the correlation matrix is computed by the one-factor form only"),
    ("event_counts", "event counts are computed by the one-factor form only"),
    ("tests", "the factorial analysis runs the parametric tests only"),
    ("choices", "the factorial analysis reads complete data and uses `aggregate`"),
];

/// Reads `[analysis]` (the value of the top-level key, with the file's
/// spans) in the form its keys say.
pub(super) fn parse(value: Spanned<DeValue<'_>>, origin: &Origin<'_>) -> Result<AnalysisSection, ConfigError> {
    let toml_err = |e: toml::de::Error| origin.toml_error(&e);
    let several = match value.get_ref() {
        DeValue::Table(table) => {
            let has = |name: &str| table.iter().any(|(k, _)| k.get_ref() == name);
            if has("within") || has("between") {
                for (key, _) in table.iter() {
                    if let Some((name, instead)) = ONE_FACTOR_ONLY.iter().find(|(n, _)| *n == key.get_ref()) {
                        let message = format!(
                            "`{name}` belongs to the one-factor form of [analysis], not beside `within`/`between`: {instead}"
                        );
                        return Err(origin.parse_at(key.span(), message));
                    }
                }
                true
            } else {
                false
            }
        }
        _ => false,
    };
    let value = ValueDeserializer::from(value);
    if several {
        Ok(AnalysisSection::several(FactorialSection::deserialize(value).map_err(toml_err)?))
    } else {
        Ok(AnalysisSection::one_factor(AnalysisPlan::deserialize(value).map_err(toml_err)?))
    }
}

/// Checks the form of several factors against the rest of `file`: the
/// subject is the model's; at least one factor; each factor a known column
/// (a factor the study manipulates, or one of the model's
/// [`super::ModelSchema::factor_columns`]) listed once, in the list of how
/// it varies; at most [`MAX_FACTORS`] of each kind; `[analysis.levels]`
/// for listed factors only, at least two levels each, levels the study
/// has; at most [`MAX_CELLS`] within and between cells where the levels
/// are known; the metrics the model has, each once; the confidence level
/// in (0, 1); sums of squares of type 2 or 3, type 2 without within
/// factors.
pub(super) fn validate(
    file: &super::StudyFile,
    ck: &super::Checker<'_>,
    s: &FactorialSection,
) -> Result<(), ConfigError> {
    use super::did_you_mean;
    use crate::data::Design;
    if s.subject.trim().is_empty() {
        return Err(ck.err("analysis.subject", "must not be empty"));
    }
    let subject = file.subject_column();
    if !subject.is_empty() && s.subject != subject {
        return Err(ck.err(
            "analysis.subject",
            format!("the {} model names participants in column \"{subject}\", got \"{}\"", file.study.model, s.subject),
        ));
    }
    if s.within.is_empty() && s.between.is_empty() {
        return Err(ck.err("analysis.within", "at least one factor is needed (in `within` or `between`)"));
    }
    let study_factors = file.study.factors();
    let extra = file.schema().map_or(&[][..], |m| m.factor_columns());
    let known: Vec<&str> = study_factors.iter().map(|f| f.name.as_str()).chain(extra.iter().copied()).collect();
    let metrics = file.metric_columns();
    for (list, names, role, other) in
        [("within", &s.within, Design::Within, &s.between), ("between", &s.between, Design::Between, &s.within)]
    {
        if names.len() > MAX_FACTORS {
            return Err(ck.err(
                format!("analysis.{list}"),
                format!("{} {list} factors; at most {MAX_FACTORS} can be analysed", names.len()),
            ));
        }
        for (i, name) in names.iter().enumerate() {
            let field = format!("analysis.{list}[{i}]");
            if names[..i].contains(name) {
                return Err(ck.err(field, format!("\"{name}\" is listed twice")));
            }
            if other.contains(name) {
                let other_list = if role == Design::Within { "between" } else { "within" };
                return Err(ck.err(
                    field,
                    format!(
                        "\"{name}\" is also in `{other_list}`; a factor varies either within or between participants"
                    ),
                ));
            }
            if *name == s.subject || metrics.contains(&name.as_str()) {
                return Err(ck.err(field, format!("\"{name}\" is the subject or a metric, not a factor")));
            }
            if !known.contains(&name.as_str()) {
                return Err(ck.err(
                    field,
                    format!(
                        "unknown factor column \"{name}\"{}; the {} model's table has the factor columns: {}",
                        did_you_mean(name, known.iter().copied()),
                        file.study.model,
                        known.join(", ")
                    ),
                ));
            }
            if let Some(f) = study_factors.iter().find(|f| f.name == *name) {
                if f.design != role {
                    let how = if f.design == Design::Within { "within" } else { "between" };
                    return Err(
                        ck.err(field, format!("the study varies \"{name}\" {how} participants; list it in `{how}`"))
                    );
                }
            }
        }
    }
    // The levels of each factor, where known: [analysis.levels], else the study's.
    for (name, levels) in &s.levels {
        let field = format!("analysis.levels.{name}");
        if !s.within.contains(name) && !s.between.contains(name) {
            let listed: Vec<&str> = s.within.iter().chain(&s.between).map(String::as_str).collect();
            return Err(ck.err(
                field,
                format!(
                    "\"{name}\" is not a factor of the analysis{}; the factors are: {}",
                    did_you_mean(name, listed.iter().copied()),
                    listed.join(", ")
                ),
            ));
        }
        if levels.len() < 2 {
            return Err(ck.err(field, format!("factor \"{name}\" needs at least two levels, got {}", levels.len())));
        }
        let study_levels = study_factors.iter().find(|f| f.name == *name).map(|f| &f.levels);
        for (i, l) in levels.iter().enumerate() {
            if levels[..i].contains(l) {
                return Err(ck.err(format!("{field}[{i}]"), format!("\"{l}\" is listed twice")));
            }
            if let Some(all) = study_levels.filter(|all| !all.contains(l)) {
                return Err(ck.err(
                    format!("{field}[{i}]"),
                    format!(
                        "\"{l}\" is not a level of \"{name}\"{}; it has: {}",
                        did_you_mean(l, all.iter().map(String::as_str)),
                        all.join(", ")
                    ),
                ));
            }
        }
    }
    for (list, names) in [("within", &s.within), ("between", &s.between)] {
        let mut cells = 1usize;
        for name in names {
            let count = s
                .levels
                .get(name)
                .or_else(|| study_factors.iter().find(|f| f.name == *name).map(|f| &f.levels))
                .map_or(2, Vec::len);
            cells = cells.saturating_mul(count);
        }
        if cells > MAX_CELLS {
            return Err(ck.err(
                format!("analysis.{list}"),
                format!(
                    "the {list} factors have {cells} combinations of levels; at most {MAX_CELLS} {list} cells can be \
                     analysed (choose fewer levels in [analysis.levels], or fewer factors)"
                ),
            ));
        }
    }
    if s.metrics.is_empty() {
        return Err(ck.err("analysis.metrics", "at least one metric is needed"));
    }
    for (i, m) in s.metrics.iter().enumerate() {
        let field = format!("analysis.metrics[{i}]");
        if !metrics.contains(&m.as_str()) {
            return Err(ck.err(
                field,
                format!(
                    "unknown metric \"{m}\"{}; the {} model has: {}",
                    did_you_mean(m, metrics.iter().copied()),
                    file.study.model,
                    metrics.join(", ")
                ),
            ));
        }
        if s.metrics[..i].contains(m) {
            return Err(ck.err(field, format!("\"{m}\" is listed twice")));
        }
    }
    let outcome_columns = s
        .survival
        .iter()
        .enumerate()
        .flat_map(|(i, spec)| {
            [
                (format!("analysis.survival[{i}].time"), &spec.time),
                (format!("analysis.survival[{i}].event"), &spec.event),
            ]
        })
        .chain(s.binary.iter().enumerate().map(|(i, c)| (format!("analysis.binary[{i}]"), c)));
    for (field, name) in outcome_columns {
        if !metrics.contains(&name.as_str()) {
            return Err(
                ck.err(field, format!("unknown column \"{name}\"{}", did_you_mean(name, metrics.iter().copied())))
            );
        }
    }
    for (i, c) in s.covariates.iter().enumerate() {
        if !metrics.contains(&c.as_str()) {
            return Err(ck.err(
                format!("analysis.covariates[{i}]"),
                format!("unknown column \"{c}\"{}", did_you_mean(c, metrics.iter().copied())),
            ));
        }
        if s.metrics.contains(c) {
            return Err(ck.err(format!("analysis.covariates[{i}]"), format!("\"{c}\" is also an analysed metric")));
        }
    }
    if !s.covariates.is_empty() && !s.within.is_empty() {
        return Err(ck.err(
            "analysis.covariates",
            "an ANCOVA is computed for between-subjects designs only; the design has a within factor",
        ));
    }
    if (!s.survival.is_empty() || !s.binary.is_empty()) && !s.within.is_empty() {
        return Err(ck.err(
            if s.survival.is_empty() { "analysis.binary" } else { "analysis.survival" },
            "times to an event and binary outcomes are compared between participants; the design has a within factor",
        ));
    }
    for (i, (x, y)) in s.correlate.iter().enumerate() {
        for (j, name) in [x, y].into_iter().enumerate() {
            if !metrics.contains(&name.as_str()) {
                return Err(ck.err(
                    format!("analysis.correlate[{i}][{j}]"),
                    format!("unknown metric \"{name}\"{}", did_you_mean(name, metrics.iter().copied())),
                ));
            }
        }
        if x == y {
            return Err(ck.err(format!("analysis.correlate[{i}]"), format!("\"{x}\" is correlated with itself")));
        }
    }
    if !(s.conf_level > 0.0 && s.conf_level < 1.0) {
        return Err(ck.err("analysis.conf_level", format!("must be in (0, 1), got {}", s.conf_level)));
    }
    if s.ss_type != 2 && s.ss_type != 3 {
        return Err(ck.err("analysis.ss_type", format!("sums of squares are of type 2 or 3, got {}", s.ss_type)));
    }
    if s.ss_type == 2 && !s.within.is_empty() {
        return Err(ck.err(
            "analysis.ss_type",
            "type II sums of squares are computed for between-subjects designs only; a design with a within factor \
             uses type III",
        ));
    }
    Ok(())
}
