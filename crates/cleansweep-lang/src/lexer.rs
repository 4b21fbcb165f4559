//! The lexer: source text to tokens with byte spans. Comments are kept (the formatter needs them);
//! newlines are tokens, because a statement ends at the end of its line unless a bracket is open.

use crate::diagnostics::{Diagnostic, Span};

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    Ident(String),
    /// A number, with its text as written (the formatter keeps it).
    Number(f64, String),
    Eq,
    LParen,
    RParen,
    LBracket,
    RBracket,
    LBrace,
    RBrace,
    Comma,
    Colon,
    Semi,
    Star,
    At,
    Arrow,
    Lt,
    Le,
    Gt,
    Ge,
    EqEq,
    Ne,
    Newline,
    Comment(String),
    Eof,
}

impl Tok {
    /// How the token reads in an error message.
    pub fn describe(&self) -> String {
        match self {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Number(_, s) => format!("the number `{s}`"),
            Tok::Eq => "`=`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::LBracket => "`[`".into(),
            Tok::RBracket => "`]`".into(),
            Tok::LBrace => "`{`".into(),
            Tok::RBrace => "`}`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Colon => "`:`".into(),
            Tok::Semi => "`;`".into(),
            Tok::Star => "`*`".into(),
            Tok::At => "`@`".into(),
            Tok::Arrow => "`->`".into(),
            Tok::Lt => "`<`".into(),
            Tok::Le => "`<=`".into(),
            Tok::Gt => "`>`".into(),
            Tok::Ge => "`>=`".into(),
            Tok::EqEq => "`==`".into(),
            Tok::Ne => "`!=`".into(),
            Tok::Newline => "the end of the line".into(),
            Tok::Comment(_) => "a comment".into(),
            Tok::Eof => "the end of the file".into(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

fn is_ident_start(c: char) -> bool {
    c.is_ascii_alphabetic() || c == '_'
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Tokens of `src` (always ending with `Eof`) and the lexical errors found.
pub fn lex(src: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut out = Vec::new();
    let mut diags = Vec::new();
    let bytes = src.as_bytes();
    // a byte-order mark that an editor put at the start of the file is no part of the text
    let mut i = if src.starts_with('\u{feff}') { 3 } else { 0 };
    let push =
        |out: &mut Vec<Token>, tok: Tok, a: usize, b: usize| out.push(Token { tok, span: a..b });
    while i < src.len() {
        let c = src[i..].chars().next().expect("i is on a char boundary");
        let w = c.len_utf8();
        match c {
            ' ' | '\t' | '\r' => i += w,
            '\n' => {
                push(&mut out, Tok::Newline, i, i + 1);
                i += 1;
            }
            '#' => {
                let end = src[i..].find('\n').map_or(src.len(), |k| i + k);
                push(
                    &mut out,
                    Tok::Comment(src[i..end].trim_end().to_string()),
                    i,
                    end,
                );
                i = end;
            }
            '(' | ')' | '[' | ']' | '{' | '}' | ',' | ':' | ';' | '*' | '@' => {
                let tok = match c {
                    '(' => Tok::LParen,
                    ')' => Tok::RParen,
                    '[' => Tok::LBracket,
                    ']' => Tok::RBracket,
                    '{' => Tok::LBrace,
                    '}' => Tok::RBrace,
                    ',' => Tok::Comma,
                    ':' => Tok::Colon,
                    ';' => Tok::Semi,
                    '*' => Tok::Star,
                    _ => Tok::At,
                };
                push(&mut out, tok, i, i + 1);
                i += 1;
            }
            '=' | '<' | '>' | '!' => {
                let next = bytes.get(i + 1).copied();
                let (tok, len) = match (c, next) {
                    ('=', Some(b'=')) => (Some(Tok::EqEq), 2),
                    ('=', _) => (Some(Tok::Eq), 1),
                    ('<', Some(b'=')) => (Some(Tok::Le), 2),
                    ('<', _) => (Some(Tok::Lt), 1),
                    ('>', Some(b'=')) => (Some(Tok::Ge), 2),
                    ('>', _) => (Some(Tok::Gt), 1),
                    ('!', Some(b'=')) => (Some(Tok::Ne), 2),
                    _ => (None, 1),
                };
                match tok {
                    Some(t) => push(&mut out, t, i, i + len),
                    None => diags.push(
                        Diagnostic::error("E001", "unexpected character `!`", i..i + 1)
                            .with_label("not part of the language")
                            .with_hint("write `not` for negation, `!=` for 'not equal'"),
                    ),
                }
                i += len;
            }
            '-' if bytes.get(i + 1) == Some(&b'>') => {
                push(&mut out, Tok::Arrow, i, i + 2);
                i += 2;
            }
            c if c.is_ascii_digit() || c == '.' || c == '-' || c == '+' => {
                let start = i;
                let mut j = i + 1;
                while j < src.len() {
                    let d = bytes[j];
                    let exp_sign = (d == b'-' || d == b'+') && matches!(bytes[j - 1], b'e' | b'E');
                    if d.is_ascii_digit()
                        || d == b'.'
                        || d == b'e'
                        || d == b'E'
                        || d == b'_'
                        || exp_sign
                    {
                        j += 1;
                    } else {
                        break;
                    }
                }
                let text = &src[start..j];
                match text.replace('_', "").parse::<f64>() {
                    Ok(v) if v.is_finite() => {
                        push(&mut out, Tok::Number(v, text.to_string()), start, j)
                    }
                    Ok(_) => diags.push(
                        Diagnostic::error(
                            "E001",
                            format!("the number `{text}` is too large"),
                            start..j,
                        )
                        .with_label("not a finite number"),
                    ),
                    Err(_) => diags.push(
                        Diagnostic::error("E001", format!("`{text}` is not a number"), start..j)
                            .with_label("expected a number such as `1`, `0.5` or `-2.5e-3`"),
                    ),
                }
                i = j;
            }
            c if is_ident_start(c) => {
                let start = i;
                let mut j = i + 1;
                while j < src.len() && is_ident_char(bytes[j] as char) {
                    j += 1;
                }
                // names may contain '-' between letters (the paper writes `detect-dirt`); keep them one token
                // so the checker can suggest the underscore spelling
                while j + 1 < src.len() && bytes[j] == b'-' && is_ident_start(bytes[j + 1] as char)
                {
                    j += 1;
                    while j < src.len() && is_ident_char(bytes[j] as char) {
                        j += 1;
                    }
                }
                push(&mut out, Tok::Ident(src[start..j].to_string()), start, j);
                i = j;
            }
            '"' | '\'' => {
                i = quoted(src, i, c, &mut out, &mut diags);
            }
            other => {
                diags.push(
                    Diagnostic::error(
                        "E001",
                        format!("unexpected character `{}`", other.escape_default()),
                        i..i + w,
                    )
                    .with_label("not part of the language"),
                );
                i += w;
            }
        }
    }
    out.push(Token {
        tok: Tok::Eof,
        span: src.len()..src.len(),
    });
    (out, diags)
}

/// Quoted text from the quote `q` at `i` (the language has no strings): one error, and the word or number
/// it quotes as its token, so that the rest of the file is read as the writer meant it. Returns where
/// lexing goes on.
fn quoted(
    src: &str,
    i: usize,
    q: char,
    out: &mut Vec<Token>,
    diags: &mut Vec<Diagnostic>,
) -> usize {
    let line_end = src[i + 1..].find('\n').map_or(src.len(), |k| i + 1 + k);
    let Some(close) = src[i + 1..line_end].find(q).map(|k| i + 1 + k) else {
        diags.push(
            Diagnostic::error("E001", format!("unexpected character `{q}`"), i..i + 1)
                .with_label("not part of the language")
                .with_hint("words and numbers are written without quotes"),
        );
        return i + 1;
    };
    let text = &src[i + 1..close];
    let span = i..close + 1;
    // the quoted text read by the lexer's own rules: one word or one number is what the writer meant
    let (mut inner, inner_diags) = lex(text);
    inner.retain(|t| t.tok != Tok::Eof);
    let meant = match (inner.as_slice(), inner_diags.is_empty()) {
        ([t], true) if matches!(t.tok, Tok::Ident(_) | Tok::Number(..)) => Some(t.tok.clone()),
        _ => None,
    };
    let error = Diagnostic::error(
        "E001",
        format!("quoted text {q}{text}{q} is not part of the language"),
        span.clone(),
    )
    .with_label("the language has no strings");
    diags.push(match meant {
        Some(_) => error.with_hint(format!("write it without the quotes: `{text}`")),
        None => error.with_hint("a parameter takes a number or a word, written without quotes"),
    });
    if let Some(tok) = meant {
        out.push(Token { tok, span });
    }
    close + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_text_is_one_error_and_the_word_or_number_it_quotes() {
        let (toks, diags) = lex("f(kind: \"dining_room\", range: '4')");
        assert_eq!(diags.len(), 2, "{diags:?}");
        assert!(diags.iter().all(|d| d.code == "E001"));
        assert_eq!(diags[0].span, 8..21);
        assert!(toks.contains(&Token {
            tok: Tok::Ident("dining_room".into()),
            span: 8..21
        }));
        assert!(toks
            .iter()
            .any(|t| matches!(&t.tok, Tok::Number(v, s) if *v == 4.0 && s == "4")));
        // neither a word nor a number: one error, no token; an unclosed quote: one error at the quote
        let (toks, diags) = lex("f(a: \"two words\")");
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].span, 5..16);
        assert!(!toks
            .iter()
            .any(|t| matches!(t.tok, Tok::Ident(ref s) if s.contains(' '))));
        let (_, diags) = lex("f(a: \"x)\ng = 1\n");
        assert_eq!(diags.len(), 1);
        assert_eq!(diags[0].span, 5..6);
    }

    fn toks(s: &str) -> Vec<Tok> {
        lex(s).0.into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn lexes_the_grammar() {
        assert_eq!(
            toks("A = [@sum 0.8*b2] # x\n"),
            vec![
                Tok::Ident("A".into()),
                Tok::Eq,
                Tok::LBracket,
                Tok::At,
                Tok::Ident("sum".into()),
                Tok::Number(0.8, "0.8".into()),
                Tok::Star,
                Tok::Ident("b2".into()),
                Tok::RBracket,
                Tok::Comment("# x".into()),
                Tok::Newline,
                Tok::Eof
            ]
        );
        assert_eq!(
            toks("a -> b when x <= -2.5e-1"),
            vec![
                Tok::Ident("a".into()),
                Tok::Arrow,
                Tok::Ident("b".into()),
                Tok::Ident("when".into()),
                Tok::Ident("x".into()),
                Tok::Le,
                Tok::Number(-0.25, "-2.5e-1".into()),
                Tok::Eof
            ]
        );
        assert_eq!(toks("detect-dirt()")[0], Tok::Ident("detect-dirt".into()));
    }

    #[test]
    fn bad_characters_and_numbers_are_reported() {
        let (t, d) = lex("a = $ 1.2.3 1e999");
        assert_eq!(d.len(), 3);
        assert_eq!(d[0].span, 4..5);
        assert!(d[1].message.contains("`1.2.3` is not a number"));
        assert!(d[2].message.contains("too large"));
        assert_eq!(t.last().unwrap().tok, Tok::Eof);
    }
}
