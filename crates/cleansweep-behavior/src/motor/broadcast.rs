//! broadcast-state() and broadcast-goal(detect-dirt): explicit communication (beyond the paper, after
//! Balch & Arkin, "Communication in reactive multiagent robotic systems", 1994).
//!
//! Neither moves the robot. Each cycle it runs, the agent's message goes out on the run's medium: its
//! position, its top-level state and whether its vacuum is on (the *state* level); broadcast-goal adds
//! the dirt cell its detect-dirt is pursuing (the *goal* level). Teammates hear it with `hear_team`,
//! subject to the medium's range, delay and loss.

use super::Action;
use crate::percept::{PerceptType, PerceptValue};
use crate::spec::{Effect, InputSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const STATE_SPEC: SchemaSpec = SchemaSpec {
    name: "broadcast_state",
    paper_name: "broadcast-state",
    kind: SchemaKind::BroadcastState,
    class: SchemaClass::Motor,
    doc: "Broadcasts this agent's position, top-level state and vacuum on/off to its teammates each cycle it runs (communication level `state`). Adds no motion.",
    source: "Balch & Arkin 1994 (state communication); the paper's section VI extension",
    params: &[],
    inputs: &[],
    output: None,
    effects: &[Effect::Broadcast],
};

pub const GOAL_SPEC: SchemaSpec = SchemaSpec {
    name: "broadcast_goal",
    paper_name: "broadcast-goal",
    kind: SchemaKind::BroadcastGoal,
    class: SchemaClass::Motor,
    doc: "Broadcasts what broadcast_state does plus the dirt cell its detect-dirt input is pursuing, as a claim (communication level `goal`). Adds no motion.",
    source: "Balch & Arkin 1994 (goal communication); the paper's section VI extension",
    params: &[],
    inputs: &[InputSpec { name: "goal", percept: Some(PerceptType::Goal), required: true }],
    output: None,
    effects: &[Effect::Broadcast],
};

pub fn act_state() -> Action {
    Action {
        broadcast: true,
        present: true,
        ..Action::NONE
    }
}

pub fn act_goal(goal: &PerceptValue) -> Action {
    Action {
        broadcast: true,
        claim: goal.goal_cell().map(|c| c as u32),
        present: true,
        ..Action::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn broadcasts_without_moving() {
        let a = act_state();
        assert!(a.broadcast && a.claim.is_none() && a.v == cleansweep_world::Vec2::ZERO);
        let g = PerceptValue::goal_at(None, Some(77));
        assert_eq!(act_goal(&g).claim, Some(77));
        assert_eq!(act_goal(&PerceptValue::default()).claim, None);
    }
}
