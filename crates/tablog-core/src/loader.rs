//! How a [`crate::Session`] reaches files: path → text, through the [`Loader`] it is given.
//!
//! The core reads nothing on its own. `consult/1`, `use_module/1` with a file, `csv_load/2`
//! and example files for learning all go through the session's loader: a front end that works
//! on the real disk passes [`FileSystem`]; tests, the Python package or a web playground pass
//! [`MemoryFiles`] (or their own loader) and so decide what a program can see.
//!
//! Databases (`:- sqlite_load('file.db').`, library(db)) are opened through the loader too,
//! as a [`Database`]: the core looks rows up through that trait and links no database
//! engine; the `tablog-sqlite` crate's loader opens SQLite files.

use std::collections::HashMap;
use std::fmt;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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

    /// The database in the file at `path` (`sqlite_load/1,2`); by default there is none.
    fn open_database(&self, path: &Path) -> io::Result<Arc<dyn Database>> {
        Err(io::Error::new(
            io::ErrorKind::Unsupported,
            format!("this front end opens no databases ({})", path.display()),
        ))
    }
}

/// One value of a database row: ProbLog's integers, floats and text (an atom carrying its
/// quotes, as ProbLog reads it); `Null` is the atom `null`.
#[derive(Clone, Debug, PartialEq)]
pub enum DbValue {
    Int(i64),
    Float(f64),
    Text(String),
    Null,
}

/// A table's name and its column names, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct TableSchema {
    pub name: String,
    pub columns: Vec<String>,
}

/// An open database whose tables become predicates: each call looks up only the rows whose
/// columns equal the call's bound arguments.
pub trait Database: fmt::Debug + Send + Sync {
    fn tables(&self) -> Vec<TableSchema>;

    /// The rows of `table` (all its columns, in order) whose column `i` equals `v` for every
    /// `(i, v)` of `bound`.
    fn rows(&self, table: &str, bound: &[(usize, DbValue)]) -> Result<Vec<Vec<DbValue>>, String>;
}

/// The real file system: only regular files (a FIFO, a device or a folder is refused, so
/// loading `/dev/zero` or a pipe cannot hang or fill the memory), at most `max_file_bytes`
/// each, and with `sandbox` set only files inside that folder (`--sandbox DIR`: `consult/1`,
/// `csv_load/2`, databases and example files alike; `..` and symbolic links are resolved
/// before the check).
#[derive(Clone, Debug)]
pub struct FileSystem {
    pub max_file_bytes: u64,
    pub sandbox: Option<PathBuf>,
}

/// The default cap on one file read through [`FileSystem`] (`--max-file-size`).
pub const DEFAULT_MAX_FILE_BYTES: u64 = 256 << 20;

impl Default for FileSystem {
    fn default() -> Self {
        FileSystem {
            max_file_bytes: DEFAULT_MAX_FILE_BYTES,
            sandbox: None,
        }
    }
}

/// `path` with symbolic links and `..` resolved, also when it does not exist: its deepest
/// existing ancestor canonicalized, then the rest of it applied lexically.
fn resolved(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut base = absolute.as_path();
    let mut rest = Vec::new();
    loop {
        if let Ok(real) = base.canonicalize() {
            let mut out = real;
            for part in rest.iter().rev() {
                match part {
                    std::path::Component::ParentDir => {
                        out.pop();
                    }
                    std::path::Component::CurDir => {}
                    other => out.push(other.as_os_str()),
                }
            }
            return out;
        }
        match (base.parent(), base.components().next_back()) {
            (Some(parent), Some(last)) => {
                rest.push(last);
                base = parent;
            }
            _ => return absolute,
        }
    }
}

impl FileSystem {
    /// Whether `path` lies outside the sandbox (never, without one). Decided on the resolved
    /// path whether or not the file exists, so that a program cannot tell whether a file
    /// outside the sandbox exists: both are refused the same way.
    pub fn outside_sandbox(&self, path: &Path) -> bool {
        let Some(root) = &self.sandbox else {
            return false;
        };
        let root = root.canonicalize().unwrap_or_else(|_| resolved(root));
        !resolved(path).starts_with(&root)
    }

    /// Whether `path` may be opened: inside the sandbox (if any) and a regular file.
    pub fn check(&self, path: &Path) -> io::Result<()> {
        if self.outside_sandbox(path) {
            if let Some(root) = &self.sandbox {
                return Err(io::Error::new(
                    io::ErrorKind::PermissionDenied,
                    format!(
                        "it is outside the sandbox folder {} (`--sandbox`)",
                        root.display()
                    ),
                ));
            }
        }
        let meta = std::fs::metadata(path)?;
        if !meta.is_file() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "it is not a regular file (a folder, a pipe or a device)",
            ));
        }
        if meta.len() > self.max_file_bytes {
            return Err(too_big(self.max_file_bytes));
        }
        Ok(())
    }
}

fn too_big(limit: u64) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidData,
        if limit >= 1 << 20 {
            format!(
                "it is larger than the {} MiB a file may have (`--max-file-size`)",
                limit >> 20
            )
        } else {
            format!("it is larger than the {limit} bytes a file may have (`--max-file-size`)")
        },
    )
}

impl Loader for FileSystem {
    fn read(&self, path: &Path) -> io::Result<String> {
        use std::io::Read;
        self.check(path)?;
        // Read at most one byte past the cap: a file that grows while read is still cut off.
        let mut bytes = Vec::new();
        std::fs::File::open(path)?
            .take(self.max_file_bytes.saturating_add(1))
            .read_to_end(&mut bytes)?;
        if bytes.len() as u64 > self.max_file_bytes {
            return Err(too_big(self.max_file_bytes));
        }
        String::from_utf8(bytes).map_err(|e| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!(
                    "it is not UTF-8 text (invalid byte at offset {})",
                    e.utf8_error().valid_up_to()
                ),
            )
        })
    }

    fn exists(&self, path: &Path) -> bool {
        // Outside the sandbox every path "exists": reading it then reports the sandbox.
        self.outside_sandbox(path) || path.is_file()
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
    use super::{FileSystem, Loader, MemoryFiles};
    use std::path::Path;

    /// Outside the sandbox a missing file and an existing one are refused alike, so a
    /// program cannot probe what exists there; inside, a missing file is just missing.
    #[test]
    fn the_sandbox_hides_what_exists_outside_it() {
        let base = std::env::temp_dir().join(format!("tablog-sandbox-{}", std::process::id()));
        let inside = base.join("inside");
        std::fs::create_dir_all(&inside).expect("folders");
        std::fs::write(base.join("secret.pl"), "s.").expect("file");
        std::fs::write(inside.join("ok.pl"), "ok.").expect("file");
        let fs = FileSystem {
            sandbox: Some(inside.clone()),
            ..FileSystem::default()
        };
        let existing = inside.join("../secret.pl");
        let missing = inside.join("../missing.pl");
        for path in [&existing, &missing] {
            assert!(fs.exists(path), "{}", path.display());
            let e = fs.read(path).expect_err("outside");
            assert_eq!(e.kind(), std::io::ErrorKind::PermissionDenied);
        }
        assert_eq!(fs.read(&inside.join("ok.pl")).expect("inside"), "ok.");
        assert!(!fs.exists(&inside.join("nope.pl")));
        assert!(fs.outside_sandbox(Path::new("/etc/passwd")));
        assert!(!fs.outside_sandbox(&inside.join("sub/../ok.pl")));
        let _ = std::fs::remove_dir_all(&base);
    }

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
