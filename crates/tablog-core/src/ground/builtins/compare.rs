//! Unification and the standard order of terms: `= \\= == \\== @< @> @=< @>= compare/3`.

use super::{unify_then, Builtin};
use crate::ground::engine::{Cont, Engine, Res};
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::Cell;
use std::cmp::Ordering;

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("=", 2, unify),
    ("\\=", 2, not_unify),
    ("==", 2, |e, a, k| {
        if order(e, a) == Ordering::Equal {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("\\==", 2, |e, a, k| {
        if order(e, a) != Ordering::Equal {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("@<", 2, |e, a, k| {
        if order(e, a) == Ordering::Less {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("@>", 2, |e, a, k| {
        if order(e, a) == Ordering::Greater {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("@=<", 2, |e, a, k| {
        if order(e, a) != Ordering::Greater {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("@>=", 2, |e, a, k| {
        if order(e, a) != Ordering::Less {
            k(e)
        } else {
            Ok(())
        }
    }),
    ("compare", 3, compare),
];

fn unify(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    unify_then(e, args, args + 1, k)
}

fn not_unify(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let m = e.heap.mark();
    let unifiable = e.heap.unify(args, args + 1);
    e.heap.undo(m);
    e.occurs_check()?;
    if unifiable {
        Ok(())
    } else {
        k(e)
    }
}

fn order(e: &Engine, args: TermRef) -> Ordering {
    let interner = &e.interner;
    e.heap
        .compare(args, args + 1, &|s| interner.name(s).to_string())
}

fn compare(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let o = {
        let interner = &e.interner;
        e.heap
            .compare(args + 1, args + 2, &|s| interner.name(s).to_string())
    };
    let name = match o {
        Ordering::Less => "<",
        Ordering::Equal => "=",
        Ordering::Greater => ">",
    };
    let s = e.interner.lookup(name).unwrap_or(sym::EQUALS);
    let t = e.heap.push(Cell::Atom(s));
    unify_then(e, args, t, k)
}
