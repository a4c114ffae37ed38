//! tablog-core: the ProbLog / DTProbLog compiler, without files, terminals or physics.
//!
//! Pipeline (see ARCHITECTURE.md): [`syntax`] (logos + lalrpop) → [`lower`] → [`ir`] →
//! [`ground`] (tabled resolution) → [`circuit`] (shared BDD) → [`evaluate`] (semirings).
//! [`dt`] (DTProbLog strategies), [`map`] (MAP) and [`mpe`] (the most probable world) optimise
//! over the circuit; [`sample`], [`explain`] and [`lfi`] work on the ground program.
//! [`session::Session`] drives it. Files are read only through the [`loader::Loader`] a session
//! is given, and builtins beyond the standard ones (the tabletop's) come in through
//! [`builtins::Builtins`], so a front end decides what a program may reach.
#![forbid(unsafe_code)]

pub mod bounds;
pub mod circuit;
pub mod diagnostics;
pub mod dt;
pub mod eliminate;
pub mod evaluate;
pub mod explain;
pub mod ground;
pub mod ir;
pub mod label;
pub mod lfi;
pub mod loader;
pub mod lower;
pub mod map;
pub mod mpe;
pub mod pyrandom;
pub mod sample;
pub mod session;
mod slots;
pub mod source;
pub mod stdlib;
pub mod syntax;
pub mod term;

pub use session::Session;
pub use term::{Literal, Term};
