//! The analysis plan's significance tests, computed straight from
//! [`LongData`] with the same statistics kernels and the same inputs as
//! [`crate::analysis::run_plan`], keeping only p-value, effect size and
//! statistic of each test.
//!
//! Which tests are tracked (every test of the plan that has a p-value; the
//! descriptives and Cronbach's α have none):
//!
//! | design | per metric | [`TestKind`] | p field | effect | statistic |
//! |---|---|---|---|---|---|
//! | within | repeated-measures ANOVA | `RmAnova` | `p_gg` (Greenhouse–Geisser corrected) | partial η² | F |
//! | within | every Tukey pair on the RM error term | `Tukey` | `p_adj` | difference of means a − b | q |
//! | between, 2 levels | Welch t-test | `WelchT` | `p` | Hedges' g | t |
//! | between, ≥ 3 levels | one-way ANOVA | `Anova` | `p` | η² | F |
//! | between, ≥ 3 levels | every Tukey HSD pair | `Tukey` | `p_adj` | difference of means a − b | q |
//!
//! and per `correlate` pair its Pearson (`r`, t) and Spearman (`ρ`, t)
//! correlation. The Student t-test and Welch's ANOVA duplicate the Welch t
//! and the ANOVA and are not tracked; nor is the exploratory correlation
//! matrix of all metrics (one p-value per pair of metrics, no hypothesis).

use serde::Serialize;

use crate::analysis::plan::compares_pairs;
use crate::analysis::AnalysisPlan;
use crate::data::{Design, LongData};
use crate::stats::{self, Alternative};

/// The kind of a tracked test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TestKind {
    /// Repeated-measures ANOVA of one metric (within design).
    RmAnova,
    /// One Tukey-adjusted pairwise comparison (within: RM error term;
    /// between: Tukey HSD).
    Tukey,
    /// Welch's t-test of the two levels (between design, two levels).
    WelchT,
    /// One-way ANOVA (between design, three or more levels).
    Anova,
    /// Pearson correlation of a `correlate` pair.
    Pearson,
    /// Spearman correlation of a `correlate` pair.
    Spearman,
}

impl TestKind {
    /// The `"test"` name of the matching `results.json` record.
    pub fn name(self) -> &'static str {
        match self {
            TestKind::RmAnova => "rm_anova",
            TestKind::Tukey => "tukey",
            TestKind::WelchT => "welch_t",
            TestKind::Anova => "anova",
            TestKind::Pearson => "pearson",
            TestKind::Spearman => "spearman",
        }
    }

    /// The field of that record that holds the p-value tracked.
    pub fn p_field(self) -> &'static str {
        match self {
            TestKind::RmAnova => "p_gg",
            TestKind::Tukey => "p_adj",
            TestKind::WelchT | TestKind::Anova | TestKind::Pearson | TestKind::Spearman => "p",
        }
    }

    /// The effect size reported (a field name of the record).
    pub fn effect_field(self) -> &'static str {
        match self {
            TestKind::RmAnova => "partial_eta_sq",
            TestKind::Tukey => "diff",
            TestKind::WelchT => "hedges_g",
            TestKind::Anova => "eta_sq",
            TestKind::Pearson => "r",
            TestKind::Spearman => "rho",
        }
    }

    /// The test statistic reported (a field name of the record).
    pub fn statistic_field(self) -> &'static str {
        match self {
            TestKind::RmAnova | TestKind::Anova => "F",
            TestKind::Tukey => "q",
            TestKind::WelchT | TestKind::Pearson | TestKind::Spearman => "t",
        }
    }
}

/// One tracked test: its kind, the metric and, for a pairwise comparison,
/// the two levels (for a correlation the two variables).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct PowerTest {
    /// The kind of test.
    pub analysis: TestKind,
    /// The metric; for a correlation `"X vs Y"`.
    pub metric: String,
    /// First level of a comparison (first variable of a correlation); empty
    /// for an omnibus test.
    pub a: String,
    /// Second level (second variable); empty for an omnibus test.
    pub b: String,
}

/// What one replication gives for one test. `p` is NaN when the test could
/// not be computed on that cohort (e.g. a metric without variance); such a
/// replication counts as not significant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The p-value tracked ([`TestKind::p_field`]). From
    /// [`evaluate_decisions`] a Tukey pair has only its decision: p = 0 when
    /// p_adj < α, p = 1 otherwise.
    pub p: f64,
    /// The effect size ([`TestKind::effect_field`]).
    pub effect: f64,
    /// The statistic ([`TestKind::statistic_field`]).
    pub statistic: f64,
}

impl Outcome {
    /// The outcome of a test that could not be computed.
    pub const FAILED: Outcome = Outcome { p: f64::NAN, effect: f64::NAN, statistic: f64::NAN };
}

/// The tests `plan` runs on data with `levels` (in analysis order), in the
/// order [`evaluate`] fills their outcomes: per metric in plan order the
/// omnibus test then its pairs ((0,1), (0,2), …, (k−2,k−1)); then per
/// `correlate` pair Pearson and Spearman.
pub fn tests(plan: &AnalysisPlan, levels: &[String]) -> Vec<PowerTest> {
    let k = levels.len();
    let mut out = Vec::new();
    let test = |analysis, metric: &str, a: &str, b: &str| PowerTest {
        analysis,
        metric: metric.to_string(),
        a: a.to_string(),
        b: b.to_string(),
    };
    for metric in &plan.metrics {
        let omnibus = match (plan.design, k) {
            (Design::Within, _) => TestKind::RmAnova,
            (Design::Between, 2) => TestKind::WelchT,
            (Design::Between, _) => TestKind::Anova,
        };
        if omnibus == TestKind::WelchT {
            out.push(test(omnibus, metric, &levels[0], &levels[1]));
            continue;
        }
        out.push(test(omnibus, metric, "", ""));
        if !compares_pairs(k) {
            continue;
        }
        for a in 0..k {
            for b in a + 1..k {
                out.push(test(TestKind::Tukey, metric, &levels[a], &levels[b]));
            }
        }
    }
    for (x, y) in &plan.correlate {
        let name = format!("{x} vs {y}");
        out.push(test(TestKind::Pearson, &name, x, y));
        out.push(test(TestKind::Spearman, &name, x, y));
    }
    out
}

/// The numeric columns the tests read: the metrics, then the `correlate`
/// variables not among them.
pub fn columns(plan: &AnalysisPlan) -> Vec<String> {
    let mut columns = plan.metrics.clone();
    for name in plan.correlate.iter().flat_map(|(x, y)| [x, y]) {
        if !columns.contains(name) {
            columns.push(name.clone());
        }
    }
    columns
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
    // no pairs above the post-hoc bound, as in `run_plan`
    let pairs = if compares_pairs(k) { k * k.saturating_sub(1) / 2 } else { 0 };
    for metric in &plan.metrics {
        match plan.design {
            Design::Within => within(data, metric, plan.conf_level, tukey, pairs, out),
            Design::Between => between(data, metric, plan.conf_level, tukey, pairs, out),
        }
    }
    for (x, y) in &plan.correlate {
        let xs = data.column(x).unwrap_or(&[]);
        let ys = data.column(y).unwrap_or(&[]);
        out.push(match stats::correlation::pearson(xs, ys, plan.conf_level) {
            Ok(r) => Outcome { p: r.p, effect: r.r, statistic: r.t },
            Err(_) => Outcome::FAILED,
        });
        out.push(match stats::correlation::spearman(xs, ys) {
            Ok(r) => Outcome { p: r.p, effect: r.rho, statistic: r.t },
            Err(_) => Outcome::FAILED,
        });
    }
}

fn within(data: &LongData, metric: &str, conf: f64, tukey: TukeyP, pairs: usize, out: &mut Vec<Outcome>) {
    let (n, k) = (data.subjects.len(), data.levels.len());
    let matrix = data.within_matrix(metric);
    let Ok(anova) = stats::rm_anova::rm_anova(&matrix, n, k) else {
        out.extend(std::iter::repeat_n(Outcome::FAILED, 1 + pairs));
        return;
    };
    out.push(Outcome { p: anova.p_gg, effect: anova.partial_eta_sq, statistic: anova.f });
    // the level means exactly as `run_plan` forms them
    let means: Vec<f64> = (0..k).map(|l| (0..n).map(|s| matrix[s * k + l]).sum::<f64>() / n as f64).collect();
    let (mse, df) = (anova.mse, anova.df2);
    push_tukey(
        tukey,
        pairs,
        out,
        || stats::tukey::tukey_within(&means, n, mse, df, conf),
        |alpha, decisions| stats::tukey::tukey_within_decisions(&means, n, mse, df, conf, alpha, decisions),
    );
}

fn between(data: &LongData, metric: &str, conf: f64, tukey: TukeyP, pairs: usize, out: &mut Vec<Outcome>) {
    let groups = data.groups(metric);
    let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
    if slices.len() == 2 {
        out.push(match stats::ttest::welch_t(slices[0], slices[1], Alternative::TwoSided, conf) {
            Ok(t) => Outcome { p: t.p, effect: t.hedges_g, statistic: t.t },
            Err(_) => Outcome::FAILED,
        });
        return;
    }
    out.push(match stats::anova::one_way_anova(&slices) {
        Ok(a) => Outcome { p: a.p, effect: a.eta_sq, statistic: a.f },
        Err(_) => Outcome::FAILED,
    });
    push_tukey(
        tukey,
        pairs,
        out,
        || stats::tukey::tukey_hsd(&slices, conf),
        |alpha, decisions| stats::tukey::tukey_hsd_decisions(&slices, conf, alpha, decisions),
    );
}

/// Appends the outcomes of a metric's `pairs` Tukey pairs: from `exact`
/// (every p-value) or from `decide` (the decisions at α, see [`TukeyP`]);
/// all [`Outcome::FAILED`] when the kernel fails.
fn push_tukey(
    tukey: TukeyP,
    pairs: usize,
    out: &mut Vec<Outcome>,
    exact: impl FnOnce() -> stats::StatsResult<stats::tukey::TukeyResult>,
    decide: impl FnOnce(f64, &mut Vec<stats::tukey::PairDecision>) -> stats::StatsResult<()>,
) {
    if pairs == 0 {
        return;
    }
    let done = match tukey {
        TukeyP::Exact => exact().map(|t| {
            out.extend(t.pairs.iter().map(|p| Outcome { p: p.p_adj, effect: p.diff, statistic: p.q }));
        }),
        TukeyP::DecisionAt(alpha) => {
            let mut decisions = Vec::with_capacity(pairs);
            decide(alpha, &mut decisions).map(|()| {
                let p = |significant: bool| if significant { 0.0 } else { 1.0 };
                out.extend(decisions.iter().map(|d| Outcome { p: p(d.significant), effect: d.diff, statistic: d.q }));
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
        }
    }

    fn levels(k: usize) -> Vec<String> {
        (0..k).map(|i| format!("L{i}")).collect()
    }

    #[test]
    fn test_lists_follow_the_design() {
        let within = tests(&plan(Design::Within, &["x", "y"], &[("x", "y")]), &levels(4));
        assert_eq!(within.len(), 2 * (1 + 6) + 2);
        assert_eq!(within[0].analysis, TestKind::RmAnova);
        assert_eq!((within[1].a.as_str(), within[1].b.as_str()), ("L0", "L1"));
        assert_eq!((within[6].a.as_str(), within[6].b.as_str()), ("L2", "L3"));
        assert_eq!(within[14].analysis, TestKind::Pearson);
        assert_eq!(within[15].metric, "x vs y");
        let two = tests(&plan(Design::Between, &["x"], &[]), &levels(2));
        assert_eq!(two.len(), 1);
        assert_eq!(two[0].analysis, TestKind::WelchT);
        let three = tests(&plan(Design::Between, &["x"], &[]), &levels(3));
        assert_eq!(
            three.iter().map(|t| t.analysis).collect::<Vec<_>>(),
            [TestKind::Anova, TestKind::Tukey, TestKind::Tukey, TestKind::Tukey]
        );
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
