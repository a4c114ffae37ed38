//! Syntax stage: source text → [`ast::Program`] plus every syntax error found.
//!
//! The token stream is cut at each clause-ending `.`, and each clause is parsed on its own, so
//! one bad clause yields one diagnostic and parsing goes on with the next: a file with three
//! mistakes reports three errors. Parsing never panics on user input.

pub mod ast;
mod grammar;
pub mod token;

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::source::{FileId, Span};
use lalrpop_util::ParseError;
use token::Tok;

/// The most tokens one clause (or one term read by the REPL or a builtin) may have. A term is
/// never nested deeper than its token count, and the stages after parsing walk terms
/// recursively; this bound keeps that recursion well inside the 1 GiB stack the binaries run
/// on (a clause of a million tokens is a list of 500,000 items or a term nested 500,000 deep;
/// a release build has handled 2 million levels; a debug build, with its larger frames,
/// 350,000).
pub const MAX_CLAUSE_TOKENS: usize = 1_000_000;

/// The error for a clause longer than [`MAX_CLAUSE_TOKENS`].
fn clause_too_long(file: FileId, clause: &[token::Spanned]) -> Diagnostic {
    let (l, _, r) = clause[0];
    Diagnostic::new(
        ErrorClass::ParseError,
        "tablog::parse::clause_too_long",
        format!(
            "clause too long: {} tokens, more than the {MAX_CLAUSE_TOKENS} one clause may have",
            clause.len()
        ),
    )
    .at(Span::new(file, l, r), "this clause starts here")
    .help("split the data over several facts (one fact per item), or load it with `csv_load/2`")
}

/// Parses one source file.
pub fn parse(file: FileId, text: &str) -> (ast::Program, Vec<Diagnostic>) {
    let (tokens, mut errors) = token::tokenize(file, text);
    let parser = grammar::ClauseParser::new();
    let mut program = ast::Program::default();
    let mut start = 0;
    while start < tokens.len() {
        let end = tokens[start..]
            .iter()
            .position(|(_, t, _)| *t == Tok::End)
            .map(|p| start + p + 1);
        let Some(end) = end else {
            let (l, _, _) = tokens[start];
            let (_, _, r) = tokens[tokens.len() - 1];
            errors.push(
                Diagnostic::new(
                    ErrorClass::ParseError,
                    "tablog::parse::missing_end",
                    "clause is not terminated",
                )
                .at(Span::new(file, l, r), "this clause has no final `.`")
                .help("end every clause with `.` followed by a space or newline"),
            );
            break;
        };
        if end - start > MAX_CLAUSE_TOKENS {
            errors.push(clause_too_long(file, &tokens[start..end]));
            start = end;
            continue;
        }
        let rewritten = rewrite_aggregates(&tokens[start..end]);
        let clause = rewritten.as_deref().unwrap_or(&tokens[start..end]);
        match parser.parse(file, clause.iter().cloned()) {
            Ok(term) => {
                if let Some(item) = ast::classify(term, &mut errors) {
                    program.items.push(item);
                }
            }
            Err(e) => errors.push(
                unmatched_bracket(file, clause).unwrap_or_else(|| parse_error(file, e, clause)),
            ),
        }
        start = end;
    }
    program.quoted_atoms = quoted_atoms(text, &tokens);
    (program, errors)
}

/// The atoms that `tokens` (of `text`) write only in quotes they do not need. `'[]'` and
/// `'{}'` are left out: tablog reads them as `[]` and `{}` (ProbLog 2.3 and SWI-Prolog 7 keep
/// them apart; docs/conformance.md).
fn quoted_atoms(text: &str, tokens: &[token::Spanned]) -> Vec<String> {
    let written_quoted = |start: usize| text.as_bytes().get(start) == Some(&b'\'');
    let mut quoted: Vec<&str> = tokens
        .iter()
        .filter_map(|(start, tok, _)| match tok {
            Tok::Name(name) if written_quoted(*start) => Some(name.as_str()),
            _ => None,
        })
        .filter(|name| {
            let mut plain = String::new();
            crate::ir::pretty::write_atom(&mut plain, name);
            plain == *name && !matches!(*name, "[]" | "{}")
        })
        .collect();
    if quoted.is_empty() {
        return Vec::new();
    }
    quoted.sort_unstable();
    quoted.dedup();
    let written_plain: rustc_hash::FxHashSet<&str> = tokens
        .iter()
        .filter_map(|(start, tok, _)| match tok {
            Tok::Name(name) | Tok::Functor(name) if !written_quoted(*start) => Some(name.as_str()),
            _ => None,
        })
        .collect();
    quoted
        .into_iter()
        .filter(|name| !written_plain.contains(name))
        .map(str::to_string)
        .collect()
}

/// An opening bracket without its closing one (ProbLog's `UnmatchedCharacter`).
fn unmatched_bracket(file: FileId, clause: &[token::Spanned]) -> Option<Diagnostic> {
    let mut open: Vec<(usize, char)> = Vec::new();
    for (l, t, r) in clause {
        match t {
            Tok::LParen => open.push((*l, '(')),
            Tok::Functor(_) => open.push((r.saturating_sub(1), '(')),
            Tok::LBracket => open.push((*l, '[')),
            Tok::LBrace => open.push((*l, '{')),
            Tok::RParen | Tok::RBracket | Tok::RBrace => {
                open.pop()?;
            }
            _ => {}
        }
    }
    let (at, c) = *open.last()?;
    Some(
        Diagnostic::new(
            ErrorClass::UnmatchedCharacter,
            "tablog::parse::unmatched",
            format!("unmatched character '{c}'"),
        )
        .at(Span::new(file, at, at + 1), "opened here, never closed")
        .help("close every bracket before the clause's final `.`"),
    )
}

/// ProbLog's head aggregates `f(G, sum<X>)`: an argument `name < ... >` (which would not parse
/// otherwise) becomes `'$agg'(name, ...)`; lowering turns the clause into an aggregation.
fn rewrite_aggregates(clause: &[token::Spanned]) -> Option<Vec<token::Spanned>> {
    let arg_start = |t: &Tok| matches!(t, Tok::Functor(_) | Tok::Op(","));
    let arg_end = |t: &Tok| matches!(t, Tok::RParen | Tok::Op(","));
    for i in 1..clause.len().saturating_sub(3) {
        let (Tok::Name(f), Tok::Op("<")) = (&clause[i].1, &clause[i + 1].1) else {
            continue;
        };
        if !arg_start(&clause[i - 1].1) {
            continue;
        }
        let mut depth = 0i32;
        for j in i + 2..clause.len() - 1 {
            match &clause[j].1 {
                Tok::Functor(_) | Tok::LParen | Tok::LBracket | Tok::LBrace => depth += 1,
                Tok::RParen | Tok::RBracket | Tok::RBrace => depth -= 1,
                Tok::Op(">") if depth == 0 && arg_end(&clause[j + 1].1) => {
                    let (l, _, r) = clause[i];
                    let mut out = clause[..i].to_vec();
                    out.push((l, Tok::Functor("$agg".into()), r));
                    out.push((l, Tok::Name(f.clone()), r));
                    out.push((r, Tok::Op(","), r));
                    out.extend_from_slice(&clause[i + 2..j]);
                    out.push((clause[j].0, Tok::RParen, clause[j].2));
                    out.extend_from_slice(&clause[j + 1..]);
                    return Some(rewrite_aggregates(&out).unwrap_or(out));
                }
                _ => {}
            }
            if depth < 0 {
                break;
            }
        }
    }
    None
}

/// Parses a single term (for the REPL and tests); the text need not end with `.`.
pub fn parse_term(file: FileId, text: &str) -> Result<ast::Term, Vec<Diagnostic>> {
    let (mut tokens, mut errors) = token::tokenize(file, text);
    if !matches!(tokens.last(), Some((_, Tok::End, _))) {
        let at = text.len();
        tokens.push((at, Tok::End, at));
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    if tokens.len() > MAX_CLAUSE_TOKENS {
        return Err(vec![clause_too_long(file, &tokens)]);
    }
    match grammar::ClauseParser::new().parse(file, tokens.iter().cloned()) {
        Ok(t) => Ok(t),
        Err(e) => {
            errors.push(parse_error(file, e, &tokens));
            Err(errors)
        }
    }
}

fn parse_error(
    file: FileId,
    err: ParseError<usize, Tok, ()>,
    clause: &[token::Spanned],
) -> Diagnostic {
    let code = "tablog::parse::syntax";
    let expected_list = |expected: &[String]| {
        let mut shown: Vec<&str> = expected.iter().map(|s| s.as_str()).take(8).collect();
        shown.sort();
        if expected.len() > 8 {
            format!("expected one of {} ...", shown.join(" "))
        } else {
            format!("expected one of {}", shown.join(" "))
        }
    };
    match err {
        ParseError::UnrecognizedToken {
            token: (l, tok, r),
            expected,
        } => {
            let (message, help) = match tok {
                Tok::End => (
                    "unexpected end of clause".to_string(),
                    "the clause stops in the middle of a term".to_string(),
                ),
                _ => (format!("unexpected {tok}"), expected_list(&expected)),
            };
            let help = if matches!(tok, Tok::Op(_)) {
                format!("{help}; operator priorities may clash: add parentheses")
            } else {
                help
            };
            Diagnostic::new(ErrorClass::ParseError, code, message)
                .at(Span::new(file, l, r.max(l + 1)), "here")
                .help(help)
        }
        ParseError::UnrecognizedEof { location, expected } => {
            Diagnostic::new(ErrorClass::ParseError, code, "unexpected end of input")
                .at(Span::new(file, location, location), "input ends here")
                .help(expected_list(&expected))
        }
        ParseError::ExtraToken { token: (l, tok, r) } => {
            Diagnostic::new(ErrorClass::ParseError, code, format!("unexpected {tok}"))
                .at(Span::new(file, l, r), "extra token")
                .help("did you forget an operator or a `,`?")
        }
        ParseError::InvalidToken { location } => {
            Diagnostic::new(ErrorClass::ParseError, code, "invalid token")
                .at(Span::new(file, location, location + 1), "here")
        }
        ParseError::User { error: () } => {
            let at = clause.first().map_or(0, |t| t.0);
            Diagnostic::new(ErrorClass::ParseError, code, "syntax error")
                .at(Span::new(file, at, at + 1), "here")
        }
    }
}
