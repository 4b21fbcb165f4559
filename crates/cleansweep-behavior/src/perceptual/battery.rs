//! The battery and the dock (beyond the paper; `cleansweep run --battery T`, WORLDS.md `[dock]`):
//! battery-low (a flag below a share of a full charge), at-dock (a flag near the dock) and dock-goal (the
//! dock as a goal, for move-to-goal through the planner: the `return_to_dock` state).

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
