//! The household's cast (WORLDS.md, "Actors"): people who walk their routes, pets, and the clutter (toys,
//! shoes) that appears during a run. This module holds what a world file says of them and the discs they
//! are while a run goes; how they move is the simulation's (`cleansweep_sim::actors`).

use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A person: walks `route` in order and again from the first waypoint, standing a time drawn from
/// `pause` at each.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PersonSpec {
    pub name: String,
    pub radius: f64,
    /// Most units per time unit.
    pub speed: f64,
    pub route: Vec<[f64; 2]>,
    /// Time units to stand at each waypoint, drawn uniformly from `[pause[0], pause[1]]`.
    pub pause: [f64; 2],
}

/// What kind of pet: a dog follows people and investigates the robot; a cat wanders and naps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Species {
    Dog,
    Cat,
}

impl Species {
    pub fn name(self) -> &'static str {
        match self {
            Species::Dog => "dog",
            Species::Cat => "cat",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PetSpec {
    pub name: String,
    pub species: Species,
    pub radius: f64,
    pub speed: f64,
}

/// `count` pieces of clutter of one kind: each appears at a time drawn from `appear`, where it fits (in
/// `region` when given), and is taken away after a time drawn from `stay` (never, without one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClutterSpec {
    pub kind: String,
    pub count: u32,
    pub radius: f64,
    pub appear: [f64; 2],
    pub stay: Option<[f64; 2]>,
    pub region: Option<String>,
}

/// Everything of a world that moves or comes and goes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cast {
    #[serde(default)]
    pub people: Vec<PersonSpec>,
    #[serde(default)]
    pub pets: Vec<PetSpec>,
    #[serde(default)]
    pub clutter: Vec<ClutterSpec>,
}

/// The defaults of WORLDS.md: a person 0.75 units across the middle (about 0.25 m) walking at most 3.8
/// units per time unit (about 1.3 m/s); a dog of radius 0.5 at 3.0, a cat of radius 0.35 at 2.0.
pub const PERSON_RADIUS: f64 = 0.75;
pub const PERSON_SPEED: f64 = 3.8;
pub const DOG_RADIUS: f64 = 0.5;
pub const DOG_SPEED: f64 = 3.0;
pub const CAT_RADIUS: f64 = 0.35;
pub const CAT_SPEED: f64 = 2.0;

impl Cast {
    pub fn is_empty(&self) -> bool {
        self.people.is_empty() && self.pets.is_empty() && self.clutter.is_empty()
    }

    /// People and pets (the actors of `actors.csv`), people first.
    pub fn actor_count(&self) -> usize {
        self.people.len() + self.pets.len()
    }
}

/// What a disc of the household is: a person, a pet, or a piece of clutter (a solid while present).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiscKind {
    Person,
    Pet,
    Clutter,
}

/// A disc that moves or comes and goes during a run: what motion collides with and what find-obstacle
/// and find-people sense, besides the world's own solids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    pub c: Vec2,
    pub r: f64,
    pub kind: DiscKind,
}

impl Disc {
    /// A person or a pet (not clutter).
    #[inline]
    pub fn is_actor(&self) -> bool {
        self.kind != DiscKind::Clutter
    }
}
