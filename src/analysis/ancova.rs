//! The ANCOVA form of the factorial analysis: `study analyze … --between G
//! --covariate X[,X2]`. Each metric's between-subjects ANOVA is fitted with
//! the covariates entered additively (as `afex::aov_ez(…, covariate = "X",
//! factorize = FALSE)` and `car::Anova(lm(y ~ X + G), type = 3 or 2)`), the
//! covariates get their own rows in the ANOVA table, and the estimated
//! marginal means and their contrasts are adjusted to the covariates' means
//! (emmeans' reference grid); the kernel is
//! [`crate::stats::factorial::ancova`].
//!
//! afex does not centre the covariates and warns about it, because with
//! factor × covariate interactions the factors' type III tests would then
//! depend on the covariates' origin. Here covariates enter additively only,
//! so the factors' sums of squares do not depend on it, and the means are
//! adjusted to the covariates' means, as emmeans does. Designs with a within
//! factor are refused (afex would add covariate × within terms).

use super::error::{AnalysisError, AnalysisResult};
use super::factorial::{FactorialAnovaRow, FactorialPlan};
use super::kinds;
use super::units::representable;
use super::{AnalysisOutput, AnalysisRecord};
use crate::data::factorial::{FactorialData, Role};
use crate::stats::factorial::{ancova, Ancova, SsType};

/// Checks the covariates of a plan: a between-subjects design, names that
/// are neither a metric, a factor, the subject nor given twice.
pub fn check_covariates(plan: &FactorialPlan) -> AnalysisResult<()> {
    if plan.covariates.is_empty() {
        return Ok(());
    }
    if plan.factors.iter().any(|f| f.role == Role::Within) {
        return Err(AnalysisError::Invalid(
            "a covariate is analysed with between-subject factors only (an ANCOVA); a design with a within factor \
             would need covariate × within terms"
                .into(),
        ));
    }
    for (i, c) in plan.covariates.iter().enumerate() {
        if plan.covariates[..i].contains(c) {
            return Err(AnalysisError::Invalid(format!("covariate '{c}' is named twice")));
        }
        if plan.metrics.contains(c) || *c == plan.subject || plan.factors.iter().any(|f| f.name == *c) {
            return Err(AnalysisError::Invalid(format!(
                "column '{c}' cannot be both a covariate and a metric, a factor or the subject"
            )));
        }
    }
    Ok(())
}

/// Fits the ANCOVA of `metric`, appends its `factorial_anova` records (the
/// covariates' rows among them, afex's order) and a note naming the
/// covariates and their slopes, and returns the fit for the adjusted means.
pub fn anova(
    data: &FactorialData,
    plan: &FactorialPlan,
    metric: &str,
    values: &[f64],
    out: &mut AnalysisOutput,
) -> AnalysisResult<Ancova> {
    let context = format!("ANCOVA of {metric}");
    let covariates: Vec<(&str, &[f64])> = plan
        .covariates
        .iter()
        .map(|c| {
            data.values(c)
                .map(|v| (c.as_str(), v))
                .ok_or_else(|| AnalysisError::Invalid(format!("covariate '{c}' was not read")))
        })
        .collect::<AnalysisResult<_>>()?;
    let ss_type = if plan.ss_type == 2 { SsType::Two } else { SsType::Three };
    let design = data.design();
    let fit = ancova(&design.between, values, &data.groups, &covariates, ss_type)
        .map_err(|e| AnalysisError::stats(&context, e))?;
    for e in &fit.effects {
        representable(&context, metric, &[e.ss, fit.mse])?;
        out.analyses.push(AnalysisRecord::from(kinds::factorial::FactorialAnovaRecord {
            metric: metric.to_string(),
            result: FactorialAnovaRow {
                effect: e.effect.clone(),
                f: e.f,
                df1: e.df1,
                df2: e.df2,
                p: e.p,
                mse: fit.mse,
                ss: e.ss,
                ss_error: fit.ss_error,
                partial_eta_sq: e.partial_eta_sq,
                // every factor manipulated, one error term: η²G = η²p (afex's ges)
                generalized_eta_sq: e.partial_eta_sq,
                ss_type: plan.ss_type,
                within: None,
            },
        }));
    }
    let at: Vec<String> = fit
        .covariates
        .iter()
        .zip(&fit.covariate_means)
        .zip(&fit.slopes)
        .map(|((c, m), b)| format!("{c} = {} (pooled within-cell slope {})", short(*m), short(*b)))
        .collect();
    out.notes.push(format!(
        "{metric}: ANCOVA with the covariate(s) entered additively; the marginal means and their contrasts are \
         adjusted to {}",
        at.join(", ")
    ));
    Ok(fit)
}

/// A number with four significant digits for a note.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}
