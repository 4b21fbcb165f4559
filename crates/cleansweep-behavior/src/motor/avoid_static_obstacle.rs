//! avoid-static-obstacle(find-obstacle): repulsion from obstacles closer than a threshold.
//!
//! Per obstacle, pointing away from it, with `gap` the surface-to-surface distance (SCHEMAS.md):
//! - `gap <= safety`: [`CONTACT_MAGNITUDE`] (huge, so the final clip still yields a full-speed escape);
//! - `safety < gap <= safety + sphere`: `gain * (sphere - (gap - safety)) / sphere`;
//! - beyond: nothing.
//!
//! `combine = sum` adds the per-obstacle vectors (Arkin 1989, MissionLab); `combine = largest` is
//! TeamBots' variant: a sum longer than 1 is rescaled to the largest single magnitude.

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::Vec2;

/// MissionLab's magnitude inside the safety margin.
pub const CONTACT_MAGNITUDE: f64 = 1e5;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "avoid_static_obstacle",
    paper_name: "avoid-static-obstacle",
    kind: SchemaKind::AvoidStaticObstacle,
    class: SchemaClass::Motor,
    doc: "A repulsive vector from each obstacle closer than safety + sphere: huge inside the safety margin, falling linearly from gain to 0 across the sphere of influence.",
    source: "paper section II; Arkin, IJRR 1989; MissionLab AVOID_OBSTACLES; TeamBots v_Avoid_va",
    params: &[
        ParamSpec { name: "gain", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "", doc: "magnitude at the edge of the safety margin" },
        ParamSpec { name: "sphere", kind: ParamKind::Real, default: 1.5, min: 0.0, max: 1000.0, unit: "units", doc: "sphere of influence beyond the safety margin" },
        ParamSpec { name: "safety", kind: ParamKind::Real, default: 0.0, min: 0.0, max: 100.0, unit: "units", doc: "safety margin, surface to surface" },
        ParamSpec { name: "combine", kind: ParamKind::Choice(&["sum", "largest"]), default: 0.0, min: 0.0, max: 1.0, unit: "", doc: "sum the per-obstacle vectors, or cap a long sum at the largest one" },
    ],
    inputs: &[InputSpec { name: "obstacles", percept: Some(PerceptType::Obstacles), required: true }],
    output: None,
    effects: &[],
};

/// The magnitude of the repulsion from one obstacle at surface gap `gap`.
pub fn magnitude(gain: f64, sphere: f64, safety: f64, gap: f64) -> f64 {
    if gap <= safety {
        CONTACT_MAGNITUDE
    } else if sphere > 0.0 && gap <= safety + sphere {
        gain * (sphere - (gap - safety)) / sphere
    } else {
        0.0
    }
}

pub fn act(params: &[f64], obstacles: &PerceptValue) -> Action {
    let (gain, sphere, safety, largest) = (params[0], params[1], params[2], params[3] != 0.0);
    let mut sum = Vec2::ZERO;
    let mut biggest: f64 = 0.0;
    for o in obstacles.obstacles() {
        let m = magnitude(gain, sphere, safety, o.gap());
        if m > 0.0 {
            sum += -o.dir * m;
            biggest = biggest.max(m);
        }
    }
    if biggest == 0.0 {
        return Action::NONE;
    }
    if largest && sum.norm() > 1.0 {
        sum = sum.unit() * biggest;
    }
    Action::vector(sum)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::percept::Obstacle;

    #[test]
    fn piecewise_magnitude_by_hand() {
        // gain 2, sphere 1.5, safety 0.5
        assert_eq!(magnitude(2.0, 1.5, 0.5, 0.2), CONTACT_MAGNITUDE);
        assert_eq!(magnitude(2.0, 1.5, 0.5, 0.5), CONTACT_MAGNITUDE);
        assert!((magnitude(2.0, 1.5, 0.5, 0.5 + 1e-12) - 2.0).abs() < 1e-9);
        assert!((magnitude(2.0, 1.5, 0.5, 1.25) - 1.0).abs() < 1e-12);
        assert_eq!(magnitude(2.0, 1.5, 0.5, 2.0), 0.0);
        assert_eq!(magnitude(2.0, 1.5, 0.5, 3.0), 0.0);
    }

    fn obstacle(dir: Vec2, gap: f64) -> Obstacle {
        Obstacle {
            dir,
            dist: 1.5 + gap,
            grown_radius: 1.5,
            wall: false,
        }
    }

    #[test]
    fn sums_and_caps() {
        let p = PerceptValue::Obstacles(vec![
            obstacle(Vec2::new(1.0, 0.0), 0.75),
            obstacle(Vec2::new(0.0, 1.0), 0.75),
            obstacle(Vec2::new(0.0, -1.0), 5.0),
        ]);
        let a = act(&[1.0, 1.5, 0.0, 0.0], &p);
        assert!(a.present);
        assert!((a.v.x + 0.5).abs() < 1e-12 && (a.v.y + 0.5).abs() < 1e-12);
        let p2 = PerceptValue::Obstacles(vec![
            obstacle(Vec2::new(1.0, 0.0), 1e-9),
            obstacle(Vec2::new(0.0, 1.0), 1e-9),
        ]);
        let summed = act(&[1.0, 1.5, 0.0, 0.0], &p2);
        assert!(
            (summed.v.norm() - 2f64.sqrt()).abs() < 1e-9,
            "two touching obstacles (in a corner) add up to 1.41"
        );
        let capped = act(&[1.0, 1.5, 0.0, 1.0], &p2);
        assert!(
            (capped.v.norm() - 1.0).abs() < 1e-6,
            "largest: capped at the largest single magnitude"
        );
        let inside = PerceptValue::Obstacles(vec![obstacle(Vec2::new(1.0, 0.0), 0.0)]);
        assert_eq!(
            act(&[1.0, 1.5, 0.0, 0.0], &inside).v,
            Vec2::new(-CONTACT_MAGNITUDE, 0.0)
        );
        let far = PerceptValue::Obstacles(vec![obstacle(Vec2::new(1.0, 0.0), 9.0)]);
        assert_eq!(act(&[1.0, 1.5, 0.0, 0.0], &far), Action::NONE);
    }
}
