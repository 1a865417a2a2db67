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
//! [`super::kinds::assumptions`]).

use serde::Serialize;

use super::kinds::{assumptions, nonparametric, Kind};
use crate::stats::nonparametric::TestMethod;

/// How a rank test's p-value was computed, as the contract writes it.
pub fn method_name(method: TestMethod) -> &'static str {
    match method {
        TestMethod::Exact => "exact",
        TestMethod::Asymptotic => "approx",
    }
}

/// A signed-rank test of the differences a − b of one metric.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SignedRankRecord {
    pub metric: String,
    pub a: String,
    pub b: String,
    pub w_plus: f64,
    pub w_min: f64,
    pub z: Option<f64>,
    pub p: f64,
    pub method: &'static str,
    pub rbc: f64,
    pub hl_estimate: Option<f64>,
    pub hl_ci_low: Option<f64>,
    pub hl_ci_high: Option<f64>,
    pub conf_level: Option<f64>,
    pub n: usize,
    pub n_zero: usize,
}

/// A rank test or an assumption check, tagged by its test.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "test", rename_all = "snake_case")]
pub enum NonparRecord {
    /// Friedman's rank test of a within factor.
    Friedman {
        metric: String,
        chi2: f64,
        df: f64,
        p: f64,
        kendall_w: f64,
        iman_davenport_f: f64,
        iman_davenport_p: f64,
        n: usize,
        k: usize,
    },
    /// Wilcoxon's signed-rank test of two within levels.
    Wilcoxon(SignedRankRecord),
    /// One pairwise Wilcoxon signed-rank test after Friedman's, adjusted over the pairs.
    PairwiseWilcoxon {
        #[serde(flatten)]
        pair: SignedRankRecord,
        p_adj: f64,
        adjust: &'static str,
    },
    /// The Mann–Whitney U test of two between levels.
    MannWhitney {
        metric: String,
        a: String,
        b: String,
        u: f64,
        z: Option<f64>,
        p: f64,
        method: &'static str,
        rbc: f64,
        cles: f64,
        hl_estimate: Option<f64>,
        hl_ci_low: Option<f64>,
        hl_ci_high: Option<f64>,
        conf_level: Option<f64>,
        n_a: usize,
        n_b: usize,
    },
    /// The Kruskal–Wallis H test of a between factor.
    Kruskal {
        metric: String,
        #[serde(rename = "H")]
        h: f64,
        df: f64,
        p: f64,
        eps_sq: f64,
        n: usize,
        k: usize,
    },
    /// One of Dunn's pairwise comparisons after Kruskal–Wallis.
    Dunn { metric: String, a: String, b: String, z: f64, p: f64, p_adj: f64, adjust: &'static str },
    /// One Games–Howell pairwise comparison (unequal variances).
    GamesHowell {
        metric: String,
        a: String,
        b: String,
        diff: f64,
        se: f64,
        df: f64,
        t: f64,
        p_adj: f64,
        ci_low: f64,
        ci_high: f64,
        hedges_g: f64,
    },
    /// Cochran's Q test of a binary metric over within levels.
    CochranQ {
        metric: String,
        #[serde(rename = "Q")]
        q: f64,
        df: f64,
        p: f64,
        n: usize,
        k: usize,
    },
    /// McNemar's test of a binary metric at two within levels.
    #[serde(rename = "mcnemar")]
    McNemar {
        metric: String,
        a: String,
        b: String,
        n10: u64,
        n01: u64,
        chi2: f64,
        df: f64,
        p: f64,
        method: &'static str,
        p_exact: f64,
        p_chi2: f64,
        chi2_uncorrected: f64,
        p_uncorrected: f64,
        odds_ratio: Option<f64>,
        n: usize,
    },
    /// A Shapiro–Wilk test of normality.
    Shapiro {
        metric: String,
        level: String,
        of: &'static str,
        #[serde(rename = "W")]
        w: f64,
        p: f64,
        n: usize,
    },
    /// Levene's (center mean) or the Brown–Forsythe (center median) test of equal variances.
    Levene {
        metric: String,
        center: &'static str,
        #[serde(rename = "F")]
        f: f64,
        df1: f64,
        df2: f64,
        p: f64,
        n: usize,
        k: usize,
    },
}

impl NonparRecord {
    /// The record's registered kind.
    pub fn kind(&self) -> &'static Kind {
        match self {
            NonparRecord::Friedman { .. } => &nonparametric::FRIEDMAN,
            NonparRecord::Wilcoxon(_) => &nonparametric::WILCOXON,
            NonparRecord::PairwiseWilcoxon { .. } => &nonparametric::PAIRWISE_WILCOXON,
            NonparRecord::MannWhitney { .. } => &nonparametric::MANN_WHITNEY,
            NonparRecord::Kruskal { .. } => &nonparametric::KRUSKAL,
            NonparRecord::Dunn { .. } => &nonparametric::DUNN,
            NonparRecord::CochranQ { .. } => &nonparametric::COCHRAN_Q,
            NonparRecord::McNemar { .. } => &nonparametric::MCNEMAR,
            NonparRecord::GamesHowell { .. } => &assumptions::GAMES_HOWELL,
            NonparRecord::Shapiro { .. } => &assumptions::SHAPIRO,
            NonparRecord::Levene { .. } => &assumptions::LEVENE,
        }
    }

    /// The metric the record is of.
    pub fn metric(&self) -> &str {
        match self {
            NonparRecord::Wilcoxon(t) | NonparRecord::PairwiseWilcoxon { pair: t, .. } => &t.metric,
            NonparRecord::Friedman { metric, .. }
            | NonparRecord::MannWhitney { metric, .. }
            | NonparRecord::Kruskal { metric, .. }
            | NonparRecord::Dunn { metric, .. }
            | NonparRecord::GamesHowell { metric, .. }
            | NonparRecord::CochranQ { metric, .. }
            | NonparRecord::McNemar { metric, .. }
            | NonparRecord::Shapiro { metric, .. }
            | NonparRecord::Levene { metric, .. } => metric,
        }
    }
}
