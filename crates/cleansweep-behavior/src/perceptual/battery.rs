//! The battery and the dock (beyond the paper; `cleansweep run --battery T`, WORLDS.md `[dock]`):
//! battery-low (a flag below a share of a full charge), at-dock (a flag near the dock), dock-goal (the
//! dock as a goal, for move-to-goal through the planner: the `return_to_dock` state), and for a team that
//! shares one dock and takes turns at it, dock-taken (another robot near the dock and nearer to it) and
//! dock-awaited (another robot near the dock and further from it: someone waits).

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const LOW_SPEC: SchemaSpec = SchemaSpec {
    name: "battery_low",
    paper_name: "battery-low (beyond the paper)",
    kind: SchemaKind::BatteryLow,
    class: SchemaClass::Perceptual,
    doc:
        "True when the battery holds less than `below` of a full charge (never without a battery).",
    source: "beyond the paper: a household robot returns to its dock",
    params: &[ParamSpec {
        name: "below",
        kind: ParamKind::Real,
        default: 0.25,
        min: 0.0,
        max: 1.0,
        unit: "of a full charge",
        doc: "the share of a full charge below which it is low",
    }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub const AT_DOCK_SPEC: SchemaSpec = SchemaSpec {
    name: "at_dock",
    paper_name: "at-dock (beyond the paper)",
    kind: SchemaKind::AtDock,
    class: SchemaClass::Perceptual,
    doc: "True when the robot's centre is within `within` units of the dock (never in a world without one).",
    source: "beyond the paper",
    params: &[ParamSpec { name: "within", kind: ParamKind::Real, default: 0.6, min: 0.0, max: 10.0, unit: "units", doc: "how near counts as at the dock" }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub const DOCK_GOAL_SPEC: SchemaSpec = SchemaSpec {
    name: "dock_goal",
    paper_name: "dock-goal (beyond the paper)",
    kind: SchemaKind::DockGoal,
    class: SchemaClass::Perceptual,
    doc: "The dock as a goal (none in a world without one): `move_to_goal(plan_path(dock_goal()))` drives home.",
    source: "beyond the paper",
    params: &[],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Goal),
    effects: &[],
};

pub const DOCK_TAKEN_SPEC: SchemaSpec = SchemaSpec {
    name: "dock_taken",
    paper_name: "dock-taken (beyond the paper)",
    kind: SchemaKind::DockTaken,
    class: SchemaClass::Perceptual,
    doc: "True when another robot's centre is within `within` units of the dock and nearer to it than this robot's (as near: the one with the lower index holds it), so that a team sharing one dock takes turns; never alone or in a world without a dock.",
    source: "beyond the paper: a team shares the household's one dock",
    params: &[ParamSpec { name: "within", kind: ParamKind::Real, default: 1.5, min: 0.0, max: 10.0, unit: "units", doc: "how near the dock another robot holds it" }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub const DOCK_AWAITED_SPEC: SchemaSpec = SchemaSpec {
    name: "dock_awaited",
    paper_name: "dock-awaited (beyond the paper)",
    kind: SchemaKind::DockAwaited,
    class: SchemaClass::Perceptual,
    doc: "True when another robot's centre is within `within` units of the dock and further from it than this robot's (as far: the one with the higher index), so that a robot charging there knows someone waits; never alone or in a world without a dock.",
    source: "beyond the paper: a team shares the household's one dock",
    params: &[ParamSpec { name: "within", kind: ParamKind::Real, default: 3.0, min: 0.0, max: 10.0, unit: "units", doc: "how near the dock another robot waits" }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub fn sense_low(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    out.set_flag(s.battery.is_some_and(|b| b < params[0]));
}

pub fn sense_at_dock(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    out.set_flag(
        s.world
            .dock()
            .is_some_and(|d| (d - s.position).norm() <= params[0]),
    );
}

pub fn sense_dock_goal(s: &Sensors, out: &mut PerceptValue) {
    *out = PerceptValue::goal_at(s.world.dock().map(|d| d - s.position), None);
}

pub fn sense_dock_taken(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    out.set_flag(another_near_the_dock(s, params[0], true));
}

pub fn sense_dock_awaited(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    out.set_flag(another_near_the_dock(s, params[0], false));
}

/// Whether another robot's centre is within `within` of the dock and, by `nearer`, nearer to it than this
/// robot's or further (of two as near, the lower index counts as nearer).
fn another_near_the_dock(s: &Sensors, within: f64, nearer: bool) -> bool {
    let me = s.me as usize;
    s.world.dock().is_some_and(|d| {
        let mine = (s.position - d).norm2();
        let mut found = false;
        // (whether any does: the order they come in does not matter)
        s.others.near_in_any_order(me, d, within, |k, q| {
            let theirs = (q - d).norm2();
            let ahead = theirs < mine || theirs == mine && k < me;
            found |= theirs <= within * within && ahead == nearer;
        });
        found
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::team::Teammates;
    use cleansweep_world::{DirtGrid, Vec2, World};

    /// What robot `me` of a team at `team` senses of the dock: whether it is taken (within 1.5) and
    /// awaited (within 3).
    fn sensed(world: &World, team: &[Vec2], me: usize) -> (bool, bool) {
        let dirt = DirtGrid::new(&Cleanable::compute(world, &[Vec2::new(5.0, 5.0)]));
        let map = KnownMap::default();
        let s = Sensors {
            others: Teammates::all(team),
            me: me as u32,
            ..Sensors::alone(world, &dirt, &map, team[me], Vec2::from_angle(0.0))
        };
        let mut out = PerceptValue::default();
        sense_dock_taken(&[1.5], &s, &mut out);
        let taken = out.flag();
        sense_dock_awaited(&[3.0], &s, &mut out);
        (taken, out.flag())
    }

    fn taken(world: &World, team: &[Vec2], me: usize) -> bool {
        sensed(world, team, me).0
    }

    fn awaited(world: &World, team: &[Vec2], me: usize) -> bool {
        sensed(world, team, me).1
    }

    fn docked() -> World {
        World::empty(10.0, 10.0)
            .unwrap()
            .with_dock(Some(Vec2::new(1.0, 1.0)))
            .unwrap()
    }

    #[test]
    fn the_dock_is_taken_by_a_robot_near_it_and_nearer_than_this_one() {
        let w = docked();
        // robot 0 charges at the dock, robot 1 comes home, robot 2 is far off
        let team = [
            Vec2::new(1.2, 1.0),
            Vec2::new(3.0, 1.0),
            Vec2::new(8.0, 8.0),
        ];
        assert!(!taken(&w, &team, 0), "the robot at the dock holds it");
        assert!(taken(&w, &team, 1));
        assert!(taken(&w, &team, 2));
        // the one at the dock knows robot 1 waits within 3 units; robot 2 is too far off to count, and
        // nobody waits behind robot 1
        assert!(awaited(&w, &team, 0));
        assert!(!awaited(&w, &team, 1));
        assert!(!awaited(&w, &team, 2));
        // the one at the dock gone (beyond `within`): free for whoever is nearest
        let team = [Vec2::new(2.6, 1.0), Vec2::new(3.0, 1.0)];
        assert!(!taken(&w, &team, 0));
        assert!(!taken(&w, &team, 1));
    }

    #[test]
    fn of_two_as_near_the_lower_index_holds_the_dock() {
        let w = docked();
        let team = [Vec2::new(1.0, 2.0), Vec2::new(2.0, 1.0)];
        assert!(!taken(&w, &team, 0));
        assert!(taken(&w, &team, 1));
        assert!(awaited(&w, &team, 0));
        assert!(!awaited(&w, &team, 1));
    }

    #[test]
    fn alone_or_without_a_dock_it_is_never_taken() {
        let w = docked();
        assert_eq!(sensed(&w, &[Vec2::new(3.0, 1.0)], 0), (false, false));
        let bare = World::empty(10.0, 10.0).unwrap();
        let team = [Vec2::new(1.0, 1.2), Vec2::new(1.0, 1.0)];
        assert_eq!(sensed(&bare, &team, 0), (false, false));
        assert_eq!(sensed(&bare, &team, 1), (false, false));
    }
}
