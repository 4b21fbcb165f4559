//! The assemblage graph: the paper's recursive `A -> [@op A1, ..., An]` (equation 1).
//!
//! A graph is a list of nodes; a node is a primitive behavior's part (a perceptual or motor schema
//! instance, with its resolved parameters and embedded perceptual schemas) or a coordinator over
//! member assemblages. Nodes refer to each other by [`NodeId`], so one schema instance may serve several
//! assemblages (the paper's `b1` is in forage, acquire and vacuum alike) and keeps one memory.
//!
//! The [`Builder`] is the only way to make a graph; it checks everything against the registry, so a
//! finished [`Assemblage`] needs no validation while it runs (guide principle 3: compile, then run).

use crate::percept::PerceptType;
use crate::registry::{self, OperatorKind, SchemaClass, SchemaSpec};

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

#[derive(Clone, Debug)]
pub enum Operator {
    /// `[b]`: one member, passed through.
    Trivial,
    Sum,
    Priority,
    Max,
    Fsa(Fsa),
}

impl Operator {
    pub fn name(&self) -> &'static str {
        match self {
            Operator::Trivial => "trivial",
            Operator::Sum => "sum",
            Operator::Priority => "priority",
            Operator::Max => "max",
            Operator::Fsa(_) => "fsa",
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

/// What is wrong with a graph under construction. Messages name the schema, parameter or state.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("unknown schema `{name}`{}", hint(suggestion))]
    UnknownSchema {
        name: String,
        suggestion: Option<String>,
    },
    #[error("unknown operator `@{name}`{}", hint(suggestion))]
    UnknownOperator {
        name: String,
        suggestion: Option<String>,
    },
    #[error(
        "`{schema}` has no parameter `{param}`{} (its parameters: {known})",
        hint(suggestion)
    )]
    UnknownParam {
        schema: String,
        param: String,
        suggestion: Option<String>,
        known: String,
    },
    #[error("`{schema}` parameter `{param}` is given twice")]
    DuplicateParam { schema: String, param: String },
    #[error("`{schema}` parameter `{param}` {why}")]
    BadParam {
        schema: String,
        param: String,
        why: String,
    },
    #[error("`{schema}` needs {needed}")]
    MissingInput { schema: String, needed: String },
    #[error("`{schema}` takes {takes}, but was given {given}")]
    WrongInput {
        schema: String,
        takes: String,
        given: String,
    },
    #[error("a coordinator's member must produce motor output, but {what} is a perceptual schema (wrap it in null_motor(...) to use its percept)")]
    NotMotor { what: String },
    #[error("`@{op}` needs {needed}")]
    BadMembers { op: String, needed: String },
    #[error("member gain {gain} must be a finite number")]
    BadGain { gain: f64 },
    #[error("the condition names {what}, which yields no percept")]
    NoPercept { what: String },
    #[error("FSA: {0}")]
    Fsa(String),
    #[error("no node {0} in this graph")]
    UnknownNode(NodeId),
}

fn hint(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

/// A finished, checked assemblage graph.
#[derive(Clone, Debug)]
pub struct Assemblage {
    pub nodes: Vec<Node>,
    pub names: Vec<Option<String>>,
    pub root: NodeId,
    /// For each node, the perceptual node whose percept it yields (see [`Builder`]).
    pub sources: Vec<Option<NodeId>>,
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

    /// The states of the top-level coordinator: the root FSA's state names, else the root's name.
    pub fn top_states(&self) -> Vec<String> {
        match &self.nodes[self.root] {
            Node::Coordinator {
                op: Operator::Fsa(f),
                ..
            } => f.states.iter().map(|s| s.name.clone()).collect(),
            _ => vec![self.names[self.root]
                .clone()
                .unwrap_or_else(|| "main".to_string())],
        }
    }

    fn label(&self, id: NodeId) -> String {
        let base = match &self.nodes[id] {
            Node::Schema { spec, params, .. } => {
                let ps: Vec<String> = spec
                    .params
                    .iter()
                    .zip(params)
                    .map(|(p, v)| format!("{}: {}", p.name, p.show(*v)))
                    .collect();
                if ps.is_empty() {
                    spec.name.to_string()
                } else {
                    format!("{}({})", spec.name, ps.join(", "))
                }
            }
            Node::Coordinator { op, .. } => format!("@{}", op.name()),
        };
        match &self.names[id] {
            Some(n) => format!("{n} = {base}"),
            None => base,
        }
    }

    /// The graph as an indented tree (shared nodes are printed where they occur each time).
    pub fn tree(&self) -> String {
        let mut out = String::new();
        self.tree_into(self.root, 0, "", &mut out);
        out
    }

    fn tree_into(&self, id: NodeId, depth: usize, prefix: &str, out: &mut String) {
        out.push_str(&"  ".repeat(depth));
        out.push_str(prefix);
        out.push_str(&self.label(id));
        out.push('\n');
        match &self.nodes[id] {
            Node::Schema { inputs, .. } => {
                for &i in inputs {
                    self.tree_into(i, depth + 1, "", out);
                }
            }
            Node::Coordinator { op, members } => {
                for (k, m) in members.iter().enumerate() {
                    let mut p = String::new();
                    if let Operator::Fsa(f) = op {
                        let names: Vec<&str> = f
                            .states
                            .iter()
                            .filter(|s| s.member == k)
                            .map(|s| s.name.as_str())
                            .collect();
                        if !names.is_empty() {
                            p = format!(
                                "[state {}{}] ",
                                names.join(", "),
                                if f.states[f.start].member == k {
                                    ", start"
                                } else {
                                    ""
                                }
                            );
                        }
                    }
                    if m.gain != 1.0 {
                        p.push_str(&format!("{}* ", m.gain));
                    }
                    self.tree_into(m.node, depth + 1, &p, out);
                }
                if let Operator::Fsa(f) = op {
                    for t in &f.transitions {
                        out.push_str(&"  ".repeat(depth + 1));
                        out.push_str(&format!(
                            "{} -> {} when {}\n",
                            f.states[t.from].name,
                            f.states[t.to].name,
                            self.show_cond(&t.when)
                        ));
                    }
                }
            }
        }
    }

    /// The graph in Graphviz's dot language, drawn like the paper's Figure 3: coordinators as boxes,
    /// schemas as ellipses (perceptual ones dashed), member edges labelled with their gains, and for
    /// an FSA its states and transitions in a cluster.
    pub fn to_dot(&self) -> String {
        let mut out = String::from("digraph assemblage {\n  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=11];\n  edge [fontname=\"Helvetica\", fontsize=9];\n");
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![self.root];
        let esc = |s: &str| s.replace('\\', "\\\\").replace('"', "\\\"");
        while let Some(id) = stack.pop() {
            if seen[id] {
                continue;
            }
            seen[id] = true;
            let name = self.names[id].clone();
            match &self.nodes[id] {
                Node::Schema {
                    spec,
                    params,
                    inputs,
                } => {
                    let ps: Vec<String> = spec
                        .params
                        .iter()
                        .zip(params)
                        .filter(|(p, v)| **v != p.default)
                        .map(|(p, v)| format!("{}: {}", p.name, p.show(*v)))
                        .collect();
                    let mut label = match &name {
                        Some(n) => format!("{n}\\n{}", spec.name),
                        None => spec.name.to_string(),
                    };
                    if !ps.is_empty() {
                        label.push_str(&format!("\\n{}", ps.join(", ")));
                    }
                    let style = if spec.output.is_some() {
                        ", style=dashed"
                    } else {
                        ""
                    };
                    out.push_str(&format!(
                        "  n{id} [label=\"{}\", shape=ellipse{style}];\n",
                        esc(&label)
                    ));
                    for &i in inputs {
                        out.push_str(&format!(
                            "  n{id} -> n{i} [style=dashed, label=\"embeds\"];\n"
                        ));
                        stack.push(i);
                    }
                }
                Node::Coordinator { op, members } => {
                    let label = match &name {
                        Some(n) => format!("{n}\\n@{}", op.name()),
                        None => format!("@{}", op.name()),
                    };
                    out.push_str(&format!(
                        "  n{id} [label=\"{}\", shape=box, style=rounded];\n",
                        esc(&label)
                    ));
                    for m in members {
                        let gain = if m.gain != 1.0 {
                            format!(" [label=\"{}\"]", m.gain)
                        } else {
                            String::new()
                        };
                        out.push_str(&format!("  n{id} -> n{}{gain};\n", m.node));
                        stack.push(m.node);
                    }
                    if let Operator::Fsa(f) = op {
                        out.push_str(&format!("  subgraph cluster_{id} {{\n    label=\"{} states\";\n    style=dotted;\n", esc(&name.clone().unwrap_or_else(|| "fsa".into()))));
                        for (k, st) in f.states.iter().enumerate() {
                            let shape = if k == f.start {
                                "doublecircle"
                            } else {
                                "circle"
                            };
                            out.push_str(&format!(
                                "    s{id}_{k} [label=\"{}\", shape={shape}];\n",
                                esc(&st.name)
                            ));
                        }
                        for t in &f.transitions {
                            out.push_str(&format!(
                                "    s{id}_{} -> s{id}_{} [label=\"{}\"];\n",
                                t.from,
                                t.to,
                                esc(&self.show_cond(&t.when))
                            ));
                        }
                        out.push_str("  }\n");
                        for (k, st) in f.states.iter().enumerate() {
                            out.push_str(&format!(
                                "  s{id}_{k} -> n{} [style=dotted, arrowhead=none];\n",
                                members[st.member].node
                            ));
                        }
                    }
                }
            }
        }
        out.push_str("}\n");
        out
    }

    pub fn show_cond(&self, c: &Condition) -> String {
        let name = |id: NodeId| self.names[id].clone().unwrap_or_else(|| self.label(id));
        match c {
            Condition::Percept(id) => name(*id),
            Condition::Compare(id, op, v) => format!("{} {} {}", name(*id), op.symbol(), v),
            Condition::Not(a) => format!("not {}", self.show_cond(a)),
            Condition::And(a, b) => format!("({} and {})", self.show_cond(a), self.show_cond(b)),
            Condition::Or(a, b) => format!("({} or {})", self.show_cond(a), self.show_cond(b)),
        }
    }
}

/// Builds an [`Assemblage`], checking each step against the registry.
#[derive(Default)]
pub struct Builder {
    nodes: Vec<Node>,
    names: Vec<Option<String>>,
}

impl Builder {
    pub fn new() -> Builder {
        Builder::default()
    }

    fn describe(&self, id: NodeId) -> String {
        match (&self.names[id], &self.nodes[id]) {
            (Some(n), _) => format!("`{n}`"),
            (None, Node::Schema { spec, .. }) => format!("`{}(...)`", spec.name),
            (None, Node::Coordinator { op, .. }) => format!("an `@{}` assemblage", op.name()),
        }
    }

    fn check_id(&self, id: NodeId) -> Result<(), BuildError> {
        if id < self.nodes.len() {
            Ok(())
        } else {
            Err(BuildError::UnknownNode(id))
        }
    }

    fn push(&mut self, n: Node) -> NodeId {
        self.nodes.push(n);
        self.names.push(None);
        self.nodes.len() - 1
    }

    /// Give a node a name (for trees, conditions and error messages).
    pub fn name(&mut self, id: NodeId, name: &str) -> Result<(), BuildError> {
        self.check_id(id)?;
        self.names[id] = Some(name.to_string());
        Ok(())
    }

    /// Resolve the parameters of `spec` from `(name, value)` pairs, defaults for the rest.
    pub fn resolve_params(
        spec: &SchemaSpec,
        given: &[(&str, f64)],
    ) -> Result<Vec<f64>, BuildError> {
        let mut values = spec.defaults();
        let mut seen = Vec::new();
        for &(name, v) in given {
            let Some((k, p)) = spec.param(name) else {
                let known: Vec<&str> = spec.params.iter().map(|p| p.name).collect();
                return Err(BuildError::UnknownParam {
                    schema: spec.name.into(),
                    param: name.into(),
                    suggestion: registry::suggest(name, known.iter().copied()).map(str::to_string),
                    known: if known.is_empty() {
                        "none".into()
                    } else {
                        known.join(", ")
                    },
                });
            };
            if seen.contains(&k) {
                return Err(BuildError::DuplicateParam {
                    schema: spec.name.into(),
                    param: name.into(),
                });
            }
            seen.push(k);
            p.check(v).map_err(|why| BuildError::BadParam {
                schema: spec.name.into(),
                param: name.into(),
                why,
            })?;
            values[k] = v;
        }
        Ok(values)
    }

    /// A schema instance: `name(inputs..., params...)`. Inputs are embedded perceptual schemas.
    pub fn schema(
        &mut self,
        name: &str,
        inputs: &[NodeId],
        params: &[(&str, f64)],
    ) -> Result<NodeId, BuildError> {
        let Some(spec) = registry::schema(name) else {
            return Err(BuildError::UnknownSchema {
                name: name.into(),
                suggestion: registry::suggest(name, registry::SCHEMAS.iter().map(|s| s.name))
                    .map(str::to_string),
            });
        };
        let values = Self::resolve_params(spec, params)?;
        for &i in inputs {
            self.check_id(i)?;
        }
        let takes = || spec.describe_inputs();
        if inputs.len() > spec.inputs.len() {
            return Err(BuildError::WrongInput {
                schema: spec.name.into(),
                takes: takes(),
                given: format!("{} inputs", inputs.len()),
            });
        }
        for (k, ispec) in spec.inputs.iter().enumerate() {
            match inputs.get(k) {
                None if ispec.required => {
                    return Err(BuildError::MissingInput {
                        schema: spec.name.into(),
                        needed: takes(),
                    })
                }
                None => {}
                Some(&id) => {
                    let given = self.percept_of_node(id);
                    let ok = match (given, ispec.percept) {
                        (Some(_), None) => {
                            matches!(&self.nodes[id], Node::Schema { spec, .. } if spec.class == SchemaClass::Perceptual)
                        }
                        (Some(g), Some(want)) => {
                            g == want
                                && matches!(&self.nodes[id], Node::Schema { spec, .. } if spec.class == SchemaClass::Perceptual)
                        }
                        (None, _) => false,
                    };
                    if !ok {
                        return Err(BuildError::WrongInput {
                            schema: spec.name.into(),
                            takes: takes(),
                            given: self.describe(id),
                        });
                    }
                }
            }
        }
        Ok(self.push(Node::Schema {
            spec,
            params: values,
            inputs: inputs.to_vec(),
        }))
    }

    fn check_members(
        &self,
        op: &str,
        members: &[(NodeId, f64)],
        min: usize,
    ) -> Result<Vec<Member>, BuildError> {
        if members.len() < min {
            return Err(BuildError::BadMembers {
                op: op.into(),
                needed: format!("at least {min} member{}", if min == 1 { "" } else { "s" }),
            });
        }
        members
            .iter()
            .map(|&(node, gain)| {
                self.check_id(node)?;
                if !gain.is_finite() {
                    return Err(BuildError::BadGain { gain });
                }
                if let Node::Schema { spec, .. } = &self.nodes[node] {
                    if spec.class == SchemaClass::Perceptual {
                        return Err(BuildError::NotMotor {
                            what: self.describe(node),
                        });
                    }
                }
                Ok(Member { node, gain })
            })
            .collect()
    }

    /// A coordinator `[@op m1, m2, ...]` with gains: `sum`, `priority` or `max` (use [`Builder::fsa`] for `fsa`).
    pub fn coordinate(
        &mut self,
        op: &str,
        members: &[(NodeId, f64)],
    ) -> Result<NodeId, BuildError> {
        let kind = registry::operator(op).map(|o| o.kind);
        let operator = match kind {
            Some(OperatorKind::Sum) => Operator::Sum,
            Some(OperatorKind::Priority) => Operator::Priority,
            Some(OperatorKind::Max) => Operator::Max,
            Some(OperatorKind::Fsa) => {
                return Err(BuildError::BadMembers {
                    op: "fsa".into(),
                    needed: "states and transitions: build it with Builder::fsa".into(),
                })
            }
            None => {
                return Err(BuildError::UnknownOperator {
                    name: op.into(),
                    suggestion: registry::suggest(op, registry::OPERATORS.iter().map(|o| o.name))
                        .map(|s| format!("@{s}")),
                })
            }
        };
        let members = self.check_members(op, members, 1)?;
        Ok(self.push(Node::Coordinator {
            op: operator,
            members,
        }))
    }

    /// The trivial assemblage `[b]`.
    pub fn trivial(&mut self, member: NodeId) -> Result<NodeId, BuildError> {
        let members = self.check_members("trivial", &[(member, 1.0)], 1)?;
        Ok(self.push(Node::Coordinator {
            op: Operator::Trivial,
            members,
        }))
    }

    /// The percept a node yields: a perceptual schema's own; a motor schema's single embedded one
    /// (null-motor's); a trivial assemblage's member's.
    fn percept_of_node(&self, id: NodeId) -> Option<PerceptType> {
        self.percept_source(id).and_then(|p| match &self.nodes[p] {
            Node::Schema { spec, .. } => spec.output,
            Node::Coordinator { .. } => None,
        })
    }

    /// The perceptual node whose percept `id` yields.
    fn percept_source(&self, id: NodeId) -> Option<NodeId> {
        match self.nodes.get(id)? {
            Node::Schema { spec, inputs, .. } => match spec.class {
                SchemaClass::Perceptual => Some(id),
                SchemaClass::Motor if inputs.len() == 1 => self.percept_source(inputs[0]),
                SchemaClass::Motor => None,
            },
            Node::Coordinator {
                op: Operator::Trivial,
                members,
            } => self.percept_source(members[0].node),
            Node::Coordinator { .. } => None,
        }
    }

    /// Check that every node a condition names yields a percept (the ids are kept, for display;
    /// [`Assemblage::source`] maps them to the perceptual node at run time).
    fn resolve_condition(&self, c: Condition) -> Result<Condition, BuildError> {
        let source = |id: NodeId| -> Result<NodeId, BuildError> {
            self.check_id(id)?;
            self.percept_source(id)
                .map(|_| id)
                .ok_or_else(|| BuildError::NoPercept {
                    what: self.describe(id),
                })
        };
        Ok(match c {
            Condition::Percept(id) => Condition::Percept(source(id)?),
            Condition::Compare(id, op, v) => {
                if !v.is_finite() {
                    return Err(BuildError::Fsa(format!(
                        "comparison with {v}: use a finite number"
                    )));
                }
                Condition::Compare(source(id)?, op, v)
            }
            Condition::Not(a) => Condition::not(self.resolve_condition(*a)?),
            Condition::And(a, b) => {
                Condition::and(self.resolve_condition(*a)?, self.resolve_condition(*b)?)
            }
            Condition::Or(a, b) => {
                Condition::or(self.resolve_condition(*a)?, self.resolve_condition(*b)?)
            }
        })
    }

    /// An FSA coordinator over `members`: `states` maps each state name to the member it runs, `start`
    /// names the start state, and each transition `(from, to, when)` fires on a condition over any
    /// node that yields a percept. Transitions from a state are tried in the order given.
    pub fn fsa(
        &mut self,
        members: &[NodeId],
        states: &[(&str, NodeId)],
        start: &str,
        transitions: Vec<(&str, &str, Condition)>,
    ) -> Result<NodeId, BuildError> {
        let with_gains: Vec<(NodeId, f64)> = members.iter().map(|&m| (m, 1.0)).collect();
        // perceptual-only members (A_dd, A_od) are allowed in an FSA: they feed its conditions
        for &m in members {
            self.check_id(m)?;
        }
        if states.is_empty() {
            return Err(BuildError::Fsa("it has no states".into()));
        }
        if states.len() > MAX_FSA_STATES {
            return Err(BuildError::Fsa(format!(
                "it has {} states; at most {MAX_FSA_STATES} are allowed",
                states.len()
            )));
        }
        let mut fsa_states: Vec<FsaState> = Vec::new();
        for &(name, node) in states {
            if fsa_states.iter().any(|s| s.name == name) {
                return Err(BuildError::Fsa(format!("state `{name}` is defined twice")));
            }
            let Some(member) = members.iter().position(|&m| m == node) else {
                return Err(BuildError::Fsa(format!(
                    "state `{name}` runs {}, which is not a member",
                    self.describe(node)
                )));
            };
            if let Node::Schema { spec, .. } = &self.nodes[node] {
                if spec.class == SchemaClass::Perceptual {
                    return Err(BuildError::NotMotor {
                        what: self.describe(node),
                    });
                }
            }
            fsa_states.push(FsaState {
                name: name.to_string(),
                member,
            });
        }
        let index = |n: &str| -> Result<usize, BuildError> {
            fsa_states.iter().position(|s| s.name == n).ok_or_else(|| {
                let known: Vec<&str> = fsa_states.iter().map(|s| s.name.as_str()).collect();
                BuildError::Fsa(format!(
                    "no state `{n}`{} (states: {})",
                    hint(&registry::suggest(n, known.iter().copied()).map(str::to_string)),
                    known.join(", ")
                ))
            })
        };
        let start = index(start)?;
        let mut ts = Vec::new();
        for (from, to, when) in transitions {
            ts.push(Transition {
                from: index(from)?,
                to: index(to)?,
                when: self.resolve_condition(when)?,
            });
        }
        // every state must be reachable from the start
        let mut seen = vec![false; fsa_states.len()];
        seen[start] = true;
        let mut stack = vec![start];
        while let Some(s) = stack.pop() {
            for t in ts.iter().filter(|t| t.from == s) {
                if !seen[t.to] {
                    seen[t.to] = true;
                    stack.push(t.to);
                }
            }
        }
        if let Some(k) = seen.iter().position(|s| !s) {
            return Err(BuildError::Fsa(format!(
                "state `{}` is unreachable from the start state `{}`",
                fsa_states[k].name, fsa_states[start].name
            )));
        }
        let members = with_gains
            .into_iter()
            .map(|(node, gain)| Member { node, gain })
            .collect();
        let mut outgoing = vec![Vec::new(); fsa_states.len()];
        for (k, t) in ts.iter().enumerate() {
            outgoing[t.from].push(k);
        }
        Ok(self.push(Node::Coordinator {
            op: Operator::Fsa(Fsa {
                states: fsa_states,
                start,
                transitions: ts,
                outgoing,
            }),
            members,
        }))
    }

    /// Finish with `root` as the robot's top-level assemblage.
    pub fn finish(self, root: NodeId) -> Result<Assemblage, BuildError> {
        self.check_id(root)?;
        if let Node::Schema { spec, .. } = &self.nodes[root] {
            if spec.class == SchemaClass::Perceptual {
                return Err(BuildError::NotMotor {
                    what: format!("the root `{}`", spec.name),
                });
            }
        }
        let sources = (0..self.nodes.len())
            .map(|i| self.percept_source(i))
            .collect();
        Ok(Assemblage {
            nodes: self.nodes,
            names: self.names,
            root,
            sources,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_get_suggestions() {
        let mut b = Builder::new();
        let e = b.schema("detect_drt", &[], &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown schema `detect_drt` (did you mean `detect_dirt`?)"
        );
        let e = b.schema("noise", &[], &[("persistance", 3.0)]).unwrap_err();
        assert_eq!(e.to_string(), "`noise` has no parameter `persistance` (did you mean `persistence`?) (its parameters: gain, persistence)");
        let e = b
            .schema("noise", &[], &[("persistence", -3.0)])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "`noise` parameter `persistence` must be in [1, 1000000000] cycles, got -3"
        );
        let e = b.coordinate("summ", &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown operator `@summ` (did you mean `@sum`?)"
        );
    }

    #[test]
    fn perceptual_and_motor_are_not_interchangeable() {
        let mut b = Builder::new();
        let fo = b.schema("find_obstacle", &[], &[]).unwrap();
        let dd = b.schema("detect_dirt", &[], &[]).unwrap();
        let e = b.schema("move_to_goal", &[fo], &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`move_to_goal` takes a goal percept, but was given `find_obstacle(...)`"
        );
        let e = b.schema("move_to_goal", &[], &[]).unwrap_err();
        assert!(e.to_string().contains("needs a goal percept"));
        let e = b.coordinate("sum", &[(dd, 1.0)]).unwrap_err();
        assert!(matches!(e, BuildError::NotMotor { .. }));
        let m = b.schema("move_to_goal", &[dd], &[]).unwrap();
        let e = b.schema("null_motor", &[m], &[]).unwrap_err();
        assert!(matches!(e, BuildError::WrongInput { .. }));
    }

    #[test]
    fn fsa_checks() {
        let mut b = Builder::new();
        let n = b.schema("noise", &[], &[]).unwrap();
        let a = b.coordinate("sum", &[(n, 1.0)]).unwrap();
        let od = b.schema("over_dirt", &[], &[]).unwrap();
        let nm = b.schema("null_motor", &[od], &[]).unwrap();
        let aod = b.trivial(nm).unwrap();
        let e = b
            .fsa(&[a, aod], &[("x", a), ("y", a)], "x", vec![])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "FSA: state `y` is unreachable from the start state `x`"
        );
        let e = b.fsa(&[a, aod], &[("x", a)], "z", vec![]).unwrap_err();
        assert!(e.to_string().contains("no state `z`"));
        let e = b
            .fsa(
                &[a, aod],
                &[("x", a), ("y", a)],
                "x",
                vec![("x", "y", Condition::on(a))],
            )
            .unwrap_err();
        assert!(matches!(e, BuildError::NoPercept { .. }));
        let ok = b
            .fsa(
                &[a, aod],
                &[("x", a), ("y", a)],
                "x",
                vec![("x", "y", Condition::not(Condition::on(aod)))],
            )
            .unwrap();
        let g = b.finish(ok).unwrap();
        assert_eq!(g.top_states(), vec!["x", "y"]);
        let dot = g.to_dot();
        assert!(dot.starts_with("digraph assemblage {") && dot.trim_end().ends_with('}'));
        assert!(dot.contains("shape=doublecircle") && dot.contains("label=\"not "));
    }
}
