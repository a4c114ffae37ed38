//! The `:command` inputs of the REPL: a command line → its printed reply.
//!
//! Each command that changes state works on copies and commits only on success (see
//! [`super::Repl`]). The tabletop commands (`:scene`, `:do`, `:render`) reuse
//! [`crate::tabletop_cli::sim`], replaying the scene with every action done so far.

use super::settings::{self, Format};
use super::{cache, query, Repl};
use crate::output;
use crate::tabletop_cli::{sim, SimRequest};
use std::path::{Path, PathBuf};
use tablog_core::circuit::Circuit;
use tablog_core::diagnostics::Diagnostic;
use tablog_core::dt::SearchLimits;
use tablog_core::dt::Strategy;
use tablog_core::explain::QueryProofs;
use tablog_core::ground::ground_program::GroundProgram;
use tablog_core::session::{DtSearch, MapMode, Session};
use tablog_core::syntax;

/// Every command with its argument synopsis and a one-line description (for `:help` and
/// completion).
pub const COMMANDS: &[(&str, &str, &str)] = &[
    (
        ":load",
        "FILE",
        "load a program file (its clauses are added)",
    ),
    (
        ":reload",
        "",
        "start again from the loaded files and the clauses typed at the prompt",
    ),
    (
        ":clear",
        "",
        "forget every program, clause, evidence and scene",
    ),
    (
        ":listing",
        "[NAME | NAME/ARITY]",
        "print the clauses of the program",
    ),
    (
        ":evidence",
        "ATOM [true|false]",
        "add evidence for the following queries",
    ),
    (":unevidence", "", "drop the evidence added with :evidence"),
    (
        ":dt",
        "",
        "DTProbLog: the strategy of maximum expected utility",
    ),
    (
        ":map",
        "",
        "MAP: the most probable assignment of the program's queries",
    ),
    (
        ":mpe",
        "",
        "MPE: the most probable world given the evidence, on the program's queries",
    ),
    (
        ":explain",
        "GOAL",
        "the proofs of each answer of a goal, with their probabilities",
    ),
    (
        ":sample",
        "GOAL N [SEED]",
        "estimate each answer's probability from N sampled worlds",
    ),
    (
        ":dump",
        "ground|circuit GOAL",
        "print the ground program or the circuit of a goal",
    ),
    (
        ":time",
        "on|off",
        "print the time of each stage after each run",
    ),
    (
        ":set",
        "[OPTION [VALUE]]",
        "list the options, or set one (below)",
    ),
    (
        ":scene",
        "FILE",
        "load a tabletop scene (and library(tabletop))",
    ),
    (
        ":do",
        "ACTION",
        "execute a tabletop action; later queries see its effects",
    ),
    (
        ":render",
        "FILE.svg|FILE.png|FILE.html",
        "draw the scene and the actions done so far",
    ),
    (":help", "", "this text"),
    (":quit", "", "leave the REPL (also Ctrl-D)"),
];

/// Runs one `:command` line.
pub fn run(repl: &mut Repl, line: &str) -> String {
    let (cmd, arg) = match line.find(char::is_whitespace) {
        Some(i) => (&line[..i], line[i..].trim()),
        None => (line, ""),
    };
    let arg = arg
        .strip_suffix('.')
        .filter(|_| cmd != ":render" && cmd != ":load" && cmd != ":scene")
        .unwrap_or(arg)
        .trim();
    match cmd {
        ":load" | ":l" | ":consult" => load(repl, arg),
        ":reload" | ":r" => reload(repl),
        ":clear" => {
            // The options stay: :clear forgets the program, not the settings.
            repl.cache.reset();
            let cache = std::mem::take(&mut repl.cache);
            *repl = Repl {
                colour: repl.colour,
                interrupt: repl.interrupt.clone(),
                options: repl.options.clone(),
                format: repl.format,
                search: repl.search,
                time: repl.time,
                writes_files: repl.writes_files,
                cache,
                ..Repl::new()
            };
            "cleared\n".into()
        }
        ":listing" => listing(repl, arg),
        ":evidence" => evidence(repl, arg),
        ":unevidence" => {
            let n = repl.evidence.len();
            repl.evidence.clear();
            format!(
                "dropped {n} evidence atom{}\n",
                if n == 1 { "" } else { "s" }
            )
        }
        ":dt" => strategy(repl, true),
        ":map" => strategy(repl, false),
        ":mpe" => mpe(repl),
        ":explain" => explain(repl, arg),
        ":sample" => sample(repl, arg),
        ":dump" => dump(repl, arg),
        ":time" => match arg {
            "on" => {
                repl.time = true;
                "timing on\n".into()
            }
            "off" => {
                repl.time = false;
                "timing off\n".into()
            }
            _ => "usage: :time on|off\n".into(),
        },
        ":set" => settings::set(repl, arg),
        ":scene" => scene(repl, arg),
        ":do" => act(repl, arg),
        ":render" => render(repl, arg),
        ":help" | ":h" | ":?" => help(),
        ":quit" | ":q" | ":exit" => {
            repl.quit = true;
            String::new()
        }
        _ => {
            repl.failed.set(true);
            format!("unknown command `{cmd}`; type :help for the list\n")
        }
    }
}

fn help() -> String {
    let usage: Vec<String> = COMMANDS
        .iter()
        .map(|(cmd, args, _)| format!("{cmd} {args}"))
        .collect();
    let options: Vec<String> = settings::OPTIONS
        .iter()
        .map(|(name, values, _)| format!("  {name} {values}"))
        .collect();
    // One column for the descriptions, two spaces after the longest usage.
    let width = usage
        .iter()
        .chain(&options)
        .map(String::len)
        .max()
        .unwrap_or(0)
        + 2;
    let mut out = format!(
        "{:<width$}answer a goal: each answer with its probability given the evidence\n{:<width$}add clauses to the program (multi-line until the final `.`)\n",
        "?- GOAL.", "CLAUSE."
    );
    for (usage, (_, _, what)) in usage.iter().zip(COMMANDS) {
        out.push_str(&format!("{usage:<width$}{what}\n"));
    }
    out.push_str("options of :set (:set alone shows their values):\n");
    for (usage, (_, _, what)) in options.iter().zip(settings::OPTIONS) {
        out.push_str(&format!("{usage:<width$}{what}\n"));
    }
    out
}

/// `:load FILE`: loads into a copy, committed when the whole file loads.
pub fn load(repl: &mut Repl, arg: &str) -> String {
    if arg.is_empty() {
        return "usage: :load FILE\n".into();
    }
    let path = PathBuf::from(unquote(arg));
    let mut copy = repl.session.clone();
    let loaded = copy.load_file(&path);
    // A file that exists but does not load stays in the list: fixed, `:reload` reads it.
    let listed = loaded.is_ok() || path.is_file();
    if listed && !repl.files.contains(&path) {
        repl.files.push(path.clone());
    }
    match loaded {
        Ok(()) => {
            repl.commit(copy);
            format!("loaded {}\n", path.display())
        }
        Err(diags) => {
            let mut out = repl.render(&copy, &diags);
            if listed {
                out.push_str(&format!(
                    "% {} not loaded; fix it and :reload\n",
                    path.display()
                ));
            }
            out
        }
    }
}

/// `:reload`: a fresh session with the files (read again) and the typed clauses.
fn reload(repl: &mut Repl) -> String {
    let mut fresh = crate::session();
    let mut errors = Vec::new();
    for f in &repl.files {
        if let Err(mut e) = fresh.load_file(f) {
            errors.append(&mut e);
        }
    }
    if let Some(scene) = &repl.scene {
        if let Err(mut e) = load_scene(&mut fresh, scene) {
            errors.append(&mut e);
        }
    }
    for t in &repl.typed {
        if let Err(mut e) = fresh.load_source(&t.name, &t.text, Path::new(".")) {
            errors.append(&mut e);
        }
    }
    if !errors.is_empty() {
        return repl.render(&fresh, &errors);
    }
    repl.session = fresh;
    repl.cache.reset();
    format!(
        "reloaded {} file{}\n",
        repl.files.len(),
        if repl.files.len() == 1 { "" } else { "s" }
    )
}

/// `:listing [Name | Name/Arity]`: the clauses in predicate order.
fn listing(repl: &Repl, arg: &str) -> String {
    let prog = &repl.session.program;
    let (name, arity) = match arg.rsplit_once('/') {
        Some((n, a)) if a.parse::<u32>().is_ok() => (n, a.parse::<u32>().ok()),
        _ => (arg, None),
    };
    let keys: Vec<_> = prog
        .preds
        .keys()
        .copied()
        .filter(|k| {
            let n = prog.interner.name(k.name);
            !n.starts_with('$')
                && (name.is_empty() || n == name)
                && arity.is_none_or(|a| a == k.arity)
        })
        .collect();
    if keys.is_empty() {
        return if arg.is_empty() {
            "% no clauses\n".into()
        } else {
            format!("% no clauses for {arg}\n")
        };
    }
    let sources = &repl.session.sources;
    tablog_core::ir::pretty::listing(prog, keys, &|span| {
        let file = sources.try_get(span.file)?;
        file.text
            .get(span.start as usize..span.end as usize)
            .map(str::to_string)
    })
}

/// `:evidence ATOM [true|false]`: checked by parsing, kept as text for later queries.
fn evidence(repl: &mut Repl, arg: &str) -> String {
    let (atom, value) = match arg.rsplit_once(char::is_whitespace) {
        Some((a, "true")) => (a.trim(), true),
        Some((a, "false")) => (a.trim(), false),
        _ => (arg, true),
    };
    if atom.is_empty() {
        return "usage: :evidence ATOM [true|false]\n".into();
    }
    // Parsed alone: a scratch session holds the source the diagnostics point into.
    let mut copy = crate::session();
    let file = copy.sources.add("<repl:evidence>", atom);
    match syntax::parse_term(file, atom) {
        Ok(t) if t.callable().is_some() => {
            repl.evidence.retain(|(a, _)| a != atom);
            repl.evidence.push((atom.to_string(), value));
            let total = if repl.time {
                repl.total()
            } else {
                String::new()
            };
            format!(
                "evidence {atom} = {value} ({} atom{})\n{total}",
                repl.evidence.len(),
                if repl.evidence.len() == 1 { "" } else { "s" }
            )
        }
        Ok(_) => format!("evidence must be an atom, not `{atom}`\n"),
        Err(diags) => repl.render(&copy, &diags),
    }
}

/// `:dt` (DTProbLog) or `:map`: the strategy, printed like `tablog dt` / `tablog map`. The
/// ground program and circuit are kept in the cache as a query's are (only the search runs
/// again on a hit; `:set search` changes the search, not the circuit).
fn strategy(repl: &mut Repl, dt: bool) -> String {
    let key = cache::Key {
        kind: if dt { "dt" } else { "map" },
        input: String::new(),
        evidence: repl.evidence.clone(),
        actions: repl.actions.clone(),
    };
    let mut scratch = crate::session();
    let options = repl.run_options();
    let (search, limits) = (repl.search, SearchLimits::of(&options.compile));
    if let Some(entry) = repl.cache.get(&key) {
        let result = solve(&mut scratch, &entry.gp, &entry.circuit, dt, search, &limits);
        let output = entry.output.clone();
        if let Ok(s) = result {
            // Name the evidence source as a fresh run would.
            if !repl.evidence.is_empty() {
                repl.next_source_name();
            }
            let mut out = format_strategy(repl, &s, &output, dt);
            if repl.time {
                out.push_str("% reused: the ground program and circuit\n");
                out.push_str(&repl.timing(&scratch));
            }
            return out;
        }
    }
    let mut session = match repl.with_evidence() {
        Ok(s) => s,
        Err(failed) => return repl.render(&failed.0, &failed.1),
    };
    let compiled = if dt {
        session.decision_circuit(&options)
    } else {
        session.map_circuit(&options, MapMode::Joint)
    };
    let result = compiled.and_then(|(gp, circuit, output)| {
        let s = solve(&mut session, &gp, &circuit, dt, search, &limits)?;
        Ok((s, gp, circuit, output))
    });
    let mut out = match result {
        Ok((s, gp, circuit, output)) => {
            let text = format_strategy(repl, &s, &output, dt);
            if repl.cache.enabled {
                let roots: &[&str] = if dt {
                    &["utility", "evidence", "ensure_true", "ensure_false"]
                } else {
                    &["query", "evidence"]
                };
                let deps = repl
                    .cache
                    .deps(&repl.session.program, &session.program, roots);
                repl.cache.insert(
                    key,
                    cache::Entry {
                        gp,
                        circuit,
                        output,
                        vars: Vec::new(),
                        ground: false,
                        deps,
                    },
                );
            }
            text
        }
        Err(diags) => repl.render(&session, &diags),
    };
    out.push_str(&repl.timing(&session));
    out
}

fn solve(
    session: &mut Session,
    gp: &GroundProgram,
    circuit: &Circuit,
    dt: bool,
    search: DtSearch,
    limits: &SearchLimits,
) -> Result<Strategy, Vec<Diagnostic>> {
    if dt {
        session.solve_decisions(gp, circuit, search, limits)
    } else {
        session.solve_map(gp, circuit, MapMode::Joint)
    }
}

fn format_strategy(repl: &Repl, s: &Strategy, text: &str, dt: bool) -> String {
    let warn = if s.choices.is_empty() && dt {
        "% warning: no decisions found\n"
    } else {
        ""
    };
    let body = match repl.format {
        Format::Text => output::strategy_text(s),
        Format::Json => output::strategy_json(s),
    };
    let cut = output::strategy_note(s);
    format!("{text}{warn}{cut}{body}")
}

/// `:mpe`: the most probable world, printed like `tablog mpe`.
fn mpe(repl: &mut Repl) -> String {
    let mut session = match repl.with_evidence() {
        Ok(s) => s,
        Err(failed) => return repl.render(&failed.0, &failed.1),
    };
    let options = repl.run_options();
    let mut out = match session.mpe(&options) {
        Ok((m, text)) => match repl.format {
            Format::Text => format!("{text}{}", output::mpe_text(&m, false)),
            Format::Json => format!("{text}{}", output::mpe_json(&m)),
        },
        Err(diags) => repl.render(&session, &diags),
    };
    out.push_str(&repl.timing(&session));
    out
}

/// `:explain GOAL`: the proofs of each answer, printed like `tablog explain`.
fn explain(repl: &mut Repl, arg: &str) -> String {
    if arg.is_empty() {
        return "usage: :explain GOAL\n".into();
    }
    let mut prepared = match query::prepare(repl, &format!("?- {arg}.")) {
        Ok(p) => p,
        Err(rendered) => return rendered,
    };
    let options = repl.run_options();
    let mut out = match prepared.session.explain(&options) {
        Ok((mut queries, text)) => {
            // The `:do` actions are evidence too (certain: see `actions_first`); without other
            // evidence, the table given the evidence would only repeat the probabilities.
            let evidence = |arity| {
                repl.session
                    .program
                    .is_defined(tablog_core::ir::term::PredKey {
                        name: tablog_core::ir::symbol::sym::EVIDENCE,
                        arity,
                    })
            };
            let only_actions = repl.evidence.is_empty() && !evidence(1) && !evidence(2);
            for q in &mut queries {
                if only_actions {
                    q.conditional = None;
                }
            }
            let goal = |q: &QueryProofs| query::goal_text(&q.term);
            queries.sort_by_cached_key(goal);
            let body = match repl.format {
                Format::Json => output::explain_json_named(&queries, &goal),
                Format::Text if queries.is_empty() => "false.\n".to_string(),
                Format::Text => output::explain_text_named(&queries, &goal),
            };
            format!("{text}{body}")
        }
        Err(diags) => repl.render(&prepared.session, &diags),
    };
    out.push_str(&repl.timing(&prepared.session));
    out
}

/// `:sample GOAL N [SEED]`: each answer's probability estimated from `N` worlds drawn given
/// the evidence (by rejection), with seed `SEED` (default 0).
fn sample(repl: &mut Repl, arg: &str) -> String {
    const USAGE: &str = "usage: :sample GOAL N [SEED]   (N samples, SEED a non-negative integer)\n";
    // The last one or two words are numbers: `GOAL N` or `GOAL N SEED`.
    let split_number = |text: &str| -> Option<(String, u64)> {
        let (rest, last) = text.trim_end().rsplit_once(char::is_whitespace)?;
        Some((rest.trim_end().to_string(), last.parse().ok()?))
    };
    let Some((rest, last)) = split_number(arg) else {
        return USAGE.into();
    };
    let (goal, n, seed) = match split_number(&rest) {
        Some((goal, n)) if !goal.is_empty() => (goal, n as usize, last),
        _ => (rest, last as usize, 0),
    };
    if n == 0 || goal.is_empty() {
        return USAGE.into();
    }
    let mut prepared = match query::prepare(repl, &format!("?- {goal}.")) {
        Ok(p) => p,
        Err(rendered) => return rendered,
    };
    let run = repl.run_options();
    let options = tablog_core::sample::SampleOptions {
        samples: n,
        seed,
        // Sampling stops at `:set timeout` from now, as the strategy search does.
        deadline: run.compile.deadline,
        ..Default::default()
    };
    let mut out = match prepared.session.sample(&run, &options) {
        Ok((samples, _, text)) => {
            let mut estimates: Vec<(String, f64)> = samples
                .estimates()
                .into_iter()
                .map(|a| (query::goal_text(&a.term), a.probability))
                .collect();
            estimates.sort_by(|a, b| a.0.cmp(&b.0));
            let mut body = format!(
                "{text}% {} samples, {} rejected by the evidence\n",
                samples.accepted, samples.rejected
            );
            if estimates.is_empty() {
                body.push_str("false.\n");
            }
            for (name, p) in estimates {
                body.push_str(&format!(
                    "{name}: {}\n",
                    tablog_core::ir::pretty::format_g(p, 8)
                ));
            }
            body
        }
        Err(diags) => repl.render(&prepared.session, &diags),
    };
    out.push_str(&repl.timing(&prepared.session));
    out
}

/// `:dump ground GOAL` / `:dump circuit GOAL`.
fn dump(repl: &mut Repl, arg: &str) -> String {
    let (stage, goal) = match arg.split_once(char::is_whitespace) {
        Some((s, g)) if !g.trim().is_empty() => (s, g.trim()),
        _ => return "usage: :dump ground|circuit GOAL\n".into(),
    };
    if stage != "ground" && stage != "circuit" {
        return "usage: :dump ground|circuit GOAL\n".into();
    }
    let text = format!("?- {goal}.");
    let mut prepared = match query::prepare(repl, &text) {
        Ok(p) => p,
        Err(rendered) => return rendered,
    };
    let s = &mut prepared.session;
    let options = repl.run_options();
    let result = s.ground(&options).and_then(|(gp, _)| {
        if stage == "ground" {
            Ok(gp.dump())
        } else {
            s.compile(&gp, &options).map(|c| c.dump(&gp))
        }
    });
    match result {
        Ok(text) => text,
        Err(diags) => repl.render(&prepared.session, &diags),
    }
}

/// The scene's facts and `library(tabletop)` into `session`.
fn load_scene(
    session: &mut Session,
    path: &Path,
) -> Result<(), Vec<tablog_core::diagnostics::Diagnostic>> {
    session.load_file(path)?;
    session.load_source(
        "<repl:tabletop>",
        ":- use_module(library(tabletop)).\n",
        Path::new("."),
    )
}

fn sim_request(repl: &Repl, actions: Vec<String>, render: Option<PathBuf>) -> Option<SimRequest> {
    let scene = repl.scene.clone()?;
    Some(SimRequest {
        scene,
        actions,
        render,
        ..SimRequest::default()
    })
}

/// `:scene FILE`: loads the scene into the program and describes it; clears the actions.
fn scene(repl: &mut Repl, arg: &str) -> String {
    if arg.is_empty() {
        return "usage: :scene FILE\n".into();
    }
    let path = PathBuf::from(unquote(arg));
    let mut copy = repl.session.clone();
    if let Err(diags) = load_scene(&mut copy, &path) {
        return repl.render(&copy, &diags);
    }
    let req = SimRequest {
        scene: path.clone(),
        ..SimRequest::default()
    };
    let mut scratch = crate::session();
    match sim(&mut scratch, &req) {
        Ok(report) => {
            repl.commit(copy);
            repl.scene = Some(path);
            repl.actions.clear();
            report.text
        }
        Err(diags) => repl.render(&scratch, &diags),
    }
}

/// `:do ACTION`: replays the scene with every action so far plus this one and prints this
/// step's effects; later queries run after the same actions.
fn act(repl: &mut Repl, arg: &str) -> String {
    if arg.is_empty() {
        return "usage: :do ACTION   (tap(O), push(O), grasp(O), insert(O, cube|cylinder))\n"
            .into();
    }
    let mut actions = repl.actions.clone();
    actions.push(arg.to_string());
    let Some(req) = sim_request(repl, actions.clone(), None) else {
        return "no scene: load one with :scene FILE first\n".into();
    };
    let mut scratch = crate::session();
    match sim(&mut scratch, &req) {
        Ok(report) => {
            repl.actions = actions;
            let marker = format!("step {}:", repl.actions.len());
            match report.text.find(&marker) {
                Some(i) => report.text[i..].to_string(),
                None => report.text,
            }
        }
        Err(diags) => repl.render(&scratch, &diags),
    }
}

/// `:render FILE.svg` (`FILE.png`, the strip as an image; `FILE.html`, an animation): the scene and every action so far, one
/// frame per step.
fn render(repl: &mut Repl, arg: &str) -> String {
    if arg.is_empty() {
        return "usage: :render FILE.svg (a strip), FILE.png (the strip as an image) or FILE.html (an animation)\n".into();
    }
    if !repl.writes_files {
        repl.failed.set(true);
        return ":render writes a file, which this session may not do (the playground draws the scene itself)\n".into();
    }
    let Some(req) = sim_request(
        repl,
        repl.actions.clone(),
        Some(PathBuf::from(unquote(arg))),
    ) else {
        return "no scene: load one with :scene FILE first\n".into();
    };
    let mut scratch = crate::session();
    match sim(&mut scratch, &req) {
        Ok(report) => report
            .text
            .lines()
            .filter(|l| l.starts_with("wrote "))
            .map(|l| format!("{l}\n"))
            .collect(),
        Err(diags) => repl.render(&scratch, &diags),
    }
}

/// `'file name.pl'` or `"x"` → the path text.
fn unquote(arg: &str) -> &str {
    let a = arg.trim();
    for q in ['\'', '"'] {
        if let Some(inner) = a.strip_prefix(q).and_then(|r| r.strip_suffix(q)) {
            return inner;
        }
    }
    a
}
