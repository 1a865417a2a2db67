//! The three hand-designed behaviours (*The Adaptive Controller*, L127–133)
//! and the hand-crafted selection rules (*Testing the Hypothesis*,
//! L187–191). The paper gives them only in words; the motor laws and the
//! rules are the spec's proposal, with every constant in the study file.
//!
//! Wheel commands are shares of full speed in [−1, 1]; a sensor's bearing is
//! its facing angle (0 ahead, positive to the left).
//!
//! - **Avoid-obstacles**: the obstacle's bearing β is that of the sum of
//!   the sensors' facing vectors weighted by their distance readings (those
//!   above the obstacle threshold), the escape bearing ε = β + π. With
//!   |ε| ≤ the escape cone: drive away at full speed, steering to ε as
//!   seek-light does; otherwise rotate on the spot towards ε. A robot
//!   touching an obstacle beside it (tangential contact) therefore turns its
//!   back to it before it moves, so no move of it is undone. Obstacles on
//!   both sides (a resultant below 0.35 of the readings' sum) with nothing
//!   ahead: drive on between them (a corridor would otherwise hold the robot
//!   turning on the spot for ever). Nothing above
//!   the threshold: stop ("turn away from the nearest obstacle and move away
//!   from it. If the sensors cannot detect any obstacle nearby, then remain
//!   still"). After a step whose move was undone (a bump) it turns on the
//!   spot towards ε whatever the cone: a disc turning on the spot cannot
//!   collide, whereas an arc that starts along the current heading can run
//!   again into an obstacle it touches beside it (wedged between a wall and a
//!   brick ring, with ε inside the cone, the robot drove into the wall at
//!   every step for the rest of a trial).
//! - **Seek-light**: steer to the light-weighted mean bearing β of the
//!   sensors with `v = (1 − kβ, 1 + kβ)` scaled into [−1, 1]; rotate on the
//!   spot when |β| > 90°; no light seen: stop.
//! - **Wall-follow**: nothing seen: full speed ahead; a front reading above
//!   the front threshold: turn on the spot away from the nearer side;
//!   otherwise keep the nearer side's reading at the target with a
//!   P-controller.

use super::affect::{ANGER, EATING, FEAR, HUNGER, PROXIMITY, SMELL, WARMTH};
#[cfg(test)]
use super::affect::SADNESS;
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

/// The motor commands of behaviour `b` for readings `r`; `bumped`: the
/// last step's move was undone.
pub fn motors(b: usize, body: &Body, c: &BehaviourConfig, r: &Readings, bumped: bool) -> (f64, f64) {
    match b {
        AVOID => avoid(body, c, r, bumped),
        SEEK => seek(body, c, r),
        _ => wall(body, c, r),
    }
}

fn avoid(body: &Body, c: &BehaviourConfig, r: &Readings, bumped: bool) -> (f64, f64) {
    let (mut ox, mut oy, mut total) = (0.0, 0.0, 0.0);
    for i in 0..8 {
        if r.ir[i] >= c.obstacle_ir {
            ox += r.ir[i] * body.facing_cos[i];
            oy += r.ir[i] * body.facing_sin[i];
            total += r.ir[i];
        }
    }
    if total == 0.0 {
        return (0.0, 0.0);
    }
    // the escape bearing ε = β + π, in (−π, π]
    let escape = (-oy).atan2(-ox);
    if bumped {
        return turn(c.avoid_turn, escape);
    }
    if escape.abs() <= c.avoid_escape_deg.to_radians() {
        return steer(c.seek_gain, escape);
    }
    // obstacles on both sides (their pulls cancel) and nothing ahead: move
    // on between them rather than turn on the spot for ever
    let ahead = (0..8).filter(|&i| body.facing_cos[i] > 0.85).map(|i| r.ir[i]).fold(0.0, f64::max);
    if (ox * ox + oy * oy).sqrt() < BALANCED * total && ahead < c.obstacle_ir {
        return (1.0, 1.0);
    }
    turn(c.avoid_turn, escape)
}

/// On the spot at speed share `t` towards `bearing` (left when it is ≥ 0).
fn turn(t: f64, bearing: f64) -> (f64, f64) {
    if bearing >= 0.0 {
        (-t, t)
    } else {
        (t, -t)
    }
}

/// Avoid-obstacles takes the obstacles for being on both sides when their
/// resultant is below this share of the sum of their readings.
const BALANCED: f64 = 0.35;

/// Full speed steering to `bearing`: `v = (1 − kβ, 1 + kβ)` scaled into [−1, 1].
fn steer(k: f64, bearing: f64) -> (f64, f64) {
    let (l, rr) = (1.0 - k * bearing, 1.0 + k * bearing);
    let m = l.abs().max(rr.abs()).max(1.0);
    (l / m, rr / m)
}

fn seek(body: &Body, c: &BehaviourConfig, r: &Readings) -> (f64, f64) {
    let (mut sx, mut sy, mut best) = (0.0, 0.0, 0.0f64);
    for i in 0..8 {
        let w = r.light_level(i);
        best = best.max(w);
        sx += w * body.facing_cos[i];
        sy += w * body.facing_sin[i];
    }
    if best < c.light_seen {
        return (0.0, 0.0);
    }
    let bearing = sy.atan2(sx);
    if bearing.abs() > FRAC_PI_2 {
        let t = c.avoid_turn;
        return if bearing > 0.0 { (-t, t) } else { (t, -t) };
    }
    steer(c.seek_gain, bearing)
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

/// The hand-crafted rules (in priority order): fear dominant → avoid; smell
/// or eating above their thresholds (feelings carry hormones, so a happy
/// robot always feels a little smell) → avoid (with no obstacle avoid stops,
/// back to the lamp, and the robot eats); hunger above its threshold with a
/// light seen → seek; proximity above its threshold → avoid; anger dominant
/// → one of the other behaviours at random (`coin` ∈ [0, 1) picks it; the
/// paper's "random number generator"); otherwise wall-follow.
///
/// A hungry robot seeks a light it sees even close to an obstacle: the food
/// is behind a ring of bricks, and a bump on it is how a source opens. With
/// the proximity rule first (the spec's order) a sad robot never reached the
/// ring: approaching the light lowers its sadness, the ξ = 1.5 detector fires
/// on that drift, and at every event within IR range of the bricks the rule
/// sent it back to avoid-obstacles, which drove it off; once its energy was
/// gone it circled the lamp for the rest of the trial.
pub fn hand_crafted(
    c: &HandCraftedConfig,
    light_seen: f64,
    feelings: &[f64; 8],
    dominant: Option<usize>,
    current: usize,
    coin: f64,
) -> usize {
    if dominant == Some(FEAR) || feelings[SMELL] > c.smell || feelings[EATING] > c.eating {
        return AVOID;
    }
    if feelings[HUNGER] > c.hunger && feelings[WARMTH] > light_seen {
        return SEEK;
    }
    if feelings[PROXIMITY] > c.proximity {
        return AVOID;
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
            avoid_escape_deg: 30.0,
        }
    }

    fn quiet() -> Readings {
        Readings { ir: [0.0; 8], light: [DARK; 8] }
    }

    #[test]
    fn avoid_turns_its_back_to_the_obstacle_then_drives_off_and_stops_in_the_clear() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(AVOID, &body, &c, &quiet(), false), (0.0, 0.0));
        let mut r = quiet();
        r.ir[1] = 600.0; // front-left
        assert_eq!(motors(AVOID, &body, &c, &r, false), (0.5, -0.5), "turns right, away from the left");
        let mut r = quiet();
        r.ir[4] = 600.0;
        assert_eq!(motors(AVOID, &body, &c, &r, false), (-0.5, 0.5));
        let mut r = quiet();
        r.ir[6] = 600.0;
        r.ir[7] = 600.0;
        assert_eq!(motors(AVOID, &body, &c, &r, false), (1.0, 1.0), "obstacle behind: drive off");
        // tangential contact on the left: turn (right) until it is behind, not forward
        let mut r = quiet();
        r.ir[0] = 1000.0;
        assert_eq!(motors(AVOID, &body, &c, &r, false), (0.5, -0.5), "obstacle beside: turn away first");
        let mut r = quiet();
        r.ir[5] = 1000.0;
        assert_eq!(motors(AVOID, &body, &c, &r, false), (-0.5, 0.5));
        // behind and a little to the left: drive off steering right
        let mut r = quiet();
        r.ir[6] = 600.0;
        r.ir[0] = 100.0;
        let (l, rr) = motors(AVOID, &body, &c, &r, false);
        assert!(l == 1.0 && rr < 1.0 && rr > 0.0, "{l}, {rr}");
        // between two obstacles, nothing ahead: on along the corridor
        let mut r = quiet();
        r.ir[0] = 500.0;
        r.ir[5] = 450.0;
        assert_eq!(motors(AVOID, &body, &c, &r, false), (1.0, 1.0));
        r.ir[2] = 300.0;
        assert_ne!(motors(AVOID, &body, &c, &r, false), (1.0, 1.0), "but not into one ahead");
    }

    /// Drives the robot with avoid-obstacles from tangential contact with a
    /// wall: it must leave the wall's IR range and stop, and no move may be
    /// undone on the way.
    #[test]
    fn avoid_leaves_a_tangential_contact_without_a_bump_and_stops() {
        use crate::models::emotion::robot::{tests::arena_config, Arena};
        use crate::sim::engine::stream_rng;
        use crate::sim::world2d::Pose;
        let body = Body::new(&robot_config());
        let arena = Arena::new(&arena_config());
        let c = behaviour_config();
        let mut rng = stream_rng(5, 0, 0);
        let mut near = Vec::new();
        // parallel to the inner wall x = 500, its left side touching it
        let mut pose = Pose { x: 500.0 - 27.5 - 0.01, y: 200.0, heading: -std::f64::consts::FRAC_PI_2 };
        let mut stopped = false;
        for _ in 0..200 {
            body.near(&arena, &pose, &mut near);
            let r = body.sense(&arena, &pose, &[true], &near, &mut rng);
            let (l, rr) = motors(AVOID, &body, &c, &r, false);
            if (l, rr) == (0.0, 0.0) {
                stopped = true;
                break;
            }
            let (next, contact) = body.drive(&arena, &pose, l, rr, &near, &mut rng);
            assert!(contact.is_none(), "no move is undone: {pose:?}");
            pose = next;
        }
        assert!(stopped && pose.x < 500.0 - 27.5 - 40.0, "{pose:?}");
    }

    /// Wedged between the outer wall (touching it on its left) and a brick
    /// ring behind it on the right, as a hand-crafted robot was found after
    /// 1.67 M steps: the escape bearing lies inside the cone, so avoid drives
    /// an arc that starts along its heading, 0.02 rad towards the wall, and
    /// every move is undone. Turning on the spot after an undone move frees
    /// it; ignoring the bump it stays stuck.
    #[test]
    fn avoid_turns_on_the_spot_after_a_bump_and_so_leaves_a_wedge() {
        use crate::models::emotion::config::ArenaConfig;
        use crate::models::emotion::robot::Arena;
        use crate::sim::engine::stream_rng;
        use crate::sim::world2d::Pose;
        let body = Body::new(&robot_config());
        let arena = Arena::new(&ArenaConfig {
            size_mm: [1000.0, 1000.0],
            walls: vec![],
            lamps: vec![[500.0, 910.0]],
            ring_radius_mm: 60.0,
            food_bump_mm: 95.0,
        });
        let c = behaviour_config();
        let wedge = Pose { x: 563.54, y: 972.49, heading: 0.02 };
        let run = |aware: bool| {
            let mut rng = stream_rng(9, 0, 0);
            let mut near = Vec::new();
            let (mut pose, mut bumped, mut bumps) = (wedge, false, 0);
            for _ in 0..300 {
                body.near(&arena, &pose, &mut near);
                let r = body.sense(&arena, &pose, &[true], &near, &mut rng);
                let (l, rr) = motors(AVOID, &body, &c, &r, aware && bumped);
                let (next, contact) = body.drive(&arena, &pose, l, rr, &near, &mut rng);
                bumped = contact.is_some();
                bumps += usize::from(bumped);
                pose = next;
            }
            (pose, bumps)
        };
        let (stuck, bumps) = run(false);
        assert!(bumps > 250, "the defect this pins: {bumps} bumps, at {stuck:?}");
        let (free, bumps) = run(true);
        assert!(bumps <= 5, "{bumps} bumps, at {free:?}");
        let moved = ((free.x - wedge.x).powi(2) + (free.y - wedge.y).powi(2)).sqrt();
        assert!(moved > 30.0, "{free:?}");
    }

    #[test]
    fn seek_steers_towards_the_light_and_stops_in_the_dark() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(SEEK, &body, &c, &quiet(), false), (0.0, 0.0));
        let mut r = quiet();
        r.light[1] = 200.0; // front-left bright
        let (l, rr) = motors(SEEK, &body, &c, &r, false);
        assert!(rr > l && rr <= 1.0, "turns left: {l}, {rr}");
        let mut r = quiet();
        r.light[6] = 100.0;
        r.light[7] = 100.0;
        let (l, rr) = motors(SEEK, &body, &c, &r, false);
        assert!(l == -rr, "light behind: rotate on the spot");
        let mut r = quiet();
        r.light[2] = 100.0;
        r.light[3] = 100.0;
        assert_eq!(motors(SEEK, &body, &c, &r, false), (1.0, 1.0));
    }

    #[test]
    fn wall_follow_runs_free_keeps_its_distance_and_turns_at_a_front_wall() {
        let body = Body::new(&robot_config());
        let c = behaviour_config();
        assert_eq!(motors(WALL, &body, &c, &quiet(), false), (1.0, 1.0));
        let mut r = quiet();
        r.ir[0] = 600.0; // too close on the left
        let (l, rr) = motors(WALL, &body, &c, &r, false);
        assert!(l > rr, "turns right, away from the wall");
        r.ir[0] = 200.0; // too far
        let (l, rr) = motors(WALL, &body, &c, &r, false);
        assert!(l < rr, "turns left, towards the wall");
        r.ir[2] = 800.0;
        let (l, rr) = motors(WALL, &body, &c, &r, false);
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
        // a hungry robot that sees a light seeks it even beside an obstacle (the
        // brick ring it must bump); a sated one beside an obstacle avoids it
        let mut f = [0.0; 8];
        f[HUNGER] = 0.5;
        f[WARMTH] = 0.2;
        f[PROXIMITY] = 0.6;
        assert_eq!(hand_crafted(&c, 0.05, &f, Some(SADNESS), AVOID, 0.0), SEEK);
        f[HUNGER] = 0.1;
        assert_eq!(hand_crafted(&c, 0.05, &f, Some(0), WALL, 0.0), AVOID);
        let angry = hand_crafted(&c, 0.05, &[0.0; 8], Some(ANGER), WALL, 0.99);
        assert_eq!(angry, SEEK);
        assert_eq!(hand_crafted(&c, 0.05, &[0.0; 8], Some(ANGER), WALL, 0.0), AVOID);
    }
}
