//! Estimated marginal means and their contrasts under the univariate model
//! of a factorial design (`emmeans(afex_object, …, model = "univariate")`: the
//! error strata of `aov`, each with its pooled error variance, and
//! Satterthwaite degrees of freedom where a comparison spans several strata).

use super::design::{contrast_matrix, terms, Design};
use super::emmeans::{contrasts_with, EmmAdjust, EmmContrasts, Grid, MarginalMeans};
use crate::stats::distributions::t_quantile;
use crate::stats::{StatsError, StatsResult};

/// Result of [`univariate_means`]: the means, and the part of their covariance
/// that each error stratum contributes (for the Satterthwaite df of a contrast).
#[derive(Debug, Clone, PartialEq)]
pub struct UnivariateMeans {
    /// The means (each [`super::MarginalMean::df`] its own Satterthwaite df;
    /// [`MarginalMeans::df`] is the between-subject error df N − g).
    pub means: MarginalMeans,
    /// Per stratum: its error df and its part of the covariance of the means
    /// (k × k, row-major, the data's units squared); the parts add up to
    /// `means.vcov`.
    pub strata: Vec<(f64, Vec<f64>)>,
}

/// The Satterthwaite df of a variance Σ_W q_W made of stratum parts q_W with df
/// ν_W: (Σ q_W)² / Σ (q_W² / ν_W) (Satterthwaite 1946).
fn satterthwaite(parts: impl Iterator<Item = (f64, f64)> + Clone) -> f64 {
    let total: f64 = parts.clone().map(|(q, _)| q).sum();
    let denom: f64 = parts.map(|(q, df)| q * q / df).sum();
    total * total / denom
}

/// Estimated marginal means of the `spec` factors within each combination of the
/// `by` factors under the univariate model.
///
/// Model (the `aov` strata of a design with subjects as error term; Maxwell &
/// Delaney 2004, ch. 11–12): for each within term W (the empty term is the subject
/// means) with orthonormal contrasts C_W (m_W × w, as in [`super::mixed_anova`]), the
/// stratum's error variance is MSE_W = tr(C_W Σ̂ C_Wᵀ) / m_W on ν m_W df (ν = N − g, Σ̂
/// the pooled within-group covariance), and the responses of a subject have the
/// sphericity-assumed covariance Σ_u = Σ_W MSE_W C_Wᵀ C_W. The means are those of
/// [`super::marginal_means`] (equal weights over the cells); their covariance is
/// Σ_W MSE_W V_W, V_W that of the means under covariance C_Wᵀ C_W; the df of a mean or a
/// contrast with variance parts q_W is Satterthwaite's (Σ q_W)² / Σ q_W² / (ν m_W). For
/// designs without within factors this is the ordinary linear model (one stratum).
///
/// # Errors
/// As [`super::marginal_means`].
pub fn univariate_means(
    design: &Design,
    values: &[f64],
    groups: &[usize],
    spec: &[&str],
    by: &[&str],
    conf_level: f64,
) -> StatsResult<UnivariateMeans> {
    const WHAT: &str = "univariate_means";
    let grid = Grid::new(design, values, groups, spec, by, conf_level, WHAT)?;
    let (w, k) = (grid.w, grid.k);
    let inv2 = 1.0 / (grid.sc * grid.sc);
    let mut strata = Vec::new();
    let mut total = vec![0.0; k * k];
    for term in terms(design.within.len()) {
        let (m, _, c) = contrast_matrix(&design.within, &term);
        // MSE_W = tr(C Σ̂ Cᵀ) / m and the projector P = Cᵀ C.
        let mut trace = 0.0;
        for row in c.chunks_exact(w).take(m) {
            for (j, cj) in row.iter().enumerate() {
                trace += cj * row.iter().zip(&grid.cov[j * w..(j + 1) * w]).map(|(x, s)| x * s).sum::<f64>();
            }
        }
        let mse = trace / m as f64;
        let mut projector = vec![0.0; w * w];
        for row in c.chunks_exact(w).take(m) {
            for (i, ri) in row.iter().enumerate() {
                for (j, rj) in row.iter().enumerate() {
                    projector[i * w + j] += ri * rj;
                }
            }
        }
        let part: Vec<f64> = grid.vcov(&projector).iter().map(|v| v * mse).collect();
        total.iter_mut().zip(&part).for_each(|(t, p)| *t += p);
        strata.push((grid.nu * m as f64, part.iter().map(|v| v * inv2).collect::<Vec<f64>>()));
    }
    let df_of = |e: usize| satterthwaite(strata.iter().map(|(df, part)| (part[e * k + e], *df)));
    let mut dfs = Vec::with_capacity(k);
    for e in 0..k {
        let df = df_of(e);
        if !df.is_finite() || df <= 0.0 {
            return Err(StatsError::ZeroVariance { what: format!("{WHAT} (variance of mean {e})") });
        }
        dfs.push((df, t_quantile(0.5 + conf_level / 2.0, df)?));
    }
    let means = grid.finish(values, spec, by, conf_level, total, |e| dfs[e], WHAT)?;
    Ok(UnivariateMeans { means, strata })
}

/// All pairwise differences of the means within each `by` group under the
/// univariate model: as [`super::pairwise_contrasts`], with the variance of a
/// difference the sum of its stratum parts and its df Satterthwaite's (emmeans
/// uses each contrast's own df for its p-value and limits, Tukey's included).
///
/// # Errors
/// As [`super::pairwise_contrasts`].
pub fn univariate_contrasts(um: &UnivariateMeans, adjust: EmmAdjust) -> StatsResult<EmmContrasts> {
    let k = um.means.means.len();
    let diff = |v: &[f64], a: usize, b: usize| v[a * k + a] + v[b * k + b] - 2.0 * v[a * k + b];
    contrasts_with(&um.means, adjust, &|a, b| {
        let parts = um.strata.iter().map(|(df, part)| (diff(part, a, b).max(0.0), *df));
        let var: f64 = parts.clone().map(|(q, _)| q).sum();
        Ok((var, satterthwaite(parts)))
    })
}

#[cfg(test)]
mod tests {
    use super::super::{marginal_means, pairwise_contrasts, Factor};
    use super::*;

    #[test]
    fn without_within_factors_it_is_the_multivariate_model() {
        let d = Design::new(vec![], vec![Factor::new("g", 3)]);
        let y = [1.0, 2.0, 4.0, 5.0, 7.0, 6.5, 9.0, 8.0];
        let groups = [0, 0, 0, 1, 1, 2, 2, 2];
        let u = univariate_means(&d, &y, &groups, &["g"], &[], 0.95).unwrap();
        let m = marginal_means(&d, &y, &groups, &["g"], &[], 0.95).unwrap();
        for (a, b) in u.means.means.iter().zip(&m.means) {
            assert!((a.se - b.se).abs() < 1e-14 && (a.df - b.df).abs() < 1e-12 && (a.lower - b.lower).abs() < 1e-12);
        }
        let (cu, cm) =
            (univariate_contrasts(&u, EmmAdjust::Holm).unwrap(), pairwise_contrasts(&m, EmmAdjust::Holm).unwrap());
        for (a, b) in cu.contrasts.iter().zip(&cm.contrasts) {
            assert!((a.p - b.p).abs() < 1e-14 && (a.df - b.df).abs() < 1e-12);
        }
    }

    #[test]
    fn a_within_contrast_uses_its_stratum_and_a_simple_effect_pools_two() {
        // 2 × 2 within, 4 subjects: a main-effect contrast of A lies in the A stratum
        // (df = (N − 1)·1 = 3); a simple effect of A within B pools A and A:B (3 < df ≤ 6).
        let d = Design::new(vec![Factor::new("a", 2), Factor::new("b", 2)], vec![]);
        let y = [1.0, 2.0, 4.0, 3.5, 2.0, 2.5, 5.0, 6.0, 0.5, 2.0, 3.0, 4.5, 1.0, 3.5, 4.0, 4.0];
        let groups = [0; 4];
        let main = univariate_means(&d, &y, &groups, &["a"], &[], 0.95).unwrap();
        let c = univariate_contrasts(&main, EmmAdjust::None).unwrap();
        assert!((c.contrasts[0].df - 3.0).abs() < 1e-9, "{}", c.contrasts[0].df);
        let simple = univariate_means(&d, &y, &groups, &["a"], &["b"], 0.95).unwrap();
        let c = univariate_contrasts(&simple, EmmAdjust::None).unwrap();
        assert!(c.contrasts[0].df > 3.0 && c.contrasts[0].df <= 6.0 + 1e-9, "{}", c.contrasts[0].df);
        // the strata's parts add up to the covariance of the means
        let k = simple.means.means.len();
        for i in 0..k * k {
            let sum: f64 = simple.strata.iter().map(|(_, p)| p[i]).sum();
            assert!((sum - simple.means.vcov[i]).abs() < 1e-12);
        }
    }
}
