//! Term construction and inspection: `functor/3 arg/3 =../2 copy_term/2 length/2 sort/2 msort/2`
//! and the type checks (`var/1` … `is_list/1`).

use super::{int_arg, mode_error, unify_then, Builtin};
use crate::diagnostics::ErrorClass;
use crate::ground::engine::Halt;
use crate::ground::engine::{Cont, Engine, Res};
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::Cell;
use std::cmp::Ordering;

/// The most arguments or list elements `functor/3` and `length/2` build at once: beyond it
/// the term would not fit in memory, and the call is a grounding-limit error instead.
const MAX_BUILT_TERM: i64 = 10_000_000;

fn too_large(e: &Engine, what: &str, n: i64) -> Halt {
    e.error(
        ErrorClass::GroundingLimit,
        "tablog::builtin::term_size",
        format!("{what} would build a term of {n} arguments or list elements, more than {MAX_BUILT_TERM}"),
    )
}

pub const TABLE: &[(&str, u32, Builtin)] = &[
    (
        "var",
        1,
        |e, a, k| if e.heap.is_var(a) { k(e) } else { Ok(()) },
    ),
    (
        "nonvar",
        1,
        |e, a, k| if !e.heap.is_var(a) { k(e) } else { Ok(()) },
    ),
    ("atom", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Atom(_)))
    }),
    ("number", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Int(_) | Cell::Float(_)))
    }),
    ("integer", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Int(_)))
    }),
    ("float", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Float(_)))
    }),
    ("atomic", 1, |e, a, k| {
        type_check(e, a, k, |c| !matches!(c, Cell::Functor(..) | Cell::Ref(_)))
    }),
    ("compound", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Functor(..)))
    }),
    ("callable", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Functor(..) | Cell::Atom(_)))
    }),
    ("string", 1, |e, a, k| {
        type_check(e, a, k, |c| matches!(c, Cell::Str(_)))
    }),
    (
        "is_list",
        1,
        |e, a, k| if is_list(e, a) { k(e) } else { Ok(()) },
    ),
    (
        "ground",
        1,
        |e, a, k| if e.heap.is_ground(a) { k(e) } else { Ok(()) },
    ),
    ("functor", 3, functor),
    ("arg", 3, arg),
    ("=..", 2, univ),
    ("copy_term", 2, copy_term),
    ("length", 2, length),
    ("sort", 2, |e, a, k| sort(e, a, k, true)),
    ("msort", 2, |e, a, k| sort(e, a, k, false)),
];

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

fn functor(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let t = e.heap.deref(args);
    match e.heap.cell(t) {
        Cell::Ref(_) => {
            let name = e.heap.deref(args + 1);
            let n =
                int_arg(e, args + 2).ok_or_else(|| mode_error(e, "functor/3 needs an arity"))?;
            if n > MAX_BUILT_TERM {
                return Err(too_large(e, "functor/3", n));
            }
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
            let r = if e.heap.unify(args + 1, name) && e.heap.unify(args + 2, arity) {
                k(e)
            } else {
                Ok(())
            };
            e.heap.undo(m);
            r
        }
        _ => {
            let arity = e.heap.push(Cell::Int(0));
            let m = e.heap.mark();
            let r = if e.heap.unify(args + 1, t) && e.heap.unify(args + 2, arity) {
                k(e)
            } else {
                Ok(())
            };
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
                let r = if e.heap.unify(args, idx) && e.heap.unify(args + 2, t + i) {
                    k(e)
                } else {
                    Ok(())
                };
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
            let items = e
                .heap
                .list_items(args + 1)
                .ok_or_else(|| mode_error(e, "=../2 needs a proper list"))?;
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
    let before = e.heap.mark();
    let copy = e.keys.copy_fresh(&mut e.heap, args);
    // The copy's size counts towards the budgets' step count.
    e.charge_growth(before, 1)?;
    unify_then(e, args + 1, copy, k)
}

fn length(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    if let Some(items) = e.heap.list_items(args) {
        let t = e.heap.push(Cell::Int(items.len() as i64));
        return unify_then(e, args + 1, t, k);
    }
    match int_arg(e, args + 1) {
        Some(n) if n > MAX_BUILT_TERM => Err(too_large(e, "length/2", n)),
        Some(n) if n >= 0 => {
            e.charge(n as u64)?;
            let vars: Vec<TermRef> = (0..n).map(|_| e.heap.new_var()).collect();
            let list = e.heap.list(&vars, None);
            unify_then(e, args, list, k)
        }
        _ => Err(mode_error(
            e,
            "length/2 needs a proper list or an integer length",
        )),
    }
}

fn sort(e: &mut Engine, args: TermRef, k: Cont, dedup: bool) -> Res {
    let mut items = e
        .heap
        .list_items(args)
        .ok_or_else(|| mode_error(e, "sort/2 needs a proper list"))?;
    e.charge(items.len() as u64 * 4)?;
    {
        let heap = &e.heap;
        let interner = &e.interner;
        let names = |s| interner.name(s).to_string();
        items.sort_by(|&a, &b| heap.compare(a, b, &names));
        if dedup {
            items.dedup_by(|a, b| heap.compare(*a, *b, &names) == Ordering::Equal);
        }
    }
    let list = e.heap.list(&items, None);
    unify_then(e, args + 1, list, k)
}

/// ProbLog 2.3's `is_list/1`: `[]`, or a list cell whose last tail is `[]` or unbound (so a
/// partial list `[a|_]` is a list, a bare variable is not).
pub(super) fn is_list(e: &Engine, t: TermRef) -> bool {
    let mut cur = e.heap.deref(t);
    let mut cells = 0usize;
    loop {
        match e.heap.cell(cur) {
            Cell::Atom(sym::NIL) => return true,
            Cell::Functor(sym::DOT, 2) => {
                cells += 1;
                cur = e.heap.deref(cur + 2);
            }
            _ => return cells > 0 && e.heap.is_var(cur),
        }
    }
}
