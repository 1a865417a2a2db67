//! A small feed-forward network as a Q-value approximator (Lin, 1992,
//! "Self-improving reactive agents based on reinforcement learning, planning
//! and teaching", *Machine Learning* 8: one network per action, trained by
//! back-propagation towards the one-step Q-learning target).
//!
//! One hidden layer of sigmoid units and a linear output:
//! `h_j = σ(Σ_i W_ji x_i + b_j)`, `y = Σ_j v_j h_j + c`, σ(z) = 1/(1 + e^−z).
//! Training on `(x, u)` is one step of gradient descent on ½(y − u)²:
//! `δ = y − u`, `v_j −= η δ h_j`, `c −= η δ`,
//! `W_ji −= η δ v_j h_j (1 − h_j) x_i`, `b_j −= η δ v_j h_j (1 − h_j)`
//! (the hidden deltas use the output weights before their update).
//!
//! [`boltzmann`] is the softmax selection `P(a) = exp(v_a/T) / Σ_i exp(v_i/T)`
//! (computed with the maximum subtracted, so large utilities do not overflow).

use rand::Rng;

use super::random::uniform;

/// A one-hidden-layer network with `inputs` inputs and one output.
#[derive(Debug, Clone, PartialEq)]
pub struct QNet {
    inputs: usize,
    hidden: usize,
    /// `hidden × (inputs + 1)`: each row the weights then the bias.
    w: Vec<f64>,
    /// `hidden + 1`: the output weights then the output bias.
    v: Vec<f64>,
}

impl QNet {
    /// A network with weights drawn from U(−`scale`, `scale`).
    pub fn new<R: Rng + ?Sized>(inputs: usize, hidden: usize, scale: f64, rng: &mut R) -> QNet {
        let mut draw = || scale * (2.0 * uniform(rng) - 1.0);
        let w = (0..hidden * (inputs + 1)).map(|_| draw()).collect();
        let v = (0..hidden + 1).map(|_| draw()).collect();
        QNet { inputs, hidden, w, v }
    }

    /// The number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    fn hidden_into(&self, x: &[f64], h: &mut [f64]) {
        let n = self.inputs + 1;
        for (j, hj) in h.iter_mut().enumerate().take(self.hidden) {
            let row = &self.w[j * n..(j + 1) * n];
            let z = row[..self.inputs].iter().zip(x).map(|(w, x)| w * x).sum::<f64>() + row[self.inputs];
            *hj = 1.0 / (1.0 + (-z).exp());
        }
    }

    fn output(&self, h: &[f64]) -> f64 {
        self.v[..self.hidden].iter().zip(h).map(|(v, h)| v * h).sum::<f64>() + self.v[self.hidden]
    }

    /// The network's output for `x` (its first `inputs` values are used).
    pub fn predict(&self, x: &[f64]) -> f64 {
        let mut h = vec![0.0; self.hidden];
        self.hidden_into(x, &mut h);
        self.output(&h)
    }

    /// One gradient step with learning rate `rate` towards `target`; returns
    /// the error `y − u` before the step.
    pub fn train(&mut self, x: &[f64], target: f64, rate: f64) -> f64 {
        let mut h = vec![0.0; self.hidden];
        self.hidden_into(x, &mut h);
        let delta = self.output(&h) - target;
        let n = self.inputs + 1;
        for (j, &hj) in h.iter().enumerate() {
            let g = delta * self.v[j] * hj * (1.0 - hj);
            let row = &mut self.w[j * n..(j + 1) * n];
            for (w, xi) in row[..self.inputs].iter_mut().zip(x) {
                *w -= rate * g * xi;
            }
            row[self.inputs] -= rate * g;
        }
        for (v, hj) in self.v[..self.hidden].iter_mut().zip(&h) {
            *v -= rate * delta * hj;
        }
        self.v[self.hidden] -= rate * delta;
        delta
    }
}

/// Draws an index with the Boltzmann probabilities of `values` at
/// temperature `t` (> 0).
pub fn boltzmann<R: Rng + ?Sized>(values: &[f64], t: f64, rng: &mut R) -> usize {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let weights: Vec<f64> = values.iter().map(|v| ((v - max) / t).exp()).collect();
    let total: f64 = weights.iter().sum();
    let mut u = uniform(rng) * total;
    for (i, w) in weights.iter().enumerate() {
        if u < *w {
            return i;
        }
        u -= w;
    }
    values.len().saturating_sub(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;

    #[test]
    fn the_gradient_step_matches_finite_differences() {
        let mut rng = stream_rng(1, 2, 3);
        let net = QNet::new(3, 4, 0.5, &mut rng);
        let x = [0.3, -0.2, 0.9];
        let target = 0.7;
        let loss = |n: &QNet| 0.5 * (n.predict(&x) - target).powi(2);
        // A tiny step lowers the loss by rate × |gradient|²; compare with the
        // numerical gradient over every weight.
        let eps = 1e-6;
        let mut grad2 = 0.0;
        for k in 0..net.w.len() + net.v.len() {
            let mut p = net.clone();
            let mut m = net.clone();
            if k < net.w.len() {
                p.w[k] += eps;
                m.w[k] -= eps;
            } else {
                p.v[k - net.w.len()] += eps;
                m.v[k - net.w.len()] -= eps;
            }
            let g = (loss(&p) - loss(&m)) / (2.0 * eps);
            grad2 += g * g;
        }
        let rate = 1e-4;
        let mut stepped = net.clone();
        stepped.train(&x, target, rate);
        let drop = loss(&net) - loss(&stepped);
        assert!((drop - rate * grad2).abs() < 1e-3 * rate * grad2, "{drop} vs {}", rate * grad2);
    }

    #[test]
    fn training_fits_a_constant_and_boltzmann_follows_the_values() {
        let mut rng = stream_rng(4, 5, 6);
        let mut net = QNet::new(2, 5, 0.1, &mut rng);
        for _ in 0..2000 {
            net.train(&[0.5, 0.5], -0.4, 0.1);
        }
        assert!((net.predict(&[0.5, 0.5]) + 0.4).abs() < 1e-3);
        let mut counts = [0usize; 3];
        for _ in 0..30_000 {
            counts[boltzmann(&[0.0, 0.1, 0.2], 0.1, &mut rng)] += 1;
        }
        // e^0 : e^1 : e^2 normalised = 0.090, 0.245, 0.665
        let share = |i: usize| counts[i] as f64 / 30_000.0;
        assert!((share(0) - 0.090).abs() < 0.01 && (share(2) - 0.665).abs() < 0.01, "{counts:?}");
        assert_eq!(boltzmann(&[1e6, 0.0], 0.1, &mut rng), 0);
    }
}
