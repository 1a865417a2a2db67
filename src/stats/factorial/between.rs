//! Between-subjects factorial ANOVA with type II or type III sums of squares
//! (unequal cell sizes allowed), partial η² and ω², and Levene's test of equal
//! variances over the cells.

use super::cells::{group_means, residual_sscp};
use super::design::{effect_name, group_counts, term_blocks, term_df, terms, unscaled_ss, Design, Factor, Term};
use super::linalg::householder_qty;
use crate::stats::anova::{one_way_anova, shifted_mean, ss_is_negligible};
use crate::stats::descriptive::quantile_type7_unchecked;
use crate::stats::distributions::f_sf;
use crate::stats::{check_finite, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// Which sums of squares [`between_anova`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SsType {
    /// Type II: each term adjusted for every term that does not contain it (car's
    /// `Anova` default; respects marginality).
    #[serde(rename = "II")]
    Two,
    /// Type III: each term adjusted for every other term, with sum-to-zero contrasts
    /// (afex's default; SPSS's).
    #[serde(rename = "III")]
    Three,
}

/// One effect of [`between_anova`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BetweenEffect {
    /// Name: the factor names joined by `:`.
    pub effect: String,
    /// Sum of squares of the effect (of the requested type).
    pub ss: f64,
    /// Numerator df, Π (levels − 1) over the effect's factors.
    pub df1: f64,
    /// Denominator df, N − g.
    pub df2: f64,
    /// MS_error = SS_error / (N − g).
    pub mse: f64,
    /// F = (ss / df1) / mse.
    #[serde(rename = "F")]
    pub f: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
    /// Partial η² = ss / (ss + SS_error).
    pub partial_eta_sq: f64,
    /// Partial ω² = (ss − df1·MSE) / (ss + (N − df1)·MSE) (negative when F < 1; reported
    /// as computed).
    pub partial_omega_sq: f64,
}

/// Result of [`between_anova`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BetweenAnova {
    /// Type of the sums of squares.
    pub ss_type: SsType,
    /// Every effect in R's order (main effects, two-way interactions, ...).
    pub effects: Vec<BetweenEffect>,
    /// Residual (within-cell) sum of squares.
    pub ss_error: f64,
    /// Residual df, N − g.
    pub df_error: f64,
    /// Number of observations N.
    pub n: usize,
    /// Number of cells g.
    pub groups: usize,
}

impl BetweenAnova {
    /// The effect named `name` (`A:B`), if the design has it.
    pub fn effect(&self, name: &str) -> Option<&BetweenEffect> {
        self.effects.iter().find(|e| e.effect == name)
    }
}

/// Cell means (of x·sc − c, refined by a second pass) and the within-cell sum of
/// squares of the scaled values, with the shift c = first value.
fn cell_means(values: &[f64], groups: &[usize], counts: &[usize], sc: f64) -> (Vec<f64>, f64) {
    let c = values[0] * sc;
    let z: Vec<f64> = values.iter().map(|x| x * sc - c).collect();
    let means = group_means(&z, 1, groups, counts);
    let ss = residual_sscp(&z, 1, groups, &means)[0];
    (means, ss)
}

/// Checks one value per subject (`values` and `groups` of equal length, finite values,
/// valid and non-empty cells, N > g) and returns the cell sizes.
fn check_one_per_subject(values: &[f64], groups: &[usize], g: usize, what: &str) -> StatsResult<Vec<usize>> {
    if values.len() != groups.len() {
        return Err(StatsError::LengthMismatch {
            what: format!("{what} values vs groups"),
            a: values.len(),
            b: groups.len(),
        });
    }
    check_finite(values, what)?;
    group_counts(groups, g, what)
}

/// Factorial between-subjects ANOVA over the cells of `factors` (a full factorial;
/// `groups[i]` the cell of observation `values[i]`, last factor fastest as in
/// [`Design`]), with unequal cell sizes.
///
/// Method: the full model's fitted values are the cell means ȳ_c, so every sum of
/// squares is one of the weighted cell-level regression of √n_c ȳ_c on √n_c X, where X
/// holds one block of columns per term (Kronecker products of contrasts for the term's
/// factors and ones for the others; the same column spaces as R's `contr.sum` coding).
/// SS(B | M₀) is the squared norm of the B block of Qᵀ√n ȳ after a Householder QR of
/// [X_{M₀} | X_B] (no difference of residual sums of squares is ever formed), with M₀
/// every other term (type III) or every term that does not contain B (type II, car's
/// default, Fox & Weisberg 2019 §5.3; Langsrud 2003). SS_error = Σ (y − ȳ_c)², N − g df;
/// F = (SS/df1)/MSE. Type III equals `car::Anova(lm(y ~ A*B, contrasts = contr.sum),
/// type = 3)` and `afex::aov_ez`; type II equals `car::Anova(..., type = 2)`; with equal
/// cell sizes both equal the sequential (type I) sums of squares.
///
/// Effect sizes: partial η² = SS/(SS + SS_error); partial ω² =
/// (SS − df1·MSE)/(SS + (N − df1)·MSE) (Olejnik & Algina 2003, Table 2;
/// `effectsize::omega_squared(partial = TRUE)`).
///
/// # Errors
/// As [`super::mixed_anova`] (bad design, lengths, group indices, empty cells, N ≤ g,
/// non-finite values, zero residual variance, sums of squares beyond the largest double).
pub fn between_anova(
    factors: &[Factor],
    values: &[f64],
    groups: &[usize],
    ss_type: SsType,
) -> StatsResult<BetweenAnova> {
    const WHAT: &str = "between_anova";
    let design = Design::new(Vec::new(), factors.to_vec());
    let (_, g) = design.check(WHAT)?;
    let counts = check_one_per_subject(values, groups, g, WHAT)?;
    let n = values.len();
    let sc = unit_scale(values);
    let scale = values.iter().fold(0.0_f64, |a, x| a.max((x * sc).abs()));
    let (means, ss_error) = cell_means(values, groups, &counts, sc);
    if ss_is_negligible(ss_error, n, scale) {
        return Err(StatsError::ZeroVariance { what: format!("{WHAT} (residual sum of squares)") });
    }
    let df_error = (n - g) as f64;
    let inv = 1.0 / sc;
    let unscale = |ss: f64, what: &str| unscaled_ss(ss, inv, WHAT, what);
    let all = terms(factors.len());
    let blocks = term_blocks(factors);
    let root: Vec<f64> = counts.iter().map(|&c| (c as f64).sqrt()).collect();
    let mse = ss_error / df_error;
    let mut effects = Vec::with_capacity(all.len() - 1);
    for (bi, b) in all.iter().enumerate().skip(1) {
        let contains = |t: &Term| b.iter().all(|f| t.contains(f));
        let mut model: Vec<usize> =
            (0..all.len()).filter(|&t| t != bi && (ss_type == SsType::Three || !contains(&all[t]))).collect();
        model.push(bi);
        let cols: usize = model.iter().map(|&t| blocks[t].0).sum();
        let mut x = vec![0.0; g * cols];
        let mut col = 0;
        for &t in &model {
            let (d, k) = &blocks[t];
            for a in 0..*d {
                for c in 0..g {
                    x[c * cols + col] = k[a * g + c] * root[c];
                }
                col += 1;
            }
        }
        let mut y: Vec<f64> = means.iter().zip(&root).map(|(m, r)| m * r).collect();
        householder_qty(&mut x, g, cols, &mut y, WHAT)?;
        let d = blocks[bi].0;
        let ss: f64 = y[cols - d..cols].iter().map(|v| v * v).sum();
        let df1 = term_df(factors, b) as f64;
        let f = (ss / df1) / mse;
        effects.push(BetweenEffect {
            effect: effect_name(&design, b, &[]),
            ss: unscale(ss, "sum of squares")?,
            df1,
            df2: df_error,
            mse: unscale(mse, "mean square")?,
            f,
            p: f_sf(f, df1, df_error)?,
            partial_eta_sq: ss / (ss + ss_error),
            partial_omega_sq: (ss - df1 * mse) / (ss + (n as f64 - df1) * mse),
        });
    }
    Ok(BetweenAnova { ss_type, effects, ss_error: unscale(ss_error, "error sum of squares")?, df_error, n, groups: g })
}

/// The centre of each cell that [`levene_test`] measures deviations from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LeveneCenter {
    /// Cell means (Levene 1960).
    Mean,
    /// Cell medians (Brown & Forsythe 1974; car's default).
    Median,
}

/// Result of [`levene_test`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Levene {
    /// The centre the deviations are taken from.
    pub center: LeveneCenter,
    /// F of the one-way ANOVA of |y − centre of its cell| over the cells.
    #[serde(rename = "F")]
    pub f: f64,
    /// g − 1.
    pub df1: f64,
    /// N − g.
    pub df2: f64,
    /// P(F(df1, df2) > F).
    pub p: f64,
}

/// Levene's test of equal variances over the `cells` cells of a between-subjects
/// design: the one-way ANOVA ([`one_way_anova`]) of z_i = |y_i − m_c(i)| with m_c the
/// mean or the median (type 7 quantile 0.5) of cell c. Same as
/// `car::leveneTest(y ~ A * B, center = mean)` / `center = median`.
///
/// # Errors
/// [`StatsError::LengthMismatch`], [`StatsError::NonFinite`], [`StatsError::InvalidArgument`]
/// for a cell index ≥ `cells`, [`StatsError::TooFewObservations`] for an empty cell or
/// N ≤ cells, [`StatsError::TooFewGroups`] for fewer than 2 cells, and
/// [`StatsError::ZeroVariance`] when the deviations do not vary within cells.
pub fn levene_test(values: &[f64], groups: &[usize], cells: usize, center: LeveneCenter) -> StatsResult<Levene> {
    const WHAT: &str = "levene_test";
    if cells < 2 {
        return Err(StatsError::TooFewGroups { what: WHAT.to_string(), needed: 2, got: cells });
    }
    let counts = check_one_per_subject(values, groups, cells, WHAT)?;
    let mut by_cell: Vec<Vec<f64>> = counts.iter().map(|&c| Vec::with_capacity(c)).collect();
    for (&x, &c) in values.iter().zip(groups) {
        by_cell[c].push(x);
    }
    let deviations: Vec<Vec<f64>> = by_cell
        .into_iter()
        .map(|mut ys| match center {
            LeveneCenter::Mean => {
                let m = shifted_mean(&ys, ys[0]);
                ys.iter().map(|y| ((y - ys[0]) - m).abs()).collect()
            }
            LeveneCenter::Median => {
                ys.sort_by(f64::total_cmp);
                let med = quantile_type7_unchecked(&ys, 0.5);
                ys.iter().map(|y| (y - med).abs()).collect()
            }
        })
        .collect();
    let slices: Vec<&[f64]> = deviations.iter().map(Vec::as_slice).collect();
    let a = one_way_anova(&slices)?;
    Ok(Levene { center, f: a.f, df1: a.df1, df2: a.df2, p: a.p })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balanced_two_way_types_agree() {
        // 2 × 2, two observations per cell.
        let f = [Factor::new("a", 2), Factor::new("b", 2)];
        let y = [1.0, 2.0, 4.0, 6.0, 3.0, 3.5, 9.0, 7.0];
        let g = [0, 0, 1, 1, 2, 2, 3, 3];
        let t2 = between_anova(&f, &y, &g, SsType::Two).unwrap();
        let t3 = between_anova(&f, &y, &g, SsType::Three).unwrap();
        for (a, b) in t2.effects.iter().zip(&t3.effects) {
            assert!((a.ss - b.ss).abs() < 1e-12 * a.ss.max(1.0), "{a:?} {b:?}");
        }
        // By hand: cell means 1.5, 5, 3.25, 8; SS_a = 4 Σ (ā − ȳ)² over the two levels of a.
        let grand = y.iter().sum::<f64>() / 8.0;
        let a_means = [(1.5 + 5.0) / 2.0, (3.25 + 8.0) / 2.0];
        let ss_a: f64 = a_means.iter().map(|m| 4.0 * (m - grand) * (m - grand)).sum();
        assert!((t3.effect("a").unwrap().ss - ss_a).abs() < 1e-12);
        assert!((t3.ss_error - (0.5 + 2.0 + 0.125 + 2.0)).abs() < 1e-12);
    }

    #[test]
    fn errors() {
        let f = [Factor::new("a", 2)];
        assert!(matches!(
            between_anova(&f, &[1.0, 2.0], &[0, 1], SsType::Two),
            Err(StatsError::TooFewObservations { .. })
        ));
        assert!(matches!(
            between_anova(&f, &[1.0, 2.0, 3.0], &[0, 1], SsType::Two),
            Err(StatsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            between_anova(&f, &[1.0, 1.0, 2.0], &[0, 0, 1], SsType::Two),
            Err(StatsError::ZeroVariance { .. })
        ));
        assert!(matches!(
            levene_test(&[1.0, 2.0, 3.0], &[0, 0, 0], 1, LeveneCenter::Mean),
            Err(StatsError::TooFewGroups { .. })
        ));
        assert!(matches!(
            levene_test(&[1.0, 2.0, 3.0], &[0, 0, 2], 2, LeveneCenter::Mean),
            Err(StatsError::InvalidArgument(_))
        ));
    }
}
