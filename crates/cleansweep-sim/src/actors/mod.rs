//! The household during a run (WORLDS.md, "Actors"): people walking their routes, pets, and clutter that
//! comes and goes. The simulation keeps one [`Household`] when the world has a cast; each tick it lets
//! the clutter come and go ([`Household::come_and_go`]) before anyone senses, and moves the people and
//! pets ([`Household::move_actors`]) after the robots have moved, in sub-steps, against the robots' new
//! places. Every draw comes from two streams of the run's seed: [`ACTOR_STREAM`], [`CLUTTER_STREAM`].

pub mod clutter;
pub mod people;
pub mod pets;
pub mod safety;
pub mod social;

use crate::config::ConfigError;
use cleansweep_world::actors::{Cast, Disc, DiscKind};
use cleansweep_world::{DirtGrid, Vec2, World};
use clutter::Clutter;
use people::{Walker, Wayfinder};
use pets::Pet;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use safety::Safety;
use social::{substep, Mover};

/// The RNG streams of the people and pets, and of the clutter.
pub const ACTOR_STREAM: u64 = (1 << 32) + 1;
pub const CLUTTER_STREAM: u64 = (1 << 32) + 2;
/// A person whose every waypoint is taken at the start starts at the first free place along the legs,
/// looked for this far apart (units).
const LEG_STEP: f64 = 0.25;

/// One actor as world.json lists it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ActorInfo {
    pub name: String,
    pub kind: &'static str,
    /// Extra: a pet's species (dog, cat).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub species: Option<&'static str>,
    pub radius: f64,
    pub max_speed: f64,
}

/// One piece of clutter as world.json lists it: where, and when it appeared and was taken away.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ClutterRecord {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    pub kind: String,
    pub appear: u64,
    pub remove: Option<u64>,
}

/// The people, pets and clutter of a run.
pub struct Household {
    /// The people, then the pets, then the clutter present now: what robots sense and collide with.
    discs: Vec<Disc>,
    movers: Vec<Mover>,
    people: Vec<Walker>,
    wayfinder: Wayfinder,
    pets: Vec<Pet>,
    clutter: Clutter,
    actor_rng: ChaCha8Rng,
    clutter_rng: ChaCha8Rng,
    pub safety: Safety,
    /// The actors' places at every time unit from 0, time-major (what actors.csv holds).
    track: Vec<Vec2>,
    /// Working memory of [`Household::move_actors`], kept between ticks.
    goals: Vec<Option<social::Goal>>,
    people_at: Vec<(Vec2, f64)>,
    /// Whether each person and pet walks this time unit (has a goal it has not reached).
    walking: Vec<bool>,
    /// The sub-steps' spans, by their number less one (each costs an `exp`).
    spans: Vec<social::Span>,
}

impl Household {
    /// The household of `world` at `t = 0`, around the robots at `robots`; `None` when the world has no
    /// cast. People start at the first waypoint of their route where they fit apart from the robots and
    /// those placed before, else at the first such place along its legs, else at the free place on the
    /// floor nearest its first waypoint; pets and clutter on cleanable floor.
    pub fn new(
        world: &World,
        dirt: &mut DirtGrid,
        robots: &[Vec2],
        seed: u64,
    ) -> Result<Option<Household>, ConfigError> {
        let cast: &Cast = world.cast();
        if cast.is_empty() {
            return Ok(None);
        }
        let mut actor_rng = ChaCha8Rng::seed_from_u64(seed);
        actor_rng.set_stream(ACTOR_STREAM);
        let mut clutter_rng = ChaCha8Rng::seed_from_u64(seed);
        clutter_rng.set_stream(CLUTTER_STREAM);
        let rr = world.robot_radius();
        let mut taken: Vec<Disc> = robots
            .iter()
            .map(|&c| Disc {
                c,
                r: rr,
                kind: DiscKind::Person,
            })
            .collect();
        let apart = |taken: &[Disc], p: Vec2, r: f64| {
            taken.iter().all(|d| (d.c - p).norm() >= d.r + r + 0.1)
        };
        let (nx, ny) = dirt.size();
        let floor: Vec<usize> = (0..nx * ny)
            .filter(|&c| dirt.approach(c).is_some())
            .collect();
        let mut movers = Vec::new();
        let mut discs = Vec::new();
        let mut people = Vec::new();
        for spec in &cast.people {
            let point = |k: usize| Vec2::new(spec.route[k][0], spec.route[k][1]);
            // the first free waypoint; else the first free place along the legs, in the route's order
            // (a crowd may hold every waypoint), walking on to the leg's end
            let n = spec.route.len();
            let start = (0..n)
                .map(|k| (k, point(k)))
                .find(|&(_, w)| apart(&taken, w, spec.radius))
                .or_else(|| {
                    (0..n).find_map(|k| {
                        let (a, b) = (point(k), point((k + 1) % n));
                        let steps = ((b - a).norm() / LEG_STEP).ceil() as usize;
                        (1..steps)
                            .map(|i| a + (b - a) * (i as f64 / steps as f64))
                            .find(|&p| {
                                world.fits(p, spec.radius, 0.0) && apart(&taken, p, spec.radius)
                            })
                            .map(|p| (k, p))
                    })
                })
                .or_else(|| {
                    // the whole route taken (a robot drawn onto a short one, say): the free place on the
                    // floor nearest its first waypoint, from which the person walks to it
                    floor
                        .iter()
                        .filter_map(|&c| dirt.approach(c))
                        .filter(|&p| {
                            world.fits(p, spec.radius, 0.0) && apart(&taken, p, spec.radius)
                        })
                        .min_by(|a, b| (*a - point(0)).norm2().total_cmp(&(*b - point(0)).norm2()))
                        .map(|p| (n - 1, p))
                });
            let Some((k, at)) = start else {
                return Err(ConfigError::Actors(format!(
                    "person `{}`: no room for them on the floor at the start (the route and every free place are taken by robots and other actors)",
                    spec.name
                )));
            };
            let d = Disc {
                c: at,
                r: spec.radius,
                kind: DiscKind::Person,
            };
            taken.push(d);
            discs.push(d);
            movers.push(Mover {
                pos: at,
                vel: Vec2::ZERO,
                radius: spec.radius,
                max_speed: spec.speed,
            });
            people.push(Walker::new(spec.clone(), k));
        }
        let mut pets = Vec::new();
        for spec in &cast.pets {
            let at = (0..10_000).find_map(|_| {
                if floor.is_empty() {
                    return None;
                }
                let p = dirt.approach(floor[actor_rng.random_range(0..floor.len())])?;
                (world.fits(p, spec.radius, 0.0) && apart(&taken, p, spec.radius)).then_some(p)
            });
            let Some(at) = at else {
                return Err(ConfigError::Actors(format!(
                    "pet `{}`: no room for it on the floor",
                    spec.name
                )));
            };
            let d = Disc {
                c: at,
                r: spec.radius,
                kind: DiscKind::Pet,
            };
            taken.push(d);
            discs.push(d);
            movers.push(Mover {
                pos: at,
                vel: Vec2::ZERO,
                radius: spec.radius,
                max_speed: spec.speed,
            });
            pets.push(Pet::new(spec.clone(), people.len(), &mut actor_rng));
        }
        let mut h = Household {
            clutter: Clutter::new(&cast.clutter, world, dirt, &mut clutter_rng),
            track: movers.iter().map(|m| m.pos).collect(),
            discs,
            movers,
            wayfinder: Wayfinder::new(
                cast.people
                    .iter()
                    .map(|p| p.radius)
                    .chain(cast.pets.iter().map(|p| p.radius))
                    .fold(0.0, f64::max),
            ),
            people,
            pets,
            actor_rng,
            clutter_rng,
            safety: Safety::new(world.metres_per_unit()),
            goals: Vec::new(),
            people_at: Vec::new(),
            walking: Vec::new(),
            spans: Vec::new(),
        };
        h.come_and_go(0, world, robots, dirt);
        Ok(Some(h))
    }

    /// The discs robots sense and collide with: people, pets, present clutter.
    #[inline]
    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    /// People and pets.
    #[inline]
    pub fn actor_count(&self) -> usize {
        self.movers.len()
    }

    /// Phase "clutter comes and goes" at time `t`: pieces whose stay is over are taken away, pieces that
    /// are due appear where they fit (apart from robots and actors).
    pub fn come_and_go(&mut self, t: u64, world: &World, robots: &[Vec2], dirt: &mut DirtGrid) {
        if !self.clutter.anything_due(t) {
            return;
        }
        let rr = world.robot_radius();
        let n = self.movers.len();
        let mut movers: Vec<Disc> = self.discs[..n].to_vec();
        movers.extend(robots.iter().map(|&c| Disc {
            c,
            r: rr,
            kind: DiscKind::Person,
        }));
        if self
            .clutter
            .come_and_go(t, world, &movers, dirt, &mut self.clutter_rng)
        {
            self.discs.truncate(n);
            self.clutter.discs(&mut self.discs);
        }
    }

    /// Phase "people and pets move" at time `t`, after the robots: each decides its goal, then all move in
    /// sub-steps, one after another, with contact against the robots (at their new places), each other
    /// and the clutter.
    pub fn move_actors(&mut self, t: u64, world: &World, robots: &[Vec2]) {
        let np = self.people.len();
        let rr = world.robot_radius();
        let mut goals = std::mem::take(&mut self.goals);
        goals.clear();
        for (k, w) in self.people.iter_mut().enumerate() {
            goals.push(w.goal(
                world,
                self.movers[k].pos,
                &mut self.wayfinder,
                &mut self.actor_rng,
            ));
        }
        let mut people = std::mem::take(&mut self.people_at);
        people.clear();
        people.extend(self.movers[..np].iter().map(|m| (m.pos, m.radius)));
        for (k, p) in self.pets.iter_mut().enumerate() {
            let at = self.movers[np + k].pos;
            goals.push(p.goal(
                world,
                t,
                at,
                &people,
                robots,
                &mut self.wayfinder,
                &mut self.actor_rng,
            ));
        }
        self.people_at = people;
        let mut walking = std::mem::take(&mut self.walking);
        walking.clear();
        walking.extend(
            goals
                .iter()
                .zip(&self.movers)
                .map(|(g, m)| g.is_some_and(|g| !g.arrived(m.pos))),
        );
        for (k, goal) in goals.iter().enumerate() {
            let m = &mut self.movers[k];
            // standing still (or arrived) and unpushed: nothing to integrate
            if !walking[k]
                && m.vel.norm2() < 0.0025
                && !crowded(robots, m, rr)
                && !walked_into(&self.discs, &walking, k, m)
            {
                m.vel = Vec2::ZERO;
                continue;
            }
            let n = social::substeps(m, *goal);
            if self.spans.len() < n {
                self.spans
                    .extend((self.spans.len() + 1..=n).map(social::Span::of));
            }
            let span = self.spans[n - 1];
            for _ in 0..n {
                substep(world, robots, &self.discs, k, m, *goal, span);
            }
            self.discs[k].c = m.pos;
        }
        self.goals = goals;
        self.walking = walking;
        self.track.extend(self.movers.iter().map(|m| m.pos));
    }

    /// The safety tally of time `t` (from 1): every robot's clearance to every actor.
    pub fn measure(&mut self, robots: &[Vec2], world: &World) {
        let rr = world.robot_radius();
        let n = self.movers.len();
        for &q in robots {
            self.safety
                .robot(self.discs[..n].iter().map(|d| (d.c - q).norm() - d.r - rr));
        }
    }

    /// The actors as world.json lists them.
    pub fn actor_info(&self) -> Vec<ActorInfo> {
        let people = self.people.iter().map(|w| ActorInfo {
            name: w.spec.name.clone(),
            kind: "person",
            species: None,
            radius: w.spec.radius,
            max_speed: w.spec.speed,
        });
        let pets = self.pets.iter().map(|p| ActorInfo {
            name: p.spec.name.clone(),
            kind: "pet",
            species: Some(p.spec.species.name()),
            radius: p.spec.radius,
            max_speed: p.spec.speed,
        });
        people.chain(pets).collect()
    }

    /// The pieces of clutter that appeared, as world.json lists them.
    pub fn clutter_records(&self) -> Vec<ClutterRecord> {
        self.clutter
            .pieces
            .iter()
            .filter_map(|p| {
                let at = p.at?;
                Some(ClutterRecord {
                    x: at.x,
                    y: at.y,
                    r: p.r,
                    kind: p.kind.clone(),
                    appear: p.appeared?,
                    remove: p.removed,
                })
            })
            .collect()
    }

    /// Cleanable cells under the clutter present now.
    pub fn cells_under_clutter(&self) -> usize {
        self.clutter.cells_under_present()
    }

    /// Whether the world has clutter at all.
    pub fn has_clutter(&self) -> bool {
        !self.clutter.pieces.is_empty()
    }

    /// The actors' places, time-major from `t = 0`.
    pub fn into_track(self) -> Vec<Vec2> {
        self.track
    }
}

/// Whether a robot comes near enough to push a standing mover (people and pets standing side by side
/// stay as they are; one who walks steps round the others, or, see [`walked_into`], pushes them aside).
fn crowded(robots: &[Vec2], m: &Mover, rr: f64) -> bool {
    robots.iter().any(|&q| within_push(m, q, rr))
}

/// Whether a disc of radius `r` at `c` is near enough to push a standing mover `m` off where it stands:
/// within two of the force's ranges of its surface.
fn within_push(m: &Mover, c: Vec2, r: f64) -> bool {
    let reach = m.radius + r + 2.0 * social::B_OTHERS;
    (c - m.pos).norm2() < reach * reach
}

/// Whether another person or pet that walks this time unit (`walking`, by index of `discs`) comes as
/// near to a standing mover `me` (its body `m`) as a robot that pushes it: then the standing one is
/// pushed too and gives way. Without it a person paused in a narrow door blocks it for the whole pause,
/// and a dog at heel on its person's next waypoint in a hallway too narrow to step round stands in the
/// way for good: the person pressing on, giving the waypoint up and coming back to it, for the rest of
/// the run (the dog at heel never moves while its person stays near).
fn walked_into(discs: &[Disc], walking: &[bool], me: usize, m: &Mover) -> bool {
    discs
        .iter()
        .zip(walking)
        .enumerate()
        .any(|(k, (d, &w))| w && k != me && within_push(m, d.c, d.r))
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::file;
    use pets::Doing;

    /// A hallway under a wall with a door (x 5 to 6.6) too narrow for two: `flat`'s first door.
    const HALLWAY: &str = r#"
format = 1
width = 30
height = 10
[[wall]]
points = [[0, 5], [5, 5]]
[[wall]]
points = [[6.6, 5], [30, 5]]
[[person]]
name = "ann"
radius = 0.6
route = [[3, 2.5], [5.8, 3.2], [5.8, 7], [5.8, 3.2]]
pause = [0, 0]
[[pet]]
name = "rex"
kind = "dog"
"#;

    #[test]
    fn a_dog_at_heel_in_the_way_is_pushed_aside_and_its_person_walks_on() {
        let world = file::parse(HALLWAY).unwrap().world().unwrap();
        // (the robot beyond the dog's curiosity)
        let robots = [Vec2::new(28.0, 1.0)];
        let mut dirt = DirtGrid::new(&Cleanable::compute(&world, &robots));
        let mut h = Household::new(&world, &mut dirt, &robots, 0)
            .unwrap()
            .unwrap();
        // the dog at heel, standing on the person's next waypoint before the door (where a run of
        // `flat_busy` found it): the person can neither reach the waypoint nor pass it to the door
        let at = Vec2::new(5.99, 3.24);
        h.movers[1].pos = at;
        h.movers[1].vel = Vec2::ZERO;
        h.discs[1].c = at;
        h.pets[0].doing = Doing::Follow(0);
        let through = (1..=400).find(|&t| {
            h.move_actors(t, &world, &robots);
            h.movers[0].pos.y > 6.0
        });
        assert!(
            through.is_some(),
            "the person is held up at {:?}, the dog at {:?}",
            h.movers[0].pos,
            h.movers[1].pos
        );
    }

    /// The world of `src` and its household around `robots` at `t = 0`.
    fn household_of(src: &str, robots: &[Vec2]) -> (World, Result<Option<Household>, ConfigError>) {
        let world = file::parse(src).unwrap().world().unwrap();
        let mut dirt = DirtGrid::new(&Cleanable::compute(&world, robots));
        let h = Household::new(&world, &mut dirt, robots, 0);
        (world, h)
    }

    /// Robots on a short route's two waypoints and the leg between them: the person starts at the free
    /// place on the floor nearest its first waypoint (it used to refuse the run), clear of the robots, and
    /// walks to it; a room with no free place at all is refused.
    #[test]
    fn a_person_whose_whole_route_is_taken_starts_nearby_heading_for_it() {
        // a short route, both waypoints and the leg between them under two robots
        let src = r#"
format = 1
width = 20
height = 6
[[person]]
name = "ann"
radius = 0.5
route = [[9, 3], [10, 3]]
pause = [0, 0]
"#;
        let robots = [Vec2::new(9.0, 3.0), Vec2::new(10.0, 3.0)];
        let (world, h) = household_of(src, &robots);
        let h = h.expect("the person finds a place").unwrap();
        let at = h.movers[0].pos;
        for r in robots {
            assert!(
                (at - r).norm() >= world.robot_radius() + 0.5 + 0.1,
                "{at:?}"
            );
        }
        assert!(
            (at - Vec2::new(9.0, 3.0)).norm() < 2.5,
            "near the route: {at:?}"
        );
        assert_eq!(h.people[0].leg, 0, "walking to its first waypoint");
        // and a room with no free place at all is refused
        let full = r#"
format = 1
width = 2
height = 2
[[person]]
name = "ann"
radius = 0.5
route = [[1, 1], [1.1, 1]]
"#;
        let (_, h) = household_of(full, &[Vec2::new(1.0, 1.0)]);
        let err = h.err().expect("no room");
        assert!(err.to_string().contains("no room for them"), "{err}");
    }

    /// Robots on both of a person's waypoints: the person starts at the first free place along the first
    /// leg (it used to refuse the run), clear of the robots, and walks on toward the leg's end.
    #[test]
    fn a_person_whose_waypoints_are_taken_starts_along_the_route() {
        let src = r#"
format = 1
width = 20
height = 6
[[person]]
name = "ann"
radius = 0.5
route = [[3, 3], [15, 3]]
pause = [0, 0]
"#;
        let robots = [Vec2::new(3.0, 3.0), Vec2::new(15.0, 3.0)];
        let (world, h) = household_of(src, &robots);
        let mut h = h.expect("the person finds a place").unwrap();
        let at = h.movers[0].pos;
        assert!(
            at.y == 3.0 && at.x > 3.0 && at.x < 15.0,
            "on the first leg: {at:?}"
        );
        // the first place along the leg clear of the robot (0.5 + 0.5 + 0.1 from it), a quarter unit apart
        assert_eq!(at.x, 3.0 + 12.0 * 5.0 / 48.0);
        for r in robots {
            assert!((at - r).norm() >= world.robot_radius() + 0.5 + 0.1);
        }
        let start = at.x;
        for t in 1..=5 {
            h.move_actors(t, &world, &robots);
        }
        assert!(
            h.movers[0].pos.x > start + 1.0,
            "walking on to (15, 3): {:?}",
            h.movers[0].pos
        );
    }
}
