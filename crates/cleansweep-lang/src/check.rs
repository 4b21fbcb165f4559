//! Name resolution, checking against the registry, and lowering to the assemblage graph.
//!
//! Every statement is lowered once, on first use (so a named schema instance used in several
//! assemblages is one node with one memory, as `b1` is in the paper). A statement or expression that
//! failed is "poisoned": it yields `None`, and whatever uses it reports nothing more about it, so one
//! mistake gives one diagnostic. All statements are checked, used or not, and every error is kept.

use crate::ast::*;
use crate::diagnostics::{Diagnostic, Span};
use cleansweep_behavior::assemblage::{Cmp, Condition};
use cleansweep_behavior::percept::PerceptType;
use cleansweep_behavior::registry::{self, OperatorKind, ParamKind, SchemaClass, SchemaSpec};
use cleansweep_behavior::{Builder, NodeId};
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Class {
    Perceptual,
    Motor,
}

#[derive(Clone, Debug)]
struct Lowered {
    node: NodeId,
    class: Class,
    /// The percept this yields, if any (a perceptual schema's, null-motor's, a trivial assemblage's).
    percept: Option<PerceptType>,
    /// How to name it in a message.
    what: String,
}

#[derive(Clone)]
enum Visit {
    No,
    InProgress,
    Done(Option<Lowered>),
}

pub struct Checker<'a> {
    file: &'a File,
    defs: HashMap<&'a str, usize>,
    visit: Vec<Visit>,
    stack: Vec<usize>,
    builder: Builder,
    pub diags: Vec<Diagnostic>,
}

fn suggest<'b>(wrong: &str, names: impl IntoIterator<Item = &'b str>) -> Option<String> {
    registry::suggest(wrong, names).map(|s| format!("did you mean `{s}`?"))
}

impl<'a> Checker<'a> {
    pub fn new(file: &'a File) -> Checker<'a> {
        Checker {
            file,
            defs: HashMap::new(),
            visit: vec![Visit::No; file.stmts.len()],
            stack: Vec::new(),
            builder: Builder::new(),
            diags: Vec::new(),
        }
    }

    fn err(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Check every statement and build the graph rooted at `main` (or the last assemblage).
    pub fn run(
        mut self,
    ) -> (
        Option<cleansweep_behavior::Assemblage>,
        Option<String>,
        Vec<Diagnostic>,
    ) {
        let file = self.file;
        for (k, s) in file.stmts.iter().enumerate() {
            if let Some(&first) = self.defs.get(s.name.name.as_str()) {
                let first_span = file.stmts[first].name.span.clone();
                self.err(
                    Diagnostic::error(
                        "E102",
                        format!("`{}` is defined twice", s.name.name),
                        s.name.span.clone(),
                    )
                    .with_label("defined again here")
                    .with_note(first_span, "first defined here")
                    .with_hint("give each statement its own name"),
                );
            } else {
                self.defs.insert(s.name.name.as_str(), k);
            }
        }
        for k in 0..file.stmts.len() {
            if self.defs.get(file.stmts[k].name.name.as_str()) == Some(&k) {
                self.stmt(k);
            }
        }
        let root = self.defs.get("main").copied().or_else(|| {
            file.stmts
                .iter()
                .rposition(|s| matches!(s.value, Expr::Assemblage(_)))
        });
        let Some(root) = root else {
            let span = file.stmts.last().map_or(0..0, |s| s.span.clone());
            self.err(
                Diagnostic::error("E501", "nothing to run: the file defines no assemblage", span)
                    .with_hint("the robot runs the assemblage named `main`, or else the last one defined, e.g. `main = [@sum b1, b2]`"),
            );
            return (None, None, self.diags);
        };
        let root_name = file.stmts[root].name.name.clone();
        let lowered = match &self.visit[root] {
            Visit::Done(l) => l.clone(),
            _ => None,
        };
        let mut graph = None;
        if let Some(l) = lowered {
            if l.class == Class::Perceptual {
                let s = &file.stmts[root];
                self.err(
                    Diagnostic::error("E301", format!("`{root_name}` is a perceptual schema, but the robot needs a motor output to run"), s.value.span())
                        .with_label("yields a percept, not an action")
                        .with_hint("run an assemblage, e.g. `main = [@sum ...]`"),
                );
            } else if self.diags.is_empty() {
                let b = std::mem::take(&mut self.builder);
                match b.finish(l.node) {
                    Ok(g) => graph = Some(g),
                    Err(e) => {
                        let span = file.stmts[root].span.clone();
                        self.err(Diagnostic::error(
                            "E002",
                            format!("internal check failed: {e}"),
                            span,
                        ));
                    }
                }
            }
        }
        if !self.diags.is_empty() {
            graph = None;
        }
        (graph, Some(root_name), self.diags)
    }

    fn stmt(&mut self, k: usize) -> Option<Lowered> {
        match &self.visit[k] {
            Visit::Done(l) => return l.clone(),
            Visit::InProgress => return None, // reported by the reference that closed the cycle
            Visit::No => {}
        }
        self.visit[k] = Visit::InProgress;
        self.stack.push(k);
        let s = &self.file.stmts[k];
        let mut l = self.expr(&s.value);
        if let Some(l) = &mut l {
            let _ = self.builder.name(l.node, &s.name.name);
            l.what = format!("`{}`", s.name.name);
        }
        self.stack.pop();
        self.visit[k] = Visit::Done(l.clone());
        l
    }

    fn reference(&mut self, id: &Ident) -> Option<Lowered> {
        if !self.defs.contains_key(id.name.as_str())
            && self.file.broken.iter().any(|b| b.name == id.name)
        {
            return None; // its statement has a syntax error, reported already
        }
        let Some(&k) = self.defs.get(id.name.as_str()) else {
            let mut d = Diagnostic::error(
                "E101",
                format!("`{}` is not defined", id.name),
                id.span.clone(),
            )
            .with_label("not defined in this file");
            // in definition order, so that ties between suggestions always resolve the same way
            let names: Vec<&str> = self
                .file
                .stmts
                .iter()
                .map(|s| s.name.name.as_str())
                .collect();
            if let Some(h) = suggest(&id.name, names) {
                d = d.with_hint(h);
            } else if registry::schema(&id.name.replace('-', "_")).is_some() {
                d = d.with_hint(format!(
                    "`{}` is a schema: call it, `{}()`",
                    id.name,
                    id.name.replace('-', "_")
                ));
            }
            self.err(d);
            return None;
        };
        if matches!(self.visit[k], Visit::InProgress) {
            let from = self.stack.iter().position(|&s| s == k).unwrap_or(0);
            let mut names: Vec<String> = self.stack[from..]
                .iter()
                .map(|&s| format!("`{}`", self.file.stmts[s].name.name))
                .collect();
            names.push(format!("`{}`", id.name));
            self.err(
                Diagnostic::error(
                    "E103",
                    format!("reference cycle: {}", names.join(" -> ")),
                    id.span.clone(),
                )
                .with_label("refers back to a statement that is still being defined")
                .with_note(
                    self.file.stmts[k].name.span.clone(),
                    "the cycle starts here",
                )
                .with_hint("an assemblage cannot contain itself; break the cycle"),
            );
            return None;
        }
        self.stmt(k)
    }

    fn expr(&mut self, e: &Expr) -> Option<Lowered> {
        match e {
            Expr::Name(id) => self.reference(id),
            Expr::Call(c) => self.call(c),
            Expr::Assemblage(a) => self.assemblage(a),
        }
    }

    fn call(&mut self, c: &Call) -> Option<Lowered> {
        let name = c.schema.name.as_str();
        let Some(spec) = registry::schema(name) else {
            let mut d = Diagnostic::error(
                "E201",
                format!("unknown schema `{name}`"),
                c.schema.span.clone(),
            )
            .with_label("no schema of this name");
            let fixed = name.replace('-', "_");
            if registry::schema(&fixed).is_some() {
                d = d.with_hint(format!("schema names use underscores: `{fixed}`"));
            } else if let Some(h) = suggest(name, registry::SCHEMAS.iter().map(|s| s.name)) {
                d = d.with_hint(h);
            } else {
                d = d.with_hint("`cleansweep schemas` lists them");
            }
            self.err(d);
            // still check the inputs, for their own errors
            for i in &c.inputs {
                self.expr(i);
            }
            return None;
        };
        let mut ok = true;
        let inputs: Vec<Option<Lowered>> = c.inputs.iter().map(|i| self.expr(i)).collect();
        let params = self.params(spec, &c.params, &mut ok);
        let takes = spec.describe_inputs();
        if inputs.len() > spec.inputs.len() {
            let extra = &c.inputs[spec.inputs.len()];
            self.err(
                Diagnostic::error(
                    "E305",
                    format!(
                        "`{}` takes {takes}, but was given {} input{}",
                        spec.name,
                        inputs.len(),
                        if inputs.len() == 1 { "" } else { "s" }
                    ),
                    extra.span(),
                )
                .with_label("one input too many")
                .with_hint_opt(
                    (!spec.inputs.is_empty()).then(|| format!("write `{}`", example_call(spec))),
                ),
            );
            ok = false;
        }
        for (k, ispec) in spec.inputs.iter().enumerate() {
            match (inputs.get(k), c.inputs.get(k)) {
                (None, _) if ispec.required => {
                    self.err(
                        Diagnostic::error(
                            "E304",
                            format!("`{}` needs {takes}", spec.name),
                            c.span.clone(),
                        )
                        .with_label(format!(
                            "missing {}",
                            ispec
                                .percept
                                .map_or("its perceptual schema".to_string(), a_percept)
                        ))
                        .with_hint(format!("write `{}`", example_call(spec))),
                    );
                    ok = false;
                }
                (Some(Some(l)), Some(ex)) => {
                    if l.class != Class::Perceptual {
                        self.err(
                            Diagnostic::error("E302", format!("{} produces a motor output, but `{}` embeds a perceptual schema here", l.what, spec.name), ex.span())
                                .with_label("a motor output, not a percept")
                                .with_hint(format!("`{}` takes {takes}", spec.name)),
                        );
                        ok = false;
                    } else if let (Some(want), Some(got)) = (ispec.percept, l.percept) {
                        if want != got {
                            self.err(
                                Diagnostic::error(
                                    "E303",
                                    format!(
                                        "`{}` takes {takes}, but {} reports {}",
                                        spec.name,
                                        l.what,
                                        a_percept(got)
                                    ),
                                    ex.span(),
                                )
                                .with_label(format!(
                                    "{}; {} is needed",
                                    a_percept(got),
                                    a_percept(want)
                                ))
                                .with_hint(format!("write `{}`", example_call(spec))),
                            );
                            ok = false;
                        }
                    }
                }
                (Some(None), _) => ok = false,
                _ => {}
            }
        }
        if !ok {
            return None;
        }
        let ids: Vec<NodeId> = inputs
            .iter()
            .map(|l| l.as_ref().expect("checked").node)
            .collect();
        let ps: Vec<(&str, f64)> = params.iter().map(|(k, v)| (*k, *v)).collect();
        match self.builder.schema(spec.name, &ids, &ps) {
            Ok(node) => {
                let percept = match spec.class {
                    SchemaClass::Perceptual => spec.output,
                    SchemaClass::Motor if ids.len() == 1 => {
                        inputs[0].as_ref().and_then(|l| l.percept)
                    }
                    SchemaClass::Motor => None,
                };
                Some(Lowered {
                    node,
                    class: if spec.class == SchemaClass::Perceptual {
                        Class::Perceptual
                    } else {
                        Class::Motor
                    },
                    percept,
                    what: format!("`{}(...)`", spec.name),
                })
            }
            Err(e) => {
                self.err(Diagnostic::error(
                    "E002",
                    format!("internal check failed: {e}"),
                    c.span.clone(),
                ));
                None
            }
        }
    }

    fn params(
        &mut self,
        spec: &'static SchemaSpec,
        given: &[Param],
        ok: &mut bool,
    ) -> Vec<(&'static str, f64)> {
        let mut out: Vec<(&'static str, f64)> = Vec::new();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for p in given {
            let key = p.key.name.as_str();
            let Some((_, ps)) = spec.param(key) else {
                let known: Vec<&str> = spec.params.iter().map(|p| p.name).collect();
                let list = if known.is_empty() {
                    "it takes none".to_string()
                } else {
                    format!("its parameters: {}", known.join(", "))
                };
                let hint = suggest(key, known.iter().copied())
                    .map(|h| format!("{h} ({list})"))
                    .unwrap_or(list);
                self.err(
                    Diagnostic::error(
                        "E202",
                        format!("`{}` has no parameter `{key}`", spec.name),
                        p.key.span.clone(),
                    )
                    .with_label("unknown parameter")
                    .with_hint(hint),
                );
                *ok = false;
                continue;
            };
            if let Some(first) = seen.get(key) {
                self.err(
                    Diagnostic::error(
                        "E203",
                        format!("parameter `{key}` is given twice"),
                        p.key.span.clone(),
                    )
                    .with_label("given again here")
                    .with_note(first.clone(), "first given here"),
                );
                *ok = false;
                continue;
            }
            seen.insert(key, p.key.span.clone());
            let value = match (&p.value, ps.kind) {
                (Value::Number(v, _, _), ParamKind::Real | ParamKind::Int) => Some(*v),
                (Value::Bool(b, _), ParamKind::Bool) => Some(f64::from(u8::from(*b))),
                (Value::Word(w), ParamKind::Choice(choices)) => {
                    match choices.iter().position(|c| *c == w.name) {
                        Some(i) => Some(i as f64),
                        None => {
                            self.err(
                                Diagnostic::error(
                                    "E204",
                                    format!(
                                        "`{}` parameter `{key}` must be one of {}, got `{}`",
                                        spec.name,
                                        choices.join(", "),
                                        w.name
                                    ),
                                    w.span.clone(),
                                )
                                .with_label("not one of the choices")
                                .with_hint_opt(suggest(&w.name, choices.iter().copied())),
                            );
                            *ok = false;
                            None
                        }
                    }
                }
                (v, kind) => {
                    let want = match kind {
                        ParamKind::Real => "a number".to_string(),
                        ParamKind::Int => "a whole number".to_string(),
                        ParamKind::Bool => "`true` or `false`".to_string(),
                        ParamKind::Choice(c) => format!("one of {}", c.join(", ")),
                    };
                    let got = match v {
                        Value::Number(_, t, _) => format!("the number `{t}`"),
                        Value::Bool(b, _) => format!("`{b}`"),
                        Value::Word(w) => format!("the word `{}`", w.name),
                    };
                    self.err(
                        Diagnostic::error(
                            "E204",
                            format!(
                                "`{}` parameter `{key}` must be {want}, got {got}",
                                spec.name
                            ),
                            v.span(),
                        )
                        .with_label(format!("expected {want}"))
                        .with_hint(format!(
                            "{}: {}",
                            key,
                            ps.show(ps.default)
                        )),
                    );
                    *ok = false;
                    None
                }
            };
            if let Some(v) = value {
                if let Err(why) = ps.check(v) {
                    self.err(
                        Diagnostic::error(
                            "E205",
                            format!("`{}` parameter `{key}` {why}", spec.name),
                            p.value.span(),
                        )
                        .with_label("out of range")
                        .with_hint(format!(
                            "{}: {}",
                            ps.doc,
                            ps.show(ps.default)
                        )),
                    );
                    *ok = false;
                } else {
                    out.push((ps.name, v));
                }
            }
        }
        out
    }

    fn assemblage(&mut self, a: &Assemblage) -> Option<Lowered> {
        let op = match &a.op {
            None => None,
            Some(id) => match registry::operator(&id.name) {
                Some(o) => Some(o.kind),
                None => {
                    self.err(
                        Diagnostic::error(
                            "E206",
                            format!("unknown operator `@{}`", id.name),
                            id.span.clone(),
                        )
                        .with_label("no operator of this name")
                        .with_hint(
                            registry::suggest(&id.name, registry::OPERATORS.iter().map(|o| o.name))
                                .map(|o| format!("did you mean `@{o}`?"))
                                .unwrap_or_else(|| "operators: @sum, @priority, @max, @fsa".into()),
                        ),
                    );
                    for m in &a.members {
                        self.expr(&m.expr);
                    }
                    return None;
                }
            },
        };
        let members: Vec<Option<Lowered>> = a.members.iter().map(|m| self.expr(&m.expr)).collect();
        if a.members.is_empty() {
            self.err(
                Diagnostic::error("E307", "an empty assemblage", a.span.clone())
                    .with_label("no members")
                    .with_hint(
                        "an assemblage coordinates one or more members: `[b1]` or `[@sum b1, b2]`",
                    ),
            );
            return None;
        }
        if op != Some(OperatorKind::Fsa) {
            if let Some(body) = &a.body {
                self.err(
                    Diagnostic::error(
                        "E409",
                        "only an `@fsa` assemblage has a body of states and transitions",
                        body.span.clone(),
                    )
                    .with_label("a state and transition body")
                    .with_hint_opt(
                        a.op.as_ref()
                            .map(|o| format!("write `[@fsa ...]` instead of `[@{} ...]`", o.name)),
                    ),
                );
                return None;
            }
        }
        let mut ok = members.iter().all(|m| m.is_some());
        match op {
            None => {
                if a.members.len() > 1 {
                    self.err(
                        Diagnostic::error("E306", format!("an assemblage of {} members needs a coordination operator", a.members.len()), a.span.clone())
                            .with_label("no operator")
                            .with_hint("name one first: `[@sum ...]`, `[@priority ...]`, `[@max ...]` or `[@fsa ...] { ... }`"),
                    );
                    return None;
                }
                if let Some(g) = &a.members[0].gain {
                    self.err(
                        Diagnostic::error(
                            "E002",
                            "a trivial assemblage `[b]` takes no gain",
                            g.2.clone(),
                        )
                        .with_hint("gains weigh the members of `@sum`, `@priority` and `@max`"),
                    );
                    return None;
                }
                let m = members[0].clone()?;
                if !self.motor_member(&m, &a.members[0].expr) {
                    return None;
                }
                let node = self.builder.trivial(m.node).ok()?;
                Some(Lowered {
                    node,
                    class: Class::Motor,
                    percept: m.percept,
                    what: "a trivial assemblage".into(),
                })
            }
            Some(OperatorKind::Fsa) => {
                let Some(body) = &a.body else {
                    self.err(
                        Diagnostic::error(
                            "E401",
                            "an `@fsa` assemblage needs a body of states and transitions",
                            a.span.clone(),
                        )
                        .with_label("no `{ ... }` after the members")
                        .with_hint(
                            "add `{ state s = A start  ...  s -> t when A_dd }` after the `]`",
                        ),
                    );
                    return None;
                };
                for m in &a.members {
                    if let Some(g) = &m.gain {
                        self.err(
                            Diagnostic::error(
                                "E002",
                                "the members of an `@fsa` take no gain",
                                g.2.clone(),
                            )
                            .with_hint(
                                "an FSA runs one member at a time; put gains inside that member",
                            ),
                        );
                        ok = false;
                    }
                }
                self.fsa(a, body, &members, ok)
            }
            Some(kind) => {
                let mut list = Vec::new();
                for (m, am) in members.iter().zip(&a.members) {
                    let Some(m) = m else { continue };
                    if !self.motor_member(m, &am.expr) {
                        ok = false;
                    }
                    list.push((m.node, am.gain.as_ref().map_or(1.0, |g| g.0)));
                }
                if !ok {
                    return None;
                }
                let name = match kind {
                    OperatorKind::Sum => "sum",
                    OperatorKind::Priority => "priority",
                    _ => "max",
                };
                let node = self.builder.coordinate(name, &list).ok()?;
                Some(Lowered {
                    node,
                    class: Class::Motor,
                    percept: None,
                    what: format!("an `@{name}` assemblage"),
                })
            }
        }
    }

    fn motor_member(&mut self, m: &Lowered, e: &Expr) -> bool {
        if m.class == Class::Perceptual {
            self.err(
                Diagnostic::error("E301", format!("{} is a perceptual schema, but an assemblage's members must produce motor output", m.what), e.span())
                    .with_label("yields a percept, not an action")
                    .with_hint("to use its percept, wrap it: `null_motor(...)`, as the paper's b6 and b7 do"),
            );
            return false;
        }
        true
    }

    fn fsa(
        &mut self,
        a: &Assemblage,
        body: &FsaBody,
        members: &[Option<Lowered>],
        mut ok: bool,
    ) -> Option<Lowered> {
        // members by name (only named members can be states)
        let member_names: Vec<Option<&str>> = a
            .members
            .iter()
            .map(|m| {
                if let Expr::Name(n) = &m.expr {
                    Some(n.name.as_str())
                } else {
                    None
                }
            })
            .collect();
        let mut states: Vec<(String, NodeId, Span)> = Vec::new();
        let mut starts: Vec<(String, Span)> = Vec::new();
        let mut state_spans: HashMap<String, Span> = HashMap::new();
        for item in &body.items {
            let FsaItem::State {
                name,
                member,
                start,
                span,
            } = item
            else {
                continue;
            };
            if let Some(first) = state_spans.get(&name.name) {
                self.err(
                    Diagnostic::error(
                        "E408",
                        format!("state `{}` is defined twice", name.name),
                        name.span.clone(),
                    )
                    .with_label("defined again here")
                    .with_note(first.clone(), "first defined here"),
                );
                ok = false;
                continue;
            }
            state_spans.insert(name.name.clone(), span.clone());
            let Some(k) = member_names
                .iter()
                .position(|n| *n == Some(member.name.as_str()))
            else {
                let named: Vec<&str> = member_names.iter().flatten().copied().collect();
                let hint = suggest(&member.name, named.iter().copied())
                    .unwrap_or_else(|| format!("the FSA's members: {}", named.join(", ")));
                self.err(
                    Diagnostic::error(
                        "E407",
                        format!(
                            "state `{}` runs `{}`, which is not a member of this `@fsa`",
                            name.name, member.name
                        ),
                        member.span.clone(),
                    )
                    .with_label("not among the members in `[@fsa ...]`")
                    .with_hint(hint),
                );
                ok = false;
                continue;
            };
            if let Some(m) = &members[k] {
                if !self.motor_member(m, &a.members[k].expr) {
                    ok = false;
                    continue;
                }
                states.push((name.name.clone(), m.node, span.clone()));
            }
            if let Some(s) = start {
                starts.push((name.name.clone(), s.clone()));
            }
        }
        if state_spans.is_empty() {
            self.err(
                Diagnostic::error("E401", "this `@fsa` declares no states", body.span.clone())
                    .with_label("no `state NAME = MEMBER` lines")
                    .with_hint("declare each state: `state forage = A_f start`"),
            );
            return None;
        }
        let start = match starts.len() {
            0 => {
                let first_state = body.items.iter().find_map(|i| {
                    if let FsaItem::State { name, span, .. } = i {
                        Some((name.name.clone(), span.clone()))
                    } else {
                        None
                    }
                });
                let (first, span) = first_state.unwrap_or_else(|| ("s".into(), body.span.clone()));
                self.err(
                    Diagnostic::error("E402", "this `@fsa` has no start state", span)
                        .with_label("no state is marked `start`")
                        .with_hint(format!(
                            "mark the state to begin in: `state {first} = ... start`"
                        )),
                );
                ok = false;
                None
            }
            1 => Some(starts[0].0.clone()),
            _ => {
                let mut d = Diagnostic::error(
                    "E403",
                    "this `@fsa` has several start states",
                    starts[1].1.clone(),
                )
                .with_label("a second `start`");
                d = d
                    .with_note(starts[0].1.clone(), "the first `start`")
                    .with_hint("an FSA starts in exactly one state");
                self.err(d);
                ok = false;
                None
            }
        };
        let mut transitions: Vec<(String, String, Condition)> = Vec::new();
        let mut names: Vec<String> = state_spans.keys().cloned().collect();
        names.sort_by_key(|n| state_spans[n].start);
        for item in &body.items {
            let FsaItem::Transition { from, to, when, .. } = item else {
                continue;
            };
            let mut good = true;
            for s in [from, to] {
                if !state_spans.contains_key(&s.name) {
                    let hint =
                        suggest(&s.name, names.iter().map(String::as_str)).unwrap_or_else(|| {
                            let mut n = names.clone();
                            n.sort();
                            format!("the states: {}", n.join(", "))
                        });
                    self.err(
                        Diagnostic::error(
                            "E404",
                            format!("no state `{}` in this `@fsa`", s.name),
                            s.span.clone(),
                        )
                        .with_label("unknown state")
                        .with_hint(hint),
                    );
                    good = false;
                }
            }
            let cond = self.condition(when);
            match (good, cond) {
                (true, Some(c)) => transitions.push((from.name.clone(), to.name.clone(), c)),
                _ => ok = false,
            }
        }
        let start = start?;
        if !ok {
            return None;
        }
        // reachability, reported at the state's declaration
        let mut seen = vec![start.clone()];
        let mut frontier = vec![start.clone()];
        while let Some(s) = frontier.pop() {
            for (f, t, _) in &transitions {
                if *f == s && !seen.contains(t) {
                    seen.push(t.clone());
                    frontier.push(t.clone());
                }
            }
        }
        let mut unreachable: Vec<(&String, &Span)> = state_spans
            .iter()
            .filter(|(n, _)| !seen.contains(n))
            .collect();
        unreachable.sort_by_key(|(_, s)| s.start);
        if !unreachable.is_empty() {
            for (n, s) in unreachable {
                self.err(
                    Diagnostic::error(
                        "E405",
                        format!("state `{n}` is unreachable from the start state `{start}`"),
                        s.clone(),
                    )
                    .with_label("no transition leads here")
                    .with_hint(format!(
                        "add a transition such as `{start} -> {n} when ...`, or remove the state"
                    )),
                );
            }
            return None;
        }
        let max = cleansweep_behavior::assemblage::MAX_FSA_STATES;
        if state_spans.len() > max {
            let mut spans: Vec<&Span> = state_spans.values().collect();
            spans.sort_by_key(|s| s.start);
            self.err(
                Diagnostic::error(
                    "E410",
                    format!(
                        "this `@fsa` has {} states; at most {max} are allowed",
                        state_spans.len()
                    ),
                    spans[max].clone(),
                )
                .with_label(format!("state number {}", max + 1))
                .with_hint(
                    "split the behavior into nested FSAs: a state may run an `@fsa` of its own",
                ),
            );
            return None;
        }
        let ids: Vec<NodeId> = members
            .iter()
            .map(|m| m.as_ref().expect("checked").node)
            .collect();
        let st: Vec<(&str, NodeId)> = states.iter().map(|(n, id, _)| (n.as_str(), *id)).collect();
        let ts: Vec<(&str, &str, Condition)> = transitions
            .iter()
            .map(|(f, t, c)| (f.as_str(), t.as_str(), c.clone()))
            .collect();
        match self.builder.fsa(&ids, &st, &start, ts) {
            Ok(node) => Some(Lowered {
                node,
                class: Class::Motor,
                percept: None,
                what: "an `@fsa` assemblage".into(),
            }),
            Err(e) => {
                self.err(Diagnostic::error(
                    "E002",
                    format!("internal check failed: {e}"),
                    a.span.clone(),
                ));
                None
            }
        }
    }

    fn condition(&mut self, c: &Cond) -> Option<Condition> {
        match c {
            Cond::Name(id) => self.percept_ref(id).map(Condition::Percept),
            Cond::Compare {
                name, op, value, ..
            } => {
                let node = self.percept_ref(name)?;
                let cmp = match op {
                    CmpOp::Lt => Cmp::Lt,
                    CmpOp::Le => Cmp::Le,
                    CmpOp::Gt => Cmp::Gt,
                    CmpOp::Ge => Cmp::Ge,
                    CmpOp::Eq => Cmp::Eq,
                    CmpOp::Ne => Cmp::Ne,
                };
                Some(Condition::Compare(node, cmp, *value))
            }
            Cond::Not(inner, _) => self.condition(inner).map(Condition::not),
            Cond::Paren(inner, _) => self.condition(inner),
            Cond::And(a, b) => {
                let (x, y) = (self.condition(a), self.condition(b));
                Some(Condition::and(x?, y?))
            }
            Cond::Or(a, b) => {
                let (x, y) = (self.condition(a), self.condition(b));
                Some(Condition::or(x?, y?))
            }
        }
    }

    fn percept_ref(&mut self, id: &Ident) -> Option<NodeId> {
        let l = self.reference(id)?;
        if l.percept.is_none() {
            self.err(
                Diagnostic::error("E406", format!("the condition uses `{}`, which yields no percept", id.name), id.span.clone())
                    .with_label(format!("{} produces only motor output", l.what))
                    .with_hint("conditions test percepts: a perceptual schema, or a `null_motor(...)` assemblage such as `A_dd = [null_motor(detect_dirt())]`"),
            );
            return None;
        }
        Some(l.node)
    }
}

fn a_percept(p: PerceptType) -> String {
    p.with_article()
}

fn example_call(spec: &SchemaSpec) -> String {
    let inputs: Vec<&str> = spec
        .inputs
        .iter()
        .filter(|i| i.required)
        .map(|i| match i.percept {
            Some(PerceptType::Obstacles) => "find_obstacle()",
            Some(PerceptType::Goal) => "detect_dirt()",
            Some(PerceptType::Flag) => "over_dirt()",
            Some(PerceptType::Heading) => "detect_current_heading()",
            Some(PerceptType::Team) => "hear_team()",
            None => "detect_dirt()",
        })
        .collect();
    format!("{}({})", spec.name, inputs.join(", "))
}
