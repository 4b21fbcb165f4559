//! find-obstacle: the obstacles, walls, other robots, and a household's people, pets and clutter, whose
//! surface is within range.

use crate::percept::{Obstacle, PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "find_obstacle",
    paper_name: "find-obstacle",
    kind: SchemaKind::FindObstacle,
    class: SchemaClass::Perceptual,
    doc: "Reports the obstacles (circles, walls, other robots, and a household's people, pets and clutter) whose surface is within range of the robot's surface.",
    source: "paper section II; SCHEMAS.md",
    params: &[ParamSpec {
        name: "range",
        kind: ParamKind::Real,
        default: 4.0,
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
    let range = params[0];
    let w = s.world;
    let rr = w.robot_radius();
    let p = s.position;
    let out = out.obstacles_mut();
    out.clear();
    let walls = [
        (p.x, Vec2::new(-1.0, 0.0)),
        (w.width() - p.x, Vec2::new(1.0, 0.0)),
        (p.y, Vec2::new(0.0, -1.0)),
        (w.height() - p.y, Vec2::new(0.0, 1.0)),
    ];
    for (dist, dir) in walls {
        if dist - rr <= range {
            out.push(Obstacle {
                dir,
                dist,
                grown_radius: rr,
                wall: true,
            });
        }
    }
    // a wall's or polygon's edge is sensed like a wall, at its nearest point
    if !w.edges().is_empty() {
        for e in w.near_edges(p, range + rr) {
            let q = e.nearest(p);
            let d = q - p;
            let dist = d.norm();
            let grown = e.half + rr;
            if dist - grown <= range && dist > 0.0 {
                out.push(Obstacle {
                    dir: d.unit(),
                    dist,
                    grown_radius: grown,
                    wall: true,
                });
            }
        }
    }
    let mut push_circle = |c: Vec2, grown: f64| {
        let d = c - p;
        let dist = d.norm();
        if dist - grown <= range {
            out.push(Obstacle {
                dir: d.unit(),
                dist,
                grown_radius: grown,
                wall: false,
            });
        }
    };
    for o in w.near(p, range + rr) {
        if (o.y - p.y).abs() <= o.r + rr + range {
            push_circle(o.centre(), o.r + rr);
        }
    }
    let reach = range + 2.0 * rr;
    // only teammates in range are kept (and put in index order)
    let grown = 2.0 * rr;
    s.others.near_where(
        s.me as usize,
        p,
        reach,
        |_, q| {
            (q.x - p.x).abs() <= reach
                && (q.y - p.y).abs() <= reach
                && (q - p).norm() - grown <= range
        },
        |_, q| push_circle(q, grown),
    );
    // a household's people, pets and present clutter
    push_discs(p, rr, range, s.discs, out);
}

/// The discs (people, pets, clutter) whose surface is within `range` of a robot's at `p`, as obstacles
/// (grown by the robot radius `rr`), in the order given: what find-obstacle and find-people sense of them.
pub fn push_discs<'a>(
    p: Vec2,
    rr: f64,
    range: f64,
    discs: impl IntoIterator<Item = &'a cleansweep_world::actors::Disc>,
    out: &mut Vec<Obstacle>,
) {
    for d in discs {
        let reach = range + rr + d.r;
        if (d.c.x - p.x).abs() > reach || (d.c.y - p.y).abs() > reach {
            continue;
        }
        let v = d.c - p;
        let dist = v.norm();
        if dist - (d.r + rr) <= range {
            out.push(Obstacle {
                dir: v.unit(),
                dist,
                grown_radius: d.r + rr,
                wall: false,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::{Circle, DirtGrid, World};

    #[test]
    fn sees_what_is_in_range_and_nothing_else() {
        let w = World::new(
            20.0,
            20.0,
            vec![
                Circle {
                    x: 10.0,
                    y: 5.0,
                    r: 1.0,
                },
                Circle {
                    x: 18.0,
                    y: 18.0,
                    r: 1.0,
                },
            ],
        )
        .unwrap();
        let dirt = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
        // the team: this robot (index `me`) and one other
        let others = [Vec2::new(5.0, 5.0), Vec2::new(5.0, 8.0)];
        let map = KnownMap::default();
        let s = Sensors {
            others: cleansweep_world::team::Teammates::all(&others),
            ..Sensors::alone(&w, &dirt, &map, Vec2::new(5.0, 5.0), Vec2::from_angle(0.0))
        };
        let mut out = PerceptValue::default();
        sense(&[4.0], &s, &mut out);
        // left wall (gap 4.5) and bottom wall (gap 4.5) are out; the circle at x=10 (gap 3.5) and the robot (gap 2) in
        assert_eq!(out.obstacles().len(), 2);
        let c = out.obstacles()[0];
        assert!(!c.wall && (c.gap() - 3.5).abs() < 1e-12 && c.dir == Vec2::new(1.0, 0.0));
        let r = out.obstacles()[1];
        assert!((r.gap() - 2.0).abs() < 1e-12 && r.grown_radius == 1.0);
        sense(&[4.5], &s, &mut out);
        assert_eq!(out.obstacles().len(), 4);
        assert!(out.obstacles()[0].wall && out.obstacles()[0].gap() == 4.5);
    }
}
