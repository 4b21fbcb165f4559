//! People: each walks their route, waypoint by waypoint and round again, standing a drawn while at each;
//! the social force steps them round robots, pets and each other.

use super::social::Goal;
use cleansweep_world::actors::PersonSpec;
use cleansweep_world::Vec2;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Within this of a waypoint (units, centre to point), a person has arrived.
pub const ARRIVED: f64 = 0.3;
/// A person who has come no closer to the waypoint by half a unit for this many time units gives it up
/// and walks to the next (blocked by a robot that stays, or by furniture on the leg).
pub const GIVE_UP: u32 = 40;

/// A person's progress along the route.
#[derive(Clone, Debug)]
pub struct Walker {
    pub spec: PersonSpec,
    /// The waypoint walked to.
    pub leg: usize,
    /// Time units left to stand.
    pub pause_left: f64,
    best: f64,
    since_best: u32,
}

impl Walker {
    /// At the start: standing at `start_leg`, about to walk to the next waypoint.
    pub fn new(spec: PersonSpec, start_leg: usize) -> Walker {
        let n = spec.route.len();
        Walker {
            spec,
            leg: (start_leg + 1) % n,
            pause_left: 0.0,
            best: f64::INFINITY,
            since_best: 0,
        }
    }

    fn waypoint(&self) -> Vec2 {
        let w = self.spec.route[self.leg];
        Vec2::new(w[0], w[1])
    }

    fn next_leg(&mut self) {
        self.leg = (self.leg + 1) % self.spec.route.len();
        self.best = f64::INFINITY;
        self.since_best = 0;
    }

    /// This time unit's goal from `at` (none while standing); pauses are drawn on arrival.
    pub fn goal(&mut self, at: Vec2, rng: &mut ChaCha8Rng) -> Option<Goal> {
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
        if dist < self.best - 0.5 {
            self.best = dist;
            self.since_best = 0;
        } else {
            self.since_best += 1;
            if self.since_best > GIVE_UP {
                self.next_leg();
            }
        }
        Some(Goal {
            target: self.waypoint(),
            speed: self.spec.speed,
            stop_within: 0.0,
        })
    }
}
