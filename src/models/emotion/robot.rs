//! The Khepera-like robot in its arena: the arena built from the study
//! file, the 8 infrared distance and light sensors with their noise, and a
//! move with collision undo (Khepera Simulator conventions, O. Michel
//! 1995–96; not in the paper).
//!
//! - Distance reading of a sensor: three rays at its facing ± the ray
//!   offsets; a ray meeting an obstacle at distance d < range reads
//!   `1023 · (1 − d / range)`, the sensor the largest of its rays and of the
//!   closest point of every obstacle that lies within the rays' fan seen
//!   from an apex `ir_apex_mm` behind the sensor (so a wall's end between
//!   two rays is seen, as a bitmap sensor sees it, and with the apex at the
//!   robot's centre an obstacle touching the rim is seen by the sensor
//!   whose sector it lies in: a robot cannot push blindly into it); a reading
//!   below the floor is replaced by uniform noise in [0, floor), any other
//!   gets multiplicative noise × (1 + U(−a, a)), clamped to [0, 1023].
//! - Light reading: 500 (dark) minus, for every lit lamp within range and
//!   within ±half-angle of the sensor's facing,
//!   `cos(1.5·angle) · (range − d)/range · 450` (at half-angle 60° the
//!   cosine reaches 0 at the cone's edge), floored at 50, × (1 + U(−a, a)).
//!   Walls do not occlude light.

use rand::Rng;

use super::config::{ArenaConfig, RobotConfig};
use crate::sim::random::uniform;
use std::f64::consts::FRAC_PI_2;

use crate::sim::world2d::{boundary, cross, distance, dot, wrap_angle, Contact, Disc, Obstacles, Pose, Segment, Vec2};

/// The sensors' origins and facing unit vectors at one pose.
struct Frame {
    origin: [Vec2; 8],
    facing: [Vec2; 8],
}

/// Darkest light reading.
pub const DARK: f64 = 500.0;
/// Brightest light reading.
pub const BRIGHT: f64 = 50.0;
/// Largest distance reading.
pub const IR_MAX: f64 = 1023.0;

/// The arena: obstacles (walls, then one brick ring per lamp, tagged with
/// the lamp's index) and the lamps.
#[derive(Debug, Clone)]
pub struct Arena {
    /// Walls and brick rings.
    pub obstacles: Obstacles,
    /// Lamp centres.
    pub lamps: Vec<Vec2>,
    /// Width and height.
    pub size: [f64; 2],
    /// Distance from a lamp within which a contact bumps its food source.
    pub food_bump: f64,
}

impl Arena {
    /// The arena of `[emotion.arena]`.
    pub fn new(c: &ArenaConfig) -> Arena {
        let mut walls = boundary(c.size_mm[0], c.size_mm[1]).to_vec();
        walls.extend(c.walls.iter().map(|w| Segment { a: [w[0], w[1]], b: [w[2], w[3]] }));
        let discs = c
            .lamps
            .iter()
            .enumerate()
            .map(|(i, l)| Disc { centre: *l, radius: c.ring_radius_mm, tag: Some(i) })
            .collect();
        Arena {
            obstacles: Obstacles { walls, discs },
            lamps: c.lamps.clone(),
            size: c.size_mm,
            food_bump: c.food_bump_mm,
        }
    }

    /// The food source a contact bumps: the lamp whose ring it touched,
    /// when the contact point is within `food_bump` of the lamp.
    pub fn food_bumped(&self, contact: &Contact) -> Option<usize> {
        let i = contact.tag?;
        (distance(contact.point, self.lamps[i]) <= self.food_bump).then_some(i)
    }
}

/// The robot's geometry and sensor model, resolved from `[emotion.robot]`.
#[derive(Debug, Clone)]
pub struct Body {
    /// Radius.
    pub radius: f64,
    /// Wheel base.
    pub wheel_base: f64,
    /// Wheel displacement per step at full speed.
    pub speed: f64,
    /// Per-wheel multiplicative noise.
    pub motion_noise: f64,
    /// Sensor position angles (rad).
    pub position: [f64; 8],
    /// Sensor facing angles (rad).
    pub facing: [f64; 8],
    /// Their cosines.
    pub facing_cos: [f64; 8],
    /// Their sines.
    pub facing_sin: [f64; 8],
    /// Rear light sensors.
    pub rear: [usize; 2],
    position_cos: [f64; 8],
    position_sin: [f64; 8],
    ir_range: f64,
    ir_apex: f64,
    ray_cos: [f64; 3],
    ray_sin: [f64; 3],
    /// The rays' fan [lo, hi] (rad) and, when it lies within ±90°, the
    /// tangents of its ends.
    fan: [f64; 2],
    fan_tan: Option<(f64, f64)>,
    ir_floor: f64,
    ir_noise: f64,
    light_range: f64,
    light_cos_half: f64,
    cone_k: f64,
    light_noise: f64,
    /// The largest distance at which an obstacle can matter for sensing or
    /// collision this step (radius + IR range + a step).
    reach: f64,
}

/// What the sensors read at one pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Readings {
    /// Distance readings, 0 (nothing) – 1023 (touching).
    pub ir: [f64; 8],
    /// Light readings, 500 (dark) – 50 (brightest).
    pub light: [f64; 8],
}

impl Readings {
    /// Normalised light of sensor `i`: (500 − L)/450 in [0, 1].
    pub fn light_level(&self, i: usize) -> f64 {
        ((DARK - self.light[i]) / (DARK - BRIGHT)).clamp(0.0, 1.0)
    }
}

impl Body {
    /// The body of `[emotion.robot]`.
    pub fn new(c: &RobotConfig) -> Body {
        let rad = f64::to_radians;
        let mut position = [0.0; 8];
        let mut facing = [0.0; 8];
        for (i, s) in c.sensors_deg.iter().take(8).enumerate() {
            position[i] = rad(s[0]);
            facing[i] = rad(s[1]);
        }
        let rays = c.ir_rays_deg.map(rad);
        let fan = rays.iter().fold([0.0f64, 0.0f64], |[lo, hi], &r| [lo.min(r), hi.max(r)]);
        Body {
            radius: c.radius_mm,
            wheel_base: c.wheel_base_mm,
            speed: c.speed_mm_per_step,
            motion_noise: c.motion_noise,
            position,
            facing,
            facing_cos: facing.map(f64::cos),
            facing_sin: facing.map(f64::sin),
            rear: c.rear_sensors,
            position_cos: position.map(f64::cos),
            position_sin: position.map(f64::sin),
            ir_range: c.ir_range_mm,
            ir_apex: c.ir_apex_mm,
            ray_cos: rays.map(f64::cos),
            ray_sin: rays.map(f64::sin),
            fan,
            fan_tan: (fan[0] > -FRAC_PI_2 && fan[1] < FRAC_PI_2).then(|| (fan[0].tan(), fan[1].tan())),
            ir_floor: c.ir_floor,
            ir_noise: c.ir_noise,
            light_range: c.light_range_mm,
            light_cos_half: rad(c.light_half_angle_deg).cos(),
            cone_k: 1.5 * 60.0 / c.light_half_angle_deg,
            light_noise: c.light_noise,
            reach: c.radius_mm + c.ir_range_mm + 2.0 * c.speed_mm_per_step,
        }
    }

    /// Where the sensors sit at `pose` and where they face (unit vectors):
    /// one `sin_cos` of the heading turns the body-frame directions.
    fn frame(&self, pose: &Pose) -> Frame {
        let (s, c) = pose.heading.sin_cos();
        let rot = |x: f64, y: f64| [c * x - s * y, s * x + c * y];
        let mut f = Frame { origin: [[0.0; 2]; 8], facing: [[0.0; 2]; 8] };
        for i in 0..8 {
            let p = rot(self.position_cos[i], self.position_sin[i]);
            f.origin[i] = [pose.x + self.radius * p[0], pose.y + self.radius * p[1]];
            f.facing[i] = rot(self.facing_cos[i], self.facing_sin[i]);
        }
        f
    }

    /// The obstacles that matter around `pose`, into `near`.
    pub fn near(&self, arena: &Arena, pose: &Pose, near: &mut Vec<usize>) {
        arena.obstacles.near(pose.position(), self.reach, near);
    }

    /// The noise-free distance reading of sensor `i` at `pose`.
    pub fn ir_exact(&self, arena: &Arena, pose: &Pose, i: usize, near: &[usize]) -> f64 {
        self.ir_at(arena, &self.frame(pose), i, near)
    }

    fn ir_at(&self, arena: &Arena, frame: &Frame, i: usize, near: &[usize]) -> f64 {
        if near.is_empty() {
            return 0.0;
        }
        let o = frame.origin[i];
        let f = frame.facing[i];
        let mut best: f64 = 0.0;
        for (rc, rs) in self.ray_cos.iter().zip(&self.ray_sin) {
            let dir = [f[0] * rc - f[1] * rs, f[1] * rc + f[0] * rs];
            let d = arena.obstacles.ray(o, dir, self.ir_range, near);
            if d < self.ir_range {
                best = best.max(IR_MAX * (1.0 - d / self.ir_range));
            }
        }
        for &k in near {
            let q = arena.obstacles.closest(k, o);
            let w = [q[0] - o[0], q[1] - o[1]];
            let d = (w[0] * w[0] + w[1] * w[1]).sqrt();
            // the fan's apex sits `ir_apex` behind the sensor
            let a = [w[0] + self.ir_apex * f[0], w[1] + self.ir_apex * f[1]];
            if d < self.ir_range && self.in_fan(dot(f, a), cross(f, a)) {
                best = best.max(IR_MAX * (1.0 - d / self.ir_range));
            }
        }
        best
    }

    /// Whether the direction with components `x` ahead and `y` to the left
    /// of a sensor lies within its rays' fan [lo, hi] (by tangents when the
    /// fan lies within ±90°, as the default ±15° does).
    fn in_fan(&self, x: f64, y: f64) -> bool {
        match self.fan_tan {
            Some((lo, hi)) => x > 0.0 && y >= x * lo && y <= x * hi,
            None => (self.fan[0]..=self.fan[1]).contains(&y.atan2(x)),
        }
    }

    /// The noise-free light reading of sensor `i` at `pose` with the lamps
    /// `lit`.
    pub fn light_exact(&self, arena: &Arena, pose: &Pose, i: usize, lit: &[bool]) -> f64 {
        self.light_at(arena, &self.frame(pose), i, lit)
    }

    fn light_at(&self, arena: &Arena, frame: &Frame, i: usize, lit: &[bool]) -> f64 {
        let o = frame.origin[i];
        let f = frame.facing[i];
        let mut drop = 0.0;
        for (lamp, &on) in arena.lamps.iter().zip(lit) {
            if !on {
                continue;
            }
            let v = [lamp[0] - o[0], lamp[1] - o[1]];
            let d2 = v[0] * v[0] + v[1] * v[1];
            if d2 >= self.light_range * self.light_range {
                continue;
            }
            let d = d2.sqrt();
            // cos of the angle between the facing and the lamp
            let c = if d > 0.0 { (dot(f, v) / d).clamp(-1.0, 1.0) } else { 1.0 };
            if c > self.light_cos_half {
                drop += self.cone(c) * (self.light_range - d) / self.light_range * (DARK - BRIGHT);
            }
        }
        (DARK - drop).max(BRIGHT)
    }

    /// `cos(k·a)` for the angle a with cos a = `c` (a in [0, π]) and
    /// k = 1.5 · 60° / half-angle, floored at 0; for k = 1.5 by
    /// `cos 1.5a = cos a · cos(a/2) − sin a · sin(a/2)` with the half-angle
    /// formulas, without inverse trigonometry.
    fn cone(&self, c: f64) -> f64 {
        let v = if self.cone_k == 1.5 {
            let half_c = (0.5 * (1.0 + c)).sqrt();
            let half_s = (0.5 * (1.0 - c)).max(0.0).sqrt();
            let s = (1.0 - c * c).max(0.0).sqrt();
            c * half_c - s * half_s
        } else {
            (self.cone_k * c.acos()).cos()
        };
        v.max(0.0)
    }

    /// Whether some lamp is within light range of some sensor at `pose`.
    fn any_lamp_near(&self, arena: &Arena, pose: &Pose) -> bool {
        let reach = self.light_range + self.radius;
        arena.lamps.iter().any(|l| {
            let (dx, dy) = (l[0] - pose.x, l[1] - pose.y);
            dx * dx + dy * dy < reach * reach
        })
    }

    /// All readings at `pose`, with noise from `rng`.
    pub fn sense<R: Rng + ?Sized>(
        &self,
        arena: &Arena,
        pose: &Pose,
        lit: &[bool],
        near: &[usize],
        rng: &mut R,
    ) -> Readings {
        let mut r = Readings::default();
        let frame = self.frame(pose);
        let lamps = self.any_lamp_near(arena, pose);
        for i in 0..8 {
            let d = self.ir_at(arena, &frame, i, near);
            r.ir[i] = if d < self.ir_floor {
                self.ir_floor * uniform(rng)
            } else {
                (d * (1.0 + self.ir_noise * (2.0 * uniform(rng) - 1.0))).clamp(0.0, IR_MAX)
            };
            let l = if lamps { self.light_at(arena, &frame, i, lit) } else { DARK };
            r.light[i] = (l * (1.0 + self.light_noise * (2.0 * uniform(rng) - 1.0))).clamp(BRIGHT, DARK);
        }
        r
    }

    /// Moves from `pose` with wheel commands `left`, `right` in [−1, 1]
    /// (shares of full speed) with motion noise; a move into an obstacle is
    /// undone. Returns the new pose and the contact of an undone move.
    pub fn drive<R: Rng + ?Sized>(
        &self,
        arena: &Arena,
        pose: &Pose,
        left: f64,
        right: f64,
        near: &[usize],
        rng: &mut R,
    ) -> (Pose, Option<Contact>) {
        let noise = |rng: &mut R| 1.0 + self.motion_noise * (2.0 * uniform(rng) - 1.0);
        let l = left * self.speed * noise(rng);
        let r = right * self.speed * noise(rng);
        let next = pose.driven(l, r, self.wheel_base);
        match arena.obstacles.overlap(next.position(), self.radius, near) {
            Some(contact) => (*pose, Some(contact)),
            None => (next, None),
        }
    }

    /// A collision-free start: uniform positions (at least `clearance` from
    /// every obstacle's surface to the rim) and a uniform heading, by
    /// rejection; `None` after 100 000 tries.
    pub fn random_start<R: Rng + ?Sized>(&self, arena: &Arena, clearance: f64, rng: &mut R) -> Option<Pose> {
        for _ in 0..100_000 {
            let x = arena.size[0] * uniform(rng);
            let y = arena.size[1] * uniform(rng);
            let heading = wrap_angle(std::f64::consts::TAU * uniform(rng));
            if arena.obstacles.clearance([x, y]) >= self.radius + clearance {
                return Some(Pose { x, y, heading });
            }
        }
        None
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sim::engine::stream_rng;

    pub(crate) fn robot_config() -> RobotConfig {
        RobotConfig {
            radius_mm: 27.5,
            wheel_base_mm: 50.0,
            speed_mm_per_step: 5.0,
            motion_noise: 0.1,
            sensors_deg: vec![
                [90.0, 90.0],
                [45.0, 45.0],
                [10.0, 0.0],
                [-10.0, 0.0],
                [-45.0, -45.0],
                [-90.0, -90.0],
                [160.0, 180.0],
                [-160.0, 180.0],
            ],
            rear_sensors: [6, 7],
            ir_range_mm: 58.0,
            ir_apex_mm: 27.5,
            ir_rays_deg: [-22.5, 0.0, 22.5],
            ir_floor: 7.0,
            ir_noise: 0.1,
            light_range_mm: 250.0,
            light_half_angle_deg: 60.0,
            light_noise: 0.05,
            still_mm: 0.5,
        }
    }

    pub(crate) fn arena_config() -> ArenaConfig {
        ArenaConfig {
            size_mm: [1000.0, 1000.0],
            walls: vec![[500.0, 0.0, 500.0, 400.0]],
            lamps: vec![[200.0, 800.0]],
            ring_radius_mm: 60.0,
            food_bump_mm: 80.0,
        }
    }

    #[test]
    fn infrared_reads_distance_within_range_only() {
        let body = Body::new(&robot_config());
        let arena = Arena::new(&arena_config());
        let mut near = Vec::new();
        // facing the inner wall (x = 500) from 30 mm in front of the rim
        let pose = Pose { x: 500.0 - 27.5 - 30.0, y: 200.0, heading: 0.0 };
        body.near(&arena, &pose, &mut near);
        let front = body.ir_exact(&arena, &pose, 2, &near);
        // the sensor sits at 10° on the rim: slightly behind the front point
        let o = body.frame(&pose).origin[2];
        let d = 500.0 - o[0];
        assert!((front - IR_MAX * (1.0 - d / 58.0)).abs() < 1e-9, "{front}");
        assert_eq!(body.ir_exact(&arena, &pose, 6, &near), 0.0, "the rear sensor sees nothing");
        let far = Pose { x: 300.0, y: 200.0, heading: 0.0 };
        body.near(&arena, &far, &mut near);
        assert!(near.is_empty());
        let mut rng = stream_rng(1, 0, 0);
        let r = body.sense(&arena, &far, &[true], &near, &mut rng);
        assert!(r.ir.iter().all(|&v| (0.0..7.0).contains(&v)), "noise below the floor: {:?}", r.ir);
        // no lamp within range: dark up to the ±5 % noise
        assert!(r.light.iter().all(|&v| (0.95 * DARK..=DARK).contains(&v)), "{:?}", r.light);
    }

    #[test]
    fn light_comes_from_lit_lamps_in_the_cone() {
        let body = Body::new(&robot_config());
        let arena = Arena::new(&arena_config());
        // 150 mm below the lamp, facing it
        let pose = Pose { x: 200.0, y: 650.0, heading: std::f64::consts::FRAC_PI_2 };
        let front = body.light_exact(&arena, &pose, 2, &[true]);
        assert!((BRIGHT..350.0).contains(&front), "{front}");
        assert_eq!(body.light_exact(&arena, &pose, 2, &[false]), DARK, "an empty source is dark");
        // the rear sensors face away: dark; turned round they are bright
        assert_eq!(body.light_exact(&arena, &pose, 6, &[true]), DARK);
        let back = Pose { heading: -std::f64::consts::FRAC_PI_2, ..pose };
        assert!(body.light_exact(&arena, &back, 6, &[true]) < 350.0);
    }

    #[test]
    fn a_move_into_a_wall_is_undone_and_a_ring_bump_feeds() {
        let body = Body::new(&robot_config());
        let arena = Arena::new(&arena_config());
        let mut near = Vec::new();
        let mut rng = stream_rng(2, 0, 0);
        let pose = Pose { x: 500.0 - 27.5 - 2.0, y: 200.0, heading: 0.0 };
        body.near(&arena, &pose, &mut near);
        let (after, contact) = body.drive(&arena, &pose, 1.0, 1.0, &near, &mut rng);
        assert_eq!(after, pose);
        assert!(contact.is_some_and(|c| arena.food_bumped(&c).is_none()));
        let ring = Pose { x: 200.0, y: 800.0 - 60.0 - 27.5 - 2.0, heading: std::f64::consts::FRAC_PI_2 };
        body.near(&arena, &ring, &mut near);
        let (after, contact) = body.drive(&arena, &ring, 1.0, 1.0, &near, &mut rng);
        assert_eq!(after, ring);
        assert_eq!(contact.and_then(|c| arena.food_bumped(&c)), Some(0));
        // free space: the robot moves about 5 mm
        let free = Pose { x: 300.0, y: 300.0, heading: 0.0 };
        body.near(&arena, &free, &mut near);
        let (after, contact) = body.drive(&arena, &free, 1.0, 1.0, &near, &mut rng);
        assert!(contact.is_none() && (after.x - 305.0).abs() <= 0.5 + 1e-9);
        let start = body.random_start(&arena, 50.0, &mut rng).expect("a start");
        assert!(arena.obstacles.clearance(start.position()) >= 77.5);
    }
}
