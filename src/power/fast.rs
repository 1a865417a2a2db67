//! The power sweep's hook of the test kinds: the plan's tracked tests
//! ([`AnalysisPlan::tracked_tests`], decided in [`crate::analysis::plan`]),
//! computed straight from [`LongData`] with the same statistics kernels and
//! the same inputs as [`crate::analysis::run_plan`], each result read
//! through its kind's contract ([`crate::analysis::kinds`]) for its p-value,
//! effect size and statistic:
//!
//! | design | per metric | kind | p | effect | statistic |
//! |---|---|---|---|---|---|
//! | within, 2 levels | paired t-test | `paired_t` | `p` | d_z | t |
//! | within, ≥ 3 levels | repeated-measures ANOVA | `rm_anova` | `p_gg` (Greenhouse–Geisser corrected) | partial η² | F |
//! | within | every Tukey pair on the RM error term | `tukey` | `p_adj` | difference of means a − b | q |
//! | between, 2 levels | Welch t-test | `welch_t` | `p` | Hedges' g | t |
//! | between, ≥ 3 levels | one-way ANOVA | `anova` | `p` | η² | F |
//! | between, ≥ 3 levels | every Tukey HSD pair | `tukey` | `p_adj` | difference of means a − b | q |
//!
//! and per `correlate` pair its Pearson (`r`, t) and Spearman (`ρ`, t)
//! correlation; then, in a within design, per `binary` column McNemar's
//! test (two levels, `mcnemar`: `p`, odds ratio, χ²) or Cochran's Q (three
//! or more, `cochran_q`: `p`, —, Q), as [`crate::analysis::binary_within`]
//! computes them for the run. The companions (Student's t, Welch's ANOVA) test the same
//! hypotheses and are not tracked; nor is the exploratory correlation
//! matrix of all metrics (one p-value per pair of metrics, no hypothesis).

use serde::Serialize;

use crate::analysis::kinds::{Kind, Summary};
use crate::analysis::plan::{metric_tests, MetricTests};
use crate::analysis::AnalysisPlan;
use crate::data::LongData;
use crate::stats::{self, Alternative};

pub use crate::analysis::plan::PlannedTest as PowerTest;

/// What one replication gives for one test: its kind's p-value, effect
/// size and statistic ([`Kind::p`], [`Kind::effect`], [`Kind::statistic`]).
/// `p` is NaN when the test could not be computed on that cohort (e.g. a
/// metric without variance); such a replication counts as not significant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The p-value tracked. From [`evaluate_decisions`] a Tukey pair has only
    /// its decision: p = 0 when p_adj < α, p = 1 otherwise.
    pub p: f64,
    /// The effect size.
    pub effect: f64,
    /// The statistic.
    pub statistic: f64,
}

impl Outcome {
    /// The outcome of a test that could not be computed.
    pub const FAILED: Outcome = Outcome { p: f64::NAN, effect: f64::NAN, statistic: f64::NAN };

    /// The outcome of a result read through its kind's contract.
    pub fn of(summary: Summary) -> Outcome {
        Outcome { p: summary.p, effect: summary.effect, statistic: summary.statistic }
    }

    /// The outcome of a kernel's result of `kind`, or [`Outcome::FAILED`].
    fn of_result<T: Serialize, E>(kind: &'static Kind, result: Result<T, E>) -> Outcome {
        match result {
            Ok(r) => Outcome::of(kind.summary_of(&r)),
            Err(_) => Outcome::FAILED,
        }
    }
}

/// The tests `plan` runs on data with `levels` (in analysis order), in the
/// order [`evaluate`] fills their outcomes: [`AnalysisPlan::tracked_tests`].
///
/// After them, per binary column of a within design, McNemar's test or
/// Cochran's Q ([`crate::analysis::binary_within::track`]).
pub fn tests(plan: &AnalysisPlan, levels: &[String]) -> Vec<PowerTest> {
    let mut tests = plan.tracked_tests(levels);
    crate::analysis::binary_within::track(plan, levels, &mut tests);
    tests
}

/// The numeric columns a cohort's rows are read for: those of the whole
/// plan ([`AnalysisPlan::columns`]), so that `check --seeds` can run every
/// test of the plan on the same cohorts.
pub fn columns(plan: &AnalysisPlan) -> Vec<String> {
    plan.columns()
}

/// Computes the outcomes of [`tests`]`(plan, &data.levels)` into `out`
/// (cleared first), in that order, calling the kernels `run_plan` calls on
/// the same vectors: `rm_anova` and `tukey_within` on the subject × level
/// matrix (within), `welch_t`, `one_way_anova` and `tukey_hsd` on the level
/// groups (between), `pearson` and `spearman` on the analysed rows. A test
/// whose kernel returns an error gets [`Outcome::FAILED`] (for a failed
/// RM-ANOVA its Tukey pairs too, which need its error term).
pub fn evaluate(data: &LongData, plan: &AnalysisPlan, out: &mut Vec<Outcome>) {
    evaluate_with(data, plan, TukeyP::Exact, out);
}

/// [`evaluate`] for a sweep at level `alpha`, which keeps of every p-value
/// only whether it is below `alpha`: the Tukey pairs come from
/// [`stats::tukey::tukey_within_decisions`] / [`stats::tukey::tukey_hsd_decisions`]
/// (the same diff and q, the same decision, the p-value computed only for q
/// near the critical value) with p = 0 or 1 standing for the decision; every
/// other outcome is [`evaluate`]'s. Hence `Compact::new(o, alpha)` of each
/// outcome is that of [`evaluate`]'s, at a fraction of the cost (the Tukey
/// tails are most of an evaluation).
pub fn evaluate_decisions(data: &LongData, plan: &AnalysisPlan, alpha: f64, out: &mut Vec<Outcome>) {
    evaluate_with(data, plan, TukeyP::DecisionAt(alpha), out);
}

/// How the Tukey pairs' p-values are computed.
#[derive(Debug, Clone, Copy)]
enum TukeyP {
    /// `p_adj` itself.
    Exact,
    /// Only whether `p_adj` < α (p = 0 if so, else 1).
    DecisionAt(f64),
}

fn evaluate_with(data: &LongData, plan: &AnalysisPlan, tukey: TukeyP, out: &mut Vec<Outcome>) {
    out.clear();
    let k = data.levels.len();
    let tests = metric_tests(plan.design, k);
    // no pairs above the post-hoc bound, as in `run_plan`
    let pairs = if tests.pairs.is_some() { k * k.saturating_sub(1) / 2 } else { 0 };
    for metric in &plan.metrics {
        if plan.tests.parametric {
            if tests.omnibus == &crate::analysis::kinds::anova::RM_ANOVA {
                within(data, metric, plan.conf_level, tests, tukey, pairs, out);
            } else if tests.omnibus == &crate::analysis::kinds::paired::PAIRED_T {
                out.push(paired(data, metric, plan.conf_level));
            } else {
                between(data, metric, plan.conf_level, tests, tukey, pairs, out);
            }
        }
        if plan.tests.nonparametric {
            rank_tests(data, metric, out);
        }
    }
    for (x, y) in &plan.correlate {
        let xs = data.column(x).unwrap_or(&[]);
        let ys = data.column(y).unwrap_or(&[]);
        let (pearson, spearman) =
            (&crate::analysis::kinds::correlation::PEARSON, &crate::analysis::kinds::correlation::SPEARMAN);
        out.push(Outcome::of_result(pearson, stats::correlation::pearson(xs, ys, plan.conf_level)));
        out.push(Outcome::of_result(spearman, stats::correlation::spearman(xs, ys)));
    }
    for column in crate::analysis::binary_within::columns(plan) {
        let mut notes = Vec::new();
        out.push(match crate::analysis::binary_within::compute(data, column, &mut notes) {
            Ok(Some(record)) => Outcome::of(record.summary()),
            _ => Outcome::FAILED,
        });
    }
}

/// Appends the outcomes of the metric's tracked rank tests
/// ([`crate::analysis::nonparametric::compute`] without the Hodges–Lehmann
/// intervals, which do not change a p-value): [`Outcome::FAILED`] where a
/// test is undefined on the cohort.
fn rank_tests(data: &LongData, metric: &str, out: &mut Vec<Outcome>) {
    let results = crate::analysis::nonparametric::compute(data, metric, None);
    out.extend(results.tracked.iter().map(|r| match r {
        Some(r) => Outcome::of(r.summary()),
        None => Outcome::FAILED,
    }));
}

/// The paired t-test of two within levels, first minus second, as
/// [`crate::analysis::run_plan`] computes it (`paired_t` and
/// `paired_effect_sizes` on the subject × level matrix).
fn paired(data: &LongData, metric: &str, conf: f64) -> Outcome {
    use crate::analysis::kinds::paired::{PairedResult, PAIRED_T};
    let n = data.subjects.len();
    let matrix = data.within_matrix(metric);
    let a: Vec<f64> = (0..n).map(|s| matrix[s * 2]).collect();
    let b: Vec<f64> = (0..n).map(|s| matrix[s * 2 + 1]).collect();
    let mean = |v: &[f64]| stats::descriptive::describe(v, conf).map(|d| d.mean);
    let result = stats::ttest::paired_t(&a, &b, Alternative::TwoSided, conf).and_then(|t| {
        let e = stats::ttest::paired_effect_sizes(&a, &b, conf)?;
        Ok(PairedResult::new(&t, &e, mean(&a)?, mean(&b)?))
    });
    Outcome::of_result(&PAIRED_T, result)
}

fn within(
    data: &LongData,
    metric: &str,
    conf: f64,
    tests: MetricTests,
    tukey: TukeyP,
    pairs: usize,
    out: &mut Vec<Outcome>,
) {
    let (n, k) = (data.subjects.len(), data.levels.len());
    let matrix = data.within_matrix(metric);
    let Ok(anova) = stats::rm_anova::rm_anova(&matrix, n, k) else {
        out.extend(std::iter::repeat_n(Outcome::FAILED, 1 + pairs));
        return;
    };
    out.push(Outcome::of(tests.omnibus.summary_of(&anova)));
    // the level means exactly as `run_plan` forms them
    let means: Vec<f64> = (0..k).map(|l| (0..n).map(|s| matrix[s * k + l]).sum::<f64>() / n as f64).collect();
    let (mse, df) = (anova.mse, anova.df2);
    push_tukey(
        tests.pairs,
        tukey,
        pairs,
        out,
        || stats::tukey::tukey_within(&means, n, mse, df, conf),
        |alpha, decisions| stats::tukey::tukey_within_decisions(&means, n, mse, df, conf, alpha, decisions),
    );
}

fn between(
    data: &LongData,
    metric: &str,
    conf: f64,
    tests: MetricTests,
    tukey: TukeyP,
    pairs: usize,
    out: &mut Vec<Outcome>,
) {
    let groups = data.groups(metric);
    let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
    if tests.omnibus == &crate::analysis::kinds::ttest::WELCH_T {
        out.push(Outcome::of_result(
            tests.omnibus,
            stats::ttest::welch_t(slices[0], slices[1], Alternative::TwoSided, conf),
        ));
        return;
    }
    out.push(Outcome::of_result(tests.omnibus, stats::anova::one_way_anova(&slices)));
    push_tukey(
        tests.pairs,
        tukey,
        pairs,
        out,
        || stats::tukey::tukey_hsd(&slices, conf),
        |alpha, decisions| stats::tukey::tukey_hsd_decisions(&slices, conf, alpha, decisions),
    );
}

/// A Tukey pair known only by its decision at α, with p_adj = 0 standing
/// for "significant" and 1 for "not": read through the kind's contract
/// like a full pair.
#[derive(Serialize)]
struct DecidedPair {
    diff: f64,
    q: f64,
    p_adj: f64,
}

/// Appends the outcomes of a metric's `pairs` Tukey pairs: from `exact`
/// (every p-value) or from `decide` (the decisions at α, see [`TukeyP`]);
/// all [`Outcome::FAILED`] when the kernel fails.
fn push_tukey(
    kind: Option<&'static Kind>,
    tukey: TukeyP,
    pairs: usize,
    out: &mut Vec<Outcome>,
    exact: impl FnOnce() -> stats::StatsResult<stats::tukey::TukeyResult>,
    decide: impl FnOnce(f64, &mut Vec<stats::tukey::PairDecision>) -> stats::StatsResult<()>,
) {
    let Some(kind) = kind.filter(|_| pairs > 0) else { return };
    let done = match tukey {
        TukeyP::Exact => exact().map(|t| {
            out.extend(t.pairs.iter().map(|p| Outcome::of(kind.summary_of(p))));
        }),
        TukeyP::DecisionAt(alpha) => {
            let mut decisions = Vec::with_capacity(pairs);
            decide(alpha, &mut decisions).map(|()| {
                out.extend(decisions.iter().map(|d| {
                    let pair = DecidedPair { diff: d.diff, q: d.q, p_adj: if d.significant { 0.0 } else { 1.0 } };
                    Outcome::of(kind.summary_of(&pair))
                }));
            })
        }
    };
    if done.is_err() {
        out.extend(std::iter::repeat_n(Outcome::FAILED, pairs));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::kinds::{anova, correlation, posthoc, ttest};
    use crate::data::Design;

    fn plan(design: Design, metrics: &[&str], correlate: &[(&str, &str)]) -> AnalysisPlan {
        AnalysisPlan {
            design,
            subject: "s".into(),
            factor: "f".into(),
            levels: None,
            describe_levels: Vec::new(),
            metrics: metrics.iter().map(|m| m.to_string()).collect(),
            items: Vec::new(),
            correlate: correlate.iter().map(|(x, y)| (x.to_string(), y.to_string())).collect(),
            conf_level: 0.95,
            correlation_matrix: true,
            event_counts: false,
            tests: Default::default(),
            choices: Default::default(),
            survival: Vec::new(),
            binary: Vec::new(),
        }
    }

    fn levels(k: usize) -> Vec<String> {
        (0..k).map(|i| format!("L{i}")).collect()
    }

    #[test]
    fn test_lists_follow_the_design() {
        let within = tests(&plan(Design::Within, &["x", "y"], &[("x", "y")]), &levels(4));
        assert_eq!(within.len(), 2 * (1 + 6) + 2);
        assert_eq!(within[0].analysis, &anova::RM_ANOVA);
        assert_eq!((within[1].a.as_str(), within[1].b.as_str()), ("L0", "L1"));
        assert_eq!((within[6].a.as_str(), within[6].b.as_str()), ("L2", "L3"));
        assert_eq!(within[14].analysis, &correlation::PEARSON);
        assert_eq!(within[15].metric, "x vs y");
        let two = tests(&plan(Design::Between, &["x"], &[]), &levels(2));
        assert_eq!(two.len(), 1);
        assert_eq!(two[0].analysis, &ttest::WELCH_T);
        let three = tests(&plan(Design::Between, &["x"], &[]), &levels(3));
        assert_eq!(
            three.iter().map(|t| t.analysis.name).collect::<Vec<_>>(),
            [anova::ANOVA.name, posthoc::TUKEY.name, posthoc::TUKEY.name, posthoc::TUKEY.name]
        );
    }

    /// A cohort of `n` participants at `k` levels (within) or `n` per level (between).
    fn cohort(design: Design, n: usize, k: usize) -> LongData {
        let mut cells = Vec::new();
        let mut x = Vec::new();
        let subjects = if design == Design::Within { n } else { n * k };
        for s in 0..subjects {
            for l in 0..k {
                if design == Design::Between && s % k != l {
                    continue;
                }
                cells.push((s, l));
                x.push(((s * 7 + l * 3) % 11) as f64 * 0.5 + l as f64 * 0.7 + ((s * l) % 4) as f64);
            }
        }
        LongData {
            design,
            levels: levels(k),
            subjects: (0..subjects).map(|s| s.to_string()).collect(),
            dropped_subjects: Vec::new(),
            columns: vec![("x".into(), x)],
            cells,
        }
    }

    #[test]
    fn rank_tests_are_tracked_with_the_p_values_of_the_analysis() {
        use crate::analysis::families::Tests;
        for (design, k) in [(Design::Within, 2), (Design::Within, 4), (Design::Between, 2), (Design::Between, 3)] {
            for families in [Tests::BOTH, Tests::NONPARAMETRIC] {
                let data = cohort(design, 9, k);
                let mut p = plan(design, &["x"], &[]);
                p.tests = families;
                let planned = tests(&p, &data.levels);
                let mut out = Vec::new();
                evaluate(&data, &p, &mut out);
                assert_eq!(out.len(), planned.len(), "{design:?} k = {k}");
                let analysed = crate::analysis::analyse_long(&data, &p).unwrap();
                for (t, o) in planned.iter().zip(&out) {
                    let record = analysed
                        .analyses
                        .iter()
                        .find(|r| {
                            let json = serde_json::to_value(r).unwrap();
                            let field = |f: &str| json.get(f).and_then(|v| v.as_str()).unwrap_or("").to_string();
                            r.kind() == t.analysis
                                && field("metric") == t.metric
                                && field("a") == t.a
                                && field("b") == t.b
                        })
                        .unwrap_or_else(|| panic!("{} {} {} {}", t.analysis.name, t.metric, t.a, t.b));
                    let s = record.summary();
                    assert_eq!(o.p.to_bits(), s.p.to_bits(), "{} {}–{}", t.analysis.name, t.a, t.b);
                    assert_eq!(o.statistic.to_bits(), s.statistic.to_bits());
                }
                let rank = planned.iter().filter(|t| t.analysis.name != "rm_anova" && !t.analysis.omnibus).count();
                assert!(rank >= 1);
                if families == Tests::NONPARAMETRIC {
                    assert!(planned.iter().all(|t| !t.analysis.omnibus), "no parametric test");
                }
            }
        }
    }

    #[test]
    fn a_failed_test_is_nan_and_keeps_the_order() {
        // y is constant: its RM-ANOVA fails, x's does not
        let (n, k) = (5, 3);
        let mut cells = Vec::new();
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for s in 0..n {
            for l in 0..k {
                cells.push((s, l));
                x.push((s * 7 % 5) as f64 + l as f64 * 0.8 + ((s + l) % 3) as f64 * 0.3);
                y.push(1.0);
            }
        }
        let data = LongData {
            design: Design::Within,
            levels: levels(k),
            subjects: (0..n).map(|s| s.to_string()).collect(),
            dropped_subjects: Vec::new(),
            columns: vec![("x".into(), x), ("y".into(), y)],
            cells,
        };
        let p = plan(Design::Within, &["y", "x"], &[]);
        let mut out = Vec::new();
        evaluate(&data, &p, &mut out);
        assert_eq!(out.len(), tests(&p, &data.levels).len());
        assert!(out[..4].iter().all(|o| o.p.is_nan()));
        assert!(out[4..].iter().all(|o| o.p.is_finite() && (0.0..=1.0).contains(&o.p)));
    }
}
