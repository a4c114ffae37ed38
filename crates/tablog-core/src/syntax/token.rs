//! Lexer: source text → spanned tokens for the lalrpop grammar.
//!
//! logos recognises the raw tokens; a small context pass then applies the Prolog rules that need
//! a neighbour: a name glued to `(` is a functor (`f(`), `-` glued to a number in prefix position
//! is a negative literal, `.` followed by layout ends a clause, `?::` is `?` then `::`, and
//! the paper's `←`/`≠` become `:-`/`\=`.

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::source::{FileId, Span};
use logos::Logos;
use std::fmt;

#[derive(Logos, Debug, Clone, PartialEq)]
#[logos(skip r"[ \t\r\n\f]+")]
#[logos(skip(r"%[^\n]*", allow_greedy = true))]
#[logos(skip r"/\*([^*]|\*+[^*/])*\*+/")]
enum Raw {
    // Letters as ProbLog (Python's `str.islower`/`isupper`/`isalnum`) reads them: `café` is an
    // atom and `Éric` a variable.
    #[regex(r"\p{Lowercase}[\p{Alphabetic}\p{N}_]*")]
    Name,
    #[regex(r"[\p{Uppercase}\p{Lt}_][\p{Alphabetic}\p{N}_]*")]
    Var,
    #[regex(r"[0-9][0-9_]*")]
    Int,
    #[regex(r"0x[0-9a-fA-F]+")]
    Hex,
    #[regex(r"0o[0-7]+")]
    Octal,
    #[regex(r"0b[01]+")]
    Binary,
    #[regex(r"0'(\\.|''|[^\\'\n]|')")]
    CharCode,
    #[regex(r"[0-9]+\.[0-9]+([eE][+-]?[0-9]+)?")]
    #[regex(r"[0-9]+[eE][+-]?[0-9]+")]
    #[regex(r"\.[0-9]+([eE][+-]?[0-9]+)?")]
    Float,
    // A raw newline may not occur inside quotes (write `\n`, or `\` before the line break).
    #[regex(r"'([^'\\\n]|\\(.|\n)|'')*'")]
    Quoted,
    #[regex(r#""([^"\\\n]|\\(.|\n)|"")*""#)]
    DoubleQuoted,
    #[regex(r"[+\-*/\\^<>=~:.?@#&$]+")]
    Symbol,
    #[token("←")]
    LeftArrow,
    #[token("≠")]
    NotEqual,
    #[token("!")]
    Cut,
    #[token(",")]
    Comma,
    #[token(";")]
    Semicolon,
    #[token("|")]
    Bar,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
}

/// A token as the grammar sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// An atom name (plain, quoted, or symbolic that is not an operator).
    Name(String),
    /// A name directly followed by `(`: the start of a compound in functional notation.
    Functor(String),
    Var(String),
    Int(i64),
    Float(f64),
    Str(String),
    /// An operator from the fixed table, by its spelling.
    Op(&'static str),
    Cut,
    LParen,
    RParen,
    LBracket,
    RBracket,
    LBrace,
    RBrace,
    /// The `.` that ends a clause.
    End,
}

impl fmt::Display for Tok {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Name(n) => write!(f, "atom `{n}`"),
            Tok::Functor(n) => write!(f, "`{n}(`"),
            Tok::Var(v) => write!(f, "variable `{v}`"),
            Tok::Int(i) => write!(f, "number `{i}`"),
            Tok::Float(x) => write!(f, "number `{x}`"),
            Tok::Str(s) => write!(f, "string \"{s}\""),
            Tok::Op(o) => write!(f, "`{o}`"),
            Tok::Cut => f.write_str("`!`"),
            Tok::LParen => f.write_str("`(`"),
            Tok::RParen => f.write_str("`)`"),
            Tok::LBracket => f.write_str("`[`"),
            Tok::RBracket => f.write_str("`]`"),
            Tok::LBrace => f.write_str("`{`"),
            Tok::RBrace => f.write_str("`}`"),
            Tok::End => f.write_str("end of clause `.`"),
        }
    }
}

/// The fixed operator table's spellings (priorities live in the grammar).
const OPERATORS: &[&str] = &[
    ":-",
    "-->",
    "<-",
    "?-",
    "->",
    "*->",
    "::",
    "\\+",
    "not",
    "=",
    "\\=",
    "==",
    "\\==",
    "@<",
    "@>",
    "@=<",
    "@>=",
    "=..",
    "=>",
    "is",
    "=:=",
    "=\\=",
    "<",
    ">",
    "=<",
    ">=",
    ":",
    "+",
    "-",
    "/\\",
    "\\/",
    "xor",
    "*",
    "/",
    "//",
    "mod",
    "rem",
    "div",
    "rdiv",
    "<<",
    ">>",
    "**",
    "^",
    "\\",
    "dynamic",
    "discontiguous",
];

fn operator(text: &str) -> Option<&'static str> {
    OPERATORS.iter().copied().find(|op| *op == text)
}

/// Operators that can stand between two terms; after a complete term, such an operator glued to
/// `(` is still infix (`X=(a)`), never a functor.
fn is_infix(op: &str) -> bool {
    !matches!(
        op,
        "\\+" | "not" | "?-" | "dynamic" | "discontiguous" | "\\"
    )
}

pub type Spanned = (usize, Tok, usize);

/// Tokenises one file. Lexical errors are collected; the offending character is skipped.
pub fn tokenize(file: FileId, text: &str) -> (Vec<Spanned>, Vec<Diagnostic>) {
    let mut raw = Vec::new();
    let mut errors = Vec::new();
    let mut lexer = Raw::lexer(text);
    while let Some(item) = lexer.next() {
        let range = lexer.span();
        match item {
            // A closed comment is skipped whole (the longer match, unless symbol characters
            // follow it: `=/**/=`), so a symbol that starts one with no `*/` after it opens a
            // comment that runs to the end of the file.
            Ok(Raw::Symbol)
                if text[range.clone()].starts_with("/*")
                    && !text[range.start + 2..].contains("*/") =>
            {
                errors.push(
                    Diagnostic::new(
                        ErrorClass::UnmatchedCharacter,
                        "tablog::parse::lexical",
                        "unterminated block comment",
                    )
                    .at(Span::new(file, range.start, range.start + 2), "opened here")
                    .help("close the comment with `*/`"),
                );
                break;
            }
            Ok(kind) => raw.push((range.start, kind, range.end)),
            Err(()) => {
                let snippet = &text[range.clone()];
                let quote = snippet.starts_with('\'') || snippet.starts_with('"');
                let (message, help) = if quote {
                    (
                        "unterminated quoted atom or string",
                        "close it with the same quote",
                    )
                } else if snippet.starts_with("/*") {
                    ("unterminated block comment", "close the comment with `*/`")
                } else {
                    (
                        "unexpected character",
                        "remove it or quote it as part of an atom",
                    )
                };
                let class = if quote {
                    ErrorClass::UnmatchedCharacter
                } else {
                    ErrorClass::ParseError
                };
                errors.push(
                    Diagnostic::new(class, "tablog::parse::lexical", message)
                        .at(Span::new(file, range.start, range.end), "here")
                        .help(help),
                );
            }
        }
    }
    let tokens = contextualise(file, text, &raw, &mut errors);
    (tokens, errors)
}

fn ends_term(tok: &Tok) -> bool {
    matches!(
        tok,
        Tok::Name(_)
            | Tok::Var(_)
            | Tok::Int(_)
            | Tok::Float(_)
            | Tok::Str(_)
            | Tok::RParen
            | Tok::RBracket
            | Tok::RBrace
            | Tok::Cut
    )
}

fn contextualise(
    file: FileId,
    text: &str,
    raw: &[(usize, Raw, usize)],
    errors: &mut Vec<Diagnostic>,
) -> Vec<Spanned> {
    let mut out: Vec<Spanned> = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        let (start, ref kind, end) = raw[i];
        let slice = &text[start..end];
        let glued_paren = matches!(raw.get(i + 1), Some((s, Raw::LParen, _)) if *s == end);
        let after_term = out.last().is_some_and(|(_, t, _)| ends_term(t));
        let mut push = |tok: Tok, s: usize, e: usize| out.push((s, tok, e));
        match kind {
            Raw::Name | Raw::Quoted | Raw::Symbol => {
                let name = match kind {
                    Raw::Quoted => unquote(slice, '\'', file, start, errors),
                    _ => slice.to_string(),
                };
                if *kind == Raw::Symbol && slice == "." {
                    let next = text[end..].chars().next();
                    if next.is_none_or(|c| c.is_whitespace() || c == '%') {
                        push(Tok::End, start, end);
                        i += 1;
                        continue;
                    }
                }
                if *kind == Raw::Symbol && slice == "::\\+" {
                    push(Tok::Op("::"), start, start + 2);
                    push(Tok::Op("\\+"), start + 2, end);
                    i += 1;
                    continue;
                }
                if *kind == Raw::Symbol && slice == "?::" {
                    push(Tok::Name("?".into()), start, start + 1);
                    push(Tok::Op("::"), start + 1, end);
                    i += 1;
                    continue;
                }
                let op = if *kind == Raw::Quoted {
                    None
                } else {
                    operator(slice)
                };
                if glued_paren && !(after_term && op.is_some_and(is_infix)) {
                    push(Tok::Functor(name), start, end + 1);
                    i += 2;
                    continue;
                }
                // `-` glued to a number in prefix position is a negative number literal.
                if slice == "-" && !after_term {
                    if let Some((
                        s,
                        Raw::Int | Raw::Float | Raw::Hex | Raw::Octal | Raw::Binary,
                        e,
                    )) = raw.get(i + 1)
                    {
                        if *s == end || text[end..*s].chars().all(char::is_whitespace) {
                            // Parsed with its sign, so -9223372036854775808 fits.
                            let lit =
                                number(&text[*s..*e], &raw[i + 1].1, file, *s, *e, true, errors);
                            let neg = match lit {
                                Tok::Float(v) => Tok::Float(-v),
                                other => other,
                            };
                            push(neg, start, *e);
                            i += 2;
                            continue;
                        }
                    }
                }
                match op {
                    Some(op) => push(Tok::Op(op), start, end),
                    None => push(Tok::Name(name), start, end),
                }
            }
            Raw::Var => push(Tok::Var(slice.to_string()), start, end),
            Raw::Int | Raw::Hex | Raw::Octal | Raw::Binary | Raw::CharCode | Raw::Float => {
                let tok = number(slice, kind, file, start, end, false, errors);
                push(tok, start, end)
            }
            Raw::DoubleQuoted => {
                let s = unquote(slice, '"', file, start, errors);
                push(Tok::Str(s), start, end)
            }
            Raw::LeftArrow => push(Tok::Op(":-"), start, end),
            Raw::NotEqual => push(Tok::Op("\\="), start, end),
            Raw::Cut => push(Tok::Cut, start, end),
            Raw::Comma => push(Tok::Op(","), start, end),
            Raw::Semicolon => push(Tok::Op(";"), start, end),
            Raw::Bar => push(Tok::Op("|"), start, end),
            Raw::LParen => push(Tok::LParen, start, end),
            Raw::RParen => push(Tok::RParen, start, end),
            Raw::LBracket => push(Tok::LBracket, start, end),
            Raw::RBracket => push(Tok::RBracket, start, end),
            Raw::LBrace => push(Tok::LBrace, start, end),
            Raw::RBrace => push(Tok::RBrace, start, end),
        }
        i += 1;
    }
    out
}

fn number(
    slice: &str,
    kind: &Raw,
    file: FileId,
    start: usize,
    end: usize,
    negative: bool,
    errors: &mut Vec<Diagnostic>,
) -> Tok {
    let digits: String = slice.chars().filter(|&c| c != '_').collect();
    // An integer literal is read with its sign (`negative`: a `-` glued before it).
    let sign = if negative { "-" } else { "" };
    let radix = |r: u32| i64::from_str_radix(&format!("{sign}{}", &digits[2..]), r).ok();
    let parsed = match kind {
        Raw::Int => format!("{sign}{digits}").parse::<i64>().ok().map(Tok::Int),
        Raw::Hex => radix(16).map(Tok::Int),
        Raw::Octal => radix(8).map(Tok::Int),
        Raw::Binary => radix(2).map(Tok::Int),
        Raw::CharCode => {
            let body = &slice[2..];
            let code = match body {
                "''" => Some('\''),
                _ if body.starts_with('\\') => escape(body.chars().nth(1).unwrap_or('\\')),
                _ => body.chars().next(),
            };
            code.map(|c| Tok::Int(c as i64))
        }
        _ => {
            let text = if digits.starts_with('.') {
                format!("0{digits}")
            } else {
                digits
            };
            text.parse::<f64>().ok().map(Tok::Float)
        }
    };
    parsed.unwrap_or_else(|| {
        errors.push(
            Diagnostic::new(
                ErrorClass::ParseError,
                "tablog::parse::number",
                "number out of range",
            )
            .at(
                Span::new(file, start, end),
                "does not fit in a 64-bit integer",
            )
            .help("write it as a float, e.g. `1.0e30`"),
        );
        Tok::Int(0)
    })
}

fn escape(c: char) -> Option<char> {
    Some(match c {
        'n' => '\n',
        't' => '\t',
        'r' => '\r',
        'a' => '\x07',
        'b' => '\x08',
        'f' => '\x0c',
        'v' => '\x0b',
        '0' => '\0',
        'e' => '\x1b',
        's' => ' ',
        '\\' | '\'' | '"' | '`' => c,
        _ => return None,
    })
}

/// Strips the quotes of a quoted atom or string and resolves its escapes.
fn unquote(
    slice: &str,
    quote: char,
    file: FileId,
    start: usize,
    errors: &mut Vec<Diagnostic>,
) -> String {
    let inner = &slice[1..slice.len() - 1];
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        if c == quote {
            // A doubled quote stands for one quote character.
            chars.next();
            out.push(quote);
        } else if c == '\\' {
            match chars.next() {
                Some((_, '\n')) => {}
                Some((_, 'x')) => {
                    let mut hex = String::new();
                    while let Some(&(_, h)) = chars.peek() {
                        chars.next();
                        if h == '\\' {
                            break;
                        }
                        hex.push(h);
                    }
                    match u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32) {
                        Some(ch) => out.push(ch),
                        None => bad_escape(file, start + 1 + at, errors),
                    }
                }
                Some((_, e)) => match escape(e) {
                    Some(ch) => out.push(ch),
                    None => bad_escape(file, start + 1 + at, errors),
                },
                None => bad_escape(file, start + 1 + at, errors),
            }
        } else {
            out.push(c);
        }
    }
    out
}

fn bad_escape(file: FileId, at: usize, errors: &mut Vec<Diagnostic>) {
    errors.push(
        Diagnostic::new(
            ErrorClass::ParseError,
            "tablog::parse::escape",
            "unknown escape sequence",
        )
        .at(Span::new(file, at, at + 2), "not a valid escape")
        .help("valid escapes: \\n \\t \\\\ \\' \\\" \\xHEX\\"),
    );
}

#[cfg(test)]
mod tests {
    use super::{tokenize, Tok};
    use crate::source::FileId;

    fn toks(text: &str) -> Vec<Tok> {
        let (t, errors) = tokenize(FileId(0), text);
        assert!(errors.is_empty(), "{errors:?}");
        t.into_iter().map(|(_, t, _)| t).collect()
    }

    #[test]
    fn context_rules() {
        assert_eq!(
            toks("f(a)."),
            vec![
                Tok::Functor("f".into()),
                Tok::Name("a".into()),
                Tok::RParen,
                Tok::End
            ]
        );
        assert_eq!(
            toks("X is -1"),
            vec![Tok::Var("X".into()), Tok::Op("is"), Tok::Int(-1)]
        );
        assert_eq!(
            toks("a -1"),
            vec![Tok::Name("a".into()), Tok::Op("-"), Tok::Int(1)]
        );
        assert_eq!(toks("X=(a)")[1], Tok::Op("="));
        assert_eq!(toks("?::d")[..2], [Tok::Name("?".into()), Tok::Op("::")]);
        assert_eq!(toks("a ← b ≠ c")[1], Tok::Op(":-"));
        assert_eq!(
            toks("0x1F 0'a .5 1.5e3"),
            vec![
                Tok::Int(31),
                Tok::Int(97),
                Tok::Float(0.5),
                Tok::Float(1500.0)
            ]
        );
        assert_eq!(
            toks("'a\\nb' \"s\""),
            vec![Tok::Name("a\nb".into()), Tok::Str("s".into())]
        );
    }

    #[test]
    fn lexical_errors_are_reported_not_fatal() {
        let (tokens, errors) = tokenize(FileId(0), "a('unterminated).\nb.");
        assert!(!errors.is_empty());
        assert!(tokens.iter().any(|(_, t, _)| *t == Tok::Name("b".into())));
    }
}
