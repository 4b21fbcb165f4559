//! in-region and region-ahead: the paper's operating states sense where the robot is ("when vacuuming an
//! empty hallway ... move rapidly; ... in a dining room, slow deliberate motions are necessary"). A world's
//! regions (WORLDS.md) have a `kind`; these perceptual schemas report whether the robot is in a region of a
//! given kind, or will be within a short way ahead along its heading (so a robot can slow before the door).

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

/// The region kinds the bundled behaviors know (WORLDS.md), in the order of the `kind` choice.
pub const KINDS: &[&str] = &[
    "hallway",
    "dining_room",
    "kitchen",
    "living_room",
    "bedroom",
    "bathroom",
    "office",
];

/// The `kind` parameter both schemas take (dining_room by default).
const KIND: ParamSpec = ParamSpec {
    name: "kind",
    kind: ParamKind::Choice(KINDS),
    default: 1.0,
    min: 0.0,
    max: 6.0,
    unit: "",
    doc: "the region kind",
};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "in_region",
    paper_name: "in-region (operating state sensing)",
    kind: SchemaKind::InRegion,
    class: SchemaClass::Perceptual,
    doc: "True when the robot's centre is in a region of the given kind (the first region listed that contains it, as WORLDS.md says).",
    source: "paper section on operating states (hallway: fast; dining room: slow and deliberate)",
    params: &[KIND],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

pub const AHEAD_SPEC: SchemaSpec = SchemaSpec {
    name: "region_ahead",
    paper_name: "region-ahead (operating state sensing)",
    kind: SchemaKind::RegionAhead,
    class: SchemaClass::Perceptual,
    doc: "True when a region of the given kind contains the robot's centre or a point within `ahead` units along its heading (points every half unit): a robot can slow before it goes through the door.",
    source: "paper section on operating states; beyond the paper (anticipation)",
    params: &[
        KIND,
        ParamSpec {
            name: "ahead",
            kind: ParamKind::Real,
            default: 2.0,
            min: 0.0,
            max: 50.0,
            unit: "units",
            doc: "how far ahead along the heading it looks",
        },
    ],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

fn kind_at<'a>(s: &Sensors<'a>, p: cleansweep_world::Vec2) -> Option<&'a str> {
    s.world
        .region_at(p)
        .map(|r| s.world.regions()[r].kind.as_str())
}

/// in-region: whether the robot's centre is in a region of kind `params[0]`.
pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let kind = KINDS[params[0] as usize];
    out.set_flag(!s.world.regions().is_empty() && kind_at(s, s.position) == Some(kind));
}

/// region-ahead: whether the robot's centre, or a point up to `params[1]` units ahead, is in a region of
/// kind `params[0]`.
pub fn sense_ahead(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let kind = KINDS[params[0] as usize];
    let ahead = params[1];
    if s.world.regions().is_empty() {
        out.set_flag(false);
        return;
    }
    let steps = (ahead / 0.5).ceil() as usize;
    out.set_flag((0..=steps).any(|k| {
        let d = if steps == 0 {
            0.0
        } else {
            ahead * k as f64 / steps as f64
        };
        kind_at(s, s.position + s.heading_dir * d) == Some(kind)
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::file::Region;
    use cleansweep_world::{DirtGrid, Vec2, World};

    #[test]
    fn in_region_and_region_ahead_see_the_dining_room() {
        let w = World::empty(20.0, 10.0).unwrap().with_regions(vec![
            Region {
                name: "hall".into(),
                kind: "hallway".into(),
                points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            },
            Region {
                name: "dining".into(),
                kind: "dining_room".into(),
                points: vec![[10.0, 0.0], [20.0, 0.0], [20.0, 10.0], [10.0, 10.0]],
            },
        ]);
        let d = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(2.0, 2.0)]));
        let map = crate::perceptual::known_map::KnownMap::default();
        let at = |x: f64, heading: Vec2| Sensors::alone(&w, &d, &map, Vec2::new(x, 5.0), heading);
        let dining = KINDS.iter().position(|k| *k == "dining_room").unwrap() as f64;
        let mut out = PerceptValue::default();
        sense(&[dining], &at(8.5, Vec2::new(1.0, 0.0)), &mut out);
        assert!(!out.flag(), "in the hall");
        sense_ahead(&[dining, 2.0], &at(8.5, Vec2::new(1.0, 0.0)), &mut out);
        assert!(out.flag(), "the dining room is 1.5 ahead");
        sense_ahead(&[dining, 2.0], &at(8.5, Vec2::new(-1.0, 0.0)), &mut out);
        assert!(!out.flag(), "heading away from it");
        sense(&[dining], &at(12.0, Vec2::new(1.0, 0.0)), &mut out);
        assert!(out.flag(), "in the dining room");
    }
}
