//! tablog: a ProbLog / DTProbLog compiler.
//!
//! Pipeline (see ARCHITECTURE.md): [`syntax`] (logos + lalrpop) → [`lower`] → [`ir`] →
//! [`ground`] (tabled resolution) → [`circuit`] (shared BDD) → [`evaluate`] (semirings).
//! [`session::Session`] drives it; `src/main.rs` is the CLI. [`sim`] is the simulated robot
//! tabletop (physics only) and [`tabletop`] binds it to the logic as `library(tabletop)`.
pub mod builtins;
pub mod circuit;
pub mod diagnostics;
pub mod evaluate;
pub mod ground;
pub mod ir;
pub mod lower;
pub mod output;
pub mod session;
pub mod sim;
pub mod source;
pub mod stdlib;
pub mod syntax;
pub mod tabletop;

pub use session::Session;
