//! A policy as a controller: the behavior's assemblage controller, steered from outside each cycle.

use cleansweep_behavior::mind::Steering;
use cleansweep_behavior::percept::{Heard, Sensors};
use cleansweep_behavior::{Action, AssemblageController, Controller, Telemetry};
use cleansweep_world::Vec2;
use std::sync::{Arc, Mutex};

/// What a policy's action sets: each is a research question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActionKind {
    /// A velocity (units per time unit, clipped to the maximum speed), with the vacuum on: the policy
    /// replaces the behavior's motion; the behavior still senses (and talks, if it does).
    Velocity,
    /// A multiplier on the gain of each member of the behavior's cooperative sums (1 everywhere: the
    /// behavior as written): learn the weights.
    Gains,
    /// Which member the root's competitive operator runs (an FSA's state, an activation network's
    /// module, a `@priority` or `@max` member): learn the competitive coordination.
    Select,
}

impl ActionKind {
    pub fn parse(name: &str) -> Option<ActionKind> {
        match name {
            "velocity" => Some(ActionKind::Velocity),
            "gains" => Some(ActionKind::Gains),
            "select" => Some(ActionKind::Select),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            ActionKind::Velocity => "velocity",
            ActionKind::Gains => "gains",
            ActionKind::Select => "select",
        }
    }
}

/// What passes between a policy and its controller each cycle: the command in, what was sensed out.
#[derive(Clone, Debug, Default)]
pub struct Exchange {
    pub velocity: Vec2,
    pub gains: Vec<f64>,
    pub select: usize,
    /// Every percept of the behavior, as last sensed ([`cleansweep_behavior::Mind::percept_numbers`]).
    pub percepts: Vec<f64>,
    /// The latest message heard from each teammate, as delivered this cycle.
    pub heard: Vec<Heard>,
}

/// The behavior's controller, steered by a policy through a shared [`Exchange`].
pub struct PolicyController {
    inner: AssemblageController,
    kind: ActionKind,
    exchange: Arc<Mutex<Exchange>>,
}

impl PolicyController {
    pub fn new(
        mut inner: AssemblageController,
        kind: ActionKind,
        exchange: Arc<Mutex<Exchange>>,
    ) -> PolicyController {
        if kind != ActionKind::Velocity {
            let neutral = Steering::neutral(inner.graph());
            inner.mind_mut().steer(neutral);
        }
        PolicyController {
            inner,
            kind,
            exchange,
        }
    }
}

impl Controller for PolicyController {
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    fn state(&self) -> usize {
        self.inner.state()
    }
    fn talks(&self) -> Option<&'static str> {
        self.inner.talks()
    }
    fn motor_labels(&self) -> Vec<String> {
        self.inner.motor_labels()
    }
    fn record_vectors(&mut self) {
        self.inner.record_vectors();
    }
    fn visit(&self, v: &mut dyn Telemetry) {
        self.inner.visit(v);
    }

    fn decide(&mut self, s: &Sensors) -> Action {
        let mut ex = self
            .exchange
            .lock()
            .expect("a policy's exchange is never poisoned");
        let mind = self.inner.mind_mut();
        if let Some(st) = mind.steering() {
            match self.kind {
                ActionKind::Gains => st.gains.copy_from_slice(&ex.gains),
                ActionKind::Select => st.select = Some(ex.select),
                ActionKind::Velocity => {}
            }
        }
        let a = self.inner.decide(s);
        let ex = &mut *ex;
        self.inner.percept_numbers(&mut ex.percepts);
        ex.heard.clear();
        ex.heard.extend_from_slice(s.inbox);
        match self.kind {
            ActionKind::Velocity => Action {
                v: ex.velocity,
                vacuum: true,
                present: true,
                ..a
            },
            _ => a,
        }
    }
}
