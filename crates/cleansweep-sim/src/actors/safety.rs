//! How close the robots came to people and pets (WORLDS.md, `summary.json`'s `actors`).

use serde::Serialize;

/// Clearance at or below which a robot and an actor are in contact (units).
pub const CONTACT: f64 = 0.01;
/// Hall's proxemic zones, in metres of clearance: intimate and personal space.
pub const INTIMATE_M: f64 = 0.45;
pub const PERSONAL_M: f64 = 1.2;

/// `actors` in summary.json: `contacts` counts (time unit, robot, actor) triples in contact; the times
/// count agent-time units with some person or pet within the zone. Measured at every time unit from 1.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ActorSafety {
    pub contacts: u64,
    /// The least clearance seen (centre distance minus both radii), or null in a run of no time units.
    pub min_clearance: Option<f64>,
    pub time_intimate: u64,
    pub time_personal: u64,
}

/// The running tally.
#[derive(Clone, Debug)]
pub struct Safety {
    pub figures: ActorSafety,
    intimate: f64,
    personal: f64,
}

impl Safety {
    /// With the zones converted to units at `metres_per_unit`.
    pub fn new(metres_per_unit: f64) -> Safety {
        Safety {
            figures: ActorSafety {
                contacts: 0,
                min_clearance: None,
                time_intimate: 0,
                time_personal: 0,
            },
            intimate: INTIMATE_M / metres_per_unit,
            personal: PERSONAL_M / metres_per_unit,
        }
    }

    /// One robot at one time unit: the clearances to every actor.
    pub fn robot(&mut self, clearances: impl Iterator<Item = f64>) {
        let mut least = f64::INFINITY;
        for c in clearances {
            least = least.min(c);
            self.figures.contacts += u64::from(c <= CONTACT);
        }
        if least.is_finite() {
            let m = self.figures.min_clearance.get_or_insert(least);
            *m = m.min(least);
        }
        self.figures.time_intimate += u64::from(least <= self.intimate);
        self.figures.time_personal += u64::from(least <= self.personal);
    }
}
