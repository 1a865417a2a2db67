//! A continuous 2-D world for a small differential-drive robot: walls as
//! segments, round obstacles as discs, lamps as points, and the geometry a
//! Khepera-like robot needs (ray casts for infrared distance sensors, the
//! light a directional sensor receives, collision tests and the kinematics
//! of two wheels).
//!
//! Conventions (those of the Khepera Simulator, O. Michel, 1995–96): lengths
//! in mm, angles in radians counter-clockwise from the x axis, the robot a
//! disc of radius `r`; a move that makes the disc overlap an obstacle is
//! undone (kinematics plus collision undo, no dynamics).
//!
//! - Ray cast: the distance along `o + t·d` (|d| = 1) to the first segment or
//!   disc it meets, by the usual segment–ray intersection (solve
//!   `o + t·d = a + s·(b − a)`, 0 ≤ s ≤ 1, t ≥ 0) and ray–circle
//!   intersection (the smaller root of `|o + t·d − c|² = ρ²`).
//! - Overlap: the distance from the robot's centre to a segment (the
//!   projection clamped to the segment) or to a disc's centre minus its
//!   radius is below `r`.
//! - Differential drive: wheel displacements `l`, `r` (mm per step) over wheel
//!   base `w` turn the robot by `(r − l)/w` and move it by `(l + r)/2` along the
//!   mean heading (midpoint rule, exact for straight lines and turns on the
//!   spot).

/// A point or a vector in mm.
pub type Vec2 = [f64; 2];

/// A wall segment from `a` to `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// One end.
    pub a: Vec2,
    /// The other end.
    pub b: Vec2,
}

/// A round solid obstacle; `tag` names what it stands for (for example the
/// brick ring of lamp `i`), `None` for plain obstacles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre.
    pub centre: Vec2,
    /// Radius (mm).
    pub radius: f64,
    /// What the disc stands for.
    pub tag: Option<usize>,
}

/// What a robot touched: the closest point of the obstacle and its tag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The point of the obstacle closest to the robot's centre.
    pub point: Vec2,
    /// The disc's tag (`None` for a wall or an untagged disc).
    pub tag: Option<usize>,
}

/// The static obstacles of an arena.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Obstacles {
    /// Walls.
    pub walls: Vec<Segment>,
    /// Discs.
    pub discs: Vec<Disc>,
}

fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// The dot product.
pub fn dot(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The z component of the cross product.
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Euclidean distance between `a` and `b`.
pub fn distance(a: Vec2, b: Vec2) -> f64 {
    let d = sub(a, b);
    dot(d, d).sqrt()
}

/// The point of segment `s` closest to `p`.
pub fn closest_on_segment(s: &Segment, p: Vec2) -> Vec2 {
    let ab = sub(s.b, s.a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 { (dot(sub(p, s.a), ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    [s.a[0] + t * ab[0], s.a[1] + t * ab[1]]
}

/// Distance along the ray `o + t·d` (`d` a unit vector) to segment `s`, when
/// the ray meets it.
pub fn ray_segment(o: Vec2, d: Vec2, s: &Segment) -> Option<f64> {
    let e = sub(s.b, s.a);
    let denom = cross(d, e);
    if denom.abs() < 1e-12 {
        return None;
    }
    let ao = sub(s.a, o);
    let t = cross(ao, e) / denom;
    let u = cross(ao, d) / denom;
    (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
}

/// Distance along the ray `o + t·d` (`d` a unit vector) to the circle of
/// `disc`, when the ray meets it (0 when `o` is inside).
pub fn ray_disc(o: Vec2, d: Vec2, disc: &Disc) -> Option<f64> {
    let oc = sub(o, disc.centre);
    let b = dot(oc, d);
    let c = dot(oc, oc) - disc.radius * disc.radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let disc2 = b * b - c;
    if disc2 < 0.0 {
        return None;
    }
    let t = -b - disc2.sqrt();
    (t >= 0.0).then_some(t)
}

impl Obstacles {
    /// The obstacles of which some point lies within `reach` of `p`, written
    /// into `near` (cleared first): indices of walls, then of discs offset by
    /// the number of walls. Sensing and collisions around one pose only need
    /// these.
    pub fn near(&self, p: Vec2, reach: f64, near: &mut Vec<usize>) {
        near.clear();
        for (i, w) in self.walls.iter().enumerate() {
            let d = sub(closest_on_segment(w, p), p);
            if dot(d, d) <= reach * reach {
                near.push(i);
            }
        }
        let nw = self.walls.len();
        for (i, d) in self.discs.iter().enumerate() {
            if distance(d.centre, p) - d.radius <= reach {
                near.push(nw + i);
            }
        }
    }

    /// Distance along the ray `o + t·d` to the first of the obstacles `near`
    /// (indices as [`Obstacles::near`] gives them), at most `max`.
    pub fn ray(&self, o: Vec2, d: Vec2, max: f64, near: &[usize]) -> f64 {
        let nw = self.walls.len();
        let mut best = max;
        for &i in near {
            let t = if i < nw { ray_segment(o, d, &self.walls[i]) } else { ray_disc(o, d, &self.discs[i - nw]) };
            if let Some(t) = t {
                best = best.min(t);
            }
        }
        best
    }

    /// The point of obstacle `i` (an index as [`Obstacles::near`] gives them)
    /// closest to `p`.
    pub fn closest(&self, i: usize, p: Vec2) -> Vec2 {
        let nw = self.walls.len();
        if i < nw {
            return closest_on_segment(&self.walls[i], p);
        }
        let d = &self.discs[i - nw];
        let dist = distance(d.centre, p);
        let k = if dist > 0.0 { d.radius / dist } else { 0.0 };
        [d.centre[0] + (p[0] - d.centre[0]) * k, d.centre[1] + (p[1] - d.centre[1]) * k]
    }

    /// The first obstacle of `near` that a disc of radius `r` at `p`
    /// overlaps (a wall before a disc), with its closest point.
    pub fn overlap(&self, p: Vec2, r: f64, near: &[usize]) -> Option<Contact> {
        let nw = self.walls.len();
        for &i in near {
            if i < nw {
                let q = closest_on_segment(&self.walls[i], p);
                if distance(q, p) < r {
                    return Some(Contact { point: q, tag: None });
                }
            } else {
                let d = &self.discs[i - nw];
                let dist = distance(d.centre, p);
                if dist < r + d.radius {
                    let k = if dist > 0.0 { d.radius / dist } else { 0.0 };
                    let q = [d.centre[0] + (p[0] - d.centre[0]) * k, d.centre[1] + (p[1] - d.centre[1]) * k];
                    return Some(Contact { point: q, tag: d.tag });
                }
            }
        }
        None
    }

    /// The distance from `p` to the nearest obstacle (surface to point).
    pub fn clearance(&self, p: Vec2) -> f64 {
        let walls = self.walls.iter().map(|w| distance(closest_on_segment(w, p), p));
        let discs = self.discs.iter().map(|d| distance(d.centre, p) - d.radius);
        walls.chain(discs).fold(f64::INFINITY, f64::min)
    }
}

/// A robot pose: position (mm) and heading (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x (mm).
    pub x: f64,
    /// y (mm).
    pub y: f64,
    /// Heading (rad, counter-clockwise from the x axis).
    pub heading: f64,
}

impl Pose {
    /// The position.
    pub fn position(&self) -> Vec2 {
        [self.x, self.y]
    }

    /// The pose after the left and right wheels moved `left` and `right` mm
    /// on a wheel base of `base` mm (midpoint rule); the heading is kept in
    /// (−π, π].
    pub fn driven(&self, left: f64, right: f64, base: f64) -> Pose {
        let turn = (right - left) / base;
        let forward = 0.5 * (left + right);
        let mid = self.heading + 0.5 * turn;
        Pose {
            x: self.x + forward * mid.cos(),
            y: self.y + forward * mid.sin(),
            heading: wrap_angle(self.heading + turn),
        }
    }
}

/// `a` wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // the usual case (a heading plus a small turn) without a division
    if a > -PI && a <= PI {
        return a;
    }
    if a > PI && a - TAU > -PI && a - TAU <= PI {
        return a - TAU;
    }
    if a <= -PI && a + TAU > -PI && a + TAU <= PI {
        return a + TAU;
    }
    let mut a = a % TAU;
    if a <= -PI {
        a += TAU;
    } else if a > PI {
        a -= TAU;
    }
    a
}

/// The four walls of a `width × height` box with its corner at the origin.
pub fn boundary(width: f64, height: f64) -> [Segment; 4] {
    [
        Segment { a: [0.0, 0.0], b: [width, 0.0] },
        Segment { a: [width, 0.0], b: [width, height] },
        Segment { a: [width, height], b: [0.0, height] },
        Segment { a: [0.0, height], b: [0.0, 0.0] },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn world() -> Obstacles {
        let mut walls = boundary(1000.0, 1000.0).to_vec();
        walls.push(Segment { a: [500.0, 0.0], b: [500.0, 400.0] });
        Obstacles { walls, discs: vec![Disc { centre: [200.0, 800.0], radius: 60.0, tag: Some(0) }] }
    }

    fn all(o: &Obstacles) -> Vec<usize> {
        (0..o.walls.len() + o.discs.len()).collect()
    }

    #[test]
    fn rays_hit_walls_and_discs_at_their_distance() {
        let o = world();
        let near = all(&o);
        // towards the inner wall at x = 500 from (400, 200)
        assert!((o.ray([400.0, 200.0], [1.0, 0.0], 1e9, &near) - 100.0).abs() < 1e-9);
        // above the inner wall's end the ray goes on to the outer wall
        assert!((o.ray([400.0, 600.0], [1.0, 0.0], 1e9, &near) - 600.0).abs() < 1e-9);
        // the disc: centre 200 away, radius 60
        assert!((o.ray([0.5, 800.0], [1.0, 0.0], 1e9, &near) - 139.5).abs() < 1e-9);
        // capped by max
        assert_eq!(o.ray([400.0, 200.0], [1.0, 0.0], 58.0, &near), 58.0);
        // a ray pointing away from a segment misses it
        assert_eq!(ray_segment([400.0, 200.0], [-1.0, 0.0], &o.walls[4]), None);
    }

    #[test]
    fn overlap_finds_walls_and_tagged_discs() {
        let o = world();
        let near = all(&o);
        assert_eq!(o.overlap([300.0, 300.0], 27.5, &near), None);
        let c = o.overlap([480.0, 100.0], 27.5, &near).expect("touches the inner wall");
        assert_eq!(c.tag, None);
        assert!((c.point[0] - 500.0).abs() < 1e-9 && (c.point[1] - 100.0).abs() < 1e-9);
        let c = o.overlap([200.0, 880.0], 27.5, &near).expect("touches the ring");
        assert_eq!(c.tag, Some(0));
        assert!((c.point[1] - 860.0).abs() < 1e-9);
        // beyond the inner wall's end: free
        assert_eq!(o.overlap([500.0, 440.0], 27.5, &near), None);
        assert!((o.clearance([300.0, 300.0]) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn near_keeps_only_obstacles_within_reach() {
        let o = world();
        let mut near = Vec::new();
        o.near([300.0, 300.0], 100.0, &mut near);
        assert!(near.is_empty());
        o.near([450.0, 200.0], 100.0, &mut near);
        assert_eq!(near, vec![4]);
        o.near([200.0, 700.0], 50.0, &mut near);
        assert_eq!(near, vec![o.walls.len()]);
    }

    #[test]
    fn differential_drive_goes_straight_and_turns_on_the_spot() {
        let p = Pose { x: 100.0, y: 100.0, heading: 0.0 };
        let q = p.driven(5.0, 5.0, 50.0);
        assert!((q.x - 105.0).abs() < 1e-12 && q.y == 100.0 && q.heading == 0.0);
        let q = p.driven(-2.5, 2.5, 50.0);
        assert!((q.x - 100.0).abs() < 1e-12 && (q.heading - 0.1).abs() < 1e-12);
        // a quarter turn in steps of 0.1 rad brings the heading to π/2
        let mut r = p;
        for _ in 0..157 {
            r = r.driven(-2.5, 2.5, 50.0);
        }
        assert!((r.heading - 15.7).abs() > 0.0 && (r.heading - wrap_angle(15.7)).abs() < 1e-9);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-FRAC_PI_2 - 2.0 * PI) + FRAC_PI_2).abs() < 1e-12);
    }
}
