//! The rank-based alternatives of the parametric tests, decided here once
//! for `run_plan`, the power sweep and `check --seeds`:
//!
//! | design | levels | parametric | rank-based |
//! |---|---|---|---|
//! | within | 2 | RM-ANOVA (= paired t²) + Tukey | Wilcoxon signed-rank of a − b |
//! | within | ≥ 3 | RM-ANOVA + Tukey | Friedman + pairwise Wilcoxon (Holm) |
//! | between | 2 | Welch / Student t | Mann–Whitney U |
//! | between | ≥ 3 | ANOVA / Welch ANOVA + Tukey (Games–Howell) | Kruskal–Wallis + Dunn (Holm) |
//!
//! Every p-value is two-sided; the signed-rank and rank-sum tests use R's
//! defaults (exact null distribution below 50 observations without ties or
//! zeros, else the normal approximation with tie and continuity
//! correction; zeros dropped as R's `wilcox.test` and SciPy's default
//! `zero_method = "wilcox"`). The pairs are compared for at most
//! [`super::plan::MAX_POSTHOC_LEVELS`] levels, as the Tukey pairs.
//!
//! A within metric whose values are all 0 or 1 also gets McNemar's test
//! (two levels: the exact binomial test of the discordant pairs below 25 of
//! them, else the continuity-corrected χ²) or Cochran's Q (three or more).
//! Whether a metric is binary is decided from the data of each analysed
//! table (each `study run` and each seed of `check --seeds`), so these
//! records are in `results.json` exactly when the metric is 0/1, and `study
//! check` and `check --seeds` compare and summarise them like every record
//! with a p-value. The power sweep's tracked tests are fixed by the plan
//! before any cohort exists and every one of them must be computed on every
//! cohort, so these binary tests are reported beside the tracked ones; a
//! column declared binary (`[analysis] binary`, `--binary`) gets the same
//! test from [`super::binary_within`], which `study power` tracks.

use super::kinds::{nonparametric as np, Kind};
use super::nonpar_records::{
    method_name, CochranQRecord, DunnRecord, FriedmanRecord, KruskalRecord, MannWhitneyRecord, McNemarRecord,
    PairwiseWilcoxonRecord, SignedRankRecord,
};
use super::plan::{compares_pairs, MetricTests, PlannedTest};
use super::AnalysisRecord;
use crate::data::shown::quoted;
use crate::data::{Design, LongData};
use crate::stats::nonparametric::{self as nonpar, wilcoxon::ZeroMethod, RankTestOptions};
use crate::stats::pairwise::{p_adjust, PAdjust};

/// The rank tests of one metric for `design` with `levels` levels: the
/// omnibus test (or the two-level test) and its pairwise comparisons.
pub fn rank_tests(design: Design, levels: usize) -> MetricTests {
    let pairs = levels > 2 && compares_pairs(levels);
    match (design, levels) {
        (Design::Within, 2) => MetricTests { omnibus: &np::WILCOXON, companion: None, pairs: None },
        (Design::Within, _) => {
            MetricTests { omnibus: &np::FRIEDMAN, companion: None, pairs: pairs.then_some(&np::PAIRWISE_WILCOXON) }
        }
        (Design::Between, 2) => MetricTests { omnibus: &np::MANN_WHITNEY, companion: None, pairs: None },
        (Design::Between, _) => {
            MetricTests { omnibus: &np::KRUSKAL, companion: None, pairs: pairs.then_some(&np::DUNN) }
        }
    }
}

/// Appends the tracked rank tests of `metric` to `out`, in the order
/// [`compute`] gives them: the two-level test (levels 0 and 1), or the
/// omnibus test and its pairs (0,1), (0,2), …, (k−2,k−1).
pub fn track(design: Design, levels: &[String], metric: &str, out: &mut Vec<PlannedTest>) {
    let k = levels.len();
    let tests = rank_tests(design, k);
    let test = |analysis: &'static Kind, a: &str, b: &str| PlannedTest {
        analysis,
        metric: metric.to_string(),
        a: a.to_string(),
        b: b.to_string(),
    };
    if k == 2 {
        out.push(test(tests.omnibus, &levels[0], &levels[1]));
    } else {
        out.push(test(tests.omnibus, "", ""));
        if let Some(pairs) = tests.pairs {
            for a in 0..k {
                for b in a + 1..k {
                    out.push(test(pairs, &levels[a], &levels[b]));
                }
            }
        }
    }
}

/// The number of tracked rank tests of a metric ([`track`]'s entries).
pub fn tracked_count(design: Design, levels: usize) -> usize {
    let tests = rank_tests(design, levels);
    1 + if tests.pairs.is_some() { levels * (levels - 1) / 2 } else { 0 }
}

/// The rank tests of one metric: the tracked ones in [`track`]'s order
/// (`None` where a test is undefined on these data, with a note saying
/// why), then McNemar's test or Cochran's Q of a binary within metric.
#[derive(Debug, Default)]
pub struct RankResults {
    /// The tracked tests, in [`track`]'s order.
    pub tracked: Vec<Option<AnalysisRecord>>,
    /// Reported beside them, not tracked by the power sweep (the binary tests).
    pub extra: Vec<AnalysisRecord>,
    /// Why a test is missing.
    pub notes: Vec<String>,
}

/// Computes the rank tests of `metric` on `data`; `conf` is the level of
/// the Hodges–Lehmann intervals (`None` leaves them out, as the power
/// sweep does: the p-values do not depend on it).
pub fn compute(data: &LongData, metric: &str, conf: Option<f64>) -> RankResults {
    let k = data.levels.len();
    let mut out = RankResults::default();
    let tests = rank_tests(data.design, k);
    let opts = RankTestOptions { conf_level: conf, ..RankTestOptions::default() };
    let level = |i: usize| data.levels[i].clone();
    match data.design {
        Design::Within => {
            let n = data.subjects.len();
            let matrix = data.within_matrix(metric);
            let column = |l: usize| -> Vec<f64> { (0..n).map(|s| matrix[s * k + l]).collect() };
            if k == 2 {
                let r = signed_rank(metric, &level(0), &level(1), &column(0), &column(1), &opts, &mut out.notes);
                out.tracked.push(r.map(AnalysisRecord::from));
            } else {
                match nonpar::friedman::friedman(&matrix, n, k) {
                    Ok(f) => out.tracked.push(Some(AnalysisRecord::from(FriedmanRecord {
                        metric: metric.to_string(),
                        chi2: f.statistic,
                        df: f.df,
                        p: f.p,
                        kendall_w: f.kendall_w,
                        iman_davenport_f: f.iman_davenport_f,
                        iman_davenport_p: f.iman_davenport_p,
                        n: f.n,
                        k: f.k,
                    }))),
                    Err(e) => {
                        out.notes.push(format!("{metric}: Friedman's test is undefined ({e}); not tested"));
                        out.tracked.push(None);
                    }
                }
                if tests.pairs.is_some() {
                    let columns: Vec<Vec<f64>> = (0..k).map(column).collect();
                    pairwise_wilcoxon(data, metric, &columns, &opts, &mut out);
                }
            }
            if is_binary(&matrix) {
                out.extra.extend(paired_binary(data, metric, &matrix, &mut out.notes));
            }
        }
        Design::Between => {
            let groups = data.groups(metric);
            let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
            if k == 2 {
                match nonpar::mann_whitney::mann_whitney(slices[0], slices[1], &opts) {
                    Ok(m) => {
                        let hl = m.location.as_ref();
                        out.tracked.push(Some(AnalysisRecord::from(MannWhitneyRecord {
                            metric: metric.to_string(),
                            a: level(0),
                            b: level(1),
                            u: m.statistic,
                            z: m.z,
                            p: m.p,
                            method: method_name(m.method).into(),
                            rbc: m.rank_biserial,
                            cles: m.cles,
                            hl_estimate: hl.map(|h| h.estimate),
                            hl_ci_low: hl.map(|h| h.ci_low).filter(|x| x.is_finite()),
                            hl_ci_high: hl.map(|h| h.ci_high).filter(|x| x.is_finite()),
                            conf_level: hl.map(|h| h.conf_level),
                            n_a: m.n_x,
                            n_b: m.n_y,
                        })))
                    }
                    Err(e) => {
                        out.notes.push(format!(
                            "{metric}: the Mann–Whitney test of {} and {} is undefined ({e}); not tested",
                            quoted(&level(0)),
                            quoted(&level(1))
                        ));
                        out.tracked.push(None);
                    }
                }
                return out;
            }
            match nonpar::kruskal::kruskal_wallis(&slices) {
                Ok(h) => out.tracked.push(Some(AnalysisRecord::from(KruskalRecord {
                    metric: metric.to_string(),
                    h: h.statistic,
                    df: h.df,
                    p: h.p,
                    eps_sq: h.epsilon_sq,
                    n: h.n,
                    k: h.k,
                }))),
                Err(e) => {
                    out.notes.push(format!("{metric}: the Kruskal–Wallis test is undefined ({e}); not tested"));
                    out.tracked.push(None);
                }
            }
            if tests.pairs.is_none() {
                return out;
            }
            match nonpar::kruskal::dunn(&slices, PAdjust::Holm) {
                Ok(pairs) => out.tracked.extend(pairs.into_iter().map(|p| {
                    Some(AnalysisRecord::from(DunnRecord {
                        metric: metric.to_string(),
                        a: level(p.a),
                        b: level(p.b),
                        z: p.statistic,
                        p: p.p,
                        p_adj: p.p_adj,
                        adjust: "holm".into(),
                    }))
                })),
                Err(e) => {
                    out.notes.push(format!("{metric}: Dunn's comparisons are undefined ({e}); not tested"));
                    out.tracked.extend(std::iter::repeat_n(None, k * (k - 1) / 2));
                }
            }
        }
    }
    out
}

/// McNemar's test (two levels) or Cochran's Q (three or more) of the 0/1
/// values of `metric` on `data` (a within design), `matrix` its subject ×
/// level matrix ([`LongData::within_matrix`]); `None` with a note where the
/// test is undefined (say no discordant pair).
pub fn paired_binary(data: &LongData, metric: &str, matrix: &[f64], notes: &mut Vec<String>) -> Option<AnalysisRecord> {
    let (n, k) = (data.subjects.len(), data.levels.len());
    let column = |l: usize| -> Vec<f64> { (0..n).map(|s| matrix[s * k + l]).collect() };
    if k == 2 {
        return mcnemar(metric, &data.levels[0], &data.levels[1], &column(0), &column(1), notes);
    }
    match nonpar::cochran::cochran_q(matrix, n, k) {
        Ok(q) => Some(AnalysisRecord::from(CochranQRecord {
            metric: metric.to_string(),
            q: q.statistic,
            df: q.df,
            p: q.p,
            n: q.n,
            k: q.k,
        })),
        Err(e) => {
            notes.push(format!("{metric}: Cochran's Q is undefined ({e}); not tested"));
            None
        }
    }
}

/// Below this many discordant pairs McNemar's p is the exact binomial one
/// (the χ² approximation is poor for few pairs; Fagerland, Lydersen & Laake 2013).
pub const MCNEMAR_EXACT_BELOW: u64 = 25;

/// McNemar's test of the binary a and b of each subject, or `None` with a note.
fn mcnemar(metric: &str, a: &str, b: &str, xa: &[f64], xb: &[f64], notes: &mut Vec<String>) -> Option<AnalysisRecord> {
    let n10 = xa.iter().zip(xb).filter(|(x, y)| **x == 1.0 && **y == 0.0).count() as u64;
    let n01 = xa.iter().zip(xb).filter(|(x, y)| **x == 0.0 && **y == 1.0).count() as u64;
    let tests = nonpar::cochran::mcnemar(n10, n01, true).and_then(|corrected| {
        let plain = nonpar::cochran::mcnemar(n10, n01, false)?;
        Ok((corrected, plain, nonpar::cochran::mcnemar_exact_p(n10, n01)?))
    });
    match tests {
        Ok((corrected, plain, p_exact)) => {
            let exact = n10 + n01 < MCNEMAR_EXACT_BELOW;
            Some(AnalysisRecord::from(McNemarRecord {
                metric: metric.to_string(),
                a: a.to_string(),
                b: b.to_string(),
                n10,
                n01,
                chi2: corrected.statistic,
                df: corrected.df,
                p: if exact { p_exact } else { corrected.p },
                method: if exact { "exact" } else { "approx" }.into(),
                p_exact,
                p_chi2: corrected.p,
                chi2_uncorrected: plain.statistic,
                p_uncorrected: plain.p,
                odds_ratio: Some(corrected.odds_ratio).filter(|x| x.is_finite()),
                n: xa.len(),
            }))
        }
        Err(e) => {
            notes.push(format!(
                "{metric}: McNemar's test of {} and {} is undefined ({e}); not tested",
                quoted(a),
                quoted(b)
            ));
            None
        }
    }
}

/// Whether every value is 0 or 1 (a binary metric, for McNemar's test and Cochran's Q).
fn is_binary(values: &[f64]) -> bool {
    !values.is_empty() && values.iter().all(|&v| v == 0.0 || v == 1.0)
}

/// The signed-rank test of a − b, or `None` with a note.
fn signed_rank(
    metric: &str,
    a: &str,
    b: &str,
    xa: &[f64],
    xb: &[f64],
    opts: &RankTestOptions,
    notes: &mut Vec<String>,
) -> Option<SignedRankRecord> {
    match nonpar::wilcoxon::wilcoxon_paired(xa, xb, ZeroMethod::Wilcox, opts) {
        Ok(w) => {
            let hl = w.location.as_ref();
            Some(SignedRankRecord {
                metric: metric.to_string(),
                a: a.to_string(),
                b: b.to_string(),
                w_plus: w.w_plus,
                w_min: w.w_min,
                z: w.z,
                p: w.p,
                method: method_name(w.method).into(),
                rbc: w.rank_biserial,
                hl_estimate: hl.map(|h| h.estimate),
                hl_ci_low: hl.map(|h| h.ci_low).filter(|x| x.is_finite()),
                hl_ci_high: hl.map(|h| h.ci_high).filter(|x| x.is_finite()),
                conf_level: hl.map(|h| h.conf_level),
                n: w.n,
                n_zero: w.n_zero,
            })
        }
        Err(e) => {
            notes.push(format!(
                "{metric}: the Wilcoxon signed-rank test of {} and {} is undefined ({e}); not tested",
                quoted(a),
                quoted(b)
            ));
            None
        }
    }
}

/// Every pair's signed-rank test, Holm-adjusted over the pairs that could be
/// computed (as R's `pairwise.wilcox.test`, which skips none: a pair whose
/// differences are all zero has no test and is left out with a note).
fn pairwise_wilcoxon(
    data: &LongData,
    metric: &str,
    columns: &[Vec<f64>],
    opts: &RankTestOptions,
    out: &mut RankResults,
) {
    let k = columns.len();
    let mut tests = Vec::with_capacity(k * (k - 1) / 2);
    for a in 0..k {
        for b in a + 1..k {
            let (la, lb) = (&data.levels[a], &data.levels[b]);
            tests.push(signed_rank(metric, la, lb, &columns[a], &columns[b], opts, &mut out.notes));
        }
    }
    let p: Vec<f64> = tests.iter().map(|t| t.as_ref().map_or(f64::NAN, |t| t.p)).collect();
    let adjusted = p_adjust(&p, PAdjust::Holm);
    out.tracked.extend(tests.into_iter().zip(adjusted).map(|(t, p_adj)| {
        t.map(|pair| AnalysisRecord::from(PairwiseWilcoxonRecord { pair, p_adj, adjust: "holm".into() }))
    }));
}

/// The rank tests and assumption checks of `metric` that `plan.tests` asks
/// for, appended to `out` after the metric's parametric tests: the
/// assumption checks (with notes where one rejects), then the rank tests,
/// then McNemar's test or Cochran's Q of a binary metric.
pub fn run_metric(data: &LongData, plan: &super::AnalysisPlan, metric: &str, out: &mut super::AnalysisOutput) {
    let ranks = plan.tests.nonparametric.then(|| compute(data, metric, Some(plan.conf_level)));
    if plan.tests.assumptions() {
        let alternative = ranks.as_ref().and_then(|r| r.tracked.first()).and_then(Option::as_ref);
        let checks = super::assumptions::check(data, metric, plan.conf_level, alternative);
        out.analyses.extend(checks.records);
        out.notes.extend(checks.notes);
    }
    if let Some(ranks) = ranks {
        let records = ranks.tracked.into_iter().flatten().chain(ranks.extra);
        out.analyses.extend(records);
        out.notes.extend(ranks.notes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A within design of `n` subjects × `k` levels with one metric `m`.
    fn within(k: usize, values: impl Fn(usize, usize) -> f64, n: usize) -> LongData {
        let cells: Vec<(usize, usize)> = (0..n).flat_map(|s| (0..k).map(move |l| (s, l))).collect();
        LongData {
            design: Design::Within,
            levels: (0..k).map(|l| format!("l{l}")).collect(),
            subjects: (0..n).map(|s| format!("s{s}")).collect(),
            dropped_subjects: Vec::new(),
            columns: vec![("m".into(), cells.iter().map(|&(s, l)| values(s, l)).collect())],
            cells,
        }
    }

    #[test]
    fn binary_within_metrics_get_their_test_beside_the_tracked_ones() {
        // binary: discordant pairs for two levels (McNemar), Cochran's Q for three
        let bin = |s: usize, l: usize| f64::from(((s * 7 + l * 3) % 5) < 2);
        let cont = |s: usize, l: usize| (s * 13 % 7) as f64 + 0.37 * l as f64 + 0.01 * s as f64;
        for k in [2, 3] {
            let levels: Vec<String> = (0..k).map(|l| format!("l{l}")).collect();
            let mut planned = Vec::new();
            track(Design::Within, &levels, "m", &mut planned);
            assert_eq!(planned.len(), tracked_count(Design::Within, k));
            for (f, binary) in [(&bin as &dyn Fn(usize, usize) -> f64, true), (&cont, false)] {
                let r = compute(&within(k, f, 20), "m", None);
                assert_eq!(r.tracked.len(), planned.len(), "k = {k}, binary = {binary}");
                for (t, p) in r.tracked.iter().zip(&planned) {
                    assert_eq!(t.as_ref().map(|t| t.kind().name), Some(p.analysis.name));
                }
                let names: Vec<&str> = r.extra.iter().map(|x| x.kind().name).collect();
                let want: &[&str] = match (binary, k) {
                    (false, _) => &[],
                    (true, 2) => &["mcnemar"],
                    (true, _) => &["cochran_q"],
                };
                assert_eq!(names, want, "k = {k}");
            }
        }
    }
}
