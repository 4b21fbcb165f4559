//! spiral(): an outward Archimedean spiral whose turns lie `spacing` apart (one swath: no gap, no overlap),
//! driven at `speed`. It starts again, from where the robot is, whenever its state is entered anew (a cycle
//! without it in between).

use super::Action;
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;
use rand::Rng;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "spiral",
    paper_name: "spiral (a baseline: spot cleaning)",
    kind: SchemaKind::Spiral,
    class: SchemaClass::Motor,
    doc: "An outward spiral with turns `spacing` apart at `speed`, restarted from the robot's place whenever it was not run the cycle before.",
    source: "the spot-cleaning spiral of robot vacuums; Archimedes' spiral r = spacing * theta / (2 pi)",
    params: &[
        ParamSpec { name: "spacing", kind: ParamKind::Real, default: 1.0, min: 0.1, max: 100.0, unit: "units", doc: "distance between turns (one swath)" },
        ParamSpec { name: "speed", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1.0, unit: "units per time unit", doc: "driving speed" },
    ],
    inputs: &[] as &[InputSpec],
    output: None,
    effects: &[],
};

/// The spiral's angle, the turn it started at, and the cycle it last ran.
#[derive(Clone, Debug, Default)]
pub struct State {
    theta: f64,
    phase: f64,
    last: u64,
}

pub fn act<R: Rng>(params: &[f64], st: &mut State, tick: u64, rng: &mut R) -> Action {
    let (spacing, speed) = (params[0], params[1]);
    let a = spacing / std::f64::consts::TAU;
    if st.last == 0 || st.last + 1 != tick {
        // a new spiral: half a swath out, in a random orientation
        st.theta = 0.5 / a;
        st.phase = rng.random::<f64>() * std::f64::consts::TAU;
    }
    st.last = tick;
    let r = a * st.theta;
    let t = st.theta + st.phase;
    // d/dtheta of r(theta) (cos, sin): a (cos, sin) + r (-sin, cos)
    let dir = (Vec2::from_angle(t) * a + Vec2::from_angle(t).perp() * r).unit();
    st.theta += speed / (r * r + a * a).sqrt();
    Action::vector(dir * speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_turns_lie_one_spacing_apart() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut st = State::default();
        let mut p = Vec2::ZERO;
        let mut path = vec![p];
        for tick in 1..=400 {
            p += act(&[1.0, 0.25], &mut st, tick, &mut rng).v;
            path.push(p);
        }
        // the distance from the start grows by about one spacing per turn
        let r_end = p.norm();
        let turns = (st.theta - 0.5 * std::f64::consts::TAU) / std::f64::consts::TAU;
        assert!(
            r_end > 0.8 * turns && r_end < 1.2 * turns + 1.0,
            "r {r_end} after {turns} turns"
        );
        // a gap in the cycles starts a new spiral
        let before = st.theta;
        act(&[1.0, 0.25], &mut st, 1000, &mut rng);
        assert!(st.theta < before);
    }
}
