//! probe(detect-current-heading): keep going along the current heading, turning around obstacles.
//!
//! The circle around the robot is cut into twelve 30-degree sectors, sector 0 centred on the heading.
//! A sector is blocked when an obstacle grown by the robot radius and `safety` lies within `sphere` of
//! the robot in it. Probe takes the clear sector nearest the heading (0, then +1, -1, +2, ...) and
//! returns `gain * (1 - i/6)` along its centre, `i` being how many sectors it turned (SCHEMAS.md).
//! Without a find-obstacle input nothing is blocked: it simply keeps the heading, as the paper says.

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "probe",
    paper_name: "probe",
    kind: SchemaKind::Probe,
    class: SchemaClass::Motor,
    doc: "Keeps the robot moving along its current heading; with a find-obstacle input it turns to the nearest clear 30-degree sector, weakening by 1/6 per sector turned.",
    source: "paper section II; MissionLab PROBE",
    params: &[
        ParamSpec { name: "gain", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "", doc: "length of the vector when going straight" },
        ParamSpec { name: "sphere", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "units", doc: "how far ahead a sector must be clear" },
        ParamSpec { name: "safety", kind: ParamKind::Real, default: 0.0, min: 0.0, max: 100.0, unit: "units", doc: "extra growth of obstacles" },
    ],
    inputs: &[
        InputSpec { name: "heading", percept: Some(PerceptType::Heading), required: true },
        InputSpec { name: "obstacles", percept: Some(PerceptType::Obstacles), required: false },
    ],
    output: None,
    effects: &[],
};

const SECTOR: f64 = PI / 6.0;

/// The angle in `(-pi, pi]` equal to `a` modulo a turn.
fn wrap(a: f64) -> f64 {
    let mut a = a % TAU;
    if a > PI {
        a -= TAU;
    } else if a <= -PI {
        a += TAU;
    }
    a
}

/// Bitmask of blocked sectors (bit `k` for the sector centred on `heading + k * 30deg`).
pub fn blocked_sectors(heading: f64, obstacles: &PerceptValue, sphere: f64, safety: f64) -> u16 {
    let mut mask = 0u16;
    for o in obstacles.obstacles() {
        let clearance = o.gap() - safety;
        if clearance > sphere {
            continue;
        }
        let half = if clearance <= 0.0 {
            FRAC_PI_2
        } else if o.wall {
            // rays at angle psi from the wall's normal meet the grown wall after clearance / cos(psi)
            libm::acos((clearance / sphere).min(1.0))
        } else {
            libm::asin(((o.grown_radius + safety) / o.dist).min(1.0))
        };
        // sector k (centred on heading + k * 30deg) is blocked when |k * 30deg - rel| < 15deg + half
        let rel = wrap(o.dir.angle() - heading);
        let reach = SECTOR / 2.0 + half;
        let lo = ((rel - reach) / SECTOR).floor() as i32;
        let hi = ((rel + reach) / SECTOR).ceil() as i32;
        for k in lo..=hi {
            if (f64::from(k) * SECTOR - rel).abs() < reach {
                mask |= 1 << (k.rem_euclid(12) as u16);
            }
        }
    }
    mask
}

pub fn act(params: &[f64], heading: &PerceptValue, obstacles: Option<&PerceptValue>) -> Action {
    let (gain, sphere, safety) = (params[0], params[1], params[2]);
    let h = heading.heading();
    let mask = obstacles.map_or(0, |o| blocked_sectors(h, o, sphere, safety));
    for i in 0..=6i32 {
        for side in [1i32, -1] {
            // sector 0 and the one opposite the heading exist once, not on each side
            if (i == 0 || i == 6) && side == -1 {
                continue;
            }
            let k = (side * i).rem_euclid(12) as u16;
            if mask & (1 << k) == 0 {
                let m = gain * (1.0 - f64::from(i) / 6.0);
                let dir = if i == 0 && heading.heading_dir() != Vec2::ZERO {
                    heading.heading_dir()
                } else {
                    Vec2::from_angle(h + f64::from(side * i) * SECTOR)
                };
                return Action {
                    v: dir * m,
                    present: m > 0.0,
                    ..Action::NONE
                };
            }
        }
    }
    Action::NONE
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::percept::Obstacle;

    fn heading(h: f64) -> PerceptValue {
        PerceptValue::Heading {
            angle: h,
            dir: Vec2::ZERO,
        }
    }

    #[test]
    fn straight_on_when_clear() {
        let a = act(&[0.8, 1.0, 0.0], &heading(0.5), None);
        assert!((a.v.norm() - 0.8).abs() < 1e-12 && (a.v.angle() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn turns_past_a_blocking_obstacle() {
        // an obstacle dead ahead, 0.5 away, grown radius 1.5 at distance 2: half-width asin(0.75) = 48.6 deg
        let obs = PerceptValue::Obstacles(vec![Obstacle {
            dir: Vec2::new(1.0, 0.0),
            dist: 2.0,
            grown_radius: 1.5,
            wall: false,
        }]);
        let mask = blocked_sectors(0.0, &obs, 1.0, 0.0);
        // sectors 0, +1, -1 (= 11), +2, -2 (= 10) are within 15 + 48.6 deg
        assert_eq!(mask, 0b1100_0000_0111);
        let a = act(&[1.2, 1.0, 0.0], &heading(0.0), Some(&obs));
        // first clear: +3 sectors (90 degrees), magnitude 1.2 * (1 - 3/6)
        assert!((a.v.norm() - 0.6).abs() < 1e-12);
        assert!((a.v.angle() - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn a_wall_ahead_blocks_by_its_angle() {
        // wall straight ahead with clearance 0.5 within a sphere of 1: half-width acos(0.5) = 60 deg
        let obs = PerceptValue::Obstacles(vec![Obstacle {
            dir: Vec2::new(0.0, 1.0),
            dist: 1.0,
            grown_radius: 0.5,
            wall: true,
        }]);
        let mask = blocked_sectors(FRAC_PI_2, &obs, 1.0, 0.0);
        assert_eq!(mask, 0b1100_0000_0111);
        let far = PerceptValue::Obstacles(vec![Obstacle {
            dir: Vec2::new(0.0, 1.0),
            dist: 3.0,
            grown_radius: 0.5,
            wall: true,
        }]);
        assert_eq!(blocked_sectors(FRAC_PI_2, &far, 1.0, 0.0), 0);
    }

    #[test]
    fn boxed_in_gives_nothing() {
        let obs = PerceptValue::Obstacles(
            (0..4)
                .map(|k| Obstacle {
                    dir: Vec2::from_angle(f64::from(k) * FRAC_PI_2),
                    dist: 0.5,
                    grown_radius: 0.5,
                    wall: true,
                })
                .collect(),
        );
        assert_eq!(
            act(&[1.0, 1.0, 0.0], &heading(0.0), Some(&obs)),
            Action::NONE
        );
    }
}
