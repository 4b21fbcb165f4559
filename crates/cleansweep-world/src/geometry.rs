//! Plane geometry. Trigonometry goes through `libm` so that every machine computes the same bits.

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A 2-D vector or point, in room units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// The unit vector at angle `theta` (radians, counter-clockwise from +x).
    #[inline]
    pub fn from_angle(theta: f64) -> Self {
        Vec2::new(libm::cos(theta), libm::sin(theta))
    }
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    #[inline]
    pub fn norm2(self) -> f64 {
        self.x * self.x + self.y * self.y
    }
    #[inline]
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }
    /// Angle in radians in `(-pi, pi]`.
    #[inline]
    pub fn angle(self) -> f64 {
        libm::atan2(self.y, self.x)
    }
    /// The unit vector along `self`, or zero for the zero vector.
    #[inline]
    pub fn unit(self) -> Vec2 {
        let n = self.norm();
        if n > 0.0 {
            Vec2::new(self.x / n, self.y / n)
        } else {
            Vec2::ZERO
        }
    }
    /// `self` shortened to at most `max` long (direction kept).
    #[inline]
    pub fn clip(self, max: f64) -> Vec2 {
        let n2 = self.norm2();
        if n2 > max * max {
            let s = max / n2.sqrt();
            Vec2::new(self.x * s, self.y * s)
        } else {
            self
        }
    }
    #[inline]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl AddAssign for Vec2 {
    #[inline]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, s: f64) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

/// Squared distance from `c` to the segment `a`-`b` (a point when `a == b`).
///
/// The operation order is part of the run-directory contract: the Python recomputation of
/// coverage performs exactly these float operations, so both sides agree bit for bit.
#[inline]
pub fn segment_dist2(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    let dx = b.x - a.x;
    let dy = b.y - a.y;
    let l2 = dx * dx + dy * dy;
    let mut s = 0.0;
    if l2 > 0.0 {
        s = ((c.x - a.x) * dx + (c.y - a.y) * dy) / l2;
        s = s.clamp(0.0, 1.0);
    }
    let px = a.x + s * dx - c.x;
    let py = a.y + s * dy - c.y;
    px * px + py * py
}

/// The first `s` in `[0, 1]` at which the point `p + s*d` meets the circle (`c`, `r`) while moving
/// inward; `Some(0.0)` when `p` is already on or inside the circle and `d` points inward.
#[inline]
pub fn ray_circle_entry(p: Vec2, d: Vec2, c: Vec2, r: f64) -> Option<f64> {
    let f = p - c;
    let b = f.dot(d);
    if b >= 0.0 {
        return None; // moving away from (or tangent to) the centre: never enters
    }
    let cc = f.norm2() - r * r;
    if cc <= 0.0 {
        return Some(0.0);
    }
    let a = d.norm2();
    if a == 0.0 {
        return None;
    }
    let disc = b * b - a * cc;
    if disc < 0.0 {
        return None;
    }
    let s = (-b - disc.sqrt()) / a;
    if (0.0..=1.0).contains(&s) {
        Some(s)
    } else {
        None
    }
}

/// The points where two circles' boundaries cross (zero, one or two).
pub fn circle_circle(c0: Vec2, r0: f64, c1: Vec2, r1: f64) -> Vec<Vec2> {
    let d = c1 - c0;
    let dist = d.norm();
    if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
        return Vec::new();
    }
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h2 = r0 * r0 - a * a;
    let h = if h2 > 0.0 { h2.sqrt() } else { 0.0 };
    let u = d * (1.0 / dist);
    let m = c0 + u * a;
    vec![m + u.perp() * h, m - u.perp() * h]
}

/// The points where a circle crosses the vertical line `x = x0` (or horizontal `y = y0` when `vertical` is false).
pub fn circle_axis_line(c: Vec2, r: f64, value: f64, vertical: bool) -> Vec<Vec2> {
    let off = if vertical { value - c.x } else { value - c.y };
    let h2 = r * r - off * off;
    if h2 < 0.0 {
        return Vec::new();
    }
    let h = h2.sqrt();
    if vertical {
        vec![Vec2::new(value, c.y + h), Vec2::new(value, c.y - h)]
    } else {
        vec![Vec2::new(c.x + h, value), Vec2::new(c.x - h, value)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distance_by_hand() {
        let a = Vec2::new(0.0, 0.0);
        let b = Vec2::new(4.0, 0.0);
        assert_eq!(segment_dist2(a, b, Vec2::new(2.0, 3.0)), 9.0);
        assert_eq!(segment_dist2(a, b, Vec2::new(-3.0, 4.0)), 25.0);
        assert_eq!(segment_dist2(a, b, Vec2::new(7.0, 4.0)), 25.0);
        assert_eq!(segment_dist2(a, a, Vec2::new(1.0, 1.0)), 2.0);
    }

    #[test]
    fn ray_enters_circle_at_the_right_place() {
        let s = ray_circle_entry(
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(3.0, 0.0),
            1.0,
        )
        .unwrap();
        assert!((s - 0.5).abs() < 1e-12);
        // moving away: no entry
        assert!(ray_circle_entry(
            Vec2::new(0.0, 0.0),
            Vec2::new(-4.0, 0.0),
            Vec2::new(3.0, 0.0),
            1.0
        )
        .is_none());
        // passing by
        assert!(ray_circle_entry(
            Vec2::new(0.0, 2.0),
            Vec2::new(6.0, 0.0),
            Vec2::new(3.0, 0.0),
            1.0
        )
        .is_none());
        // on the surface, moving in
        assert_eq!(
            ray_circle_entry(
                Vec2::new(2.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(3.0, 0.0),
                1.0
            ),
            Some(0.0)
        );
    }

    #[test]
    fn circle_intersections() {
        let pts = circle_circle(Vec2::new(0.0, 0.0), 1.0, Vec2::new(1.0, 0.0), 1.0);
        assert_eq!(pts.len(), 2);
        for p in pts {
            assert!((p.norm() - 1.0).abs() < 1e-12);
            assert!(((p - Vec2::new(1.0, 0.0)).norm() - 1.0).abs() < 1e-12);
        }
        let pts = circle_axis_line(Vec2::new(0.0, 0.0), 2.0, 1.0, true);
        assert!((pts[0].y - 3f64.sqrt()).abs() < 1e-12);
    }
}
