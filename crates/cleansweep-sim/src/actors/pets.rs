//! Pets: a dog follows its person and now and then goes to investigate a robot; a cat wanders to places
//! in plain view and naps.

use super::people::{Course, Wayfinder};
use super::social::Goal;
use cleansweep_world::actors::{PetSpec, Species};
use cleansweep_world::{Vec2, World};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// What a pet is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Doing {
    /// A dog near its person (an index of the people).
    Follow(usize),
    /// A dog sniffing at a robot until a time.
    Investigate { robot: usize, until: u64 },
    /// Walking to a place.
    Wander { target: Vec2, best: f64, since: u32 },
    /// Lying still until a time.
    Nap { until: u64 },
}

/// Per time unit, the chance that a dog within [`CURIOUS_RANGE`] of a robot goes to investigate it.
pub const CURIOSITY: f64 = 0.02;
pub const CURIOUS_RANGE: f64 = 10.0;
/// How close (clearance, units) a dog comes to its person, and to a robot it investigates. At heel the
/// person's push on a standing dog is weak (the social force at 2 units of gap is below 4% of its
/// strength), so it stands rather than being shoved off and coming back.
pub const HEEL: f64 = 2.0;
pub const SNIFF: f64 = 0.6;

#[derive(Clone, Debug)]
pub struct Pet {
    pub spec: PetSpec,
    pub doing: Doing,
    /// A dog does not investigate again before this time.
    calm_until: u64,
    /// A dog's way to its person.
    course: Course,
}

impl Pet {
    pub fn new(spec: PetSpec, people: usize, rng: &mut ChaCha8Rng) -> Pet {
        let doing = match spec.species {
            Species::Dog if people > 0 => Doing::Follow(rng.random_range(0..people)),
            _ => Doing::Nap {
                until: rng.random_range(0..100),
            },
        };
        Pet {
            spec,
            doing,
            calm_until: 0,
            course: Course::new(),
        }
    }

    /// This time unit's goal, from where the pet is (`at`), the people's places and radii, and the
    /// robots' places; `way` finds a way round walls.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn goal(
        &mut self,
        world: &World,
        t: u64,
        at: Vec2,
        people: &[(Vec2, f64)],
        robots: &[Vec2],
        way: &mut Wayfinder,
        rng: &mut ChaCha8Rng,
    ) -> Option<Goal> {
        let rr = world.robot_radius();
        let me = self.spec.radius;
        let full = self.spec.speed;
        if self.spec.species == Species::Dog {
            // curiosity: the nearest robot in range, now and then
            let roll: f64 = rng.random();
            if t >= self.calm_until && !matches!(self.doing, Doing::Investigate { .. }) {
                let nearest = robots
                    .iter()
                    .enumerate()
                    .map(|(k, q)| (k, (*q - at).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1));
                if let Some((k, d)) = nearest {
                    if d <= CURIOUS_RANGE && roll < CURIOSITY {
                        let until = t + rng.random_range(15..=45);
                        self.doing = Doing::Investigate { robot: k, until };
                    }
                }
            }
        }
        match self.doing {
            Doing::Investigate { robot, until } => {
                if t >= until || robot >= robots.len() {
                    self.calm_until = t + 60;
                    self.doing = if people.is_empty() {
                        Doing::Nap { until: t + 5 }
                    } else {
                        Doing::Follow(rng.random_range(0..people.len()))
                    };
                    return None;
                }
                Some(Goal {
                    target: robots[robot],
                    speed: 0.5 * full,
                    stop_within: me + rr + SNIFF,
                })
            }
            Doing::Follow(k) => {
                let (there, their_radius) = people[k];
                let heel = me + their_radius + HEEL;
                let dist = (there - at).norm();
                // at heel: stand (the person's push would keep it shuffling otherwise)
                if dist <= heel + 0.75 {
                    self.course.reset();
                    return None;
                }
                // out of sight behind a wall, it finds a way round to the person
                let (heading, gave_up) = self.course.steer(world, at, there, way);
                if gave_up {
                    self.course.reset();
                }
                let speed = if dist > 5.0 { full } else { 0.6 * full };
                Some(Goal {
                    target: heading,
                    speed,
                    stop_within: if heading == there { heel } else { 0.0 },
                })
            }
            Doing::Nap { until } => {
                if t >= until {
                    self.doing = wander_from(world, t, at, me, rng);
                }
                None
            }
            Doing::Wander {
                target,
                best,
                since,
            } => {
                let dist = (target - at).norm();
                if dist <= 0.3 || since > 25 {
                    let nap: f64 = rng.random();
                    self.doing = if nap < 0.4 || self.spec.species == Species::Dog && nap < 0.6 {
                        Doing::Nap {
                            until: t + rng.random_range(40..=400),
                        }
                    } else {
                        wander_from(world, t, at, me, rng)
                    };
                    return None;
                }
                self.doing = if dist < best - 0.3 {
                    Doing::Wander {
                        target,
                        best: dist,
                        since: 0,
                    }
                } else {
                    Doing::Wander {
                        target,
                        best,
                        since: since + 1,
                    }
                };
                Some(Goal {
                    target,
                    speed: 0.4 * full,
                    stop_within: 0.0,
                })
            }
        }
    }
}

/// A place 2 to 8 units away in plain view where the pet fits, or a short nap when none is found.
fn wander_from(world: &World, t: u64, at: Vec2, radius: f64, rng: &mut ChaCha8Rng) -> Doing {
    for _ in 0..30 {
        let a: f64 = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let d: f64 = rng.random_range(2.0..8.0);
        let p = at + Vec2::new(libm::cos(a), libm::sin(a)) * d;
        if world.fits(p, radius, 0.0) && world.sweep_clear(at, p, 0.0) {
            return Doing::Wander {
                target: p,
                best: f64::INFINITY,
                since: 0,
            };
        }
    }
    Doing::Nap { until: t + 10 }
}
