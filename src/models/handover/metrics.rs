//! Run metrics of section IV-C (with the definitions docs/studies.md fixes).
//!
//! - performance rate: successful episodes / episodes × scale (100: %);
//! - cumulative reward: the sum of the episodes' rewards (final + immediate);
//! - total strategy changes: episodes whose joint strategy differs from the
//!   previous episode's (0 … episodes − 1);
//! - stability: 1 − changes / (episodes − 1) (1 for a single episode), so it
//!   correlates with the changes at exactly −1;
//! - entropy, Q-gap: the mean over the snapshots taken after each of the
//!   run's episodes; convergence, action consistency: the mean over the
//!   pairs of consecutive snapshots (episodes − 1 of them; 0 for a single
//!   episode, as its stability is 1) (see [`crate::sim::policy_metrics`]).

use super::participant::Strategy;

/// A compact key of a joint strategy: the human's three options and the
/// robot's three phase actions (its preferred or its taken actions, see
/// [`crate::models::handover::config::RobotStrategy`]; 15 for none).
pub fn joint_key(human: &Strategy, robot: [Option<u8>; 3]) -> u32 {
    let h = human.indices();
    let r = robot.map(|a| u32::from(a.unwrap_or(15)));
    (h[0] as u32) | (h[1] as u32) << 2 | (h[2] as u32) << 3 | r[0] << 4 | r[1] << 8 | r[2] << 12
}

/// The joint strategy as text: the human's table II labels and the robot's
/// actions per phase, e.g. `H2-H4-H7/2-3-5` (`x` for a phase not reached).
pub fn joint_id(human: &Strategy, robot: [Option<u8>; 3]) -> String {
    let h = human.labels();
    let r = robot.map(|a| a.map_or_else(|| "x".to_string(), |a| a.to_string()));
    format!("{}-{}-{}/{}-{}-{}", h[0], h[1], h[2], r[0], r[1], r[2])
}

/// Number of positions `i ≥ 1` with `keys[i] ≠ keys[i − 1]`.
pub fn strategy_changes(keys: &[u32]) -> usize {
    keys.windows(2).filter(|w| w[0] != w[1]).count()
}

/// `1 − changes / (episodes − 1)`; 1 when `episodes ≤ 1`.
pub fn stability(changes: usize, episodes: usize) -> f64 {
    if episodes <= 1 {
        1.0
    } else {
        1.0 - changes as f64 / (episodes - 1) as f64
    }
}

/// `successes / episodes × scale` (0 for no episode).
pub fn performance_rate(successes: usize, episodes: usize, scale: f64) -> f64 {
    if episodes == 0 {
        0.0
    } else {
        successes as f64 / episodes as f64 * scale
    }
}
