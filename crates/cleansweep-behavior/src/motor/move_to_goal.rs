//! move-to-goal(detect-dirt): a constant pull towards the goal.
//!
//! The constant form (gain times the unit vector) is the paper-faithful one; `SCHEMAS.md` notes that a
//! ramp near the goal made a robot at full speed worse, not better (pitfall 7).

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "move_to_goal",
    paper_name: "move-to-goal",
    kind: SchemaKind::MoveToGoal,
    class: SchemaClass::Motor,
    doc: "gain times the unit vector towards the goal; nothing when there is no goal or it is within the success radius.",
    source: "paper section II; MissionLab MOVE_TO; TeamBots v_LinearAttraction_v (constant form)",
    params: &[
        ParamSpec { name: "gain", kind: ParamKind::Real, default: 1.0, min: 0.0, max: 1000.0, unit: "", doc: "length of the vector" },
        ParamSpec { name: "success_radius", kind: ParamKind::Real, default: 0.0, min: 0.0, max: 1000.0, unit: "units", doc: "no pull this close to the goal" },
    ],
    inputs: &[InputSpec { name: "goal", percept: Some(PerceptType::Goal), required: true }],
    output: None,
    effects: &[],
};

pub fn act(params: &[f64], goal: &PerceptValue) -> Action {
    let (gain, success) = (params[0], params[1]);
    match goal.goal() {
        Some(g) if g.norm() > success && g.norm() > 0.0 => Action::vector(g.unit() * gain),
        _ => Action::NONE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::Vec2;

    #[test]
    fn constant_pull() {
        let p = PerceptValue::goal_at(Some(Vec2::new(3.0, 4.0)), None);
        let a = act(&[2.0, 0.0], &p);
        assert!((a.v.x - 1.2).abs() < 1e-12 && (a.v.y - 1.6).abs() < 1e-12 && a.present);
        assert_eq!(act(&[2.0, 5.0], &p), Action::NONE);
        assert_eq!(act(&[2.0, 0.0], &PerceptValue::default()), Action::NONE);
    }
}
