//! tablog: the front end of the tablog compiler: the CLI's commands, the REPL, the `sim` and
//! `explore` commands and the paper's placement experiment, over [`tablog_core`] (the pipeline),
//! [`tablog_sim`] (the physics) and [`tablog_tabletop`] (the bridge between them).
//!
//! [`session`] makes the session every front end here uses: the standard builtins plus the
//! tabletop's, reading the real file system (within the limits [`configure_files`] sets).
#![forbid(unsafe_code)]

pub mod experiment;
pub mod output;
pub mod progress;
pub mod repl;
pub mod tabletop_cli;
pub mod web;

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

/// The default of `--max-memory`: three quarters of the machine's memory (8 GiB where it
/// cannot be read).
pub fn default_memory_budget() -> usize {
    physical_memory().map_or(8 << 30, |m| m / 4 * 3)
}

/// Total memory of the machine in bytes, from /proc/meminfo (Linux).
fn physical_memory() -> Option<usize> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}
