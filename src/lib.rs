//! tablog: a ProbLog / DTProbLog compiler.
//!
//! Pipeline (see ARCHITECTURE.md): [`syntax`] (logos + lalrpop) → [`lower`] → [`ir`] →
//! [`ground`] (tabled resolution) → [`circuit`] (shared BDD) → [`evaluate`] (semirings).
//! [`dt`] (DTProbLog strategies), [`map`] (MAP) and [`mpe`] (the most probable world) optimise
//! over the circuit.
//! [`session::Session`] drives it; `src/main.rs` is the CLI. [`sim`] is the simulated robot
//! tabletop (physics only) and [`tabletop`] binds it to the logic as `library(tabletop)`.
pub mod builtins;
pub mod circuit;
pub mod diagnostics;
pub mod dt;
pub mod evaluate;
pub mod experiment;
pub mod explain;
pub mod ground;
pub mod ir;
pub mod label;
pub mod lfi;
pub mod lower;
pub mod map;
pub mod mpe;
pub mod output;
pub mod repl;
pub mod sample;
pub mod session;
pub mod sim;
pub mod source;
pub mod stdlib;
pub mod syntax;
pub mod tabletop;

pub use session::Session;
