//! ProbLog's `-L DIR`: folders + a library name → the file `:- use_module(library(NAME)).`
//! loads when no bundled library has that name.

use super::Session;
use std::path::{Path, PathBuf};

impl Session {
    /// Adds a folder searched for `:- use_module(library(NAME)).` as `DIR/NAME.pl`, before
    /// the bundled libraries (ProbLog's `-L DIR`; folders given first are searched first).
    pub fn add_library_dir(&mut self, dir: &Path) {
        self.library_dirs.push(dir.to_path_buf());
    }

    /// `NAME.pl` (or `NAME`) in the first library folder that has it.
    pub(super) fn library_file(&self, name: &str) -> Option<PathBuf> {
        self.library_dirs.iter().find_map(|d| {
            [d.join(format!("{name}.pl")), d.join(name)]
                .into_iter()
                .find(|p| self.loader.exists(p))
        })
    }

    pub(super) fn library_dirs_text(&self) -> String {
        let dirs: Vec<String> = self
            .library_dirs
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        dirs.join(", ")
    }
}
