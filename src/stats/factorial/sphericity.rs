//! Sphericity of a within-subject effect: the normalised Helmert contrasts,
//! Mauchly's test and the Greenhouse–Geisser and Huynh–Feldt ε, shared by the
//! one-way repeated-measures kernel ([`crate::stats::rm_anova`]) and the
//! factorial within × between kernel ([`super::mixed_anova`]).

use crate::stats::distributions::chisq_sf;
use crate::stats::StatsResult;

/// y = C v for the normalised Helmert contrasts C ((k−1) × k, orthonormal rows,
/// each orthogonal to 1): row a (0-based) has 1/√((a+1)(a+2)) in columns 0..=a and
/// −(a+1)/√((a+1)(a+2)) in column a+1. `out.len()` = `v.len()` − 1.
pub(crate) fn helmert(v: &[f64], out: &mut [f64]) {
    let mut prefix = 0.0;
    for (a, o) in out.iter_mut().enumerate() {
        prefix += v[a];
        let m = (a + 1) as f64;
        *o = (prefix - m * v[a + 1]) / (m * (m + 1.0)).sqrt();
    }
}

/// log det(S)/c^p of a symmetric positive semi-definite p × p matrix `s`
/// (row-major, overwritten), by Cholesky: det = Π d_i with d_i the squared pivots.
/// Returns −∞ when a pivot is not positive (S singular to working precision).
pub(crate) fn log_det_scaled(s: &mut [f64], p: usize, c: f64) -> f64 {
    let mut log_det = 0.0;
    for j in 0..p {
        let mut d = s[j * p + j];
        for l in 0..j {
            d -= s[j * p + l] * s[j * p + l];
        }
        if d.is_nan() || d <= 0.0 {
            return f64::NEG_INFINITY;
        }
        log_det += (d / c).ln();
        let r = d.sqrt();
        s[j * p + j] = r;
        for i in (j + 1)..p {
            let mut v = s[i * p + j];
            for l in 0..j {
                v -= s[i * p + l] * s[j * p + l];
            }
            s[i * p + j] = v / r;
        }
    }
    log_det
}

/// p-value of Mauchly's test from log W, with `nu` error df, `p` contrasts and `k`
/// within-subject cells (k = p + 1 for one within factor): z = −ν ρ log W, ρ = 1 − (2p² + p + 2)/(6pν),
/// f = p(p+1)/2 − 1, p-value = P₁ + ω₂(P₂ − P₁) with P₁ = P(χ²_f > z),
/// P₂ = P(χ²_{f+4} > z) and ω₂ = (p+2)(p−1)(p−2)(2p³ + 6p² + 3k + 2) / (288 (νpρ)²)
/// (Anderson 2003, *An Introduction to Multivariate Statistical Analysis*, 3rd ed., the
/// sphericity test; Mauchly 1940). The `3k` term follows R (`stats:::mauchly.test.SSD`,
/// car's `summary.Anova.mlm`, and pingouin, which copies R): Anderson has 3p there.
/// The difference is an O(ν⁻²) term: on the reference datasets it changes the p-value by
/// 1e-5 to 5e-3 relative (more for small n), far beyond the agreement with R tested here.
pub(crate) fn mauchly_p(log_w: f64, nu: f64, p: usize, k: usize) -> StatsResult<f64> {
    let pf = p as f64;
    let rho = 1.0 - (2.0 * pf * pf + pf + 2.0) / (6.0 * pf * nu);
    let w2 = (pf + 2.0) * (pf - 1.0) * (pf - 2.0) * (2.0 * pf.powi(3) + 6.0 * pf * pf + 3.0 * k as f64 + 2.0)
        / (288.0 * (nu * pf * rho).powi(2));
    let z = -nu * rho * log_w;
    let f = pf * (pf + 1.0) / 2.0 - 1.0;
    if z.is_infinite() {
        return Ok(0.0);
    }
    let p1 = chisq_sf(z, f)?;
    let p2 = chisq_sf(z, f + 4.0)?;
    Ok(p1 + w2 * (p2 - p1))
}

/// Sphericity statistics of a p × p contrast covariance matrix (p ≥ 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sphericity {
    /// Greenhouse–Geisser ε = tr(S)² / (p·tr(S²)).
    pub gg: f64,
    /// Huynh–Feldt ε (uncapped), +∞ when unbounded.
    pub hf: f64,
    /// Mauchly's W; 0 when ν < p (S singular).
    pub w: f64,
    /// Mauchly's p; NaN when ν < p.
    pub p: f64,
}

/// ε and Mauchly's test of the p × p contrast covariance `s` = SSCP/ν (row-major,
/// overwritten; p ≥ 2) with `nu` = ν error degrees of freedom (n − 1 for one group of
/// n subjects, N − g for g between-subject groups) in a design of `cells` within-subject
/// cells:
/// * ε_GG = tr(S)² / (p·tr(S²)) (Greenhouse & Geisser 1959);
/// * ε_HF = ((ν + 1) p ε_GG − 2) / (p (ν − p ε_GG)) (Huynh & Feldt 1976 with the
///   Lecoutre 1991 correction, as car / afex compute it), +∞ when its denominator is 0
///   to rounding (relative to p·ν), possible only if ν < p + 1;
/// * Mauchly's W = det(S) / (tr(S)/p)^p with the χ² approximation of `mauchly_p`;
///   W = 0 and p = NaN when ν < p (S has rank ≤ ν < p and the test is undefined).
pub(crate) fn sphericity(s: &mut [f64], p: usize, nu: usize, cells: usize) -> StatsResult<Sphericity> {
    let nuf = nu as f64;
    let tr: f64 = (0..p).map(|a| s[a * p + a]).sum();
    let tr2: f64 = s.iter().map(|x| x * x).sum();
    let pf = p as f64;
    let gg = tr * tr / (pf * tr2);
    // HF's denominator p(ν − p·ε_GG) is ≥ 0 in exact arithmetic (p·ε_GG ≤ rank S ≤ ν)
    // and 0 when ν < p + 1 with equal non-zero eigenvalues (always for ν = 1): then the
    // estimate is unbounded. Treat a denominator within rounding of 0 (relative to the
    // scale p·ν of its terms) as 0 rather than dividing rounding noise by noise.
    let den = pf * (nuf - pf * gg);
    let hf = if den > 64.0 * f64::EPSILON * pf * nuf { ((nuf + 1.0) * pf * gg - 2.0) / den } else { f64::INFINITY };
    let (w, mp) = if nu < p {
        (0.0, f64::NAN)
    } else {
        let log_w = log_det_scaled(s, p, tr / pf);
        (log_w.exp(), mauchly_p(log_w, nuf, p, cells)?)
    };
    Ok(Sphericity { gg, hf, w, p: mp })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helmert_is_orthonormal() {
        let k = 5;
        let mut rows = vec![vec![0.0; k]; k - 1];
        for j in 0..k {
            let mut unit = vec![0.0; k];
            unit[j] = 1.0;
            let mut out = vec![0.0; k - 1];
            helmert(&unit, &mut out);
            for a in 0..k - 1 {
                rows[a][j] = out[a];
            }
        }
        for a in 0..k - 1 {
            assert!(rows[a].iter().sum::<f64>().abs() < 1e-15);
            for b in 0..k - 1 {
                let dot: f64 = rows[a].iter().zip(&rows[b]).map(|(x, y)| x * y).sum();
                assert!((dot - if a == b { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn cholesky_determinant() {
        // det [[4, 2], [2, 3]] = 8.
        let mut s = [4.0, 2.0, 2.0, 3.0];
        assert!((log_det_scaled(&mut s, 2, 1.0) - 8.0_f64.ln()).abs() < 1e-14);
        let mut singular = [1.0, 1.0, 1.0, 1.0];
        assert_eq!(log_det_scaled(&mut singular, 2, 1.0), f64::NEG_INFINITY);
    }

    #[test]
    fn spherical_covariance_has_unit_epsilon() {
        let mut s = [2.0, 0.0, 0.0, 2.0];
        let r = sphericity(&mut s, 2, 10, 3).unwrap();
        assert!((r.gg - 1.0).abs() < 1e-15 && (r.w - 1.0).abs() < 1e-15);
        assert!(r.hf > 1.0);
    }
}
