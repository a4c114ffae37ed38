//! The driver: a [`Session`] owns the sources and the lowered program, and runs the pipeline
//! parse → lower → ground → compile → evaluate, timing each stage.
//!
//! Loading resolves `:- consult(F).` / `:- use_module(F).` (paths relative to the including
//! file, each file once) and `:- use_module(library(L)).` (the libraries of the session's
//! [`Builtins`]). Files are read only through the session's [`Loader`].

mod approximate;
mod csv_load;
mod exact;
pub use exact::{answers, Exact};
mod library_path;
mod more_evidence;
mod sqlite_load;

use crate::circuit::{self, Circuit, CompileOptions};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::dt::{self, Strategy};
use crate::evaluate;
use crate::explain::{self, QueryProofs};
use crate::ground::builtins::Builtins;
use crate::ground::ground_program::GroundProgram;
use crate::ground::{self, GroundOptions, GroundTask};
use crate::ir::program::Program;
use crate::label;
use crate::loader::{Loader, MemoryFiles};
use crate::lower;
use crate::map;
use crate::mpe::{self, Mpe};
use crate::sample::{self, SampleOptions, Samples};
use crate::source::{FileId, SourceMap, Span};
use crate::stdlib;
use crate::syntax::{self, ast};
use crate::term::{Literal, Term};
pub use approximate::{is_budget as ran_out_of_budget, Outcome};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Options of one inference run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub ground: GroundOptions,
    pub compile: CompileOptions,
    /// Evaluate in log space (`--logspace`): `Answers::logs` then holds `ln P(q | e)`, exact
    /// where the probability itself underflows.
    pub logspace: bool,
    /// How exact marginals are computed (see [`ExactMethod`]).
    pub method: ExactMethod,
}

/// The methods of exact marginals.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExactMethod {
    /// The BDD circuit, or variable elimination for an acyclic program the BDD does not
    /// finish quickly (`session/exact.rs`).
    #[default]
    Auto,
    /// The BDD circuit only (its budgets, such as `max_nodes`, then decide).
    Circuit,
}

impl RunOptions {
    /// The options of a run that starts at `start` with `seconds` for grounding and compiling
    /// together and `max_memory` bytes (the process's while grounding, the circuits' while
    /// compiling): what `--timeout` and `--max-memory` set, for every front end alike.
    pub fn budgeted(start: Instant, seconds: f64, max_memory: usize) -> RunOptions {
        let mut options = RunOptions::default();
        options.ground.budget.max_seconds = seconds;
        options.ground.budget.max_resident_bytes = max_memory;
        options.compile.max_bytes = max_memory;
        options.restart(start);
        options
    }

    /// Counts the time budget from `start` again (the compile deadline; grounding measures its
    /// own from its start). Budgets beyond 10^9 s, which no deadline can hold, mean none.
    pub fn restart(&mut self, start: Instant) {
        self.compile.deadline = start.checked_add(Duration::from_secs_f64(
            self.ground.budget.max_seconds.clamp(0.0, 1e9),
        ));
    }
}

/// A ground program, its circuit and the text printed while grounding.
pub type Compiled = (GroundProgram, Circuit<'static>, String);

/// Wall time of each stage of the last run.
#[derive(Clone, Debug, Default)]
pub struct Timings {
    pub stages: Vec<(&'static str, Duration)>,
}

pub use crate::term::Answer;

/// Query results in output order (sorted by name).
#[derive(Clone, Debug, Default)]
pub struct Answers {
    pub results: Vec<Answer>,
    /// `ln P(q | e)` of each result, when evaluated in log space (empty otherwise).
    pub logs: Vec<f64>,
    /// Text printed by write/1 and friends during grounding.
    pub output: String,
    pub circuit_nodes: usize,
    /// What variable elimination did, when it answered instead of a circuit.
    pub eliminated: Option<crate::eliminate::Stats>,
    /// Circuit edges the evaluation visited (two per node swept, two per pair of a query and
    /// the evidence counted); with the `evaluate` stage time, the evaluation speed.
    pub edges_evaluated: u64,
}

#[derive(Clone)]
pub struct Session {
    pub sources: SourceMap,
    pub program: Program,
    /// Parsed files, kept for `--dump ast`.
    /// Shared with every clone (the REPL clones the session for each input).
    pub asts: Vec<(FileId, Arc<ast::Program>)>,
    loaded_files: HashSet<PathBuf>,
    loaded_libraries: HashSet<String>,
    /// The builtins and libraries the program's calls resolve against.
    builtins: Builtins,
    /// Where files come from.
    loader: Arc<dyn Loader>,
    /// The directory of the first file loaded (ProbLog resolves `csv_load/2` paths there).
    root_dir: Option<PathBuf>,
    /// Folders searched for `library(NAME)` as `NAME.pl` before the bundled libraries
    /// (ProbLog's `-L DIR`).
    library_dirs: Vec<PathBuf>,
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
            root_dir: None,
            library_dirs: Vec::new(),
            timings: Timings::default(),
            builtins: Builtins::standard(),
            loader: Arc::new(MemoryFiles::new()),
        }
    }

    /// This session with another builtin registry (e.g. the standard one plus the tabletop's).
    pub fn with_builtins(mut self, builtins: Builtins) -> Session {
        self.builtins = builtins;
        self
    }

    /// This session reading its files through `loader` (a new session sees no files).
    pub fn with_loader(mut self, loader: Arc<dyn Loader>) -> Session {
        self.loader = loader;
        self
    }

    /// The builtin registry of this session.
    pub fn builtins(&self) -> &Builtins {
        &self.builtins
    }

    /// Lowers one parsed item into the program (checked against this session's builtins).
    pub fn lower_item(&mut self, item: ast::Item, errors: &mut Vec<Diagnostic>) {
        let builtins = &self.builtins;
        lower::lower_item(
            &mut self.program,
            item,
            &|name, arity| builtins.is_builtin(name, arity),
            errors,
        );
    }

    /// The text of a file, read through the session's loader (`code` names the caller's
    /// error, e.g. `tablog::lfi::read`).
    pub fn read_file(&self, path: &Path, code: &'static str) -> Result<String, Vec<Diagnostic>> {
        self.loader.read(path).map_err(|e| {
            vec![Diagnostic::new(
                ErrorClass::IoError,
                code,
                format!("cannot read {}: {e}", path.display()),
            )]
        })
    }

    /// Reads and loads a file; all syntax and lowering errors are returned together.
    pub fn load_file(&mut self, path: &Path) -> Result<(), Vec<Diagnostic>> {
        let canonical = self.loader.canonical(path);
        if !self.loaded_files.insert(canonical) {
            return Ok(());
        }
        let text = self.loader.read(path).map_err(|e| {
            vec![Diagnostic::new(
                ErrorClass::IoError,
                "tablog::load::read",
                format!("cannot read {}: {e}", path.display()),
            )]
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.root_dir.get_or_insert_with(|| dir.clone());
        let result = self.load_source(&path.display().to_string(), &text, &dir);
        // A file's names go to the interner's shared part, so session copies skip them.
        self.program.interner.freeze();
        result
    }

    /// Loads source text; `dir` resolves relative `consult/1` paths.
    pub fn load_source(
        &mut self,
        name: &str,
        text: &str,
        dir: &Path,
    ) -> Result<(), Vec<Diagnostic>> {
        let start = Instant::now();
        let file = self.sources.add(name, text);
        let (ast, mut errors) = syntax::parse(file, text);
        for name in &ast.quoted_atoms {
            let s = self.program.interner.intern(name);
            self.program.interner.mark_written_quoted(s);
        }
        for item in ast.items.iter().cloned() {
            match &item {
                ast::Item::Directive { goal, span } if is_load_directive(goal) => {
                    if let Err(mut e) = self.load_directive(goal, *span, dir) {
                        errors.append(&mut e);
                    }
                }
                _ => self.lower_item(item, &mut errors),
            }
        }
        self.asts.push((file, Arc::new(ast)));
        self.timings.stages.push(("parse", start.elapsed()));
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    fn load_directive(
        &mut self,
        goal: &ast::Term,
        span: Span,
        dir: &Path,
    ) -> Result<(), Vec<Diagnostic>> {
        match goal.callable() {
            Some(("csv_load", [file, pred])) => return self.load_csv(file, pred, span, dir),
            Some(("sqlite_load", [file])) => return self.load_sqlite(file, None, span, dir),
            Some(("sqlite_load", [file, table])) => {
                return self.load_sqlite(file, Some(table), span, dir)
            }
            _ => {}
        }
        let Some((_, [arg, ..])) = goal.callable() else {
            return Ok(());
        };
        let targets: Vec<&ast::Term> = list_elements(arg);
        for target in targets {
            if let Some(("library", [lib])) = target.callable() {
                let Some((name, [])) = lib.callable() else {
                    return Err(vec![bad_load(target.span)]);
                };
                if stdlib::is_builtin_library(name) {
                    continue;
                }
                if name == "db" {
                    continue; // csv_load/2 is a load directive
                }
                if let Some(path) = self.library_file(name) {
                    self.load_file(&path)?;
                    continue;
                }
                let Some(text) = self.builtins.library(name) else {
                    return Err(vec![Diagnostic::new(
                        ErrorClass::IoError,
                        "tablog::load::library",
                        format!("unknown library `{name}`"),
                    )
                    .at(target.span, "not a bundled library")
                    .help(format!(
                        "bundled libraries: {}{}",
                        self.builtins.library_names(),
                        if self.library_dirs.is_empty() {
                            "; `-L DIR` adds a folder of libraries (DIR/NAME.pl)".to_string()
                        } else {
                            format!(", and NAME.pl in {}", self.library_dirs_text())
                        }
                    ))]);
                };
                if self.loaded_libraries.insert(name.to_string()) {
                    self.load_source(&format!("library({name})"), text, dir)?;
                }
                continue;
            }
            let file = match &target.kind {
                ast::TermKind::Atom(a) | ast::TermKind::Str(a) => a.clone(),
                _ => return Err(vec![bad_load(target.span)]),
            };
            if file.ends_with(".py") {
                return Err(vec![Diagnostic::new(
                    ErrorClass::UnsupportedFeature,
                    "tablog::load::python",
                    format!("`{file}` is a Python extern module"),
                )
                .at(target.span, "Python module")
                .help(
                    "tablog runs no Python: define the predicates in Prolog instead",
                )]);
            }
            let mut path = dir.join(&file);
            if !self.loader.exists(&path) && path.extension().is_none() {
                path.set_extension("pl");
            }
            if !self.loader.exists(&path) {
                return Err(vec![Diagnostic::new(
                    ErrorClass::IoError,
                    "tablog::load::missing",
                    format!("cannot find file `{file}`"),
                )
                .at(span, "loaded here")
                .help(format!(
                    "paths are relative to {}",
                    if dir.as_os_str().is_empty() {
                        ".".into()
                    } else {
                        dir.display().to_string()
                    }
                ))]);
            }
            self.load_file(&path)?;
        }
        Ok(())
    }

    /// `:- csv_load(File, Pred).`: the table's rows as clauses of `Pred` (see [`csv_load`]).
    fn load_csv(
        &mut self,
        file: &ast::Term,
        pred: &ast::Term,
        span: Span,
        dir: &Path,
    ) -> Result<(), Vec<Diagnostic>> {
        let (ast::TermKind::Atom(name) | ast::TermKind::Str(name)) = &file.kind else {
            return Err(vec![bad_load(file.span)]);
        };
        let Some((pred, [])) = pred.callable() else {
            return Err(vec![Diagnostic::new(
                ErrorClass::CallModeError,
                "tablog::db::predicate",
                "csv_load/2 needs a predicate name",
            )
            .at(pred.span, "not an atom")
            .help("write `:- csv_load('table.csv', name).`")]);
        };
        // Relative to the including file; ProbLog 2.3 looks beside the main file instead, which
        // is the fallback.
        let mut path = dir.join(name);
        if !self.loader.exists(&path) {
            if let Some(root) = &self.root_dir {
                path = root.join(name);
            }
        }
        let text = self.loader.read(&path).ok();
        let items = csv_load::clauses(text.as_deref(), name, pred, span).map_err(|d| vec![*d])?;
        let first = self.program.clauses.len();
        let mut errors = Vec::new();
        for item in items {
            self.lower_item(item, &mut errors);
        }
        let program = &mut self.program;
        for clause in &mut program.clauses[first..] {
            // Just lowered, so not shared: make_mut does not copy.
            let clause = std::sync::Arc::make_mut(clause);
            clause.first_arg = None;
            for cell in &clause.template.cells {
                if let crate::ir::term::Cell::Atom(a) = *cell {
                    if let Some(plain) = program
                        .interner
                        .name(a)
                        .strip_prefix('\'')
                        .and_then(|n| n.strip_suffix('\''))
                    {
                        let plain = plain.to_string();
                        let plain = program.interner.intern(&plain);
                        program.quoted_aliases.insert(a, plain);
                    }
                }
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(errors)
        }
    }

    /// `:- sqlite_load(File).` / `:- sqlite_load(File, Table).`: the database's tables (or one)
    /// as predicates whose rows are looked up while grounding (see [`sqlite_load`]).
    fn load_sqlite(
        &mut self,
        file: &ast::Term,
        table: Option<&ast::Term>,
        span: Span,
        dir: &Path,
    ) -> Result<(), Vec<Diagnostic>> {
        let (ast::TermKind::Atom(name) | ast::TermKind::Str(name)) = &file.kind else {
            return Err(vec![bad_load(file.span)]);
        };
        let only = match table.map(|t| &t.kind) {
            None => None,
            Some(ast::TermKind::Atom(t) | ast::TermKind::Str(t)) => Some(t.as_str()),
            Some(_) => {
                return Err(vec![Diagnostic::new(
                    ErrorClass::CallModeError,
                    "tablog::db::table",
                    "sqlite_load/2 needs a table name",
                )
                .at(table.map_or(span, |t| t.span), "not an atom")])
            }
        };
        let path = dir.join(name);
        if !self.loader.exists(&path) {
            return Err(vec![Diagnostic::new(
                ErrorClass::UserError,
                "tablog::db::missing",
                format!("Can't find database '{}'", path.display()),
            )
            .at(file.span, "loaded here")]);
        }
        let db = self.loader.open_database(&path).map_err(|e| {
            vec![Diagnostic::new(
                ErrorClass::IoError,
                "tablog::db::open",
                format!("cannot open the database `{name}`: {e}"),
            )
            .at(file.span, "loaded here")]
        })?;
        let index = self.program.databases.len();
        let text = sqlite_load::clauses(db.as_ref(), index, only, span).map_err(|d| vec![*d])?;
        self.program.databases.push(db);
        self.load_source(&format!("sqlite({name})"), &text, dir)
    }

    /// Whether the loaded program is a decision problem and nothing else: it defines
    /// `utility/2` and asks no `query/1`. `tablog ground` then grounds it for its utilities
    /// (ProbLog's `ground` prints an empty program for it).
    pub fn is_decision_problem(&self) -> bool {
        let defines = |name: &str, arity: u32| {
            self.program.interner.lookup(name).is_some_and(|name| {
                self.program
                    .is_defined(crate::ir::term::PredKey { name, arity })
            })
        };
        defines("utility", 2) && !defines("query", 1)
    }

    /// Grounds the loaded program for its queries and evidence.
    pub fn ground(
        &mut self,
        options: &RunOptions,
    ) -> Result<(GroundProgram, String), Vec<Diagnostic>> {
        let start = Instant::now();
        let program = &self.program;
        let mut ground_options = options.ground.clone();
        ground_options.evaluator.get_or_insert(nested_probabilities);
        let interrupt = options.compile.interrupt.as_deref();
        let result = ground::ground(program, &self.builtins, &ground_options, interrupt);
        self.timings.stages.push(("ground", start.elapsed()));
        result
    }

    pub fn compile(
        &mut self,
        gp: &GroundProgram,
        options: &RunOptions,
    ) -> Result<Circuit<'static>, Vec<Diagnostic>> {
        let start = Instant::now();
        let result = circuit::compile(gp, &options.compile);
        self.timings.stages.push(("compile", start.elapsed()));
        result
    }

    /// The whole pipeline: marginal probability of every query given the evidence.
    pub fn probabilities(&mut self, options: &RunOptions) -> Result<Answers, Vec<Diagnostic>> {
        let (gp, output) = self.ground(options)?;
        self.exact_answers(&gp, output, options)
    }

    /// Adds evidence to a ground program already compiled (the REPL keeps both for repeated
    /// queries): each ground atom of `added` is conjoined with its value into the circuit's
    /// evidence root, so only [`answers`] need run again. Done only when it is exactly what
    /// grounding and compiling afresh with the evidence would give: every atom is a derived
    /// atom of `gp` that its targets reach (so it is compiled) outside any cycle. The caller
    /// must know that the new evidence cannot change the grounding itself: it cannot rule
    /// out answers of a non-ground query (see [`ground::evidence_propagation`]) or reorder
    /// what grounding printed. `false` leaves `gp` and `circuit` as they were.
    pub fn conjoin_evidence(
        gp: &mut GroundProgram,
        circuit: &mut Circuit,
        added: &[(Term, bool)],
    ) -> bool {
        more_evidence::conjoin(gp, circuit, added)
    }

    /// The last stage of [`Session::probabilities`] alone: the answers of a ground program
    /// already compiled (the REPL keeps both for repeated queries).
    pub fn answers(
        &mut self,
        gp: &GroundProgram,
        circuit: &Circuit,
        output: String,
        options: &RunOptions,
    ) -> Result<Answers, Vec<Diagnostic>> {
        let start = Instant::now();
        let result = answers(gp, circuit, output, options);
        self.timings.stages.push(("evaluate", start.elapsed()));
        result
    }
}

/// How `tablog dt` searches the strategies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DtSearch {
    /// The exact MEU by branch and bound over the circuit (see [`crate::dt::search`]).
    #[default]
    Exact,
    /// Greedy single-flip local search (approximate).
    Local,
}

/// How `tablog map` assigns the query atoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MapMode {
    /// The most probable joint assignment given the evidence.
    #[default]
    Joint,
    /// ProbLog 2.3's `problog map`: each atom to its more probable value separately.
    Marginal,
}

impl Session {
    /// A copy of this session with more clauses added (for example the perceived state of the
    /// world as facts), leaving this one unchanged; `name` labels them in diagnostics.
    pub fn with_facts(&self, name: &str, text: &str) -> Result<Session, Vec<Diagnostic>> {
        let mut copy = self.clone();
        copy.load_source(name, text, Path::new("."))?;
        Ok(copy)
    }

    /// DTProbLog: the strategy of maximum expected utility.
    pub fn decide(
        &mut self,
        options: &RunOptions,
        search: DtSearch,
    ) -> Result<(Strategy, String), Vec<Diagnostic>> {
        let (gp, circuit, output) = self.decision_circuit(options)?;
        let limits = dt::SearchLimits::of(&options.compile);
        Ok((
            self.solve_decisions(&gp, &circuit, search, &limits)?,
            output,
        ))
    }

    /// The first stages of [`Session::decide`]: the ground program for the utilities,
    /// the evidence and the constraints, its circuit, and the grounding's output.
    pub fn decision_circuit(&mut self, options: &RunOptions) -> Result<Compiled, Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Decisions;
        // The strategy search reads only the utilities, the evidence and the constraints.
        options.compile.targets_only = true;
        let (gp, output) = self.ground(&options)?;
        let circuit = self.compile(&gp, &options)?;
        Ok((gp, circuit, output))
    }

    /// The last stage of [`Session::decide`]: the strategy search on a compiled program.
    pub fn solve_decisions(
        &mut self,
        gp: &GroundProgram,
        circuit: &Circuit,
        search: DtSearch,
        limits: &dt::SearchLimits,
    ) -> Result<Strategy, Vec<Diagnostic>> {
        let start = Instant::now();
        let result = match search {
            DtSearch::Exact => dt::solve_exact(gp, circuit, limits),
            DtSearch::Local => dt::solve_local(gp, circuit),
        };
        self.timings.stages.push(("optimise", start.elapsed()));
        let mut strategy = result?;
        strategy.circuit_nodes = circuit.bdd.size(&circuit.roots());
        Ok(strategy)
    }

    /// The expected utility of a strategy given as decision atoms and their values (a
    /// [`Strategy`]'s choices, for example); decisions not listed are 0. `None` when the
    /// strategy is not admissible.
    pub fn expected_utility(
        &mut self,
        options: &RunOptions,
        choices: &[Literal],
    ) -> Result<Option<f64>, Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Decisions;
        let (gp, _) = self.ground(&options)?;
        let circuit = self.compile(&gp, &options)?;
        evaluate::check_weights(&gp, &circuit, true)?;
        let decisions = dt::decisions(&gp, &circuit);
        // The same atom however it is written (`'umbrella'` is `umbrella`).
        let key = |t: &Term| gp.keys.find(t, &gp.interner);
        let same = |a: &Term, b: &Term| a == b || key(a).is_some_and(|k| key(b) == Some(k));
        for c in choices {
            if !decisions.iter().any(|d| same(&d.term, &c.term)) {
                return Err(vec![Diagnostic::new(
                    ErrorClass::UnknownClause,
                    "tablog::dt::unknown_decision",
                    format!("`{}` is not a ground decision of the program", c.term),
                )]);
            }
        }
        let mut assignment = vec![false; circuit.vars.len()];
        for d in &decisions {
            assignment[d.level as usize] =
                choices.iter().any(|c| c.value && same(&c.term, &d.term));
        }
        Ok(dt::expected_utility(&gp, &circuit, &assignment))
    }

    /// MAP: an assignment of the query atoms given the evidence.
    pub fn map(
        &mut self,
        options: &RunOptions,
        mode: MapMode,
    ) -> Result<(Strategy, String), Vec<Diagnostic>> {
        let (gp, circuit, output) = self.map_circuit(options, mode)?;
        Ok((self.solve_map(&gp, &circuit, mode)?, output))
    }

    /// The first stages of [`Session::map`]: the ground program for the queries and the
    /// evidence, and its circuit with the MAP variables first (for `mode` joint).
    pub fn map_circuit(
        &mut self,
        options: &RunOptions,
        mode: MapMode,
    ) -> Result<Compiled, Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Marginals;
        let (gp, output) = self.ground(&options)?;
        options.compile.front_groups = match mode {
            MapMode::Joint => map::map_groups(&gp)?,
            MapMode::Marginal => Vec::new(),
        };
        let circuit = self.compile(&gp, &options)?;
        Ok((gp, circuit, output))
    }

    /// The last stage of [`Session::map`], on a program compiled by [`Session::map_circuit`]
    /// with the same `mode`.
    pub fn solve_map(
        &mut self,
        gp: &GroundProgram,
        circuit: &Circuit,
        mode: MapMode,
    ) -> Result<Strategy, Vec<Diagnostic>> {
        let start = Instant::now();
        let result = match mode {
            MapMode::Joint => map::solve(gp, circuit),
            MapMode::Marginal => {
                evaluate::probabilities(gp, circuit).and_then(|m| map::marginal_map(gp, &m))
            }
        };
        self.timings.stages.push(("optimise", start.elapsed()));
        let mut strategy = result?;
        strategy.circuit_nodes = circuit.bdd.size(&circuit.roots());
        Ok(strategy)
    }
}

impl Session {
    /// MPE: the most probable world given the evidence (see [`crate::mpe`]).
    pub fn mpe(&mut self, options: &RunOptions) -> Result<(Mpe, String), Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Marginals;
        let (gp, output) = self.ground(&options)?;
        let circuit = self.compile(&gp, &options)?;
        let labels = label::choice_labels(&gp, &self.program, &self.sources);
        let start = Instant::now();
        let result = mpe::solve(&gp, &circuit, &labels);
        self.timings.stages.push(("optimise", start.elapsed()));
        Ok((result?, output))
    }

    /// The proofs of every query with their probabilities (see [`crate::explain`]).
    pub fn explain(
        &mut self,
        options: &RunOptions,
    ) -> Result<(Vec<QueryProofs>, String), Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Marginals;
        let (gp, output) = self.ground(&options)?;
        let mut circuit = self.compile(&gp, &options)?;
        let labels = label::choice_labels(&gp, &self.program, &self.sources);
        let start = Instant::now();
        let result = explain::explain(&gp, &mut circuit, &labels);
        self.timings.stages.push(("explain", start.elapsed()));
        Ok((result?, output))
    }

    /// Forward sampling of worlds given the evidence (by rejection; see [`crate::sample`]);
    /// with the [`label`] name of each sampled choice.
    pub fn sample(
        &mut self,
        options: &RunOptions,
        sampling: &SampleOptions,
    ) -> Result<(Samples, Vec<Term>, String), Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Marginals;
        let (gp, output) = self.ground(&options)?;
        let labels = label::choice_labels(&gp, &self.program, &self.sources);
        let start = Instant::now();
        let mut sampling = sampling.clone();
        sampling.deadline = sampling.deadline.or(options.compile.deadline);
        if sampling.interrupt.is_none() {
            sampling.interrupt = options.compile.interrupt.clone();
        }
        let result = sample::sample(&gp, &sampling);
        self.timings.stages.push(("sample", start.elapsed()));
        let samples = result?;
        let names = samples
            .choices
            .iter()
            .map(|n| {
                labels[n.0 as usize]
                    .clone()
                    .unwrap_or_else(|| gp.node_term(*n))
            })
            .collect();
        Ok((samples, names, output))
    }
}

/// Compile + evaluate for nested inference (`subquery/2,3`).
fn nested_probabilities(gp: &GroundProgram) -> Result<Vec<f64>, Vec<Diagnostic>> {
    let circuit = circuit::compile(gp, &CompileOptions::default())?;
    evaluate::probabilities(gp, &circuit)
}

fn is_load_directive(goal: &ast::Term) -> bool {
    matches!(
        goal.callable(),
        Some(
            (
                "consult" | "use_module" | "ensure_loaded" | "include",
                [_, ..]
            ) | ("csv_load", [_, _])
                | ("sqlite_load", [_] | [_, _])
        )
    )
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
    Diagnostic::new(
        ErrorClass::IoError,
        "tablog::load::target",
        "expected a file name or library(Name)",
    )
    .at(span, "cannot load this")
    .help("write `:- consult('file.pl').` or `:- use_module(library(lists)).`")
}
