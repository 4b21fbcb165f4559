//! The canonical layout: one statement per line, `key: value` parameters, `gain*member`, FSA bodies
//! indented by two spaces, at most one blank line between statements (kept where the source had one).
//! Comments are kept: a comment before a statement (or FSA line) stays before it, one at the end of a
//! line stays at its end, and one inside an expression moves to just before its statement. Numbers keep
//! the text they were written with. Formatting a formatted file changes nothing.

use crate::ast::*;
use crate::diagnostics::{Diagnostic, Span};

/// The canonical text of `src`, or its syntax errors.
pub fn format(src: &str) -> Result<String, Vec<Diagnostic>> {
    let (toks, mut diags) = crate::lexer::lex(src);
    let (file, pd) = crate::parser::parse(&toks);
    diags.extend(pd);
    if !diags.is_empty() {
        return Err(diags);
    }
    Ok(Printer {
        src,
        comments: &file.comments,
        used: vec![false; file.comments.len()],
        out: String::new(),
    }
    .file(&file))
}

struct Printer<'a> {
    src: &'a str,
    comments: &'a [(Span, String)],
    used: Vec<bool>,
    out: String,
}

fn line_end(src: &str, at: usize) -> usize {
    src[at.min(src.len())..]
        .find('\n')
        .map_or(src.len(), |k| at + k)
}

impl Printer<'_> {
    /// Whether the source has an empty line between byte offsets `a` and `b`.
    fn blank_between(&self, a: usize, b: usize) -> bool {
        if a >= b {
            return false;
        }
        let mut blank = false;
        for line in self.src[a..b].split('\n').skip(1) {
            if line.trim().is_empty() {
                blank = true;
            }
        }
        // the last piece is the start of the line at b, not a full line
        blank && self.src[a..b].matches('\n').count() >= 2
    }

    /// Unused comments that start before `pos`, in order.
    fn take_before(&mut self, pos: usize) -> Vec<usize> {
        let mut v = Vec::new();
        for (k, (s, _)) in self.comments.iter().enumerate() {
            if !self.used[k] && s.start < pos {
                self.used[k] = true;
                v.push(k);
            }
        }
        v
    }

    /// The unused comment on the same line after `end`, if any.
    fn take_trailing(&mut self, end: usize) -> Option<String> {
        let eol = line_end(self.src, end);
        for (k, (s, c)) in self.comments.iter().enumerate() {
            if !self.used[k] && s.start >= end && s.start <= eol {
                self.used[k] = true;
                return Some(c.clone());
            }
        }
        None
    }

    fn file(mut self, f: &File) -> String {
        let mut prev_end: Option<usize> = None;
        for s in &f.stmts {
            let leading = self.take_before(s.span.start);
            let first_pos = leading
                .first()
                .map_or(s.span.start, |&k| self.comments[k].0.start);
            if let Some(pe) = prev_end {
                if self.blank_between(pe, first_pos) {
                    self.out.push('\n');
                }
            }
            self.comment_block(&leading, s.span.start, "");
            // comments inside the statement's expression move up, before it
            let inner: Vec<usize> = (0..self.comments.len())
                .filter(|&k| {
                    !self.used[k]
                        && self.comments[k].0.start > s.span.start
                        && self.comments[k].0.start < s.span.end
                        && !self.in_fsa_body(s, k)
                })
                .collect();
            for k in inner {
                self.used[k] = true;
                let c = self.comments[k].1.clone();
                self.out.push_str(&c);
                self.out.push('\n');
            }
            self.out.push_str(&s.name.name);
            self.out.push_str(" = ");
            self.expr(&s.value, 0);
            let end = s.span.end;
            if let Some(c) = self.take_trailing(end) {
                self.out.push_str("  ");
                self.out.push_str(&c);
            }
            self.out.push('\n');
            prev_end = Some(line_end(self.src, end));
        }
        let rest = self.take_before(usize::MAX);
        if !rest.is_empty() {
            if let Some(pe) = prev_end {
                if self.blank_between(pe, self.comments[rest[0]].0.start) {
                    self.out.push('\n');
                }
            }
            for k in rest {
                let c = self.comments[k].1.clone();
                self.out.push_str(&c);
                self.out.push('\n');
            }
        }
        self.out
    }

    /// Leading comments, one per line, keeping a blank line where the source had one between them or
    /// between the last of them and what follows at `next`.
    fn comment_block(&mut self, ks: &[usize], next: usize, pad: &str) {
        for (n, &k) in ks.iter().enumerate() {
            if n > 0
                && self.blank_between(
                    line_end(self.src, self.comments[ks[n - 1]].0.end),
                    self.comments[k].0.start,
                )
            {
                self.out.push('\n');
            }
            let c = self.comments[k].1.clone();
            self.out.push_str(pad);
            self.out.push_str(&c);
            self.out.push('\n');
        }
        if let Some(&last) = ks.last() {
            if self.blank_between(line_end(self.src, self.comments[last].0.end), next) {
                self.out.push('\n');
            }
        }
    }

    fn in_fsa_body(&self, s: &Stmt, k: usize) -> bool {
        let pos = self.comments[k].0.start;
        fn find(e: &Expr, pos: usize) -> bool {
            match e {
                Expr::Assemblage(a) => {
                    a.body
                        .as_ref()
                        .is_some_and(|b| b.span.start < pos && pos < b.span.end)
                        || a.members.iter().any(|m| find(&m.expr, pos))
                }
                Expr::Call(c) => c.inputs.iter().any(|i| find(i, pos)),
                Expr::Name(_) => false,
            }
        }
        find(&s.value, pos)
    }

    fn expr(&mut self, e: &Expr, indent: usize) {
        match e {
            Expr::Name(n) => self.out.push_str(&n.name),
            Expr::Call(c) => {
                self.out.push_str(&c.schema.name);
                self.out.push('(');
                let mut first = true;
                for i in &c.inputs {
                    if !first {
                        self.out.push_str(", ");
                    }
                    first = false;
                    self.expr(i, indent);
                }
                for p in &c.params {
                    if !first {
                        self.out.push_str(", ");
                    }
                    first = false;
                    self.out.push_str(&p.key.name);
                    self.out.push_str(": ");
                    self.value(&p.value);
                }
                self.out.push(')');
            }
            Expr::Assemblage(a) => {
                self.out.push('[');
                if let Some(op) = &a.op {
                    self.out.push('@');
                    self.out.push_str(&op.name);
                    if !a.options.is_empty() {
                        self.out.push('(');
                        for (k, p) in a.options.iter().enumerate() {
                            if k > 0 {
                                self.out.push_str(", ");
                            }
                            self.out.push_str(&p.key.name);
                            self.out.push_str(": ");
                            self.value(&p.value);
                        }
                        self.out.push(')');
                    }
                    self.out.push(' ');
                }
                for (k, m) in a.members.iter().enumerate() {
                    if k > 0 {
                        self.out.push_str(", ");
                    }
                    if let Some((_, t, _)) = &m.gain {
                        self.out.push_str(t);
                        self.out.push('*');
                    }
                    self.expr(&m.expr, indent);
                }
                self.out.push(']');
                if let Some(b) = &a.body {
                    self.body(b, indent + 1);
                }
            }
        }
    }

    fn value(&mut self, v: &Value) {
        match v {
            Value::Number(_, t, _) => self.out.push_str(t),
            Value::Bool(b, _) => self.out.push_str(if *b { "true" } else { "false" }),
            Value::Word(w) => self.out.push_str(&w.name),
        }
    }

    fn body(&mut self, b: &FsaBody, indent: usize) {
        let pad = "  ".repeat(indent);
        self.out.push_str(" {");
        if let Some(c) = self.take_trailing(b.span.start + 1) {
            self.out.push_str("  ");
            self.out.push_str(&c);
        }
        self.out.push('\n');
        let mut prev_end: Option<usize> = None;
        for item in &b.items {
            let span = item.span();
            let leading = self.take_before(span.start);
            let first_pos = leading
                .first()
                .map_or(span.start, |&k| self.comments[k].0.start);
            if let Some(pe) = prev_end {
                if self.blank_between(pe, first_pos) {
                    self.out.push('\n');
                }
            }
            self.comment_block(&leading, span.start, &pad);
            self.out.push_str(&pad);
            match item {
                FsaItem::State {
                    name,
                    member,
                    start,
                    ..
                } => {
                    self.out
                        .push_str(&format!("state {} = {}", name.name, member.name));
                    if start.is_some() {
                        self.out.push_str(" start");
                    }
                }
                FsaItem::Transition { from, to, when, .. } => {
                    self.out
                        .push_str(&format!("{} -> {} when ", from.name, to.name));
                    self.cond(when);
                }
                FsaItem::Module {
                    name,
                    member,
                    when,
                    adds,
                    ..
                } => {
                    self.out
                        .push_str(&format!("module {} = {}", name.name, member.name));
                    if let Some(w) = when {
                        self.out.push_str(" when ");
                        self.cond(w);
                    }
                    for (k, a) in adds.iter().enumerate() {
                        self.out.push_str(if k == 0 { " adds " } else { ", " });
                        self.cond(a);
                    }
                }
                FsaItem::Goal { goal, .. } => {
                    self.out.push_str("goal ");
                    self.cond(goal);
                }
            }
            if let Some(c) = self.take_trailing(span.end) {
                self.out.push_str("  ");
                self.out.push_str(&c);
            }
            self.out.push('\n');
            prev_end = Some(line_end(self.src, span.end));
        }
        // comments before the closing brace
        let closing = self.take_before(b.span.end);
        for k in closing {
            let c = self.comments[k].1.clone();
            self.out.push_str(&pad);
            self.out.push_str(&c);
            self.out.push('\n');
        }
        self.out.push_str(&"  ".repeat(indent - 1));
        self.out.push('}');
    }

    fn cond(&mut self, c: &Cond) {
        match c {
            Cond::Name(n) => self.out.push_str(&n.name),
            Cond::Compare { name, op, text, .. } => {
                self.out
                    .push_str(&format!("{} {} {}", name.name, op.symbol(), text))
            }
            Cond::Not(inner, _) => {
                self.out.push_str("not ");
                self.cond(inner);
            }
            Cond::And(a, b) => {
                self.cond(a);
                self.out.push_str(" and ");
                self.cond(b);
            }
            Cond::Or(a, b) => {
                self.cond(a);
                self.out.push_str(" or ");
                self.cond(b);
            }
            Cond::Paren(inner, _) => {
                self.out.push('(');
                self.cond(inner);
                self.out.push(')');
            }
        }
    }
}
