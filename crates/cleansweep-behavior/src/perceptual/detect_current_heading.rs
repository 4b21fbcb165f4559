//! detect-current-heading: the robot's heading.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::registry::{SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "detect_current_heading",
    paper_name: "detect-current-heading",
    kind: SchemaKind::DetectCurrentHeading,
    class: SchemaClass::Perceptual,
    doc: "Reports the robot's heading: the direction of its last non-zero motion, in radians.",
    source: "paper section II",
    params: &[],
    inputs: &[],
    output: Some(PerceptType::Heading),
};

pub fn sense(s: &Sensors, out: &mut PerceptValue) {
    out.heading = s.heading();
    out.heading_dir = s.heading_dir;
}
