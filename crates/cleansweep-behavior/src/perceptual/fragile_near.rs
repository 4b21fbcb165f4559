//! fragile-near (beyond the paper): whether a fragile solid (a world file's `fragile = true`: a vase, a
//! side table, the dining chairs) lies within range of the robot. The paper's operating states choose a
//! configuration by the room ("in a dining room, slow deliberate motions are necessary to prevent
//! inadvertent damage to expensive furnishings"); a home's fragile things are not all in its dining room,
//! and a map that marks them lets a robot slow down wherever they are.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "fragile_near",
    paper_name: "fragile-near (beyond the paper: \"expensive furnishings\" wherever they stand)",
    kind: SchemaKind::FragileNear,
    class: SchemaClass::Perceptual,
    doc: "True when the surface of a fragile solid (a circle or polygon marked `fragile` in the world file) lies within range of the robot's surface (never in a world without fragile solids).",
    source: "paper section on operating states (dining room: slow and deliberate); WORLDS.md `fragile`",
    params: &[ParamSpec {
        name: "range",
        kind: ParamKind::Real,
        default: 1.0,
        min: 0.0,
        max: 50.0,
        unit: "units",
        doc: "how near, surface to surface (at least the top speed, 1, to slow before any impact)",
    }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Flag),
    effects: &[],
};

/// fragile-near: whether a fragile solid's surface is within `params[0]` of the robot's.
pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let reach = params[0] + s.world.robot_radius();
    out.set_flag(s.world.fragile_within(s.position, reach).is_some());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::shape::Polygon;
    use cleansweep_world::world::{Circle, SolidInfo};
    use cleansweep_world::{DirtGrid, Vec2, World};

    /// A room with a fragile vase (a circle at x 5), a sturdy post (a circle at x 15) and a fragile
    /// glass table (a box from x 24 to 26), all on the line y = 5.
    fn room() -> World {
        let mut table = Polygon::from_box(24.0, 4.0, 26.0, 6.0);
        table.fragile = true;
        let w = World::with_solids(
            30.0,
            10.0,
            vec![
                Circle {
                    x: 5.0,
                    y: 5.0,
                    r: 0.5,
                },
                Circle {
                    x: 15.0,
                    y: 5.0,
                    r: 0.5,
                },
            ],
            Vec::new(),
            vec![table],
        )
        .unwrap();
        let vase = SolidInfo {
            kind: Some("vase".into()),
            fragile: true,
        };
        w.with_circle_info(vec![vase, SolidInfo::default()])
            .unwrap()
    }

    fn flag_at(w: &World, x: f64, range: f64) -> bool {
        let d = DirtGrid::new(&Cleanable::compute(w, &[Vec2::new(2.0, 2.0)]));
        let map = KnownMap::default();
        let s = Sensors::alone(w, &d, &map, Vec2::new(x, 5.0), Vec2::new(1.0, 0.0));
        let mut out = PerceptValue::default();
        sense(&[range], &s, &mut out);
        out.flag()
    }

    #[test]
    fn sees_fragile_circles_and_polygons_within_range_and_not_sturdy_ones() {
        let w = room();
        // the vase's surface is at x 5.5; the robot's (radius 0.5) at x - 0.5
        assert!(flag_at(&w, 6.9, 1.0), "0.9 from the vase");
        assert!(!flag_at(&w, 7.1, 1.0), "1.1 from the vase");
        assert!(flag_at(&w, 7.1, 1.5), "1.1 from the vase, range 1.5");
        // the post is as near, but sturdy
        assert!(!flag_at(&w, 16.9, 1.0), "beside the sturdy post");
        // the glass table's near side is at x 24
        assert!(flag_at(&w, 22.6, 1.0), "0.9 from the table");
        assert!(!flag_at(&w, 22.4, 1.0), "1.1 from the table");
        // far from everything
        assert!(!flag_at(&w, 11.0, 2.0));
    }

    #[test]
    fn a_world_without_fragile_solids_never_says_so() {
        let w = World::with_solids(
            10.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 0.5,
            }],
            Vec::new(),
            vec![Polygon::from_box(1.0, 1.0, 2.0, 2.0)],
        )
        .unwrap();
        assert!(!flag_at(&w, 4.2, 5.0));
        assert_eq!(w.fragile_within(Vec2::new(4.0, 5.0), 50.0), None);
    }
}
