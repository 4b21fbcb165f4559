//! find-people (beyond the paper): the people and pets whose surface is within range of the robot's, as
//! obstacles, so that a motor schema can keep a social distance from them (`avoid_people`) or a state can
//! wait for them to pass (`wait`). Clutter is not among them: find-obstacle senses it like any solid.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "find_people",
    paper_name: "find-people (beyond the paper: \"dynamic objects (people, pets)\")",
    kind: SchemaKind::FindPeople,
    class: SchemaClass::Perceptual,
    doc: "Reports the people and pets whose surface is within range of the robot's surface (none in a world without them).",
    source: "paper section IV (people and pets); WORLDS.md actors",
    params: &[ParamSpec {
        name: "range",
        kind: ParamKind::Real,
        default: 5.0,
        min: 0.0,
        max: 10_000.0,
        unit: "units",
        doc: "sensor range, surface to surface",
    }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Obstacles),
    effects: &[],
};

pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let out = out.obstacles_mut();
    out.clear();
    let people = s.discs.iter().filter(|d| d.is_actor());
    super::find_obstacle::push_discs(s.position, s.world.robot_radius(), params[0], people, out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::actors::{Disc, DiscKind};
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::{DirtGrid, Vec2, World};

    #[test]
    fn sees_people_and_pets_in_range_and_not_clutter() {
        let w = World::empty(20.0, 20.0).unwrap();
        let dirt = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
        let discs = [
            Disc {
                c: Vec2::new(8.0, 5.0),
                r: 0.75,
                kind: DiscKind::Person,
            },
            Disc {
                c: Vec2::new(5.0, 9.0),
                r: 0.5,
                kind: DiscKind::Pet,
            },
            Disc {
                c: Vec2::new(6.0, 5.0),
                r: 0.4,
                kind: DiscKind::Clutter,
            },
            Disc {
                c: Vec2::new(15.0, 15.0),
                r: 0.75,
                kind: DiscKind::Person,
            },
        ];
        let map = KnownMap::default();
        let s = Sensors {
            discs: &discs,
            ..Sensors::alone(&w, &dirt, &map, Vec2::new(5.0, 5.0), Vec2::from_angle(0.0))
        };
        let mut out = PerceptValue::default();
        sense(&[3.0], &s, &mut out);
        // the person at gap 3 - 1.25 = 1.75 and the dog at 4 - 1 = 3; not the toy, not the far person
        assert_eq!(out.obstacles().len(), 2);
        assert!((out.obstacles()[0].gap() - 1.75).abs() < 1e-12);
        assert!((out.obstacles()[1].gap() - 3.0).abs() < 1e-12);
        sense(&[2.0], &s, &mut out);
        assert_eq!(out.obstacles().len(), 1);
    }
}
