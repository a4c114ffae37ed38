//! tablog: the front end of the tablog compiler: the CLI's commands, the REPL, the `sim` and
//! `explore` commands and the paper's placement experiment, over [`tablog_core`] (the pipeline),
//! [`tablog_sim`] (the physics) and [`tablog_tabletop`] (the bridge between them).
//!
//! [`session`] makes the session every front end here uses: the standard builtins plus the
//! tabletop's, reading the real file system.
#![forbid(unsafe_code)]

pub mod experiment;
pub mod output;
pub mod repl;
pub mod tabletop_cli;

use std::sync::Arc;
use tablog_core::ground::builtins::Builtins;
use tablog_core::Session;

/// A session with every builtin (the standard ones and `library(tabletop)`) that reads files
/// from disk and opens SQLite databases (`sqlite_load/1,2`).
pub fn session() -> Session {
    Session::new()
        .with_builtins(Builtins::standard().with(tablog_tabletop::extension()))
        .with_loader(Arc::new(tablog_sqlite::DiskWithSqlite))
}
