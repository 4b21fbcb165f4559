//! clock(every, on): a flag that is true for `on` time units out of every `every` (from time 0): what a
//! schedule-driven FSA (the `roomba` baseline) switches on.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "clock",
    paper_name: "clock (a baseline's schedule)",
    kind: SchemaKind::Clock,
    class: SchemaClass::Perceptual,
    doc: "True for the first `on` time units of every `every` (time t with t mod every < on).",
    source: "the timed mode switches of robot vacuums",
    params: &[
        ParamSpec {
            name: "every",
            kind: ParamKind::Int,
            default: 600.0,
            min: 1.0,
            max: 1e9,
            unit: "time units",
            doc: "the period",
        },
        ParamSpec {
            name: "on",
            kind: ParamKind::Int,
            default: 150.0,
            min: 0.0,
            max: 1e9,
            unit: "time units",
            doc: "how long it is true in each period",
        },
    ],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let (every, on) = (params[0] as u64, params[1] as u64);
    out.set_flag(s.t % every.max(1) < on);
}
