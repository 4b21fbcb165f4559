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

/// A percept value: what one perceptual schema last sensed, in the form of its [`PerceptType`]. A
/// schema's slot keeps its one form from cycle to cycle (so an obstacle list keeps its buffer), and only
/// that form's memory: a mind has a slot per perceptual schema, and a swarm has thousands of minds.
#[derive(Clone, Debug, Default)]
pub enum PerceptValue {
    /// Not sensed yet: every reading is empty (no obstacles, no goal, false, heading 0).
    #[default]
    Unsensed,
    /// The obstacles sensed this cycle, in a list the thread lends for the cycle
    /// ([`PerceptValue::obstacles_mut`], [`PerceptValue::give_back`]).
    Obstacles(Vec<Obstacle>),
    /// How many obstacles were sensed, once the cycle is over and its list has gone back.
    ObstaclesSeen(usize),
    Goal(GoalPercept),
    Flag(bool),
    Heading {
        /// Radians.
        angle: f64,
        /// The unit vector along it.
        dir: Vec2,
    },
    /// Messages heard from teammates (hear-team).
    Team(Vec<Heard>),
}

/// The obstacle lists a thread keeps to lend (a mind's cycle borrows one per obstacle percept).
pub const SPARE_LISTS: usize = 4;

thread_local! {
    /// Each thread's spare obstacle lists, lent to the obstacle percepts of the minds it runs for a cycle.
    static OBSTACLE_LISTS: std::cell::RefCell<Vec<Vec<Obstacle>>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// A goal percept: where to go, relative to the robot, and the dirt cell it stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GoalPercept {
    /// Relative vector from the robot to the goal (detect-dirt: the approach point of the target cell).
    pub goal: Option<Vec2>,
    /// The goal's dirt cell, for records and claims.
    /// (A `u32`: a world's cells fit, and the percept is 32 bytes instead of 40.)
    pub goal_cell: Option<u32>,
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
    /// A goal percept.
    pub fn goal_at(goal: Option<Vec2>, goal_cell: Option<usize>) -> PerceptValue {
        PerceptValue::Goal(GoalPercept {
            goal,
            goal_cell: goal_cell.map(|c| c as u32),
        })
    }

    /// The obstacles sensed (none for another form).
    #[inline]
    pub fn obstacles(&self) -> &[Obstacle] {
        match self {
            PerceptValue::Obstacles(o) => o,
            _ => &[],
        }
    }

    /// The obstacle list to fill: one the thread lends until [`PerceptValue::give_back`] (emptied), or
    /// the one already lent this cycle.
    #[inline]
    pub fn obstacles_mut(&mut self) -> &mut Vec<Obstacle> {
        if !matches!(self, PerceptValue::Obstacles(_)) {
            let lent = OBSTACLE_LISTS.with(|l| l.borrow_mut().pop());
            *self = PerceptValue::Obstacles(lent.unwrap_or_default());
        }
        match self {
            PerceptValue::Obstacles(o) => o,
            _ => unreachable!("an obstacle list just above"),
        }
    }

    /// At the end of a cycle: an obstacle list goes back to the thread (emptied; it keeps a few,
    /// [`SPARE_LISTS`], and lends them to the next cycles), and the percept keeps the count. So a swarm's
    /// minds keep no lists between cycles (a list of four obstacles was 160 bytes a robot), and the lists,
    /// long in a crowd, are the threads'. Before, every robot kept the longest list it had ever needed, and
    /// thousands of lists growing one after another, each at its own time, fragmented the heap: the
    /// resident memory of 10,000 robots grew by about 750 bytes a robot over 1,000 time units.
    #[inline]
    pub fn give_back(&mut self) {
        let PerceptValue::Obstacles(list) = self else {
            return;
        };
        let seen = list.len();
        let mut list = std::mem::take(list);
        list.clear();
        OBSTACLE_LISTS.with(|l| {
            let mut spare = l.borrow_mut();
            if spare.len() < SPARE_LISTS {
                spare.push(list);
            }
        });
        *self = PerceptValue::ObstaclesSeen(seen);
    }

    /// How many obstacles were sensed (0 for another form).
    #[inline]
    pub fn obstacle_count(&self) -> usize {
        match self {
            PerceptValue::Obstacles(o) => o.len(),
            PerceptValue::ObstaclesSeen(n) => *n,
            _ => 0,
        }
    }

    /// The goal, relative to the robot (none for another form).
    #[inline]
    pub fn goal(&self) -> Option<Vec2> {
        match self {
            PerceptValue::Goal(g) => g.goal,
            _ => None,
        }
    }

    /// The goal's dirt cell (none for another form).
    #[inline]
    pub fn goal_cell(&self) -> Option<usize> {
        match self {
            PerceptValue::Goal(g) => g.goal_cell.map(|c| c as usize),
            _ => None,
        }
    }

    /// The goal percept to set (made empty the first time).
    #[inline]
    pub fn goal_mut(&mut self) -> &mut GoalPercept {
        if !matches!(self, PerceptValue::Goal(_)) {
            *self = PerceptValue::Goal(GoalPercept::default());
        }
        match self {
            PerceptValue::Goal(g) => g,
            _ => unreachable!("made a goal just above"),
        }
    }

    /// The flag (false for another form).
    #[inline]
    pub fn flag(&self) -> bool {
        matches!(self, PerceptValue::Flag(true))
    }

    #[inline]
    pub fn set_flag(&mut self, on: bool) {
        *self = PerceptValue::Flag(on);
    }

    /// The heading in radians (0 for another form).
    #[inline]
    pub fn heading(&self) -> f64 {
        match self {
            PerceptValue::Heading { angle, .. } => *angle,
            _ => 0.0,
        }
    }

    /// The unit vector along the heading (zero for another form).
    #[inline]
    pub fn heading_dir(&self) -> Vec2 {
        match self {
            PerceptValue::Heading { dir, .. } => *dir,
            _ => Vec2::ZERO,
        }
    }

    #[inline]
    pub fn set_heading(&mut self, angle: f64, dir: Vec2) {
        *self = PerceptValue::Heading { angle, dir };
    }

    /// The messages heard (none for another form).
    #[inline]
    pub fn team(&self) -> &[Heard] {
        match self {
            PerceptValue::Team(t) => t,
            _ => &[],
        }
    }

    /// The list of messages heard to fill, kept from the last cycle (made the first time).
    #[inline]
    pub fn team_mut(&mut self) -> &mut Vec<Heard> {
        if !matches!(self, PerceptValue::Team(_)) {
            *self = PerceptValue::Team(Vec::new());
        }
        match self {
            PerceptValue::Team(t) => t,
            _ => unreachable!("made a list just above"),
        }
    }

    /// The percept as a trigger: dirt found, over dirt, any obstacle.
    pub fn truth(&self, t: PerceptType) -> bool {
        match t {
            PerceptType::Obstacles => self.obstacle_count() > 0,
            PerceptType::Goal => self.goal().is_some(),
            PerceptType::Flag => self.flag(),
            PerceptType::Heading => true,
            PerceptType::Team => !self.team().is_empty(),
        }
    }
    /// The percept as a number: the obstacle count, the distance to the goal (infinite when none),
    /// 0/1 for a flag, radians for a heading.
    pub fn number(&self, t: PerceptType) -> f64 {
        match t {
            PerceptType::Obstacles => self.obstacle_count() as f64,
            PerceptType::Goal => self.goal().map_or(f64::INFINITY, |g| g.norm()),
            PerceptType::Flag => f64::from(u8::from(self.flag())),
            PerceptType::Heading => self.heading(),
            PerceptType::Team => self.team().len() as f64,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A percept is 32 bytes (a mind has one per perceptual schema, a swarm thousands of minds).
    #[test]
    fn a_percept_is_32_bytes() {
        assert_eq!(std::mem::size_of::<PerceptValue>(), 32);
    }

    /// An obstacle list goes back to the thread at the end of the cycle (the count stays), and the next
    /// cycle borrows it, emptied, with the room it grew to: between cycles a percept keeps no list.
    #[test]
    fn an_obstacle_list_is_the_threads_between_cycles() {
        let o = Obstacle {
            dir: Vec2::new(1.0, 0.0),
            dist: 2.0,
            grown_radius: 0.5,
            wall: false,
        };
        let mut p = PerceptValue::default();
        p.obstacles_mut().extend([o; 6]);
        let grown = p.obstacles_mut().capacity();
        p.give_back();
        assert!(matches!(p, PerceptValue::ObstaclesSeen(6)), "{p:?}");
        assert_eq!(p.number(PerceptType::Obstacles), 6.0);
        assert!(p.truth(PerceptType::Obstacles) && p.obstacles().is_empty());
        let lent = p.obstacles_mut();
        assert!(
            lent.is_empty() && lent.capacity() == grown,
            "the list given back"
        );
        lent.push(o);
        assert_eq!(p.obstacles(), &[o]);
        // the same list again, lent within the cycle: no second borrowing
        assert_eq!(p.obstacles_mut().len(), 1);
        p.give_back();
        assert!(matches!(p, PerceptValue::ObstaclesSeen(1)), "{p:?}");
        // a cycle that senses nothing gives its empty list back too
        p.obstacles_mut();
        p.give_back();
        assert!(matches!(p, PerceptValue::ObstaclesSeen(0)), "{p:?}");
        assert_eq!(p.number(PerceptType::Obstacles), 0.0);
    }
}
