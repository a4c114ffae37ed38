//! Helpers shared by the integration tests (`mod common;` in each test file that uses them):
//! - `programs`: the example and golden `.pl` files (with their text) below some folders;
//! - `run_each`: one big-stack thread that runs every input of one program, each caught on
//!   its own, so that a panic names the input;
//! - `tablog`: runs the `tablog` binary from the crate root, returning exit code and output;
//! - `stratified_literal` and `derive`: the random body literals of the property tests and
//!   the brute-force evaluation of one world (a stratified fixpoint) they are checked against.

use proptest::prelude::*;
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

/// Runs `run` on each input on one thread with a 256 MiB stack (cut and garbled programs may
/// recurse deeply); each input is caught on its own, and a panic names `what` and the input.
#[allow(dead_code)]
pub fn run_each<F>(inputs: Vec<String>, what: String, run: F)
where
    F: Fn(&str) + Send + std::panic::RefUnwindSafe + 'static,
{
    let name = what.clone();
    let outcome = std::thread::Builder::new()
        .stack_size(256 << 20)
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
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A random body literal of a rule with head atom `head` (of `atoms` atoms): one of `options`,
/// an atom of the head's stratum or below (`atom(a, true)`), or an atom of a lower stratum
/// negated (`atom(a, false)`, where there is one), the options in that order.
#[allow(dead_code)]
pub fn stratified_literal<L: std::fmt::Debug + 'static>(
    head: usize,
    atoms: usize,
    stratum: impl Fn(usize) -> usize,
    mut options: Vec<BoxedStrategy<L>>,
    atom: fn(usize, bool) -> L,
) -> proptest::strategy::Union<BoxedStrategy<L>> {
    let s = stratum(head);
    let positive_atoms: Vec<usize> = (0..atoms).filter(|&a| stratum(a) <= s).collect();
    let negative_atoms: Vec<usize> = (0..atoms).filter(|&a| stratum(a) < s).collect();
    options.push(proptest::sample::select(positive_atoms).prop_map(move |a| atom(a, true)).boxed());
    if !negative_atoms.is_empty() {
        options.push(proptest::sample::select(negative_atoms).prop_map(move |a| atom(a, false)).boxed());
    }
    proptest::strategy::Union::new(options)
}

/// The atoms one world makes true: `rules` (head atom, body) fire stratum by stratum (strata
/// `0..strata`, `stratum` of an atom), each until nothing changes; `holds` says whether a
/// body literal holds, given the atoms derived so far.
#[allow(dead_code)]
pub fn derive<L, const N: usize>(
    rules: &[(usize, Vec<L>)],
    strata: usize,
    stratum: impl Fn(usize) -> usize,
    holds: impl Fn(&L, &[bool; N]) -> bool,
) -> [bool; N] {
    let mut truth = [false; N];
    for s in 0..strata {
        loop {
            let mut changed = false;
            for (h, body) in rules {
                if stratum(*h) != s || truth[*h] {
                    continue;
                }
                if body.iter().all(|l| holds(l, &truth)) {
                    truth[*h] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    truth
}
