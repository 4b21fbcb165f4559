//! Coordination operators over member outputs (the FSA's state logic lives in [`crate::mind`],
//! which owns the state; its conditions are [`crate::assemblage::Condition`]).

use crate::motor::Action;
use cleansweep_world::Vec2;

/// Cooperative: the weighted vector sum of the members that have output; the vacuum is on when any
/// member turns it on. No normalisation: the robot clips the final command to its maximum speed.
pub fn sum(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    let mut acc = Action::NONE;
    for (gain, a) in outputs {
        sum_into(&mut acc, gain, a);
    }
    acc
}

/// Add one weighted member output into a running cooperative sum.
#[inline]
pub fn sum_into(acc: &mut Action, gain: f64, a: Action) {
    if a.present {
        acc.v += a.v * gain;
        acc.vacuum |= a.vacuum;
        acc.mop |= a.mop;
        acc.broadcast |= a.broadcast;
        acc.claim = acc.claim.or(a.claim);
        acc.charge |= a.charge;
        acc.present = true;
    }
}

/// Competitive: the first member with output passes through (scaled by its gain).
pub fn priority(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    for (gain, a) in outputs {
        if a.present {
            return Action { v: a.v * gain, ..a };
        }
    }
    Action::NONE
}

/// Competitive: the member whose weighted vector is longest passes through (first one on a tie).
pub fn max(outputs: impl Iterator<Item = (f64, Action)>) -> Action {
    let mut best: Option<(f64, Action)> = None;
    for (gain, a) in outputs {
        if a.present {
            let v: Vec2 = a.v * gain;
            let m = v.norm2();
            if best.is_none_or(|(bm, _)| m > bm) {
                best = Some((m, Action { v, ..a }));
            }
        }
    }
    best.map_or(Action::NONE, |(_, a)| a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn a(x: f64, y: f64) -> Action {
        Action::vector(Vec2::new(x, y))
    }

    #[test]
    fn sum_weights_and_skips_absent() {
        let out = sum([
            (2.0, a(1.0, 0.0)),
            (0.5, a(0.0, 2.0)),
            (9.0, Action::NONE),
            (
                1.0,
                Action {
                    vacuum: true,
                    present: true,
                    ..Action::NONE
                },
            ),
        ]
        .into_iter());
        assert_eq!(
            out,
            Action {
                v: Vec2::new(2.0, 1.0),
                vacuum: true,
                present: true,
                ..Action::NONE
            }
        );
        assert_eq!(sum([(1.0, Action::NONE)].into_iter()), Action::NONE);
    }

    #[test]
    fn priority_takes_the_first_with_output() {
        let out =
            priority([(1.0, Action::NONE), (3.0, a(0.0, 1.0)), (1.0, a(5.0, 5.0))].into_iter());
        assert_eq!(out, a(0.0, 3.0));
    }

    #[test]
    fn max_takes_the_longest() {
        let out = max([(1.0, a(1.0, 0.0)), (0.1, a(5.0, 0.0)), (1.0, a(0.0, -2.0))].into_iter());
        assert_eq!(out, a(0.0, -2.0));
    }
}
