//! wall-follow(find-obstacle): keep the nearest wall or edge (of a wall or a solid polygon; not a circle, which
//! it would circle for ever) on one side at a fixed offset, driving along it; with none in range, drive straight
//! to find one (sliding round circles on the way).

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;
use rand::Rng;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "wall_follow",
    paper_name: "wall-follow (a baseline: edge cleaning)",
    kind: SchemaKind::WallFollow,
    class: SchemaClass::Motor,
    doc: "Drives along the nearest wall or edge with it on the chosen side, steering to hold `offset` (surface to surface); straight on when none is in range.",
    source: "the edge-cleaning mode of robot vacuums; Braitenberg-style wall following",
    params: &[
        ParamSpec { name: "offset", kind: ParamKind::Real, default: 0.2, min: 0.0, max: 10.0, unit: "units", doc: "the gap to hold to the wall" },
        ParamSpec { name: "side", kind: ParamKind::Choice(&["right", "left"]), default: 0.0, min: 0.0, max: 1.0, unit: "", doc: "which side the wall is kept on" },
        ParamSpec { name: "speed", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1.0, unit: "units per time unit", doc: "driving speed" },
        ParamSpec { name: "steer", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 100.0, unit: "per unit", doc: "how hard an error in the gap turns it" },
    ],
    inputs: &[InputSpec { name: "obstacles", percept: Some(PerceptType::Obstacles), required: true }],
    output: None,
    effects: &[],
};

/// The direction driven while no wall is in range.
#[derive(Clone, Debug, Default)]
pub struct State {
    dir: Vec2,
}

pub fn act<R: Rng>(
    params: &[f64],
    obstacles: &PerceptValue,
    st: &mut State,
    rng: &mut R,
) -> Action {
    let (offset, left, speed, steer) = (params[0], params[1] != 0.0, params[2], params[3]);
    let nearest = obstacles
        .obstacles()
        .iter()
        .filter(|o| o.wall)
        .min_by(|a, b| a.gap().total_cmp(&b.gap()));
    let Some(o) = nearest else {
        if st.dir == Vec2::ZERO {
            st.dir = Vec2::from_angle(rng.random::<f64>() * std::f64::consts::TAU);
        }
        return Action::vector(st.dir * speed);
    };
    // along the wall with it on the chosen side: the direction to it turned a quarter away
    let along = if left { -o.dir.perp() } else { o.dir.perp() };
    let toward = o.dir * (steer * (o.gap() - offset)).clamp(-1.0, 1.0);
    let dir = (along + toward).unit();
    st.dir = dir;
    Action::vector(dir * speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::percept::Obstacle;
    use rand::SeedableRng;

    #[test]
    fn keeps_the_wall_on_its_side_and_holds_the_offset() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut st = State::default();
        let mut p = PerceptValue::default();
        // a wall to the east (x grows), at the offset: drive north, wall on the right
        p.obstacles_mut().push(Obstacle {
            dir: Vec2::new(1.0, 0.0),
            dist: 0.7,
            grown_radius: 0.5,
            wall: true,
        });
        let a = act(&[0.2, 0.0, 1.0, 1.0], &p, &mut st, &mut rng);
        assert!(a.v.y > 0.99 && a.v.x.abs() < 1e-9, "{:?}", a.v);
        let l = act(&[0.2, 1.0, 1.0, 1.0], &p, &mut st, &mut rng);
        assert!(l.v.y < -0.99, "left keeps it on the left: south {:?}", l.v);
        // too far: steer toward it; too near: away
        p.obstacles_mut()[0].dist = 1.5;
        assert!(act(&[0.2, 0.0, 1.0, 1.0], &p, &mut st, &mut rng).v.x > 0.1);
        p.obstacles_mut()[0].dist = 0.55;
        assert!(act(&[0.2, 0.0, 1.0, 1.0], &p, &mut st, &mut rng).v.x < -0.1);
    }
}
