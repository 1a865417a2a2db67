//! The assumption checks beside the parametric tests of one metric, when
//! the plan asks for them ([`super::families::Tests::assumptions`]):
//!
//! - normality, by Shapiro–Wilk ([`crate::stats::normality::shapiro_wilk`]):
//!   within with two levels of the paired differences first − second (what
//!   the paired t-test assumes normal); within with three or more of the
//!   residuals of the additive model, e_sj = x_sj − x̄_s· − x̄_·j + x̄, at each
//!   level j; between of the residuals x − x̄_j at each level (the same W as
//!   the values: W is location-invariant);
//! - equal variances (between only), by Levene's test (centre mean) and the
//!   Brown–Forsythe test (centre median), [`crate::stats::variance::levene`];
//!   within, sphericity is Mauchly's test of the RM-ANOVA;
//! - the Games–Howell comparisons beside Welch's ANOVA (between, three or
//!   more levels).
//!
//! A check at p < .05 gives a note naming the rank-based alternative's
//! result (when it ran) beside the parametric one; nothing is swapped.

use super::kinds::Kind;
use super::nonpar_records::{GamesHowellRecord, LeveneRecord, ShapiroRecord};
use super::plan::compares_pairs;
use super::AnalysisRecord;
use crate::data::shown::quoted;
use crate::data::{Design, LongData};
use crate::stats::apa::apa_p;
use crate::stats::normality::{shapiro_wilk, SHAPIRO_MAX_N};
use crate::stats::variance::{levene, LeveneCenter};

/// The level at which a check rejects.
const ALPHA: f64 = 0.05;

/// The records and notes of the checks of one metric.
#[derive(Debug, Default)]
pub struct Checks {
    /// Shapiro–Wilk, Levene / Brown–Forsythe and Games–Howell records.
    pub records: Vec<AnalysisRecord>,
    /// Rejections (naming the alternative) and checks that could not be made.
    pub notes: Vec<String>,
}

/// The checks of `metric`; `alternative` is the rank-based omnibus (or
/// two-level) result of the metric when it ran, `conf` the level of the
/// Games–Howell intervals.
pub fn check(data: &LongData, metric: &str, conf: f64, alternative: Option<&AnalysisRecord>) -> Checks {
    let mut out = Checks::default();
    let k = data.levels.len();
    let mut rejected = Vec::new();
    for (level, of, values) in normality_samples(data, metric) {
        if values.len() < 3 || values.len() > SHAPIRO_MAX_N {
            out.notes.push(format!(
                "{metric}: no Shapiro–Wilk test of the {of} at {}: it needs 3 to {SHAPIRO_MAX_N} values, got {}",
                quoted(&level),
                values.len()
            ));
            continue;
        }
        match shapiro_wilk(&values) {
            Ok(w) => {
                if w.p < ALPHA {
                    rejected.push(format!("{} (W = {:.2}, {})", quoted(&level), w.statistic, apa_p(w.p)));
                }
                out.records.push(AnalysisRecord::from(ShapiroRecord {
                    metric: metric.to_string(),
                    level,
                    of: of.into(),
                    w: w.statistic,
                    p: w.p,
                    n: w.n,
                }));
            }
            Err(e) => out.notes.push(format!("{metric}: no Shapiro–Wilk test of the {of} at {} ({e})", quoted(&level))),
        }
    }
    let of = if data.design == Design::Within && k == 2 { "differences" } else { "residuals" };
    if !rejected.is_empty() {
        out.notes.push(format!(
            "{metric}: Shapiro–Wilk rejects normality of the {of} at {}; {}",
            rejected.join(", "),
            alternative_text(data.design, k, alternative)
        ));
    }
    if data.design == Design::Between {
        let groups = data.groups(metric);
        let slices: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
        for (center, name) in [(LeveneCenter::Mean, "mean"), (LeveneCenter::Median, "median")] {
            match levene(&slices, center) {
                Ok(l) => {
                    if center == LeveneCenter::Median && l.p < ALPHA {
                        out.notes.push(format!(
                            "{metric}: the Brown–Forsythe test rejects equal variances (F({}, {}) = {:.2}, {}); {} does not \
                             assume them; {}",
                            l.df1,
                            l.df2,
                            l.statistic,
                            apa_p(l.p),
                            if k == 2 { "Welch's t-test" } else { "Welch's ANOVA with the Games–Howell comparisons" },
                            alternative_text(data.design, k, alternative)
                        ));
                    }
                    out.records.push(AnalysisRecord::from(LeveneRecord {
                        metric: metric.to_string(),
                        center: name.into(),
                        f: l.statistic,
                        df1: l.df1,
                        df2: l.df2,
                        p: l.p,
                        n: l.n,
                        k: l.k,
                    }));
                }
                Err(e) => out.notes.push(format!(
                    "{metric}: no {} test of equal variances ({e})",
                    if name == "mean" { "Levene" } else { "Brown–Forsythe" }
                )),
            }
        }
        if k > 2 && compares_pairs(k) {
            match crate::stats::games_howell::games_howell(&slices, conf) {
                Ok(gh) => out.records.extend(gh.pairs.into_iter().map(|p| {
                    AnalysisRecord::from(GamesHowellRecord {
                        metric: metric.to_string(),
                        a: data.levels[p.a].clone(),
                        b: data.levels[p.b].clone(),
                        diff: p.diff,
                        se: p.se,
                        df: p.df,
                        t: p.statistic,
                        p_adj: p.p_adj,
                        ci_low: p.ci_low,
                        ci_high: p.ci_high,
                        hedges_g: p.hedges_g,
                    })
                })),
                Err(e) => out.notes.push(format!("{metric}: no Games–Howell comparisons ({e})")),
            }
        }
    }
    out
}

/// The samples Shapiro–Wilk is run on: (level label, `of`, values).
pub fn normality_samples(data: &LongData, metric: &str) -> Vec<(String, &'static str, Vec<f64>)> {
    let k = data.levels.len();
    match data.design {
        Design::Between => data
            .groups(metric)
            .into_iter()
            .zip(&data.levels)
            .map(|(g, level)| {
                let mean = g.iter().sum::<f64>() / g.len().max(1) as f64;
                (level.clone(), "residuals", g.iter().map(|x| x - mean).collect())
            })
            .collect(),
        Design::Within => {
            let n = data.subjects.len();
            let m = data.within_matrix(metric);
            if k == 2 {
                let d = (0..n).map(|s| m[s * 2] - m[s * 2 + 1]).collect();
                return vec![(format!("{} − {}", data.levels[0], data.levels[1]), "differences", d)];
            }
            let row: Vec<f64> = (0..n).map(|s| m[s * k..(s + 1) * k].iter().sum::<f64>() / k as f64).collect();
            let col: Vec<f64> = (0..k).map(|l| (0..n).map(|s| m[s * k + l]).sum::<f64>() / n as f64).collect();
            let grand = col.iter().sum::<f64>() / k as f64;
            (0..k)
                .map(|l| {
                    let e = (0..n).map(|s| m[s * k + l] - row[s] - col[l] + grand).collect();
                    (data.levels[l].clone(), "residuals", e)
                })
                .collect()
        }
    }
}

/// "the rank test: Friedman χ²(2) = …, reported beside …" or where it was not asked for.
fn alternative_text(design: Design, k: usize, alternative: Option<&AnalysisRecord>) -> String {
    let kind: &Kind = super::nonparametric::rank_tests(design, k).omnibus;
    let name = kind.method;
    match alternative {
        Some(r) => format!(
            "the rank-based alternative ({name}) gives {}, reported beside the parametric test",
            r.summary().apa().unwrap_or_default()
        ),
        None => format!(
            "its rank-based alternative ({name}) was not run: ask for it with tests = [\"parametric\", \"nonparametric\"] \
             in [analysis] or study analyze --nonparametric"
        ),
    }
}
