//! How a [`crate::Session`] reaches files: path → text, through the [`Loader`] it is given.
//!
//! The core reads nothing on its own. `consult/1`, `use_module/1` with a file, `csv_load/2`
//! and example files for learning all go through the session's loader: a front end that works
//! on the real disk passes [`FileSystem`]; tests, the Python package or a web playground pass
//! [`MemoryFiles`] (or their own loader) and so decide what a program can see.

use std::collections::HashMap;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

/// Where a session's files come from.
pub trait Loader: fmt::Debug + Send + Sync {
    /// The text of the file at `path`.
    fn read(&self, path: &Path) -> io::Result<String>;

    /// True when `path` names a readable file.
    fn exists(&self, path: &Path) -> bool;

    /// A name that is equal for two paths of the same file (a file is loaded once).
    fn canonical(&self, path: &Path) -> PathBuf {
        path.to_path_buf()
    }
}

/// The real file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct FileSystem;

impl Loader for FileSystem {
    fn read(&self, path: &Path) -> io::Result<String> {
        std::fs::read_to_string(path)
    }

    fn exists(&self, path: &Path) -> bool {
        path.is_file()
    }

    fn canonical(&self, path: &Path) -> PathBuf {
        path.canonicalize().unwrap_or_else(|_| path.to_path_buf())
    }
}

/// Files held in memory, by path (no other file exists); the default of a new session.
#[derive(Clone, Debug, Default)]
pub struct MemoryFiles {
    files: HashMap<PathBuf, String>,
}

impl MemoryFiles {
    pub fn new() -> MemoryFiles {
        MemoryFiles::default()
    }

    /// These files plus one at `path` (replacing an earlier one of that path).
    pub fn with(mut self, path: impl Into<PathBuf>, text: impl Into<String>) -> MemoryFiles {
        self.files.insert(normal(&path.into()), text.into());
        self
    }
}

/// `a/./b` and `a/c/../b` as `a/b`, so included paths find their files.
fn normal(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

impl Loader for MemoryFiles {
    fn read(&self, path: &Path) -> io::Result<String> {
        self.files
            .get(&normal(path))
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file in memory"))
    }

    fn exists(&self, path: &Path) -> bool {
        self.files.contains_key(&normal(path))
    }

    fn canonical(&self, path: &Path) -> PathBuf {
        normal(path)
    }
}

#[cfg(test)]
mod tests {
    use super::{Loader, MemoryFiles};
    use std::path::Path;

    #[test]
    fn memory_files_resolve_relative_paths() {
        let files = MemoryFiles::new().with("models/a.pl", "a.");
        assert!(files.exists(Path::new("models/./a.pl")));
        assert_eq!(
            files.read(Path::new("models/b/../a.pl")).expect("found"),
            "a."
        );
        assert!(!files.exists(Path::new("a.pl")));
        assert!(files.read(Path::new("b.pl")).is_err());
    }
}
