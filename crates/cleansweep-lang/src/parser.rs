//! A recursive-descent parser with error recovery.
//!
//! Grammar (newlines end statements and FSA items, except inside `(...)` and `[...]`):
//!
//! ```text
//! file      = { stmt }
//! stmt      = IDENT "=" expr NEWLINE
//! expr      = IDENT "(" [ arg { "," arg } ] ")" | "[" assem "]" [ body ] | IDENT
//! arg       = IDENT ":" value | expr
//! value     = NUMBER | "true" | "false" | IDENT
//! assem     = [ "@" IDENT ] member { "," member }
//! member    = [ NUMBER "*" ] expr
//! body      = "{" { state | transition } "}"
//! state     = "state" IDENT "=" IDENT [ "start" ]
//! transition= IDENT "->" IDENT "when" cond
//! cond      = and { "or" and } ;  and = unary { "and" unary } ;  unary = "not" unary | atom
//! atom      = "(" cond ")" | IDENT [ ("<" | "<=" | ">" | ">=" | "==" | "!=") NUMBER ]
//! ```
//!
//! On an error the parser records a diagnostic and skips to the end of the statement (the next newline
//! outside brackets), so one file reports every statement's first error. Every loop consumes a token
//! or stops, so the parser always terminates, in time linear in the input.

use crate::ast::*;
use crate::diagnostics::{Diagnostic, Span};
use crate::lexer::{Tok, Token};

struct Parser<'a> {
    toks: &'a [Token],
    pos: usize,
    diags: Vec<Diagnostic>,
    comments: Vec<(Span, String)>,
    /// Bracket depth: inside `(...)` and `[...]` newlines are insignificant.
    depth: usize,
    /// Set when an unclosed bracket ran into the next statement: resume there, skip nothing.
    resync: bool,
    /// Names of statements that had a syntax error (the checker stays quiet about their uses).
    broken: Vec<Ident>,
    /// Looks at a token so far, and how many the input's length allows.
    work: u64,
    budget: u64,
    /// How deep the expression or condition being read nests (calls, assemblages, parentheses, `not`s,
    /// and the `and`s and `or`s of a chain, which nest as a tree): at most [`MAX_NESTING`].
    nest: usize,
}

type PResult<T> = Result<T, ()>;

/// How many looks at a token the parser may take per token of input: far above what any input needs
/// (each token is looked at a few times), far below a loop that makes no progress.
const WORK_PER_TOKEN: u64 = 1_000;
/// The panic message of a parser that exceeded its work budget (a hang, caught).
pub const WORK_BUDGET_EXCEEDED: &str = "the parser exceeded its work budget";
/// How deep one statement's calls, assemblages and conditions may nest: the graph's own bound
/// ([`cleansweep_behavior::assemblage::MAX_DEPTH`]), which the checker applies through names (E104).
/// The parser, the checker and the formatter recurse along the nesting: a file nested thousands deep
/// would overflow their stacks.
pub const MAX_NESTING: usize = cleansweep_behavior::assemblage::MAX_DEPTH;

/// Parse tokens (from [`crate::lexer::lex`]) into a file; returns the syntax errors too.
pub fn parse(toks: &[Token]) -> (File, Vec<Diagnostic>) {
    let (file, diags, _work) = parse_within(toks, WORK_PER_TOKEN * (toks.len() as u64 + 16));
    (file, diags)
}

/// [`parse`] with a work budget (looks at a token); also returns the work done.
fn parse_within(toks: &[Token], budget: u64) -> (File, Vec<Diagnostic>, u64) {
    let mut p = Parser {
        toks,
        pos: 0,
        diags: Vec::new(),
        comments: Vec::new(),
        depth: 0,
        resync: false,
        broken: Vec::new(),
        work: 0,
        budget,
        nest: 0,
    };
    let mut stmts = Vec::new();
    loop {
        p.skip_newlines();
        if p.at(&Tok::Eof) {
            break;
        }
        let before = p.pos;
        let name = match (
            &p.raw().tok,
            p.toks.get(p.next_significant(p.pos + 1)).map(|t| &t.tok),
        ) {
            (Tok::Ident(n), Some(Tok::Eq)) => Some(Ident {
                name: n.clone(),
                span: p.raw().span.clone(),
            }),
            _ => None,
        };
        match p.stmt() {
            Ok(s) => {
                stmts.push(s);
                if !p.at_end_of_line() {
                    let t = p.peek().clone();
                    p.error(
                        t.span.clone(),
                        format!(
                            "expected the end of the line after this statement, found {}",
                            t.tok.describe()
                        ),
                        None,
                    );
                    p.recover();
                }
            }
            Err(()) => {
                p.broken.extend(name);
                if p.resync {
                    p.resync = false;
                    p.depth = 0;
                } else {
                    p.recover();
                }
            }
        }
        if p.pos == before {
            p.bump();
        }
    }
    // comments seen while skipping are collected by `bump`; sort them for the formatter
    p.comments.sort_by_key(|c| c.0.start);
    p.comments.dedup();
    (
        File {
            stmts,
            comments: p.comments,
            broken: p.broken,
        },
        p.diags,
        p.work,
    )
}

impl<'a> Parser<'a> {
    fn raw(&self) -> &Token {
        &self.toks[self.pos.min(self.toks.len() - 1)]
    }

    /// Step over comments (recording them), and over newlines when inside brackets.
    fn skip_trivia(&mut self) {
        // Every loop of the parser looks at a token, and every loop consumes one: the looks are bounded
        // by the input's length. A bug that broke that would loop for ever; the budget turns it into a
        // loud failure instead (the fuzzer counts it as a hang), measured in work, not in seconds.
        self.work += 1;
        assert!(
            self.work <= self.budget,
            "{WORK_BUDGET_EXCEEDED}: {} looks at {} tokens",
            self.work,
            self.toks.len()
        );
        loop {
            let t = self.raw().clone();
            match &t.tok {
                Tok::Comment(c) => {
                    self.comments.push((t.span.clone(), c.clone()));
                    self.pos += 1;
                }
                Tok::Newline if self.depth > 0 => self.pos += 1,
                _ => break,
            }
        }
    }

    fn peek(&mut self) -> &Token {
        self.skip_trivia();
        self.raw()
    }

    fn peek_tok(&mut self) -> Tok {
        self.peek().tok.clone()
    }

    fn at(&mut self, t: &Tok) -> bool {
        &self.peek().tok == t
    }

    fn bump(&mut self) -> Token {
        self.skip_trivia();
        let t = self.raw().clone();
        if t.tok != Tok::Eof {
            self.pos += 1;
        }
        t
    }

    fn skip_newlines(&mut self) {
        while matches!(self.peek_tok(), Tok::Newline | Tok::Semi) {
            self.bump();
        }
    }

    fn at_end_of_line(&mut self) -> bool {
        matches!(self.peek_tok(), Tok::Newline | Tok::Semi | Tok::Eof)
    }

    fn error(&mut self, span: Span, msg: String, hint: Option<String>) {
        self.diags.push(
            Diagnostic::error("E002", msg, span)
                .with_label("unexpected here")
                .with_hint_opt(hint),
        );
    }

    /// One level deeper at the token `at` (an opening bracket when `bracket`): an E003 error past
    /// [`MAX_NESTING`], and the rest of the nesting skipped, so that what follows is read as the
    /// statement's end and not as statements of its own.
    fn enter(&mut self, at: &Span, bracket: bool) -> PResult<()> {
        self.nest += 1;
        if self.nest > MAX_NESTING {
            self.diags.push(
                Diagnostic::error(
                    "E003",
                    format!("this nests more than {MAX_NESTING} deep"),
                    at.clone(),
                )
                .with_label(format!("level {} starts here", self.nest))
                .with_hint(
                    "name the inner parts (`inner = [...]`) and use their names; a behavior \
                     this deep is likely generated: flatten it",
                ),
            );
            self.skip_out(self.depth + bracket as usize);
            return Err(());
        }
        Ok(())
    }

    /// Skip past the closers of the `open` brackets opened before (to the end of the file when they are
    /// never closed), counting the brackets opened and closed on the way.
    fn skip_out(&mut self, open: usize) {
        let mut open = open as i64;
        while open > 0 {
            match self.toks[self.pos].tok {
                Tok::Eof => return,
                Tok::LParen | Tok::LBracket | Tok::LBrace => open += 1,
                Tok::RParen | Tok::RBracket | Tok::RBrace => open -= 1,
                _ => {}
            }
            self.pos += 1;
        }
    }

    /// Inside brackets, a new line that starts `NAME =` is the next statement: the bracket opened at
    /// `open` was never closed. Report that, and let the statement loop resume right there.
    fn unclosed(&mut self, open: &Span, closer: &str) -> bool {
        let at = self.peek().span.start;
        let line_start = at == 0 || self.src_newline_before(at);
        let starts_stmt = matches!(self.raw().tok, Tok::Ident(_))
            && self
                .toks
                .get(self.next_significant(self.pos + 1))
                .is_some_and(|t| t.tok == Tok::Eq);
        if line_start && starts_stmt {
            self.diags.push(
                Diagnostic::error(
                    "E002",
                    format!("this bracket is never closed: expected `{closer}`"),
                    open.clone(),
                )
                .with_label("opened here")
                .with_hint(format!(
                    "close it with `{closer}` before the end of the statement"
                )),
            );
            self.resync = true;
            return true;
        }
        false
    }

    /// Whether the token before offset `at` (skipping comments) is a newline.
    fn src_newline_before(&self, at: usize) -> bool {
        let mut k = self.pos;
        while k > 0 {
            k -= 1;
            match &self.toks[k].tok {
                Tok::Comment(_) => continue,
                Tok::Newline => return self.toks[k].span.end <= at,
                _ => return false,
            }
        }
        true
    }

    fn expected(&mut self, what: &str, hint: Option<&str>) -> PResult<Token> {
        let t = self.peek().clone();
        self.error(
            t.span.clone(),
            format!("expected {what}, found {}", t.tok.describe()),
            hint.map(str::to_string),
        );
        Err(())
    }

    /// Skip to the end of the current statement: the next newline outside brackets.
    fn recover(&mut self) {
        self.depth = 0;
        let mut depth = 0i64;
        loop {
            let t = self.raw().tok.clone();
            match t {
                Tok::Eof => return,
                Tok::Newline if depth <= 0 => return,
                Tok::LParen | Tok::LBracket | Tok::LBrace => depth += 1,
                Tok::RParen | Tok::RBracket => depth -= 1,
                Tok::RBrace => {
                    depth -= 1;
                    if depth < 0 {
                        self.pos += 1;
                        return;
                    }
                }
                Tok::Comment(c) => self.comments.push((self.raw().span.clone(), c)),
                _ => {}
            }
            self.pos += 1;
        }
    }

    fn ident(&mut self, what: &str) -> PResult<Ident> {
        match self.peek_tok() {
            Tok::Ident(name) => {
                let t = self.bump();
                Ok(Ident { name, span: t.span })
            }
            _ => self.expected(what, None).map(|_| unreachable!()),
        }
    }

    fn expect(&mut self, tok: Tok, what: &str, hint: Option<&str>) -> PResult<Token> {
        if self.at(&tok) {
            Ok(self.bump())
        } else {
            self.expected(what, hint)
        }
    }

    fn stmt(&mut self) -> PResult<Stmt> {
        self.nest = 0;
        let name = match self.peek_tok() {
            Tok::Ident(_) => self.ident("a name")?,
            _ => {
                self.expected("a statement such as `b1 = noise()`", None)?;
                unreachable!()
            }
        };
        self.expect(
            Tok::Eq,
            "`=` after the name",
            Some("a statement binds a name: `name = schema(...)` or `name = [@op ...]`"),
        )?;
        let value = self.expr()?;
        let span = name.span.start..value.span().end;
        Ok(Stmt { name, value, span })
    }

    fn expr(&mut self) -> PResult<Expr> {
        match self.peek_tok() {
            Tok::Ident(_) => {
                let name = self.ident("a name")?;
                if self.at(&Tok::LParen) {
                    self.call(name).map(Expr::Call)
                } else {
                    Ok(Expr::Name(name))
                }
            }
            Tok::LBracket => self.assemblage().map(Expr::Assemblage),
            _ => self
                .expected("a schema call, an assemblage `[...]` or a name", None)
                .map(|_| unreachable!()),
        }
    }

    fn call(&mut self, schema: Ident) -> PResult<Call> {
        let open = self.bump().span; // (
        self.enter(&open, true)?;
        self.depth += 1;
        let mut inputs = Vec::new();
        let mut params = Vec::new();
        let result = (|| -> PResult<()> {
            while !self.at(&Tok::RParen) {
                if self.at(&Tok::Eof) {
                    return self.expected("`)` to close the call", None).map(|_| ());
                }
                if self.unclosed(&open, ")") {
                    return Err(());
                }
                let is_named = matches!(self.peek_tok(), Tok::Ident(_))
                    && self
                        .toks
                        .get(self.next_significant(self.pos + 1))
                        .is_some_and(|t| t.tok == Tok::Colon);
                if is_named {
                    let key = self.ident("a parameter name")?;
                    self.bump(); // :
                    let value = self.value()?;
                    params.push(Param { key, value });
                } else {
                    if !params.is_empty() {
                        let t = self.peek().clone();
                        self.error(
                            t.span,
                            "an embedded perceptual schema must come before the parameters".into(),
                            Some(
                                "write inputs first: `probe(detect_current_heading(), gain: 1)`"
                                    .into(),
                            ),
                        );
                        return Err(());
                    }
                    inputs.push(self.expr()?);
                }
                self.after_list_item(&open)?;
            }
            Ok(())
        })();
        self.depth -= 1;
        self.nest -= 1;
        result?;
        let close = self.bump();
        Ok(Call {
            span: schema.span.start..close.span.end,
            schema,
            inputs,
            params,
        })
    }

    /// Index of the next token after `from` that is not a comment or newline.
    fn next_significant(&self, mut from: usize) -> usize {
        while from < self.toks.len()
            && matches!(self.toks[from].tok, Tok::Comment(_) | Tok::Newline)
        {
            from += 1;
        }
        from
    }

    fn value(&mut self) -> PResult<Value> {
        let t = self.peek().clone();
        match t.tok {
            Tok::Number(v, text) => {
                self.bump();
                Ok(Value::Number(v, text, t.span))
            }
            Tok::Ident(w) if w == "true" || w == "false" => {
                self.bump();
                Ok(Value::Bool(w == "true", t.span))
            }
            Tok::Ident(w) => {
                self.bump();
                Ok(Value::Word(Ident {
                    name: w,
                    span: t.span,
                }))
            }
            _ => self
                .expected("a value (a number, `true`, `false` or a word)", None)
                .map(|_| unreachable!()),
        }
    }

    fn assemblage(&mut self) -> PResult<Assemblage> {
        let open = self.bump(); // [
        self.enter(&open.span, true)?;
        self.depth += 1;
        let result = (|| -> PResult<(Option<Ident>, Vec<Param>, Vec<Member>)> {
            let mut op = None;
            let mut options = Vec::new();
            if self.at(&Tok::At) {
                self.bump();
                op = Some(self.ident("an operator name after `@`, such as `@sum`")?);
                if self.at(&Tok::LParen) {
                    options = self.options()?;
                }
            }
            let mut members = Vec::new();
            while !self.at(&Tok::RBracket) {
                if self.at(&Tok::Eof) {
                    self.expected("`]` to close the assemblage", None)?;
                }
                if self.unclosed(&open.span, "]") {
                    return Err(());
                }
                members.push(self.member()?);
                if self.at(&Tok::Comma) {
                    self.bump();
                } else if !self.at(&Tok::RBracket) {
                    if self.unclosed(&open.span, "]") {
                        return Err(());
                    }
                    self.expected(
                        "`,` or `]`",
                        Some("members are separated by commas: `[@sum b1, 0.5*b2]`"),
                    )?;
                }
            }
            Ok((op, options, members))
        })();
        self.depth -= 1;
        self.nest -= 1;
        let (op, options, members) = result?;
        let close = self.bump(); // ]
        let mut span = open.span.start..close.span.end;
        let body = if self.at(&Tok::LBrace) {
            let b = self.body()?;
            span.end = b.span.end;
            Some(b)
        } else {
            None
        };
        Ok(Assemblage {
            op,
            options,
            members,
            body,
            span,
        })
    }

    /// After an item of a parenthesised list opened at `open`: a comma, or the closing `)` ahead.
    fn after_list_item(&mut self, open: &Span) -> PResult<()> {
        if self.at(&Tok::Comma) {
            self.bump();
        } else if !self.at(&Tok::RParen) {
            if self.unclosed(open, ")") {
                return Err(());
            }
            self.expected("`,` or `)`", None)?;
        }
        Ok(())
    }

    /// An operator's options: `(key: value, ...)` right after `@op`.
    fn options(&mut self) -> PResult<Vec<Param>> {
        let open = self.bump().span; // (
        self.depth += 1;
        let mut params = Vec::new();
        let result = (|| -> PResult<()> {
            while !self.at(&Tok::RParen) {
                if self.at(&Tok::Eof) {
                    return self
                        .expected("`)` to close the operator's options", None)
                        .map(|_| ());
                }
                if self.unclosed(&open, ")") {
                    return Err(());
                }
                let key = self.ident("an option name, such as `max_speed`")?;
                self.expect(
                    Tok::Colon,
                    "`:` after the option's name",
                    Some("options are written `@sum(max_speed: 0.3)`"),
                )?;
                let value = self.value()?;
                params.push(Param { key, value });
                self.after_list_item(&open)?;
            }
            Ok(())
        })();
        self.depth -= 1;
        result?;
        self.bump(); // )
        Ok(params)
    }

    fn member(&mut self) -> PResult<Member> {
        let start = self.peek().span.start;
        let mut gain = None;
        if let Tok::Number(v, text) = self.peek_tok() {
            let t = self.bump();
            self.expect(
                Tok::Star,
                "`*` after the gain",
                Some("a member's gain is written `0.5*b2`"),
            )?;
            gain = Some((v, text, t.span));
        }
        let expr = self.expr()?;
        let span = start..expr.span().end;
        Ok(Member { gain, expr, span })
    }

    fn body(&mut self) -> PResult<FsaBody> {
        let open = self.bump(); // {
        let saved = self.depth;
        self.depth = 0; // newlines separate the body's items
        let mut items = Vec::new();
        let mut broken = false;
        loop {
            self.skip_newlines();
            match self.peek_tok() {
                Tok::RBrace => break,
                Tok::Eof => {
                    self.depth = saved;
                    let t = self.peek().clone();
                    self.error(
                        t.span,
                        "expected `}` to close the FSA body, found the end of the file".into(),
                        None,
                    );
                    return Err(());
                }
                _ => {}
            }
            match self.fsa_item() {
                Ok(item) => {
                    items.push(item);
                    if !self.at_end_of_line() && !self.at(&Tok::RBrace) {
                        let t = self.peek().clone();
                        self.error(
                            t.span.clone(),
                            format!("expected the end of the line, found {}", t.tok.describe()),
                            None,
                        );
                        self.skip_line_in_body();
                        broken = true;
                    }
                }
                Err(()) => {
                    self.skip_line_in_body();
                    broken = true;
                }
            }
        }
        let close = self.bump();
        self.depth = saved;
        Ok(FsaBody {
            items,
            span: open.span.start..close.span.end,
            broken,
        })
    }

    /// Inside an FSA body: skip to the next newline or the closing brace (not past it).
    fn skip_line_in_body(&mut self) {
        loop {
            match self.raw().tok.clone() {
                Tok::Newline | Tok::RBrace | Tok::Eof => return,
                Tok::Comment(c) => self.comments.push((self.raw().span.clone(), c)),
                _ => {}
            }
            self.pos += 1;
        }
    }

    fn fsa_item(&mut self) -> PResult<FsaItem> {
        let first = self.ident(
            "`state NAME = MEMBER`, `FROM -> TO when CONDITION`, `module NAME = MEMBER` or `goal P`",
        )?;
        if first.name == "module" && matches!(self.peek_tok(), Tok::Ident(_)) {
            return self.module_item(first);
        }
        if first.name == "goal" && !self.at(&Tok::Arrow) {
            let goal = self.cond_unary()?;
            let span = first.span.start..cond_span(&goal).end;
            return Ok(FsaItem::Goal { goal, span });
        }
        if first.name == "state" && matches!(self.peek_tok(), Tok::Ident(_)) {
            let name = self.ident("a state name")?;
            self.expect(
                Tok::Eq,
                "`=` after the state's name",
                Some("a state is declared `state forage = A_f`"),
            )?;
            let member = self.ident("the member the state runs")?;
            let mut start = None;
            let mut end = member.span.end;
            if let Tok::Ident(w) = self.peek_tok() {
                if w == "start" {
                    let t = self.bump();
                    end = t.span.end;
                    start = Some(t.span);
                }
            }
            return Ok(FsaItem::State {
                span: first.span.start..end,
                name,
                member,
                start,
            });
        }
        self.expect(
            Tok::Arrow,
            "`->` after the state name",
            Some("a transition is written `forage -> acquire when A_dd`"),
        )?;
        let to = self.ident("the state to go to")?;
        match self.peek_tok() {
            Tok::Ident(w) if w == "when" => {
                self.bump();
            }
            _ => {
                self.expected(
                    "`when` and a condition",
                    Some("a transition is written `forage -> acquire when A_dd`"),
                )?;
            }
        }
        let when = self.cond()?;
        let span = first.span.start..cond_span(&when).end;
        Ok(FsaItem::Transition {
            from: first,
            to,
            when,
            span,
        })
    }

    /// `module NAME = MEMBER [when CONDITION] [adds P, Q, ...]`, after the word `module`.
    fn module_item(&mut self, first: Ident) -> PResult<FsaItem> {
        let name = self.ident("a module name")?;
        self.expect(
            Tok::Eq,
            "`=` after the module's name",
            Some("a module is declared `module forage = A_f when not A_dd adds A_dd`"),
        )?;
        let member = self.ident("the member the module runs")?;
        let mut end = member.span.end;
        let mut when = None;
        if matches!(self.peek_tok(), Tok::Ident(ref w) if w == "when") {
            self.bump();
            let c = self.cond()?;
            end = cond_span(&c).end;
            when = Some(c);
        }
        let mut adds = Vec::new();
        if matches!(self.peek_tok(), Tok::Ident(ref w) if w == "adds") {
            self.bump();
            loop {
                let c = self.cond_unary()?;
                end = cond_span(&c).end;
                adds.push(c);
                if !self.at(&Tok::Comma) {
                    break;
                }
                self.bump();
            }
        }
        Ok(FsaItem::Module {
            span: first.span.start..end,
            name,
            member,
            when,
            adds,
        })
    }

    /// A chain `a or b or ...` of `and` chains.
    fn cond(&mut self) -> PResult<Cond> {
        self.chain("or", Self::cond_and, Cond::Or)
    }

    /// A chain `a and b and ...` of unary conditions.
    fn cond_and(&mut self) -> PResult<Cond> {
        self.chain("and", Self::cond_unary, Cond::And)
    }

    /// A chain of `item`s joined by `word` (a left-leaning tree: each `word` nests it one deeper).
    fn chain(
        &mut self,
        word: &str,
        item: fn(&mut Self) -> PResult<Cond>,
        join: fn(Box<Cond>, Box<Cond>) -> Cond,
    ) -> PResult<Cond> {
        let before = self.nest;
        let chain = (|| {
            let mut left = item(self)?;
            while matches!(self.peek_tok(), Tok::Ident(ref w) if w == word) {
                let t = self.bump();
                self.enter(&t.span, false)?;
                let right = item(self)?;
                left = join(Box::new(left), Box::new(right));
            }
            Ok(left)
        })();
        self.nest = before;
        chain
    }

    fn cond_unary(&mut self) -> PResult<Cond> {
        if matches!(self.peek_tok(), Tok::Ident(ref w) if w == "not") {
            let t = self.bump();
            self.enter(&t.span, false)?;
            let inner = self.cond_unary();
            self.nest -= 1;
            let inner = inner?;
            let span = t.span.start..cond_span(&inner).end;
            return Ok(Cond::Not(Box::new(inner), span));
        }
        if self.at(&Tok::LParen) {
            let open = self.bump();
            self.enter(&open.span, true)?;
            self.depth += 1;
            let inner = self.cond();
            self.depth -= 1;
            self.nest -= 1;
            let inner = inner?;
            let close = self.expect(Tok::RParen, "`)`", None)?;
            return Ok(Cond::Paren(
                Box::new(inner),
                open.span.start..close.span.end,
            ));
        }
        let name = match self.peek_tok() {
            Tok::Ident(w) if !matches!(w.as_str(), "and" | "or" | "not" | "when" | "adds") => {
                self.ident("a name")?
            }
            _ => {
                self.expected("a condition: a name, `not`, or `(`", None)?;
                unreachable!()
            }
        };
        let op = match self.peek_tok() {
            Tok::Lt => Some(CmpOp::Lt),
            Tok::Le => Some(CmpOp::Le),
            Tok::Gt => Some(CmpOp::Gt),
            Tok::Ge => Some(CmpOp::Ge),
            Tok::EqEq => Some(CmpOp::Eq),
            Tok::Ne => Some(CmpOp::Ne),
            Tok::Eq => {
                let t = self.peek().clone();
                self.error(
                    t.span,
                    "expected a comparison, found `=`".into(),
                    Some("compare with `==`".into()),
                );
                return Err(());
            }
            _ => None,
        };
        let Some(op) = op else {
            return Ok(Cond::Name(name));
        };
        self.bump();
        match self.peek_tok() {
            Tok::Number(v, text) => {
                let t = self.bump();
                Ok(Cond::Compare {
                    span: name.span.start..t.span.end,
                    name,
                    op,
                    value: v,
                    text,
                })
            }
            _ => self
                .expected("a number to compare with", None)
                .map(|_| unreachable!()),
        }
    }
}

pub fn cond_span(c: &Cond) -> Span {
    match c {
        Cond::Name(n) => n.span.clone(),
        Cond::Compare { span, .. } | Cond::Not(_, span) | Cond::Paren(_, span) => span.clone(),
        Cond::And(a, b) | Cond::Or(a, b) => cond_span(a).start..cond_span(b).end,
    }
}

#[cfg(test)]
mod work_budget {
    use super::*;

    #[test]
    fn real_inputs_stay_far_inside_the_budget() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for d in [root.join("../../behaviors"), root.join("tests/diagnostics")] {
            for e in std::fs::read_dir(d).unwrap().flatten() {
                let src = std::fs::read_to_string(e.path()).unwrap();
                let (toks, _) = crate::lexer::lex(&src);
                let (_, _, work) = parse_within(&toks, u64::MAX);
                let per_token = work as f64 / (toks.len() as f64 + 16.0);
                assert!(per_token < 20.0, "{e:?}: {per_token:.1} looks per token");
            }
        }
    }
}
