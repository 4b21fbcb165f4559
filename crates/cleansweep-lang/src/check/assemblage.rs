//! A coordinated group: its operator, its members and their gains.

use super::{Checker, Class, Lowered};
use crate::ast::*;
use crate::diagnostics::Diagnostic;
use cleansweep_behavior::registry::{self, OperatorKind};

impl Checker<'_> {
    pub(super) fn assemblage(&mut self, a: &Assemblage) -> Option<Lowered> {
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

    pub(super) fn motor_member(&mut self, m: &Lowered, e: &Expr) -> bool {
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
}
