//! The interactive toplevel `tablog repl [FILE...]`: one typed input → its printed reply.
//!
//! Input: complete inputs (a `?- Goal.` query, clauses, or a `:command`), one at a time.
//! Output: the text to print for each (answers, listings, rendered miette diagnostics).
//!
//! [`Repl`] owns the committed [`Session`] plus the REPL-only state (evidence typed with
//! `:evidence`, the tabletop scene and the actions done with `:do`). Every input is
//! transactional: it runs on a clone of the session and is committed only when it succeeds,
//! so a failing input leaves everything exactly as before. A query never touches the
//! committed program: it is answered on a throw-away copy that gets one helper clause
//! (see [`query`]). The terminal side (rustyline, history, Ctrl-C) is in [`terminal`]; this
//! module does no terminal IO, so tests drive it directly or through piped stdin.

pub mod cache;
pub mod commands;
pub mod helper;
pub mod query;
pub mod settings;
pub mod terminal;

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use tablog_core::diagnostics::{self, Diagnostic};
use tablog_core::session::{DtSearch, RunOptions, Session};
use tablog_core::syntax::token::{self, Tok};

pub use terminal::run;

/// Clauses typed at the prompt, kept so `:reload` can add them again.
#[derive(Clone, Debug)]
struct Typed {
    name: String,
    text: String,
}

/// The REPL's state between inputs.
pub struct Repl {
    /// The committed program.
    pub session: Session,
    /// Files given on the command line or with `:load`, in load order.
    files: Vec<PathBuf>,
    typed: Vec<Typed>,
    /// `:evidence` atoms (source text) and their values; added to every query's copy.
    evidence: Vec<(String, bool)>,
    /// The `:scene` file and the actions done with `:do`, in order.
    scene: Option<PathBuf>,
    actions: Vec<String>,
    /// `:time on`: print per-stage wall times after each run.
    time: bool,
    /// Colour in diagnostics (only on a terminal).
    pub colour: bool,
    /// Counter of `<repl:N>` sources.
    inputs: usize,
    /// Options of every run (`:set timeout`, `:set logspace`).
    pub options: RunOptions,
    /// `:set format`: layout of the results.
    pub format: settings::Format,
    /// `:set search`: the strategy search of `:dt`.
    pub search: DtSearch,
    /// Set by Ctrl-C while a query runs; grounding, compilation, the strategy search and
    /// sampling check it ([`Repl::run_options`] hands it to each run).
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Set by `:quit`.
    pub quit: bool,
    /// Ground programs and circuits of answered queries, for repeated queries.
    pub cache: cache::QueryCache,
    /// When the input being handled started (for `:time on`'s `% total` line).
    started: std::time::Instant,
    /// Set whenever a reply reports an error (a diagnostic); the piped REPL sends such
    /// replies to stderr and exits with status 1 at the end.
    pub failed: std::cell::Cell<bool>,
}

impl Default for Repl {
    fn default() -> Self {
        Self::new()
    }
}

impl Repl {
    pub fn new() -> Repl {
        Repl {
            session: crate::session(),
            files: Vec::new(),
            typed: Vec::new(),
            evidence: Vec::new(),
            scene: None,
            actions: Vec::new(),
            time: false,
            colour: false,
            inputs: 0,
            options: RunOptions::default(),
            format: settings::Format::default(),
            search: DtSearch::default(),
            interrupt: None,
            quit: false,
            cache: cache::QueryCache::default(),
            started: std::time::Instant::now(),
            failed: std::cell::Cell::new(false),
        }
    }

    /// Loads the command-line files; the reply reports errors (the REPL starts anyway).
    pub fn load_files(&mut self, files: &[PathBuf]) -> String {
        let mut out = String::new();
        for f in files {
            out.push_str(&commands::load(self, &f.display().to_string()));
        }
        out
    }

    /// The options of a run starting now: `:set timeout` counts from now for grounding and
    /// compilation together (as `--timeout` does), and the interrupt flag, lowered, goes with
    /// the run so that Ctrl-C stops whichever stage is running.
    pub fn run_options(&self) -> RunOptions {
        let mut options = self.options.clone();
        options.compile.deadline = std::time::Instant::now().checked_add(
            std::time::Duration::from_secs_f64(options.ground.budget.max_seconds.min(1e9)),
        );
        if let Some(flag) = &self.interrupt {
            flag.store(false, std::sync::atomic::Ordering::SeqCst);
            options.compile.interrupt = Some(flag.clone());
        }
        options
    }

    /// Handles one complete input and returns the text to print.
    pub fn handle(&mut self, input: &str) -> String {
        let trimmed = input.trim();
        if trimmed.is_empty() {
            return String::new();
        }
        self.started = std::time::Instant::now();
        if trimmed.starts_with(':') && !trimmed.starts_with(":-") {
            return commands::run(self, trimmed);
        }
        if trimmed.starts_with("?-") {
            return query::run(self, input);
        }
        self.add_clauses(input)
    }

    /// Clauses typed at the prompt: a new source `<repl:N>`, committed only without errors.
    fn add_clauses(&mut self, text: &str) -> String {
        let name = self.next_source_name();
        let mut copy = self.session.clone();
        match copy.load_source(&name, text, std::path::Path::new(".")) {
            Ok(()) => {
                self.commit(copy);
                self.typed.push(Typed {
                    name,
                    text: text.to_string(),
                });
                if self.time {
                    self.total()
                } else {
                    String::new()
                }
            }
            Err(diags) => self.render(&copy, &diags),
        }
    }

    /// Makes `session` (a copy of the committed one with clauses added) the committed
    /// session, forgetting the cached queries the new clauses can reach.
    fn commit(&mut self, session: Session) {
        self.cache
            .committing(&self.session.program, &session.program);
        self.session = session;
    }

    fn next_source_name(&mut self) -> String {
        self.inputs += 1;
        format!("<repl:{}>", self.inputs)
    }

    /// Renders diagnostics against the sources of `session` (which may be a copy holding the
    /// typed input).
    fn render(&self, session: &Session, diags: &[Diagnostic]) -> String {
        self.failed.set(true);
        diagnostics::render(diags, &session.sources, self.colour)
    }

    /// A copy of the committed session with the `:evidence` atoms added, and the `:do`
    /// actions as the first evidence (see [`actions_first`]); on failure the copy (holding
    /// the evidence source the diagnostics point into) and the diagnostics.
    fn with_evidence(&mut self) -> Result<Session, Box<(Session, Vec<Diagnostic>)>> {
        let mut copy = self.session.clone();
        copy.timings.stages.clear();
        if let Err(d) = actions_first(&mut copy, &self.actions) {
            return Err(Box::new((copy, d)));
        }
        if self.evidence.is_empty() {
            return Ok(copy);
        }
        let text: String = self
            .evidence
            .iter()
            .map(|(atom, v)| format!("evidence({atom}, {v}).\n"))
            .collect();
        let name = self.next_source_name();
        match copy.load_source(&name, &text, std::path::Path::new(".")) {
            Ok(()) => Ok(copy),
            Err(d) => Err(Box::new((copy, d))),
        }
    }

    /// The per-stage timing lines of the last run on `session`, when `:time on`.
    fn timing(&self, session: &Session) -> String {
        if !self.time {
            return String::new();
        }
        let mut out = String::new();
        for (stage, t) in &session.timings.stages {
            out.push_str(&format!("% {stage}: {:.6} s\n", t.as_secs_f64()));
        }
        out.push_str(&self.total());
        out
    }

    /// `% total: T s`, the wall time of the whole input so far (copying the session, the
    /// stages, the cache).
    fn total(&self) -> String {
        format!("% total: {:.6} s\n", self.started.elapsed().as_secs_f64())
    }

    /// Names of the user's predicates (for completion), sorted.
    pub fn predicate_names(&self) -> Vec<String> {
        let prog = &self.session.program;
        let mut names: Vec<String> = prog
            .preds
            .keys()
            .map(|k| prog.interner.name(k.name).to_string())
            .filter(|n| !n.starts_with('$'))
            .collect();
        names.sort();
        names.dedup();
        names
    }
}

/// The `:do` actions as the very first evidence of `session`:
///
/// ```text
/// '$repl_acts' :- tt_act(A1), ..., tt_act(Ak).
/// evidence('$repl_acts').        % before the program's own evidence
/// ```
///
/// The grounder grounds the evidence first, in order, so the actions are executed before
/// any other evidence or query is judged: evidence on perceived `tt_*` atoms, like the
/// queries, refers to the world after the actions. The table of `'$repl_acts'` is complete
/// after its first call, so the actions happen once.
pub fn actions_first(session: &mut Session, actions: &[String]) -> Result<(), Vec<Diagnostic>> {
    if actions.is_empty() {
        return Ok(());
    }
    let calls: Vec<String> = actions.iter().map(|a| format!("tt_act({a})")).collect();
    let text = format!(
        "'$repl_acts' :- {}.\nevidence('$repl_acts').\n",
        calls.join(", ")
    );
    session.load_source("<repl:actions>", &text, std::path::Path::new("."))?;
    let key = tablog_core::ir::term::PredKey {
        name: tablog_core::ir::symbol::sym::EVIDENCE,
        arity: 1,
    };
    if let Some(pred) = session.program.preds.get_mut(&key) {
        pred.clauses.rotate_right(1);
        pred.index = Default::default();
    }
    Ok(())
}

/// Whether `text` is a complete input: a `:command` line, or clauses ending with the end
/// token `.` (so multi-line input continues until then). Blank input is complete.
pub fn is_complete(text: &str) -> bool {
    let trimmed = text.trim();
    if trimmed.is_empty() || (trimmed.starts_with(':') && !trimmed.starts_with(":-")) {
        return true;
    }
    let (tokens, errors) = token::tokenize(tablog_core::source::FileId(0), text);
    match tokens.last() {
        None => errors.is_empty(), // only comments and blanks
        Some((_, tok, _)) => matches!(tok, Tok::End),
    }
}
