//! Estimated marginal means of a factorial design and their pairwise
//! contrasts (main-effect pairs and simple effects), as R's `emmeans` computes
//! them for an `afex` object with its default multivariate model.

use super::cells::{group_means, residual_sscp};
use super::design::{Design, Factor};
use crate::stats::distributions::{t_quantile, t_sf};
use crate::stats::pairwise::{p_adjust, PAdjust};
use crate::stats::studentized_range::{ptukey_sf, qtukey};
use crate::stats::{unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// One estimated marginal mean.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginalMean {
    /// Level index of each `spec` factor (in the order of [`MarginalMeans::spec`]).
    pub levels: Vec<usize>,
    /// Level index of each `by` factor (in the order of [`MarginalMeans::by`]).
    pub by_levels: Vec<usize>,
    /// The mean: the equally weighted average of the cell means it covers.
    pub emmean: f64,
    /// Its standard error.
    pub se: f64,
    /// Degrees of freedom, N − g.
    pub df: f64,
    /// Lower confidence limit, emmean − t_{(1+conf)/2, df} · se.
    pub lower: f64,
    /// Upper confidence limit.
    pub upper: f64,
}

/// Result of [`marginal_means`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MarginalMeans {
    /// The factors whose levels the means are of.
    pub spec: Vec<String>,
    /// The factors the means are conditioned on (`~ A | B`: spec `A`, by `B`).
    pub by: Vec<String>,
    /// Confidence level of the intervals.
    pub conf_level: f64,
    /// The means: for each combination of the `by` levels, each combination of the
    /// `spec` levels; combinations numbered with the first factor fastest (emmeans' grid).
    pub means: Vec<MarginalMean>,
    /// Covariance matrix of the means (row-major, in the order of `means`), in the
    /// data's units squared.
    pub vcov: Vec<f64>,
    /// Degrees of freedom, N − g.
    pub df: f64,
}

/// The multiplicity adjustment of [`pairwise_contrasts`] within each `by` group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EmmAdjust {
    /// Tukey: p = P(Q_{k, df} > |t|·√2) for k means; limits ± q_{conf; k, df}/√2 · se.
    Tukey,
    /// Holm's step-down p-values; Bonferroni limits (as emmeans, for which Holm applies
    /// to p-values only).
    Holm,
    /// Bonferroni: p = min(1, m p); limits with t_{1 − α/(2m)} for m pairs.
    Bonferroni,
    /// No adjustment.
    None,
}

/// One pairwise contrast, mean `a` minus mean `b`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmmContrast {
    /// Level indices of the spec factors of the first mean.
    pub a: Vec<usize>,
    /// Level indices of the spec factors of the second mean.
    pub b: Vec<usize>,
    /// Level indices of the by factors (the same for both means).
    pub by_levels: Vec<usize>,
    /// emmean(a) − emmean(b).
    pub estimate: f64,
    /// Standard error √(V_aa + V_bb − 2 V_ab).
    pub se: f64,
    /// Degrees of freedom.
    pub df: f64,
    /// t = estimate / se.
    #[serde(rename = "t")]
    pub t: f64,
    /// Two-sided p-value, adjusted within its by group.
    pub p: f64,
    /// Lower confidence limit (adjusted as the p-value, see [`EmmAdjust`]).
    pub lower: f64,
    /// Upper confidence limit.
    pub upper: f64,
}

/// Result of [`pairwise_contrasts`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmmContrasts {
    /// The adjustment.
    pub adjust: EmmAdjust,
    /// Confidence level of the limits.
    pub conf_level: f64,
    /// For each by group, every pair i < j of its means (in the order of the means).
    pub contrasts: Vec<EmmContrast>,
}

/// Where each factor named in a spec lives.
#[derive(Clone, Copy)]
enum Slot {
    Between(usize),
    Within(usize),
}

fn find_factor(design: &Design, name: &str, what: &str) -> StatsResult<(Slot, usize)> {
    if let Some(i) = design.between.iter().position(|f| f.name == name) {
        return Ok((Slot::Between(i), design.between[i].levels));
    }
    if let Some(i) = design.within.iter().position(|f| f.name == name) {
        return Ok((Slot::Within(i), design.within[i].levels));
    }
    Err(StatsError::InvalidArgument(format!("{what}: the design has no factor `{name}`")))
}

/// Level indices of every factor of a kind for each cell number (last factor fastest).
pub(super) fn cell_levels(factors: &[Factor], cells: usize) -> Vec<Vec<usize>> {
    (0..cells)
        .map(|mut c| {
            let mut lv = vec![0; factors.len()];
            for (i, f) in factors.iter().enumerate().rev() {
                lv[i] = c % f.levels;
                c /= f.levels;
            }
            lv
        })
        .collect()
}

/// Combination number (first factor fastest) of the levels `lv` of factors with `levels`.
pub(super) fn combination(lv: &[usize], levels: &[usize]) -> usize {
    lv.iter().zip(levels).rev().fold(0, |acc, (&l, &n)| acc * n + l)
}

/// Estimated marginal means of the `spec` factors, within each combination of the `by`
/// factors (emmeans' `~ spec | by`), with `conf_level` confidence intervals.
///
/// Model: the multivariate linear model of the w within-cell responses on the
/// between-subject cells (`emmeans(afex_object, ..., model = "multivariate")`, the
/// default of afex ≥ 1.0; for designs without within factors the ordinary linear model).
/// With M̂ the g × w matrix of cell means and Σ̂ = Σ_s (y_s − m̂_{g(s)})(y_s − m̂_{g(s)})ᵀ
/// / (N − g) the pooled within-group covariance of the responses, a mean is
/// θ = Σ_{c,j} L_cj M̂_cj with L the equal weights 1/(number of cells) on the cells of its
/// levels (emmeans' default `weights = "equal"`), and Cov(θ_a, θ_b) =
/// Σ_c (1/n_c) L_a,c Σ̂ L_b,cᵀ; df = N − g; limits θ ± t_{(1+conf)/2, df} · se
/// (Searle, Speed & Milliken 1980; Lenth 2016, J. Stat. Softw. 69(1)).
/// The univariate model (`model = "univariate"`: the `aov` error strata, pooled error
/// variances and Satterthwaite df) is [`super::univariate_means`].
///
/// Input as [`super::mixed_anova`].
///
/// # Errors
/// The errors of [`super::mixed_anova`] for the design and data;
/// [`StatsError::InvalidArgument`] for an empty `spec`, a name that is not a factor of the
/// design or is used twice, or `conf_level` outside (0, 1).
pub fn marginal_means(
    design: &Design,
    values: &[f64],
    groups: &[usize],
    spec: &[&str],
    by: &[&str],
    conf_level: f64,
) -> StatsResult<MarginalMeans> {
    const WHAT: &str = "marginal_means";
    let grid = Grid::new(design, values, groups, spec, by, conf_level, WHAT)?;
    let vcov = grid.vcov(&grid.cov);
    let nu = grid.nu;
    let tq = t_quantile(0.5 + conf_level / 2.0, nu)?;
    grid.finish(values, spec, by, conf_level, vcov, |_| (nu, tq), WHAT)
}

/// The layout shared by the marginal means of every model: which mean each
/// cell belongs to, the cell means and the pooled residual covariance, on the
/// data scaled by a power of two and shifted by their first value.
pub(super) struct Grid {
    /// Within cells w.
    pub w: usize,
    /// Between cells g.
    pub g: usize,
    /// Number of means k.
    pub k: usize,
    /// Residual df N − g.
    pub nu: f64,
    /// The scale of the data.
    pub sc: f64,
    /// Subjects per between cell.
    counts: Vec<usize>,
    /// θ of every mean (scaled, shifted).
    theta: Vec<f64>,
    /// Pooled within-group covariance of the w responses (scaled), w × w.
    pub cov: Vec<f64>,
    /// The mean of each cell (c, j).
    index: Vec<usize>,
    /// How many cells per between cell row a mean averages over.
    size: Vec<usize>,
    spec_levels: Vec<usize>,
    by_levels: Vec<usize>,
    n_spec: usize,
}

impl Grid {
    pub(super) fn new(
        design: &Design,
        values: &[f64],
        groups: &[usize],
        spec: &[&str],
        by: &[&str],
        conf_level: f64,
        what: &str,
    ) -> StatsResult<Grid> {
        let (w, g) = design.check(what)?;
        if !(conf_level > 0.0 && conf_level < 1.0) {
            return Err(StatsError::InvalidArgument(format!("{what}: conf_level must be in (0, 1), got {conf_level}")));
        }
        if spec.is_empty() {
            return Err(StatsError::InvalidArgument(format!("{what}: no factor to compute means of")));
        }
        let names: Vec<&str> = spec.iter().chain(by).copied().collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(StatsError::InvalidArgument(format!("{what}: factor `{n}` named twice")));
            }
        }
        let slots: Vec<(Slot, usize)> =
            names.iter().map(|n| find_factor(design, n, what)).collect::<StatsResult<_>>()?;
        let n = groups.len();
        let (_, _, counts) = design.check_data(values, groups, what)?;
        let nu = (n - g) as f64;

        // Cell means (two-pass, refined) and residual covariance of the scaled, shifted data.
        let sc = unit_scale(values);
        let shift = values[0] * sc;
        let z: Vec<f64> = values.iter().map(|x| x * sc - shift).collect();
        let means = group_means(&z, w, groups, &counts);
        let cov: Vec<f64> = residual_sscp(&z, w, groups, &means).iter().map(|x| x / nu).collect();

        // The combination (by group, spec levels) of every cell (c, j).
        let blv = cell_levels(&design.between, g);
        let wlv = cell_levels(&design.within, w);
        let levels_of = |c: usize, j: usize, slot: Slot| match slot {
            Slot::Between(i) => blv[c][i],
            Slot::Within(i) => wlv[j][i],
        };
        let ns = spec.len();
        let spec_levels: Vec<usize> = slots[..ns].iter().map(|s| s.1).collect();
        let by_levels: Vec<usize> = slots[ns..].iter().map(|s| s.1).collect();
        let n_spec: usize = spec_levels.iter().product();
        let n_by: usize = by_levels.iter().product();
        let k = n_spec * n_by;
        let mut index = vec![0usize; g * w];
        let mut size = vec![0usize; k];
        for c in 0..g {
            for j in 0..w {
                let lv: Vec<usize> = slots.iter().map(|s| levels_of(c, j, s.0)).collect();
                let e = combination(&lv[ns..], &by_levels) * n_spec + combination(&lv[..ns], &spec_levels);
                index[c * w + j] = e;
                size[e] += 1;
            }
        }
        // θ_e = Σ L M̂.
        let mut theta = vec![0.0; k];
        for (cj, &e) in index.iter().enumerate() {
            theta[e] += means[cj] / size[e] as f64;
        }
        Ok(Grid { w, g, k, nu, sc, counts, theta, cov, index, size, spec_levels, by_levels, n_spec })
    }

    /// The covariance of the means (scaled units², k × k) when the w responses of a
    /// subject have covariance `cov` (scaled, w × w): A_e = L_e Σ row by row of cells;
    /// V_ab = Σ_c (1/n_c) Σ_j A_a[c, j] L_b[c, j].
    pub(super) fn vcov(&self, cov: &[f64]) -> Vec<f64> {
        let (w, k) = (self.w, self.k);
        let (index, size) = (&self.index, &self.size);
        let mut vcov = vec![0.0; k * k];
        for c in 0..self.g {
            // a_rows[e][j'] = Σ_j L_e[c, j] Σ[j, j'] for the means e present in row c.
            let mut a_rows = vec![0.0; k * w];
            for j in 0..w {
                let e = index[c * w + j];
                let l = 1.0 / size[e] as f64;
                for jj in 0..w {
                    a_rows[e * w + jj] += l * cov[j * w + jj];
                }
            }
            let inv_n = 1.0 / self.counts[c] as f64;
            for jj in 0..w {
                let b = index[c * w + jj];
                let lb = 1.0 / size[b] as f64;
                for a in 0..k {
                    vcov[a * k + b] += inv_n * a_rows[a * w + jj] * lb;
                }
            }
        }
        vcov
    }

    /// The means with their covariance `vcov` (scaled units²), each mean's df and
    /// t quantile from `df_t(e)`, in the data's units.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn finish(
        &self,
        values: &[f64],
        spec: &[&str],
        by: &[&str],
        conf_level: f64,
        vcov: Vec<f64>,
        df_t: impl Fn(usize) -> (f64, f64),
        what: &str,
    ) -> StatsResult<MarginalMeans> {
        let k = self.k;
        let inv = 1.0 / self.sc;
        let mut out = Vec::with_capacity(k);
        for (e, th) in self.theta.iter().enumerate() {
            let se = vcov[e * k + e].sqrt() * inv;
            let emmean = th * inv + values[0];
            let (sl, bl) = (decode(e % self.n_spec, &self.spec_levels), decode(e / self.n_spec, &self.by_levels));
            let (df, tq) = df_t(e);
            out.push(MarginalMean {
                levels: sl,
                by_levels: bl,
                emmean,
                se,
                df,
                lower: emmean - tq * se,
                upper: emmean + tq * se,
            });
        }
        let vcov = vcov.iter().map(|v| v * inv * inv).collect::<Vec<f64>>();
        if vcov.iter().any(|v| !v.is_finite()) || out.iter().any(|m| !m.emmean.is_finite()) {
            return Err(StatsError::TooLarge { what: format!("{what} covariance of the means") });
        }
        Ok(MarginalMeans {
            spec: spec.iter().map(|s| s.to_string()).collect(),
            by: by.iter().map(|s| s.to_string()).collect(),
            conf_level,
            means: out,
            vcov,
            df: self.nu,
        })
    }
}

/// Level indices of combination `e` (first factor fastest).
pub(super) fn decode(mut e: usize, levels: &[usize]) -> Vec<usize> {
    levels
        .iter()
        .map(|&l| {
            let v = e % l;
            e /= l;
            v
        })
        .collect()
}

/// All pairwise differences of the means within each by group (emmeans'
/// `pairs(emm, adjust = ...)` and `confint()` of it): for means i < j of a group of k
/// means, estimate θ_i − θ_j, se = √(V_ii + V_jj − 2V_ij), t = estimate/se on the means'
/// df, two-sided p adjusted over the m = k(k−1)/2 pairs of the group (see [`EmmAdjust`]:
/// Tukey uses the studentized range of k means, Tukey 1953; Holm 1979; Bonferroni), and
/// confidence limits at the means' confidence level.
///
/// # Errors
/// [`StatsError::TooFewGroups`] when a by group has fewer than 2 means;
/// [`StatsError::ZeroVariance`] when a difference has zero standard error.
pub fn pairwise_contrasts(mm: &MarginalMeans, adjust: EmmAdjust) -> StatsResult<EmmContrasts> {
    let k = mm.means.len();
    contrasts_with(mm, adjust, &|a, b| Ok((mm.vcov[a * k + a] + mm.vcov[b * k + b] - 2.0 * mm.vcov[a * k + b], mm.df)))
}

/// [`pairwise_contrasts`] with the variance and df of the difference of means `a` and
/// `b` given by `var_df` (the univariate model gives each its own Satterthwaite df).
pub(super) fn contrasts_with(
    mm: &MarginalMeans,
    adjust: EmmAdjust,
    var_df: &dyn Fn(usize, usize) -> StatsResult<(f64, f64)>,
) -> StatsResult<EmmContrasts> {
    const WHAT: &str = "pairwise_contrasts";
    let k = mm.means.len();
    // The means come by group: the first group is the run sharing the first mean's by levels.
    let per = mm.means.iter().take_while(|m| m.by_levels == mm.means[0].by_levels).count();
    let n_by = k / per.max(1);
    if per < 2 {
        return Err(StatsError::TooFewGroups { what: WHAT.to_string(), needed: 2, got: per });
    }
    let alpha = 1.0 - mm.conf_level;
    let pairs_per = per * (per - 1) / 2;
    let mut contrasts = Vec::with_capacity(n_by * pairs_per);
    // The half-width multiplier of the limits depends on the df only: remembered for the last df.
    let mut last: Option<(f64, f64)> = None;
    let mut half_of = |df: f64| -> StatsResult<f64> {
        if let Some((_, h)) = last.filter(|(d, _)| *d == df) {
            return Ok(h);
        }
        let h = match adjust {
            EmmAdjust::Tukey => qtukey(mm.conf_level, per, df)? / std::f64::consts::SQRT_2,
            EmmAdjust::Holm | EmmAdjust::Bonferroni => t_quantile(1.0 - alpha / (2.0 * pairs_per as f64), df)?,
            EmmAdjust::None => t_quantile(1.0 - alpha / 2.0, df)?,
        };
        last = Some((df, h));
        Ok(h)
    };
    for grp in 0..n_by {
        let base = grp * per;
        let mut raw = Vec::with_capacity(pairs_per);
        for i in 0..per {
            for j in (i + 1)..per {
                let (a, b) = (base + i, base + j);
                let est = mm.means[a].emmean - mm.means[b].emmean;
                let (var, df) = var_df(a, b)?;
                if var.is_nan() || var <= 0.0 {
                    return Err(StatsError::ZeroVariance { what: format!("{WHAT} (difference of means {a} and {b})") });
                }
                let se = var.sqrt();
                let t = est / se;
                raw.push((a, b, est, se, t, df, 2.0 * t_sf(t.abs(), df)?));
            }
        }
        let ps: Vec<f64> = raw.iter().map(|r| r.6).collect();
        let adjusted: Vec<f64> = match adjust {
            EmmAdjust::Tukey => raw
                .iter()
                .map(|r| ptukey_sf(r.4.abs() * std::f64::consts::SQRT_2, per, r.5))
                .collect::<StatsResult<_>>()?,
            EmmAdjust::Holm => p_adjust(&ps, PAdjust::Holm),
            EmmAdjust::Bonferroni => p_adjust(&ps, PAdjust::Bonferroni),
            EmmAdjust::None => ps,
        };
        for (r, p) in raw.iter().zip(adjusted) {
            let (a, b, est, se, t, df, _) = *r;
            let half = half_of(df)?;
            contrasts.push(EmmContrast {
                a: mm.means[a].levels.clone(),
                b: mm.means[b].levels.clone(),
                by_levels: mm.means[a].by_levels.clone(),
                estimate: est,
                se,
                df,
                t,
                p,
                lower: est - half * se,
                upper: est + half * se,
            });
        }
    }
    Ok(EmmContrasts { adjust, conf_level: mm.conf_level, contrasts })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_between_factor_gives_group_means_and_pooled_se() {
        let d = Design::new(vec![], vec![Factor::new("g", 2)]);
        let y = [1.0, 2.0, 3.0, 5.0, 7.0];
        let mm = marginal_means(&d, &y, &[0, 0, 0, 1, 1], &["g"], &[], 0.95).unwrap();
        // MSE = (2 + 2) / 3.
        let mse = 4.0 / 3.0;
        assert!((mm.means[0].emmean - 2.0).abs() < 1e-14 && (mm.means[1].emmean - 6.0).abs() < 1e-14);
        assert!((mm.means[0].se - (mse / 3.0_f64).sqrt()).abs() < 1e-14);
        assert!((mm.vcov[1]).abs() < 1e-15);
        let c = pairwise_contrasts(&mm, EmmAdjust::None).unwrap();
        assert!((c.contrasts[0].estimate + 4.0).abs() < 1e-14);
        assert!((c.contrasts[0].se - (mse * (1.0 / 3.0 + 0.5)).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn errors() {
        let d = Design::new(vec![Factor::new("t", 2)], vec![]);
        let y = [1.0, 2.0, 3.0, 5.0, 2.0, 2.5];
        assert!(marginal_means(&d, &y, &[0, 0, 0], &["t"], &[], 0.95).is_ok());
        assert!(marginal_means(&d, &y, &[0, 0, 0], &["x"], &[], 0.95).is_err());
        assert!(marginal_means(&d, &y, &[0, 0, 0], &[], &[], 0.95).is_err());
        assert!(marginal_means(&d, &y, &[0, 0, 0], &["t"], &["t"], 0.95).is_err());
        assert!(marginal_means(&d, &y, &[0, 0, 0], &["t"], &[], 1.0).is_err());
    }
}
