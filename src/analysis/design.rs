//! A design of several factors as a study file declares it (`[analysis]
//! within = […]`, `between = […]`, `[analysis.levels]`), turned into the
//! factorial plan that `study run`, `study analyze`'s factorial form,
//! `study power` and `study check --seeds` all run
//! ([`super::factorial::FactorialPlan`]), and the tests such a plan tracks.
//!
//! The tracked tests of a factorial plan are its effects, per metric in plan
//! order: every main effect and interaction, in the order the kernels report
//! them ([`crate::stats::factorial::mixed_anova`]: per within term — the
//! empty term first, then single factors, then their interactions, as R
//! orders model terms — every between term; a between-only design has the
//! between terms alone). Each is a `factorial_anova` record with its
//! uncorrected `p` (the kind's p-value), named by its effect.

use std::collections::BTreeMap;

use super::factorial::FactorialPlan;
use super::kinds::factorial::FACTORIAL_ANOVA;
use super::plan::{AnalysisPlan, PlannedTest};
use crate::data::factorial::{FactorSpec, Role};
use crate::data::Design;
use crate::stats::factorial::design::{effect_name, terms};
use crate::stats::factorial::{Design as KernelDesign, Factor};

/// The factors of a design: the `within` columns, then the `between`
/// columns, each with the levels `levels` fixes for it (all levels of its
/// column, in order of first appearance, when it fixes none).
pub fn factor_specs(within: &[String], between: &[String], levels: &BTreeMap<String, Vec<String>>) -> Vec<FactorSpec> {
    let spec = |name: &String, role| FactorSpec { name: name.clone(), role, levels: levels.get(name).cloned() };
    within.iter().map(|f| spec(f, Role::Within)).chain(between.iter().map(|f| spec(f, Role::Between))).collect()
}

/// The effects of a design of `factors`, named as the records name them
/// (factor names joined by `:`, between factors first), in the kernels'
/// order (see the module documentation). The names depend on the factors
/// only, not on their levels.
pub fn effects(factors: &[FactorSpec]) -> Vec<String> {
    let of = |role| -> Vec<Factor> {
        factors.iter().filter(|f| f.role == role).map(|f| Factor::new(f.name.clone(), 2)).collect()
    };
    let design = KernelDesign::new(of(Role::Within), of(Role::Between));
    let (wterms, bterms) = (terms(design.within.len()), terms(design.between.len()));
    let mut out = Vec::new();
    for w in &wterms {
        for b in &bterms {
            if !(w.is_empty() && b.is_empty()) {
                out.push(effect_name(&design, b, w));
            }
        }
    }
    out
}

/// An effect's name as reports read it: `gaze:undo` → `gaze × undo`.
pub fn readable(effect: &str) -> String {
    effect.split(':').collect::<Vec<_>>().join(" × ")
}

/// The tracked tests of `plan`: per metric every effect of [`effects`] as
/// a `factorial_anova` test whose `a` is the effect's readable name
/// ([`readable`]) and `b` is empty.
pub fn tracked_tests(plan: &FactorialPlan) -> Vec<PlannedTest> {
    let effects = effects(&plan.factors);
    let mut out = Vec::with_capacity(plan.metrics.len() * effects.len());
    for metric in &plan.metrics {
        for e in &effects {
            out.push(PlannedTest {
                analysis: &FACTORIAL_ANOVA,
                metric: metric.clone(),
                a: readable(e),
                b: String::new(),
            });
        }
    }
    out
}

/// The fields every analysis plan has, for a factorial plan: its subject,
/// metrics and confidence level; the design `within` when a factor varies
/// within subjects; the factor the factor names joined by ` × ` (as the
/// factorial analysis' output names it); nothing else (no items, no
/// correlations). What the models' checks and the commands read of any
/// plan.
pub fn common_plan(plan: &FactorialPlan) -> AnalysisPlan {
    let within = plan.factors.iter().any(|f| f.role == Role::Within);
    AnalysisPlan {
        design: if within { Design::Within } else { Design::Between },
        subject: plan.subject.clone(),
        factor: plan.factors.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(" × "),
        levels: None,
        describe_levels: Vec::new(),
        metrics: plan.metrics.clone(),
        items: Vec::new(),
        correlate: Vec::new(),
        conf_level: plan.conf_level,
        correlation_matrix: false,
        event_counts: false,
        tests: Default::default(),
        choices: Default::default(),
        survival: Vec::new(),
        binary: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn effects_in_kernel_order() {
        let none = BTreeMap::new();
        let two_between = factor_specs(&[], &names(&["gaze", "undo"]), &none);
        assert_eq!(effects(&two_between), ["gaze", "undo", "gaze:undo"]);
        let mixed = factor_specs(&names(&["time"]), &names(&["group"]), &none);
        assert_eq!(effects(&mixed), ["group", "time", "group:time"]);
        let two_within = factor_specs(&names(&["a", "b"]), &[], &none);
        assert_eq!(effects(&two_within), ["a", "b", "a:b"]);
        assert_eq!(readable("gaze:undo"), "gaze × undo");
    }

    #[test]
    fn effects_match_the_kernels() {
        // 2 between × 2 within, unequal groups: the kernel's effect names and order
        let design = KernelDesign::new(vec![Factor::new("t", 2)], vec![Factor::new("g", 2)]);
        let y = [1.0, 2.0, 3.0, 5.0, 2.0, 2.5, 4.0, 1.0, 0.5, 2.0];
        let r = crate::stats::factorial::mixed_anova(&design, &y, &[0, 1, 0, 1, 1]).unwrap();
        let kernel: Vec<&str> = r.effects.iter().map(|e| e.effect.as_str()).collect();
        let specs = factor_specs(&names(&["t"]), &names(&["g"]), &BTreeMap::new());
        assert_eq!(effects(&specs), kernel);
    }
}
