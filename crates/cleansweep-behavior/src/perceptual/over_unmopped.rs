//! over-unmopped: whether floor that is vacuumed but not yet mopped lies under the robot or a short way
//! ahead along its heading (the mop-floor state's trigger, as over-dirt is the vacuum state's).

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::perceptual::over_dirt::clear_distance;
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "over_unmopped",
    paper_name: "over-unmopped",
    kind: SchemaKind::OverUnmopped,
    class: SchemaClass::Perceptual,
    doc: "True when a vacuumed but unmopped cell's centre lies within half a swath of the robot's centre, or of the stretch `ahead` units along its heading (cut short at the first obstacle or wall).",
    source: "beyond the paper: the trigger of a mop-floor state (paper section IV)",
    params: &[ParamSpec { name: "ahead", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 100.0, unit: "units", doc: "how far ahead along the heading the sensor looks" }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let p = s.position;
    let u = s.heading_dir;
    let end = if params[0] > 0.0 {
        p + u * clear_distance(s, p, u, params[0])
    } else {
        p
    };
    out.set_flag(
        s.dirt
            .any_unmopped_near_segment(p, end, s.world.swath_width() / 2.0),
    );
}
