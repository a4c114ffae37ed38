//! tablog: a ProbLog / DTProbLog compiler. See ARCHITECTURE.md for the pipeline.
pub mod builtins;
pub mod diagnostics;
pub mod ground;
pub mod ir;
pub mod lower;
pub mod source;
pub mod syntax;
