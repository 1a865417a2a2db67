//! Analysis of covariance: a between-subjects factorial ANOVA with one or more
//! numeric covariates entered additively (no factor × covariate terms), with
//! type II or type III sums of squares, and the estimated marginal means of
//! the factors adjusted to the covariates' means with their covariance (for
//! [`super::pairwise_contrasts`]).
//!
//! Model, for subject i in cell c(i) with covariates xᵢ (q of them):
//!
//! ```text
//! yᵢ = μ_c(i) + βᵀ(xᵢ − x̄) + εᵢ,   εᵢ ~ N(0, σ²)
//! ```
//!
//! With the within-cell sums of squares and cross-products W_xx, W_xy, W_yy
//! (around the cell means ȳ_c, x̄_c): β̂ = W_xx⁻¹ W_xy (the pooled
//! within-cell slopes), SS_error = Σ (yᵢ − ȳ_c − β̂ᵀ(xᵢ − x̄_c))² on
//! N − g − q df, σ̂² = SS_error / (N − g − q). The adjusted cell means are
//! μ̂_c = ȳ_c − β̂ᵀ(x̄_c − x̄), with Cov(μ̂_c, μ̂_d) = σ̂² (δ_cd / n_c +
//! (x̄_c − x̄)ᵀ W_xx⁻¹ (x̄_d − x̄)) (Searle 1987, *Linear Models for
//! Unbalanced Data*, §6; Maxwell, Delaney & Kelley 2018, ch. 9). An
//! estimated marginal mean is the equally weighted average of the adjusted
//! means of its cells, as `emmeans` computes it on `lm(y ~ x + A * B)` with
//! the covariates at their means (its default reference grid).
//!
//! Sums of squares: SS(B | M₀) from a Householder QR of the subject-level
//! model matrix [X_{M₀} | X_B] (as [`super::between_anova`], with the
//! covariate columns xᵢ − x̄ beside the factor blocks): type III takes for M₀
//! every other term and the covariates; type II every term that does not
//! contain B and the covariates; a covariate is adjusted for every factor
//! term and the other covariates in both (its type II and III sums agree,
//! as no term contains it). F = (SS/df1)/σ̂², partial η² = SS/(SS + SS_error).
//! Type III equals `car::Anova(lm(y ~ x + A * B, contrasts = contr.sum),
//! type = 3)` and `afex::aov_ez(…, covariate = "x", factorize = FALSE)`;
//! type II `car::Anova(…, type = 2)`.

use super::cells::{group_means, residual_sscp};
use super::design::{effect_name, group_counts, term_blocks, term_df, terms, unscaled_ss, Design, Factor, Term};
use super::emmeans::{combination, decode, MarginalMean, MarginalMeans};
use super::linalg::{cholesky, forward_solve, householder_qty};
use super::SsType;
use crate::stats::distributions::{f_sf, t_quantile};
use crate::stats::{check_finite, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// One effect of [`ancova`]: a factor term or a covariate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AncovaEffect {
    /// The factor names joined by `:`, or the covariate's name.
    pub effect: String,
    /// Whether the effect is a covariate.
    pub covariate: bool,
    /// Sum of squares (of the requested type).
    pub ss: f64,
    /// Numerator df: Π (levels − 1), 1 for a covariate.
    pub df1: f64,
    /// Denominator df, N − g − q.
    pub df2: f64,
    /// F = (ss / df1) / σ̂².
    #[serde(rename = "F")]
    pub f: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
    /// ss / (ss + SS_error).
    pub partial_eta_sq: f64,
}

/// Result of [`ancova`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ancova {
    /// Type of the sums of squares.
    pub ss_type: SsType,
    /// The effects in afex's order: the factors' main effects, the covariates,
    /// then the interactions.
    pub effects: Vec<AncovaEffect>,
    /// Residual sum of squares.
    pub ss_error: f64,
    /// Residual df N − g − q.
    pub df_error: f64,
    /// σ̂² = SS_error / df_error.
    pub mse: f64,
    /// The names of the covariates.
    pub covariates: Vec<String>,
    /// Their means x̄ (the point the means are adjusted to).
    pub covariate_means: Vec<f64>,
    /// The pooled within-cell slopes β̂.
    pub slopes: Vec<f64>,
    /// The factors.
    pub factors: Vec<Factor>,
    /// The adjusted mean of each cell (last factor fastest).
    pub adjusted_means: Vec<f64>,
    /// Their covariance, g × g row-major.
    pub cell_vcov: Vec<f64>,
    /// Subjects N.
    pub n: usize,
}

/// The ANCOVA of `values` (one per subject, `groups[i]` its cell of `factors`,
/// last factor fastest) with the `covariates` (name, one value per subject);
/// see the module documentation.
///
/// # Errors
/// [`StatsError::InvalidArgument`] without a covariate, for a covariate of the
/// wrong length, a name used twice, or a covariate in the span of the factors
/// (e.g. constant within every cell: the model matrix is rank deficient);
/// the errors of [`super::between_anova`] for the design, the groups and the
/// values; [`StatsError::TooFewObservations`] when N ≤ g + q (no error df);
/// [`StatsError::ZeroVariance`] when the model fits exactly.
pub fn ancova(
    factors: &[Factor],
    values: &[f64],
    groups: &[usize],
    covariates: &[(&str, &[f64])],
    ss_type: SsType,
) -> StatsResult<Ancova> {
    const WHAT: &str = "ancova";
    let design = Design::new(Vec::new(), factors.to_vec());
    let (_, g) = design.check(WHAT)?;
    let n = values.len();
    let q = covariates.len();
    if q == 0 {
        return Err(StatsError::InvalidArgument(format!("{WHAT}: no covariate")));
    }
    if groups.len() != n {
        return Err(StatsError::LengthMismatch { what: format!("{WHAT} values vs groups"), a: n, b: groups.len() });
    }
    check_finite(values, WHAT)?;
    for (i, (name, x)) in covariates.iter().enumerate() {
        if x.len() != n {
            return Err(StatsError::LengthMismatch { what: format!("{WHAT} covariate {name}"), a: x.len(), b: n });
        }
        check_finite(x, &format!("{WHAT} covariate {name}"))?;
        if covariates[..i].iter().any(|(other, _)| other == name) || factors.iter().any(|f| f.name == *name) {
            return Err(StatsError::InvalidArgument(format!("{WHAT}: the name {name} is used twice")));
        }
    }
    let counts = group_counts(groups, g, WHAT)?;
    if n <= g + q {
        return Err(StatsError::TooFewObservations {
            what: format!("{WHAT} subjects (error df N − {g} cells − {q} covariates)"),
            needed: g + q + 1,
            got: n,
        });
    }

    // Columns (y, x₁ … x_q), each centred at its mean and scaled by a power of two.
    let m = 1 + q;
    let columns: Vec<&[f64]> = std::iter::once(values).chain(covariates.iter().map(|(_, x)| *x)).collect();
    let centre: Vec<f64> = columns.iter().map(|c| c.iter().sum::<f64>() / n as f64).collect();
    let scale: Vec<f64> =
        columns.iter().zip(&centre).map(|(c, mu)| unit_scale(&c.iter().map(|x| x - mu).collect::<Vec<_>>())).collect();
    let mut z = vec![0.0; n * m];
    for (a, c) in columns.iter().enumerate() {
        for i in 0..n {
            z[i * m + a] = (c[i] - centre[a]) * scale[a];
        }
    }
    if z.iter().any(|v| !v.is_finite()) {
        return Err(StatsError::TooLarge { what: format!("{WHAT}: centred values") });
    }
    let means = group_means(&z, m, groups, &counts);
    let w = residual_sscp(&z, m, groups, &means);
    // W_xx (q × q) and W_xy.
    let wxx: Vec<f64> = (0..q * q).map(|k| w[(1 + k / q) * m + 1 + k % q]).collect();
    let wxy: Vec<f64> = (0..q).map(|a| w[(1 + a) * m]).collect();
    let l = cholesky(&wxx, q, &format!("{WHAT}: the within-cell covariance of the covariates (a covariate does not vary within the cells, or the covariates are collinear)"))?;
    // β̂ = W_xx⁻¹ W_xy (scaled units), through L Lᵀ.
    let mut beta = wxy.clone();
    forward_solve(&l, q, &mut beta);
    backward_solve(&l, q, &mut beta);
    // Residuals yᵢ − ȳ_c − β̂ᵀ(xᵢ − x̄_c).
    let ss_error_scaled: f64 = (0..n)
        .map(|i| {
            let c = groups[i];
            let r = (z[i * m] - means[c * m])
                - (0..q).map(|a| beta[a] * (z[i * m + 1 + a] - means[c * m + 1 + a])).sum::<f64>();
            r * r
        })
        .sum();
    let df_error = (n - g - q) as f64;
    let y_max = z.chunks_exact(m).fold(0.0_f64, |acc, row| acc.max(row[0].abs()));
    if crate::stats::anova::ss_is_negligible(ss_error_scaled, n, y_max) {
        return Err(StatsError::ZeroVariance { what: format!("{WHAT} (residual sum of squares)") });
    }
    let mse_scaled = ss_error_scaled / df_error;
    let inv_y = 1.0 / scale[0];
    let unscale = |ss: f64, what: &str| unscaled_ss(ss, inv_y, WHAT, what);

    // Sums of squares by QR of the subject-level model matrix.
    let all = terms(factors.len());
    let blocks = term_blocks(factors);
    enum Column {
        Term(usize),
        Covariate(usize),
    }
    let ss_of = |model: &[Column], last_df: usize| -> StatsResult<f64> {
        let width = |c: &Column| match c {
            Column::Term(t) => blocks[*t].0,
            Column::Covariate(_) => 1,
        };
        let cols: usize = model.iter().map(width).sum();
        let mut x = vec![0.0; n * cols];
        let mut col = 0;
        for c in model {
            match c {
                Column::Term(t) => {
                    let (d, k) = &blocks[*t];
                    for a in 0..*d {
                        for i in 0..n {
                            x[i * cols + col] = k[a * g + groups[i]];
                        }
                        col += 1;
                    }
                }
                Column::Covariate(a) => {
                    for i in 0..n {
                        x[i * cols + col] = z[i * m + 1 + a];
                    }
                    col += 1;
                }
            }
        }
        let mut y: Vec<f64> = (0..n).map(|i| z[i * m]).collect();
        householder_qty(&mut x, n, cols, &mut y, WHAT).map_err(|_| {
            StatsError::InvalidArgument(format!(
                "{WHAT}: the model matrix is rank deficient (a covariate is a function of the factors)"
            ))
        })?;
        Ok(y[cols - last_df..cols].iter().map(|v| v * v).sum())
    };
    let effect_row = |effect: String, covariate: bool, ss: f64, df1: f64| -> StatsResult<AncovaEffect> {
        let f = (ss / df1) / mse_scaled;
        Ok(AncovaEffect {
            effect,
            covariate,
            ss: unscale(ss, "sum of squares")?,
            df1,
            df2: df_error,
            f,
            p: f_sf(f, df1, df_error)?,
            partial_eta_sq: ss / (ss + ss_error_scaled),
        })
    };
    let factor_effect = |bi: usize, b: &Term| -> StatsResult<AncovaEffect> {
        let contains = |t: &Term| b.iter().all(|f| t.contains(f));
        let mut model: Vec<Column> = (0..all.len())
            .filter(|&t| t != bi && (ss_type == SsType::Three || !contains(&all[t])))
            .map(Column::Term)
            .collect();
        model.extend((0..q).map(Column::Covariate));
        model.push(Column::Term(bi));
        let ss = ss_of(&model, blocks[bi].0)?;
        effect_row(effect_name(&design, b, &[]), false, ss, term_df(factors, b) as f64)
    };
    let mut effects = Vec::with_capacity(all.len() - 1 + q);
    for (bi, b) in all.iter().enumerate().skip(1).filter(|(_, b)| b.len() == 1) {
        effects.push(factor_effect(bi, b)?);
    }
    for (a, (name, _)) in covariates.iter().enumerate() {
        let mut model: Vec<Column> = (0..all.len()).map(Column::Term).collect();
        model.extend((0..q).filter(|&o| o != a).map(Column::Covariate));
        model.push(Column::Covariate(a));
        let ss = ss_of(&model, 1)?;
        effects.push(effect_row(name.to_string(), true, ss, 1.0)?);
    }
    for (bi, b) in all.iter().enumerate().skip(1).filter(|(_, b)| b.len() > 1) {
        effects.push(factor_effect(bi, b)?);
    }

    // Adjusted cell means and their covariance, in the data's units.
    let slopes: Vec<f64> = (0..q).map(|a| beta[a] * scale[1 + a] / scale[0]).collect();
    let mut u = vec![0.0; g * q]; // L⁻¹ (x̄_c − x̄), scaled
    for c in 0..g {
        let mut v: Vec<f64> = (0..q).map(|a| means[c * m + 1 + a]).collect();
        forward_solve(&l, q, &mut v);
        u[c * q..(c + 1) * q].copy_from_slice(&v);
    }
    let adjusted_means: Vec<f64> = (0..g)
        .map(|c| {
            let adj = means[c * m] - (0..q).map(|a| beta[a] * means[c * m + 1 + a]).sum::<f64>();
            adj * inv_y + centre[0]
        })
        .collect();
    let mut cell_vcov = vec![0.0; g * g];
    for c in 0..g {
        for d in 0..g {
            let dot: f64 = (0..q).map(|a| u[c * q + a] * u[d * q + a]).sum();
            let diag = if c == d { 1.0 / counts[c] as f64 } else { 0.0 };
            cell_vcov[c * g + d] = mse_scaled * (diag + dot) * inv_y * inv_y;
        }
    }
    if adjusted_means.iter().chain(&cell_vcov).chain(&slopes).any(|v| !v.is_finite()) {
        return Err(StatsError::TooLarge { what: format!("{WHAT}: adjusted means") });
    }
    Ok(Ancova {
        ss_type,
        effects,
        ss_error: unscale(ss_error_scaled, "error sum of squares")?,
        df_error,
        mse: unscale(mse_scaled, "mean square")?,
        covariates: covariates.iter().map(|(name, _)| name.to_string()).collect(),
        covariate_means: centre[1..].to_vec(),
        slopes,
        factors: factors.to_vec(),
        adjusted_means,
        cell_vcov,
        n,
    })
}

/// Solves Lᵀ x = b in place (L lower triangular d × d).
fn backward_solve(l: &[f64], d: usize, b: &mut [f64]) {
    for i in (0..d).rev() {
        let mut v = b[i];
        for k in (i + 1)..d {
            v -= l[k * d + i] * b[k];
        }
        b[i] = v / l[i * d + i];
    }
}

/// The estimated marginal means of the `spec` factors within each
/// combination of the `by` factors, adjusted to the covariates' means (the
/// equally weighted average of the adjusted cell means), with their
/// covariance and `conf_level` intervals on N − g − q df, in the layout of
/// [`super::marginal_means`] (for [`super::pairwise_contrasts`]).
///
/// # Errors
/// [`StatsError::InvalidArgument`] for an empty `spec`, a name that is not a
/// factor or is named twice, or `conf_level` outside (0, 1).
pub fn ancova_means(a: &Ancova, spec: &[&str], by: &[&str], conf_level: f64) -> StatsResult<MarginalMeans> {
    const WHAT: &str = "ancova_means";
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("{WHAT}: conf_level must be in (0, 1), got {conf_level}")));
    }
    if spec.is_empty() {
        return Err(StatsError::InvalidArgument(format!("{WHAT}: no factor to compute means of")));
    }
    let names: Vec<&str> = spec.iter().chain(by).copied().collect();
    let mut slots = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(StatsError::InvalidArgument(format!("{WHAT}: factor `{name}` named twice")));
        }
        let f = a
            .factors
            .iter()
            .position(|f| f.name == *name)
            .ok_or_else(|| StatsError::InvalidArgument(format!("{WHAT}: the design has no factor `{name}`")))?;
        slots.push(f);
    }
    let g = a.adjusted_means.len();
    let cells = super::emmeans::cell_levels(&a.factors, g);
    let ns = spec.len();
    let levels_of = |s: &[usize]| -> Vec<usize> { s.iter().map(|&f| a.factors[f].levels).collect() };
    let (spec_levels, by_levels) = (levels_of(&slots[..ns]), levels_of(&slots[ns..]));
    let n_spec: usize = spec_levels.iter().product();
    let k = n_spec * by_levels.iter().product::<usize>();
    let index: Vec<usize> = cells
        .iter()
        .map(|lv| {
            let pick = |s: &[usize]| -> Vec<usize> { s.iter().map(|&f| lv[f]).collect() };
            combination(&pick(&slots[ns..]), &by_levels) * n_spec + combination(&pick(&slots[..ns]), &spec_levels)
        })
        .collect();
    let mut size = vec![0usize; k];
    for &e in &index {
        size[e] += 1;
    }
    let mut theta = vec![0.0; k];
    for (c, &e) in index.iter().enumerate() {
        theta[e] += a.adjusted_means[c] / size[e] as f64;
    }
    let mut vcov = vec![0.0; k * k];
    for c in 0..g {
        for d in 0..g {
            let (ea, eb) = (index[c], index[d]);
            vcov[ea * k + eb] += a.cell_vcov[c * g + d] / (size[ea] * size[eb]) as f64;
        }
    }
    let tq = t_quantile(0.5 + conf_level / 2.0, a.df_error)?;
    let means = theta
        .iter()
        .enumerate()
        .map(|(e, &emmean)| {
            let se = vcov[e * k + e].sqrt();
            MarginalMean {
                levels: decode(e % n_spec, &spec_levels),
                by_levels: decode(e / n_spec, &by_levels),
                emmean,
                se,
                df: a.df_error,
                lower: emmean - tq * se,
                upper: emmean + tq * se,
            }
        })
        .collect();
    Ok(MarginalMeans {
        spec: spec.iter().map(|s| s.to_string()).collect(),
        by: by.iter().map(|s| s.to_string()).collect(),
        conf_level,
        means,
        vcov,
        df: a.df_error,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_factor_one_covariate_by_hand() {
        // Two groups, y = x + group effect, plus noise that is not a function of x.
        let x = [1.0, 2.0, 3.0, 4.0, 2.0, 3.0, 4.0, 6.0];
        let y = [2.0, 2.5, 4.5, 5.0, 5.0, 5.5, 7.5, 8.0];
        let groups = [0, 0, 0, 0, 1, 1, 1, 1];
        let f = [Factor::new("g", 2)];
        let a = ancova(&f, &y, &groups, &[("x", &x)], SsType::Three).unwrap();
        // Pooled within slope: W_xy / W_xx = (5.5 + 7) / (5 + 8.75).
        let beta = (5.5 + 7.0) / (5.0 + 8.75);
        assert!((a.slopes[0] - beta).abs() < 1e-14);
        // Adjusted means ȳ_c − β(x̄_c − x̄), x̄ = 3.125.
        assert!((a.adjusted_means[0] - (3.5 - beta * (2.5 - 3.125))).abs() < 1e-13);
        assert!((a.adjusted_means[1] - (6.5 - beta * (3.75 - 3.125))).abs() < 1e-13);
        assert_eq!((a.effects[0].effect.as_str(), a.effects[1].effect.as_str()), ("g", "x"));
        assert_eq!(a.df_error, 5.0);
        let mm = ancova_means(&a, &["g"], &[], 0.95).unwrap();
        assert!((mm.means[1].emmean - a.adjusted_means[1]).abs() < 1e-15);
        assert!((mm.vcov[1] - a.cell_vcov[1]).abs() < 1e-15);
    }

    #[test]
    fn errors() {
        let f = [Factor::new("g", 2)];
        let y = [1.0, 2.0, 3.0, 5.0, 7.0, 8.0];
        let groups = [0, 0, 0, 1, 1, 1];
        assert!(ancova(&f, &y, &groups, &[], SsType::Three).is_err());
        // constant within each cell: collinear with the factor
        let c = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0];
        assert!(ancova(&f, &y, &groups, &[("c", &c)], SsType::Three).is_err());
        let short = [1.0, 2.0];
        assert!(ancova(&f, &y, &groups, &[("s", &short)], SsType::Three).is_err());
        let x = [0.5, 1.0, 3.0, 2.0, 2.5, 1.0];
        assert!(ancova(&f, &y, &groups, &[("g", &x)], SsType::Three).is_err(), "a covariate named as a factor");
        assert!(ancova(&f, &y[..3], &groups[..3], &[("x", &x[..3])], SsType::Three).is_err());
        let a = ancova(&f, &y, &groups, &[("x", &x)], SsType::Two).unwrap();
        assert!(ancova_means(&a, &["h"], &[], 0.95).is_err());
        assert!(ancova_means(&a, &["g"], &[], 1.5).is_err());
    }
}
