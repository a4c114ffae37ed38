//! The driver: a [`Session`] owns the sources and the lowered program, and runs the pipeline
//! parse → lower → ground → compile → evaluate, timing each stage.
//!
//! Loading resolves `:- consult(F).` / `:- use_module(F).` (paths relative to the including
//! file, each file once) and `:- use_module(library(L)).` (bundled `stdlib/`).

use crate::circuit::{self, Circuit, CompileOptions};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate;
use crate::ground::ground_program::GroundProgram;
use crate::ground::{self, GroundOptions};
use crate::ir::program::Program;
use crate::lower;
use crate::source::{FileId, SourceMap, Span};
use crate::stdlib;
use crate::syntax::{self, ast};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

/// Options of one inference run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub ground: GroundOptions,
    pub compile: CompileOptions,
}

/// Wall time of each stage of the last run.
#[derive(Clone, Debug, Default)]
pub struct Timings {
    pub stages: Vec<(&'static str, Duration)>,
}

/// Query results in output order (sorted by name).
#[derive(Clone, Debug, Default)]
pub struct Answers {
    pub results: Vec<(String, f64)>,
    /// Text printed by write/1 and friends during grounding.
    pub output: String,
    pub circuit_nodes: usize,
}

pub struct Session {
    pub sources: SourceMap,
    pub program: Program,
    /// Parsed files, kept for `--dump ast`.
    pub asts: Vec<(FileId, ast::Program)>,
    loaded_files: HashSet<PathBuf>,
    loaded_libraries: HashSet<&'static str>,
    pub timings: Timings,
}

impl Default for Session {
    fn default() -> Self {
        Self::new()
    }
}

impl Session {
    pub fn new() -> Session {
        Session {
            sources: SourceMap::default(),
            program: Program::new(),
            asts: Vec::new(),
            loaded_files: HashSet::new(),
            loaded_libraries: HashSet::new(),
            timings: Timings::default(),
        }
    }

    /// Reads and loads a file; all syntax and lowering errors are returned together.
    pub fn load_file(&mut self, path: &Path) -> Result<(), Vec<Diagnostic>> {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        if !self.loaded_files.insert(canonical) {
            return Ok(());
        }
        let text = std::fs::read_to_string(path).map_err(|e| {
            vec![Diagnostic::new(ErrorClass::IoError, "tablog::load::read", format!("cannot read {}: {e}", path.display()))]
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.load_source(&path.display().to_string(), &text, &dir)
    }

    /// Loads source text; `dir` resolves relative `consult/1` paths.
    pub fn load_source(&mut self, name: &str, text: &str, dir: &Path) -> Result<(), Vec<Diagnostic>> {
        let start = Instant::now();
        let file = self.sources.add(name, text);
        let (ast, mut errors) = syntax::parse(file, text);
        for item in ast.items.iter().cloned() {
            match &item {
                ast::Item::Directive { goal, span } if is_load_directive(goal) => {
                    if let Err(mut e) = self.load_directive(goal, *span, dir) {
                        errors.append(&mut e);
                    }
                }
                _ => lower::lower_item(&mut self.program, item, &mut errors),
            }
        }
        self.asts.push((file, ast));
        self.timings.stages.push(("parse", start.elapsed()));
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    fn load_directive(&mut self, goal: &ast::Term, span: Span, dir: &Path) -> Result<(), Vec<Diagnostic>> {
        let Some((_, [arg, ..])) = goal.callable() else { return Ok(()) };
        let targets: Vec<&ast::Term> = list_elements(arg);
        for target in targets {
            if let Some(("library", [lib])) = target.callable() {
                let Some((name, [])) = lib.callable() else {
                    return Err(vec![bad_load(target.span)]);
                };
                if stdlib::is_builtin_library(name) {
                    continue;
                }
                let canonical: &'static str = match name {
                    "lists" | "apply" => "lists",
                    "tabletop" => "tabletop",
                    _ => {
                        return Err(vec![Diagnostic::new(ErrorClass::IoError, "tablog::load::library", format!("unknown library `{name}`"))
                            .at(target.span, "not a bundled library")
                            .help("bundled libraries: lists, apply, tabletop")])
                    }
                };
                if self.loaded_libraries.insert(canonical) {
                    let text = stdlib::library(canonical).expect("bundled library exists");
                    self.load_source(&format!("library({canonical})"), text, dir)?;
                }
                continue;
            }
            let file = match &target.kind {
                ast::TermKind::Atom(a) | ast::TermKind::Str(a) => a.clone(),
                _ => return Err(vec![bad_load(target.span)]),
            };
            let mut path = dir.join(&file);
            if !path.exists() && path.extension().is_none() {
                path.set_extension("pl");
            }
            if !path.exists() {
                return Err(vec![Diagnostic::new(ErrorClass::IoError, "tablog::load::missing", format!("cannot find file `{file}`"))
                    .at(span, "loaded here")
                    .help(format!("paths are relative to {}", if dir.as_os_str().is_empty() { ".".into() } else { dir.display().to_string() }))]);
            }
            self.load_file(&path)?;
        }
        Ok(())
    }

    /// Grounds the loaded program for its queries and evidence.
    pub fn ground(&mut self, options: &RunOptions, interrupt: Option<&AtomicBool>) -> Result<(GroundProgram, String), Vec<Diagnostic>> {
        let start = Instant::now();
        let program = &self.program;
        let result = ground::ground(program, &options.ground, interrupt);
        self.timings.stages.push(("ground", start.elapsed()));
        result
    }

    pub fn compile(&mut self, gp: &GroundProgram, options: &RunOptions) -> Result<Circuit<'static>, Vec<Diagnostic>> {
        let start = Instant::now();
        let result = circuit::compile(gp, &options.compile);
        self.timings.stages.push(("compile", start.elapsed()));
        result
    }

    /// The whole pipeline: marginal probability of every query given the evidence.
    pub fn probabilities(&mut self, options: &RunOptions, interrupt: Option<&AtomicBool>) -> Result<Answers, Vec<Diagnostic>> {
        let (gp, output) = self.ground(options, interrupt)?;
        let circuit = self.compile(&gp, options)?;
        let start = Instant::now();
        let values = evaluate::probabilities(&gp, &circuit)?;
        self.timings.stages.push(("evaluate", start.elapsed()));
        let mut results: Vec<(String, f64)> = gp.queries.iter().map(|q| q.name.clone()).zip(values).collect();
        results.sort_by(|a, b| a.0.cmp(&b.0));
        results.dedup_by(|a, b| a.0 == b.0);
        let circuit_nodes = circuit.bdd.size(&circuit.roots());
        Ok(Answers { results, output, circuit_nodes })
    }
}

fn is_load_directive(goal: &ast::Term) -> bool {
    matches!(goal.callable(), Some(("consult" | "use_module" | "ensure_loaded" | "include", [_, ..])))
}

fn list_elements(t: &ast::Term) -> Vec<&ast::Term> {
    match t.callable() {
        Some((".", [h, rest])) => {
            let mut v = vec![h];
            v.extend(list_elements(rest));
            v
        }
        Some(("[]", [])) => vec![],
        _ => vec![t],
    }
}

fn bad_load(span: Span) -> Diagnostic {
    Diagnostic::new(ErrorClass::IoError, "tablog::load::target", "expected a file name or library(Name)")
        .at(span, "cannot load this")
        .help("write `:- consult('file.pl').` or `:- use_module(library(lists)).`")
}
