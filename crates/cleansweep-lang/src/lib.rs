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

pub use diagnostics::{render, render_all, Diagnostic, Record, Severity};
pub use fmt::format;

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
    let (toks, mut diags) = lexer::lex(src);
    let (file, pd) = parser::parse(&toks);
    diags.extend(pd);
    let (graph, root, cd) = check::Checker::new(&file).run();
    diags.extend(cd);
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    let graph = if diags.iter().any(|d| d.severity == Severity::Error) {
        None
    } else {
        graph
    };
    Compiled {
        graph,
        root,
        diagnostics: diags,
    }
}
