//! charge(): the robot stays where it is and charges its battery, if it is at the dock (WORLDS.md
//! `[dock]`; `cleansweep run --battery T`). No vector.

use super::Action;
use crate::spec::{Effect, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "charge",
    paper_name: "charge (beyond the paper)",
    kind: SchemaKind::Charge,
    class: SchemaClass::Motor,
    doc: "Charges the battery while the robot's centre is within 0.6 units of the dock (the engine adds 2% of a full charge per time unit). Adds no motion.",
    source: "beyond the paper: a household robot's dock",
    params: &[],
    inputs: &[],
    output: None,
    effects: &[Effect::Charge],
};

pub fn act() -> Action {
    Action {
        charge: true,
        present: true,
        ..Action::NONE
    }
}
