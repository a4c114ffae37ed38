//! The builtin registry: name/arity → Rust primitive. Control constructs (`,` `;` `->` `\+`
//! `call/N`) live in the engine; everything else a program can call without defining it is
//! here, one file per family. Library-only primitives are `$`-prefixed and wrapped by
//! `stdlib/*.pl`, so a program that does not load the library may define the public name.
//!
//! Builtins add no literals of their own, except the collecting ones (`findall/3`, `all/3`),
//! whose result lists are conditioned on which solutions hold.

use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;

pub type Builtin = fn(&mut Engine, TermRef, Cont) -> Res;

pub mod arith;
pub mod collect;
pub mod compare;
pub mod program;
pub mod control;
pub mod terms;
pub mod text;

const FAMILIES: &[&[(&str, u32, Builtin)]] = &[compare::TABLE, arith::TABLE, terms::TABLE, control::TABLE, text::TABLE, collect::TABLE, program::TABLE];

/// Looks a builtin up by name and arity.
pub fn lookup(name: &str, arity: u32) -> Option<Builtin> {
    FAMILIES.iter().flat_map(|t| t.iter()).find(|(n, a, _)| *n == name && *a == arity).map(|(_, _, f)| *f).or_else(|| crate::tabletop::lookup(name, arity))
}

/// True for builtins and control constructs (which programs may not redefine).
pub fn is_builtin(name: &str, arity: usize) -> bool {
    let arity = arity as u32;
    lookup(name, arity).is_some()
        || matches!((name, arity), (",", 2) | (";", 2) | ("->", 2) | ("*->", 2) | ("\\+", 1) | ("not", 1) | ("true", 0) | ("fail", 0) | ("false", 0))
        || (name == "call" && arity >= 1)
}

/// A `CallModeError` for arguments of the wrong mode or type.
pub(crate) fn mode_error(e: &Engine, what: &str) -> Halt {
    e.error(ErrorClass::CallModeError, "tablog::builtin::mode", format!("invalid arguments: {what}"))
}

/// Unifies `a` and `b`, runs `k` on success, and undoes the bindings.
pub(crate) fn unify_then(e: &mut Engine, a: TermRef, b: TermRef, k: Cont) -> Res {
    let m = e.heap.mark();
    let r = if e.heap.unify(a, b) { k(e) } else { Ok(()) };
    e.heap.undo(m);
    r
}

pub(crate) fn int_arg(e: &Engine, t: TermRef) -> Option<i64> {
    match e.heap.cell(e.heap.deref(t)) {
        Cell::Int(i) => Some(i),
        _ => None,
    }
}
