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
    let base = World::empty(spec.width, spec.height)?;
    fill(&base, spec, seed, &[])
}

impl RoomSpec {
    fn check(&self) -> Result<(), WorldError> {
        if !(0.0..0.5).contains(&self.coverage) {
            return Err(WorldError::Other(format!(
                "coverage must be in [0, 0.5), got {}",
                self.coverage
            )));
        }
        if !(self.r_min > 0.0 && self.r_max >= self.r_min) {
            return Err(WorldError::Other("need 0 < r_min <= r_max".into()));
        }
        if self.min_gap.is_nan() || self.min_gap <= 2.0 * crate::world::ROBOT_RADIUS {
            return Err(WorldError::Other(
                "min_gap must exceed the robot's diameter".into(),
            ));
        }
        Ok(())
    }
}

/// The circles placed so far, bucketed on a grid whose squares are as wide as the largest distance two
/// circles must keep between centres, so that a candidate meets only the nine squares around it. An
/// accelerator only: it gives exactly the answer of testing every circle.
struct Placed {
    circles: Vec<Circle>,
    side: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<u32>>,
}

impl Placed {
    fn new(width: f64, height: f64, side: f64) -> Placed {
        let nx = (width / side).ceil().max(1.0) as usize;
        let ny = (height / side).ceil().max(1.0) as usize;
        Placed {
            circles: Vec::new(),
            side,
            nx,
            ny,
            buckets: vec![Vec::new(); nx * ny],
        }
    }

    fn square(&self, x: f64, y: f64) -> (usize, usize) {
        let i = ((x / self.side) as usize).min(self.nx - 1);
        let j = ((y / self.side) as usize).min(self.ny - 1);
        (i, j)
    }

    /// Whether a circle at `(x, y)` of radius `r` keeps `gap` from every placed circle.
    fn clear(&self, x: f64, y: f64, r: f64, gap: f64) -> bool {
        let (i, j) = self.square(x, y);
        for jj in j.saturating_sub(1)..=(j + 1).min(self.ny - 1) {
            for ii in i.saturating_sub(1)..=(i + 1).min(self.nx - 1) {
                for &k in &self.buckets[jj * self.nx + ii] {
                    let c = &self.circles[k as usize];
                    let need = c.r + r + gap;
                    if (c.x - x).powi(2) + (c.y - y).powi(2) < need * need {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn push(&mut self, c: Circle) {
        let (i, j) = self.square(c.x, c.y);
        self.buckets[j * self.nx + i].push(self.circles.len() as u32);
        self.circles.push(c);
    }
}

/// Whether a circle at `p` of radius `r` keeps `gap` from every solid of `base` (its circles, walls and
/// polygons; the room's walls are kept by where the centre is drawn).
fn clear_of_base(base: &World, p: Vec2, r: f64, gap: f64) -> bool {
    let reach = r + gap;
    base.near_x(p.x - reach, p.x + reach).iter().all(|c| {
        let need = c.r + reach;
        (c.centre() - p).norm2() >= need * need
    }) && (base.edges().is_empty()
        || (base.near_edges(p, reach).all(|e| {
            let need = e.half + reach;
            e.dist2(p) >= need * need
        }) && !base.inside_polygon(p)))
}

/// The discs of `base` that generated circles keep clear of, as (centre, how far a circle's edge keeps from
/// the centre): a robot at each of `starts` and at the dock, with `min_gap` to spare as from any solid, and
/// a person at each waypoint of their route (the person fits there, as the world file's check asks).
fn kept_clear(base: &World, spec: &RoomSpec, starts: &[Vec2]) -> Vec<(Vec2, f64)> {
    let robot = base.robot_radius() + spec.min_gap;
    let robots = starts
        .iter()
        .copied()
        .chain(base.dock())
        .map(|p| (p, robot));
    let waypoints = base
        .cast()
        .people
        .iter()
        .flat_map(|p| p.route.iter().map(|q| (Vec2::new(q[0], q[1]), p.radius)));
    robots.chain(waypoints).collect()
}

/// `base` with circles added from `seed`, following `spec` (the world file's `[generate]`): the paper's
/// procedure, each circle also keeping `min_gap` from the base's solids, and clear of the robots at
/// `starts` and at the dock and of the people at their waypoints (see [`kept_clear`]). With an empty base
/// this is the paper's room exactly. The base's circles come first in the result; its walls, polygons,
/// regions, scale, dock and cast are kept.
pub fn fill(
    base: &World,
    spec: &RoomSpec,
    seed: u64,
    starts: &[Vec2],
) -> Result<World, WorldError> {
    spec.check()?;
    let keep = kept_clear(base, spec, starts);
    let clear_of_kept = |p: Vec2, r: f64| {
        keep.iter().all(|&(at, reach)| {
            let need = r + reach;
            (at - p).norm2() >= need * need
        })
    };
    let (width, height) = (base.width(), base.height());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(WORLD_STREAM);
    let target = spec.coverage * width * height;
    // the paper's room allows 20,000 rejections; a bigger room as many per 64 x 64 of its area
    let allowed = 20_000usize.max((20_000.0 * width * height / 4096.0) as usize);
    // the last circle may come out a little larger than r_max (it takes what is left)
    let side = 2.0 * (spec.r_max + spec.r_min) + spec.min_gap;
    let plain = base.obstacles().is_empty() && base.edges().is_empty();
    // Restart from scratch (with fresh draws) if the room jams; in practice the first try succeeds.
    for _attempt in 0..100 {
        let mut placed = Placed::new(width, height, side);
        let mut area = 0.0;
        let mut failures = 0;
        while target - area > PI * 0.25 * 0.25 && failures < allowed {
            let remaining = target - area;
            let mut r = spec.r_min + (spec.r_max - spec.r_min) * rng.random::<f64>();
            if PI * r * r > remaining || remaining - PI * r * r < PI * spec.r_min * spec.r_min * 0.5
            {
                // last circle: exactly what is left
                r = (remaining / PI).sqrt();
            }
            let lo = r + spec.min_gap;
            if 2.0 * lo >= width || 2.0 * lo >= height {
                failures += 1;
                continue;
            }
            let x = lo + (width - 2.0 * lo) * rng.random::<f64>();
            let y = lo + (height - 2.0 * lo) * rng.random::<f64>();
            let ok = placed.clear(x, y, r, spec.min_gap)
                && (plain || clear_of_base(base, Vec2::new(x, y), r, spec.min_gap))
                && clear_of_kept(Vec2::new(x, y), r);
            if ok {
                placed.push(Circle { x, y, r });
                area += PI * r * r;
            } else {
                failures += 1;
            }
        }
        if target - area <= PI * 0.25 * 0.25 {
            let mut circles = base.obstacles().to_vec();
            let info: Vec<crate::SolidInfo> = (0..circles.len())
                .map(|k| base.circle_info(k))
                .chain(placed.circles.iter().map(|_| crate::SolidInfo::default()))
                .collect();
            circles.extend(placed.circles);
            return World::with_solids(
                width,
                height,
                circles,
                base.walls().to_vec(),
                base.polygons().to_vec(),
            )
            .and_then(|w| {
                w.with_circle_info(info)?
                    .with_regions(base.regions().to_vec())
                    .with_units(base.metres_per_unit(), base.seconds_per_time_unit())?
                    .with_dock(base.dock())
                    .map(|mut w| {
                        // the base's cast was checked against its walls; generated circles add none
                        w.set_cast(base.cast().clone());
                        w
                    })
            });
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

    /// A world file's `[generate]` draws its circles clear of the file's starts and dock (by `min_gap`, as
    /// from any solid) and of every waypoint of its people's routes (the person fits there), on every
    /// seed; in a room this crowded, circles would land on them otherwise.
    #[test]
    fn generated_circles_keep_clear_of_starts_dock_and_waypoints() {
        let src = "format = 1\nwidth = 20\nheight = 12\n\
                   [[start]]\nx = 3\ny = 3\n[[start]]\nx = 17\ny = 9\n[dock]\nx = 10\ny = 6\n\
                   [[person]]\nname = \"ann\"\nradius = 0.7\nroute = [[5, 9], [15, 3], [15, 9]]\n\
                   [generate]\ncoverage = 0.12\n";
        let file = crate::file::parse(src).expect("the file is sound");
        let gap = RoomSpec::paper().min_gap;
        let robot = file.world().unwrap().robot_radius();
        let mut kept: Vec<(Vec2, f64)> = file
            .start_points()
            .into_iter()
            .map(|p| (p, robot + gap))
            .collect();
        kept.push((Vec2::new(10.0, 6.0), robot + gap));
        kept.extend([[5.0, 9.0], [15.0, 3.0], [15.0, 9.0]].map(|q| (Vec2::new(q[0], q[1]), 0.7)));
        let mut without = 0;
        for seed in 0..40 {
            let w = file.world_for_seed(seed).expect("the room fills");
            let circles = w.obstacles();
            assert!(!circles.is_empty());
            for &(at, reach) in &kept {
                for c in circles {
                    assert!(
                        (c.centre() - at).norm() >= c.r + reach - 1e-9,
                        "seed {seed}: {c:?} on {at:?}"
                    );
                }
            }
            // the same draws without anything to keep clear do land on them
            let bare = fill(
                &World::empty(20.0, 12.0).unwrap(),
                file.generate.as_ref().unwrap(),
                seed,
                &[],
            )
            .unwrap();
            without += bare.obstacles().iter().any(|c| {
                kept.iter()
                    .any(|&(at, reach)| (c.centre() - at).norm() < c.r + reach)
            }) as usize;
        }
        assert!(
            without > 30,
            "only {without} of 40 bare rooms cover a kept place"
        );
    }
}
