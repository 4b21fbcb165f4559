//! People: each walks their route, waypoint by waypoint and round again, standing a drawn while at each;
//! the social force steps them round robots, pets and each other. A person whose waypoint is out of
//! plain view (pushed through a door, say) and who makes no progress finds a way round ([`Wayfinder`]).

use super::social::Goal;
use cleansweep_behavior::perceptual::known_map::{NavGrid, Scratch};
use cleansweep_world::actors::PersonSpec;
use cleansweep_world::{Vec2, World};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Within this of a waypoint (units, centre to point), a person has arrived.
pub const ARRIVED: f64 = 0.3;
/// A person who has come no closer to the waypoint by half a unit for this many time units gives it up
/// and walks to the next (blocked by a robot that stays, or by furniture on the leg).
pub const GIVE_UP: u32 = 40;
/// A person who has made no progress for this many time units and cannot see the waypoint looks for a
/// way round.
pub const STALLED: u32 = 5;
/// Within this of a point of the way round, the person heads for the next.
const PASSED: f64 = 0.5;

/// How people find their way round what blocks the straight line to a waypoint: shortest paths on a
/// grid of where the widest person fits (the walls and furniture, not clutter), built the first time
/// someone needs one.
pub struct Wayfinder {
    radius: f64,
    grid: Option<NavGrid>,
    scratch: Scratch,
}

impl Wayfinder {
    pub fn new(radius: f64) -> Wayfinder {
        Wayfinder {
            radius,
            grid: None,
            scratch: Scratch::default(),
        }
    }

    /// The points of a way from `from` to `to` (ending at `to`), last point first; empty when the grid
    /// has none.
    fn way(&mut self, world: &World, from: Vec2, to: Vec2) -> Vec<Vec2> {
        let r = self.radius;
        let grid = self
            .grid
            .get_or_insert_with(|| NavGrid::build_for(world, GRID_SPACING, r));
        let (Some(a), Some(b)) = (grid.nearest_free(from), grid.nearest_free(to)) else {
            return Vec::new();
        };
        let Some(path) = grid.astar(&mut self.scratch, a, b) else {
            return Vec::new();
        };
        let mut way: Vec<Vec2> = path.into_iter().skip(1).collect();
        way.pop();
        way.push(to);
        way.reverse();
        way
    }
}

/// The spacing of the people's grid (units).
const GRID_SPACING: f64 = 0.5;

/// Whether a body the size of a robot goes straight from `a` to `b` (the short lists answer it).
fn in_view(world: &World, a: Vec2, b: Vec2) -> bool {
    world.sweep_clear(a, b, 0.0)
}

/// Progress toward a place: how close the body has come, since when, and the way round when the
/// straight line is blocked. People keep one per leg of their route; a dog one for its person.
#[derive(Clone, Debug, Default)]
pub struct Course {
    best: f64,
    since_best: u32,
    /// The way round (last point next).
    detour: Vec<Vec2>,
    /// The place the way round leads to.
    toward: Vec2,
    /// Whether a look for a way round found none (it is not repeated until [`Course::reset`]).
    looked: bool,
    /// Time units steered.
    clock: u32,
}

impl Course {
    pub fn new() -> Course {
        Course {
            best: f64::INFINITY,
            ..Course::default()
        }
    }

    /// Start afresh (a new place to go to).
    pub fn reset(&mut self) {
        *self = Course::new();
    }

    /// Where a body at `at` heads this time unit on its way to `target`, and whether it has made no
    /// progress for [`GIVE_UP`] time units. After [`STALLED`] time units without progress and with the
    /// target out of plain view, it looks for a way round; a point of the way is passed when the body is
    /// near it or sees the one after it. A target that moves far (a dog's person) drops the way.
    pub fn steer(
        &mut self,
        world: &World,
        at: Vec2,
        target: Vec2,
        way: &mut Wayfinder,
    ) -> (Vec2, bool) {
        self.clock = self.clock.wrapping_add(1);
        if !self.detour.is_empty() && (self.toward - target).norm() > 2.0 {
            self.detour.clear();
        }
        let heading = self.heading(world, at, target);
        let left = (heading - at).norm();
        if left < self.best - 0.5 {
            self.best = left;
            self.since_best = 0;
            return (heading, false);
        }
        self.since_best += 1;
        if self.since_best > GIVE_UP {
            return (heading, true);
        }
        // a stalled body looks again every STALLED time units (the sight test is the costly part)
        if self.since_best.is_multiple_of(STALLED)
            && !self.looked
            && self.detour.is_empty()
            && !in_view(world, at, target)
        {
            self.detour = way.way(world, at, target);
            self.toward = target;
            // a failed look is not repeated; after a found way, a new stall looks again
            self.looked = self.detour.is_empty();
            self.best = f64::INFINITY;
            self.since_best = 0;
            return (self.heading(world, at, target), false);
        }
        (heading, false)
    }

    fn heading(&mut self, world: &World, at: Vec2, target: Vec2) -> Vec2 {
        while let Some(&next) = self.detour.last() {
            let after = self.detour.len().checked_sub(2).map(|k| self.detour[k]);
            // the one after in sight: a corner cut (looked at every other time unit)
            let passed = (next - at).norm() <= PASSED
                || self.clock % 2 == 1 && after.is_some_and(|q| in_view(world, at, q));
            if !passed {
                break;
            }
            self.detour.pop();
            self.best = f64::INFINITY;
            self.since_best = 0;
        }
        self.detour.last().copied().unwrap_or(target)
    }
}

/// A person's progress along the route.
#[derive(Clone, Debug)]
pub struct Walker {
    pub spec: PersonSpec,
    /// The waypoint walked to.
    pub leg: usize,
    /// Time units left to stand.
    pub pause_left: f64,
    course: Course,
}

impl Walker {
    /// At the start: standing at `start_leg`, about to walk to the next waypoint.
    pub fn new(spec: PersonSpec, start_leg: usize) -> Walker {
        let n = spec.route.len();
        Walker {
            spec,
            leg: (start_leg + 1) % n,
            pause_left: 0.0,
            course: Course::new(),
        }
    }

    fn waypoint(&self) -> Vec2 {
        let w = self.spec.route[self.leg];
        Vec2::new(w[0], w[1])
    }

    fn next_leg(&mut self) {
        self.leg = (self.leg + 1) % self.spec.route.len();
        self.course.reset();
    }

    /// This time unit's goal from `at` (none while standing); pauses are drawn on arrival. A person who
    /// makes no progress for [`GIVE_UP`] time units gives the waypoint up and walks to the next.
    #[inline]
    pub fn goal(
        &mut self,
        world: &World,
        at: Vec2,
        way: &mut Wayfinder,
        rng: &mut ChaCha8Rng,
    ) -> Option<Goal> {
        if self.pause_left > 0.0 {
            self.pause_left -= 1.0;
            return None;
        }
        let dist = (self.waypoint() - at).norm();
        if dist <= ARRIVED {
            let [lo, hi] = self.spec.pause;
            self.pause_left = if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            };
            self.next_leg();
            return None;
        }
        let (heading, gave_up) = self.course.steer(world, at, self.waypoint(), way);
        if gave_up {
            self.next_leg();
        }
        Some(Goal {
            target: heading,
            speed: self.spec.speed,
            stop_within: 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::motion::{advance_body, Body};
    use cleansweep_world::shape::Wall;
    use cleansweep_world::team::Teammates;

    /// Two rooms split by a wall from y = 0 to 14, with a door at its top (y 14 to 16).
    fn two_rooms() -> World {
        World::with_solids(
            20.0,
            16.0,
            Vec::new(),
            vec![Wall {
                points: vec![[10.0, 0.0], [10.0, 14.0]],
                thickness: 0.3,
            }],
            Vec::new(),
        )
        .unwrap()
    }

    /// A body that heads where its course says, at `speed` per time unit, with contact.
    fn walk(world: &World, from: Vec2, to: Vec2, speed: f64, ticks: usize) -> (Vec2, usize) {
        let mut way = Wayfinder::new(0.6);
        let mut course = Course::new();
        let mut at = from;
        let body = Body {
            radius: 0.6,
            robot: usize::MAX,
            disc: usize::MAX,
        };
        for t in 0..ticks {
            if (at - to).norm() <= ARRIVED {
                return (at, t);
            }
            let (heading, gave_up) = course.steer(world, at, to, &mut way);
            assert!(!gave_up, "gave up at {at:?} after {t} time units");
            let d = heading - at;
            let step = d * (speed.min(d.norm()) / d.norm().max(1e-12));
            // two sub-steps, as people move
            for _ in 0..2 {
                at = advance_body(world, Teammates::none(), &[], body, at, step * 0.5).end;
            }
        }
        (at, ticks)
    }

    #[test]
    fn a_person_behind_a_wall_finds_the_way_round_through_the_door() {
        let w = two_rooms();
        // straight at the wall, the target in the other room: only the door at the top leads there
        let (at, t) = walk(&w, Vec2::new(5.0, 3.0), Vec2::new(15.0, 3.0), 3.8, 200);
        assert!(
            (at - Vec2::new(15.0, 3.0)).norm() <= ARRIVED,
            "stuck at {at:?}"
        );
        // the way is about 5 + 11 + 2 + 11 + 5 units: a few dozen time units, not the give-up's
        assert!(t < 40, "took {t} time units");
    }

    #[test]
    fn a_person_in_plain_view_of_the_target_walks_straight_there() {
        let w = two_rooms();
        let (at, t) = walk(&w, Vec2::new(2.0, 2.0), Vec2::new(8.0, 12.0), 3.8, 50);
        assert!((at - Vec2::new(8.0, 12.0)).norm() <= ARRIVED);
        // 11.7 units at 3.8: four time units
        assert!(t <= 4, "took {t} time units");
    }
}
