//! Intraclass correlation coefficients in the six forms of Shrout & Fleiss (1979,
//! Psychological Bulletin 86, 420–428), with their F tests and confidence intervals,
//! for a complete targets × raters table (McGraw & Wong 1996, Psychological Methods 1,
//! 30–46, name the same forms ICC(1,1) … ICC(C,k)).
//!
//! From the two-way ANOVA without replication of n targets by k raters, with row
//! (target) means x̄ᵢ·, column (rater) means x̄·ⱼ and grand mean x̄:
//!
//! - MSB = k·Σ(x̄ᵢ· − x̄)² / (n − 1) (targets), MSJ = n·Σ(x̄·ⱼ − x̄)² / (k − 1) (raters),
//!   MSE = Σ(xᵢⱼ − x̄ᵢ· − x̄·ⱼ + x̄)² / ((n − 1)(k − 1)) (residual),
//!   MSW = (SSJ + SSE) / (n(k − 1)) (within targets);
//! - ICC1 = (MSB − MSW) / (MSB + (k − 1)MSW), ICC1k = (MSB − MSW) / MSB;
//! - ICC2 = (MSB − MSE) / (MSB + (k − 1)MSE + k(MSJ − MSE)/n),
//!   ICC2k = (MSB − MSE) / (MSB + (MSJ − MSE)/n);
//! - ICC3 = (MSB − MSE) / (MSB + (k − 1)MSE), ICC3k = (MSB − MSE) / MSB;
//! - F tests: ICC1, ICC1k: F = MSB/MSW on (n − 1, n(k − 1)); the other four:
//!   F = MSB/MSE on (n − 1, (n − 1)(k − 1)); p = P(F_{df1,df2} > F);
//! - intervals (Shrout & Fleiss 1979; McGraw & Wong 1996), with α = 1 − c and
//!   q(d₁, d₂) the 1 − α/2 quantile of F(d₁, d₂): for ICC1/ICC1k with F_L = F/q(df1, df2),
//!   F_U = F·q(df2, df1): [(F_L − 1)/(F_L + k − 1), (F_U − 1)/(F_U + k − 1)] and
//!   [1 − 1/F_L, 1 − 1/F_U]; ICC3/ICC3k the same with their F and df; ICC2 with
//!   Satterthwaite's df v = (k − 1)(n − 1)(k·ICC2·F_J + n(1 + (k − 1)ICC2) − k·ICC2)² /
//!   ((n − 1)k²ICC2²F_J² + (n(1 + (k − 1)ICC2) − k·ICC2)²), F_J = MSJ/MSE,
//!   F* = q(n − 1, v), F** = q(v, n − 1):
//!   L = n(MSB − F*·MSE) / (F*(k·MSJ + (kn − k − n)MSE) + n·MSB),
//!   U = n(F**·MSB − MSE) / (k·MSJ + (kn − k − n)MSE + n·F**·MSB) (evaluated divided
//!   through by F* and F**, so that an infinite quantile gives the limit), and for
//!   ICC2k the Spearman–Brown step-up L·k/(1 + (k − 1)L), U·k/(1 + (k − 1)U).
//!
//! Reference implementations: R `psych::ICC(x, lmer = FALSE)` and pingouin
//! `intraclass_corr` (which rounds its intervals to 2 decimals); the formulas above are
//! theirs.

use super::anova::{shifted_mean, ss_is_negligible};
use super::distributions::{f_quantile, f_sf};
use super::{check_finite, unit_scale, StatsError, StatsResult};
use serde::{Deserialize, Serialize};

/// The six Shrout–Fleiss forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IccKind {
    /// One-way random effects, absolute agreement, single rater: ICC(1,1).
    #[serde(rename = "ICC1")]
    Icc1,
    /// Two-way random effects, absolute agreement, single rater: ICC(2,1), ICC(A,1).
    #[serde(rename = "ICC2")]
    Icc2,
    /// Two-way mixed effects, consistency, single rater: ICC(3,1), ICC(C,1).
    #[serde(rename = "ICC3")]
    Icc3,
    /// One-way random effects, mean of k raters: ICC(1,k).
    #[serde(rename = "ICC1k")]
    Icc1k,
    /// Two-way random effects, absolute agreement, mean of k raters: ICC(2,k), ICC(A,k).
    #[serde(rename = "ICC2k")]
    Icc2k,
    /// Two-way mixed effects, consistency, mean of k raters: ICC(3,k), ICC(C,k).
    #[serde(rename = "ICC3k")]
    Icc3k,
}

/// One ICC form with its F test and interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IccForm {
    /// Which form.
    pub kind: IccKind,
    /// The coefficient; `None` only for ICC2 and ICC2k when their denominator is 0 to
    /// rounding (possible when the raters' and residual mean squares offset the
    /// targets' one; psych reports ±Inf there). The other forms always have a value.
    pub icc: Option<f64>,
    /// F statistic: MSB/MSW (ICC1, ICC1k) or MSB/MSE (the others).
    #[serde(rename = "F")]
    pub f: f64,
    /// Numerator df, n − 1.
    pub df1: f64,
    /// Denominator df: n(k − 1) (ICC1, ICC1k) or (n − 1)(k − 1).
    pub df2: f64,
    /// p = P(F(df1, df2) > F).
    pub p: f64,
    /// Lower confidence limit; `None` where the formula has no finite value: only for
    /// ICC2 when ICC2 itself is undefined, and for ICC2k also when the ICC2 limit is
    /// L = −1/(k − 1) (to rounding), where the step-up divides by zero.
    pub ci_low: Option<f64>,
    /// Upper confidence limit; `None` where the formula has no finite value.
    pub ci_high: Option<f64>,
}

/// Result of [`icc`]: the six forms in the order ICC1, ICC2, ICC3, ICC1k, ICC2k,
/// ICC3k (psych's and pingouin's row order) and the mean squares they come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Icc {
    /// ICC1, ICC2, ICC3, ICC1k, ICC2k, ICC3k.
    pub forms: Vec<IccForm>,
    /// Number of targets n (rows).
    pub n_targets: usize,
    /// Number of raters k (columns).
    pub k_raters: usize,
    /// MSB, the targets' mean square, in the data's units squared.
    pub ms_targets: f64,
    /// MSJ, the raters' mean square.
    pub ms_raters: f64,
    /// MSE, the residual mean square.
    pub ms_error: f64,
    /// MSW = (SSJ + SSE)/(n(k − 1)), the mean square within targets.
    pub ms_within: f64,
    /// Confidence level of the intervals.
    pub conf_level: f64,
}

impl Icc {
    /// The form `kind`.
    pub fn get(&self, kind: IccKind) -> &IccForm {
        self.forms.iter().find(|f| f.kind == kind).expect("all six forms are present")
    }
}

/// The six intraclass correlations of a complete `n_targets` × `k_raters` table,
/// row-major (`ratings[i·k + j]` is rater j's rating of target i), with `conf_level`
/// intervals. See the module documentation for the formulas.
///
/// The sums of squares are formed from deviations about the first rating after
/// multiplying by an exact power of two ([`unit_scale`]), so ICCs, F and p keep their
/// digits under large offsets and do not depend on the units; the mean squares are
/// reported in the data's units (beyond about 1e±154 they are not representable and
/// come out as +∞ or 0).
///
/// Errors: `TooFewObservations` (n < 2 targets), `TooFewGroups` (k < 2 raters),
/// `LengthMismatch` (ratings.len() ≠ n·k), `NonFinite`, `InvalidArgument` (conf_level
/// outside (0, 1)),
/// `ZeroVariance` when the residual or the targets' sum of squares is zero at the
/// resolution of the data (raters differ by constant shifts only, or all targets have
/// the same mean), where F or the ICCk forms are unbounded.
pub fn icc(ratings: &[f64], n_targets: usize, k_raters: usize, conf_level: f64) -> StatsResult<Icc> {
    let what = "icc";
    let (n, k) = (n_targets, k_raters);
    if n < 2 {
        return Err(StatsError::TooFewObservations { what: format!("{what}: targets"), needed: 2, got: n });
    }
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: format!("{what}: raters"), needed: 2, got: k });
    }
    let nk = n.checked_mul(k).ok_or_else(|| StatsError::InvalidArgument(format!("{what}: n·k overflows")))?;
    if ratings.len() != nk {
        return Err(StatsError::LengthMismatch { what: format!("{what}: ratings vs n·k"), a: ratings.len(), b: nk });
    }
    check_finite(ratings, what)?;
    if !(conf_level > 0.0 && conf_level < 1.0) {
        return Err(StatsError::InvalidArgument(format!("confidence level must be in (0, 1), got {conf_level}")));
    }

    // Scaled deviations from the first rating (exact power of two, see `unit_scale`).
    let sc = unit_scale(ratings);
    let c0 = ratings[0] * sc;
    let d: Vec<f64> = ratings.iter().map(|x| x * sc - c0).collect();
    let row: Vec<f64> = d.chunks_exact(k).map(|r| shifted_mean(r, 0.0)).collect();
    let mut col = vec![0.0; k];
    let mut column = Vec::with_capacity(n);
    for (j, c) in col.iter_mut().enumerate() {
        column.clear();
        column.extend((0..n).map(|i| d[i * k + j]));
        *c = shifted_mean(&column, 0.0);
    }
    let grand = shifted_mean(&d, 0.0);
    let (nf, kf) = (n as f64, k as f64);
    let ssb = kf * row.iter().map(|r| (r - grand) * (r - grand)).sum::<f64>();
    let ssj = nf * col.iter().map(|c| (c - grand) * (c - grand)).sum::<f64>();
    let mut sse = 0.0;
    for (i, r) in d.chunks_exact(k).enumerate() {
        for (x, c) in r.iter().zip(&col) {
            let e = ((x - row[i]) - c) + grand;
            sse += e * e;
        }
    }
    let scale = ratings.iter().fold(0.0_f64, |m, x| m.max(x.abs())) * sc;
    if ss_is_negligible(sse, nk, scale) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: residual (raters differ by constant shifts)") });
    }
    if ss_is_negligible(ssb, nk, scale) {
        return Err(StatsError::ZeroVariance { what: format!("{what}: targets (all target means are equal)") });
    }

    let (df_b, df_j, df_e, df_w) = (nf - 1.0, kf - 1.0, (nf - 1.0) * (kf - 1.0), nf * (kf - 1.0));
    let (msb, msj, mse) = (ssb / df_b, ssj / df_j, sse / df_e);
    let msw = (ssj + sse) / df_w;

    let icc1 = (msb - msw) / (msb + (kf - 1.0) * msw);
    // ICC2 and ICC2k have denominators that can cancel to 0 (then ±∞ in psych); one
    // that is 0 to rounding (64 ε of the sum of its terms' magnitudes) leaves them NaN,
    // reported as `None`.
    let ratio =
        |num: f64, den: f64, size: f64| if den.abs() <= 64.0 * f64::EPSILON * size { f64::NAN } else { num / den };
    let icc2 = ratio(
        msb - mse,
        msb + (kf - 1.0) * mse + kf * (msj - mse) / nf,
        msb + (kf - 1.0) * mse + kf * (msj + mse) / nf,
    );
    let icc3 = (msb - mse) / (msb + (kf - 1.0) * mse);
    let icc1k = (msb - msw) / msb;
    let icc2k = ratio(msb - mse, msb + (msj - mse) / nf, msb + (msj + mse) / nf);
    let icc3k = (msb - mse) / msb;

    let f1 = msb / msw;
    let f3 = msb / mse;
    let p1 = f_sf(f1, df_b, df_w)?;
    let p3 = f_sf(f3, df_b, df_e)?;
    let q = 1.0 - (1.0 - conf_level) / 2.0;

    let f1l = f1 / f_quantile(q, df_b, df_w)?;
    let f1u = f1 * f_quantile(q, df_w, df_b)?;
    let f3l = f3 / f_quantile(q, df_b, df_e)?;
    let f3u = f3 * f_quantile(q, df_e, df_b)?;
    let single = |fl: f64, fu: f64| ((fl - 1.0) / (fl + kf - 1.0), (fu - 1.0) / (fu + kf - 1.0));
    let average = |fl: f64, fu: f64| (1.0 - 1.0 / fl, 1.0 - 1.0 / fu);
    let (l1, u1) = single(f1l, f1u);
    let (l3, u3) = single(f3l, f3u);
    let (l1k, u1k) = average(f1l, f1u);
    let (l3k, u3k) = average(f3l, f3u);

    // ICC2: Satterthwaite's approximate df for the mixture MSB-vs-(MSJ, MSE).
    let fj = msj / mse;
    let a = nf * (1.0 + (kf - 1.0) * icc2) - kf * icc2;
    let vn = df_j * df_b * (kf * icc2 * fj + a).powi(2);
    let vd = df_b * kf * kf * icc2 * icc2 * fj * fj + a * a;
    let v = vn / vd;
    let (l2, u2) = if icc2.is_finite() && v.is_finite() && v > 0.0 {
        let fs = f_quantile(q, df_b, v)?;
        let fss = f_quantile(q, v, df_b)?;
        let mix = kf * msj + (kf * nf - kf - nf) * mse;
        // psych's L and U divided through by F* and F**: the same values, and the limits
        // −n·MSE/mix and 1 when a quantile is +∞ (tiny v), where psych's Inf/Inf is NaN.
        (nf * (msb / fs - mse) / (mix + nf * msb / fs), nf * (msb - mse / fss) / (mix / fss + nf * msb))
    } else {
        // ICC2 undefined (its denominator is 0), so is v: no interval.
        (f64::NAN, f64::NAN)
    };
    let step_up = |r: f64| ratio(r * kf, 1.0 + r * (kf - 1.0), 1.0 + r.abs() * (kf - 1.0));
    let (l2k, u2k) = (step_up(l2), step_up(u2));

    let finite = |v: f64| Some(v).filter(|v| v.is_finite());
    let form = |kind, icc, f, df2, p, (lo, hi): (f64, f64)| IccForm {
        kind,
        icc: finite(icc),
        f,
        df1: df_b,
        df2,
        p,
        ci_low: finite(lo),
        ci_high: finite(hi),
    };
    let forms = vec![
        form(IccKind::Icc1, icc1, f1, df_w, p1, (l1, u1)),
        form(IccKind::Icc2, icc2, f3, df_e, p3, (l2, u2)),
        form(IccKind::Icc3, icc3, f3, df_e, p3, (l3, u3)),
        form(IccKind::Icc1k, icc1k, f1, df_w, p1, (l1k, u1k)),
        form(IccKind::Icc2k, icc2k, f3, df_e, p3, (l2k, u2k)),
        form(IccKind::Icc3k, icc3k, f3, df_e, p3, (l3k, u3k)),
    ];
    let unit2 = (1.0 / sc) * (1.0 / sc);
    Ok(Icc {
        forms,
        n_targets: n,
        k_raters: k,
        ms_targets: msb * unit2,
        ms_raters: msj * unit2,
        ms_error: mse * unit2,
        ms_within: msw * unit2,
        conf_level,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrout_fleiss_table() {
        // Shrout & Fleiss (1979), Table 2: 6 targets × 4 judges; their Table 4 gives
        // ICC(1,1) = .17, ICC(2,1) = .29, ICC(3,1) = .71, ICC(1,4) = .44, ICC(2,4) = .62,
        // ICC(3,4) = .91.
        let x = [
            9.0, 2.0, 5.0, 8.0, 6.0, 1.0, 3.0, 2.0, 8.0, 4.0, 6.0, 8.0, 7.0, 1.0, 2.0, 6.0, 10.0, 5.0, 6.0, 9.0, 6.0,
            2.0, 4.0, 7.0,
        ];
        let res = icc(&x, 6, 4, 0.95).unwrap();
        let got: Vec<f64> = res.forms.iter().map(|f| (f.icc.unwrap() * 100.0).round() / 100.0).collect();
        assert_eq!(got, vec![0.17, 0.29, 0.71, 0.44, 0.62, 0.91]);
        assert_eq!(res.get(IccKind::Icc3k).kind, IccKind::Icc3k);
    }

    #[test]
    fn infinite_quantile_gives_the_limit() {
        // Satterthwaite's v = 0.0032 here, so F*(0.975; 1, v) = +∞ (psych: NaN): the ICC2
        // lower limit is its limit −n·MSE/(k·MSJ + (kn − k − n)MSE) = −MSE/MSJ = −1, and
        // ICC2k's step-up −2/(1 − 1) has no value.
        let res = icc(&[2.0, 7.0, 4.0, 4.0], 2, 2, 0.95).unwrap();
        assert_eq!(res.get(IccKind::Icc2).ci_low, Some(-1.0));
        assert_eq!(res.get(IccKind::Icc2k).ci_low, None);
        assert!(res.forms.iter().all(|f| f.ci_high.is_some()));
    }

    #[test]
    fn zero_denominator_leaves_icc2k_undefined() {
        // MSB = 4, MSJ = 1, MSE = 9: MSB + (MSJ − MSE)/n = 0.
        let res = icc(&[6.0, 2.0, 1.0, 3.0], 2, 2, 0.95).unwrap();
        assert_eq!(res.get(IccKind::Icc2k).icc, None);
        assert_eq!(res.get(IccKind::Icc2).icc, Some(-1.0));
        assert!(res.forms.iter().filter(|f| f.kind != IccKind::Icc2k).all(|f| f.icc.is_some()));
    }

    #[test]
    fn errors() {
        let x = [1.0, 2.0, 2.0, 3.0, 4.0, 4.0];
        assert!(icc(&x, 3, 2, 0.95).is_ok());
        assert!(matches!(icc(&x[..2], 1, 2, 0.95), Err(StatsError::TooFewObservations { .. })));
        assert!(matches!(icc(&x[..3], 3, 1, 0.95), Err(StatsError::TooFewGroups { .. })));
        assert!(matches!(icc(&x[..5], 3, 2, 0.95), Err(StatsError::LengthMismatch { .. })));
        assert!(matches!(icc(&x, 3, 2, 0.0), Err(StatsError::InvalidArgument(_))));
        assert!(matches!(icc(&[1.0, f64::INFINITY, 2.0, 3.0], 2, 2, 0.95), Err(StatsError::NonFinite { .. })));
        // Rater 2 = rater 1 + 1: no residual.
        assert!(matches!(icc(&[1.0, 2.0, 3.0, 4.0, 6.0, 7.0], 3, 2, 0.95), Err(StatsError::ZeroVariance { .. })));
        // Every target has mean 2.
        assert!(matches!(icc(&[1.0, 3.0, 3.0, 1.0, 2.0, 2.0], 3, 2, 0.95), Err(StatsError::ZeroVariance { .. })));
    }
}
