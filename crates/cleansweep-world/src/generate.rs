//! The seeded generator of the paper's room.
//!
//! The paper's room is 64 x 64 units with 15% of its area covered by circular obstacles. We place
//! circles one at a time at uniformly random positions with radii drawn uniformly from
//! `[r_min, r_max]`, rejecting any that comes closer than `min_gap` to another circle or to a wall.
//! The last circle is sized so that the total area is exactly the target (circles do not overlap,
//! so the union's area is the plain sum).
//!
//! **Connectivity by construction.** With every gap wider than the robot's diameter, the set of
//! positions the robot's centre may take is the box `[r, W - r] x [r, H - r]` minus disjoint
//! closed discs lying strictly inside it, and such a set is connected. So every seed gives a room
//! whose free space is connected; `cleanable::reachable_grid` checks it independently in tests.

use crate::geometry::Vec2;
use crate::world::{Circle, World, WorldError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Parameters of the paper-room generator.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomSpec {
    pub width: f64,
    pub height: f64,
    /// Fraction of the room's area covered by obstacles.
    pub coverage: f64,
    pub r_min: f64,
    pub r_max: f64,
    /// Smallest surface-to-surface gap between two circles, or a circle and a wall.
    pub min_gap: f64,
}

impl RoomSpec {
    /// The paper's room: 64 x 64, 15% obstacles.
    pub fn paper() -> RoomSpec {
        RoomSpec {
            width: 64.0,
            height: 64.0,
            coverage: 0.15,
            r_min: 1.0,
            r_max: 2.5,
            min_gap: 1.2,
        }
    }
}

/// The RNG stream of the world generator; agents use streams 1.. (see `cleansweep-sim`).
pub const WORLD_STREAM: u64 = 0;

/// The paper's room for `seed`.
pub fn paper_room(seed: u64) -> World {
    generate(&RoomSpec::paper(), seed).expect("the paper's room spec is valid")
}

/// A room of circles for `seed`, following `spec`.
pub fn generate(spec: &RoomSpec, seed: u64) -> Result<World, WorldError> {
    if !(0.0..0.5).contains(&spec.coverage) {
        return Err(WorldError::Other(format!(
            "coverage must be in [0, 0.5), got {}",
            spec.coverage
        )));
    }
    if !(spec.r_min > 0.0 && spec.r_max >= spec.r_min) {
        return Err(WorldError::Other("need 0 < r_min <= r_max".into()));
    }
    if spec.min_gap <= 2.0 * crate::world::ROBOT_RADIUS {
        return Err(WorldError::Other(
            "min_gap must exceed the robot's diameter".into(),
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(WORLD_STREAM);
    let target = spec.coverage * spec.width * spec.height;
    // Restart from scratch (with fresh draws) if the room jams; in practice the first try succeeds.
    for _attempt in 0..100 {
        let mut circles: Vec<Circle> = Vec::new();
        let mut area = 0.0;
        let mut failures = 0;
        while target - area > PI * 0.25 * 0.25 && failures < 20_000 {
            let remaining = target - area;
            let mut r = spec.r_min + (spec.r_max - spec.r_min) * rng.random::<f64>();
            if PI * r * r > remaining || remaining - PI * r * r < PI * spec.r_min * spec.r_min * 0.5
            {
                // last circle: exactly what is left
                r = (remaining / PI).sqrt();
            }
            let lo = r + spec.min_gap;
            if 2.0 * lo >= spec.width || 2.0 * lo >= spec.height {
                failures += 1;
                continue;
            }
            let x = lo + (spec.width - 2.0 * lo) * rng.random::<f64>();
            let y = lo + (spec.height - 2.0 * lo) * rng.random::<f64>();
            let ok = circles.iter().all(|c| {
                let need = c.r + r + spec.min_gap;
                (c.x - x).powi(2) + (c.y - y).powi(2) >= need * need
            });
            if ok {
                circles.push(Circle { x, y, r });
                area += PI * r * r;
            } else {
                failures += 1;
            }
        }
        if target - area <= PI * 0.25 * 0.25 {
            return World::new(spec.width, spec.height, circles);
        }
    }
    Err(WorldError::Other(format!(
        "could not place obstacles covering {} of the room",
        spec.coverage
    )))
}

/// A uniformly random robot position that fits in `world` with `margin` to spare and keeps
/// `2 * robot_radius + margin` from every position in `taken`.
pub fn random_free_point<R: Rng>(
    world: &World,
    taken: &[Vec2],
    margin: f64,
    rng: &mut R,
) -> Option<Vec2> {
    let (lo, hi) = world.centre_box();
    let rr = world.robot_radius();
    for _ in 0..100_000 {
        let p = Vec2::new(
            lo.x + (hi.x - lo.x) * rng.random::<f64>(),
            lo.y + (hi.y - lo.y) * rng.random::<f64>(),
        );
        let inner = world.robot_fits(p, -margin);
        let apart = taken.iter().all(|q| (p - *q).norm() >= 2.0 * rr + margin);
        if inner && apart {
            return Some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_room_has_fifteen_percent_obstacles() {
        for seed in 0..20 {
            let w = paper_room(seed);
            let exact: f64 =
                w.obstacles().iter().map(|c| PI * c.r * c.r).sum::<f64>() / (64.0 * 64.0);
            assert!((exact - 0.15).abs() < 0.005, "seed {seed}: {exact}");
            let raster = w.obstacle_coverage(8);
            assert!(
                (raster - 0.15).abs() < 0.005,
                "seed {seed}: raster {raster}"
            );
        }
    }

    #[test]
    fn gaps_exceed_robot_diameter() {
        for seed in 0..20 {
            let w = paper_room(seed);
            for (i, a) in w.obstacles().iter().enumerate() {
                assert!(a.x - a.r > 1.0 && a.y - a.r > 1.0 && a.x + a.r < 63.0 && a.y + a.r < 63.0);
                for b in &w.obstacles()[i + 1..] {
                    assert!((a.centre() - b.centre()).norm() - a.r - b.r > 1.0);
                }
            }
        }
    }

    #[test]
    fn same_seed_same_room_different_seed_different_room() {
        assert_eq!(paper_room(7), paper_room(7));
        assert_ne!(paper_room(7), paper_room(8));
    }
}
