//! The layering that ARCHITECTURE.md states, checked on the sources:
//! - no modules import each other, directly or through others: for every module, the graph of
//!   its child modules is acyclic (an edge from `a::x` to `b::y` counts as `a` → `b` among the
//!   children of their common parent; a module using its own parent's items, or its children,
//!   is the ordinary tree and not counted);
//! - the core depends on none of the front ends' crates (physics, terminal, command line).
//!
//! A module's imports are the `crate::…`, `super::…` and `self::…` paths in its files (with
//! `{a, b}` groups), resolved to the deepest module they name; comments are skipped. Cargo
//! itself enforces the graph of crates.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type ModPath = Vec<String>;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("source dir").flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn ident(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The paths (as segments) that start with `prefix` (e.g. `crate::`) in `code`; a `{a, b::c}`
/// group gives one path per member.
fn paths_after(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        out.extend(segments(rest));
    }
    out
}

/// The paths written at the start of `s`: `a::b::c` or a `{...}` group of them.
fn segments(s: &str) -> Vec<Vec<String>> {
    if let Some(group) = s.strip_prefix('{') {
        let mut depth = 0;
        let mut end = group.len();
        for (i, c) in group.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    end = i;
                    break;
                }
                '}' => depth -= 1,
                _ => {}
            }
        }
        let inner = &group[..end];
        let mut out = Vec::new();
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    out.extend(segments(inner[start..i].trim_start()));
                    start = i + 1;
                }
                _ => {}
            }
        }
        out.extend(segments(inner[start..].trim_start()));
        return out;
    }
    let mut path = Vec::new();
    let mut rest = s;
    loop {
        let name = ident(rest);
        if name.is_empty() {
            break;
        }
        path.push(name.to_string());
        rest = &rest[name.len()..];
        match rest.strip_prefix("::") {
            Some(r) if r.starts_with('{') => {
                return segments(r)
                    .into_iter()
                    .map(|tail| path.iter().cloned().chain(tail).collect())
                    .collect();
            }
            Some(r) => rest = r,
            None => break,
        }
    }
    if path.is_empty() {
        Vec::new()
    } else {
        vec![path]
    }
}

/// The module a file defines: `src/a/b.rs` is `a::b`, `lib.rs`/`main.rs` the root.
fn module_of(src: &Path, path: &Path) -> ModPath {
    let rel = path.strip_prefix(src).expect("below src");
    let mut out: ModPath = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = out.pop().expect("a file name");
    let stem = last.trim_end_matches(".rs");
    if !(out.is_empty() && (stem == "lib" || stem == "main")) && stem != "mod" {
        out.push(stem.to_string());
    }
    out
}

/// The deepest known module that `path` names.
fn resolve(path: &[String], modules: &BTreeSet<ModPath>) -> Option<ModPath> {
    (1..=path.len())
        .rev()
        .map(|n| path[..n].to_vec())
        .find(|p| modules.contains(p))
}

/// For every module, the graph of its child modules (edges from the imports below them).
fn module_graphs(src: &Path) -> BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<ModPath> = files.iter().map(|f| module_of(src, f)).collect();
    let mut graphs: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for m in &modules {
        if let Some((last, parent)) = m.split_last() {
            graphs
                .entry(parent.to_vec())
                .or_default()
                .entry(last.clone())
                .or_default();
        }
    }
    for path in &files {
        let module = module_of(src, path);
        let text = std::fs::read_to_string(path).expect("read source");
        let code: String = text
            .lines()
            .map(|l| l.split("//").next().unwrap_or(""))
            .collect::<Vec<_>>()
            .join("\n");
        let mut targets: Vec<ModPath> = paths_after(&code, "crate::");
        for p in paths_after(&code, "self::") {
            targets.push(module.iter().cloned().chain(p).collect());
        }
        for p in paths_after(&code, "super::") {
            let mut base = module.clone();
            let mut p = p.as_slice();
            base.pop();
            while let Some(rest) = p.strip_prefix(&["super".to_string()]) {
                base.pop();
                p = rest;
            }
            targets.push(base.into_iter().chain(p.iter().cloned()).collect());
        }
        for target in targets {
            let Some(target) = resolve(&target, &modules) else {
                continue;
            };
            let common = module
                .iter()
                .zip(&target)
                .take_while(|(a, b)| a == b)
                .count();
            if common == module.len() || common == target.len() {
                continue; // a parent or a child: the tree itself
            }
            let parent = module[..common].to_vec();
            let graph = graphs.entry(parent).or_default();
            graph
                .entry(module[common].clone())
                .or_default()
                .insert(target[common].clone());
        }
    }
    graphs
}

/// The strongly connected components with more than one module (Tarjan, recursive: the
/// graphs have a few dozen nodes).
fn cycles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'g str, usize>,
        low: BTreeMap<&'g str, usize>,
        stack: Vec<&'g str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'g>(s: &mut State<'g>, v: &'g str) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        for w in &s.graph[v] {
            if !s.index.contains_key(w.as_str()) {
                visit(s, w);
                let lw = s.low[w.as_str()];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(lw);
            } else if s.stack.contains(&w.as_str()) {
                let iw = s.index[w.as_str()];
                let lv = s.low.get_mut(v).expect("visited");
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                component.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

#[test]
fn no_crate_has_a_module_cycle() {
    let crates = workspace().join("crates");
    let mut checked = 0;
    let mut problems = Vec::new();
    for entry in std::fs::read_dir(&crates).expect("crates/").flatten() {
        let src = entry.path().join("src");
        if !src.is_dir() {
            continue;
        }
        for (parent, graph) in module_graphs(&src) {
            let found = cycles(&graph);
            let at = if parent.is_empty() {
                "the crate root".to_string()
            } else {
                parent.join("::")
            };
            if !found.is_empty() {
                let name = entry.file_name().to_string_lossy().into_owned();
                problems.push(format!("{name}, below {at}: {found:?}"));
            }
        }
        checked += 1;
    }
    assert!(checked >= 4, "every crate was checked");
    assert!(
        problems.is_empty(),
        "modules that import each other:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_checker_finds_a_cycle() {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    graph.insert("a".into(), ["b".to_string()].into());
    graph.insert("b".into(), ["c".to_string()].into());
    graph.insert("c".into(), ["a".to_string()].into());
    graph.insert("d".into(), ["a".to_string()].into());
    assert_eq!(
        cycles(&graph),
        vec![vec!["a".to_string(), "b".to_string(), "c".to_string()]]
    );
    let found = paths_after(
        "use crate::ground::x; my_crate::y; crate::lfi; use super::{a::{b, c}, d};",
        "crate::",
    );
    assert_eq!(
        found,
        vec![
            vec!["ground".to_string(), "x".to_string()],
            vec!["lfi".to_string()]
        ]
    );
    let group = paths_after("use super::{a::{b, c}, d};", "super::");
    let names: Vec<String> = group.iter().map(|p| p.join("::")).collect();
    assert_eq!(names, ["a::b", "a::c", "d"]);
}

/// The `[dependencies]` names of a crate's manifest.
fn dependencies(manifest: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(manifest).expect("Cargo.toml");
    let mut names = Vec::new();
    let mut in_deps = false;
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
        } else if in_deps && !line.is_empty() && !line.starts_with('#') {
            let name = line.split(['=', '.', ' ']).next().expect("a key");
            names.push(name.to_string());
        }
    }
    names
}

#[test]
fn the_core_depends_on_no_front_end() {
    let core = dependencies(&workspace().join("crates/tablog-core/Cargo.toml"));
    assert!(
        core.contains(&"logos".to_string()),
        "the manifest was read: {core:?}"
    );
    for front_end in [
        "rapier3d",
        "parry3d",
        "nalgebra",
        "rustyline",
        "clap",
        "ctrlc",
        "rayon",
        "tablog-sim",
        "tablog-tabletop",
    ] {
        assert!(
            !core.iter().any(|d| d == front_end),
            "tablog-core depends on {front_end}"
        );
    }
    let sim = dependencies(&workspace().join("crates/tablog-sim/Cargo.toml"));
    assert!(
        !sim.iter().any(|d| d.starts_with("tablog")),
        "tablog-sim knows nothing about terms: {sim:?}"
    );
}
