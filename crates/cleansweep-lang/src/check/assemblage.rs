//! A coordinated group: its operator, its members and their gains.

use super::{diag, Checker, Class, Lowered};
use crate::ast::*;
use cleansweep_behavior::assemblage::Energies;
use cleansweep_behavior::registry::{self, OperatorKind};
use cleansweep_behavior::BuildError;

/// The options every coordination operator takes: `@sum(max_speed: 0.3)`.
const OPTIONS: &[&str] = &["max_speed"];
/// The options only `@activation` takes: its energies φ, γ and π (Maes 1989).
const ENERGIES: &[&str] = &["state", "goal", "mean"];

impl Checker<'_> {
    pub(super) fn assemblage(&mut self, a: &Assemblage) -> Option<Lowered> {
        let mut energies = Energies::default();
        let Ok(cap) = self.operator_options(a, &mut energies) else {
            // the options were wrong (reported); the members are still checked
            self.assemblage_members(a, energies);
            return None;
        };
        let lowered = self.assemblage_members(a, energies)?;
        if let Some(v) = cap {
            self.builder.cap_speed(lowered.node, v).ok()?;
        }
        Some(lowered)
    }

    /// The operator's options, checked: `Ok(Some(max_speed))`, `Ok(None)` without a cap, `Err(())` when
    /// one is wrong (reported). `@activation`'s energies go into `energies`.
    fn operator_options(
        &mut self,
        a: &Assemblage,
        energies: &mut Energies,
    ) -> Result<Option<f64>, ()> {
        if a.options.is_empty() {
            return Ok(None);
        }
        let what =
            a.op.as_ref()
                .map_or("the assemblage".to_string(), |o| format!("@{}", o.name));
        let activation = a.op.as_ref().is_some_and(|o| o.name == "activation");
        let mut cap = None;
        let mut ok = true;
        let mut seen: Vec<&Ident> = Vec::new();
        for p in &a.options {
            if let Some(first) = seen.iter().find(|k| k.name == p.key.name) {
                self.err(diag::e203_parameter_twice(&p.key, first.span.clone()));
                ok = false;
                continue;
            }
            seen.push(&p.key);
            let energy = activation && ENERGIES.contains(&p.key.name.as_str());
            if !OPTIONS.contains(&p.key.name.as_str()) && !energy {
                let known: Vec<&str> = if activation {
                    OPTIONS.iter().chain(ENERGIES).copied().collect()
                } else {
                    OPTIONS.to_vec()
                };
                let hint = registry::suggest(&p.key.name, known.iter().copied())
                    .map(|o| format!("did you mean `{o}`?"))
                    .unwrap_or_else(|| {
                        if activation {
                            "`@activation` takes `max_speed`, and its energies `state`, `goal` and `mean`".into()
                        } else if ENERGIES.contains(&p.key.name.as_str()) {
                            format!("`{}` is an energy of `@activation` networks; this operator takes `max_speed` (units per time unit, at most 1)", p.key.name)
                        } else {
                            "an operator takes `max_speed` (units per time unit, at most 1)".into()
                        }
                    });
                self.err(diag::e202_unknown_parameter(&what, &p.key, hint));
                ok = false;
                continue;
            }
            if energy {
                match &p.value {
                    Value::Number(v, _, _) if v.is_finite() && *v > 0.0 && *v <= 1e6 => {
                        match p.key.name.as_str() {
                            "state" => energies.state = *v,
                            "goal" => energies.goal = *v,
                            _ => energies.mean = *v,
                        }
                    }
                    other => {
                        self.err(diag::e205_out_of_range(
                            &what,
                            &p.key.name,
                            "must be a positive number, at most 1000000",
                            other.span(),
                            "Maes's values: `@activation(state: 20, goal: 70, mean: 20)`".into(),
                        ));
                        ok = false;
                    }
                }
                continue;
            }
            match &p.value {
                Value::Number(v, _, _) if *v > 0.0 && *v <= 1.0 => cap = Some(*v),
                Value::Number(v, _, span) => {
                    self.err(diag::e205_out_of_range(
                        &what,
                        "max_speed",
                        &format!("must be in (0, 1] units per time unit, got {v}"),
                        span.clone(),
                        "a careful state moves at most 0.3: `@sum(max_speed: 0.3)`".into(),
                    ));
                    ok = false;
                }
                other => {
                    let got = match other {
                        Value::Bool(b, _) => format!("`{b}`"),
                        Value::Word(w) => format!("the word `{}`", w.name),
                        Value::Number(..) => unreachable!("numbers are matched above"),
                    };
                    self.err(diag::e204_wrong_kind(
                        &what,
                        "max_speed",
                        "a number",
                        &got,
                        other.span(),
                        "`@sum(max_speed: 0.3)`".into(),
                    ));
                    ok = false;
                }
            }
        }
        if ok {
            Ok(cap)
        } else {
            Err(())
        }
    }

    fn assemblage_members(&mut self, a: &Assemblage, energies: Energies) -> Option<Lowered> {
        let op = match &a.op {
            None => None,
            Some(id) => match registry::operator(&id.name) {
                Some(o) => Some(o.kind),
                None => {
                    self.err(diag::e206_unknown_operator(
                        id,
                        registry::suggest(&id.name, registry::OPERATORS.iter().map(|o| o.name))
                            .map(|o| format!("did you mean `@{o}`?"))
                            .unwrap_or_else(|| {
                                "operators: @sum, @priority, @max, @fsa, @activation".into()
                            }),
                    ));
                    for m in &a.members {
                        self.expr(&m.expr);
                    }
                    return None;
                }
            },
        };
        let members: Vec<Option<Lowered>> = a.members.iter().map(|m| self.expr(&m.expr)).collect();
        if a.members.is_empty() {
            self.err(diag::e307_empty(a.span.clone()));
            return None;
        }
        if !matches!(op, Some(OperatorKind::Fsa | OperatorKind::Activation)) {
            if let Some(body) = &a.body {
                self.err(diag::e409_body_without_fsa(
                    body.span.clone(),
                    a.op.as_ref()
                        .map(|o| format!("write `[@fsa ...]` instead of `[@{} ...]`", o.name)),
                ));
                return None;
            }
        }
        let mut ok = members.iter().all(|m| m.is_some());
        match op {
            None => {
                if a.members.len() > 1 {
                    self.err(diag::e306_no_operator(a.members.len(), a.span.clone()));
                    return None;
                }
                if let Some(g) = &a.members[0].gain {
                    self.err(diag::e002_not_allowed(
                        "a trivial assemblage `[b]` takes no gain",
                        g.2.clone(),
                        Some("gains weigh the members of `@sum`, `@priority` and `@max`"),
                    ));
                    return None;
                }
                let m = members[0].clone()?;
                if !self.motor_member(&m, &a.members[0].expr) {
                    return None;
                }
                let node = match self.builder.trivial(m.node) {
                    Ok(node) => node,
                    Err(e @ BuildError::TooDeep { .. }) => {
                        self.err(diag::build_refused(e, a.span.clone()));
                        return None;
                    }
                    Err(_) => return None,
                };
                Some(Lowered {
                    node,
                    class: Class::Motor,
                    percept: m.percept,
                    what: "a trivial assemblage".into(),
                })
            }
            Some(OperatorKind::Fsa) => {
                let Some(body) = &a.body else {
                    self.err(diag::e401_no_states(
                        "an `@fsa` assemblage needs a body of states and transitions",
                        "no `{ ... }` after the members",
                        "add `{ state s = A start  ...  s -> t when A_dd }` after the `]`",
                        a.span.clone(),
                    ));
                    return None;
                };
                for m in &a.members {
                    if let Some(g) = &m.gain {
                        self.err(diag::e002_not_allowed(
                            "the members of an `@fsa` take no gain",
                            g.2.clone(),
                            Some("an FSA runs one member at a time; put gains inside that member"),
                        ));
                        ok = false;
                    }
                }
                for item in &body.items {
                    if let FsaItem::Module { span, .. } | FsaItem::Goal { span, .. } = item {
                        self.err(diag::e412_wrong_item(
                            "modules and goals belong to an `@activation`; an `@fsa` has states and transitions",
                            span.clone(),
                            "declare `state forage = A_f start` and `forage -> acquire when A_dd`, or write `[@activation ...]`",
                        ));
                        ok = false;
                    }
                }
                self.fsa(a, body, &members, ok)
            }
            Some(OperatorKind::Activation) => {
                let Some(body) = &a.body else {
                    self.err(diag::e411_no_modules(a.span.clone()));
                    return None;
                };
                for m in &a.members {
                    if let Some(g) = &m.gain {
                        self.err(diag::e002_not_allowed(
                            "the members of an `@activation` take no gain",
                            g.2.clone(),
                            Some(
                                "a network runs one member at a time; put gains inside that member",
                            ),
                        ));
                        ok = false;
                    }
                }
                self.activation(a, body, &members, energies, ok)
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
                let node = match self.builder.coordinate(name, &list) {
                    Ok(node) => node,
                    Err(e @ BuildError::TooDeep { .. }) => {
                        self.err(diag::build_refused(e, a.span.clone()));
                        return None;
                    }
                    Err(_) => return None,
                };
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
                diag::e301_percept_not_action(
                    format!("{} is a perceptual schema, but an assemblage's members must produce motor output", m.what),
                    e.span(),
                    "to use its percept, wrap it: `null_motor(...)`, as the paper's b6 and b7 do",
                ),
            );
            return false;
        }
        true
    }
}
