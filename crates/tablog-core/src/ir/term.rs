//! Terms as flat cells in index-based stores.
//!
//! A term is the index of its root cell. Compound terms are a [`Cell::Functor`] header followed
//! by one cell per argument; an argument is either atomic and inline, or a [`Cell::Ref`] to a
//! variable or to another header. In a clause template, [`Cell::Var`] is the clause-local
//! variable number and `Ref` indices are relative to the template start; on the engine heap an
//! unbound variable is a `Ref` to itself.

use super::symbol::Sym;

/// Heap addresses from here on name cells of the grounding heap's persistent ground area
/// (shared ground subterms of keys, decoded once and never undone); below it, the heap's
/// ordinary cells.
pub const GROUND_BASE: u32 = 1 << 31;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// Template only: clause-local variable number.
    Var(u32),
    /// Pointer to a variable or a compound header (self-pointer = unbound heap variable).
    Ref(u32),
    Atom(Sym),
    Int(i64),
    Float(f64),
    Str(Sym),
    /// Compound header: functor name and arity; the arguments follow.
    Functor(Sym, u32),
}

/// A clause or goal stored as a relocatable template.
#[derive(Clone, Debug, Default)]
pub struct Template {
    pub cells: Vec<Cell>,
    pub var_names: Vec<Sym>,
}

impl Template {
    /// Appends a root cell (for atomic or variable roots) or returns the header of a compound.
    pub fn root_of(&mut self, cell: Cell) -> u32 {
        match cell {
            Cell::Ref(h) => h,
            other => {
                self.cells.push(other);
                self.cells.len() as u32 - 1
            }
        }
    }
}

/// Name and arity: the key of a predicate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PredKey {
    pub name: Sym,
    pub arity: u32,
}
