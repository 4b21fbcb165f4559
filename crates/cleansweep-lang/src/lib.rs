//! # cleansweep-lang
//!
//! The behavior language: the paper's grammar `A -> [@op A1, ..., An]` as text.
//!
//! - [`lexer`]: text to tokens with byte spans (comments kept).
//! - [`parser`]: tokens to the syntax tree ([`ast`]), with recovery at statement ends.
//! - [`check`]: names resolved, everything checked against the engine's registry, lowered through the
//!   same [`cleansweep_behavior::Builder`] the Rust and Python APIs use.
//! - [`diagnostics`]: errors as data (code, message, span, label, hint), rendered in the compiler style.
//! - [`fmt`]: the canonical layout.
//! - [`task`]: the paper's task, `behaviors/vacuum.sweep` compiled with the task's named parameters.
//! - [`fuzz`]: a seeded generator and mutator of inputs, to show that no input panics or hangs.
//!
//! ```
//! let src = "b2 = noise(persistence: 10)\nmain = [@sum 0.5*b2, vacuum_dirt()]\n";
//! let c = cleansweep_lang::compile(src);
//! assert!(c.diagnostics.is_empty());
//! assert_eq!(c.root.as_deref(), Some("main"));
//! ```

pub mod ast;
pub mod check;
pub mod diagnostics;
pub mod fmt;
pub mod fuzz;
pub mod lexer;
pub mod parser;
pub mod task;

pub use diagnostics::{render, render_all, Diagnostic, Record, Severity};
pub use fmt::format;
pub use task::paper_task;

use cleansweep_behavior::Assemblage;

/// The result of compiling a file: the graph when there were no errors, and every diagnostic.
pub struct Compiled {
    pub graph: Option<Assemblage>,
    /// The name of the statement the robot runs.
    pub root: Option<String>,
    /// Sorted by position in the file.
    pub diagnostics: Vec<Diagnostic>,
}

/// Lex, parse, check and lower `src`.
pub fn compile(src: &str) -> Compiled {
    compile_with(src, &[]).0
}

/// [`compile`] with parameter overrides by path, and the paths that matched nothing:
/// `STMT.param` sets a parameter of the schema statement `STMT` (`b1.sphere`, `dd.range`);
/// `ASSEM.MEMBER.gain` sets the gain of member `MEMBER` in the assemblage statement `ASSEM`
/// (`A_f.b2.gain`). Overridden values are checked like written ones.
pub fn compile_with(src: &str, overrides: &[(String, f64)]) -> (Compiled, Vec<String>) {
    let (toks, mut diags) = lexer::lex(src);
    let (mut file, pd) = parser::parse(&toks);
    diags.extend(pd);
    let unused = apply_overrides(&mut file, overrides);
    let (graph, root, cd) = check::Checker::new(&file).run();
    diags.extend(cd);
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    let graph = if diags.iter().any(|d| d.severity == Severity::Error) {
        None
    } else {
        graph
    };
    (
        Compiled {
            graph,
            root,
            diagnostics: diags,
        },
        unused,
    )
}

/// Every override path a file offers: `STMT.param` for each parameter of each schema statement, and
/// `ASSEM.MEMBER.gain` for each named member of each assemblage statement.
pub fn override_paths(src: &str) -> Vec<String> {
    let (toks, _) = lexer::lex(src);
    let (file, _) = parser::parse(&toks);
    let mut out = Vec::new();
    for s in &file.stmts {
        match &s.value {
            ast::Expr::Call(c) => {
                if let Some(spec) = cleansweep_behavior::registry::schema(&c.schema.name) {
                    out.extend(
                        spec.params
                            .iter()
                            .map(|p| format!("{}.{}", s.name.name, p.name)),
                    );
                }
            }
            ast::Expr::Assemblage(a) => {
                for m in &a.members {
                    if let ast::Expr::Name(n) = &m.expr {
                        out.push(format!("{}.{}.gain", s.name.name, n.name));
                    }
                }
            }
            ast::Expr::Name(_) => {}
        }
    }
    out
}

/// An override's number as the parameter is written: `true`/`false` for a switch (1/0), the choice's
/// name for a choice (its index); anything else stays a number, to be checked like a written one.
fn override_value(
    spec: &cleansweep_behavior::registry::ParamSpec,
    v: f64,
    text: &str,
    span: std::ops::Range<usize>,
) -> ast::Value {
    use cleansweep_behavior::registry::ParamKind;
    match spec.kind {
        ParamKind::Bool if v == 0.0 || v == 1.0 => ast::Value::Bool(v == 1.0, span),
        ParamKind::Choice(names) if v.fract() == 0.0 && v >= 0.0 && (v as usize) < names.len() => {
            ast::Value::Word(ast::Ident {
                name: names[v as usize].to_string(),
                span,
            })
        }
        _ => ast::Value::Number(v, text.to_string(), span),
    }
}

fn apply_overrides(file: &mut ast::File, overrides: &[(String, f64)]) -> Vec<String> {
    let mut unused = Vec::new();
    for (path, v) in overrides {
        let parts: Vec<&str> = path.split('.').collect();
        let text = format!("{v}");
        let mut hit = false;
        for s in file.stmts.iter_mut().filter(|s| s.name.name == parts[0]) {
            match (&mut s.value, parts.len()) {
                (ast::Expr::Call(c), 2) => {
                    let span = c.schema.span.clone();
                    let key = parts[1];
                    let Some((_, spec)) = cleansweep_behavior::registry::schema(&c.schema.name)
                        .and_then(|spec| spec.param(key))
                    else {
                        continue;
                    };
                    let at = c
                        .params
                        .iter()
                        .find(|p| p.key.name == key)
                        .map_or(span.clone(), |p| p.value.span());
                    let value = override_value(spec, *v, &text, at);
                    match c.params.iter_mut().find(|p| p.key.name == key) {
                        Some(p) => p.value = value,
                        None => c.params.push(ast::Param {
                            key: ast::Ident {
                                name: key.to_string(),
                                span: span.clone(),
                            },
                            value,
                        }),
                    }
                    hit = true;
                }
                (ast::Expr::Assemblage(a), 3) if parts[2] == "gain" => {
                    for m in a.members.iter_mut() {
                        if matches!(&m.expr, ast::Expr::Name(n) if n.name == parts[1]) {
                            let span = m.span.start..m.span.start;
                            m.gain = Some((*v, text.clone(), span));
                            hit = true;
                        }
                    }
                }
                _ => {}
            }
        }
        if !hit {
            unused.push(path.clone());
        }
    }
    unused
}
