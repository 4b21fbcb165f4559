//! Percepts, and the read-only view of the world that perceptual schemas sense through.

use cleansweep_world::{DirtGrid, Vec2, World};

/// What a perceptual schema reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PerceptType {
    /// Obstacles within range (find-obstacle).
    Obstacles,
    /// A place to go, or none (detect-dirt).
    Goal,
    /// A yes/no trigger (over-dirt).
    Flag,
    /// An angle in radians (detect-current-heading).
    Heading,
    /// Messages heard from teammates (hear-team).
    Team,
}

impl PerceptType {
    /// "a goal percept", "an obstacles percept".
    pub fn with_article(self) -> String {
        let n = self.name();
        let article = if n.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {n} percept")
    }

    pub fn name(self) -> &'static str {
        match self {
            PerceptType::Obstacles => "obstacles",
            PerceptType::Goal => "goal",
            PerceptType::Flag => "flag",
            PerceptType::Heading => "heading",
            PerceptType::Team => "team",
        }
    }
}

/// One sensed obstacle, relative to the robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Unit vector from the robot's centre towards the obstacle (its centre, or the wall's nearest point).
    pub dir: Vec2,
    /// Distance from the robot's centre to the obstacle's centre (to the wall line for a wall).
    pub dist: f64,
    /// The obstacle's radius grown by the robot's (`SCHEMAS.md`: `R` includes the robot's own radius);
    /// the robot radius alone for a wall.
    pub grown_radius: f64,
    pub wall: bool,
}

impl Obstacle {
    /// Surface-to-surface gap, `d - R`.
    #[inline]
    pub fn gap(&self) -> f64 {
        self.dist - self.grown_radius
    }
}

/// A percept value. Which fields mean something depends on the producing schema's [`PerceptType`];
/// one struct (not an enum) so that a cache slot keeps its obstacle buffer between ticks.
#[derive(Clone, Debug, Default)]
pub struct PerceptValue {
    pub obstacles: Vec<Obstacle>,
    /// Relative vector from the robot to the goal (detect-dirt: the approach point of the target cell).
    pub goal: Option<Vec2>,
    /// The goal's dirt cell, for records and claims.
    pub goal_cell: Option<usize>,
    pub flag: bool,
    pub heading: f64,
    /// The unit vector along `heading`.
    pub heading_dir: Vec2,
    /// Messages heard from teammates (hear-team).
    pub team: Vec<Heard>,
}

/// A teammate's message as heard by this agent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heard {
    pub sender: u32,
    /// The sender's position when it sent the message.
    pub position: Vec2,
    /// The sender's top-level state (an index into the run's state names).
    pub state: u16,
    /// Whether the sender's vacuum was on.
    pub vacuuming: bool,
    /// The dirt cell the sender claims (goal communication), if any.
    pub claim: Option<u32>,
    /// The time unit at which this agent heard it.
    pub heard_at: u64,
}

impl PerceptValue {
    /// The percept as a trigger: dirt found, over dirt, any obstacle.
    pub fn truth(&self, t: PerceptType) -> bool {
        match t {
            PerceptType::Obstacles => !self.obstacles.is_empty(),
            PerceptType::Goal => self.goal.is_some(),
            PerceptType::Flag => self.flag,
            PerceptType::Heading => true,
            PerceptType::Team => !self.team.is_empty(),
        }
    }
    /// The percept as a number: the obstacle count, the distance to the goal (infinite when none),
    /// 0/1 for a flag, radians for a heading.
    pub fn number(&self, t: PerceptType) -> f64 {
        match t {
            PerceptType::Obstacles => self.obstacles.len() as f64,
            PerceptType::Goal => self.goal.map_or(f64::INFINITY, |g| g.norm()),
            PerceptType::Flag => f64::from(u8::from(self.flag)),
            PerceptType::Heading => self.heading,
            PerceptType::Team => self.team.len() as f64,
        }
    }
}

/// What one agent can sense at one instant: a read-only view. Only the simulator changes the world.
#[derive(Clone, Copy)]
pub struct Sensors<'a> {
    pub world: &'a World,
    pub dirt: &'a DirtGrid,
    /// The agent's own position.
    pub position: Vec2,
    /// The unit vector of the agent's heading (the direction of its last non-zero motion); the angle is
    /// [`Sensors::heading`], computed only when a schema asks for it.
    pub heading_dir: Vec2,
    /// The team's positions, this agent's included at index `me` (schemas skip it); empty when alone.
    pub others: cleansweep_world::team::Teammates<'a>,
    /// This agent's id (its index in the team) and the latest message heard from each teammate.
    pub me: u32,
    pub inbox: &'a [Heard],
    /// The current time unit.
    pub t: u64,
    /// The battery's charge as a share of a full one (`None`: the run has no battery).
    pub battery: Option<f64>,
    /// The household's people, pets and present clutter (WORLDS.md "Actors"; empty in the paper's room).
    pub discs: &'a [cleansweep_world::actors::Disc],
    /// The run's known map (nav grids for the planner and for detect-dirt's search by path), shared by
    /// the team and built on first use.
    pub map: &'a crate::perceptual::known_map::KnownMap,
}

#[cfg(test)]
impl<'a> Sensors<'a> {
    /// A lone robot's view at time 0: no teammates, no messages, no battery, nobody about (what the
    /// schemas' tests start from).
    pub(crate) fn alone(
        world: &'a World,
        dirt: &'a DirtGrid,
        map: &'a crate::perceptual::known_map::KnownMap,
        position: Vec2,
        heading_dir: Vec2,
    ) -> Sensors<'a> {
        Sensors {
            world,
            dirt,
            position,
            heading_dir,
            others: cleansweep_world::team::Teammates::none(),
            me: 0,
            inbox: &[],
            t: 0,
            battery: None,
            discs: &[],
            map,
        }
    }
}

impl Sensors<'_> {
    /// The heading in radians, in `(-pi, pi]`.
    #[inline]
    pub fn heading(&self) -> f64 {
        self.heading_dir.angle()
    }
}
