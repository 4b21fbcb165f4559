//! The syntax tree, with a span on everything a diagnostic may point at.

use crate::diagnostics::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct File {
    pub stmts: Vec<Stmt>,
    /// Every comment, with its span (the formatter places them back).
    pub comments: Vec<(Span, String)>,
    /// Names of statements that had a syntax error: defined, but not checkable.
    pub broken: Vec<Ident>,
}

/// `name = value`
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    pub name: Ident,
    pub value: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `schema(inputs..., key: value, ...)`
    Call(Call),
    /// `[@op m1, m2, ...] { ... }` or `[b]`
    Assemblage(Assemblage),
    /// A reference to another statement.
    Name(Ident),
}

impl Expr {
    pub fn span(&self) -> Span {
        match self {
            Expr::Call(c) => c.span.clone(),
            Expr::Assemblage(a) => a.span.clone(),
            Expr::Name(n) => n.span.clone(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub schema: Ident,
    pub inputs: Vec<Expr>,
    pub params: Vec<Param>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub key: Ident,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A number with its text as written.
    Number(f64, String, Span),
    Bool(bool, Span),
    /// A word, for choices such as `combine: largest`.
    Word(Ident),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Number(_, _, s) | Value::Bool(_, s) => s.clone(),
            Value::Word(i) => i.span.clone(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// `0.2*b2`: the gain as a number and its text.
    pub gain: Option<(f64, String, Span)>,
    pub expr: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Assemblage {
    pub op: Option<Ident>,
    /// The operator's options, `@sum(max_speed: 0.3)`.
    pub options: Vec<Param>,
    pub members: Vec<Member>,
    pub body: Option<FsaBody>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FsaBody {
    pub items: Vec<FsaItem>,
    pub span: Span,
    /// Whether an item had a syntax error (and is missing from `items`): the checker then says nothing of
    /// the states it might have reached.
    pub broken: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub enum FsaItem {
    /// `state NAME = MEMBER [start]`
    State {
        name: Ident,
        member: Ident,
        start: Option<Span>,
        span: Span,
    },
    /// `FROM -> TO when CONDITION`
    Transition {
        from: Ident,
        to: Ident,
        when: Cond,
        span: Span,
    },
    /// `module NAME = MEMBER [when CONDITION] [adds P, Q]` (an `@activation` body)
    Module {
        name: Ident,
        member: Ident,
        when: Option<Cond>,
        adds: Vec<Cond>,
        span: Span,
    },
    /// `goal P` (an `@activation` body)
    Goal { goal: Cond, span: Span },
}

impl FsaItem {
    pub fn span(&self) -> Span {
        match self {
            FsaItem::State { span, .. }
            | FsaItem::Transition { span, .. }
            | FsaItem::Module { span, .. }
            | FsaItem::Goal { span, .. } => span.clone(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl CmpOp {
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    Name(Ident),
    Compare {
        name: Ident,
        op: CmpOp,
        value: f64,
        text: String,
        span: Span,
    },
    Not(Box<Cond>, Span),
    And(Box<Cond>, Box<Cond>),
    Or(Box<Cond>, Box<Cond>),
    Paren(Box<Cond>, Span),
}
