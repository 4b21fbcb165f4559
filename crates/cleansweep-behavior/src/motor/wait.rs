//! wait(find-people): a state that lets someone pass. The robot stands still with its vacuum off; a
//! person or pet closer than `clearance` (surface to surface) makes it back away slowly, straight from
//! them, so that it never stands in the way.

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "wait",
    paper_name: "wait (beyond the paper)",
    kind: SchemaKind::Wait,
    class: SchemaClass::Motor,
    doc: "Stands still to let people and pets pass; backs away at `back_off` units per time unit from any closer than `clearance`.",
    source: "beyond the paper: a household robot yields to people",
    params: &[
        ParamSpec { name: "clearance", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 100.0, unit: "units", doc: "closer than this (surface to surface), back away" },
        ParamSpec { name: "back_off", kind: ParamKind::Real, default: 0.3, min: 0.0, max: 1.0, unit: "units per time unit", doc: "the speed of backing away" },
    ],
    inputs: &[InputSpec { name: "people", percept: Some(PerceptType::Obstacles), required: true }],
    output: None,
    effects: &[],
};

pub fn act(params: &[f64], people: &PerceptValue) -> Action {
    let (clearance, back_off) = (params[0], params[1]);
    let mut away = Vec2::ZERO;
    for o in people.obstacles() {
        if o.gap() < clearance {
            away += -o.dir * (clearance - o.gap());
        }
    }
    // standing still is an output too: a wait state holds the robot
    Action {
        v: away.unit() * back_off,
        present: true,
        ..Action::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::percept::Obstacle;

    #[test]
    fn stands_still_and_backs_away_from_someone_close() {
        let mut p = PerceptValue::default();
        let a = act(&[1.0, 0.3], &p);
        assert!(a.present && a.v == Vec2::ZERO && !a.vacuum);
        p.obstacles_mut().push(Obstacle {
            dir: Vec2::new(1.0, 0.0),
            dist: 1.5,
            grown_radius: 1.0,
            wall: false,
        });
        let a = act(&[1.0, 0.3], &p);
        assert!((a.v.x + 0.3).abs() < 1e-12 && a.v.y.abs() < 1e-12, "{a:?}");
        p.obstacles_mut()[0].dist = 2.5;
        assert_eq!(act(&[1.0, 0.3], &p).v, Vec2::ZERO);
    }
}
