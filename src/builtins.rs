//! The builtin registry: Rust primitives keyed by name/arity. Control constructs (`,` `;` `->`
//! `\+` `call/N`) live in the engine; everything else a program can call without defining it
//! is here. Builtins are deterministic and add no literals, except through the goals they call.

use crate::diagnostics::ErrorClass;
use crate::ground::arith::{self, Num};
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::Cell;
use std::cmp::Ordering;

pub type Builtin = fn(&mut Engine, TermRef, Cont) -> Res;

const TABLE: &[(&str, u32, Builtin)] = &[
    ("=", 2, unify),
    ("\\=", 2, not_unify),
    ("==", 2, |e, a, k| if order(e, a) == Ordering::Equal { k(e) } else { Ok(()) }),
    ("\\==", 2, |e, a, k| if order(e, a) != Ordering::Equal { k(e) } else { Ok(()) }),
    ("@<", 2, |e, a, k| if order(e, a) == Ordering::Less { k(e) } else { Ok(()) }),
    ("@>", 2, |e, a, k| if order(e, a) == Ordering::Greater { k(e) } else { Ok(()) }),
    ("@=<", 2, |e, a, k| if order(e, a) != Ordering::Greater { k(e) } else { Ok(()) }),
    ("@>=", 2, |e, a, k| if order(e, a) != Ordering::Less { k(e) } else { Ok(()) }),
    ("compare", 3, compare),
    ("is", 2, is),
    ("<", 2, |e, a, k| num_cmp(e, a, k, |o| o == Ordering::Less)),
    (">", 2, |e, a, k| num_cmp(e, a, k, |o| o == Ordering::Greater)),
    ("=<", 2, |e, a, k| num_cmp(e, a, k, |o| o != Ordering::Greater)),
    (">=", 2, |e, a, k| num_cmp(e, a, k, |o| o != Ordering::Less)),
    ("=:=", 2, |e, a, k| num_cmp(e, a, k, |o| o == Ordering::Equal)),
    ("=\\=", 2, |e, a, k| num_cmp(e, a, k, |o| o != Ordering::Equal)),
    ("between", 3, between),
    ("succ", 2, succ),
    ("plus", 3, plus),
    ("var", 1, |e, a, k| if e.heap.is_var(a) { k(e) } else { Ok(()) }),
    ("nonvar", 1, |e, a, k| if !e.heap.is_var(a) { k(e) } else { Ok(()) }),
    ("atom", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Atom(_)))),
    ("number", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Int(_) | Cell::Float(_)))),
    ("integer", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Int(_)))),
    ("float", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Float(_)))),
    ("atomic", 1, |e, a, k| type_check(e, a, k, |c| !matches!(c, Cell::Functor(..) | Cell::Ref(_)))),
    ("compound", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Functor(..)))),
    ("callable", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Functor(..) | Cell::Atom(_)))),
    ("string", 1, |e, a, k| type_check(e, a, k, |c| matches!(c, Cell::Str(_)))),
    ("is_list", 1, |e, a, k| if e.heap.list_items(a).is_some() { k(e) } else { Ok(()) }),
    ("ground", 1, |e, a, k| if e.heap.is_ground(a) { k(e) } else { Ok(()) }),
    ("functor", 3, functor),
    ("arg", 3, arg),
    ("=..", 2, univ),
    ("copy_term", 2, copy_term),
    ("length", 2, length),
    ("findall", 3, findall),
    ("forall", 2, forall),
    ("once", 1, once),
    ("ignore", 1, ignore),
    ("write", 1, |e, a, k| write(e, a, k, false)),
    ("print", 1, |e, a, k| write(e, a, k, false)),
    ("writeln", 1, |e, a, k| write(e, a, k, true)),
    ("nl", 0, |e, _, k| {
        e.output.push('\n');
        k(e)
    }),
    ("atom_codes", 2, |e, a, k| text_convert(e, a, k, TextForm::Codes, false)),
    ("atom_chars", 2, |e, a, k| text_convert(e, a, k, TextForm::Chars, false)),
    ("number_codes", 2, |e, a, k| text_convert(e, a, k, TextForm::Codes, true)),
    ("number_chars", 2, |e, a, k| text_convert(e, a, k, TextForm::Chars, true)),
    ("atom_length", 2, atom_length),
    ("atom_number", 2, atom_number),
    ("atom_concat", 3, atom_concat),
    ("char_code", 2, char_code),
    ("sort", 2, |e, a, k| sort(e, a, k, true)),
    ("msort", 2, |e, a, k| sort(e, a, k, false)),
];

/// Looks a builtin up by name and arity.
pub fn lookup(name: &str, arity: u32) -> Option<Builtin> {
    TABLE.iter().find(|(n, a, _)| *n == name && *a == arity).map(|(_, _, f)| *f).or_else(|| crate::tabletop::lookup(name, arity))
}

/// True for builtins and control constructs (which programs may not redefine).
pub fn is_builtin(name: &str, arity: usize) -> bool {
    let arity = arity as u32;
    lookup(name, arity).is_some()
        || matches!((name, arity), (",", 2) | (";", 2) | ("->", 2) | ("*->", 2) | ("\\+", 1) | ("not", 1) | ("true", 0) | ("fail", 0) | ("false", 0))
        || (name == "call" && arity >= 1)
}

fn mode_error(e: &Engine, what: &str) -> Halt {
    e.error(ErrorClass::CallModeError, "tablog::builtin::mode", format!("invalid arguments: {what}"))
}

fn type_check(e: &mut Engine, a: TermRef, k: Cont, ok: fn(Cell) -> bool) -> Res {
    let d = e.heap.deref(a);
    let c = e.heap.cell(d);
    let c = if c == Cell::Ref(d) { Cell::Ref(d) } else { c };
    if ok(c) {
        k(e)
    } else {
        Ok(())
    }
}

fn unify_then(e: &mut Engine, a: TermRef, b: TermRef, k: Cont) -> Res {
    let m = e.heap.mark();
    let r = if e.heap.unify(a, b) { k(e) } else { Ok(()) };
    e.heap.undo(m);
    r
}

fn unify(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    unify_then(e, args, args + 1, k)
}

fn not_unify(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let m = e.heap.mark();
    let unifiable = e.heap.unify(args, args + 1);
    e.heap.undo(m);
    if unifiable {
        Ok(())
    } else {
        k(e)
    }
}

fn order(e: &Engine, args: TermRef) -> Ordering {
    let interner = &e.prog.interner;
    e.heap.compare(args, args + 1, &|s| interner.name(s).to_string())
}

fn compare(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let o = {
        let interner = &e.prog.interner;
        e.heap.compare(args + 1, args + 2, &|s| interner.name(s).to_string())
    };
    let name = match o {
        Ordering::Less => "<",
        Ordering::Equal => "=",
        Ordering::Greater => ">",
    };
    let s = e.prog.interner.lookup(name).unwrap_or(sym::EQUALS);
    let t = e.heap.push(Cell::Atom(s));
    unify_then(e, args, t, k)
}

fn is(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let v = match arith::eval(e, args + 1)? {
        Num::Float(x) => Num::Float(crate::ir::pretty::problog_round(x)),
        n => n,
    };
    let t = e.heap.push(v.cell());
    unify_then(e, args, t, k)
}

fn num_cmp(e: &mut Engine, args: TermRef, k: Cont, test: fn(Ordering) -> bool) -> Res {
    let x = arith::eval(e, args)?;
    let y = arith::eval(e, args + 1)?;
    if test(arith::compare(x, y)) {
        k(e)
    } else {
        Ok(())
    }
}

fn int_arg(e: &Engine, t: TermRef) -> Option<i64> {
    match e.heap.cell(e.heap.deref(t)) {
        Cell::Int(i) => Some(i),
        _ => None,
    }
}

fn between(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let lo = int_arg(e, args).ok_or_else(|| mode_error(e, "between/3 needs an integer lower bound"))?;
    let hi = match e.heap.cell(e.heap.deref(args + 1)) {
        Cell::Int(i) => i,
        Cell::Atom(a) if matches!(e.name(a), "inf" | "infinite") => i64::MAX,
        _ => return Err(mode_error(e, "between/3 needs an integer upper bound")),
    };
    if let Some(x) = int_arg(e, args + 2) {
        return if lo <= x && x <= hi { k(e) } else { Ok(()) };
    }
    if !e.heap.is_var(args + 2) {
        return Err(mode_error(e, "between/3: third argument must be an integer or unbound"));
    }
    let mut i = lo;
    while i <= hi {
        let t = e.heap.push(Cell::Int(i));
        unify_then(e, args + 2, t, k)?;
        e.heap.cells.pop();
        if i == i64::MAX {
            break;
        }
        i += 1;
    }
    Ok(())
}

fn succ(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    match (int_arg(e, args), int_arg(e, args + 1)) {
        (Some(a), _) if a >= 0 => {
            let t = e.heap.push(Cell::Int(a + 1));
            unify_then(e, args + 1, t, k)
        }
        (None, Some(b)) if b > 0 => {
            let t = e.heap.push(Cell::Int(b - 1));
            unify_then(e, args, t, k)
        }
        (None, Some(0)) => Ok(()),
        _ => Err(mode_error(e, "succ/2 needs a non-negative integer")),
    }
}

fn plus(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let (a, b, c) = (int_arg(e, args), int_arg(e, args + 1), int_arg(e, args + 2));
    let (slot, v) = match (a, b, c) {
        (Some(a), Some(b), _) => (args + 2, a + b),
        (Some(a), None, Some(c)) => (args + 1, c - a),
        (None, Some(b), Some(c)) => (args, c - b),
        _ => return Err(mode_error(e, "plus/3 needs two integer arguments")),
    };
    let t = e.heap.push(Cell::Int(v));
    unify_then(e, slot, t, k)
}

fn functor(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let t = e.heap.deref(args);
    match e.heap.cell(t) {
        Cell::Ref(_) => {
            let name = e.heap.deref(args + 1);
            let n = int_arg(e, args + 2).ok_or_else(|| mode_error(e, "functor/3 needs an arity"))?;
            let built = match e.heap.cell(name) {
                Cell::Atom(f) if n > 0 => {
                    let vars: Vec<TermRef> = (0..n).map(|_| e.heap.new_var()).collect();
                    e.heap.compound(f, &vars)
                }
                c if n == 0 && !matches!(c, Cell::Ref(_)) => name,
                _ => return Err(mode_error(e, "functor/3 needs an atomic name")),
            };
            unify_then(e, args, built, k)
        }
        Cell::Functor(f, n) => {
            let name = e.heap.push(Cell::Atom(f));
            let arity = e.heap.push(Cell::Int(n as i64));
            let m = e.heap.mark();
            let r = if e.heap.unify(args + 1, name) && e.heap.unify(args + 2, arity) { k(e) } else { Ok(()) };
            e.heap.undo(m);
            r
        }
        _ => {
            let arity = e.heap.push(Cell::Int(0));
            let m = e.heap.mark();
            let r = if e.heap.unify(args + 1, t) && e.heap.unify(args + 2, arity) { k(e) } else { Ok(()) };
            e.heap.undo(m);
            r
        }
    }
}

fn arg(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let t = e.heap.deref(args + 1);
    let Cell::Functor(_, n) = e.heap.cell(t) else {
        return Err(mode_error(e, "arg/3 needs a compound second argument"));
    };
    match int_arg(e, args) {
        Some(i) if i >= 1 && i <= n as i64 => unify_then(e, args + 2, t + i as u32, k),
        Some(_) => Ok(()),
        None => {
            for i in 1..=n {
                let idx = e.heap.push(Cell::Int(i as i64));
                let m = e.heap.mark();
                let r = if e.heap.unify(args, idx) && e.heap.unify(args + 2, t + i) { k(e) } else { Ok(()) };
                e.heap.undo(m);
                r?;
            }
            Ok(())
        }
    }
}

fn univ(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let t = e.heap.deref(args);
    match e.heap.cell(t) {
        Cell::Ref(_) => {
            let items = e.heap.list_items(args + 1).ok_or_else(|| mode_error(e, "=../2 needs a proper list"))?;
            let Some((&head, rest)) = items.split_first() else {
                return Err(mode_error(e, "=../2 needs a non-empty list"));
            };
            let h = e.heap.deref(head);
            let built = match e.heap.cell(h) {
                Cell::Atom(f) => e.heap.compound(f, rest),
                _ if rest.is_empty() => h,
                _ => return Err(mode_error(e, "=../2 needs an atom as functor")),
            };
            unify_then(e, args, built, k)
        }
        Cell::Functor(f, n) => {
            let name = e.heap.push(Cell::Atom(f));
            let mut items = vec![name];
            items.extend((1..=n).map(|i| t + i));
            let list = e.heap.list(&items, None);
            unify_then(e, args + 1, list, k)
        }
        _ => {
            let list = e.heap.list(&[t], None);
            unify_then(e, args + 1, list, k)
        }
    }
}

fn copy_term(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let key = e.keys.encode(&e.heap, args);
    let copy = e.keys.decode(key, &mut e.heap);
    unify_then(e, args + 1, copy, k)
}

fn length(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    if let Some(items) = e.heap.list_items(args) {
        let t = e.heap.push(Cell::Int(items.len() as i64));
        return unify_then(e, args + 1, t, k);
    }
    match int_arg(e, args + 1) {
        Some(n) if n >= 0 => {
            let vars: Vec<TermRef> = (0..n).map(|_| e.heap.new_var()).collect();
            let list = e.heap.list(&vars, None);
            unify_then(e, args, list, k)
        }
        _ => Err(mode_error(e, "length/2 needs a proper list or an integer length")),
    }
}

/// Deterministic findall: each solution's template instance, in order.
fn findall(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let mut keys = Vec::new();
    e.all_solutions(args + 1, &mut |e, lits| {
        if !lits.is_empty() {
            return Err(e.error(
                ErrorClass::UnsupportedFeature,
                "tablog::builtin::probabilistic_findall",
                "findall/3 over a goal that depends on probabilistic facts is not supported yet".into(),
            ));
        }
        keys.push(e.keys.encode(&e.heap, args));
        Ok(())
    })?;
    let items: Vec<TermRef> = keys.iter().map(|&key| e.keys.decode(key, &mut e.heap)).collect();
    let list = e.heap.list(&items, None);
    unify_then(e, args + 2, list, k)
}

fn forall(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let mut counter_example = false;
    let tag = e.fresh_tag();
    let r = e.solve(args, &mut |e: &mut Engine| {
        let mut holds = false;
        let inner = e.fresh_tag();
        let r = e.solve(args + 1, &mut |_: &mut Engine| {
            holds = true;
            Err(Halt::Commit(inner))
        });
        match r {
            Err(Halt::Commit(t)) if t == inner => {}
            other => other?,
        }
        if holds {
            Ok(())
        } else {
            counter_example = true;
            Err(Halt::Commit(tag))
        }
    });
    match r {
        Err(Halt::Commit(t)) if t == tag => {}
        other => other?,
    }
    if counter_example {
        Ok(())
    } else {
        k(e)
    }
}

fn once(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let tag = e.fresh_tag();
    match e.solve(args, &mut |e: &mut Engine| {
        k(e)?;
        Err(Halt::Commit(tag))
    }) {
        Err(Halt::Commit(t)) if t == tag => Ok(()),
        other => other,
    }
}

fn ignore(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let tag = e.fresh_tag();
    let mut found = false;
    match e.solve(args, &mut |e: &mut Engine| {
        found = true;
        k(e)?;
        Err(Halt::Commit(tag))
    }) {
        Err(Halt::Commit(t)) if t == tag => Ok(()),
        Ok(()) if !found => k(e),
        other => other,
    }
}

fn write(e: &mut Engine, args: TermRef, k: Cont, newline: bool) -> Res {
    let d = e.heap.deref(args);
    let text = match e.heap.cell(d) {
        Cell::Atom(a) | Cell::Str(a) => e.name(a).to_string(),
        _ => e.show(d),
    };
    e.output.push_str(&text);
    if newline {
        e.output.push('\n');
    }
    k(e)
}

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
    if s.contains(['.', 'e', 'E']) && s.chars().next().is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+') {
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
                    let s = e.prog.interner.lookup(&c.to_string());
                    match s {
                        Some(s) => e.heap.push(Cell::Atom(s)),
                        None => e.heap.push(Cell::Int(c as i64)),
                    }
                }
            })
            .collect();
        if matches!(form, TextForm::Chars) && items.iter().any(|&i| matches!(e.heap.cell(i), Cell::Int(_))) {
            return Err(mode_error(e, "atom_chars/2 on characters unknown to the program is not supported"));
        }
        let list = e.heap.list(&items, None);
        return unify_then(e, args + 1, list, k);
    }
    let items = e.heap.list_items(args + 1).ok_or_else(|| mode_error(e, "expected a text or a list"))?;
    let mut s = String::new();
    for it in items {
        let d = e.heap.deref(it);
        match e.heap.cell(d) {
            Cell::Int(c) => s.push(char::from_u32(c as u32).ok_or_else(|| mode_error(e, "invalid character code"))?),
            Cell::Atom(a) => s.push_str(e.name(a)),
            _ => return Err(mode_error(e, "expected a list of characters or codes")),
        }
    }
    let cell = if number {
        match parse_number(&s) {
            Some(c) => c,
            None => return Err(e.error(ErrorClass::TypeError, "tablog::builtin::syntax", format!("`{s}` is not a number"))),
        }
    } else {
        return Err(mode_error(e, "creating new atoms from text at grounding time is not supported"));
    };
    let t = e.heap.push(cell);
    unify_then(e, args, t, k)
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
        _ => Err(mode_error(e, "atom_number/2 needs an atom")),
    }
}

fn atom_concat(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    match (text_of(e, args), text_of(e, args + 1)) {
        (Some(a), Some(b)) if !e.heap.is_var(args) && !e.heap.is_var(args + 1) => {
            let joined = format!("{a}{b}");
            match e.prog.interner.lookup(&joined) {
                Some(s) => {
                    let t = e.heap.push(Cell::Atom(s));
                    unify_then(e, args + 2, t, k)
                }
                None => match text_of(e, args + 2) {
                    // The result is not an atom of the program, so it can only fail to match
                    // a bound third argument; an unbound one would need a new atom.
                    Some(_) => Ok(()),
                    None => Err(mode_error(e, "atom_concat/3 would create an atom unknown to the program")),
                },
            }
        }
        _ => Err(mode_error(e, "atom_concat/3 needs its first two arguments bound")),
    }
}

fn char_code(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    if let Some(text) = text_of(e, args).filter(|_| !e.heap.is_var(args)) {
        let c = text.chars().next().ok_or_else(|| mode_error(e, "char_code/2 needs a character"))?;
        let t = e.heap.push(Cell::Int(c as i64));
        return unify_then(e, args + 1, t, k);
    }
    Err(mode_error(e, "char_code/2 needs a bound character"))
}

fn sort(e: &mut Engine, args: TermRef, k: Cont, dedup: bool) -> Res {
    let mut items = e.heap.list_items(args).ok_or_else(|| mode_error(e, "sort/2 needs a proper list"))?;
    {
        let heap = &e.heap;
        let interner = &e.prog.interner;
        let names = |s| interner.name(s).to_string();
        items.sort_by(|&a, &b| heap.compare(a, b, &names));
        if dedup {
            items.dedup_by(|a, b| heap.compare(*a, *b, &names) == Ordering::Equal);
        }
    }
    let list = e.heap.list(&items, None);
    unify_then(e, args + 1, list, k)
}

