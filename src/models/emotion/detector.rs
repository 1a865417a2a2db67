//! The emotion-dependent event detector (*Testing the Hypothesis*, L171–181).
//!
//! An event fires when (a) the dominant emotion changes (to or from neutral
//! included); (b) the dominant intensity x differs from the mean of the
//! values recorded since the last event by more than both the tolerance and
//! ξ times their standard deviation (at least two values recorded; the sample
//! sd, n − 1; x is tested against the previous values before it is added);
//! (c) the step limit since the last event is reached. Neutral has
//! intensity 0. The statistics are Welford's running mean and sum of
//! squares (Welford, 1962, *Technometrics* 4, 419–420); the first value after
//! an event is the re-evaluated state.

/// Which rule fired.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// The dominant emotion changed.
    DominantChange,
    /// The intensity left the band of the values since the last event.
    Statistical,
    /// The step limit was reached.
    Limit,
    /// A fixed interval elapsed.
    Interval,
    /// Every step.
    EveryStep,
}

impl Rule {
    /// The rule's name in the tables.
    pub fn name(self) -> &'static str {
        match self {
            Rule::DominantChange => "dominant_change",
            Rule::Statistical => "statistical",
            Rule::Limit => "limit",
            Rule::Interval => "interval",
            Rule::EveryStep => "every_step",
        }
    }
}

/// The detector's state since the last event.
#[derive(Debug, Clone, PartialEq)]
pub struct Detector {
    xi: f64,
    tolerance: f64,
    max_steps: u64,
    dominant: Option<usize>,
    n: u64,
    mean: f64,
    m2: f64,
    steps: u64,
}

impl Detector {
    /// A detector with ξ, tolerance and step limit.
    pub fn new(xi: f64, tolerance: f64, max_steps: u64) -> Detector {
        Detector { xi, tolerance, max_steps, dominant: None, n: 0, mean: 0.0, m2: 0.0, steps: 0 }
    }

    /// Starts the statistics after an event with the re-evaluated state.
    pub fn seed(&mut self, dominant: Option<usize>, intensity: f64) {
        self.dominant = dominant;
        self.n = 1;
        self.mean = intensity;
        self.m2 = 0.0;
        self.steps = 0;
    }

    /// Tests the new state; when no rule fires it is added to the statistics.
    pub fn check(&mut self, dominant: Option<usize>, intensity: f64) -> Option<Rule> {
        self.steps += 1;
        if dominant != self.dominant {
            return Some(Rule::DominantChange);
        }
        if self.n >= 2 {
            let sd = (self.m2 / (self.n - 1) as f64).sqrt();
            let diff = (intensity - self.mean).abs();
            if diff > self.tolerance && diff > self.xi * sd {
                return Some(Rule::Statistical);
            }
        }
        if self.steps >= self.max_steps {
            return Some(Rule::Limit);
        }
        self.n += 1;
        let d = intensity - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (intensity - self.mean);
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;
    use crate::sim::random::normal;

    fn fires(xi: f64, series: impl Iterator<Item = f64>) -> usize {
        let mut d = Detector::new(xi, 0.02, 10_000);
        let mut events = 0;
        let mut first = true;
        for x in series {
            if first {
                d.seed(Some(0), x);
                first = false;
                continue;
            }
            if d.check(Some(0), x).is_some() {
                events += 1;
                d.seed(Some(0), x);
            }
        }
        events
    }

    #[test]
    fn a_change_of_dominant_emotion_fires_and_so_does_the_limit() {
        let mut d = Detector::new(2.0, 0.02, 3);
        d.seed(Some(0), 0.8);
        assert_eq!(d.check(None, 0.0), Some(Rule::DominantChange));
        d.seed(None, 0.0);
        assert_eq!(d.check(None, 0.0), None);
        assert_eq!(d.check(None, 0.0), None);
        assert_eq!(d.check(None, 0.0), Some(Rule::Limit));
    }

    #[test]
    fn the_statistical_rule_needs_two_values_and_both_thresholds() {
        let mut d = Detector::new(2.0, 0.02, 10_000);
        d.seed(Some(1), 0.5);
        // one value recorded: no statistical test yet, however far
        assert_eq!(d.check(Some(1), 0.9), None);
        // values 0.5, 0.9: mean 0.7, sd 0.283; 0.75 is within both
        assert_eq!(d.check(Some(1), 0.75), None);
        // a constant run: sd → 0, but the tolerance keeps small steps quiet
        let mut d = Detector::new(2.0, 0.02, 10_000);
        d.seed(Some(1), 0.5);
        for _ in 0..10 {
            assert_eq!(d.check(Some(1), 0.5), None);
        }
        assert_eq!(d.check(Some(1), 0.515), None);
        assert_eq!(d.check(Some(1), 0.53), Some(Rule::Statistical));
    }

    #[test]
    fn a_linear_drift_fires_at_xi_1_5_but_not_at_2() {
        // (max − mean)/sd of a uniform spread tends to √3 ≈ 1.73: between the two ξ
        // 9 000 steps: below the 10 000-step limit, which would fire on its own
        let drift = || (0..9_000).map(|i| 0.2 + 1e-5 * i as f64);
        assert_eq!(fires(2.0, drift()), 0);
        assert!(fires(1.5, drift()) > 0);
    }

    #[test]
    fn gaussian_noise_fires_as_the_spec_measured() {
        // sd 0.01: about 4.4 % of steps at ξ = 2; sd 0.005: almost never
        let mut rng = stream_rng(7, 0, 0);
        let noisy: Vec<f64> = (0..200_000).map(|_| 0.6 + normal(&mut rng, 0.0, 0.01)).collect();
        let rate = fires(2.0, noisy.into_iter()) as f64 / 200_000.0;
        assert!((0.03..0.06).contains(&rate), "{rate}");
        let quiet: Vec<f64> = (0..200_000).map(|_| 0.6 + normal(&mut rng, 0.0, 0.005)).collect();
        let rate = fires(2.0, quiet.into_iter()) as f64 / 200_000.0;
        assert!(rate < 0.001, "{rate}");
    }
}
