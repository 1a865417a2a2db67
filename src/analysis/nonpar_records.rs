//! The records of the rank tests and the assumption checks in
//! `results.json` (each with its `"test"` key), with the field names of the
//! result contract that scripts rely on:
//!
//! | `test` | fields |
//! |---|---|
//! | `friedman` | metric, chi2, df, p, kendall_w, iman_davenport_f, iman_davenport_p, n, k |
//! | `wilcoxon` | metric, a, b, w_plus (R's V), w_min (SciPy's two-sided statistic), z (normal approximation only), p, method (`exact`/`approx`), rbc, hl_estimate, hl_ci_low, hl_ci_high, conf_level, n, n_zero |
//! | `pairwise_wilcoxon` | the fields of `wilcoxon`, and p_adj, adjust |
//! | `mann_whitney` | metric, a, b, u (of the first level: R's W, SciPy's statistic), z, p, method, rbc, cles, hl_estimate, hl_ci_low, hl_ci_high, conf_level, n_a, n_b |
//! | `kruskal` | metric, H, df, p, eps_sq, n, k |
//! | `dunn` | metric, a, b, z, p, p_adj, adjust |
//! | `games_howell` | metric, a, b, diff, se, df, t, p_adj, ci_low, ci_high, hedges_g |
//! | `cochran_q` | metric, Q, df, p, n, k |
//! | `mcnemar` | metric, a, b, n10 (1 then 0), n01 (0 then 1), chi2 (continuity-corrected, R's default), df, p (exact binomial for n10 + n01 < 25, else of chi2), method (`exact`/`approx`), p_exact, p_chi2, chi2_uncorrected, p_uncorrected, odds_ratio (n10/n01, null when n01 = 0), n |
//! | `shapiro` | metric, level, of (`residuals`/`differences`), W, p, n |
//! | `levene` | metric, center (`mean`/`median`), F, df1, df2, p, n, k |
//!
//! What each field means for a reader (statistic, df, p, effect, CI) is said
//! once by the record's kind ([`super::kinds::nonparametric`],
//! [`super::kinds::assumptions`]); each record type here is its kind's own
//! ([`KindRecord`]), carried as `AnalysisRecord::from(record)`.

use serde::{Deserialize, Serialize};

use super::kinds::typed::KindRecord;
use super::kinds::{assumptions, nonparametric, Kind};
use crate::stats::nan_as_none;
use crate::stats::nonparametric::TestMethod;

/// How a rank test's p-value was computed, as the contract writes it.
pub fn method_name(method: TestMethod) -> &'static str {
    match method {
        TestMethod::Exact => "exact",
        TestMethod::Asymptotic => "approx",
    }
}

/// A signed-rank test of the differences a − b of one metric (the
/// `wilcoxon` record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignedRankRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub w_plus: f64,
    pub w_min: f64,
    #[serde(default, deserialize_with = "nan_as_none")]
    pub z: Option<f64>,
    pub p: f64,
    pub method: String,
    pub rbc: f64,
    #[serde(default, deserialize_with = "nan_as_none")]
    pub hl_estimate: Option<f64>,
    #[serde(default, deserialize_with = "nan_as_none")]
    pub hl_ci_low: Option<f64>,
    #[serde(default, deserialize_with = "nan_as_none")]
    pub hl_ci_high: Option<f64>,
    #[serde(default, deserialize_with = "nan_as_none")]
    pub conf_level: Option<f64>,
    pub n: usize,
    pub n_zero: usize,
}

/// Friedman's rank test of a within factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FriedmanRecord {
    pub metric: String,
    pub chi2: f64,
    pub df: f64,
    pub p: f64,
    pub kendall_w: f64,
    pub iman_davenport_f: f64,
    pub iman_davenport_p: f64,
    pub n: usize,
    pub k: usize,
}

/// One pairwise Wilcoxon signed-rank test after Friedman's, adjusted over the pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairwiseWilcoxonRecord {
    #[serde(flatten)]
    pub pair: SignedRankRecord,
    pub p_adj: f64,
    pub adjust: String,
}

/// The Mann–Whitney U test of two between levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MannWhitneyRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub u: f64,
    pub z: Option<f64>,
    pub p: f64,
    pub method: String,
    pub rbc: f64,
    pub cles: f64,
    pub hl_estimate: Option<f64>,
    pub hl_ci_low: Option<f64>,
    pub hl_ci_high: Option<f64>,
    pub conf_level: Option<f64>,
    pub n_a: usize,
    pub n_b: usize,
}

/// The Kruskal–Wallis H test of a between factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KruskalRecord {
    pub metric: String,
    #[serde(rename = "H")]
    pub h: f64,
    pub df: f64,
    pub p: f64,
    pub eps_sq: f64,
    pub n: usize,
    pub k: usize,
}

/// One of Dunn's pairwise comparisons after Kruskal–Wallis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DunnRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub z: f64,
    pub p: f64,
    pub p_adj: f64,
    pub adjust: String,
}

/// One Games–Howell pairwise comparison (unequal variances).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GamesHowellRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub diff: f64,
    pub se: f64,
    pub df: f64,
    pub t: f64,
    pub p_adj: f64,
    pub ci_low: f64,
    pub ci_high: f64,
    pub hedges_g: f64,
}

/// Cochran's Q test of a binary metric over within levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CochranQRecord {
    pub metric: String,
    #[serde(rename = "Q")]
    pub q: f64,
    pub df: f64,
    pub p: f64,
    pub n: usize,
    pub k: usize,
}

/// McNemar's test of a binary metric at two within levels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct McNemarRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub n10: u64,
    pub n01: u64,
    pub chi2: f64,
    pub df: f64,
    pub p: f64,
    pub method: String,
    pub p_exact: f64,
    pub p_chi2: f64,
    pub chi2_uncorrected: f64,
    pub p_uncorrected: f64,
    pub odds_ratio: Option<f64>,
    pub n: usize,
}

/// A Shapiro–Wilk test of normality.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapiroRecord {
    pub metric: String,
    pub level: String,
    pub of: String,
    #[serde(rename = "W")]
    pub w: f64,
    pub p: f64,
    pub n: usize,
}

/// Levene's (center mean) or the Brown–Forsythe (center median) test of equal variances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeveneRecord {
    pub metric: String,
    pub center: String,
    #[serde(rename = "F")]
    pub f: f64,
    pub df1: f64,
    pub df2: f64,
    pub p: f64,
    pub n: usize,
    pub k: usize,
}

impl KindRecord for FriedmanRecord {
    const KIND: &'static Kind = &nonparametric::FRIEDMAN;
}
impl KindRecord for SignedRankRecord {
    const KIND: &'static Kind = &nonparametric::WILCOXON;
}
impl KindRecord for PairwiseWilcoxonRecord {
    const KIND: &'static Kind = &nonparametric::PAIRWISE_WILCOXON;
}
impl KindRecord for MannWhitneyRecord {
    const KIND: &'static Kind = &nonparametric::MANN_WHITNEY;
}
impl KindRecord for KruskalRecord {
    const KIND: &'static Kind = &nonparametric::KRUSKAL;
}
impl KindRecord for DunnRecord {
    const KIND: &'static Kind = &nonparametric::DUNN;
}
impl KindRecord for CochranQRecord {
    const KIND: &'static Kind = &nonparametric::COCHRAN_Q;
}
impl KindRecord for McNemarRecord {
    const KIND: &'static Kind = &nonparametric::MCNEMAR;
}
impl KindRecord for GamesHowellRecord {
    const KIND: &'static Kind = &assumptions::GAMES_HOWELL;
}
impl KindRecord for ShapiroRecord {
    const KIND: &'static Kind = &assumptions::SHAPIRO;
}
impl KindRecord for LeveneRecord {
    const KIND: &'static Kind = &assumptions::LEVENE;
}
