//! Name resolution, checking against the registry, and lowering to the assemblage graph.
//!
//! Every statement is lowered once, on first use (so a named schema instance used in several
//! assemblages is one node with one memory, as `b1` is in the paper). A statement or expression that
//! failed is "poisoned": it yields `None`, and whatever uses it reports nothing more about it, so one
//! mistake gives one diagnostic. All statements are checked, used or not, and every error is kept.
//!
//! The checks live beside what they check: [`schema`] (a schema call and its parameters),
//! [`assemblage`] (a coordinated group and its members), [`fsa`] (states, transitions, conditions),
//! [`activation`] (an activation network's modules and goals).

mod activation;
mod assemblage;
mod diag;
mod fsa;
mod schema;

use crate::ast::*;
use crate::diagnostics::Diagnostic;
use cleansweep_behavior::assemblage::MAX_DEPTH;
use cleansweep_behavior::percept::PerceptType;
use cleansweep_behavior::registry::{self};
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
    /// Whether names nested past [`MAX_DEPTH`] statements deep were reported (E104, once a file).
    names_too_deep: bool,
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
            names_too_deep: false,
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
                self.err(diag::e102_defined_twice(&s.name, first_span));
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
            // a statement that did not parse may have been the assemblage: its syntax error says enough
            if file.broken.is_empty() {
                let span = file.stmts.last().map_or(0..0, |s| s.span.clone());
                self.err(diag::e501_nothing_to_run(span));
            }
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
                self.err(diag::e301_percept_not_action(
                    format!("`{root_name}` is a perceptual schema, but the robot needs a motor output to run"),
                    s.value.span(),
                    "run an assemblage, e.g. `main = [@sum ...]`",
                ));
            } else if self.diags.is_empty() {
                let b = std::mem::take(&mut self.builder);
                match b.finish(l.node) {
                    Ok(g) => graph = Some(g),
                    Err(e) => {
                        let span = file.stmts[root].span.clone();
                        self.err(diag::e002_internal(e, span));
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
            // in definition order, so that ties between suggestions always resolve the same way
            let names: Vec<&str> = self
                .file
                .stmts
                .iter()
                .map(|s| s.name.name.as_str())
                .collect();
            let hint = suggest(&id.name, names).or_else(|| {
                let fixed = id.name.replace('-', "_");
                registry::schema(&fixed)
                    .is_some()
                    .then(|| format!("`{}` is a schema: call it, `{fixed}()`", id.name))
            });
            let d = diag::e101_undefined(id, hint);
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
            self.err(diag::e103_cycle(
                id,
                &names,
                self.file.stmts[k].name.span.clone(),
            ));
            return None;
        }
        if self.stack.len() >= MAX_DEPTH && matches!(self.visit[k], Visit::No) {
            // each statement lowered inside another is a level of the checker's own recursion; the
            // statement is poisoned, and a file of such chains is told once
            if !self.names_too_deep {
                self.names_too_deep = true;
                self.err(diag::e104_too_deep(self.stack.len() + 1, id.span.clone()));
            }
            self.visit[k] = Visit::Done(None);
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
}
