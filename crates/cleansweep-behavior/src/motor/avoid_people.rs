//! avoid-people(find-people): keep a social distance. The same repulsion as avoid-static-obstacle
//! (SCHEMAS.md's piecewise formula), with a larger sphere and a safety margin by default: a person or pet
//! pushes the robot away from about a metre off (3 units of 0.34 m), hard within 0.3 units.

use super::avoid_static_obstacle;
use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "avoid_people",
    paper_name: "avoid-people (beyond the paper)",
    kind: SchemaKind::AvoidPeople,
    class: SchemaClass::Motor,
    doc: "A repulsive vector from each person or pet closer than safety + sphere: avoid-static-obstacle's formula with a social distance (a larger sphere, a safety margin).",
    source: "beyond the paper; Arkin 1989's avoid-static-obstacle; Hall's proxemics for the distances",
    params: &[
        ParamSpec { name: "gain", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "", doc: "magnitude at the edge of the safety margin" },
        ParamSpec { name: "sphere", kind: ParamKind::Real, default: 3.0, min: 0.0, max: 1000.0, unit: "units", doc: "sphere of influence beyond the safety margin" },
        ParamSpec { name: "safety", kind: ParamKind::Real, default: 0.3, min: 0.0, max: 100.0, unit: "units", doc: "safety margin, surface to surface" },
        ParamSpec { name: "combine", kind: ParamKind::Choice(&["sum", "largest"]), default: 1.0, min: 0.0, max: 1.0, unit: "", doc: "sum the per-person vectors, or cap a long sum at the largest one" },
    ],
    inputs: &[InputSpec { name: "people", percept: Some(PerceptType::Obstacles), required: true }],
    output: None,
    effects: &[],
};

pub fn act(params: &[f64], people: &PerceptValue) -> Action {
    avoid_static_obstacle::act(params, people)
}
