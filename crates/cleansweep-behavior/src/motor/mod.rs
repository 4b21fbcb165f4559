//! Motor schemas: each turns the percepts of its embedded perceptual schemas into an [`Action`].
//! They never see the world itself (guide principle 5), so each is testable alone.

pub mod avoid_people;
pub mod avoid_static_obstacle;
pub mod bounce;
pub mod broadcast;
pub mod charge;
pub mod mop_floor;
pub mod move_to_goal;
pub mod noise;
pub mod null_motor;
pub mod probe;
pub mod spiral;
pub mod vacuum_dirt;
pub mod wait;
pub mod wall_follow;

use cleansweep_world::Vec2;

/// The output of a motor schema or an assemblage for one control cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Action {
    /// Commanded velocity, units per time unit (clipped to the maximum speed only when actuated).
    pub v: Vec2,
    /// Whether the vacuum motor is on.
    pub vacuum: bool,
    /// Whether the mop is on (beyond the paper: the `mop_floor` state).
    pub mop: bool,
    /// Whether to broadcast this agent's state and position to its teammates (explicit communication).
    pub broadcast: bool,
    /// The dirt cell this agent claims in its broadcast (goal communication).
    pub claim: Option<u32>,
    /// Whether to charge (at the dock; the `charge` state).
    pub charge: bool,
    /// Whether there is an output at all (for competitive coordination: a priority member without
    /// output lets the next one through).
    pub present: bool,
}

impl Action {
    pub const NONE: Action = Action {
        v: Vec2::ZERO,
        vacuum: false,
        mop: false,
        broadcast: false,
        claim: None,
        charge: false,
        present: false,
    };

    pub fn vector(v: Vec2) -> Action {
        Action {
            v,
            present: true,
            ..Action::NONE
        }
    }
}
