//! bounce(find-obstacle): the first robot vacuums' way. Drive straight at full speed; on contact, turn to a
//! random direction away from what was hit (uniform within 90 degrees either side of the way out).

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;
use rand::Rng;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "bounce",
    paper_name: "bounce (a baseline: random bounce)",
    kind: SchemaKind::Bounce,
    class: SchemaClass::Motor,
    doc: "Drives straight at `speed`; when an obstacle ahead comes within `contact` (surface to surface), turns to a uniformly random direction within `spread` degrees of the way out.",
    source: "the random-bounce robot vacuums (iRobot Roomba 2002, its bump-and-turn mode); Koopman 1956 for its coverage",
    params: &[
        ParamSpec { name: "speed", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1.0, unit: "units per time unit", doc: "driving speed" },
        ParamSpec { name: "contact", kind: ParamKind::Real, default: 0.05, min: 0.0, max: 10.0, unit: "units", doc: "a gap this small is a bump" },
        ParamSpec { name: "spread", kind: ParamKind::Real, default: 90.0, min: 0.0, max: 90.0, unit: "degrees", doc: "the new direction is drawn within this of the way out" },
    ],
    inputs: &[InputSpec { name: "obstacles", percept: Some(PerceptType::Obstacles), required: true }],
    output: None,
    effects: &[],
};

/// The direction driven (zero until the first draw).
#[derive(Clone, Debug, Default)]
pub struct State {
    dir: Vec2,
}

/// The way out of a bump: away from every obstacle ahead within `contact` of `dir`'s path (none: no bump).
pub fn way_out(obstacles: &PerceptValue, dir: Vec2, contact: f64) -> Option<Vec2> {
    let mut out = Vec2::ZERO;
    let mut bumped = false;
    for o in obstacles.obstacles() {
        if o.gap() <= contact && (dir == Vec2::ZERO || o.dir.dot(dir) > 0.0) {
            out += -o.dir;
            bumped = true;
        }
    }
    bumped.then(|| if out.norm2() > 0.0 { out.unit() } else { -dir })
}

/// A random direction within `spread` radians of `n`.
pub fn turn_from<R: Rng>(n: Vec2, spread: f64, rng: &mut R) -> Vec2 {
    let a = n.angle() + (rng.random::<f64>() * 2.0 - 1.0) * spread;
    Vec2::from_angle(a)
}

pub fn act<R: Rng>(
    params: &[f64],
    obstacles: &PerceptValue,
    st: &mut State,
    rng: &mut R,
) -> Action {
    let (speed, contact, spread) = (params[0], params[1], params[2].to_radians());
    if st.dir == Vec2::ZERO {
        st.dir = Vec2::from_angle(rng.random::<f64>() * std::f64::consts::TAU);
    }
    if let Some(n) = way_out(obstacles, st.dir, contact) {
        st.dir = turn_from(n, spread, rng);
    }
    Action::vector(st.dir * speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::percept::Obstacle;
    use rand::SeedableRng;

    #[test]
    fn goes_straight_until_a_bump_then_turns_away() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut st = State::default();
        let mut p = PerceptValue::default();
        let a = act(&[1.0, 0.05, 90.0], &p, &mut st, &mut rng);
        let b = act(&[1.0, 0.05, 90.0], &p, &mut st, &mut rng);
        assert!(
            (a.v.norm() - 1.0).abs() < 1e-12 && a.v == b.v,
            "straight on"
        );
        // a wall just ahead
        p.obstacles_mut().push(Obstacle {
            dir: a.v.unit(),
            dist: 0.52,
            grown_radius: 0.5,
            wall: true,
        });
        for _ in 0..50 {
            st.dir = a.v.unit();
            let c = act(&[1.0, 0.05, 90.0], &p, &mut st, &mut rng);
            assert!(
                c.v.dot(a.v) <= 1e-12,
                "turned away from the wall: {:?}",
                c.v
            );
        }
        // an obstacle behind is no bump
        p.obstacles_mut()[0].dir = -a.v.unit();
        st.dir = a.v.unit();
        assert_eq!(act(&[1.0, 0.05, 90.0], &p, &mut st, &mut rng).v, a.v);
    }
}
