//! Helpers shared by the integration tests (`mod common;` in each test file that uses them):
//! - `programs`: the example and golden `.pl` files (with their text) below some folders;
//! - `run_each`: one big-stack thread that runs every input of one program, each caught on
//!   its own, so that a panic names the input;
//! - `tablog`: runs the `tablog` binary from the crate root, returning exit code and output;
//! - `slow_to_compile`: a program that grounds at once and compiles for minutes (interrupts).
//!
//! The random-program helpers of the property tests live in `tablog-core`'s tests.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every `.pl` file below the given folders (relative to the crate root) with its text,
/// sorted by path.
#[allow(dead_code)]
pub fn programs(folders: &[&str]) -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = folders.iter().map(|f| root.join(f)).collect();
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).expect("dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "pl") {
                let text = std::fs::read_to_string(&p).expect("read");
                out.push((p, text));
            }
        }
    }
    out.sort();
    out
}

/// Runs `run` on each input on one thread with the binary's 1 GiB stack (cut and garbled
/// programs may recurse as deep as the call-depth budget, and debug-build frames are large); each input is caught on its own, and a panic names `what` and the input.
#[allow(dead_code)]
pub fn run_each<F>(inputs: Vec<String>, what: String, run: F)
where
    F: Fn(&str) + Send + std::panic::RefUnwindSafe + 'static,
{
    let name = what.clone();
    let outcome = std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(move || {
            for input in &inputs {
                let result = std::panic::catch_unwind(|| run(input));
                assert!(result.is_ok(), "panic on {name}:\n{input}");
            }
        })
        .expect("spawn")
        .join();
    assert!(outcome.is_ok(), "panic on {what}");
}

/// Runs the `tablog` binary in the crate root: exit code (-1 if killed), stdout, stderr.
#[allow(dead_code)]
pub fn tablog(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run tablog");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A random graph (26 nodes, 165 probabilistic edges, a fixed linear congruential sequence)
/// whose `path(0,1)` grounds in milliseconds but compiles for minutes: for tests that stop a
/// compilation (the Python tests build the same graph).
#[allow(dead_code)]
pub fn slow_to_compile() -> String {
    let mut state = 3u64;
    let mut text = String::new();
    for i in 0..26 {
        for j in 0..26 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            if i != j && (state >> 33).is_multiple_of(4) {
                text.push_str(&format!("0.5::edge({i},{j}).\n"));
            }
        }
    }
    text + "path(X,Y) :- edge(X,Y).\npath(X,Y) :- edge(X,Z), path(Z,Y).\n"
}
