//! One-way repeated-measures (within-subject) ANOVA with Mauchly's test of
//! sphericity and the Greenhouse–Geisser, Huynh–Feldt and lower-bound corrections.
//!
//! Input is a complete subject × level matrix, row-major (one row per subject,
//! one column per level). The kernel allocates nothing for k ≤ 8 levels (a stack
//! workspace) and one buffer otherwise; the dense linear algebra it needs (a
//! k × k cross-product, a Helmert transform and a Cholesky determinant) is
//! written out here because k is small (up to ~20).

use super::anova::{shifted_mean, ss_is_negligible};
use super::distributions::f_sf;
use super::factorial::sphericity::{helmert, sphericity};
use super::{check_finite, unit_scale, StatsError, StatsResult};
use serde::Serialize;

/// Result of [`rm_anova`].
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RmAnova {
    /// F = MS_effect / MS_error.
    #[serde(rename = "F")]
    pub f: f64,
    /// Uncorrected numerator df, k − 1.
    pub df1: f64,
    /// Uncorrected denominator df, (n − 1)(k − 1).
    pub df2: f64,
    /// Uncorrected p = P(F(df1, df2) > F).
    pub p: f64,
    /// MS_error = SS_error / df2 (afex's `MSE`).
    pub mse: f64,
    /// SS_effect = n Σ_j (x̄_·j − x̄)².
    pub ss_effect: f64,
    /// SS_subject = k Σ_i (x̄_i· − x̄)².
    pub ss_subject: f64,
    /// SS_error = Σ_ij (x_ij − x̄_i· − x̄_·j + x̄)².
    pub ss_error: f64,
    /// Mauchly's W = det(S) / (tr(S)/(k−1))^(k−1); 1 for k = 2; 0 when n ≤ k − 1 (S singular).
    pub mauchly_w: f64,
    /// p-value of Mauchly's test (χ² approximation as R `mauchly.test` / car);
    /// 1 for k = 2; NaN (JSON `null`) when n ≤ k − 1, where the test is undefined.
    pub mauchly_p: f64,
    /// Greenhouse–Geisser ε = tr(S)² / ((k−1)·tr(S²)), in [1/(k−1), 1].
    pub eps_gg: f64,
    /// Huynh–Feldt ε as car / afex compute it, reported uncapped (it may exceed 1;
    /// +∞, JSON `null`, when unbounded, see [`rm_anova`]).
    pub eps_hf: f64,
    /// Lower-bound ε = 1/(k − 1).
    pub eps_lb: f64,
    /// ε_GG · df1.
    pub df1_gg: f64,
    /// ε_GG · df2.
    pub df2_gg: f64,
    /// P(F(ε_GG·df1, ε_GG·df2) > F).
    pub p_gg: f64,
    /// min(1, ε_HF) · df1.
    pub df1_hf: f64,
    /// min(1, ε_HF) · df2.
    pub df2_hf: f64,
    /// P(F(df1_hf, df2_hf) > F).
    pub p_hf: f64,
    /// Partial η² = SS_effect / (SS_effect + SS_error).
    pub partial_eta_sq: f64,
    /// Generalized η² (Olejnik & Algina 2003; one within factor, no between factor)
    /// = SS_effect / (SS_effect + SS_subject + SS_error), afex's `ges`.
    pub generalized_eta_sq: f64,
    /// Number of subjects (rows).
    pub n: usize,
    /// Number of levels (columns).
    pub k: usize,
}

/// Levels up to which the workspace lives on the stack.
const STACK_K: usize = 8;
/// Workspace length for k levels: column effects (k), one scaled row (k), one residual row (k),
/// the k × k residual cross-product, the (k−1) × k half-transformed matrix and the
/// (k−1) × (k−1) contrast covariance.
const fn workspace_len(k: usize) -> usize {
    let p = k - 1;
    3 * k + k * k + p * k + p * p
}
const STACK_LEN: usize = workspace_len(STACK_K);

/// One-way repeated-measures ANOVA on a complete n × k matrix (`values` row-major:
/// n subjects as rows, k levels as columns).
///
/// Sums of squares (two-pass, centred): with row means x̄_i·, column means x̄_·j and
/// grand mean x̄, SS_effect = n Σ_j (x̄_·j − x̄)², SS_subject = k Σ_i (x̄_i· − x̄)²,
/// SS_error = Σ_ij e_ij², e_ij = x_ij − x̄_i· − x̄_·j + x̄; df1 = k − 1,
/// df2 = (n − 1)(k − 1), F = (SS_effect/df1)/(SS_error/df2). Same as R
/// `aov(y ~ cond + Error(id/cond))` and `afex::aov_ez(..., within = "cond")`.
///
/// Sphericity: S is the (k−1) × (k−1) covariance matrix of the data transformed by
/// normalised Helmert contrasts, S = C EᵀE Cᵀ / (n − 1) (the double-centred residuals
/// E give the same S as the raw data because C1 = 0, and keep digits under large
/// subject offsets). With p = k − 1:
/// * Greenhouse–Geisser ε_GG = tr(S)² / (p·tr(S²)) (Greenhouse & Geisser 1959);
/// * Huynh–Feldt ε_HF = (n p ε_GG − 2) / (p (n − 1 − p ε_GG)) (Huynh & Feldt 1976 with
///   the Lecoutre 1991 N, as car / afex compute it), reported as computed (it may exceed 1)
///   but capped at 1 for `df1_hf`, `df2_hf`, `p_hf` like car / afex; when its denominator
///   n − 1 − p ε_GG is 0 (to rounding; possible only if n ≤ k, and always for n = 2 with
///   k ≥ 3) the estimate is unbounded and reported as +∞ (JSON `null`), i.e. no correction;
/// * lower bound ε = 1/p; corrected df = ε·df;
/// * Mauchly's (1940) W = det(S) / (tr(S)/p)^p with the χ² approximation of R (see
///   `mauchly_p` in `factorial/sphericity.rs` for the formula; the factorial kernel
///   [`super::factorial::mixed_anova`] shares this code).
///
/// For k = 2 there is a single contrast and sphericity holds trivially: ε_GG = ε_HF =
/// ε_LB = 1, W = 1 and `mauchly_p` = 1 (car / afex print no sphericity test and apply no
/// correction for two levels, i.e. ε = 1; pingouin reports ε = 1 and p = 1).
/// When n ≤ k − 1, S has rank ≤ n − 1 < p: W = 0 and `mauchly_p` is NaN (the test is
/// undefined; car reports no sphericity test either); ε_GG is still computed from S.
///
/// Effect sizes: partial η² = SS_effect/(SS_effect + SS_error); generalized η²
/// (Olejnik & Algina 2003) = SS_effect/(SS_effect + SS_subject + SS_error).
///
/// Units: everything is computed on the data multiplied by an exact power of two
/// ([`super::unit_scale`]), so F, p, ε, W and η² do not depend on the units from
/// 1e-300 to 1e300. The sums of squares and `mse` are reported in the data's units:
/// for values beyond about 1e±154 they are not representable and come out as +∞ or 0.
///
/// # Errors
/// * [`StatsError::TooFewObservations`] for n < 2 subjects;
/// * [`StatsError::TooFewGroups`] for k < 2 levels;
/// * [`StatsError::LengthMismatch`] when `values.len() != n·k`;
/// * [`StatsError::NonFinite`] for a NaN or infinite value;
/// * [`StatsError::ZeroVariance`] when SS_error is zero at the resolution of the data
///   (every subject's profile is a constant shift of every other's).
///
/// # Example
/// Six subjects under three conditions, afex `aov_ez("id", "y", d, within = "cond")`:
/// F(2, 10) = 12.534, p = .00189, ε_GG = 0.6384, p_GG = .00899.
/// ```
/// use study::stats::rm_anova::rm_anova;
/// let y = [45.0, 50.0, 55.0, 42.0, 42.0, 45.0, 36.0, 41.0, 43.0,
///          39.0, 35.0, 40.0, 51.0, 55.0, 59.0, 44.0, 49.0, 56.0];
/// let a = rm_anova(&y, 6, 3).unwrap();
/// assert!((a.f - 12.533_980_582_5).abs() < 1e-9);
/// assert!((a.p - 0.001_885_590_647).abs() < 1e-11);
/// assert!((a.eps_gg - 0.638_379_554_5).abs() < 1e-9);
/// assert!((a.p_gg - 0.008_985_215_285).abs() < 1e-11);
/// ```
pub fn rm_anova(values: &[f64], n: usize, k: usize) -> StatsResult<RmAnova> {
    const WHAT: &str = "rm_anova";
    if n < 2 {
        return Err(StatsError::TooFewObservations { what: format!("{WHAT} subjects"), needed: 2, got: n });
    }
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: format!("{WHAT} levels"), needed: 2, got: k });
    }
    let nk =
        n.checked_mul(k).ok_or_else(|| StatsError::InvalidArgument(format!("{WHAT}: n·k overflows ({n} × {k})")))?;
    if values.len() != nk {
        return Err(StatsError::LengthMismatch { what: format!("{WHAT} values vs n·k"), a: values.len(), b: nk });
    }
    check_finite(values, WHAT)?;

    let p = k - 1;
    let need = workspace_len(k);
    let mut stack = [0.0_f64; STACK_LEN];
    let mut heap = Vec::new();
    let ws: &mut [f64] = if need <= STACK_LEN {
        &mut stack[..need]
    } else {
        heap.resize(need, 0.0);
        &mut heap[..]
    };
    let (col, rest) = ws.split_at_mut(k);
    let (xs, rest) = rest.split_at_mut(k);
    let (e, rest) = rest.split_at_mut(k);
    let (v, rest) = rest.split_at_mut(k * k);
    let (ut, s) = rest.split_at_mut(p * k);

    // Every row is shifted by its own first value (exact by Sterbenz's lemma when a
    // subject's values share a large offset) and row means are refined (`shifted_mean`),
    // so nothing is ever rounded to the precision of a large subject or grand offset.
    // Pass 1: x_ij − x̄_i· summed over subjects gives the column effects
    // d_j = x̄_·j − x̄ = mean_i (x_ij − x̄_i·); the row means relative to
    // c = x_00 give the grand mean.
    // Every value is multiplied by the power of two `sc` that brings the largest |x|
    // to [0.5, 1) (exact, see `unit_scale`): the sums of squares and the cross-products
    // below are of order 1 whatever the units, so nothing over- or underflows (data ×
    // 1e±300 give the same F, p, ε and W); the sums of squares are scaled back at the end.
    let sc = unit_scale(values);
    let scaled = |row: &[f64], xs: &mut [f64]| xs.iter_mut().zip(row).for_each(|(y, x)| *y = x * sc);
    let nf = n as f64;
    let kf = k as f64;
    let c0 = values[0] * sc;
    let mut row_sum = 0.0;
    for raw in values.chunks_exact(k) {
        scaled(raw, xs);
        let row = &*xs;
        let r = shifted_mean(row, row[0]);
        row_sum += (row[0] - c0) + r;
        for (d, x) in col.iter_mut().zip(row) {
            *d += (x - row[0]) - r;
        }
    }
    col.iter_mut().for_each(|d| *d /= nf);
    let grand = row_sum / nf; // x̄ − c
    let ss_effect = nf * col.iter().map(|d| d * d).sum::<f64>();

    // Pass 2: residuals e_ij = (x_ij − x̄_i·) − d_j row by row, SS_subject, SS_error
    // and the residual cross-product V = EᵀE (upper triangle).
    let mut ss_subject = 0.0;
    let mut ss_error = 0.0;
    let mut scale = 0.0_f64;
    for raw in values.chunks_exact(k) {
        scaled(raw, xs);
        let row = &*xs;
        let r = shifted_mean(row, row[0]);
        let dev = (row[0] - c0) + r - grand;
        ss_subject += dev * dev;
        for ((ej, x), d) in e.iter_mut().zip(row).zip(col.iter()) {
            scale = scale.max(x.abs());
            *ej = ((x - row[0]) - r) - d;
            ss_error += *ej * *ej;
        }
        if k > 2 {
            for a in 0..k {
                let ea = e[a];
                for b in a..k {
                    v[a * k + b] += ea * e[b];
                }
            }
        }
    }
    ss_subject *= kf;
    if ss_is_negligible(ss_error, nk, scale) {
        return Err(StatsError::ZeroVariance { what: format!("{WHAT} (error sum of squares)") });
    }

    let df1 = p as f64;
    let df2 = (n - 1) as f64 * df1;
    let mse = ss_error / df2;
    let f = (ss_effect / df1) / mse;
    let p_unc = f_sf(f, df1, df2)?;

    let (eps_gg, eps_hf, mauchly_w, mauchly_p_value) = if k == 2 {
        (1.0, 1.0, 1.0, 1.0)
    } else {
        // Symmetrise V, then S = C V Cᵀ / (n − 1): first Uᵀ = (V Cᵀ)ᵀ = C V (V symmetric), row by row of V.
        for a in 0..k {
            for b in 0..a {
                v[a * k + b] = v[b * k + a];
            }
        }
        let mut h = [0.0_f64; STACK_K];
        let mut h_heap = Vec::new();
        let hbuf: &mut [f64] = if p <= STACK_K {
            &mut h[..p]
        } else {
            h_heap.resize(p, 0.0);
            &mut h_heap[..]
        };
        for j in 0..k {
            helmert(&v[j * k..(j + 1) * k], hbuf);
            for (b, hb) in hbuf.iter().enumerate() {
                ut[b * k + j] = *hb;
            }
        }
        let nu = (n - 1) as f64;
        for b in 0..p {
            helmert(&ut[b * k..(b + 1) * k], hbuf);
            for (a, ha) in hbuf.iter().enumerate() {
                s[a * p + b] = ha / nu;
            }
        }
        let sph = sphericity(s, p, n - 1, k)?;
        (sph.gg, sph.hf, sph.w, sph.p)
    };

    let eps_hf_used = eps_hf.min(1.0);
    let (df1_gg, df2_gg) = (eps_gg * df1, eps_gg * df2);
    let (df1_hf, df2_hf) = (eps_hf_used * df1, eps_hf_used * df2);
    let p_gg = f_sf(f, df1_gg, df2_gg)?;
    let p_hf = f_sf(f, df1_hf, df2_hf)?;
    // Back to the data's units (two multiplications: 1/sc² may not be a double).
    let inv = 1.0 / sc;
    let unscale = |ss: f64| ss * inv * inv;

    Ok(RmAnova {
        f,
        df1,
        df2,
        p: p_unc,
        mse: unscale(mse),
        ss_effect: unscale(ss_effect),
        ss_subject: unscale(ss_subject),
        ss_error: unscale(ss_error),
        mauchly_w,
        mauchly_p: mauchly_p_value,
        eps_gg,
        eps_hf,
        eps_lb: 1.0 / df1,
        df1_gg,
        df2_gg,
        p_gg,
        df1_hf,
        df2_hf,
        p_hf,
        partial_eta_sq: ss_effect / (ss_effect + ss_error),
        generalized_eta_sq: ss_effect / (ss_effect + ss_subject + ss_error),
        n,
        k,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors() {
        assert!(matches!(rm_anova(&[1.0, 2.0], 1, 2), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(rm_anova(&[1.0, 2.0], 2, 1), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(rm_anova(&[1.0, 2.0, 3.0], 2, 2), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(rm_anova(&[1.0, 2.0, 3.0, f64::NAN], 2, 2), Err(StatsError::NonFinite { .. })));
        // Every subject's profile is the first one shifted: no error variance.
        let shifted = [1.0, 2.0, 4.0, 11.0, 12.0, 14.0, 0.5, 1.5, 3.5];
        assert!(matches!(rm_anova(&shifted, 3, 3), Err(StatsError::ZeroVariance { .. })));
    }
}
