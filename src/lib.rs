//! tablog: a ProbLog / DTProbLog compiler.
//!
//! Pipeline (see ARCHITECTURE.md): [`syntax`] (logos + lalrpop) → [`lower`] → [`ir`] →
//! [`ground`] (tabled resolution) → [`circuit`] (shared BDD) → [`evaluate`] (semirings).
//! [`session::Session`] drives it; `src/main.rs` is the CLI.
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

pub use session::Session;
