//! null-motor(p): runs a perceptual schema for its output alone, with no motor action.

use super::Action;
use crate::spec::{InputSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "null_motor",
    paper_name: "null-motor",
    kind: SchemaKind::NullMotor,
    class: SchemaClass::Motor,
    doc: "No vector and no action: lets its embedded perceptual schema run so that a coordinator can use its output (the paper's A_dd and A_od).",
    source: "paper section IV (b6, b7)",
    params: &[],
    inputs: &[InputSpec { name: "percept", percept: None, required: true }],
    output: None,
    effects: &[],
};

pub fn act() -> Action {
    Action::NONE
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_output_at_all() {
        assert_eq!(super::act(), super::Action::NONE);
        assert!(!super::act().present && !super::act().vacuum);
    }
}
