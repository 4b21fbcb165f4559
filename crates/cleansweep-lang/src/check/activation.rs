//! An activation network: its modules (member, preconditions, effects), its goals and its energies.

use super::{diag, suggest, Checker, Class, Lowered};
use crate::ast::*;
use crate::diagnostics::Span;
use cleansweep_behavior::assemblage::{Energies, ModuleSpec, Proposition, MAX_MODULES};
use cleansweep_behavior::NodeId;
use std::collections::HashMap;

impl Checker<'_> {
    pub(super) fn activation(
        &mut self,
        a: &Assemblage,
        body: &FsaBody,
        members: &[Option<Lowered>],
        energies: Energies,
        mut ok: bool,
    ) -> Option<Lowered> {
        let member_names = super::fsa::named_members(a);
        // goals first: a name that no statement defines is a goal no percept reports (`goal clean`)
        let mut goals: Vec<Proposition> = Vec::new();
        let mut goal_words: Vec<String> = Vec::new();
        for item in &body.items {
            match item {
                FsaItem::Goal { goal, .. } => match goal {
                    Cond::Name(id) if !self.defs.contains_key(id.name.as_str()) => {
                        goal_words.push(id.name.clone());
                        goals.push(Proposition::Goal(id.name.clone()));
                    }
                    c => match self.literal(c) {
                        Some(p) => goals.push(p),
                        None => ok = false,
                    },
                },
                FsaItem::State { span, .. } | FsaItem::Transition { span, .. } => {
                    self.err(diag::e412_wrong_item(
                        "states and transitions belong to an `@fsa`; an `@activation` has modules and goals",
                        span.clone(),
                        "declare `module forage = A_f when not A_dd adds A_dd` and `goal clean`",
                    ));
                    ok = false;
                }
                FsaItem::Module { .. } => {}
            }
        }
        let mut modules: Vec<(String, NodeId, Vec<Proposition>, Vec<Proposition>)> = Vec::new();
        let mut spans: HashMap<String, Span> = HashMap::new();
        let mut first_module: Option<Span> = None;
        for item in &body.items {
            let FsaItem::Module {
                name,
                member,
                when,
                adds,
                span,
            } = item
            else {
                continue;
            };
            first_module.get_or_insert_with(|| span.clone());
            if let Some(first) = spans.get(&name.name) {
                self.err(diag::e408_twice("module", name, first.clone()));
                ok = false;
                continue;
            }
            spans.insert(name.name.clone(), span.clone());
            let Some(k) =
                self.member_index(&member_names, ("module", &name.name, "@activation"), member)
            else {
                ok = false;
                continue;
            };
            let mut pre = Vec::new();
            if let Some(w) = when {
                for c in conjuncts(w) {
                    if let Cond::Or(..) = c {
                        self.err(diag::e413_or_in_precondition(crate::parser::cond_span(c)));
                        ok = false;
                        continue;
                    }
                    match self.literal(c) {
                        Some(p) => pre.push(p),
                        None => ok = false,
                    }
                }
            }
            let mut effects = Vec::new();
            for c in adds {
                match c {
                    Cond::Name(id) if goal_words.contains(&id.name) => {
                        effects.push(Proposition::Goal(id.name.clone()))
                    }
                    Cond::Name(id) if !self.defs.contains_key(id.name.as_str()) => {
                        let mut known: Vec<&str> = goal_words.iter().map(String::as_str).collect();
                        known.extend(self.file.stmts.iter().map(|s| s.name.name.as_str()));
                        let hint = suggest(&id.name, known).unwrap_or_else(|| {
                            format!(
                                "if it is what the network is for, declare it: `goal {}`",
                                id.name
                            )
                        });
                        self.err(diag::e414_no_such_proposition(id, hint));
                        ok = false;
                    }
                    c => match self.literal(c) {
                        Some(p) => effects.push(p),
                        None => ok = false,
                    },
                }
            }
            if let Some(m) = &members[k] {
                if !self.motor_member(m, &a.members[k].expr) {
                    ok = false;
                    continue;
                }
                modules.push((name.name.clone(), m.node, pre, effects));
            }
        }
        let Some(first_module) = first_module else {
            self.err(diag::e411_no_modules(body.span.clone()));
            return None;
        };
        if spans.len() > MAX_MODULES {
            self.err(diag::e002_not_allowed(
                format!(
                    "this `@activation` has {} modules; at most {MAX_MODULES} are allowed",
                    spans.len()
                ),
                body.span.clone(),
                Some("nest networks: a module may run an `@activation` of its own"),
            ));
            return None;
        }
        if goals.is_empty() && ok {
            self.err(diag::e415_goal(
                "this `@activation` has no goal",
                body.span.clone(),
                "name what the network is for, and have a module achieve it: `goal clean` and `module vacuum = A_v when A_od adds clean`",
            ));
            return None;
        }
        if !ok {
            return None;
        }
        // every goal has a module that achieves it
        for (k, g) in goals.iter().enumerate() {
            if !modules.iter().any(|m| m.3.contains(g)) {
                let span = body
                    .items
                    .iter()
                    .filter(|i| matches!(i, FsaItem::Goal { .. }))
                    .nth(k)
                    .map_or(first_module.clone(), |i| i.span());
                let name = match g {
                    Proposition::Goal(n) => n.clone(),
                    Proposition::Sensed(_) => "this goal".into(),
                };
                self.err(diag::e415_goal(
                    &format!("no module achieves the goal `{name}`"),
                    span,
                    &format!("add `adds {name}` to the module that brings it about"),
                ));
                return None;
            }
        }
        let ids: Vec<NodeId> = members
            .iter()
            .map(|m| m.as_ref().expect("checked").node)
            .collect();
        let specs: Vec<ModuleSpec<'_>> = modules
            .iter()
            .map(|(n, node, pre, adds)| ModuleSpec {
                name: n,
                node: *node,
                pre: pre.clone(),
                adds: adds.clone(),
            })
            .collect();
        match self.builder.activation(&ids, specs, goals, energies) {
            Ok(node) => Some(Lowered {
                node,
                class: Class::Motor,
                percept: None,
                what: "an `@activation` assemblage".into(),
            }),
            Err(e) => {
                self.err(diag::build_refused(e, a.span.clone()));
                None
            }
        }
    }

    /// A sensed proposition: a condition without `or` (`A_dd`, `not A_od`, `battery < 0.2`).
    fn literal(&mut self, c: &Cond) -> Option<Proposition> {
        self.condition(c).map(Proposition::Sensed)
    }
}

/// The conjuncts of a precondition: `A and not B and (C)` is `[A, not B, C]`.
fn conjuncts(c: &Cond) -> Vec<&Cond> {
    match c {
        Cond::And(a, b) => {
            let mut v = conjuncts(a);
            v.extend(conjuncts(b));
            v
        }
        Cond::Paren(inner, _) if matches!(**inner, Cond::And(..)) => conjuncts(inner),
        other => vec![other],
    }
}
