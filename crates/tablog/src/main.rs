//! The `tablog` command line: `tablog [prob] FILE...` prints query probabilities like
//! `problog FILE`; `--dump STAGE` prints an intermediate representation; `-v` times stages.
//! `tablog dt FILE...` finds the DTProbLog strategy of maximum expected utility, `tablog map
//! FILE...` the most probable assignment of the queries, `tablog mpe` the most probable world,
//! `tablog sample` sampled worlds or estimates, `tablog explain` the proofs of the queries,
//! printed like `problog dt` / `map` / `mpe` / `sample` / `explain`.
//! `tablog sim` and `tablog explore` drive the simulated tabletop (`tablog::tabletop_cli`).
//! Exit status: 0 success, 1 program error, 2 usage error.

#![forbid(unsafe_code)]

use clap::Parser;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use tablog_core::diagnostics::{self, Diagnostic};
use tablog_core::dt::Strategy;
use tablog_core::session::{DtSearch, MapMode, RunOptions, Session};

mod args;
mod experiment_cmd;
mod lfi_cmd;
mod sample_cmd;

use args::*;

/// `-a ARG` and `-L DIR` of the command line, for every model loaded.
static MODEL_SETUP: std::sync::OnceLock<(Vec<String>, Vec<PathBuf>)> = std::sync::OnceLock::new();

/// Applies `-j N` (or `TABLOG_THREADS`) to the compiler and rayon's pool; a usage error for a
/// `TABLOG_THREADS` that is not a positive whole number.
fn limit_threads(jobs: Option<usize>) -> Result<(), String> {
    let jobs = match (jobs, std::env::var("TABLOG_THREADS")) {
        (Some(n), _) => n,
        (None, Ok(text)) if !text.trim().is_empty() => thread_count(&text)
            .map_err(|e| format!("error: invalid TABLOG_THREADS `{text}`: {e}"))?,
        _ => return Ok(()),
    };
    tablog_core::circuit::set_threads(jobs);
    // Only fails when a pool exists already, which nothing builds before this point.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build_global();
    Ok(())
}

const SUBCOMMANDS: &[&str] = &[
    "prob",
    "dt",
    "map",
    "mpe",
    "sample",
    "explain",
    "ground",
    "bn",
    "lfi",
    "sim",
    "explore",
    "repl",
    "shell",
    "experiment",
    "web",
    "help",
    "-h",
    "--help",
    "-V",
    "--version",
];

/// A first argument that is neither a mode nor a file but is spelled like a mode (`smaple`):
/// the mode it was probably meant to be.
fn misspelt_mode(arg: &str) -> Option<&'static str> {
    if SUBCOMMANDS.contains(&arg)
        || arg.starts_with('-')
        || arg.contains(['.', '/'])
        || std::path::Path::new(arg).exists()
    {
        return None;
    }
    SUBCOMMANDS
        .iter()
        .filter(|m| !m.starts_with('-') && **m != "help")
        .map(|m| (edit_distance(arg, m), *m))
        .filter(|&(d, m)| d <= 2 && d < m.len())
        .min()
        .map(|(_, m)| m)
}

/// Levenshtein distance (short words only).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

/// ProbLog's command-line flags that do not apply to tablog: accepted with a note, so that a
/// ProbLog command line runs unchanged (`-k sdd`, `--combine`, `--nologspace`).
fn drop_problog_flags(args: &mut Vec<String>) {
    let mut i = 1;
    while i < args.len() {
        let (flag, takes_value) = match args[i].as_str() {
            "-k" | "--knowledge" => (args[i].clone(), true),
            "--combine" | "--nologspace" | "--propagate-evidence" | "--propagate-weights" => {
                (args[i].clone(), false)
            }
            _ => {
                i += 1;
                continue;
            }
        };
        let value = if takes_value && i + 1 < args.len() {
            format!(" {}", args.remove(i + 1))
        } else {
            String::new()
        };
        args.remove(i);
        eprintln!(
            "% note: `{flag}{value}` is ProbLog's and does not apply to tablog (one compiler, evidence always propagated, log space where needed); ignored"
        );
    }
}

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().collect();
    drop_problog_flags(&mut args);
    if args.iter().any(|a| a == "-v" || a == "--verbose") {
        SHOW_CODES.store(true, std::sync::atomic::Ordering::Relaxed);
    }
    if args.len() > 1 {
        if args[1] == "lfi-bn" && !std::path::Path::new(&args[1]).exists() {
            eprintln!(
                "error: `lfi-bn` is a ProbLog mode that tablog does not have; `tablog --help` lists the modes"
            );
            return ExitCode::from(2);
        }
        if let Some(mode) = misspelt_mode(&args[1]) {
            let modes: Vec<&str> = SUBCOMMANDS
                .iter()
                .copied()
                .filter(|m| !m.starts_with('-') && *m != "help")
                .collect();
            eprintln!(
                "error: `{}` is neither a mode nor a file; did you mean `{mode}`?\n\nmodes: {} (prob is the default); `tablog --help` tells more",
                args[1],
                modes.join(", ")
            );
            return ExitCode::from(2);
        }
    }
    if args.len() > 1 && !SUBCOMMANDS.contains(&args[1].as_str()) {
        args.insert(1, "prob".into());
    }
    let cli = Cli::parse_from(args);
    tablog::configure_files(tablog_core::loader::FileSystem {
        max_file_bytes: cli.max_file_size.saturating_mul(1 << 20),
        sandbox: cli.sandbox.clone(),
    });
    let _ = MODEL_SETUP.set((cli.model_args.clone(), cli.library_dirs.clone()));
    if let Err(e) = limit_threads(cli.jobs) {
        eprintln!("{e}");
        return ExitCode::from(2);
    }
    // Deep recursion in user programs needs a large stack; the budget turns overflow into errors.
    let worker = std::thread::Builder::new()
        .stack_size(1 << 30)
        .spawn(move || match cli.command {
            Command::Prob(a) => run_prob(a),
            Command::Dt(a) => {
                let search = match a.search {
                    SearchArg::Exhaustive => DtSearch::Exact,
                    SearchArg::Local => DtSearch::Local,
                };
                let strict = a.strict;
                run_strategy(&a.common, move |s, o| {
                    let (strategy, output) = s.decide(o, search)?;
                    match strategy.upper_bound {
                        Some(upper) if strict => Err(vec![search_cut(&strategy, upper)]),
                        _ => Ok((strategy, output)),
                    }
                })
            }
            Command::Map(a) => {
                let mode = if a.marginal {
                    MapMode::Marginal
                } else {
                    MapMode::Joint
                };
                run_strategy(&a.common, |s, o| s.map(o, mode))
            }
            Command::Mpe(a) => run_mpe(a),
            Command::Sample(a) => sample_cmd::run(a),
            Command::Explain(a) => run_explain(a),
            Command::Ground(a) => run_ground(a),
            Command::Bn(a) => run_bn(a),
            Command::Lfi(a) => lfi_cmd::run(a),
            Command::Sim(a) => run_sim(a),
            Command::Explore(a) => run_explore(a),
            Command::Repl(a) => tablog::repl::run(&a.files),
            Command::Experiment(a) => experiment_cmd::run(a),
            Command::Web(a) => tablog::web::serve(tablog::web::WebOptions {
                files: a.files,
                host: a.host,
                port: a.port,
                open: a.open,
                limits: tablog::web::api::RunLimits {
                    timeout: a.timeout,
                    max_memory: a.max_memory.saturating_mul(1 << 20),
                    max_program_bytes: a.max_program.saturating_mul(1 << 10),
                },
                max_runs: a.max_runs,
            }),
        });
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => check_written(code),
        _ => {
            eprintln!("internal error: the worker thread failed");
            ExitCode::from(70)
        }
    }
}

/// Set when the command line has `-v`: diagnostics then show their stable codes.
static SHOW_CODES: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

fn report(session: &Session, diags: &[Diagnostic]) -> ExitCode {
    let colour = std::io::stderr().is_terminal();
    let text = if SHOW_CODES.load(std::sync::atomic::Ordering::Relaxed) {
        diagnostics::render_with_codes(diags, &session.sources, colour)
    } else {
        diagnostics::render(diags, &session.sources, colour)
    };
    eprint!("{text}");
    ExitCode::from(1)
}

/// The model on standard input (the file `-`, as in ProbLog), named `<stdin>`.
fn load_stdin(session: &mut Session) -> Result<(), Vec<Diagnostic>> {
    let mut text = String::new();
    if let Err(e) = std::io::Read::read_to_string(&mut std::io::stdin(), &mut text) {
        return Err(vec![Diagnostic::new(
            tablog_core::diagnostics::ErrorClass::IoError,
            "tablog::cli::stdin",
            format!("cannot read the model from standard input: {e}"),
        )]);
    }
    let dir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    session.load_source("<stdin>", &text, &dir)
}

/// A session with all `files` loaded, or the exit code after reporting their errors.
fn load(files: &[PathBuf]) -> Result<Session, ExitCode> {
    let mut session = tablog::session();
    let (model_args, library_dirs) = MODEL_SETUP.get().cloned().unwrap_or_default();
    for dir in &library_dirs {
        session.add_library_dir(dir);
    }
    let mut errors = Vec::new();
    for f in files {
        let loaded = if f.as_os_str() == "-" {
            load_stdin(&mut session)
        } else {
            session.load_file(f)
        };
        if let Err(mut e) = loaded {
            errors.append(&mut e);
        }
    }
    if errors.is_empty() && (!model_args.is_empty() || calls_cmd_args(&session)) {
        // `cmd_args/1`: the `-a` arguments as atoms (`[]` without any), as in ProbLog.
        let atoms: Vec<String> = model_args
            .iter()
            .map(|a| tablog_core::Term::atom(a.clone()).to_string())
            .collect();
        let clause = format!("cmd_args([{}]).\n", atoms.join(", "));
        if let Err(mut e) =
            session.load_source("<command line>", &clause, std::path::Path::new("."))
        {
            errors.append(&mut e);
        }
    }
    if errors.is_empty() {
        Ok(session)
    } else {
        Err(report(&session, &errors))
    }
}

/// Whether a loaded source mentions `cmd_args` (which then needs its clause, `[]` or not).
fn calls_cmd_args(session: &Session) -> bool {
    (0..session.sources.len() as u32).any(|i| {
        session
            .sources
            .get(tablog_core::source::FileId(i))
            .text
            .contains("cmd_args")
    })
}

/// Set when writing results to stdout failed (a full disk, a closed pipe): the run then
/// ends with exit status 1 and a message, never silently with 0.
static WRITE_FAILED: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Writes a command's result to stdout.
fn print(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        let mut failed = WRITE_FAILED.lock().unwrap_or_else(|p| p.into_inner());
        failed.get_or_insert_with(|| e.to_string());
    }
}

/// Exit status 1 with a message if any result could not be written (after a final flush).
fn check_written(code: ExitCode) -> ExitCode {
    use std::io::Write as _;
    let flushed = std::io::stdout().lock().flush();
    let failed = WRITE_FAILED
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .take();
    let error = failed.or_else(|| flushed.err().map(|e| e.to_string()));
    match error {
        None => code,
        Some(e) => {
            eprintln!("IOError: cannot write the results to standard output: {e}");
            ExitCode::from(1)
        }
    }
}

/// Prints the stage times of the last run (`-v`).
fn print_timings(session: &Session) {
    for (stage, t) in &session.timings.stages {
        eprintln!("% {stage}: {:.6} s", t.as_secs_f64());
    }
    if let Some(peak) = tablog_core::ground::engine::peak_resident_bytes() {
        eprintln!(
            "% peak memory: {:.1} MiB",
            peak as f64 / f64::from(1u32 << 20)
        );
    }
}

/// `tablog dt` and `tablog map`: load, optimise, print the strategy.
fn run_strategy(
    args: &CommonArgs,
    run: impl FnOnce(&mut Session, &RunOptions) -> Result<(Strategy, String), Vec<Diagnostic>>,
) -> ExitCode {
    let (strategy, output) = match run_common(args, |_| {}, run) {
        Ok(r) => r,
        Err(code) => return code,
    };
    eprint!("{output}");
    if strategy.choices.is_empty() {
        eprintln!("% warning: no decisions found");
    }
    eprint!("{}", tablog::output::strategy_note(&strategy));
    if args.verbose {
        eprintln!("% circuit: {} nodes", strategy.circuit_nodes);
        if strategy.exact {
            eprintln!(
                "% exact: {} decisions in {} components, {} complete strategies evaluated",
                strategy.choices.len(),
                strategy.components,
                strategy.evaluated
            );
        } else {
            eprintln!("% approximate: {} strategies evaluated", strategy.evaluated);
        }
    }
    print(&match args.format {
        StrategyFormat::Text => tablog::output::strategy_text(&strategy),
        StrategyFormat::Json => tablog::output::strategy_json(&strategy),
    });
    ExitCode::SUCCESS
}

/// `tablog dt --strict`: the error of an exact search the time budget cut.
fn search_cut(strategy: &Strategy, upper: f64) -> Diagnostic {
    Diagnostic::new(
        tablog_core::diagnostics::ErrorClass::CompilationLimit,
        "tablog::dt::time_budget",
        format!(
            "the exact strategy search ran out of time (`--timeout`); the best strategy found scores {} and the optimum is at most {upper}",
            strategy.score
        ),
    )
    .help("raise `--timeout`, or leave out `--strict` to get the best strategy found")
}

/// Loads the files, runs `run` with the common options (adjusted by `adjust`), prints the
/// stage times with `-v` and reports errors: what every command that runs a program shares.
fn run_common<T>(
    args: &CommonArgs,
    adjust: impl FnOnce(&mut RunOptions),
    run: impl FnOnce(&mut Session, &RunOptions) -> Result<T, Vec<Diagnostic>>,
) -> Result<T, ExitCode> {
    let start = std::time::Instant::now();
    let mut session = load(&args.files)?;
    let mut options = args.budget.options(start, args.verbose);
    adjust(&mut options);
    let result = run(&mut session, &options);
    if args.verbose {
        print_timings(&session);
    }
    result.map_err(|diags| report(&session, &diags))
}

fn run_mpe(args: MpeArgs) -> ExitCode {
    let (mpe, output) = match run_common(&args.common, |_| {}, |s, o| s.mpe(o)) {
        Ok(r) => r,
        Err(code) => return code,
    };
    eprint!("{output}");
    if args.common.verbose {
        eprintln!("% circuit: {} nodes", mpe.circuit_nodes);
    }
    print(&match args.common.format {
        StrategyFormat::Text => tablog::output::mpe_text(&mpe, args.full),
        StrategyFormat::Json => tablog::output::mpe_json(&mpe),
    });
    ExitCode::SUCCESS
}

fn run_explain(args: CommonArgs) -> ExitCode {
    let (queries, output) = match run_common(&args, |_| {}, |s, o| s.explain(o)) {
        Ok(r) => r,
        Err(code) => return code,
    };
    eprint!("{output}");
    print(&match args.format {
        StrategyFormat::Text => tablog::output::explain_text(&queries),
        StrategyFormat::Json => tablog::output::explain_json(&queries),
    });
    ExitCode::SUCCESS
}

fn run_ground(args: GroundArgs) -> ExitCode {
    use tablog_core::ground::export::{export, ExportFormat};
    let format = args.format;
    let output = args.export.output.clone();
    let text = run_ground_program(args.export, move |session, gp| {
        let builtin = |name: &str, arity: usize| session.builtins().is_builtin(name, arity);
        match format {
            GroundFormat::Pl => export(gp, ExportFormat::Prolog, &builtin),
            GroundFormat::Dot => export(gp, ExportFormat::Dot, &builtin),
            GroundFormat::Cnf => export(gp, ExportFormat::Cnf, &builtin),
            GroundFormat::Text => Ok(gp.dump()),
        }
    });
    write_result(text, output.as_deref())
}

fn run_bn(args: BnArgs) -> ExitCode {
    use tablog_core::ground::bayes_net::{bayes_net, NetFormat};
    let format = match args.format {
        BnFormat::Hugin => NetFormat::Hugin,
        BnFormat::Xdsl => NetFormat::Xdsl,
        BnFormat::Uai08 => NetFormat::Uai,
        BnFormat::Dot => NetFormat::Dot,
    };
    let output = args.export.output.clone();
    let text = run_ground_program(args.export, move |_, gp| bayes_net(gp, format));
    write_result(text, output.as_deref())
}

/// Grounds the files and turns the ground program into text.
fn run_ground_program(
    args: ExportArgs,
    show: impl FnOnce(
        &Session,
        &tablog_core::ground::ground_program::GroundProgram,
    ) -> Result<String, Vec<Diagnostic>>,
) -> Result<String, ExitCode> {
    let common = CommonArgs {
        files: args.files,
        format: StrategyFormat::Text,
        verbose: args.verbose,
        budget: args.budget,
    };
    run_common(
        &common,
        |_| {},
        |session, options| {
            let mut options = options.clone();
            if session.is_decision_problem() {
                options.ground.task = tablog_core::ground::GroundTask::Decisions;
            }
            let (gp, output) = session.ground(&options)?;
            eprint!("{output}");
            show(session, &gp)
        },
    )
}

/// Prints a command's text, or writes it to `output` (ProbLog's `-o`).
fn write_result(text: Result<String, ExitCode>, output: Option<&std::path::Path>) -> ExitCode {
    match (text, output) {
        (Ok(text), None) => {
            print(&text);
            ExitCode::SUCCESS
        }
        (Ok(text), Some(path)) => match std::fs::write(path, text) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("IOError: cannot write {}: {e}", path.display());
                ExitCode::from(1)
            }
        },
        (Err(code), _) => code,
    }
}

fn run_prob(args: ProbArgs) -> ExitCode {
    let common = CommonArgs {
        files: args.files.clone(),
        format: StrategyFormat::Text,
        verbose: args.verbose,
        budget: args.budget.clone(),
    };
    let logspace = args.logspace;
    let result = run_common(
        &common,
        |o| o.logspace = logspace,
        |session, options| match args.dump {
            Some(Stage::Ast) => Ok(session
                .asts
                .iter()
                .flat_map(|(_, ast)| ast.items.iter().map(|item| format!("{item:?}\n")))
                .collect()),
            Some(Stage::Ir) => Ok(dump_ir(session)),
            Some(Stage::Ground) => session.ground(options).map(|(gp, _)| gp.dump()),
            Some(Stage::Circuit) => session.ground(options).and_then(|(gp, _)| {
                let c = session.compile(&gp, options)?;
                Ok(c.dump(&gp))
            }),
            None if args.strict => session
                .probabilities(options)
                .map(|answers| exact_text(session, &answers, &args)),
            None => {
                let search = bounds_options(&args, options);
                let share = if args.bounds { 0.5 } else { 0.9 };
                session
                    .probabilities_or_bounds(options, &search, share)
                    .map(|outcome| bounded_text(session, &outcome, &args))
            }
        },
    );
    write_result(result, args.output.as_deref())
}

/// The printed results of an exact run.
fn exact_text(
    session: &Session,
    answers: &tablog_core::session::Answers,
    args: &ProbArgs,
) -> String {
    eprint!("{}", answers.output);
    if answers.results.is_empty() && has_utilities(session) {
        eprintln!(
            "% no queries, but the program has utilities: try `tablog dt` for its best strategy"
        );
    }
    if args.verbose {
        print_evaluation(session, answers);
    }
    match args.format {
        Format::Text => tablog::output::text(answers),
        Format::Json => tablog::output::json(answers),
        Format::Prolog => tablog::output::prolog(answers),
    }
}

/// The bounds search of `tablog prob`: `--gap`, `-v` progress, Ctrl-C with `--bounds`.
fn bounds_options(args: &ProbArgs, options: &RunOptions) -> tablog_core::bounds::BoundsOptions {
    let mut search = tablog_core::bounds::BoundsOptions {
        gap: args.gap,
        // Not asked for bounds: after an exact budget that ran out early, search a tenth of
        // the time budget (at least a second), not all of it.
        max_seconds: (!args.bounds).then(|| (args.budget.timeout / 10.0).max(1.0)),
        ..Default::default()
    };
    if args.verbose {
        search.progress = Some(tablog_core::bounds::BoundsHook(std::sync::Arc::new(
            |p: &tablog_core::bounds::BoundsProgress| {
                eprintln!("{}", tablog::output::bounds_progress_line(p));
            },
        )));
    }
    if args.bounds {
        // Ctrl-C ends the search with the bounds found so far (a second one, the process).
        let flag = options
            .compile
            .interrupt
            .clone()
            .unwrap_or_else(|| std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false)));
        let raised = flag.clone();
        let _ = ctrlc::set_handler(move || {
            if raised.swap(true, std::sync::atomic::Ordering::Relaxed) {
                std::process::exit(130);
            }
        });
        search.interrupt = Some(flag);
    }
    search
}

/// The printed results of `tablog prob` when bounds may stand in for exact answers.
fn bounded_text(
    session: &Session,
    outcome: &tablog_core::session::Outcome,
    args: &ProbArgs,
) -> String {
    use tablog_core::session::Outcome;
    match outcome {
        Outcome::Exact(answers) if !args.bounds => return exact_text(session, answers, args),
        Outcome::Exact(answers) => eprint!("{}", answers.output),
        Outcome::Bounds { output, .. } => {
            eprint!("{output}");
            eprintln!("{}", tablog::output::outcome_note(outcome));
        }
    }
    let results = outcome.bounds();
    match args.format {
        Format::Json => tablog::output::bounds_json(&results),
        _ => tablog::output::bounds_text(&results),
    }
}

/// Whether the program defines `utility/2` (a DTProbLog model run as `tablog prob`).
fn has_utilities(session: &Session) -> bool {
    let program = &session.program;
    program.interner.lookup("utility").is_some_and(|name| {
        program
            .preds
            .contains_key(&tablog_core::ir::term::PredKey { name, arity: 2 })
    })
}

/// `-v` of `tablog prob`: the circuit's size and the evaluation's speed.
fn print_evaluation(session: &Session, answers: &tablog_core::session::Answers) {
    if let Some(e) = &answers.eliminated {
        eprintln!(
            "% variable elimination: {} variables, {} run{}, widest table {} entries, {:.3e} multiply-adds",
            e.variables,
            e.runs,
            if e.runs == 1 { "" } else { "s" },
            e.widest_table,
            e.operations as f64
        );
        return;
    }
    eprintln!("% circuit: {} nodes", answers.circuit_nodes);
    let evaluate = session
        .timings
        .stages
        .iter()
        .find(|(stage, _)| *stage == "evaluate");
    if let Some(&(_, t)) = evaluate {
        let rate = answers.edges_evaluated as f64 / t.as_secs_f64().max(1e-9);
        eprintln!(
            "% evaluated: {} edges, {:.3e} edges/s",
            answers.edges_evaluated, rate
        );
    }
}

fn print_report(r: tablog::tabletop_cli::Report, verbose: bool) -> ExitCode {
    print(&r.text);
    if verbose {
        eprint!("{}", r.timing);
    }
    ExitCode::SUCCESS
}

fn run_sim(a: SimArgs) -> ExitCode {
    use tablog::tabletop_cli::{sim, SimRequest};
    let mut session = tablog::session();
    let req = SimRequest {
        scene: a.scene,
        actions: a.actions,
        render: a.render,
        seed: a.seed,
        action_noise: a.action_noise,
        perception_noise: a.perception_noise,
    };
    match sim(&mut session, &req) {
        Ok(r) => print_report(r, a.verbose),
        Err(diags) => report(&session, &diags),
    }
}

fn run_explore(a: ExploreArgs) -> ExitCode {
    use tablog::tabletop_cli::{explore, ExploreRequest};
    let req = ExploreRequest {
        pairs: a.pairs,
        seed: a.seed,
        output: a.output,
        action_noise: a.action_noise,
        perception_noise: a.perception_noise,
    };
    match explore(&req) {
        Ok(r) => print_report(r, true),
        Err(diags) => report(&tablog::session(), &diags),
    }
}

fn dump_ir(session: &Session) -> String {
    let prog = &session.program;
    tablog_core::ir::pretty::listing(prog, prog.preds.keys().copied().collect(), &|_| None)
}
