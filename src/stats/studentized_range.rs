//! The studentized range distribution: [`ptukey`], [`ptukey_sf`] and [`qtukey`].
//!
//! Q = R / s, where R is the range (max − min) of k independent standard
//! normals and s = sqrt(χ²_ν / ν) is an independent scaled chi variable with
//! ν degrees of freedom (ν = ∞ means s = 1).
//!
//! # Method
//!
//! Following Copenhaver & Holland (1988), "Computation of the distribution of
//! the maximum studentized range statistic with application to multiple
//! significance testing of simple effects", *J. Statist. Comput. Simul.* 30,
//! 1–15, the probability is a double integral. For ν = ∞,
//!
//! ```text
//! W(w) = P(R ≤ w) = k ∫ φ(z) [Φ(z) − Φ(z − w)]^(k−1) dz,
//! ```
//!
//! and for finite ν, `P(Q ≤ q) = ∫₀^∞ f_ν(s) W(q s) ds` with the scaled chi density
//! `f_ν(s) = 2 (ν/2)^(ν/2) / Γ(ν/2) · s^(ν−1) e^(−ν s²/2)`.
//!
//! The quadrature differs from the paper's Gauss–Legendre panels; it is chosen
//! for an absolute error below 1e-13 and for speed:
//!
//! * **Inner integral** (over z): trapezoidal rule on a uniform grid. The
//!   integrand is entire and decays like a Gaussian, so the trapezoidal rule
//!   converges geometrically (error ~ exp(−c / h²)); the step shrinks slowly with
//!   k, `h_z = 0.62 k^(−0.36)`, and the grid is cut where `k φ(z) Φ(z)^(k−1)`
//!   falls below 1e-19.
//! * **Outer integral** (over s): trapezoidal rule on `s_j = j h_s`, with `h_s`
//!   resolving both the chi density (`h_s ≤ 0.7 / sqrt(2ν)`) and the
//!   transition of `W(q s)` (`q h_s ≤ h_z`). Nodes whose contribution is
//!   provably below e^(−40) of the largest one are skipped, as are inner
//!   integrals where W is 0 or 1 to 1e-19; for small w (up to ~0.5–1.2,
//!   depending on k) W comes from its Taylor series (below) instead. The
//!   lower tail for q above the median is computed as 1 − upper tail, which
//!   needs far fewer nodes.
//! * **Shared normal CDF values.** When `q h_s` and `h_z` are integer multiples
//!   of a common spacing d, every `Φ(z_i − q s_j)` is Φ at a point of one
//!   lattice `z_0 + l d`, so Φ is evaluated only once per lattice point instead
//!   of once per (i, j) pair. This is what makes a call take a few
//!   microseconds; when the lattice would be larger than the direct evaluation
//!   (small q with a very narrow chi density) Φ is evaluated per node.
//! * **Endpoint correction at s = 0.** The outer integrand behaves like
//!   `s^p E(s)` with `p = ν + k − 2` and E even and analytic, so the
//!   trapezoidal rule is spectrally accurate when p is an even integer but has
//!   an algebraic error otherwise. That error is removed with Navot's
//!   generalised Euler–Maclaurin expansion (Navot 1961, *J. Math. and Phys.*
//!   40, 271–276): `h Σ_{j≥1} g(jh) − ∫ g = Σ_i ζ(−p−2i) e_{2i} h^(p+1+2i)`,
//!   where `e_{2i}` are the Taylor coefficients of E. They come from the series
//!   `Φ(z) − Φ(z−w) = w φ(z) Σ_n He_n(z) w^n / (n+1)!` raised to the power
//!   k − 1 and integrated against `k φ(z)^k` by Gauss–Hermite quadrature
//!   (exact for these polynomials).
//! * **Upper tail.** [`ptukey_sf`] integrates `1 − W(w)` directly as
//!   `k ∫ φ(z) [Φ(z)^(k−1) − (Φ(z) − Φ(z−w))^(k−1)] dz`, with the difference of
//!   powers expanded as `b Σ a^(k−2−t) (a−b)^t` (no cancellation) and the z
//!   grid following the mass near z = w/2, so small p-values keep their
//!   relative accuracy.
//!
//! [`qtukey`] inverts by a safeguarded secant iteration on the log probability,
//! started at the Bonferroni bound over the k(k−1)/2 pairs (an upper bound,
//! exact for k = 2).
//!
//! Cost: about 3–6 µs per probability for k ≤ 6 and typical df (1 µs for
//! df = ∞), 20–30 µs per quantile.
//!
//! Checked against `scipy.stats.studentized_range` on a grid of k 2–20,
//! ν 2–1000 and ∞, q 0–10 (and k up to 100, fractional ν), against the exact
//! identity for k = 2,
//! `P(Q ≤ q) = 1 − 2 P(T_ν > q/√2)`, and against high-precision tail values
//! (`tests/it/stats_studentized_range.rs`).

use std::cell::RefCell;

use super::distributions::{ln_gamma, normal_cdf, stirling_delta, t_quantile};
use super::{StatsError, StatsResult};

const LN_2PI: f64 = 1.837_877_066_409_345_5;
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
/// Nodes whose contribution bound is this many nats below the largest are dropped.
const CUT: f64 = 40.0;
/// Integrand values below this (relative to 1) are treated as zero.
const TINY: f64 = 1e-19;
/// Outer step relative to the chi density's scale 1/sqrt(2ν).
const A_S: f64 = 0.7;
/// Largest outer step (keeps the endpoint series short for small ν).
const HS_CAP: f64 = 0.25;
/// Endpoint corrections below this are not computed (they cannot move a
/// result by more than a few ulps; large q, where tiny upper tails occur,
/// forces a small step and so a far smaller correction).
const ENDPOINT_NEGLIGIBLE: f64 = 1e-17;
/// Upper limit on the number of outer nodes (never reached in practice).
const MAX_NODES: usize = 200_000;
/// Half-width (in z) of the window around w/2 that carries the upper-tail mass.
const SF_HALF_WINDOW: f64 = 6.5;

/// P(Q ≤ q) for the studentized range of `k` means with `df` degrees of freedom
/// for the error term (`df` may be `f64::INFINITY`).
///
/// Returns 0 for q ≤ 0 and 1 for q = +∞. Absolute error below 1e-10 (in
/// practice ~1e-14); see the module documentation for the method
/// (Copenhaver & Holland 1988). Equivalent of R's `ptukey(q, k, df)`, but
/// accurate at small df.
///
/// Errors: k < 2, df NaN or ≤ 0, q NaN.
pub fn ptukey(q: f64, k: usize, df: f64) -> StatsResult<f64> {
    check_args(k, df)?;
    if q.is_nan() {
        return Err(StatsError::NonFinite { what: "ptukey: q".to_string(), index: 0 });
    }
    if q <= 0.0 {
        return Ok(0.0);
    }
    if q.is_infinite() {
        return Ok(1.0);
    }
    Ok(probability(q, k, df, Tail::Lower))
}

/// P(Q > q), the upper tail of the studentized range distribution, computed
/// directly (not as 1 − [`ptukey`]) so that small p-values keep their
/// relative accuracy. This is the Tukey HSD adjusted p-value for a studentized
/// range statistic q.
///
/// Returns 1 for q ≤ 0 and 0 for q = +∞. Errors as for [`ptukey`].
pub fn ptukey_sf(q: f64, k: usize, df: f64) -> StatsResult<f64> {
    check_args(k, df)?;
    if q.is_nan() {
        return Err(StatsError::NonFinite { what: "ptukey_sf: q".to_string(), index: 0 });
    }
    if q <= 0.0 {
        return Ok(1.0);
    }
    if q.is_infinite() {
        return Ok(0.0);
    }
    Ok(probability(q, k, df, Tail::Upper))
}

/// The quantile q with P(Q ≤ q) = p (R's `qtukey(p, k, df)`).
///
/// Solved as `ln P(Q > q) = ln(1 − p)` (p > 1/2) or `ln P(Q ≤ q) = ln p` by a
/// secant iteration started at the Bonferroni bound over the k(k−1)/2 pairs,
/// `√2 t_ν(1 − (1−p)/(k(k−1)))` (an upper bound, exact for k = 2), with that
/// bound's slope for the first step. The iteration keeps a bracket and falls
/// back to bisection whenever a step leaves it. It stops once consecutive
/// steps fall below 1e-4 and 1e-9 relative (the next iterate is then accurate
/// to ~1e-15), typically after 4–5 evaluations. The last 16 results are
/// remembered per thread, so repeating a design costs nothing.
///
/// Errors: p outside (0, 1), k < 2, df NaN or ≤ 0.
pub fn qtukey(p: f64, k: usize, df: f64) -> StatsResult<f64> {
    check_args(k, df)?;
    if !(p > 0.0 && p < 1.0) {
        return Err(StatsError::InvalidArgument(format!("qtukey: probability must be in (0, 1), got {p}")));
    }
    // Repeated designs (simulations, one critical value per analysis) ask for the
    // same quantile again and again: remember the last few per thread.
    thread_local! {
        static RECENT: RefCell<Recent<f64>> = const { RefCell::new(Recent::new()) };
    }
    let key = (p.to_bits(), k, df.to_bits());
    if let Some(q) = RECENT.with(|r| r.borrow().get(key)) {
        return Ok(q);
    }
    let q = qtukey_solve(p, k, df)?;
    RECENT.with(|r| r.borrow_mut().insert(key, q));
    Ok(q)
}

/// Whether `ptukey_sf(q, k, df) < alpha`: the decision of a test at level
/// `alpha`, for uses that keep only the decision (power by simulation).
///
/// Away from the critical value the decision needs no integral. With
/// `q_α = qtukey(1 − α, k, df)`, every `q ≥ q_α (1 + δ)` is significant and
/// every `q ≤ q_α (1 − δ)` is not, δ = 10⁻³: over that margin P(Q > q) moves
/// by about `δ q_α |d ln P(Q > q) / dq|`, some 0.5 % of α (2·10⁻⁴ at α = .05,
/// k = 4, ν = 42), many orders of magnitude beyond the error of
/// [`ptukey_sf`] (~1e-14), so the decision is the one `ptukey_sf` gives. The
/// bracket is computed once per (α, k, df) and thread and checked against
/// `ptukey_sf` at both ends; when the check or the quantile fails (e.g. α
/// outside (0, 1)), every q is decided by `ptukey_sf`. Only q inside the
/// margin (a few pairs in 10⁴) cost a p-value.
///
/// Errors as for [`ptukey_sf`].
pub fn ptukey_sf_below(q: f64, k: usize, df: f64, alpha: f64) -> StatsResult<bool> {
    check_args(k, df)?;
    if q.is_nan() {
        return Err(StatsError::NonFinite { what: "ptukey_sf: q".to_string(), index: 0 });
    }
    thread_local! {
        static BRACKETS: RefCell<Recent<Option<(f64, f64)>>> = const { RefCell::new(Recent::new()) };
    }
    let key = (alpha.to_bits(), k, df.to_bits());
    let bracket = match BRACKETS.with(|b| b.borrow().get(key)) {
        Some(bracket) => bracket,
        None => {
            let bracket = decision_bracket(k, df, alpha);
            BRACKETS.with(|b| b.borrow_mut().insert(key, bracket));
            bracket
        }
    };
    match bracket {
        Some((_, hi)) if q >= hi => Ok(true),
        Some((lo, _)) if q <= lo => Ok(false),
        _ => Ok(ptukey_sf(q, k, df)? < alpha),
    }
}

/// Relative half-width δ of the band around the critical value where
/// [`ptukey_sf_below`] computes the p-value.
const DECISION_MARGIN: f64 = 1e-3;

/// `(q_α (1 − δ), q_α (1 + δ))` for [`ptukey_sf_below`], or `None` when the
/// quantile cannot be computed or `ptukey_sf` does not confirm both ends.
fn decision_bracket(k: usize, df: f64, alpha: f64) -> Option<(f64, f64)> {
    let q_alpha = qtukey(1.0 - alpha, k, df).ok()?;
    let (lo, hi) = (q_alpha * (1.0 - DECISION_MARGIN), q_alpha * (1.0 + DECISION_MARGIN));
    let confirmed = ptukey_sf(hi, k, df).ok()? < alpha && ptukey_sf(lo, k, df).ok()? >= alpha;
    confirmed.then_some((lo, hi))
}

/// The last few results of a function of `(x, k, df)` (`x` and `df` as bits),
/// for one thread: simulations ask for the same values again and again.
struct Recent<V> {
    entries: Vec<((u64, usize, u64), V)>,
}

impl<V: Copy> Recent<V> {
    /// Entries kept; the oldest goes first.
    const CAPACITY: usize = 16;

    const fn new() -> Self {
        Recent { entries: Vec::new() }
    }

    fn get(&self, key: (u64, usize, u64)) -> Option<V> {
        self.entries.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    }

    fn insert(&mut self, key: (u64, usize, u64), value: V) {
        if self.entries.len() >= Self::CAPACITY {
            self.entries.remove(0);
        }
        self.entries.push((key, value));
    }
}

fn qtukey_solve(p: f64, k: usize, df: f64) -> StatsResult<f64> {
    let kf = k as f64;
    let sqrt2 = std::f64::consts::SQRT_2;
    let pairs = kf * (kf - 1.0);
    // The lower end of the bracket only serves the bisection fallback, so 0
    // stands in for the k = 2 quantile (saving a t quantile); for k = 2 the
    // upper bound is the exact answer.
    let mut lo = 0.0;
    let mut hi = sqrt2 * t_quantile(1.0 - (1.0 - p) / pairs, df)?;
    if !(hi.is_finite() && hi > 0.0) {
        return Err(StatsError::InvalidArgument(format!("qtukey: no finite quantile for p = {p}, df = {df}")));
    }
    // g increasing in q with its root at the quantile.
    let upper = p > 0.5;
    let target = if upper { (1.0 - p).ln() } else { p.ln() };
    let g = |q: f64| -> f64 {
        if upper {
            target - probability(q, k, df, Tail::Upper).ln()
        } else {
            probability(q, k, df, Tail::Lower).ln() - target
        }
    };
    // The bound is exact; widen only against rounding.
    hi *= 1.0 + 1e-12;
    let (mut x0, mut slope) = if upper {
        // d/dq of −ln(k(k−1) P(T > q/√2)) at the upper bound
        let t = hi / sqrt2;
        (hi, t_density(t, df) / (sqrt2 * (1.0 - p) / pairs))
    } else {
        (0.5 * hi, f64::NAN)
    };
    let mut g0 = g(x0);
    if g0 == 0.0 {
        return Ok(x0);
    }
    let mut x1 = if slope.is_finite() && slope > 0.0 { x0 - g0 / slope } else { x0 - 0.01 * x0 * g0.signum() };
    for _ in 0..200 {
        if !(x1 > lo && x1 < hi && x1.is_finite()) {
            x1 = 0.5 * (lo + hi);
        }
        let g1 = g(x1);
        if g1 < 0.0 || g1.is_nan() {
            lo = x1;
        } else {
            hi = x1;
        }
        if g1 == 0.0 || (g1.abs() < 1e-15) || (x1 - x0).abs() <= 1e-14 * x1 || hi - lo <= 1e-14 * hi {
            return Ok(x1);
        }
        slope = (g1 - g0) / (x1 - x0);
        let x2 = if slope.is_finite() && slope > 0.0 { x1 - g1 / slope } else { 0.5 * (lo + hi) };
        // The secant converges superlinearly (e_(n+1) ≈ C e_n e_(n−1)): once two
        // consecutive steps are small, x2 is accurate far beyond the last step and
        // needs no confirming evaluation.
        if (x2 - x1).abs() <= 1e-9 * x1 && (x1 - x0).abs() <= 1e-4 * x1 && x2 > lo && x2 < hi {
            return Ok(x2);
        }
        x0 = x1;
        g0 = g1;
        x1 = x2;
    }
    Ok(x1)
}

/// Student's t density (the normal density for df = ∞).
fn t_density(t: f64, df: f64) -> f64 {
    if df.is_infinite() {
        return norm_pdf(t);
    }
    let ln = ln_gamma(0.5 * (df + 1.0))
        - ln_gamma(0.5 * df)
        - 0.5 * (df * std::f64::consts::PI).ln()
        - 0.5 * (df + 1.0) * (t * t / df).ln_1p();
    ln.exp()
}

fn check_args(k: usize, df: f64) -> StatsResult<()> {
    if k < 2 {
        return Err(StatsError::TooFewGroups { what: "studentized range".to_string(), needed: 2, got: k });
    }
    if df.is_nan() || df <= 0.0 {
        return Err(StatsError::InvalidArgument(format!(
            "studentized range: degrees of freedom must be > 0, got {df}"
        )));
    }
    Ok(())
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Tail {
    /// P(Q ≤ q)
    Lower,
    /// P(Q > q)
    Upper,
}

#[inline]
fn norm_pdf(x: f64) -> f64 {
    FRAC_1_SQRT_2PI * (-0.5 * x * x).exp()
}

/// Inner-integral step for k means.
fn hz_max(k: usize) -> f64 {
    0.62 * (k as f64).powf(-0.36)
}

/// z range outside which `k φ(z) Φ(z)^(k−1)` (and so both inner integrands) is below TINY.
fn z_bounds(k: usize) -> (f64, f64) {
    let kf = k as f64;
    // For z ≤ −1, Φ(z) ≤ φ(z), so the integrand is at most k φ(z)^k.
    let zl2 = 2.0 / kf * ((kf / TINY).ln() - 0.5 * kf * LN_2PI);
    let zlo = -zl2.max(1.0).sqrt();
    let zhi = (2.0 * (kf * FRAC_1_SQRT_2PI / TINY).ln()).sqrt();
    (zlo, zhi)
}

/// w above which 1 − W(w) < TINY, from 1 − W(w) ≤ k(k−1) Φ(−w/√2) ≤ k(k−1) φ(x)/x.
fn w_saturated(k: usize) -> f64 {
    let c = ((k * (k - 1)) as f64).ln() - TINY.ln();
    let mut x: f64 = 9.0;
    for _ in 0..4 {
        x = (2.0 * (c - (x * (2.0 * std::f64::consts::PI).sqrt()).ln())).max(1.0).sqrt();
    }
    std::f64::consts::SQRT_2 * x
}

/// w below which W(w) < TINY, from W(w) ≤ k (w φ(0))^(k−1).
fn w_negligible(k: usize) -> f64 {
    let m = (k - 1) as f64;
    (TINY / k as f64).powf(1.0 / m) / FRAC_1_SQRT_2PI
}

/// ln of an upper bound of W(w) (Lower) or 1 − W(w) (Upper); concave in w.
#[inline]
fn ln_bound(tail: Tail, k: usize, ln_w: f64, w: f64) -> f64 {
    match tail {
        Tail::Lower => ((k as f64).ln() + (k - 1) as f64 * (ln_w - 0.5 * LN_2PI)).min(0.0),
        Tail::Upper => {
            // Φ(−x) ≤ e^(−x²/2) / 2 (Chernoff), x = w/√2
            let ln_phi_tail = -0.25 * w * w - std::f64::consts::LN_2;
            (((k * (k - 1)) as f64).ln() + ln_phi_tail).min(0.0)
        }
    }
}

/// The scaled chi density f_ν(s) of s = sqrt(χ²_ν/ν), evaluated in log form
/// without the cancellation of the textbook expression at large ν:
/// `ln f = ln 2 + ½ ln(x/2π) − δ(x) − ln s − x (s² − 1 − ln s²)`, x = ν/2,
/// with δ the remainder of Stirling's series for ln Γ.
struct ChiDensity {
    x: f64,
    /// ln 2 + ½ ln(x/2π) − δ(x)
    lc: f64,
}

impl ChiDensity {
    fn new(nu: f64) -> Self {
        let x = 0.5 * nu;
        let lc = std::f64::consts::LN_2 + 0.5 * (x.ln() - LN_2PI) - stirling_delta(x);
        ChiDensity { x, lc }
    }

    #[inline]
    fn ln_pdf(&self, s: f64, ln_s: f64) -> f64 {
        let t = (s - 1.0) * (s + 1.0);
        let d = if t.abs() < 0.1 {
            // y − 1 − ln y = t²/(2+t) − 2(u³/3 + u⁵/5 + …), u = t/(2+t)  (y = 1 + t)
            let u = t / (2.0 + t);
            let u2 = u * u;
            let series = 1.0 / 3.0
                + u2 * (1.0 / 5.0 + u2 * (1.0 / 7.0 + u2 * (1.0 / 9.0 + u2 * (1.0 / 11.0 + u2 * (1.0 / 13.0)))));
            t * t / (2.0 + t) - 2.0 * u * u2 * series
        } else {
            t - 2.0 * ln_s
        };
        self.lc - ln_s - self.x * d
    }

    /// ln of c in f_ν(s) = c s^(ν−1) e^(−ν s²/2).
    fn ln_c(&self) -> f64 {
        self.lc + self.x
    }

    /// Mode of f_ν.
    fn mode(&self) -> f64 {
        let nu = 2.0 * self.x;
        ((nu - 1.0).max(0.0) / nu).sqrt()
    }
}

/// The inner z grid: nodes z_i = zlo + i h with trapezoid weights h k φ(z_i)
/// and the values Φ(z_i).
struct InnerGrid {
    k: usize,
    wz: Vec<f64>,
    a: Vec<f64>,
}

/// Which inner integral a node needs.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Inner {
    /// W(w) = k ∫ φ(z) (Φ(z) − Φ(z−w))^(k−1) dz
    W,
    /// 1 − W(w), integrated directly
    V,
}

impl InnerGrid {
    /// Index window [lo, hi) of the nodes that carry the integrand for w;
    /// `n_max` caps hi (the grid length, or usize::MAX while sizing it).
    #[inline]
    fn window(k: usize, h: f64, zlo: f64, zhi: f64, inner: Inner, w: f64) -> (usize, usize) {
        let idx = |z: f64| -> usize { (((z - zlo) / h).ceil().max(0.0) as usize) + 1 };
        match inner {
            Inner::W => {
                // For z ≥ w, Φ(z) − Φ(z−w) ≤ Φ(w−z) ≤ e^(−(z−w)²/2)/2, so the integrand is
                // below TINY once z² + m(z−w)² ≥ 2L, L = ln(k / (√(2π) 2^m TINY)).
                let m = (k - 1) as f64;
                let kf = k as f64;
                let l2 = 2.0 * ((kf / TINY).ln() - 0.5 * LN_2PI - m * std::f64::consts::LN_2);
                let disc = kf * l2 - m * w * w;
                let zh = if disc > 0.0 { ((m * w + disc.sqrt()) / kf).max(w) } else { w };
                (0, idx(zh.min(zhi)))
            }
            Inner::V => {
                // The mass of 1 − W(w) ~ e^(−w²/4) sits near z = w/2; beyond, the tail of
                // the maximum's density k φ(z) must fall below e^(−40) of it.
                let zl = 0.5 * w - SF_HALF_WINDOW;
                let zh = (0.5 * w + SF_HALF_WINDOW).max((0.5 * w * w + 2.0 * CUT).sqrt()).max(zhi);
                let lo = if zl > zlo { ((zl - zlo) / h).floor() as usize } else { 0 };
                (lo, idx(zh))
            }
        }
    }

    /// Grid with n nodes; `phi(i)` supplies Φ(z_i).
    fn new(k: usize, h: f64, zlo: f64, n: usize, phi: impl Fn(usize) -> f64) -> Self {
        let kh = k as f64 * h;
        let mut wz = Vec::with_capacity(n);
        let mut a = Vec::with_capacity(n);
        // φ(z_{i+1}) = φ(z_i) e^(−z_i h − h²/2): a two-multiplication recurrence,
        // restarted every 16 nodes to keep the rounding error at a few ulps.
        let step2 = (-h * h).exp();
        let mut dens = 0.0;
        let mut ratio = 0.0;
        for i in 0..n {
            let z = zlo + i as f64 * h;
            if i % 16 == 0 {
                dens = norm_pdf(z);
                ratio = (-z * h - 0.5 * h * h).exp();
            } else {
                dens *= ratio;
                ratio *= step2;
            }
            wz.push(kh * dens);
            a.push(phi(i));
        }
        InnerGrid { k, wz, a }
    }

    /// The inner integral for one w, W(w) or 1 − W(w), given
    /// `b[t] = Φ(z_(lo+t) − w)` for the nodes lo, lo+1, … of its window.
    #[inline]
    fn integrate(&self, inner: Inner, lo: usize, b: &[f64]) -> f64 {
        let hi = lo + b.len();
        let (a, wz) = (&self.a[lo..hi], &self.wz[lo..hi]);
        // The exponent k − 1 as a compile-time constant lets the power unroll.
        macro_rules! dispatch {
            ($($m:literal)*) => {
                match (inner, self.k - 1) {
                    $((Inner::W, $m) => lower_sum::<$m>(a, wz, b),
                      (Inner::V, $m) => upper_sum::<$m>(a, wz, b),)*
                    (Inner::W, m) => lower_sum_dyn(a, wz, b, m as i32),
                    (Inner::V, m) => upper_sum_dyn(a, wz, b, m as i32),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19)
    }
}

/// Σ wz (a − b)^M.
#[inline]
fn lower_sum<const M: i32>(a: &[f64], wz: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for ((&ai, &wi), &bi) in a.iter().zip(wz).zip(b) {
        sum += wi * (ai - bi).powi(M);
    }
    sum
}

fn lower_sum_dyn(a: &[f64], wz: &[f64], b: &[f64], m: i32) -> f64 {
    let mut sum = 0.0;
    for ((&ai, &wi), &bi) in a.iter().zip(wz).zip(b) {
        sum += wi * (ai - bi).powi(m);
    }
    sum
}

/// Σ wz (a^M − c^M), c = a − b, as Σ wz b Σ_{t<M} a^(M−1−t) c^t (no cancellation).
#[inline]
fn upper_sum<const M: i32>(a: &[f64], wz: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for ((&ai, &wi), &bi) in a.iter().zip(wz).zip(b) {
        let c = ai - bi;
        let mut s = 1.0;
        let mut pa = 1.0;
        for _ in 1..M {
            pa *= ai;
            s = s * c + pa;
        }
        sum += wi * bi * s;
    }
    sum
}

fn upper_sum_dyn(a: &[f64], wz: &[f64], b: &[f64], m: i32) -> f64 {
    let mut sum = 0.0;
    for ((&ai, &wi), &bi) in a.iter().zip(wz).zip(b) {
        sum += wi * diff_of_powers(ai, ai - bi, bi, m);
    }
    sum
}

/// a^m − c^m for 0 ≤ c ≤ a, with b = a − c, without cancellation:
/// b Σ_{t<m} a^(m−1−t) c^t (Horner in c), or −a^m expm1(m ln1p(−b/a)) for large m.
#[inline]
fn diff_of_powers(a: f64, c: f64, b: f64, m: i32) -> f64 {
    if b <= 0.0 {
        return 0.0;
    }
    if m <= 24 {
        let mut s = 1.0;
        let mut pa = 1.0;
        for _ in 1..m {
            pa *= a;
            s = s * c + pa;
        }
        b * s
    } else if a > 0.0 {
        -a.powi(m) * (m as f64 * (-b / a).ln_1p()).exp_m1()
    } else {
        0.0
    }
}

/// Dispatch on df.
fn probability(q: f64, k: usize, df: f64, tail: Tail) -> f64 {
    let p = if df.is_infinite() { infinite_df(q, k, tail) } else { finite_df(q, k, df, tail) };
    p.clamp(0.0, 1.0)
}

/// ν = ∞: the range distribution itself, W(q) or 1 − W(q).
fn infinite_df(q: f64, k: usize, tail: Tail) -> f64 {
    match tail {
        Tail::Lower if q >= w_saturated(k) => return 1.0,
        Tail::Upper if q <= w_negligible(k) => return 1.0,
        _ => {}
    }
    let h = hz_max(k);
    let (zlo, zhi) = z_bounds(k);
    // The upper tail is 1 − W while W ≤ 1/2 (no loss of relative accuracy).
    let inner = if tail == Tail::Upper && q >= range_median(k) { Inner::V } else { Inner::W };
    let (lo, hi) = InnerGrid::window(k, h, zlo, zhi, inner, q);
    let grid = InnerGrid::new(k, h, zlo, hi, |i| normal_cdf(zlo + i as f64 * h));
    let b: Vec<f64> = (lo..hi).map(|i| normal_cdf(zlo + i as f64 * h - q)).collect();
    let val = grid.integrate(inner, lo, &b);
    match (tail, inner) {
        (Tail::Upper, Inner::W) => 1.0 - val,
        _ => val,
    }
}

/// Index of the largest value of a unimodal sequence `f(j).1`, j ≥ 1: gallop from
/// `start` in the rising direction, then ternary search in the last bracket.
fn peak_node(f: &impl Fn(usize) -> (f64, f64), start: usize) -> usize {
    let v = |j: usize| f(j).1;
    let v0 = v(start);
    let (mut lo, mut hi);
    if v(start + 1) > v0 {
        let mut prev = start;
        let mut step = 1;
        loop {
            let next = prev + step;
            if v(next) <= v(prev) {
                lo = prev.saturating_sub(step / 2).max(start);
                hi = next;
                break;
            }
            prev = next;
            step *= 2;
        }
    } else if start > 1 && v(start - 1) > v0 {
        let mut prev = start;
        let mut step = 1;
        loop {
            let next = prev.saturating_sub(step).max(1);
            if next == prev || v(next) <= v(prev) {
                lo = next;
                hi = (prev + step / 2).min(start);
                break;
            }
            prev = next;
            step *= 2;
        }
    } else {
        return start;
    }
    while hi - lo > 2 {
        let m1 = lo + (hi - lo) / 3;
        let m2 = hi - (hi - lo) / 3;
        if v(m1) < v(m2) {
            lo = m1 + 1;
        } else {
            hi = m2 - 1;
        }
    }
    (lo..=hi).max_by(|&a, &b| v(a).total_cmp(&v(b))).unwrap_or(lo)
}

/// W(w) for small w from its Taylor series, `W(w) = w^(k−1) G(0) Σ_i g̃_i w^(2i)`
/// (the coefficients of [`g_taylor`]), used where the first omitted term is
/// below 1e-15 relative: w up to about 1.2 (k = 2), 0.95 (k = 4), 0.5 (k = 20).
struct SmallW {
    ln_g0: f64,
    m: i32,
    g: [f64; NAVOT_TERMS],
    /// Largest w for which the series is used.
    w_max: f64,
}

impl SmallW {
    /// No k uses the series beyond this w.
    const W_MAX: f64 = 1.2;

    fn new(k: usize) -> Self {
        let m = (k - 1) as f64;
        let g = g_taylor(k);
        let last = g[NAVOT_TERMS - 1].abs();
        let ratio = (last / g[NAVOT_TERMS - 2].abs()).min(1.0);
        // next term ≈ last · ratio · w^(2·NAVOT_TERMS)
        let w_max = if last > 0.0 && ratio.is_finite() {
            (1e-15 / (3.0 * last * ratio)).powf(1.0 / (2 * NAVOT_TERMS) as f64).min(Self::W_MAX)
        } else {
            0.0
        };
        SmallW { ln_g0: 0.5 * (k as f64).ln() - 0.5 * m * LN_2PI, m: m as i32, g, w_max }
    }

    #[inline]
    fn eval(&self, w: f64) -> f64 {
        let w2 = w * w;
        let mut sum = 0.0;
        for gi in self.g.iter().rev() {
            sum = sum * w2 + gi;
        }
        self.ln_g0.exp() * w.powi(self.m) * sum
    }
}

/// Rough median of the range of k standard normals (only used to pick the cheaper tail).
fn range_median(k: usize) -> f64 {
    0.131 + 1.188 * (k as f64).ln()
}

/// Finite ν: trapezoidal rule over s = j h_s with the lattice of Φ values and
/// the endpoint correction (see the module documentation).
fn finite_df(q: f64, k: usize, nu: f64, tail: Tail) -> f64 {
    let chi = ChiDensity::new(nu);
    // The cdf for q well above the median is computed as 1 − sf: it needs far fewer
    // nodes (the scale of s is at least 1/2 even when the mode is 0, ν ≤ 1).
    if tail == Tail::Lower && q * chi.mode().max(0.5) > range_median(k) {
        return 1.0 - finite_df(q, k, nu, Tail::Upper);
    }
    let hzm = hz_max(k);
    let sigma = 1.0 / (2.0 * nu).sqrt();
    let mut hs_max = (A_S * sigma).min(hzm / q).min(HS_CAP);
    // Shrink the step until the endpoint series converge fast wherever they matter.
    let ends = EndpointSeries::new(q, k, nu, &chi);
    let plans = |h: f64| -> (EndPlan, EndPlan) {
        let f = if tail == Tail::Upper { ends.f.plan(h) } else { EndPlan::Skip };
        (ends.fw.plan(h), f)
    };
    for _ in 0..40 {
        let (a, b) = plans(hs_max);
        if a != EndPlan::Shrink && b != EndPlan::Shrink {
            break;
        }
        hs_max *= 0.85;
    }
    // Common lattice spacing d with h_z = rz d and q h_s = rw d.
    let hw = q * hs_max;
    let (d, rz, rw) = if hw >= hzm {
        (hzm, 1usize, ((hw / hzm).floor() as usize).max(1))
    } else {
        (hw, ((hzm / hw).floor() as usize).max(1), 1usize)
    };
    let hz = rz as f64 * d;
    let hs = rw as f64 * d / q;
    let ln_hs = hs.ln();
    let ln_q = q.ln();

    // Contribution bound of node j (ln), concave in j.
    let node_ln = |j: usize| -> (f64, f64) {
        let s = j as f64 * hs;
        let ln_s = s.ln();
        let lf = chi.ln_pdf(s, ln_s);
        (lf, lf + ln_bound(tail, k, ln_q + ln_s, q * s))
    };
    let j_peak = peak_node(&node_ln, ((chi.mode() / hs).round() as usize).max(1));
    let peak = node_ln(j_peak).1;
    // Active nodes: walk outwards while within CUT of the peak.
    let floor = peak - CUT;
    let mut nodes: Vec<(usize, f64)> = Vec::with_capacity(64);
    let mut j = j_peak;
    while nodes.len() < MAX_NODES {
        let (lf, lb) = node_ln(j);
        if lb < floor {
            break;
        }
        nodes.push((j, lf));
        if j == 1 {
            break;
        }
        j -= 1;
    }
    nodes.reverse();
    let mut j = j_peak + 1;
    // (the cap is a safety net: the step choices above keep the count in the hundreds)
    while nodes.len() < MAX_NODES {
        let (lf, lb) = node_ln(j);
        if lb < floor {
            break;
        }
        nodes.push((j, lf));
        j += 1;
    }

    // What each node needs: nothing (the inner integral is 0 or 1 to within TINY),
    // W, or 1 − W directly (upper tail beyond the median; below it 1 − W is accurate).
    let w_sat = w_saturated(k);
    let w_neg = w_negligible(k);
    let w_med = range_median(k);
    let need = |j: usize| -> Option<Inner> {
        let w = j as f64 * hs * q;
        match tail {
            Tail::Lower if w >= w_sat => None,
            Tail::Upper if w <= w_neg => None,
            Tail::Upper if w >= w_med => Some(Inner::V),
            _ => Some(Inner::W),
        }
    };
    // Small w: W from its Taylor series instead of the inner integral.
    let small = if (nodes[0].0 as f64) * hs * q < SmallW::W_MAX { Some(SmallW::new(k)) } else { None };
    let by_series = |j: usize| -> bool {
        match &small {
            Some(sw) => need(j) == Some(Inner::W) && (j as f64) * hs * q <= sw.w_max,
            None => false,
        }
    };
    let (zlo, zhi) = z_bounds(k);
    // (node, inner kind, window) for the nodes with an inner integral
    let mut busy: Vec<(usize, Inner, usize, usize)> = Vec::with_capacity(nodes.len());
    let mut n_grid = 0usize;
    for &(j, _) in &nodes {
        if by_series(j) {
            continue;
        }
        if let Some(inner) = need(j) {
            let (lo, hi) = InnerGrid::window(k, hz, zlo, zhi, inner, j as f64 * hs * q);
            n_grid = n_grid.max(hi);
            busy.push((j, inner, lo, hi));
        }
    }
    let series_value = |j: usize| -> f64 {
        let w = (j as f64) * hs * q;
        let v = small.as_ref().map_or(0.0, |sw| sw.eval(w));
        if tail == Tail::Upper {
            1.0 - v
        } else {
            v
        }
    };

    let mut total = 0.0;
    if busy.is_empty() {
        for &(j, lf) in &nodes {
            let x = if by_series(j) { series_value(j) } else { 1.0 };
            total += (ln_hs + lf).exp() * x;
        }
    } else {
        // Lattice index range l = i rz − j rw over the busy windows; with rz = 1 the
        // lattice also supplies Φ(z_i) (l = i).
        let mut l_min = i64::MAX;
        let mut l_max = i64::MIN;
        let mut direct_evals = n_grid;
        for &(j, _, lo, hi) in &busy {
            if hi > lo {
                l_min = l_min.min(lo as i64 * rz as i64 - (j * rw) as i64);
                l_max = l_max.max((hi - 1) as i64 * rz as i64 - (j * rw) as i64);
                direct_evals += hi - lo;
            }
        }
        if rz == 1 {
            l_max = l_max.max(n_grid as i64 - 1);
        }
        let lattice_evals = (l_max - l_min + 1).max(0) as usize + if rz == 1 { 0 } else { n_grid };
        let use_lattice = lattice_evals < direct_evals;
        let lattice: Vec<f64> =
            if use_lattice { (l_min..=l_max).map(|l| normal_cdf(zlo + l as f64 * d)).collect() } else { Vec::new() };
        let grid = if use_lattice && rz == 1 {
            InnerGrid::new(k, hz, zlo, n_grid, |i| lattice[(i as i64 - l_min) as usize])
        } else {
            InnerGrid::new(k, hz, zlo, n_grid, |i| normal_cdf(zlo + i as f64 * hz))
        };
        let mut buf: Vec<f64> = Vec::with_capacity(n_grid);
        let mut next = 0;
        for &(j, lf) in &nodes {
            let weight = (ln_hs + lf).exp();
            if next >= busy.len() || busy[next].0 != j {
                total += weight * if by_series(j) { series_value(j) } else { 1.0 };
                continue;
            }
            let (_, inner, lo, hi) = busy[next];
            next += 1;
            let val = if hi <= lo {
                0.0
            } else if use_lattice {
                // Φ(z_i − w_j) = lattice[i rz − j rw − l_min]
                let start = (lo as i64 * rz as i64 - (j * rw) as i64 - l_min) as usize;
                if rz == 1 {
                    grid.integrate(inner, lo, &lattice[start..start + (hi - lo)])
                } else {
                    buf.clear();
                    buf.extend(lattice[start..].iter().step_by(rz).take(hi - lo));
                    grid.integrate(inner, lo, &buf)
                }
            } else {
                let w = j as f64 * hs * q;
                buf.clear();
                buf.extend((lo..hi).map(|i| normal_cdf(zlo + i as f64 * hz - w)));
                grid.integrate(inner, lo, &buf)
            };
            let val = if tail == Tail::Upper && inner == Inner::W { 1.0 - val } else { val };
            total += weight * val;
        }
    }

    // Endpoint corrections at s = 0 (Navot): subtract the trapezoid error.
    let (plan_fw, plan_f) = plans(hs);
    let corr_fw = if plan_fw == EndPlan::Skip { 0.0 } else { navot_fw(q, k, nu, &chi, hs) };
    match tail {
        Tail::Lower => total - corr_fw,
        Tail::Upper => {
            let corr_f = if plan_f == EndPlan::Skip { 0.0 } else { navot_f(nu, &chi, hs) };
            total - corr_f + corr_fw
        }
    }
}

/// What to do about one endpoint series at a given step.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum EndPlan {
    /// The trapezoid's endpoint error is negligible.
    Skip,
    /// Subtract the series (it converges to the needed accuracy).
    Apply,
    /// The step is too large for the series to converge fast enough.
    Shrink,
}

/// Shape of one endpoint series Σ_i ζ(−p−2i) e_{2i} h^(p+1+2i) for an
/// integrand s^p E(s) with E(s) ≈ e_0 e^(−γ s²).
struct SeriesShape {
    p: f64,
    /// ln |e_0|
    ln_e0: f64,
    gamma: f64,
    /// The series vanishes identically (p = 2, 4, 6, …: ζ(−p−2i) = 0).
    vanishes: bool,
    /// Number of terms that can be summed.
    terms: usize,
}

impl SeriesShape {
    fn new(p: f64, ln_e0: f64, gamma: f64, terms: usize) -> Self {
        SeriesShape { p, ln_e0, gamma, vanishes: p != 0.0 && sin_half_pi(p) == 0.0, terms }
    }

    /// Decide from magnitudes alone. For a Gaussian-like E the trapezoid error
    /// `∫ s^p E(s) e^(−2πi s/h) ds` is the endpoint series while
    /// Ω² = (2π/h)²/γ > 8p; below that the saddle point of the integrand takes
    /// over and the error is of the order of the (negligible) spectral error
    /// e^(−Ω²/8). Consecutive terms have the ratio
    /// `r (p+2i+1)(p+2i+2) / ((p+1)(p+2)(i+1))`, r = (p+1)(p+2) h² γ / 4π².
    fn plan(&self, h: f64) -> EndPlan {
        if self.vanishes {
            return EndPlan::Skip;
        }
        if self.p == 0.0 {
            // ζ(0) h E(0) is the whole series (ζ(−2), ζ(−4), … vanish).
            return EndPlan::Apply;
        }
        let four_pi2 = 4.0 * std::f64::consts::PI.powi(2);
        let hg = h * h * self.gamma;
        if four_pi2 / hg <= 8.0 * self.p {
            return EndPlan::Skip;
        }
        let p = self.p;
        // ln |ζ(−p)| within ln ζ(1+p) ≤ 0.5 (p ≥ 1), added as a margin
        let lz = std::f64::consts::LN_2 - (p + 1.0) * LN_2PI + sin_half_pi(p).abs().ln() + ln_gamma(1.0 + p) + 0.5;
        let ln_t0 = self.ln_e0 + lz + (p + 1.0) * h.ln();
        let r = (p + 1.0) * (p + 2.0) * hg / four_pi2;
        let mut rel = 1.0;
        let mut sum = 1.0;
        for i in 0..self.terms {
            let fi = i as f64;
            rel *= r * (p + 2.0 * fi + 1.0) * (p + 2.0 * fi + 2.0) / ((p + 1.0) * (p + 2.0) * (fi + 1.0));
            if i + 1 < self.terms {
                sum += rel;
            }
        }
        if ln_t0 + sum.ln() < ENDPOINT_NEGLIGIBLE.ln() {
            EndPlan::Skip
        } else if ln_t0 + rel.ln() < TINY.ln() + 2.0 {
            EndPlan::Apply
        } else {
            EndPlan::Shrink
        }
    }
}

/// The two endpoint series of the finite-df integral: f_ν W (p = ν + k − 2)
/// and f_ν alone (p = ν − 1, needed for the upper tail).
struct EndpointSeries {
    fw: SeriesShape,
    f: SeriesShape,
}

impl EndpointSeries {
    fn new(q: f64, k: usize, nu: f64, chi: &ChiDensity) -> Self {
        let m = (k - 1) as f64;
        let x = 0.5 * nu;
        let ln_g0 = 0.5 * (k as f64).ln() - 0.5 * m * LN_2PI;
        // G(w)/G(0) = 1 − (k−1)(k+2) w² / (24k) + …
        let beta = m * (k as f64 + 2.0) / (24.0 * k as f64);
        EndpointSeries {
            fw: SeriesShape::new(nu + m - 1.0, chi.ln_c() + m * q.ln() + ln_g0, x + beta * q * q, NAVOT_TERMS),
            f: SeriesShape::new(nu - 1.0, chi.ln_c(), x, NAVOT_TERMS_F),
        }
    }
}

/// sin(π y / 2), exactly 0 at even integers.
fn sin_half_pi(y: f64) -> f64 {
    let r = y.rem_euclid(4.0);
    if r == 0.0 || r == 2.0 {
        0.0
    } else if r == 1.0 {
        1.0
    } else if r == 3.0 {
        -1.0
    } else {
        (0.5 * std::f64::consts::PI * r).sin()
    }
}

/// Riemann ζ(s) for real s > 0, s ≠ 1, by Euler–Maclaurin summation.
fn zeta(s: f64) -> f64 {
    if s > 20.0 {
        // the next term, 6^(−s), is below 3e-16
        return 1.0 + 2f64.powf(-s) + 3f64.powf(-s) + 4f64.powf(-s) + 5f64.powf(-s);
    }
    const N: f64 = 16.0;
    // B_{2j} / (2j)!
    const B: [f64; 6] = [
        1.0 / 12.0,
        -1.0 / 720.0,
        1.0 / 30_240.0,
        -1.0 / 1_209_600.0,
        1.0 / 47_900_160.0,
        -691.0 / 1_307_674_368_000.0,
    ];
    let mut sum = 0.0;
    for n in 1..16 {
        sum += (n as f64).powf(-s);
    }
    let nps = N.powf(-s);
    sum += N * nps / (s - 1.0) + 0.5 * nps;
    // term_j = B_{2j}/(2j)! · s(s+1)…(s+2j−2) · N^(−s−2j+1)
    let mut rising = s;
    let mut npow = nps / N;
    for (j, b) in B.iter().enumerate() {
        sum += b * rising * npow;
        let jj = j as f64;
        rising *= (s + 2.0 * jj + 1.0) * (s + 2.0 * jj + 2.0);
        npow /= N * N;
    }
    sum
}

/// ζ(−y) as (sign, ln |ζ(−y)|) for y > −1, from the functional equation
/// ζ(−y) = −2 (2π)^(−y−1) sin(πy/2) Γ(1+y) ζ(1+y); None where it is 0
/// (y = 2, 4, 6, …).
fn zeta_neg(y: f64) -> Option<(f64, f64)> {
    if y == 0.0 {
        return Some((-1.0, (0.5f64).ln()));
    }
    let sn = sin_half_pi(y);
    if sn == 0.0 {
        return None;
    }
    let z = zeta(1.0 + y);
    let sign = -sn.signum() * z.signum();
    let ln_abs = std::f64::consts::LN_2 - (y + 1.0) * LN_2PI + sn.abs().ln() + ln_gamma(1.0 + y) + z.abs().ln();
    Some((sign, ln_abs))
}

/// Number of terms kept in the endpoint series of f_ν W (limited by the
/// Taylor expansion of G) and of f_ν alone (analytic coefficients).
const NAVOT_TERMS: usize = 12;
const NAVOT_TERMS_F: usize = 24;
/// Series length for the Taylor expansion of G(w) = W(w)/w^(k−1): w^0 … w^22.
const NT: usize = 2 * NAVOT_TERMS - 1;

/// Truncated product of power series.
fn series_mul(a: &[f64; NT], b: &[f64; NT]) -> [f64; NT] {
    let mut c = [0.0; NT];
    for i in 0..NT {
        if a[i] == 0.0 {
            continue;
        }
        for j in 0..NT - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}

/// Even Taylor coefficients of G(w) / G(0), where W(w) = w^(k−1) G(w) and
/// G(0) = √k (2π)^(−(k−1)/2). Index i holds the coefficient of w^(2i).
///
/// G(w) = k ∫ φ(z)^k A(z, w)^(k−1) dz with A = Σ_n He_n(z) w^n / (n+1)!; the
/// coefficient of w^n in A^(k−1) is a polynomial of degree n in z, integrated
/// exactly by 12-point Gauss–Hermite quadrature after z = x/√k.
fn g_taylor(k: usize) -> [f64; NAVOT_TERMS] {
    thread_local! {
        static CACHE: RefCell<Vec<(usize, [f64; NAVOT_TERMS])>> = const { RefCell::new(Vec::new()) };
    }
    if let Some(g) = CACHE.with(|c| c.borrow().iter().find(|(kk, _)| *kk == k).map(|(_, g)| *g)) {
        return g;
    }
    let g = g_taylor_uncached(k);
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if c.len() >= 32 {
            c.remove(0);
        }
        c.push((k, g));
    });
    g
}

fn g_taylor_uncached(k: usize) -> [f64; NAVOT_TERMS] {
    // Probabilists' Gauss–Hermite nodes and weights (weight e^(−x²/2), Σ w = √(2π)),
    // from numpy.polynomial.hermite_e.hermegauss(12): exact to degree 23.
    const GH: [(f64, f64); 12] = [
        (-5.500901704467748, 3.7597598482865037e-07),
        (-4.2718258479322815, 0.00012125024496584478),
        (-3.2237098287700974, 0.005523056331146614),
        (-2.259464451000799, 0.07298471318473872),
        (-1.3403751971516167, 0.36839175806947677),
        (-0.44440300194413895, 0.8062929835091874),
        (0.44440300194413895, 0.8062929835091874),
        (1.3403751971516167, 0.36839175806947677),
        (2.259464451000799, 0.07298471318473872),
        (3.2237098287700974, 0.005523056331146614),
        (4.2718258479322815, 0.00012125024496584478),
        (5.500901704467748, 3.7597598482865037e-07),
    ];
    let m = k - 1;
    let sk = (k as f64).sqrt();
    let mut acc = [0.0; NT];
    for &(x, wt) in GH.iter() {
        let z = x / sk;
        let mut a = [0.0; NT];
        let (mut he_prev, mut he) = (1.0, z); // He_0, He_1
        let mut fact = 1.0; // (n+1)!
        a[0] = 1.0;
        for (n, an) in a.iter_mut().enumerate().skip(1) {
            fact *= (n + 1) as f64;
            *an = he / fact;
            let next = z * he - n as f64 * he_prev;
            he_prev = he;
            he = next;
        }
        // a^m by binary exponentiation
        let mut result = [0.0; NT];
        result[0] = 1.0;
        let mut base = a;
        let mut e = m;
        while e > 0 {
            if e & 1 == 1 {
                result = series_mul(&result, &base);
            }
            e >>= 1;
            if e > 0 {
                base = series_mul(&base, &base);
            }
        }
        for n in 0..NT {
            acc[n] += wt * result[n];
        }
    }
    let norm = 1.0 / (2.0 * std::f64::consts::PI).sqrt();
    let mut g = [0.0; NAVOT_TERMS];
    for i in 0..NAVOT_TERMS {
        g[i] = acc[2 * i] * norm;
    }
    g
}

/// Trapezoid error `h Σ_{j≥1} g(jh) − ∫ g` for g(s) = f_ν(s) W(q s) = s^p E(s),
/// p = ν + k − 2, E(s) = c_ν q^(k−1) G(0) e^(−ν s²/2) Σ_i g̃_i (q s)^(2i).
fn navot_fw(q: f64, k: usize, nu: f64, chi: &ChiDensity, h: f64) -> f64 {
    let m = (k - 1) as f64;
    let p = nu + m - 1.0;
    let ln_g0 = 0.5 * (k as f64).ln() - 0.5 * m * LN_2PI;
    let ln_pref = chi.ln_c() + m * q.ln() + ln_g0 + (p + 1.0) * h.ln();
    let g = g_taylor(k);
    let x = 0.5 * nu;
    let q2 = q * q;
    let h2 = h * h;
    let mut sum = 0.0;
    let mut last = f64::INFINITY;
    for j in 0..NAVOT_TERMS {
        let Some((sign, lz)) = zeta_neg(p + 2.0 * j as f64) else { continue };
        // coefficient of s^(2j) in e^(−x s²) Σ_i g̃_i q^(2i) s^(2i)
        let mut coef = 0.0;
        let mut qpow = 1.0;
        for (i, gi) in g.iter().enumerate().take(j + 1) {
            let r = j - i;
            let mut e = 1.0;
            for t in 1..=r {
                e *= -x / t as f64;
            }
            coef += e * gi * qpow;
            qpow *= q2;
        }
        let term = sign * (ln_pref + lz).exp() * coef * h2.powi(j as i32);
        // asymptotic series: stop before the terms grow
        if term.abs() > last {
            break;
        }
        sum += term;
        last = term.abs();
        if last < TINY * 1e-3 && j > 0 {
            break;
        }
    }
    sum
}

/// Trapezoid error `h Σ_{j≥1} f(jh) − 1` for the chi density alone,
/// f(s) = c_ν s^(ν−1) e^(−ν s²/2) (p = ν − 1).
fn navot_f(nu: f64, chi: &ChiDensity, h: f64) -> f64 {
    let p = nu - 1.0;
    let x = 0.5 * nu;
    let ln_pref = chi.ln_c() + (p + 1.0) * h.ln();
    let mut sum = 0.0;
    let mut last = f64::INFINITY;
    let mut e = 1.0; // (−x)^j / j!
    for j in 0..NAVOT_TERMS_F {
        if j > 0 {
            e *= -x / j as f64;
        }
        if let Some((sign, lz)) = zeta_neg(p + 2.0 * j as f64) {
            let term = sign * (ln_pref + lz).exp() * e * h.powi(2 * j as i32);
            if term.abs() > last {
                break;
            }
            sum += term;
            last = term.abs();
            if last < TINY * 1e-3 {
                break;
            }
        } else if j == 0 {
            return 0.0;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decisions_are_those_of_the_p_value() {
        let mut near = 0;
        for &(k, df) in &[(2usize, 5.0), (3, 14.0), (4, 42.0), (4, 3.5), (6, 100.0), (10, f64::INFINITY)] {
            for &alpha in &[0.05, 0.01, 0.2, 1e-6] {
                let q_alpha = qtukey(1.0 - alpha, k, df).unwrap();
                // a grid over (0, 3 q_α] that is dense around q_α, and the edges
                let wide = (1..=300).map(|i| q_alpha * i as f64 / 100.0);
                let close = (-60..=60).map(|i| q_alpha * (1.0 + i as f64 * 2e-5));
                for q in wide.chain(close).chain([0.0, -1.0, 1e-300, 1e6, f64::INFINITY]) {
                    let exact = ptukey_sf(q, k, df).unwrap() < alpha;
                    assert_eq!(ptukey_sf_below(q, k, df, alpha).unwrap(), exact, "k={k} df={df} alpha={alpha} q={q}");
                    near += usize::from((q / q_alpha - 1.0).abs() < DECISION_MARGIN);
                }
            }
        }
        assert!(near > 1000, "the band around q_α was exercised {near} times");
        // no bracket: α outside (0, 1) is decided by the p-value itself
        assert!(ptukey_sf_below(50.0, 3, 10.0, 1.5).unwrap());
        assert!(!ptukey_sf_below(0.5, 3, 10.0, 0.0).unwrap());
        assert!(ptukey_sf_below(f64::NAN, 3, 10.0, 0.05).is_err());
        assert!(ptukey_sf_below(3.0, 1, 10.0, 0.05).is_err());
        assert!(ptukey_sf_below(3.0, 3, 0.0, 0.05).is_err());
    }

    #[test]
    fn small_w_series_matches_quadrature() {
        for k in [2usize, 3, 4, 6, 10, 20, 40] {
            let sw = SmallW::new(k);
            assert!(sw.w_max > 0.3, "k={k}: w_max {}", sw.w_max);
            for frac in [0.3, 0.7, 1.0] {
                let w = frac * sw.w_max;
                let series = sw.eval(w);
                let quad = infinite_df(w, k, Tail::Lower);
                // the quadrature is accurate to ~1e-16 absolute, the series to ~1e-16 relative
                assert!((series - quad).abs() <= 1e-14 * quad + 2e-16, "k={k} w={w}: {series:e} vs {quad:e}");
            }
        }
    }

    #[test]
    fn zeta_values() {
        assert!((zeta(2.0) - std::f64::consts::PI.powi(2) / 6.0).abs() < 1e-15);
        assert!((zeta(4.0) - std::f64::consts::PI.powi(4) / 90.0).abs() < 1e-15);
        assert!((zeta(0.5) + 1.460_354_508_809_586_8).abs() < 1e-13);
        // ζ(−1) = −1/12, ζ(−3) = 1/120, ζ(−2) = 0
        let (s, l) = zeta_neg(1.0).unwrap();
        assert!((s * l.exp() + 1.0 / 12.0).abs() < 1e-15);
        let (s, l) = zeta_neg(3.0).unwrap();
        assert!((s * l.exp() - 1.0 / 120.0).abs() < 1e-16);
        assert!(zeta_neg(2.0).is_none());
    }

    #[test]
    fn g_taylor_k2_matches_closed_form() {
        // k = 2: W(w) = 2Φ(w/√2) − 1, so G(w)/G(0) = Σ (−1)^i w^(2i) / (4^i i! (2i+1))
        let g = g_taylor_uncached(2);
        assert_eq!(g, g_taylor(2));
        let mut fact = 1.0;
        for (i, gi) in g.iter().enumerate() {
            if i > 0 {
                fact *= i as f64;
            }
            let exact = (-1f64).powi(i as i32) / (4f64.powi(i as i32) * fact * (2 * i + 1) as f64);
            assert!((gi - exact).abs() < 1e-15 * exact.abs().max(1e-3), "i={i}: {gi} vs {exact}");
        }
    }

    #[test]
    fn chi_density_integrates_to_one() {
        for &nu in &[1.0, 2.0, 3.5, 10.0, 100.0, 1000.0, 1e5] {
            let chi = ChiDensity::new(nu);
            let h = 0.7 / (2.0 * nu).sqrt() / 4.0;
            let mut sum = 0.0;
            for j in 1..200_000 {
                let s = j as f64 * h;
                sum += h * chi.ln_pdf(s, s.ln()).exp();
            }
            let ends = EndpointSeries::new(1.0, 2, nu, &chi);
            let corr = match ends.f.plan(h) {
                EndPlan::Skip => 0.0,
                _ => navot_f(nu, &chi, h),
            };
            assert!((sum - corr - 1.0).abs() < 1e-13, "nu={nu}: {}", sum - corr - 1.0);
        }
    }
}
