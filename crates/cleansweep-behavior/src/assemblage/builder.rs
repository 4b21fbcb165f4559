//! The builder: the only way to make an [`Assemblage`], checked step by step against the registry.

use super::*;
use crate::registry::{self, SchemaClass};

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
    #[error("activation network: {0}")]
    Activation(String),
    #[error("no node {0} in this graph")]
    UnknownNode(NodeId),
    #[error("{what} nests {depth} deep; at most {} levels are allowed", MAX_DEPTH)]
    TooDeep { what: String, depth: usize },
}

/// Add `k` to `list` unless it is there already.
fn push_once(list: &mut Vec<usize>, k: usize) {
    if !list.contains(&k) {
        list.push(k);
    }
}

fn hint(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

/// One module of an activation network, as [`Builder::activation`] takes it.
#[derive(Clone, Debug)]
pub struct ModuleSpec<'a> {
    pub name: &'a str,
    /// The member it runs.
    pub node: NodeId,
    /// Its preconditions: sensed propositions, all of which must hold for it to run.
    pub pre: Vec<Proposition>,
    /// What it makes true (sensed propositions, or goals).
    pub adds: Vec<Proposition>,
}

/// Builds an [`Assemblage`], checking each step against the registry.
#[derive(Default)]
pub struct Builder {
    nodes: Vec<Node>,
    names: Vec<Option<String>>,
    caps: Vec<Option<f64>>,
    /// Per node, how deep it nests ([`MAX_DEPTH`]): a node's inputs and members are built before it.
    depths: Vec<usize>,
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

    /// A coordinator's member, a state or a module must produce motor output, not be a perceptual schema.
    fn check_motor(&self, id: NodeId) -> Result<(), BuildError> {
        match &self.nodes[id] {
            Node::Schema { spec, .. } if spec.class == SchemaClass::Perceptual => {
                Err(BuildError::NotMotor {
                    what: self.describe(id),
                })
            }
            _ => Ok(()),
        }
    }

    fn check_id(&self, id: NodeId) -> Result<(), BuildError> {
        if id < self.nodes.len() {
            Ok(())
        } else {
            Err(BuildError::UnknownNode(id))
        }
    }

    /// How deep `n` would nest: one more than the deepest of its inputs and members, and of the nodes its
    /// conditions name (at their depth in the condition).
    fn depth_of(&self, n: &Node) -> usize {
        let below = |id: NodeId| self.depths[id];
        let conditions = |cs: &mut dyn Iterator<Item = &Condition>| {
            cs.flat_map(|c| c.named_nodes())
                .map(|(id, d)| below(id) + d)
                .max()
                .unwrap_or(0)
        };
        1 + match n {
            Node::Schema { inputs, .. } => inputs.iter().map(|&i| below(i)).max().unwrap_or(0),
            Node::Coordinator { op, members } => {
                let m = members.iter().map(|m| below(m.node)).max().unwrap_or(0);
                let c = match op {
                    Operator::Fsa(f) => conditions(&mut f.transitions.iter().map(|t| &t.when)),
                    Operator::Activation(a) => {
                        conditions(&mut a.propositions.iter().filter_map(|p| match p {
                            Proposition::Sensed(c) => Some(c),
                            Proposition::Goal(_) => None,
                        }))
                    }
                    _ => 0,
                };
                m.max(c)
            }
        }
    }

    /// Add a node, unless it would nest deeper than [`MAX_DEPTH`].
    fn push(&mut self, n: Node) -> Result<NodeId, BuildError> {
        let depth = self.depth_of(&n);
        if depth > MAX_DEPTH {
            let what = match &n {
                Node::Schema { spec, .. } => format!("`{}(...)`", spec.name),
                Node::Coordinator { op, .. } => format!("an `@{}` assemblage", op.name()),
            };
            return Err(BuildError::TooDeep { what, depth });
        }
        self.nodes.push(n);
        self.names.push(None);
        self.caps.push(None);
        self.depths.push(depth);
        Ok(self.nodes.len() - 1)
    }

    /// How deep the node `id` nests (1 for a schema without inputs).
    pub fn depth(&self, id: NodeId) -> Option<usize> {
        self.depths.get(id).copied()
    }

    /// Cap the speed of what a coordinated assemblage commands: its output vector is clipped to
    /// `max_speed` units per time unit (a careful operating state; the robot's own maximum is 1).
    pub fn cap_speed(&mut self, id: NodeId, max_speed: f64) -> Result<(), BuildError> {
        self.check_id(id)?;
        if !matches!(self.nodes[id], Node::Coordinator { .. }) {
            return Err(BuildError::BadParam {
                schema: self.describe(id),
                param: "max_speed".into(),
                why: "caps an assemblage's speed; this is a schema".into(),
            });
        }
        if !(max_speed > 0.0 && max_speed <= 1.0) {
            return Err(BuildError::BadParam {
                schema: self.describe(id),
                param: "max_speed".into(),
                why: format!("must be in (0, 1] units per time unit, got {max_speed}"),
            });
        }
        self.caps[id] = Some(max_speed);
        Ok(())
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
        self.push(Node::Schema {
            spec,
            params: values,
            inputs: inputs.to_vec(),
        })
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
                self.check_motor(node)?;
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
            Some(OperatorKind::Activation) => {
                return Err(BuildError::BadMembers {
                    op: "activation".into(),
                    needed: "modules and goals: build it with Builder::activation".into(),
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
        self.push(Node::Coordinator {
            op: operator,
            members,
        })
    }

    /// The trivial assemblage `[b]`.
    pub fn trivial(&mut self, member: NodeId) -> Result<NodeId, BuildError> {
        let members = self.check_members("trivial", &[(member, 1.0)], 1)?;
        self.push(Node::Coordinator {
            op: Operator::Trivial,
            members,
        })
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
            self.check_motor(node)?;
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
        self.push(Node::Coordinator {
            op: Operator::Fsa(Fsa {
                states: fsa_states,
                start,
                transitions: ts,
                outgoing,
            }),
            members,
        })
    }

    /// An activation network over `members` (Maes 1989): each module runs one member, is executable when
    /// its preconditions (sensed propositions) hold, and makes its effects true; `goals` inject energy into
    /// the modules that achieve them.
    pub fn activation(
        &mut self,
        members: &[NodeId],
        modules: Vec<ModuleSpec<'_>>,
        goals: Vec<Proposition>,
        energies: Energies,
    ) -> Result<NodeId, BuildError> {
        let bad = |m: String| Err(BuildError::Activation(m));
        for &m in members {
            self.check_id(m)?;
        }
        if modules.is_empty() {
            return bad("it has no modules".into());
        }
        if modules.len() > MAX_MODULES {
            return bad(format!(
                "it has {} modules; at most {MAX_MODULES} are allowed",
                modules.len()
            ));
        }
        if goals.is_empty() {
            return bad("it has no goal: name one, e.g. `goal clean`".into());
        }
        for (what, v) in [
            ("state", energies.state),
            ("goal", energies.goal),
            ("mean", energies.mean),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!("`{what}` must be a positive number, got {v}"));
            }
        }
        let mut propositions: Vec<Proposition> = Vec::new();
        let mut intern = |b: &Builder, p: Proposition| -> Result<usize, BuildError> {
            let p = match p {
                Proposition::Sensed(c) => Proposition::Sensed(b.resolve_condition(c)?),
                g => g,
            };
            Ok(match propositions.iter().position(|q| *q == p) {
                Some(k) => k,
                None => {
                    propositions.push(p);
                    propositions.len() - 1
                }
            })
        };
        let mut out: Vec<Module> = Vec::new();
        for m in modules {
            if out.iter().any(|o| o.name == m.name) {
                return bad(format!("module `{}` is defined twice", m.name));
            }
            let Some(member) = members.iter().position(|&x| x == m.node) else {
                return bad(format!(
                    "module `{}` runs {}, which is not a member",
                    m.name,
                    self.describe(m.node)
                ));
            };
            self.check_motor(m.node)?;
            let mut pre = Vec::new();
            for p in m.pre {
                if let Proposition::Goal(g) = &p {
                    return bad(format!(
                        "module `{}` needs `{g}`, which no percept reports: a precondition must be sensed",
                        m.name
                    ));
                }
                push_once(&mut pre, intern(self, p)?);
            }
            let mut adds = Vec::new();
            for p in m.adds {
                push_once(&mut adds, intern(self, p)?);
            }
            out.push(Module {
                name: m.name.to_string(),
                member,
                pre,
                adds,
            });
        }
        let mut goal_ids = Vec::new();
        for g in goals {
            push_once(&mut goal_ids, intern(self, g)?);
        }
        if propositions.len() > 64 {
            return bad(format!(
                "it names {} propositions; at most 64 are allowed",
                propositions.len()
            ));
        }
        for (k, p) in propositions.iter().enumerate() {
            if let Proposition::Goal(g) = p {
                if !goal_ids.contains(&k) {
                    return bad(format!(
                        "`{g}` is neither a percept nor a goal of this network"
                    ));
                }
            }
        }
        for &g in &goal_ids {
            if !out.iter().any(|m| m.adds.contains(&g)) {
                let name = match &propositions[g] {
                    Proposition::Goal(n) => n.clone(),
                    Proposition::Sensed(c) => format!("{c:?}"),
                };
                return bad(format!("no module achieves the goal `{name}`"));
            }
        }
        // per proposition, the modules whose preconditions (or effects) name it
        let modules_naming = |list: fn(&Module) -> &Vec<usize>| -> Vec<Vec<usize>> {
            (0..propositions.len())
                .map(|p| {
                    (0..out.len())
                        .filter(|&m| list(&out[m]).contains(&p))
                        .collect()
                })
                .collect()
        };
        let needed_by = modules_naming(|m| &m.pre);
        let achieved_by = modules_naming(|m| &m.adds);
        let members = members
            .iter()
            .map(|&node| Member { node, gain: 1.0 })
            .collect();
        self.push(Node::Coordinator {
            op: Operator::Activation(Activation {
                modules: out,
                propositions,
                goals: goal_ids,
                energies,
                needed_by,
                achieved_by,
            }),
            members,
        })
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
            caps: self.caps,
            root,
            sources,
            mind_slots: Default::default(),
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

    /// A graph may nest [`MAX_DEPTH`] levels and no more: through members, and through the nodes its
    /// conditions name at their depth in the condition.
    #[test]
    fn nesting_past_the_bound_is_refused() {
        let mut b = Builder::new();
        let noise = b.schema("noise", &[], &[]).unwrap();
        let mut top = noise;
        for level in 2..=MAX_DEPTH {
            top = b.trivial(top).unwrap();
            assert_eq!(b.depth(top), Some(level));
        }
        let e = b.trivial(top).unwrap_err();
        assert_eq!(
            e,
            BuildError::TooDeep {
                what: "an `@trivial` assemblage".into(),
                depth: MAX_DEPTH + 1
            }
        );
        assert!(e.to_string().contains("at most 256 levels"), "{e}");
        // a condition's `not`s count: a percept named under 252 of them passes, under 256 does not
        let mut b = Builder::new();
        let dd = b.schema("detect_dirt", &[], &[]).unwrap();
        let seen = b.schema("null_motor", &[dd], &[]).unwrap();
        let wander = b.schema("noise", &[], &[]).unwrap();
        let fsa = |b: &mut Builder, nots: usize| {
            let mut when = Condition::on(seen);
            for _ in 0..nots {
                when = Condition::not(when);
            }
            let states = [("a", wander), ("b", wander)];
            b.fsa(&[wander, seen], &states, "a", vec![("a", "b", when)])
        };
        assert!(fsa(&mut b, MAX_DEPTH - 4).is_ok());
        assert!(matches!(
            fsa(&mut b, MAX_DEPTH),
            Err(BuildError::TooDeep { .. })
        ));
    }
}
