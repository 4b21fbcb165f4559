//! An FSA: its states, start, transitions and their conditions.

use super::{diag, suggest, Checker, Class, Lowered};
use crate::ast::*;
use crate::diagnostics::Span;
use cleansweep_behavior::assemblage::{Cmp, Condition};
use cleansweep_behavior::NodeId;
use std::collections::HashMap;

/// Each member's name, if it is written as a name (only named members can be states or modules).
pub(super) fn named_members(a: &Assemblage) -> Vec<Option<&str>> {
    a.members
        .iter()
        .map(|m| match &m.expr {
            Expr::Name(n) => Some(n.name.as_str()),
            _ => None,
        })
        .collect()
}

impl Checker<'_> {
    pub(super) fn fsa(
        &mut self,
        a: &Assemblage,
        body: &FsaBody,
        members: &[Option<Lowered>],
        mut ok: bool,
    ) -> Option<Lowered> {
        // members by name (only named members can be states)
        let member_names = named_members(a);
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
                self.err(diag::e408_state_twice(name, first.clone()));
                ok = false;
                continue;
            }
            state_spans.insert(name.name.clone(), span.clone());
            let Some(k) = self.member_index(&member_names, ("state", &name.name, "@fsa"), member)
            else {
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
        // a line of the body that did not parse may have been the missing state, start or transition:
        // what is missing is not reported beside its syntax error (E401, E402, E404, E405)
        let broken = body.broken;
        if state_spans.is_empty() {
            if broken {
                return None;
            }
            self.err(diag::e401_no_states(
                "this `@fsa` declares no states",
                "no `state NAME = MEMBER` lines",
                "declare each state: `state forage = A_f start`",
                body.span.clone(),
            ));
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
                if !broken {
                    self.err(diag::e402_no_start(&first, span));
                }
                ok = false;
                None
            }
            1 => Some(starts[0].0.clone()),
            _ => {
                self.err(diag::e403_several_starts(
                    starts[1].1.clone(),
                    starts[0].1.clone(),
                ));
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
                    if !broken {
                        self.err(diag::e404_unknown_state(s, hint));
                    }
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
        if !ok || broken {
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
                self.err(diag::e405_unreachable(n, &start, s.clone()));
            }
            return None;
        }
        let max = cleansweep_behavior::assemblage::MAX_FSA_STATES;
        if state_spans.len() > max {
            let mut spans: Vec<&Span> = state_spans.values().collect();
            spans.sort_by_key(|s| s.start);
            self.err(diag::e410_too_many_states(
                state_spans.len(),
                max,
                spans[max].clone(),
            ));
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
                self.err(diag::build_refused(e, a.span.clone()));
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

    /// Which of the members `member` names (by the names in `names`), or `None` after reporting E407
    /// for the state or module `who` = (`"state"`, its name, `"@fsa"`) that runs it.
    pub(super) fn member_index(
        &mut self,
        names: &[Option<&str>],
        who: (&str, &str, &str),
        member: &Ident,
    ) -> Option<usize> {
        let k = names.iter().position(|n| *n == Some(member.name.as_str()));
        if k.is_none() {
            let named: Vec<&str> = names.iter().flatten().copied().collect();
            let hint = suggest(&member.name, named.iter().copied())
                .unwrap_or_else(|| format!("the members: {}", named.join(", ")));
            let (kind, name, op) = who;
            self.err(diag::e407_not_a_member_of(kind, name, op, member, hint));
        }
        k
    }

    pub(super) fn percept_ref(&mut self, id: &Ident) -> Option<NodeId> {
        let l = self.reference(id)?;
        if l.percept.is_none() {
            self.err(diag::e406_no_percept(id, &l.what));
            return None;
        }
        Some(l.node)
    }
}
