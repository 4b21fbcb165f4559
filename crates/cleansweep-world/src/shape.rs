//! The solids besides circles: thick walls (polylines) and solid polygons (boxes are polygons), both
//! reduced to **edges**: straight segments with a half-thickness (a wall's half-thickness; 0 for a
//! polygon's edge). Every query the engine asks of a solid (how far a point is from it, where a moving
//! disc first touches it, the normal there) is answered per edge, exactly, by the functions here; a
//! polygon adds only "is this point inside" ([`Polygon::contains`]).
//!
//! A disc of radius `r` touches an edge when its centre comes within `r + half` of the segment: the
//! segment grown by that radius is a capsule, and a move's first contact with it is the first entry of
//! the centre's path into the capsule.

use crate::geometry::{ray_circle_entry, segment_dist2, Vec2};
use serde::{Deserialize, Serialize};

/// A thick wall: a polyline nothing crosses. Its edges are its segments, grown by half its thickness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    pub points: Vec<[f64; 2]>,
    pub thickness: f64,
}

/// A solid polygon (a table top, a cupboard, an imported occupied area); `kind` and `fragile` say what it
/// is (WORLDS.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Polygon {
    pub points: Vec<[f64; 2]>,
    #[serde(default)]
    pub kind: Option<String>,
    #[serde(default)]
    pub fragile: bool,
}

impl Polygon {
    /// The axis-aligned box `[x0, x1] x [y0, y1]` as a polygon (counter-clockwise).
    pub fn from_box(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon {
            points: vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
            kind: None,
            fragile: false,
        }
    }

    /// Whether `p` lies strictly inside (even-odd rule; a point on the boundary may go either way).
    pub fn contains(&self, p: Vec2) -> bool {
        ring_contains(&self.points, p)
    }

    /// Its bounding box: the least and the greatest of its points' coordinates.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for &[x, y] in &self.points {
            (lo.x, lo.y, hi.x, hi.y) = (lo.x.min(x), lo.y.min(y), hi.x.max(x), hi.y.max(y));
        }
        (lo, hi)
    }

    /// Whether it is the axis-aligned box that [`Polygon::from_box`] makes, and which.
    pub fn as_box(&self) -> Option<[f64; 4]> {
        match self.points.as_slice() {
            [[x0, y0], [x1, y0b], [x1b, y1], [x0b, y1b]]
                if y0 == y0b && x1 == x1b && y1 == y1b && x0 == x0b && x0 < x1 && y0 < y1 =>
            {
                Some([*x0, *y0, *x1, *y1])
            }
            _ => None,
        }
    }
}

/// Whether `p` lies strictly inside the closed ring `points` (even-odd rule, so a ring that crosses
/// itself counts the parts it winds round an odd number of times).
pub fn ring_contains(points: &[[f64; 2]], p: Vec2) -> bool {
    let n = points.len();
    if n < 3 {
        return false;
    }
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi) = (points[i][0], points[i][1]);
        let (xj, yj) = (points[j][0], points[j][1]);
        if (yi > p.y) != (yj > p.y) && p.x < (xj - xi) * (p.y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// The area enclosed by a ring (absolute; the shoelace formula).
pub fn ring_area(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (points[i], points[(i + 1) % n]);
        a += p[0] * q[1] - q[0] * p[1];
    }
    (a / 2.0).abs()
}

/// A named area of a world (its `kind` is what region-sensing schemas report): not a solid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Region {
    pub name: String,
    pub kind: String,
    pub points: Vec<[f64; 2]>,
}

impl Region {
    /// Whether `p` lies inside (even-odd rule).
    pub fn contains(&self, p: Vec2) -> bool {
        ring_contains(&self.points, p)
    }
}

/// One straight piece of a solid: the segment `a`-`b` grown by `half`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub a: Vec2,
    pub b: Vec2,
    pub half: f64,
    /// Whether the solid it belongs to is fragile (a polygon marked `fragile`; walls never are).
    pub fragile: bool,
}

impl Edge {
    /// The point of the segment nearest to `p`.
    #[inline]
    pub fn nearest(&self, p: Vec2) -> Vec2 {
        let d = self.b - self.a;
        let l2 = d.norm2();
        if l2 == 0.0 {
            return self.a;
        }
        let s = ((p - self.a).dot(d) / l2).clamp(0.0, 1.0);
        self.a + d * s
    }

    /// Squared distance from `p` to the segment (its centre line, not its surface).
    #[inline]
    pub fn dist2(&self, p: Vec2) -> f64 {
        segment_dist2(self.a, self.b, p)
    }

    /// Squared distance between the segment and the segment `p`-`q` (0 when they cross).
    pub fn dist2_to_segment(&self, p: Vec2, q: Vec2) -> f64 {
        let (a, b) = (self.a, self.b);
        let cross = |o: Vec2, u: Vec2, v: Vec2| (u - o).cross(v - o);
        let (d1, d2) = (cross(p, q, a), cross(p, q, b));
        let (d3, d4) = (cross(a, b, p), cross(a, b, q));
        if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
            return 0.0;
        }
        segment_dist2(p, q, a)
            .min(segment_dist2(p, q, b))
            .min(segment_dist2(a, b, p))
            .min(segment_dist2(a, b, q))
    }

    /// The first `s` in `[0, 1]` at which `p + s * d` enters the capsule of radius `half + grow` around
    /// the segment, with the outward normal there; `Some((0, n))` when `p` is already inside and moving
    /// further in. `None` when the path does not enter it.
    #[inline]
    pub fn entry(&self, p: Vec2, d: Vec2, grow: f64) -> Option<(f64, Vec2)> {
        let r = self.half + grow;
        // the path's box and the capsule's box apart: no contact (most edges of a short list)
        let e = p + d;
        if p.x.max(e.x) < self.a.x.min(self.b.x) - r
            || p.x.min(e.x) > self.a.x.max(self.b.x) + r
            || p.y.max(e.y) < self.a.y.min(self.b.y) - r
            || p.y.min(e.y) > self.a.y.max(self.b.y) + r
        {
            return None;
        }
        let q0 = self.nearest(p);
        let off = p - q0;
        if off.norm2() <= r * r {
            // inside (or on) the capsule: a contact now, if the move goes deeper
            let n = if off.norm2() > 0.0 {
                off.unit()
            } else {
                (self.b - self.a).perp().unit()
            };
            return (d.dot(n) < 0.0).then_some((0.0, n));
        }
        let mut best: Option<(f64, Vec2)> = None;
        let mut take = |s: f64, n: Vec2| {
            if best.is_none_or(|(bs, _)| s < bs) {
                best = Some((s, n));
            }
        };
        // the two ends: circles of radius r
        for c in [self.a, self.b] {
            if let Some(s) = ray_circle_entry(p, d, c, r) {
                take(s, (p + d * s - c).unit());
            }
        }
        // the two sides: lines at distance r from the segment's line, between its ends
        let ab = self.b - self.a;
        let len = ab.norm();
        if len > 0.0 {
            let u = ab * (1.0 / len);
            let n = u.perp();
            let h0 = n.dot(p - self.a);
            let hd = n.dot(d);
            let side = if h0 >= 0.0 { 1.0 } else { -1.0 };
            // moving toward the segment's line from this side
            if hd * side < 0.0 {
                let s = (side * r - h0) / hd;
                if (0.0..=1.0).contains(&s) {
                    let t = u.dot(p + d * s - self.a);
                    if (0.0..=len).contains(&t) {
                        take(s, n * side);
                    }
                }
            }
        }
        best
    }
}

/// The edges of walls and polygons, in order: each wall's segments, then each polygon's sides.
pub fn edges_of(walls: &[Wall], polygons: &[Polygon]) -> Vec<Edge> {
    let v = |p: &[f64; 2]| Vec2::new(p[0], p[1]);
    let mut out = Vec::new();
    for w in walls {
        for pair in w.points.windows(2) {
            out.push(Edge {
                a: v(&pair[0]),
                b: v(&pair[1]),
                half: w.thickness / 2.0,
                fragile: false,
            });
        }
    }
    for poly in polygons {
        let n = poly.points.len();
        for i in 0..n {
            out.push(Edge {
                a: v(&poly.points[i]),
                b: v(&poly.points[(i + 1) % n]),
                half: 0.0,
                fragile: poly.fragile,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_box_contains_its_inside_only() {
        let b = Polygon::from_box(1.0, 1.0, 3.0, 2.0);
        assert!(b.contains(Vec2::new(2.0, 1.5)));
        assert!(!b.contains(Vec2::new(0.5, 1.5)));
        assert!(!b.contains(Vec2::new(2.0, 2.5)));
        assert_eq!(edges_of(&[], &[b]).len(), 4);
    }

    #[test]
    fn entry_meets_the_side_and_the_end() {
        let e = Edge {
            a: Vec2::new(0.0, 0.0),
            b: Vec2::new(4.0, 0.0),
            half: 0.15,
            fragile: false,
        };
        // straight down onto the middle: the side at y = 0.65
        let (s, n) = e
            .entry(Vec2::new(2.0, 2.0), Vec2::new(0.0, -2.0), 0.5)
            .unwrap();
        assert!((s - (2.0 - 0.65) / 2.0).abs() < 1e-12 && n == Vec2::new(0.0, 1.0));
        // along the line from beyond the end: the end circle at x = 4.65
        let (s, n) = e
            .entry(Vec2::new(6.0, 0.0), Vec2::new(-2.0, 0.0), 0.5)
            .unwrap();
        assert!((s - (6.0 - 4.65) / 2.0).abs() < 1e-12 && (n - Vec2::new(1.0, 0.0)).norm() < 1e-12);
        // moving away: no entry
        assert!(e
            .entry(Vec2::new(2.0, 2.0), Vec2::new(0.0, 1.0), 0.5)
            .is_none());
        // passing beside it: no entry
        assert!(e
            .entry(Vec2::new(-2.0, 1.0), Vec2::new(8.0, 0.0), 0.5)
            .is_none());
    }

    #[test]
    fn segment_distance_is_zero_when_crossing_and_exact_otherwise() {
        let e = Edge {
            a: Vec2::new(0.0, 0.0),
            b: Vec2::new(4.0, 0.0),
            half: 0.0,
            fragile: false,
        };
        assert_eq!(
            e.dist2_to_segment(Vec2::new(1.0, -1.0), Vec2::new(2.0, 1.0)),
            0.0
        );
        assert!((e.dist2_to_segment(Vec2::new(1.0, 1.0), Vec2::new(3.0, 2.0)) - 1.0).abs() < 1e-12);
        assert!((e.dist2_to_segment(Vec2::new(5.0, 0.0), Vec2::new(7.0, 0.0)) - 1.0).abs() < 1e-12);
    }

    fn pt() -> impl Strategy<Value = Vec2> {
        (-5.0..5.0f64, -5.0..5.0f64).prop_map(|(x, y)| Vec2::new(x, y))
    }

    proptest! {
        /// The exact entry against a brute-force walk along the path: the walk finds the capsule no
        /// sooner than the entry says, and at the entry the centre is on the capsule's surface.
        #[test]
        fn entry_agrees_with_a_brute_force_walk(a in pt(), b in pt(), p in pt(), d in pt(), half in 0.0..0.5f64) {
            let e = Edge { a, b, half, fragile: false };
            let r = half + 0.5;
            prop_assume!(e.dist2(p) > (r + 1e-6) * (r + 1e-6));
            let steps = 4000;
            let first = (0..=steps).map(|k| k as f64 / steps as f64).find(|&s| e.dist2(p + d * s) < r * r);
            match (e.entry(p, d, 0.5), first) {
                (Some((s, n)), Some(f)) => {
                    prop_assert!(s <= f + 1e-9, "entry {} after the walk's {}", s, f);
                    prop_assert!(f - s <= 2.0 / steps as f64 + 1e-9, "entry {} long before the walk's {}", s, f);
                    let at = p + d * s;
                    prop_assert!((e.dist2(at).sqrt() - r).abs() < 1e-6);
                    prop_assert!((n.norm() - 1.0).abs() < 1e-9);
                    prop_assert!(n.dot(at - e.nearest(at)) > 0.0, "the normal points out");
                }
                (None, Some(f)) => {
                    // only a graze shorter than the walk's resolution may be missed
                    let deepest = (0..=steps).map(|k| e.dist2(p + d * (k as f64 / steps as f64))).fold(f64::INFINITY, f64::min);
                    prop_assert!(r - deepest.sqrt() < 1e-6, "missed an entry at {}", f);
                }
                (Some((s, _)), None) => {
                    // an entry the walk stepped over must be a graze
                    let at = p + d * s;
                    prop_assert!((e.dist2(at).sqrt() - r).abs() < 1e-6);
                }
                (None, None) => {}
            }
        }
    }
}
