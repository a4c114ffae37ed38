//! tablog: the front end of the tablog compiler: the CLI's commands, the REPL, the `sim` and
//! `explore` commands and the paper's placement experiment, over [`tablog_core`] (the pipeline),
//! [`tablog_sim`] (the physics) and [`tablog_tabletop`] (the bridge between them).
//!
//! [`session`] makes the session every front end here uses: the standard builtins plus the
//! tabletop's, reading the real file system (within the limits [`configure_files`] sets).
#![forbid(unsafe_code)]

pub mod experiment;
pub mod output;
pub mod repl;
pub mod tabletop_cli;

use std::sync::{Arc, OnceLock};
use tablog_core::ground::builtins::Builtins;
use tablog_core::loader::FileSystem;
use tablog_core::Session;

/// How this process's sessions see the disk (set once from `--sandbox` and `--max-file-size`).
static FILES: OnceLock<FileSystem> = OnceLock::new();

/// Sets the file limits of every session made afterwards; only the first call counts.
pub fn configure_files(files: FileSystem) {
    let _ = FILES.set(files);
}

/// A session with every builtin (the standard ones and `library(tabletop)`) that reads files
/// from disk and opens SQLite databases (`sqlite_load/1,2`).
pub fn session() -> Session {
    Session::new()
        .with_builtins(Builtins::standard().with(tablog_tabletop::extension()))
        .with_loader(Arc::new(tablog_sqlite::DiskWithSqlite {
            files: FILES.get().cloned().unwrap_or_default(),
        }))
}
