//! An FSA: its states, start, transitions and their conditions.

use super::{suggest, Checker, Class, Lowered};
use crate::ast::*;
use crate::diagnostics::{Diagnostic, Span};
use cleansweep_behavior::assemblage::{Cmp, Condition};
use cleansweep_behavior::NodeId;
use std::collections::HashMap;

impl Checker<'_> {
    pub(super) fn fsa(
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

    pub(super) fn condition(&mut self, c: &Cond) -> Option<Condition> {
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

    pub(super) fn percept_ref(&mut self, id: &Ident) -> Option<NodeId> {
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
