//! The distributions the models draw from, as small infallible helpers over
//! any `rand::Rng` (the engine always passes a ChaCha8 stream). Parameters
//! are validated by the study file; out-of-range arguments degrade to the
//! nearest sensible value instead of panicking.

use rand::{Rng, RngExt};
use rand_distr::{Beta, Distribution, Gamma, StandardNormal};

/// U(0, 1).
pub fn uniform<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    rng.random::<f64>()
}

/// A Bernoulli(p) draw (one uniform number).
pub fn bernoulli<R: Rng + ?Sized>(rng: &mut R, p: f64) -> bool {
    uniform(rng) < p
}

/// N(mean, sd²) (sd < 0 is treated as |sd|).
pub fn normal<R: Rng + ?Sized>(rng: &mut R, mean: f64, sd: f64) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    mean + sd.abs() * z
}

/// N(mean, sd²) censored below at `min` (values under `min` become `min`).
pub fn normal_at_least<R: Rng + ?Sized>(rng: &mut R, mean: f64, sd: f64, min: f64) -> f64 {
    normal(rng, mean, sd).max(min)
}

/// Log-normal with the given median: `median · exp(log_sd · Z)`.
pub fn lognormal_median<R: Rng + ?Sized>(rng: &mut R, median: f64, log_sd: f64) -> f64 {
    median * normal(rng, 0.0, log_sd).exp()
}

/// A Beta distribution with mean `m` and concentration `c = a + b`
/// (`a = m c`, `b = (1 − m) c`); `None` when the parameters are not positive.
pub fn beta_mean_concentration(mean: f64, concentration: f64) -> Option<Beta<f64>> {
    Beta::new(mean * concentration, (1.0 - mean) * concentration).ok()
}

/// A Dirichlet(α) draw via independent Gamma(α_i, 1) variates normalised to
/// sum 1 (Devroye, *Non-Uniform Random Variate Generation*, 1986, XI.4).
/// Components with α_i ≤ 0 get weight 0; if every component is 0 the result
/// is uniform over the components.
pub fn dirichlet<R: Rng + ?Sized, const K: usize>(rng: &mut R, alpha: &[f64; K]) -> [f64; K] {
    let mut out = [0.0; K];
    for (o, &a) in out.iter_mut().zip(alpha) {
        if a > 0.0 && a.is_finite() {
            if let Ok(g) = Gamma::new(a, 1.0) {
                *o = g.sample(rng);
            }
        }
    }
    let sum: f64 = out.iter().sum();
    if sum > 0.0 && sum.is_finite() {
        out.iter_mut().for_each(|o| *o /= sum);
    } else {
        out.iter_mut().for_each(|o| *o = 1.0 / K as f64);
    }
    out
}

/// Index drawn with probability proportional to `weights` (non-negative;
/// one uniform number). Entries with `skip == Some(i)` are excluded. Returns
/// `None` when no entry has positive weight.
pub fn categorical<R: Rng + ?Sized>(rng: &mut R, weights: &[f64], skip: Option<usize>) -> Option<usize> {
    let w = |i: usize, v: f64| if Some(i) == skip || !v.is_finite() || v <= 0.0 { 0.0 } else { v };
    let total: f64 = weights.iter().enumerate().map(|(i, &v)| w(i, v)).sum();
    if total <= 0.0 {
        return None;
    }
    let mut u = uniform(rng) * total;
    let mut last = None;
    for (i, &v) in weights.iter().enumerate() {
        let v = w(i, v);
        if v > 0.0 {
            last = Some(i);
            if u < v {
                return Some(i);
            }
            u -= v;
        }
    }
    last
}
