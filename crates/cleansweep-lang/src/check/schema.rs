//! A schema call: the schema exists, its embedded perceptual schemas fit, its parameters are known and in range.

use super::{diag, suggest, Checker, Class, Lowered};
use crate::ast::*;
use crate::diagnostics::Span;
use cleansweep_behavior::percept::PerceptType;
use cleansweep_behavior::registry::{self, ParamKind, SchemaClass, SchemaSpec};
use cleansweep_behavior::NodeId;
use std::collections::HashMap;

impl Checker<'_> {
    pub(super) fn call(&mut self, c: &Call) -> Option<Lowered> {
        let name = c.schema.name.as_str();
        let Some(spec) = registry::schema(name) else {
            let fixed = name.replace('-', "_");
            let hint = if registry::schema(&fixed).is_some() {
                format!("schema names use underscores: `{fixed}`")
            } else {
                suggest(name, registry::SCHEMAS.iter().map(|s| s.name))
                    .unwrap_or_else(|| "`cleansweep schemas` lists them".into())
            };
            self.err(diag::e201_unknown_schema(&c.schema, hint));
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
            self.err(diag::e305_too_many_inputs(
                spec.name,
                &takes,
                inputs.len(),
                extra.span(),
                (!spec.inputs.is_empty()).then(|| example_call(spec)),
            ));
            ok = false;
        }
        for (k, ispec) in spec.inputs.iter().enumerate() {
            match (inputs.get(k), c.inputs.get(k)) {
                (None, _) if ispec.required => {
                    self.err(diag::e304_missing_input(
                        spec.name,
                        &takes,
                        ispec
                            .percept
                            .map_or("its perceptual schema".to_string(), a_percept),
                        c.span.clone(),
                        example_call(spec),
                    ));
                    ok = false;
                }
                (Some(Some(l)), Some(ex)) => {
                    if l.class != Class::Perceptual {
                        self.err(diag::e302_action_not_percept(
                            &l.what,
                            spec.name,
                            &takes,
                            ex.span(),
                        ));
                        ok = false;
                    } else if let (Some(want), Some(got)) = (ispec.percept, l.percept) {
                        if want != got {
                            self.err(diag::e303_wrong_percept(
                                spec.name,
                                &takes,
                                &l.what,
                                &a_percept(got),
                                &a_percept(want),
                                ex.span(),
                                example_call(spec),
                            ));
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
                self.err(diag::build_refused(e, c.span.clone()));
                None
            }
        }
    }

    pub(super) fn params(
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
                self.err(diag::e202_unknown_parameter(spec.name, &p.key, hint));
                *ok = false;
                continue;
            };
            if let Some(first) = seen.get(key) {
                self.err(diag::e203_parameter_twice(&p.key, first.clone()));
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
                            self.err(diag::e204_not_a_choice(
                                spec.name,
                                key,
                                choices,
                                w,
                                suggest(&w.name, choices.iter().copied()),
                            ));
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
                    self.err(diag::e204_wrong_kind(
                        spec.name,
                        key,
                        &want,
                        &got,
                        v.span(),
                        format!("{}: {}", key, ps.show(ps.default)),
                    ));
                    *ok = false;
                    None
                }
            };
            if let Some(v) = value {
                if let Err(why) = ps.check(v) {
                    self.err(diag::e205_out_of_range(
                        spec.name,
                        key,
                        &why,
                        p.value.span(),
                        format!("{}: {}", ps.doc, ps.show(ps.default)),
                    ));
                    *ok = false;
                } else {
                    out.push((ps.name, v));
                }
            }
        }
        out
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
