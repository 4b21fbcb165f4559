//! noise(): a vector of fixed length in a random direction, held for `persistence` cycles.

use super::Action;
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;
use rand::Rng;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "noise",
    paper_name: "noise",
    kind: SchemaKind::Noise,
    class: SchemaClass::Motor,
    doc: "A vector of length gain in a uniformly random direction (world frame), redrawn every persistence cycles: reactive \"grease\" against local minima.",
    source: "paper section II; MissionLab NOISE (persistence in cycles)",
    params: &[
        ParamSpec { name: "gain", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "", doc: "length of the vector" },
        ParamSpec { name: "persistence", kind: ParamKind::Int, default: 10.0, min: 1.0, max: 1e9, unit: "cycles", doc: "cycles a direction is held" },
    ],
    inputs: &[] as &[InputSpec],
    output: None,
    effects: &[],
};

/// The direction held and the cycles it has left.
#[derive(Clone, Debug, Default)]
pub struct State {
    dir: Vec2,
    left: u64,
}

pub fn act<R: Rng>(params: &[f64], st: &mut State, rng: &mut R) -> Action {
    let (gain, persistence) = (params[0], params[1] as u64);
    if st.left == 0 {
        st.dir = Vec2::from_angle(rng.random::<f64>() * std::f64::consts::TAU);
        st.left = persistence;
    }
    st.left -= 1;
    Action {
        v: st.dir * gain,
        present: gain > 0.0,
        ..Action::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn holds_for_persistence_then_redraws() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut st = State::default();
        let first = act(&[0.5, 3.0], &mut st, &mut rng);
        assert!((first.v.norm() - 0.5).abs() < 1e-12);
        assert_eq!(act(&[0.5, 3.0], &mut st, &mut rng), first);
        assert_eq!(act(&[0.5, 3.0], &mut st, &mut rng), first);
        let fourth = act(&[0.5, 3.0], &mut st, &mut rng);
        assert_ne!(fourth, first);
        assert!((fourth.v.norm() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn directions_are_uniform() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut st = State::default();
        let mut quadrants = [0usize; 4];
        for _ in 0..4000 {
            let a = act(&[1.0, 1.0], &mut st, &mut rng).v;
            quadrants[usize::from(a.x < 0.0) * 2 + usize::from(a.y < 0.0)] += 1;
        }
        for q in quadrants {
            assert!((900..1100).contains(&q), "{quadrants:?}");
        }
    }
}
