//! The three hand-designed behaviours (*The Adaptive Controller*, L127–133)
//! and the hand-crafted selection rules (*Testing the Hypothesis*,
//! L187–191). The paper gives them only in words; the motor laws and the
//! rules are the spec's proposal, with every constant in the study file.
//!
//! Wheel commands are shares of full speed in [−1, 1]; a sensor's bearing is
//! its facing angle (0 ahead, positive to the left).
//!
//! - **Avoid-obstacles**: the sensor with the highest distance reading is the
//!   nearest obstacle. Ahead (|bearing| < 90°): rotate on the spot away from
//!   it; beside or behind: drive forward at full speed; nothing above the
//!   obstacle threshold: stop ("if the sensors cannot detect any obstacle
//!   nearby, then remain still").
//! - **Seek-light**: steer to the light-weighted mean bearing β of the
//!   sensors with `v = (1 − kβ, 1 + kβ)` scaled into [−1, 1]; rotate on the
//!   spot when |β| > 90°; no light seen: stop.
//! - **Wall-follow**: nothing seen: full speed ahead; a front reading above
//!   the front threshold: turn on the spot away from the nearer side;
//!   otherwise keep the nearer side's reading at the target with a
//!   P-controller.

use super::affect::{ANGER, EATING, FEAR, HUNGER, PROXIMITY, SMELL, WARMTH};
use super::config::{BehaviourConfig, HandCraftedConfig};
use super::robot::{Body, Readings};

/// Avoid-obstacles.
pub const AVOID: usize = 0;
/// Seek-light.
pub const SEEK: usize = 1;
/// Wall-follow.
pub const WALL: usize = 2;
/// The behaviours' names.
pub const BEHAVIOURS: [&str; 3] = ["avoid", "seek", "wall"];

use std::f64::consts::FRAC_PI_2;

/// The left-side and right-side sensors among the first six (by bearing).
fn side_max(body: &Body, r: &Readings, left: bool) -> f64 {
    (0..6)
        .filter(|&i| if left { body.position[i] > 0.0 } else { body.position[i] < 0.0 })
        .map(|i| r.ir[i])
        .fold(0.0, f64::max)
}

fn nearest(r: &Readings) -> usize {
    let mut best = 0;
    for i in 1..8 {
        if r.ir[i] > r.ir[best] {
            best = i;
        }
    }
    best
}

/// The motor commands of behaviour `b` for readings `r`.
pub fn motors(b: usize, body: &Body, c: &BehaviourConfig, r: &Readings) -> (f64, f64) {
    match b {
        AVOID => avoid(body, c, r),
        SEEK => seek(body, c, r),
        _ => wall(body, c, r),
    }
}

fn avoid(body: &Body, c: &BehaviourConfig, r: &Readings) -> (f64, f64) {
    let i = nearest(r);
    if r.ir[i] < c.obstacle_ir {
        return (0.0, 0.0);
    }
    if body.facing[i].abs() < FRAC_PI_2 {
        let left = side_max(body, r, true) + if body.position[i] > 0.0 { r.ir[i] } else { 0.0 };
        let right = side_max(body, r, false) + if body.position[i] < 0.0 { r.ir[i] } else { 0.0 };
        let t = c.avoid_turn;
        if left >= right {
            (t, -t)
        } else {
            (-t, t)
        }
    } else {
        (1.0, 1.0)
    }
}

fn seek(body: &Body, c: &BehaviourConfig, r: &Readings) -> (f64, f64) {
    let (mut sx, mut sy, mut best) = (0.0, 0.0, 0.0f64);
    for i in 0..8 {
        let w = r.light_level(i);
        best = best.max(w);
        sx += w * body.facing[i].cos();
        sy += w * body.facing[i].sin();
    }
    if best < c.light_seen {
        return (0.0, 0.0);
    }
    let bearing = sy.atan2(sx);
    if bearing.abs() > FRAC_PI_2 {
        let t = c.avoid_turn;
        return if bearing > 0.0 { (-t, t) } else { (t, -t) };
    }
    let (l, rr) = (1.0 - c.seek_gain * bearing, 1.0 + c.seek_gain * bearing);
    let m = l.abs().max(rr.abs()).max(1.0);
    (l / m, rr / m)
}

fn wall(body: &Body, c: &BehaviourConfig, r: &Readings) -> (f64, f64) {
    let i = nearest(r);
    if r.ir[i] < c.obstacle_ir {
        return (1.0, 1.0);
    }
    let front = (0..6).filter(|&k| body.facing[k].abs() < 0.3).map(|k| r.ir[k]).fold(0.0, f64::max);
    let left = side_max(body, r, true);
    let right = side_max(body, r, false);
    if front > c.wall_front {
        let t = c.avoid_turn;
        return if left >= right { (t, -t) } else { (-t, t) };
    }
    let v = c.wall_speed;
    if left >= right {
        let turn = c.wall_gain * (left - c.wall_target);
        ((v + turn).clamp(-1.0, 1.0), (v - turn).clamp(-1.0, 1.0))
    } else {
        let turn = c.wall_gain * (right - c.wall_target);
        ((v - turn).clamp(-1.0, 1.0), (v + turn).clamp(-1.0, 1.0))
    }
}

/// The hand-crafted rules (in priority order): fear dominant or proximity
/// above its threshold → avoid; smell or eating above theirs (feelings carry
/// hormones, so a happy robot always feels a little smell) → avoid (with no obstacle
/// avoid stops, back to the lamp, and the robot eats); hunger above its
/// threshold with a light seen → seek; anger dominant → one of the other
/// behaviours at random (`coin` ∈ [0, 1) picks it; the paper's "random number
/// generator"); otherwise wall-follow.
pub fn hand_crafted(
    c: &HandCraftedConfig,
    light_seen: f64,
    feelings: &[f64; 8],
    dominant: Option<usize>,
    current: usize,
    coin: f64,
) -> usize {
    if dominant == Some(FEAR) || feelings[PROXIMITY] > c.proximity {
        return AVOID;
    }
    if feelings[SMELL] > c.smell || feelings[EATING] > c.eating {
        return AVOID;
    }
    if feelings[HUNGER] > c.hunger && feelings[WARMTH] > light_seen {
        return SEEK;
    }
    if dominant == Some(ANGER) {
        let others: Vec<usize> = (0..3).filter(|&b| b != current).collect();
        return others[((coin * others.len() as f64) as usize).min(others.len() - 1)];
    }
    WALL
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::models::emotion::robot::tests::robot_config;
    use crate::models::emotion::robot::DARK;

    pub(crate) fn behaviour_config() -> BehaviourConfig {
        BehaviourConfig {
            obstacle_ir: 100.0,
            light_seen: 0.05,
            seek_gain: 1.0 / std::f64::consts::PI,
            wall_target: 400.0,
            wall_front: 600.0,
            wall_gain: 0.002,
            wall_speed: 0.8,
            avoid_turn: 0.5,
        }
    }

    fn quiet() -> Readings {
        Readings { ir: [0.0; 8], light: [DARK; 8] }
    }

    #[test]
    fn avoid_turns_from_obstacles_ahead_drives_off_from_behind_and_stops_in_the_clear() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(AVOID, &body, &c, &quiet()), (0.0, 0.0));
        let mut r = quiet();
        r.ir[1] = 600.0; // front-left
        assert_eq!(motors(AVOID, &body, &c, &r), (0.5, -0.5), "turns right, away from the left");
        let mut r = quiet();
        r.ir[4] = 600.0;
        assert_eq!(motors(AVOID, &body, &c, &r), (-0.5, 0.5));
        let mut r = quiet();
        r.ir[6] = 600.0;
        assert_eq!(motors(AVOID, &body, &c, &r), (1.0, 1.0), "obstacle behind: drive off");
        r.ir[6] = 0.0;
        r.ir[0] = 300.0;
        assert_eq!(motors(AVOID, &body, &c, &r), (1.0, 1.0), "obstacle beside: drive off");
    }

    #[test]
    fn seek_steers_towards_the_light_and_stops_in_the_dark() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(SEEK, &body, &c, &quiet()), (0.0, 0.0));
        let mut r = quiet();
        r.light[1] = 200.0; // front-left bright
        let (l, rr) = motors(SEEK, &body, &c, &r);
        assert!(rr > l && rr <= 1.0, "turns left: {l}, {rr}");
        let mut r = quiet();
        r.light[6] = 100.0;
        r.light[7] = 100.0;
        let (l, rr) = motors(SEEK, &body, &c, &r);
        assert!(l == -rr, "light behind: rotate on the spot");
        let mut r = quiet();
        r.light[2] = 100.0;
        r.light[3] = 100.0;
        assert_eq!(motors(SEEK, &body, &c, &r), (1.0, 1.0));
    }

    #[test]
    fn wall_follow_runs_free_keeps_its_distance_and_turns_at_a_front_wall() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(WALL, &body, &c, &quiet()), (1.0, 1.0));
        let mut r = quiet();
        r.ir[0] = 600.0; // too close on the left
        let (l, rr) = motors(WALL, &body, &c, &r);
        assert!(l > rr, "turns right, away from the wall");
        r.ir[0] = 200.0; // too far
        let (l, rr) = motors(WALL, &body, &c, &r);
        assert!(l < rr, "turns left, towards the wall");
        r.ir[2] = 800.0;
        let (l, rr) = motors(WALL, &body, &c, &r);
        assert_eq!((l, rr), (0.5, -0.5));
    }

    #[test]
    fn the_hand_crafted_rules_follow_their_priorities() {
        let c = HandCraftedConfig { proximity: 0.3, hunger: 0.4, smell: 0.5, eating: 0.1 };
        let mut f = [0.0; 8];
        assert_eq!(hand_crafted(&c, 0.05, &f, Some(0), AVOID, 0.0), WALL);
        f[HUNGER] = 0.5;
        f[WARMTH] = 0.2;
        assert_eq!(hand_crafted(&c, 0.05, &f, Some(0), WALL, 0.0), SEEK);
        f[SMELL] = 1.0;
        assert_eq!(hand_crafted(&c, 0.05, &f, Some(0), SEEK, 0.0), AVOID);
        assert_eq!(hand_crafted(&c, 0.05, &[0.0; 8], Some(FEAR), WALL, 0.0), AVOID);
        let angry = hand_crafted(&c, 0.05, &[0.0; 8], Some(ANGER), WALL, 0.99);
        assert_eq!(angry, SEEK);
        assert_eq!(hand_crafted(&c, 0.05, &[0.0; 8], Some(ANGER), WALL, 0.0), AVOID);
    }
}
