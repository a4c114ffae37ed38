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
    /// `:set approx on`: bounds where exact compilation runs out (`tablog prob --bounds`).
    pub approx: bool,
    /// Set by Ctrl-C while a query runs; grounding, compilation, the strategy search and
    /// sampling check it ([`Repl::run_options`] hands it to each run).
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Set by `:quit`.
    pub quit: bool,
    /// Whether commands may write files (`:render`); the web playground's sessions may not.
    pub writes_files: bool,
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
            approx: false,
            interrupt: None,
            quit: false,
            writes_files: true,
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
        options.restart(std::time::Instant::now());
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
        if let Some(reply) = self.toplevel_word(trimmed) {
            return reply;
        }
        if trimmed.starts_with("?-") {
            if let Some((goal, given)) = split_given(trimmed) {
                return self.query_given(&goal, given);
            }
            return query::run(self, input);
        }
        // A pasted block of clauses that ends with queries: the clauses, then each query.
        if let Some(at) = first_query(input) {
            // `failed` accumulates over the session: look at this input's part only.
            let failed_before = self.failed.replace(false);
            let mut out = self.add_clauses(&input[..at]);
            let failed_now = self.failed.get();
            self.failed.set(failed_before || failed_now);
            if failed_now {
                return out;
            }
            for q in split_clauses(&input[at..]) {
                out.push_str(&self.handle(&q));
            }
            return out;
        }
        self.add_clauses(input)
    }

    /// `halt.`, `quit.`, `exit.` and `help.` (with or without `?-`) do what they do in SWI's
    /// toplevel instead of becoming facts or unknown goals.
    fn toplevel_word(&mut self, trimmed: &str) -> Option<String> {
        let word = trimmed
            .strip_prefix("?-")
            .unwrap_or(trimmed)
            .trim()
            .strip_suffix('.')?
            .trim();
        match word {
            "halt" | "quit" | "exit" => {
                self.quit = true;
                Some(String::new())
            }
            "help" => Some(commands::run(self, ":help")),
            _ => None,
        }
    }

    /// `?- Goal | E1, \+E2.` (ProbLog's shell): Goal given the evidence after `|`, for this
    /// query only, on top of the `:evidence` atoms.
    fn query_given(&mut self, goal: &str, given: Vec<(String, bool)>) -> String {
        let kept = self.evidence.clone();
        for (atom, value) in given {
            self.evidence.retain(|(a, _)| a != &atom);
            self.evidence.push((atom, value));
        }
        let reply = query::run(self, goal);
        self.evidence = kept;
        reply
    }

    /// Clauses typed at the prompt: a new source `<repl:N>`, committed only without errors.
    fn add_clauses(&mut self, text: &str) -> String {
        let name = self.next_source_name();
        let mut copy = self.session.clone();
        let before = copy.program.clauses.len();
        let file = tablog_core::source::FileId(copy.sources.len() as u32);
        match copy.load_source(&name, text, std::path::Path::new(".")) {
            Ok(()) => {
                let added = added_summary(&copy, before, file);
                self.commit(copy);
                self.typed.push(Typed {
                    name,
                    text: text.to_string(),
                });
                if self.time {
                    added + &self.total()
                } else {
                    added
                }
            }
            Err(mut diags) => {
                // `X = [a, b].` typed as SWI-Prolog's toplevel reads it: say how to ask it.
                for d in &mut diags {
                    let Some(span) = d.span.filter(|s| s.file == file) else {
                        continue;
                    };
                    let (start, end) = (span.start as usize, span.end as usize);
                    let fact = text
                        .get(end..)
                        .is_some_and(|rest| rest.trim_start().starts_with('.'));
                    if let (true, Some(goal)) = (
                        fact && d.code == "tablog::lower::redefine_builtin",
                        text.get(start..end),
                    ) {
                        d.help = Some(format!(
                            "a line without `?-` adds clauses; to run it as a goal, type `?- {goal}.`"
                        ));
                    }
                }
                self.render(&copy, &diags)
            }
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
        // Builtins and library predicates complete too (`member` before loading lists).
        names.extend(self.session.builtins().names().map(str::to_string));
        names.extend(
            tablog_core::stdlib::library_heads()
                .iter()
                .map(|(_, n, _)| n.clone()),
        );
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

/// `% added alarm/0 (1 clause), edge/2 (3 clauses)`: the clauses a typed input (source
/// `file`) added to the program, so that a goal typed without `?-` is not silently made a
/// fact (clauses its directives loaded from libraries or files are not listed).
fn added_summary(session: &Session, before: usize, file: tablog_core::source::FileId) -> String {
    let program = &session.program;
    // (first new clause, name/arity, new clauses) of every predicate the input extended.
    let mut counts: Vec<(usize, String, usize)> = program
        .preds
        .iter()
        .filter_map(|(key, pred)| {
            let new: Vec<usize> = pred
                .clauses
                .iter()
                .map(|&c| c as usize)
                .filter(|&c| c >= before && program.clauses[c].span.file == file)
                .collect();
            let name = program.interner.name(key.name);
            (!new.is_empty() && !name.starts_with('$'))
                .then(|| (new[0], format!("{name}/{}", key.arity), new.len()))
        })
        .collect();
    counts.sort();
    if counts.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = counts
        .iter()
        .map(|(_, n, c)| format!("{n} ({c} clause{})", if *c == 1 { "" } else { "s" }))
        .collect();
    format!("% added {}\n", parts.join(", "))
}

/// The byte offset of the first `?-` that starts a clause of `text`, after at least one
/// clause (a block of clauses that ends with queries).
fn first_query(text: &str) -> Option<usize> {
    let (tokens, errors) = token::tokenize(tablog_core::source::FileId(0), text);
    if !errors.is_empty() {
        return None;
    }
    tokens.windows(2).find_map(|w| match w {
        [(_, Tok::End, _), (start, Tok::Op("?-"), _)] => Some(*start),
        _ => None,
    })
}

/// `text` cut after each clause-ending `.` (each piece one clause or query).
fn split_clauses(text: &str) -> Vec<String> {
    let (tokens, _) = token::tokenize(tablog_core::source::FileId(0), text);
    let mut pieces = Vec::new();
    let mut from = 0;
    for (_, tok, end) in &tokens {
        if matches!(tok, Tok::End) {
            pieces.push(text[from..*end].to_string());
            from = *end;
        }
    }
    if !text[from..].trim().is_empty() {
        pieces.push(text[from..].to_string());
    }
    pieces
}

/// Splits `?- Goal | E1, \+E2.` into `?- Goal.` and the evidence literals after the `|`
/// (`None` without a `|` outside brackets, or with an empty literal).
fn split_given(input: &str) -> Option<(String, Vec<(String, bool)>)> {
    let (tokens, errors) = token::tokenize(tablog_core::source::FileId(0), input);
    if !errors.is_empty() {
        return None;
    }
    let (mut depth, mut bar, mut end) = (0i32, None, None);
    let mut commas = Vec::new();
    for (start, tok, stop) in &tokens {
        match tok {
            Tok::LParen | Tok::LBracket | Tok::LBrace => depth += 1,
            Tok::RParen | Tok::RBracket | Tok::RBrace => depth -= 1,
            Tok::Op("|") if depth == 0 && bar.is_none() => bar = Some((*start, *stop)),
            Tok::Op(",") if depth == 0 && bar.is_some() => commas.push((*start, *stop)),
            Tok::End => {
                end = Some(*start);
                break;
            }
            _ => {}
        }
    }
    let ((bar_start, bar_end), end) = (bar?, end?);
    let mut given = Vec::new();
    let mut from = bar_end;
    for (start, stop) in commas.into_iter().chain(std::iter::once((end, end))) {
        let literal = input[from..start].trim();
        let (atom, value) = match literal.strip_prefix("\\+") {
            Some(rest) => (rest.trim(), false),
            None => (literal, true),
        };
        if atom.is_empty() {
            return None;
        }
        given.push((atom.to_string(), value));
        from = stop;
    }
    Some((format!("{}.", input[..bar_start].trim_end()), given))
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
