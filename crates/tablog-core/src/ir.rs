//! Intermediate representation: interned symbols, flat-cell terms, and the program as clause
//! templates indexed by predicate. Produced by [`crate::lower`], consumed by [`crate::ground`].

pub mod pretty;
pub mod program;
pub mod symbol;
pub mod term;
