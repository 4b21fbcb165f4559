//! vacuum-dirt(): turns the vacuum motor on for the cycle; no vector.

use super::Action;
use crate::spec::{Effect, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "vacuum_dirt",
    paper_name: "vacuum-dirt",
    kind: SchemaKind::VacuumDirt,
    class: SchemaClass::Motor,
    doc: "Turns the vacuum on: every dirty cell swept by the swath during the cycle becomes clean. Adds no motion.",
    source: "paper section II",
    params: &[],
    inputs: &[],
    output: None,
    effects: &[Effect::Vacuum],
};

pub fn act() -> Action {
    Action {
        v: Vec2::ZERO,
        vacuum: true,
        present: true,
        ..Action::NONE
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn vacuum_on_and_no_motion() {
        let a = super::act();
        assert!(a.vacuum && a.present && a.v == cleansweep_world::Vec2::ZERO);
    }
}
