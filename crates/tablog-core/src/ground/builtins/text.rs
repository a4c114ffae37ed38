//! Atoms, strings and numbers as text: `atom_codes atom_chars number_codes atom_length`
//! `atom_number atom_concat char_code`.

use super::{int_arg, mode_error, unify_then, Builtin};
use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("atom_codes", 2, |e, a, k| {
        text_convert(e, a, k, TextForm::Codes, false)
    }),
    ("atom_chars", 2, |e, a, k| {
        text_convert(e, a, k, TextForm::Chars, false)
    }),
    ("number_codes", 2, |e, a, k| {
        text_convert(e, a, k, TextForm::Codes, true)
    }),
    ("number_chars", 2, |e, a, k| {
        text_convert(e, a, k, TextForm::Chars, true)
    }),
    ("atom_length", 2, atom_length),
    ("atom_number", 2, atom_number),
    ("atom_concat", 3, atom_concat),
    ("char_code", 2, char_code),
    ("term_to_atom", 2, term_to_atom),
    ("$concat", 2, concat),
    ("$join", 3, join),
    ("$str2lst", 2, str2lst),
    ("$str2int", 2, str2int),
];

#[derive(Clone, Copy)]
enum TextForm {
    Codes,
    Chars,
}

fn text_of(e: &Engine, t: TermRef) -> Option<String> {
    let d = e.heap.deref(t);
    match e.heap.cell(d) {
        Cell::Atom(a) | Cell::Str(a) => Some(e.name(a).to_string()),
        Cell::Int(i) => Some(i.to_string()),
        Cell::Float(x) => Some(crate::ir::pretty::format_float(x)),
        _ => None,
    }
}

fn parse_number(s: &str) -> Option<Cell> {
    let s = s.trim();
    if let Ok(i) = s.parse::<i64>() {
        return Some(Cell::Int(i));
    }
    if s.contains(['.', 'e', 'E'])
        && s.chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+')
    {
        return s.parse::<f64>().ok().map(Cell::Float);
    }
    None
}

fn text_convert(e: &mut Engine, args: TermRef, k: Cont, form: TextForm, number: bool) -> Res {
    if let Some(text) = text_of(e, args).filter(|_| !e.heap.is_var(args)) {
        let items: Vec<TermRef> = text
            .chars()
            .map(|c| match form {
                TextForm::Codes => e.heap.push(Cell::Int(c as i64)),
                TextForm::Chars => {
                    let s = e.interner.intern(c.encode_utf8(&mut [0; 4]));
                    e.heap.push(Cell::Atom(s))
                }
            })
            .collect();
        let list = e.heap.list(&items, None);
        return unify_then(e, args + 1, list, k);
    }
    let s = list_text(e, args + 1)?;
    let cell = if number {
        match parse_number(&s) {
            Some(c) => c,
            None => {
                return Err(e.error(
                    ErrorClass::TypeError,
                    "tablog::builtin::syntax",
                    format!("`{s}` is not a number"),
                ))
            }
        }
    } else {
        Cell::Atom(e.interner.intern(&s))
    };
    let t = e.heap.push(cell);
    unify_then(e, args, t, k)
}

/// The text of a list of character atoms or codes.
fn list_text(e: &Engine, list: TermRef) -> Result<String, Halt> {
    let items = e
        .heap
        .list_items(list)
        .ok_or_else(|| mode_error(e, "expected a text or a proper list"))?;
    let mut s = String::new();
    for it in items {
        let d = e.heap.deref(it);
        match e.heap.cell(d) {
            Cell::Int(c) => s.push(
                char::from_u32(c as u32).ok_or_else(|| mode_error(e, "invalid character code"))?,
            ),
            Cell::Atom(a) => s.push_str(e.name(a)),
            _ => return Err(mode_error(e, "expected a list of characters or codes")),
        }
    }
    Ok(s)
}

/// Unifies `slot` with the atom spelled `text` (interned on demand).
fn unify_atom(e: &mut Engine, slot: TermRef, text: &str, k: Cont) -> Res {
    let s = e.interner.intern(text);
    let t = e.heap.push(Cell::Atom(s));
    unify_then(e, slot, t, k)
}

fn atom_length(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let text = text_of(e, args).ok_or_else(|| mode_error(e, "atom_length/2 needs an atom"))?;
    let t = e.heap.push(Cell::Int(text.chars().count() as i64));
    unify_then(e, args + 1, t, k)
}

fn atom_number(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let d = e.heap.deref(args);
    match e.heap.cell(d) {
        Cell::Atom(a) => match parse_number(e.name(a)) {
            Some(c) => {
                let t = e.heap.push(c);
                unify_then(e, args + 1, t, k)
            }
            None => Ok(()),
        },
        Cell::Ref(_) => match text_of(e, args + 1).filter(|_| !e.heap.is_var(args + 1)) {
            Some(text) => unify_atom(e, args, &text, k),
            None => Err(mode_error(e, "atom_number/2 needs an atom or a number")),
        },
        _ => Err(mode_error(e, "atom_number/2 needs an atom")),
    }
}

fn atom_concat(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let bound = |e: &Engine, t: TermRef| text_of(e, t).filter(|_| !e.heap.is_var(t));
    match (bound(e, args), bound(e, args + 1), bound(e, args + 2)) {
        (Some(a), Some(b), _) => unify_atom(e, args + 2, &format!("{a}{b}"), k),
        (_, _, Some(whole)) => {
            let cuts: Vec<usize> = whole
                .char_indices()
                .map(|(i, _)| i)
                .chain([whole.len()])
                .collect();
            for cut in cuts {
                let m = e.heap.mark();
                let (l, r) = whole.split_at(cut);
                let (ls, rs) = (e.interner.intern(l), e.interner.intern(r));
                let (lt, rt) = (e.heap.push(Cell::Atom(ls)), e.heap.push(Cell::Atom(rs)));
                let res = if e.heap.unify(args, lt) && e.heap.unify(args + 1, rt) {
                    k(e)
                } else {
                    Ok(())
                };
                e.heap.undo(m);
                res?;
            }
            Ok(())
        }
        _ => Err(mode_error(
            e,
            "atom_concat/3 needs its first two or its third argument bound",
        )),
    }
}

fn char_code(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    if let Some(text) = text_of(e, args).filter(|_| !e.heap.is_var(args)) {
        let c = text
            .chars()
            .next()
            .ok_or_else(|| mode_error(e, "char_code/2 needs a character"))?;
        let t = e.heap.push(Cell::Int(c as i64));
        return unify_then(e, args + 1, t, k);
    }
    match int_arg(e, args + 1).and_then(|c| char::from_u32(c as u32)) {
        Some(c) => unify_atom(e, args, c.encode_utf8(&mut [0; 4]), k),
        None => Err(mode_error(e, "char_code/2 needs a character or a code")),
    }
}

/// How ProbLog's string library shows a term inside a text: atoms bare, others printed.
fn plain_text(e: &Engine, t: TermRef) -> String {
    match text_of(e, t) {
        Some(s) if !e.heap.is_var(t) => s,
        _ => e.show(e.heap.deref(t)),
    }
}

/// `'$concat'(+List, -Atom)`: the texts of the elements, joined.
fn concat(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let items = e
        .heap
        .list_items(args)
        .ok_or_else(|| mode_error(e, "concat/2 needs a proper list"))?;
    let text: String = items.iter().map(|&t| plain_text(e, t)).collect();
    unify_atom(e, args + 1, &text, k)
}

/// `'$join'(+Sep, +List, -Atom)`.
fn join(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let sep = plain_text(e, args);
    let items = e
        .heap
        .list_items(args + 1)
        .ok_or_else(|| mode_error(e, "join/3 needs a proper list"))?;
    let parts: Vec<String> = items.iter().map(|&t| plain_text(e, t)).collect();
    unify_atom(e, args + 2, &parts.join(&sep), k)
}

/// `'$str2lst'(+Atom, -Chars)`.
fn str2lst(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let text = text_of(e, args)
        .filter(|_| !e.heap.is_var(args))
        .ok_or_else(|| mode_error(e, "str2lst/2 needs a text"))?;
    let items: Vec<TermRef> = text
        .chars()
        .map(|c| {
            let s = e.interner.intern(c.encode_utf8(&mut [0; 4]));
            e.heap.push(Cell::Atom(s))
        })
        .collect();
    let list = e.heap.list(&items, None);
    unify_then(e, args + 1, list, k)
}

/// `'$str2int'(+Atom, -Int)`: fails on text that is not an integer.
fn str2int(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let text = text_of(e, args)
        .filter(|_| !e.heap.is_var(args))
        .ok_or_else(|| mode_error(e, "str2int/2 needs a text"))?;
    match text.trim().parse::<i64>() {
        Ok(i) => {
            let t = e.heap.push(Cell::Int(i));
            unify_then(e, args + 1, t, k)
        }
        Err(_) => Ok(()),
    }
}

/// `term_to_atom(?Term, ?Atom)`: prints a bound term, or parses the atom's text.
fn term_to_atom(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    if !e.heap.is_var(args) {
        let text = e.show(e.heap.deref(args));
        return unify_atom(e, args + 1, &text, k);
    }
    let text = text_of(e, args + 1)
        .filter(|_| !e.heap.is_var(args + 1))
        .ok_or_else(|| mode_error(e, "term_to_atom/2 needs a term or an atom"))?;
    let term =
        crate::syntax::parse_term(crate::source::FileId::default(), &text).map_err(|_| {
            e.error(
                ErrorClass::ParseError,
                "tablog::builtin::term_to_atom",
                format!("cannot parse `{text}` as a term"),
            )
        })?;
    let mut vars = Vec::new();
    let t = build_term(e, &term, &mut vars);
    unify_then(e, args, t, k)
}

/// Builds a parsed surface term on the heap (same-named variables shared).
fn build_term(
    e: &mut Engine,
    term: &crate::syntax::ast::Term,
    vars: &mut Vec<(String, TermRef)>,
) -> TermRef {
    use crate::syntax::ast::TermKind;
    match &term.kind {
        TermKind::Var(v) => match vars.iter().find(|(n, _)| n == v && v != "_") {
            Some(&(_, t)) => t,
            None => {
                let t = e.heap.new_var();
                vars.push((v.clone(), t));
                t
            }
        },
        TermKind::Atom(a) => {
            let s = e.interner.intern(a);
            e.heap.push(Cell::Atom(s))
        }
        TermKind::Int(i) => e.heap.push(Cell::Int(*i)),
        TermKind::Float(x) => e.heap.push(Cell::Float(*x)),
        TermKind::Str(s) => {
            let s = e.interner.intern(s);
            e.heap.push(Cell::Str(s))
        }
        TermKind::Compound(f, args) => {
            let parts: Vec<TermRef> = args.iter().map(|a| build_term(e, a, vars)).collect();
            let f = e.interner.intern(f);
            e.heap.compound(f, &parts)
        }
    }
}
