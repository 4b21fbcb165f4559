//! detect-current-heading: the robot's heading.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{SchemaClass, SchemaKind, SchemaSpec};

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
    effects: &[],
};

pub fn sense(s: &Sensors, out: &mut PerceptValue) {
    out.set_heading(s.heading(), s.heading_dir);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::{DirtGrid, Vec2, World};

    #[test]
    fn reports_the_heading_angle_and_direction() {
        let w = World::empty(4.0, 4.0).unwrap();
        let d = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(2.0, 2.0)]));
        let dir = Vec2::new(-0.6, 0.8);
        let map = KnownMap::default();
        let s = Sensors::alone(&w, &d, &map, Vec2::new(2.0, 2.0), dir);
        let mut out = PerceptValue::default();
        sense(&s, &mut out);
        assert!((out.heading() - libm::atan2(0.8, -0.6)).abs() < 1e-15);
        assert_eq!(out.heading_dir(), dir);
    }
}
