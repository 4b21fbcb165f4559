//! The boundary between the engine and what decides.
//!
//! Each time unit the engine hands every agent's [`Controller`] the same kind of read-only [`Sensors`]
//! snapshot and takes back an [`Action`]. The paper's robot is one controller: an assemblage graph run by a
//! [`Mind`] ([`AssemblageController`]). A scripted baseline, a planner's path follower or a learned policy
//! is another: it implements the same trait, and so it runs, records and replays like any behavior.
//!
//! What a controller reports besides its action (its state, each motor schema's vector, the dirt it is
//! heading for) it reports through a visitor ([`Telemetry`]), the way py_trees lets a visitor walk its
//! tree: the engine never looks inside a controller.

use crate::assemblage::{Assemblage, Node, NodeId};
use crate::mind::{Action, Mind};
use crate::percept::Sensors;
use cleansweep_world::Vec2;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// What the engine asks of whatever decides an agent's actions.
pub trait Controller: Send {
    /// The names of the states the controller can be in, in index order (an FSA's states; a controller
    /// without states has one, e.g. `main`).
    fn state_names(&self) -> Vec<String>;
    /// The state that drove the last decision (the start state before the first), as an index into
    /// [`Controller::state_names`].
    fn state(&self) -> usize;
    /// One control cycle: sense through `s`, decide, and return the action (not yet clipped to the
    /// maximum speed).
    fn decide(&mut self, s: &Sensors) -> Action;
    /// The name of a part of the controller that uses the message medium, if any (a controller that
    /// talks needs teammates).
    fn talks(&self) -> Option<&'static str> {
        None
    }
    /// Labels for the vectors this controller reports through [`Telemetry::motor_output`], by index.
    fn motor_labels(&self) -> Vec<String> {
        Vec::new()
    }
    /// From now on, keep each cycle's motor vectors for [`Controller::visit`].
    fn record_vectors(&mut self) {}
    /// Report the last cycle's telemetry to `v`.
    fn visit(&self, _v: &mut dyn Telemetry) {}
    /// Read a word of the memory that [`Controller::decide`] reads, so that the caches hold it by the
    /// time it is called: a hint for a large team, whose minds lie far apart, changing nothing. With
    /// `blocks` false, only the controller's own lines (where the pointers to its blocks are); with
    /// `blocks` true, a word of each of those blocks (the engine touches a robot's controller two
    /// robots ahead and its blocks one robot ahead, so that neither waits on the other).
    fn touch(&self, _blocks: bool) {}
}

/// What a controller reports about its last cycle, besides its action.
pub trait Telemetry {
    /// A motor schema's output vector (`label` indexes [`Controller::motor_labels`]), in evaluation order.
    fn motor_output(&mut self, label: usize, v: Vec2);
    /// The dirt cell that goal-seeking module number `module` is heading for (`None`: no target).
    fn goal(&mut self, module: usize, cell: Option<usize>);
}

/// The paper's kind of controller: an assemblage graph (shared by every agent that runs it) and one
/// agent's running state of it.
#[derive(Clone, Debug)]
pub struct AssemblageController {
    graph: Arc<Assemblage>,
    mind: Mind,
}

impl AssemblageController {
    /// A fresh mind for `graph`; every random draw comes from `rng`.
    pub fn new(graph: Arc<Assemblage>, rng: ChaCha8Rng) -> AssemblageController {
        let mind = Mind::new(&graph, rng);
        AssemblageController { graph, mind }
    }

    pub fn graph(&self) -> &Assemblage {
        &self.graph
    }

    /// Each perceptual schema's number as last sensed ([`Mind::percept_numbers`]).
    pub fn percept_numbers(&self, out: &mut Vec<f64>) {
        self.mind.percept_numbers(&self.graph, out);
    }

    /// The agent's running state of the graph (a policy steers it through [`Mind::steer`]).
    pub fn mind_mut(&mut self) -> &mut Mind {
        &mut self.mind
    }
}

impl Controller for AssemblageController {
    fn state_names(&self) -> Vec<String> {
        self.graph.top_states()
    }

    fn state(&self) -> usize {
        self.mind.top_state(&self.graph)
    }

    #[inline]
    fn touch(&self, blocks: bool) {
        self.mind.touch(blocks);
    }

    #[inline]
    fn decide(&mut self, s: &Sensors) -> Action {
        self.mind.step(&self.graph, s)
    }

    fn talks(&self) -> Option<&'static str> {
        self.graph.nodes.iter().find_map(|n| match n {
            Node::Schema { spec, .. } if spec.talks() => Some(spec.name),
            _ => None,
        })
    }

    /// One label per node: `"NAME schema"` for a named motor schema, the schema's name otherwise
    /// (coordinators have the empty label and never report a vector).
    fn motor_labels(&self) -> Vec<String> {
        let g = &self.graph;
        (0..g.nodes.len())
            .map(|id: NodeId| match (&g.nodes[id], &g.names[id]) {
                (Node::Schema { spec, .. }, Some(name)) => format!("{name} {}", spec.name),
                (Node::Schema { spec, .. }, None) => spec.name.to_string(),
                _ => String::new(),
            })
            .collect()
    }

    fn record_vectors(&mut self) {
        self.mind.record_vectors();
    }

    fn visit(&self, v: &mut dyn Telemetry) {
        for &(node, out) in self.mind.recorded() {
            v.motor_output(node, out);
        }
        for (k, cell) in self.mind.detect_dirt_targets().enumerate() {
            v.goal(k, cell);
        }
    }
}
