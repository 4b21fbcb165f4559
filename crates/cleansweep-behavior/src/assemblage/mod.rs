//! The assemblage graph: the paper's recursive `A -> [@op A1, ..., An]` (equation 1).
//!
//! A graph is a list of nodes; a node is a primitive behavior's part (a perceptual or motor schema
//! instance, with its resolved parameters and embedded perceptual schemas) or a coordinator over
//! member assemblages. Nodes refer to each other by [`NodeId`], so one schema instance may serve several
//! assemblages (the paper's `b1` is in forage, acquire and vacuum alike) and keeps one memory.
//!
//! The [`Builder`] is the only way to make a graph; it checks everything against the registry, so a
//! finished [`Assemblage`] needs no validation while it runs (guide principle 3: compile, then run).
//! The graph's types are here; the builder and its errors in [`builder`], the tree and dot drawings in
//! [`render`].

mod builder;
mod render;

pub use builder::{BuildError, Builder, ModuleSpec};

use crate::percept::PerceptType;
use crate::registry::{OperatorKind, SchemaSpec};

pub type NodeId = usize;

#[derive(Clone, Debug)]
pub struct Member {
    pub node: NodeId,
    pub gain: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cmp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl Cmp {
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Cmp::Lt => a < b,
            Cmp::Le => a <= b,
            Cmp::Gt => a > b,
            Cmp::Ge => a >= b,
            Cmp::Eq => a == b,
            Cmp::Ne => a != b,
        }
    }
    pub fn symbol(self) -> &'static str {
        match self {
            Cmp::Lt => "<",
            Cmp::Le => "<=",
            Cmp::Gt => ">",
            Cmp::Ge => ">=",
            Cmp::Eq => "==",
            Cmp::Ne => "!=",
        }
    }
}

/// A transition's trigger. In a finished graph every `Percept`/`Compare` names a node that yields a percept.
#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    /// True when the assemblage's percept is: dirt found, over dirt, any obstacle.
    Percept(NodeId),
    /// A numeric percept compared with a number.
    Compare(NodeId, Cmp, f64),
    Not(Box<Condition>),
    And(Box<Condition>, Box<Condition>),
    Or(Box<Condition>, Box<Condition>),
}

#[allow(clippy::should_implement_trait)] // `not`/`and`/`or` build conditions; they are not operators on values
impl Condition {
    pub fn on(node: NodeId) -> Condition {
        Condition::Percept(node)
    }
    pub fn not(c: Condition) -> Condition {
        Condition::Not(Box::new(c))
    }
    pub fn and(a: Condition, b: Condition) -> Condition {
        Condition::And(Box::new(a), Box::new(b))
    }
    pub fn or(a: Condition, b: Condition) -> Condition {
        Condition::Or(Box::new(a), Box::new(b))
    }

    /// Every node the condition names, each with how deep in the condition it is named (from 1), found
    /// without recursing.
    pub fn named_nodes(&self) -> Vec<(NodeId, usize)> {
        let mut out = Vec::new();
        let mut stack = vec![(self, 1)];
        while let Some((c, d)) = stack.pop() {
            match c {
                Condition::Percept(id) | Condition::Compare(id, _, _) => out.push((*id, d)),
                Condition::Not(a) => stack.push((a, d + 1)),
                Condition::And(a, b) | Condition::Or(a, b) => {
                    stack.push((b, d + 1));
                    stack.push((a, d + 1));
                }
            }
        }
        out
    }
}

#[derive(Clone, Debug)]
pub struct FsaState {
    pub name: String,
    /// Index into the coordinator's members.
    pub member: usize,
}

#[derive(Clone, Debug)]
pub struct Transition {
    pub from: usize,
    pub to: usize,
    pub when: Condition,
}

#[derive(Clone, Debug)]
pub struct Fsa {
    pub states: Vec<FsaState>,
    pub start: usize,
    pub transitions: Vec<Transition>,
    /// For each state, the indices of its transitions, in declaration order.
    pub outgoing: Vec<Vec<usize>>,
}

/// Most states one FSA may have (the per-cycle chain keeps its visited set in one machine word).
pub const MAX_FSA_STATES: usize = 64;

/// How deep a graph may nest: the most nodes along any path down from a node, a condition's `not`s,
/// `and`s and `or`s counted as levels too. Building the graph, checking it, drawing it and evaluating it
/// in every mind recurse along its paths, so a graph nested many thousands deep would overflow a
/// thread's stack; no behavior written by hand comes near (the paper's task is four deep). The
/// language's parser keeps one statement's nesting to the same bound.
pub const MAX_DEPTH: usize = 256;

/// A proposition of an activation network: a condition on percepts, sensed each cycle, or a goal
/// that no percept reports (`clean`: it is never seen to hold, so its energy never stops).
#[derive(Clone, Debug, PartialEq)]
pub enum Proposition {
    Sensed(Condition),
    Goal(String),
}

/// One competence module of an activation network (Maes 1989): the member it runs, the
/// propositions that must hold for it to be executable, and those it makes true.
#[derive(Clone, Debug)]
pub struct Module {
    pub name: String,
    /// Index into the coordinator's members.
    pub member: usize,
    /// Indices into [`Activation::propositions`].
    pub pre: Vec<usize>,
    pub adds: Vec<usize>,
}

/// The energies of an activation network, in Maes's (1989) names: φ, γ and π.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energies {
    /// φ: the energy a true precondition injects into the modules that need it, per cycle.
    pub state: f64,
    /// γ: the energy a goal injects into the modules that achieve it, per cycle.
    pub goal: f64,
    /// π: the mean activation that decay keeps the network at.
    pub mean: f64,
}

impl Default for Energies {
    /// Maes's (1989) values for her blocks-world and robot examples.
    fn default() -> Energies {
        Energies {
            state: 20.0,
            goal: 70.0,
            mean: 20.0,
        }
    }
}

/// Most modules one activation network may have (its propositions' truth is one machine word too).
pub const MAX_MODULES: usize = 64;

/// Spreading activation as a competitive operator (`@activation`): each cycle, energy comes in from
/// the true preconditions and the goals, spreads forward from executable modules to the modules their
/// effects enable and backward from the others to the modules that would enable them, decays back
/// to a mean, and the most active executable module runs its member.
#[derive(Clone, Debug)]
pub struct Activation {
    pub modules: Vec<Module>,
    /// Every proposition a module or goal names, once each.
    pub propositions: Vec<Proposition>,
    /// Indices into `propositions`.
    pub goals: Vec<usize>,
    pub energies: Energies,
    /// Per proposition: the modules that need it, and those that achieve it.
    pub needed_by: Vec<Vec<usize>>,
    pub achieved_by: Vec<Vec<usize>>,
}

#[derive(Clone, Debug)]
pub enum Operator {
    /// `[b]`: one member, passed through.
    Trivial,
    Sum,
    Priority,
    Max,
    Fsa(Fsa),
    Activation(Activation),
}

impl Operator {
    pub fn name(&self) -> &'static str {
        match self {
            Operator::Trivial => "trivial",
            Operator::Sum => "sum",
            Operator::Priority => "priority",
            Operator::Max => "max",
            Operator::Fsa(_) => "fsa",
            Operator::Activation(_) => "activation",
        }
    }
}

#[derive(Clone, Debug)]
pub enum Node {
    Schema {
        spec: &'static SchemaSpec,
        params: Vec<f64>,
        inputs: Vec<NodeId>,
    },
    Coordinator {
        op: Operator,
        members: Vec<Member>,
    },
}

/// A finished, checked assemblage graph.
#[derive(Clone, Debug)]
pub struct Assemblage {
    pub nodes: Vec<Node>,
    pub names: Vec<Option<String>>,
    /// Per node, the speed its output is clipped to (`@sum(max_speed: 0.3)`), if capped.
    pub caps: Vec<Option<f64>>,
    pub root: NodeId,
    /// For each node, the perceptual node whose percept it yields (see [`Builder`]).
    pub sources: Vec<Option<NodeId>>,
    /// Where each node's values lie in a mind of this graph: the same for every mind, so kept once here
    /// (a swarm has thousands of minds) and made by the first.
    pub mind_slots: MindSlots,
}

/// A graph's tables of where each node's values lie in its minds ([`Assemblage::mind_slots`]): the
/// schemas' and coordinators' states, and the percepts (with their stamps). Made by the first mind
/// ([`crate::Mind::new`]).
#[derive(Clone, Debug, Default)]
pub struct MindSlots {
    pub(crate) states: std::sync::OnceLock<std::sync::Arc<[u32]>>,
    pub(crate) percepts: std::sync::OnceLock<std::sync::Arc<[u32]>>,
}

impl Assemblage {
    /// The perceptual node whose percept `id` yields (conditions name assemblages such as `A_dd`).
    #[inline]
    pub fn source(&self, id: NodeId) -> NodeId {
        self.sources[id].expect("the builder checked that conditions name percept sources")
    }

    /// What a perceptual node reports (`None` for other nodes).
    pub fn percept_type(&self, id: NodeId) -> Option<PerceptType> {
        match &self.nodes[id] {
            Node::Schema { spec, .. } => spec.output,
            Node::Coordinator { .. } => None,
        }
    }

    /// The states of the top-level coordinator: the root FSA's state names (an activation network's
    /// module names), else the root's name.
    pub fn top_states(&self) -> Vec<String> {
        match &self.nodes[self.root] {
            Node::Coordinator {
                op: Operator::Fsa(f),
                ..
            } => f.states.iter().map(|s| s.name.clone()).collect(),
            Node::Coordinator {
                op: Operator::Activation(n),
                ..
            } => n.modules.iter().map(|m| m.name.clone()).collect(),
            _ => vec![self.names[self.root]
                .clone()
                .unwrap_or_else(|| "main".to_string())],
        }
    }
}
