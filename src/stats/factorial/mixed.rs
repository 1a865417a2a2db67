//! The general within × between ANOVA (univariate approach, type III sums of
//! squares with sum-to-zero contrasts), as `afex::aov_ez` and `car::Anova` on a
//! multivariate linear model with `idata` / `idesign` compute it.

use super::design::{contrast_matrix, effect_name, group_counts, term_df, terms, Design, Factor, Term};
use super::linalg::{cholesky, inverse_quadratic_form};
use super::sphericity::sphericity;
use crate::stats::anova::ss_is_negligible;
use crate::stats::distributions::f_sf;
use crate::stats::{check_finite, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// One effect (main effect or interaction) of [`mixed_anova`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorialEffect {
    /// Name: the factor names joined by `:`, between factors first (`group:time`).
    pub effect: String,
    /// The between-subject factors of the effect, in design order.
    pub between: Vec<String>,
    /// The within-subject factors of the effect, in design order.
    pub within: Vec<String>,
    /// Type III sum of squares of the effect.
    pub ss: f64,
    /// Sum of squares of the effect's error term (its within stratum).
    pub ss_error: f64,
    /// Numerator df, Π (levels − 1) over the effect's factors.
    pub df1: f64,
    /// Denominator df, (N − g) · Π (levels − 1) over its within factors.
    pub df2: f64,
    /// MS_error = ss_error / df2 (afex's `MSE`).
    pub mse: f64,
    /// F = (ss / df1) / mse.
    #[serde(rename = "F")]
    pub f: f64,
    /// P(F(df1, df2) > F), uncorrected.
    pub p: f64,
    /// Partial η² = ss / (ss + ss_error).
    pub partial_eta_sq: f64,
    /// Generalised η² (Olejnik & Algina 2003, all factors manipulated, afex's `ges`
    /// with `observed = NULL`) = ss / (ss + Σ error SS of every stratum).
    pub generalized_eta_sq: f64,
    /// Greenhouse–Geisser ε of the effect's within stratum (1 when it has one df).
    pub eps_gg: f64,
    /// Huynh–Feldt ε of the stratum capped at 1, as car / afex use it for df and p
    /// (1 when the stratum has one df or ε_HF is unbounded); the uncapped value is in
    /// [`SphericityTest::eps_hf`].
    pub eps_hf_capped: f64,
    /// ε_GG · df1.
    pub df1_gg: f64,
    /// ε_GG · df2.
    pub df2_gg: f64,
    /// P(F(ε_GG·df1, ε_GG·df2) > F).
    pub p_gg: f64,
    /// ε_HF (capped) · df1.
    pub df1_hf: f64,
    /// ε_HF (capped) · df2.
    pub df2_hf: f64,
    /// P(F(ε_HF·df1, ε_HF·df2) > F).
    pub p_hf: f64,
}

/// Mauchly's test and the ε estimates of one within-subject effect with at least two
/// df (car's "Mauchly Tests for Sphericity" and "Greenhouse-Geisser and Huynh-Feldt
/// Corrections" tables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphericityTest {
    /// Name of the within effect (`time`, `time:cue`).
    pub effect: String,
    /// Number of contrasts p of the effect (its df).
    pub contrasts: usize,
    /// Mauchly's W = det(S) / (tr(S)/p)^p; 0 when S is singular (error df < p).
    pub mauchly_w: f64,
    /// p-value of Mauchly's test (R's χ² approximation); `None` when error df < p,
    /// where the test is undefined.
    pub mauchly_p: Option<f64>,
    /// Greenhouse–Geisser ε = tr(S)² / (p·tr(S²)).
    pub eps_gg: f64,
    /// Huynh–Feldt ε as car computes it, uncapped (it may exceed 1); `None` when the
    /// estimate is unbounded (its denominator is 0).
    pub eps_hf: Option<f64>,
    /// Lower-bound ε = 1/p.
    pub eps_lb: f64,
}

/// Result of [`mixed_anova`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MixedAnova {
    /// Every effect, in car's order: for each within term (none, then the within main
    /// effects, then their interactions), each between term (none, main effects,
    /// interactions); the intercept is not reported.
    pub effects: Vec<FactorialEffect>,
    /// Sphericity of every within effect with at least two df, in the same order.
    pub sphericity: Vec<SphericityTest>,
    /// Error sum of squares of each within stratum (the between-subject stratum
    /// first, named `(between)`), in the order of the within terms.
    pub strata: Vec<Stratum>,
    /// Number of subjects N.
    pub n: usize,
    /// Number of between-subject cells (groups) g.
    pub groups: usize,
    /// Between-subject error df, N − g.
    pub error_df: usize,
}

/// The error term of one within term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stratum {
    /// Name of the within term (`(between)` for the subject means).
    pub effect: String,
    /// Error sum of squares.
    pub ss_error: f64,
    /// Error df, (N − g) · Π (levels − 1) over the term's within factors.
    pub df: f64,
}

impl MixedAnova {
    /// The effect named `name` (`group:time`), if the design has it.
    pub fn effect(&self, name: &str) -> Option<&FactorialEffect> {
        self.effects.iter().find(|e| e.effect == name)
    }
}

/// The type III hypothesis of a between term over the g cell means: its contrast
/// matrix K (d × g) and the Cholesky factor of K D Kᵀ, D = diag(1/n_c).
struct Hypothesis {
    d: usize,
    k: Vec<f64>,
    chol: Vec<f64>,
}

impl Hypothesis {
    fn new(between: &[Factor], term: &[usize], counts: &[usize]) -> StatsResult<Hypothesis> {
        let (d, g, k) = contrast_matrix(between, term);
        let mut m = vec![0.0; d * d];
        for i in 0..d {
            for j in 0..=i {
                let v: f64 = (0..g).map(|c| k[i * g + c] * k[j * g + c] / counts[c] as f64).sum();
                m[i * d + j] = v;
                m[j * d + i] = v;
            }
        }
        let chol = cholesky(&m, d, "mixed_anova hypothesis")?;
        Ok(Hypothesis { d, k, chol })
    }

    /// tr((K M̄)ᵀ (K D Kᵀ)⁻¹ (K M̄)) for the g × m cell means M̄ (row-major): the
    /// univariate hypothesis sum of squares.
    fn ss(&self, means: &[f64], m: usize) -> f64 {
        let g = means.len() / m;
        let mut b = vec![0.0; self.d];
        let mut ss = 0.0;
        for col in 0..m {
            for (i, bi) in b.iter_mut().enumerate() {
                *bi = (0..g).map(|c| self.k[i * g + c] * means[c * m + col]).sum();
            }
            ss += inverse_quadratic_form(&self.chol, self.d, &mut b);
        }
        ss
    }
}

/// The transformed scores of one within term: cell means and residual SSCP.
struct Transformed {
    /// Number of contrasts m.
    m: usize,
    /// g × m cell means of the scores.
    means: Vec<f64>,
    /// m × m residual SSCP.
    sscp: Vec<f64>,
}

/// Scores z_s = C_W (y_s − c_s) of every subject for the within term `w`, their
/// cell means (two-pass, refined) and the residual SSCP Σ_s (z_s − z̄_g)(z_s − z̄_g)ᵀ.
/// `c_s` is the subject's first value for a within contrast (C_W 1 = 0, so it changes
/// nothing but keeps the digits a large subject offset would cost) and the first
/// value of the data for the subject means.
fn transform(
    within: &[Factor],
    w: &[usize],
    values: &[f64],
    groups: &[usize],
    counts: &[usize],
    sc: f64,
) -> Transformed {
    let (m, cells, c) = contrast_matrix(within, w);
    let n = groups.len();
    let g = counts.len();
    let global = values[0] * sc;
    let mut z = vec![0.0; n * m];
    let mut row = vec![0.0; cells];
    for s in 0..n {
        let raw = &values[s * cells..(s + 1) * cells];
        let shift = if w.is_empty() { global } else { raw[0] * sc };
        row.iter_mut().zip(raw).for_each(|(r, x)| *r = x * sc - shift);
        for a in 0..m {
            z[s * m + a] = c[a * cells..(a + 1) * cells].iter().zip(&row).map(|(ci, y)| ci * y).sum();
        }
    }
    let mut means = vec![0.0; g * m];
    for (s, &cell) in groups.iter().enumerate() {
        for a in 0..m {
            means[cell * m + a] += z[s * m + a];
        }
    }
    for (cell, &count) in counts.iter().enumerate() {
        means[cell * m..(cell + 1) * m].iter_mut().for_each(|x| *x /= count as f64);
    }
    let mut correction = vec![0.0; g * m];
    for (s, &cell) in groups.iter().enumerate() {
        for a in 0..m {
            correction[cell * m + a] += z[s * m + a] - means[cell * m + a];
        }
    }
    for (cell, &count) in counts.iter().enumerate() {
        for a in 0..m {
            means[cell * m + a] += correction[cell * m + a] / count as f64;
        }
    }
    let mut sscp = vec![0.0; m * m];
    let mut r = vec![0.0; m];
    for (s, &cell) in groups.iter().enumerate() {
        for a in 0..m {
            r[a] = z[s * m + a] - means[cell * m + a];
        }
        for a in 0..m {
            for b in a..m {
                sscp[a * m + b] += r[a] * r[b];
            }
        }
    }
    for a in 0..m {
        for b in 0..a {
            sscp[a * m + b] = sscp[b * m + a];
        }
    }
    Transformed { m, means, sscp }
}

/// Within × between ANOVA of a full factorial design by the univariate approach
/// (type III sums of squares, sum-to-zero contrasts), with Mauchly's test and the
/// Greenhouse–Geisser and Huynh–Feldt corrections for every within effect.
///
/// Input: `values` row-major N × w (one row per subject, one column per within cell
/// in the layout of [`Design`], w = 1 without within factors); `groups[s]` the
/// between-subject cell of subject s (0 when there is no between factor). Groups
/// may have unequal sizes; every group needs at least one subject.
///
/// Method (the multivariate linear model on transformed scores, Maxwell & Delaney
/// 2004, *Designing Experiments and Analyzing Data*, 2nd ed., ch. 12–14; car's
/// `Anova.mlm`, Fox & Weisberg 2019): for each within term W (the empty term gives the
/// subject means) let C_W be the orthonormal m × w contrast matrix of W (Kronecker
/// products of normalised Helmert contrasts for the factors in W and normalised mean
/// vectors for the others), z_s = C_W y_s, Z̄ the g × m cell means of z and
/// E_W = Σ_s (z_s − z̄_{g(s)})(z_s − z̄_{g(s)})ᵀ the error SSCP on ν = N − g df. For each
/// between term B with orthonormal contrast matrix K_B (d × g) over the cells, the
/// type III hypothesis SSCP is H = (K_B Z̄)ᵀ (K_B D K_Bᵀ)⁻¹ (K_B Z̄), D = diag(1/n_c)
/// (the unweighted-means hypothesis that sum-to-zero coding tests). The effect B × W has
/// SS = tr H, SS_error = tr E_W, df1 = d·m, df2 = ν·m, F = (SS/df1)/(SS_error/df2).
/// For W = ∅ and B = ∅ this is the intercept, which is not reported.
///
/// Sphericity (for m ≥ 2): S = E_W / ν; ε_GG, ε_HF (Lecoutre's correction with
/// N − g + 1, as car: ((ν+1) p ε_GG − 2)/(p (ν − p ε_GG))) and Mauchly's W with R's
/// χ² approximation on ν df (see `factorial/sphericity.rs`; like car it takes the number
/// of all within cells w in its ω₂ term, for every within effect). Every effect B × W uses
/// the ε of its stratum W: df·ε and the p-value of F on those df; ε_HF is capped at 1
/// for df and p, as car and afex do. Effects with m = 1 have ε = 1.
///
/// Effect sizes: partial η² = SS/(SS + SS_error); generalised η² (Olejnik & Algina
/// 2003, all factors manipulated) = SS/(SS + Σ_W tr E_W), the sum over every stratum
/// including the subject means — afex's `ges` with `observed = NULL`, which adds the
/// distinct error SS of all its rows.
///
/// Units: computed on the data times an exact power of two
/// ([`crate::stats::unit_scale`]); F, p, ε, W and η² do not depend on the units.
///
/// # Errors
/// * [`StatsError::InvalidArgument`] for a design without factors, with a factor name
///   empty or used twice, with too many factors or cells, or a group index beyond the
///   between-subject cells;
/// * [`StatsError::TooFewGroups`] for a factor with fewer than 2 levels;
/// * [`StatsError::LengthMismatch`] when `values.len()` ≠ N · w;
/// * [`StatsError::NonFinite`] for a NaN or infinite value;
/// * [`StatsError::TooFewObservations`] for an empty group or N ≤ g (no error df);
/// * [`StatsError::ZeroVariance`] when the error sum of squares of a stratum with an
///   effect to test is zero at the resolution of the data;
/// * [`StatsError::TooLarge`] when a sum of squares in the data's units exceeds the
///   largest double.
pub fn mixed_anova(design: &Design, values: &[f64], groups: &[usize]) -> StatsResult<MixedAnova> {
    const WHAT: &str = "mixed_anova";
    let (cells, g) = design.check(WHAT)?;
    let n = groups.len();
    let total = n
        .checked_mul(cells)
        .ok_or_else(|| StatsError::InvalidArgument(format!("{WHAT}: subjects × cells overflows")))?;
    if values.len() != total {
        return Err(StatsError::LengthMismatch {
            what: format!("{WHAT} values vs subjects × within cells"),
            a: values.len(),
            b: total,
        });
    }
    check_finite(values, WHAT)?;
    let counts = group_counts(groups, g, WHAT)?;
    let nu = n - g;
    let sc = unit_scale(values);
    let scale = values.iter().fold(0.0_f64, |a, x| a.max((x * sc).abs()));
    let inv = 1.0 / sc;
    let unscale = |ss: f64, what: &str| -> StatsResult<f64> {
        let v = ss * inv * inv;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(StatsError::TooLarge { what: format!("{WHAT} {what}") })
        }
    };

    let bterms = terms(design.between.len());
    let wterms = terms(design.within.len());
    let hypotheses: Vec<Hypothesis> =
        bterms.iter().map(|b| Hypothesis::new(&design.between, b, &counts)).collect::<StatsResult<_>>()?;
    let transformed: Vec<Transformed> =
        wterms.iter().map(|w| transform(&design.within, w, values, groups, &counts, sc)).collect();
    let sse: Vec<f64> = transformed.iter().map(|t| (0..t.m).map(|a| t.sscp[a * t.m + a]).sum()).collect();
    let sse_total: f64 = sse.iter().sum();
    let name_of = |w: &Term| if w.is_empty() { "(between)".to_string() } else { effect_name(design, &[], w) };

    let mut effects = Vec::new();
    let mut tests = Vec::new();
    let mut strata = Vec::new();
    for ((w, t), &e) in wterms.iter().zip(&transformed).zip(&sse) {
        let m = t.m;
        let df_error = (nu * m) as f64;
        strata.push(Stratum { effect: name_of(w), ss_error: unscale(e, "error sum of squares")?, df: df_error });
        let has_effects = !w.is_empty() || bterms.len() > 1;
        if !has_effects {
            continue;
        }
        if ss_is_negligible(e, n * m, scale) {
            return Err(StatsError::ZeroVariance { what: format!("{WHAT} (error sum of squares of {})", name_of(w)) });
        }
        let (eps_gg, eps_hf) = if m > 1 {
            let mut s: Vec<f64> = t.sscp.iter().map(|x| x / nu as f64).collect();
            let sph = sphericity(&mut s, m, nu, cells)?;
            tests.push(SphericityTest {
                effect: name_of(w),
                contrasts: m,
                mauchly_w: sph.w,
                mauchly_p: (!sph.p.is_nan()).then_some(sph.p),
                eps_gg: sph.gg,
                eps_hf: sph.hf.is_finite().then_some(sph.hf),
                eps_lb: 1.0 / m as f64,
            });
            (sph.gg, sph.hf.min(1.0))
        } else {
            (1.0, 1.0)
        };
        for (b, h) in bterms.iter().zip(&hypotheses) {
            if w.is_empty() && b.is_empty() {
                continue;
            }
            let ss = h.ss(&t.means, m);
            let df1 = (term_df(&design.between, b) * m) as f64;
            let f = (ss / df1) / (e / df_error);
            let (df1_gg, df2_gg) = (eps_gg * df1, eps_gg * df_error);
            let (df1_hf, df2_hf) = (eps_hf * df1, eps_hf * df_error);
            effects.push(FactorialEffect {
                effect: effect_name(design, b, w),
                between: b.iter().map(|&i| design.between[i].name.clone()).collect(),
                within: w.iter().map(|&i| design.within[i].name.clone()).collect(),
                ss: unscale(ss, "sum of squares")?,
                ss_error: unscale(e, "error sum of squares")?,
                df1,
                df2: df_error,
                mse: unscale(e / df_error, "mean square")?,
                f,
                p: f_sf(f, df1, df_error)?,
                partial_eta_sq: ss / (ss + e),
                generalized_eta_sq: ss / (ss + sse_total),
                eps_gg,
                eps_hf_capped: eps_hf,
                df1_gg,
                df2_gg,
                p_gg: f_sf(f, df1_gg, df2_gg)?,
                df1_hf,
                df2_hf,
                p_hf: f_sf(f, df1_hf, df2_hf)?,
            });
        }
    }
    Ok(MixedAnova { effects, sphericity: tests, strata, n, groups: g, error_df: nu })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::rm_anova::rm_anova;

    #[test]
    fn one_within_factor_is_rm_anova() {
        let y = [1.0, 2.0, 4.0, 2.0, 2.5, 5.0, 3.0, 5.0, 5.5, 1.0, 1.5, 1.0, 2.0, 2.2, 2.9];
        let design = Design::new(vec![Factor::new("t", 3)], vec![]);
        let r = mixed_anova(&design, &y, &[0; 5]).unwrap();
        let one = rm_anova(&y, 5, 3).unwrap();
        let e = r.effect("t").unwrap();
        for (a, b) in [(e.f, one.f), (e.p, one.p), (e.ss, one.ss_effect), (e.ss_error, one.ss_error)] {
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
        }
        assert!((e.generalized_eta_sq - one.generalized_eta_sq).abs() < 1e-12);
        assert!((r.sphericity[0].eps_gg - one.eps_gg).abs() < 1e-12);
        assert!((r.sphericity[0].mauchly_p.unwrap() - one.mauchly_p).abs() < 1e-12);
        assert!((r.strata[0].ss_error - one.ss_subject).abs() < 1e-12 * one.ss_subject);
    }

    #[test]
    fn errors() {
        let d = Design::new(vec![Factor::new("t", 2)], vec![Factor::new("g", 2)]);
        let y = [1.0, 2.0, 3.0, 5.0, 2.0, 2.0, 4.0, 1.0];
        assert!(mixed_anova(&d, &y, &[0, 1, 0, 1]).is_ok());
        assert!(matches!(mixed_anova(&d, &y, &[0, 0, 0, 0]), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(mixed_anova(&d, &y, &[0, 1, 2, 1]), Err(StatsError::InvalidArgument(_))));
        assert!(matches!(mixed_anova(&d, &y[..6], &[0, 1, 0, 1]), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(mixed_anova(&d, &y[..4], &[0, 1]), Err(StatsError::TooFewObservations { .. })));
        let mut bad = y;
        bad[3] = f64::NAN;
        assert!(matches!(mixed_anova(&d, &bad, &[0, 1, 0, 1]), Err(StatsError::NonFinite { .. })));
        // The within difference is the same for every subject in a group: no error variance.
        let flat = [1.0, 2.0, 3.0, 5.0, 2.0, 3.0, 4.0, 6.0];
        assert!(matches!(mixed_anova(&d, &flat, &[0, 1, 0, 1]), Err(StatsError::ZeroVariance { .. })));
    }
}
