//! mop-floor(): turns the mop on for the cycle; no vector. Beyond the paper, which names `mop-floor` as
//! a state that "could easily be added later": a cell the mop passes over after it was vacuumed
//! becomes mopped (mopping dirt just smears it, so a dirty cell does not count).

use super::Action;
use crate::spec::{Effect, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "mop_floor",
    paper_name: "mop-floor",
    kind: SchemaKind::MopFloor,
    class: SchemaClass::Motor,
    doc: "Turns the mop on: every clean (already vacuumed) cell swept by the swath during the cycle becomes mopped. Adds no motion.",
    source: "paper section IV (\"additional states such as mop-floor could easily be added later\")",
    params: &[],
    inputs: &[],
    output: None,
    effects: &[Effect::Mop],
};

pub fn act() -> Action {
    Action {
        v: Vec2::ZERO,
        mop: true,
        present: true,
        ..Action::NONE
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn mop_on_and_no_motion() {
        let a = super::act();
        assert!(a.mop && !a.vacuum && a.present && a.v == cleansweep_world::Vec2::ZERO);
    }
}
