//! Diagnostics as data: a code, a message, a span, a label, a hint and notes. Rendered late, by
//! [`render`], in the compiler style (through ariadne, without colour so that snapshots are stable).

use serde::Serialize;
use std::ops::Range;

pub type Span = Range<usize>;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    pub span: Span,
    /// Text under the underlined span.
    pub label: Option<String>,
    pub hint: Option<String>,
    /// Other places that explain this one (for example the first definition of a duplicate).
    pub notes: Vec<(Span, String)>,
}

impl Diagnostic {
    pub fn error(code: &'static str, message: impl Into<String>, span: Span) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            span,
            label: None,
            hint: None,
            notes: Vec::new(),
        }
    }
    pub fn with_label(mut self, l: impl Into<String>) -> Self {
        self.label = Some(l.into());
        self
    }
    pub fn with_hint(mut self, h: impl Into<String>) -> Self {
        self.hint = Some(h.into());
        self
    }
    pub fn with_hint_opt(mut self, h: Option<String>) -> Self {
        self.hint = h;
        self
    }
    pub fn with_note(mut self, span: Span, n: impl Into<String>) -> Self {
        self.notes.push((span, n.into()));
        self
    }
}

/// Every diagnostic code with a one-line meaning (the language reference lists them).
pub const CODES: &[(&str, &str)] = &[
    (
        "E001",
        "a character or number the lexer cannot read, or quoted text (the language has no strings)",
    ),
    ("E002", "a syntax error"),
    (
        "E003",
        "calls, assemblages or conditions nested more than 256 deep in one statement",
    ),
    ("E101", "a name that is not defined"),
    ("E102", "a name defined twice"),
    ("E103", "names that refer to each other in a cycle"),
    (
        "E104",
        "names that nest assemblages and schemas more than 256 deep (through their uses)",
    ),
    ("E201", "an unknown schema"),
    ("E202", "an unknown parameter of a schema"),
    ("E203", "a parameter given twice"),
    ("E204", "a parameter value of the wrong type"),
    ("E205", "a parameter value out of its range"),
    ("E206", "an unknown coordination operator"),
    ("E301", "a perceptual schema where a motor output is needed"),
    (
        "E302",
        "a motor output where an embedded perceptual schema is needed",
    ),
    ("E303", "an embedded perceptual schema of the wrong kind"),
    ("E304", "a missing embedded perceptual schema"),
    ("E305", "too many embedded perceptual schemas"),
    (
        "E306",
        "an assemblage of several members without an operator",
    ),
    ("E307", "an empty assemblage"),
    ("E401", "an FSA without a body of states and transitions"),
    ("E402", "an FSA without a start state"),
    ("E403", "an FSA with several start states"),
    ("E404", "a transition from or to an unknown state"),
    ("E405", "a state that no transition reaches from the start"),
    ("E406", "a condition on something that yields no percept"),
    (
        "E407",
        "a state that runs something the FSA does not coordinate",
    ),
    ("E408", "a state defined twice"),
    (
        "E409",
        "a body on an operator other than @fsa or @activation",
    ),
    ("E410", "an FSA with too many states"),
    ("E411", "an activation network without modules"),
    (
        "E412",
        "a state in an @activation, or a module or goal in an @fsa",
    ),
    ("E413", "`or` in a module's precondition"),
    ("E414", "an effect that is neither a percept nor a goal"),
    (
        "E415",
        "an activation network without a goal, or a goal no module achieves",
    ),
    ("E501", "a file with nothing to run"),
];

/// Line and column (1-based, columns in characters) of a byte offset.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(src.len());
    let mut o = offset;
    while !src.is_char_boundary(o) {
        o -= 1;
    }
    let before = &src[..o];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A diagnostic as a structured record (for Python and JSON output).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Record {
    pub code: String,
    pub severity: Severity,
    pub message: String,
    pub path: String,
    pub line: usize,
    pub column: usize,
    pub end_line: usize,
    pub end_column: usize,
    pub label: Option<String>,
    pub hint: Option<String>,
}

pub fn record(d: &Diagnostic, path: &str, src: &str) -> Record {
    let (line, column) = line_col(src, d.span.start);
    let (end_line, end_column) = line_col(src, d.span.end);
    Record {
        code: d.code.to_string(),
        severity: d.severity,
        message: d.message.clone(),
        path: path.to_string(),
        line,
        column,
        end_line,
        end_column,
        label: d.label.clone(),
        hint: d.hint.clone(),
    }
}

/// Render one diagnostic: `error[CODE]: message`, `path:line:column`, the source line with the span
/// underlined and labelled, then notes and the hint.
pub fn render(d: &Diagnostic, path: &str, src: &str) -> String {
    use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
    let clamp = |s: &Span| {
        let a = s.start.min(src.len());
        let b = s.end.min(src.len()).max(a);
        a..b
    };
    let kind = match d.severity {
        Severity::Error => ReportKind::Error,
        Severity::Warning => ReportKind::Warning,
    };
    let span = clamp(&d.span);
    let mut label = Label::new((path, span.clone())).with_order(0);
    if let Some(l) = &d.label {
        label = label.with_message(l);
    }
    let mut b = Report::build(kind, (path, span))
        .with_config(
            Config::default()
                .with_color(false)
                .with_index_type(IndexType::Byte),
        )
        .with_code(d.code)
        .with_message(&d.message)
        .with_label(label);
    for (k, (s, n)) in d.notes.iter().enumerate() {
        b = b.with_label(
            Label::new((path, clamp(s)))
                .with_message(n)
                .with_order(k as i32 + 1),
        );
    }
    if let Some(h) = &d.hint {
        b = b.with_help(h);
    }
    let mut buf = Vec::new();
    b.finish()
        .write((path, Source::from(src)), &mut buf)
        .expect("writing to memory cannot fail");
    String::from_utf8_lossy(&buf).into_owned()
}

/// Render every diagnostic, then a one-line count.
pub fn render_all(ds: &[Diagnostic], path: &str, src: &str) -> String {
    let mut out = String::new();
    for d in ds {
        out.push_str(&render(d, path, src));
    }
    let errors = ds.iter().filter(|d| d.severity == Severity::Error).count();
    if errors > 0 {
        out.push_str(&format!(
            "{path}: {errors} error{}\n",
            if errors == 1 { "" } else { "s" }
        ));
    }
    out
}
