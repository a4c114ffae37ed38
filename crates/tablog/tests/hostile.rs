//! Hostile input: programs a user's mistakes produce (cyclic terms, deep terms, huge lines,
//! runaway recursion, pipes and devices as files, integer edges). Each runs through the
//! binary under `--timeout 5 --max-memory 1000` and must: end by itself (no signal, no
//! internal error), within the time budget plus 20% (plus start-up), with a peak resident
//! memory within the memory budget plus 20%, and give ProbLog 2.3's answer where ProbLog gives
//! one, or the named error class.
//!
//! Run with `cargo test --test hostile`.

#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TIMEOUT_S: f64 = 5.0;
const MEMORY_MIB: u64 = 1000;

/// What a case must print: a line of stdout, or an error class at the start of stderr's
/// diagnostic.
enum Expect {
    Answer(&'static str),
    Error(&'static str),
    /// Either ProbLog's answer within the budget or the budget's error (a run whose speed
    /// depends on the build: debug or release).
    AnswerOrLimit(&'static str),
}

struct Case {
    name: &'static str,
    program: String,
    expect: Expect,
}

fn case(name: &'static str, program: &str, expect: Expect) -> Case {
    Case {
        name,
        program: program.to_string(),
        expect,
    }
}

fn cases() -> Vec<Case> {
    use Expect::*;
    let lists = ":- use_module(library(lists)).\n:- use_module(library(apply)).\n";
    vec![
        case(
            "cyclic_terms",
            "p :- X = f(X), Y = f(Y), X == Y.\nquery(p).\n",
            Error("OccursCheck"),
        ),
        case(
            "cyclic_head",
            "q(X, X).\np :- q(Y, f(Y)).\nquery(p).\n",
            Error("OccursCheck"),
        ),
        case(
            "cyclic_in_findall",
            "p :- findall(X, X = [a|X], L), L = [_].\nquery(p).\n",
            Error("OccursCheck"),
        ),
        // 1.2 million tokens (`f(` is one), past the million a clause may have (the issue's
        // 3-million-deep file gives the same error; this one is smaller so that the debug build
        // reads it fast).
        Case {
            name: "deep_term_600k",
            program: format!(
                "p({}a{}).\nquery(p(_)).\n",
                "f(".repeat(600_000),
                ")".repeat(600_000)
            ),
            expect: Error("ParseError"),
        },
        Case {
            name: "long_line",
            program: format!("{}query(a). )\n", " ".repeat(65_530)),
            expect: Error("ParseError"),
        },
        case(
            "min_int_div",
            "p(X) :- M is -9223372036854775807-1, X is M // -1.\nquery(p(_)).\n",
            Error("ArithmeticError"),
        ),
        case(
            "huge_length",
            "p :- length(_, 9223372036854775807).\nquery(p).\n",
            Error("GroundingLimit"),
        ),
        case(
            "runaway_recursion",
            "p(X) :- p(f(X)).\nquery(p(a)).\n",
            Error("GroundingLimit"),
        ),
        Case {
            name: "long_list_vars",
            program: format!(
                "{lists}p :- length(L, 1000000), copy_term(L, M), L = M, msort(M, S), length(S, N), N > 0.\nquery(p).\n"
            ),
            expect: AnswerOrLimit("p: 1"),
        },
        Case {
            name: "maplist_100k",
            program: format!("{lists}p :- length(L, 100000), maplist(=(a), L).\nquery(p).\n"),
            expect: AnswerOrLimit("p: 1"),
        },
        case(
            "findall_million",
            "p :- findall(X, between(1, 1000000, X), L), length(L, N), N > 0.\nquery(p).\n",
            AnswerOrLimit("p: 1"),
        ),
        case(
            "negative_cycle_cut_by_evidence",
            "0.5::a.\nq :- a, \\+q.\nevidence(a, false).\nquery(q).\n",
            Answer("q: 0"),
        ),
        // Recursion over a list's suffixes keeps one copy of each ground suffix (shared
        // subterms), so memory is linear: ProbLog 2.3 answers 10,000 items in 59 MB; tablog
        // once took 2.3 GB for 5000. And its time is linear (the persistent ground area): 20,000
        // items took 12 s in a release build when each level decoded its child's list, far
        // past this case's 5 s; now a debug build needs about a second.
        Case {
            name: "list_suffixes",
            program: format!("{lists}p :- numlist(1, 20000, L), sum_list(L, S), S > 0.\nquery(p).\n"),
            expect: Answer("p: 1"),
        },
        case(
            "unknown_in_negation",
            "p :- \\+ nosuch.\nquery(p).\n",
            Error("UnknownClause"),
        ),
        // A message that quotes a 200 KB atom keeps its ends only (the harness checks that
        // stderr stays short); it once printed the whole atom.
        case(
            "huge_atom_in_a_message",
            ":- use_module(library(string)).\np :- findall('f(', between(1, 100000, _), L), concat(L, A), term_to_atom(_, A).\nquery(p).\n",
            Error("ParseError"),
        ),
    ]
}

/// Runs the binary; returns exit status, stdout, stderr, wall time and peak RSS (KiB).
fn run(args: &[&str]) -> (Option<i32>, String, String, Duration, i64) {
    use std::io::Read;
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run tablog");
    let (mut out, mut err) = (String::new(), String::new());
    let mut stdout = child.stdout.take().expect("stdout");
    let mut stderr = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || {
        let mut e = String::new();
        let _ = stderr.read_to_string(&mut e);
        e
    });
    let _ = stdout.read_to_string(&mut out);
    err.push_str(&reader.join().expect("stderr reader"));
    let mut status = 0;
    // SAFETY: rusage is plain data, and `child.id()` is our own unreaped child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    let waited = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(waited, pid, "wait4");
    // Reaped by wait4 above; `wait` now only reports what is already known (or an error).
    let _ = child.try_wait();
    let elapsed = start.elapsed();
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (code, out, err, elapsed, usage.ru_maxrss)
}

fn budget_args(command: &[&str], file: &Path) -> Vec<String> {
    let mut args: Vec<String> = command.iter().map(|a| a.to_string()).collect();
    args.extend([
        file.display().to_string(),
        "--timeout".into(),
        TIMEOUT_S.to_string(),
        "--max-memory".into(),
        MEMORY_MIB.to_string(),
    ]);
    args
}

/// Every result line without ProbLog's alignment (`p:\t1` and `  p: 1` both read `p: 1`).
fn answers(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect()
}

fn check(name: &str, file: &Path, expect: &Expect) {
    check_command(&[], name, file, expect)
}

fn check_command(command: &[&str], name: &str, file: &Path, expect: &Expect) {
    let args = budget_args(command, file);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err, elapsed, peak_kib) = run(&args);
    let what = format!(
        "case {name}: exit {code:?}, {elapsed:?}, {peak_kib} KiB\nstdout: {out}\nstderr: {}",
        &err[..err.len().min(2000)]
    );
    assert!(code.is_some(), "killed by a signal: {what}");
    assert_ne!(code, Some(70), "internal error: {what}");
    assert!(
        elapsed.as_secs_f64() <= TIMEOUT_S * 1.2 + 1.0,
        "past the time budget: {what}"
    );
    assert!(
        peak_kib as u64 <= MEMORY_MIB * 1024 * 12 / 10,
        "past the memory budget: {what}"
    );
    let has_answer = |a: &str| answers(&out).iter().any(|l| l == a);
    let has_error = |class: &str| err.lines().any(|l| l.contains(&format!("{class}:")));
    match expect {
        Expect::Answer(a) => assert!(has_answer(a) && code == Some(0), "expected `{a}`: {what}"),
        Expect::Error(class) => {
            assert!(
                has_error(class) && code == Some(1),
                "expected {class}: {what}"
            )
        }
        Expect::AnswerOrLimit(a) => assert!(
            (has_answer(a) && code == Some(0))
                || ((has_error("GroundingLimit") || has_error("CompilationLimit"))
                    && code == Some(1)),
            "expected `{a}` or a budget's error: {what}"
        ),
    }
    // A diagnostic shows a few lines around the error, never the whole (huge) input.
    assert!(err.len() < 20_000, "stderr of {} bytes: {what}", err.len());
}

/// Writes `program` to a fresh scratch folder `sub`, runs `command` on it with the budgets,
/// and checks the outcome; the folder is removed afterwards.
fn check_program(sub: &str, command: &[&str], name: &str, program: &str, expect: &Expect) {
    let dir = scratch_dir().join(sub);
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join(format!("{name}.pl"));
    std::fs::write(&file, program).expect("write");
    check_command(command, name, &file, expect);
    let _ = std::fs::remove_dir_all(&dir);
}

fn scratch_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tablog-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn hostile_programs_stay_within_their_budgets() {
    let dir = scratch_dir();
    for c in cases() {
        let file = dir.join(format!("{}.pl", c.name));
        std::fs::write(&file, &c.program).expect("write case");
        check(c.name, &file, &c.expect);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A pipe or a device given as a program is refused at once (it would block or never end).
#[test]
fn pipes_and_devices_are_not_read() {
    let dir = scratch_dir().join("fifo");
    std::fs::create_dir_all(&dir).expect("dir");
    let fifo = dir.join("model.pl");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let mut files = vec![PathBuf::from("/dev/zero")];
    if made.is_ok_and(|s| s.success()) {
        files.push(fifo);
    }
    for f in files {
        check("device", &f, &Expect::Error("IOError"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Results that cannot be written (a full disk) make exit status 1 with a message.
#[test]
fn write_errors_are_reported() {
    let full = std::fs::File::create("/dev/full");
    let Ok(full) = full else { return };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/alarm.pl");
    let out = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .arg(root)
        .stdout(full)
        .output()
        .expect("run tablog");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("IOError"));
}

/// Budgets that are not finite positive numbers are usage errors, not panics.
#[test]
fn bad_budgets_are_usage_errors() {
    for bad in ["nan", "inf", "-1", "0"] {
        let (code, _, err, _, _) = run(&["examples/alarm.pl", "--timeout", bad]);
        assert_eq!(code, Some(2), "--timeout {bad}: {err}");
    }
}

/// The exact decision search is under `--timeout` too: 40 decisions linked in a chain, whose
/// bounds prune little, stop at the deadline with the best score found so far.
#[test]
fn decision_search_stops_at_the_deadline() {
    let mut program = String::new();
    for i in 0..40 {
        program.push_str(&format!(
            "?::d{i}.\n0.5::p{i}.\nw{i} :- d{i}, p{i}.\nutility(w{i}, {}).\nutility(d{i}, -{}).\n",
            i % 7 + 1,
            i % 5 + 1
        ));
        if i > 0 {
            program.push_str(&format!(
                "c{i} :- d{}, d{i}.\nutility(c{i}, {}).\n",
                i - 1,
                i as i64 % 3 - 1
            ));
        }
    }
    check_program(
        "dt",
        &["dt", "--strict"],
        "decision_chain",
        &program,
        &Expect::AnswerOrLimit("SCORE: 0"),
    );
    // Without --strict, a cut search prints the best strategy found and a bound.
    let dir = std::env::temp_dir().join(format!("tablog-hostile-dt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let file = dir.join("decision_chain.pl");
    std::fs::write(&file, &program).expect("write program");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(["dt", "--timeout", "2"])
        .arg(&file)
        .output()
        .expect("run tablog");
    let _ = std::fs::remove_dir_all(&dir);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    if stderr.contains("ran out of time") {
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        let score: f64 = stdout
            .lines()
            .find_map(|l| l.strip_prefix("SCORE: "))
            .expect("a SCORE line")
            .parse()
            .expect("a number");
        let upper: f64 = stderr
            .split("the optimum is at most ")
            .nth(1)
            .expect("the bound")
            .trim()
            .parse()
            .expect("a number");
        assert!(score <= upper, "{score} > {upper}");
    }
}

/// Sampling is under `--timeout` too: a billion samples stop at the deadline.
#[test]
fn sampling_stops_at_the_deadline() {
    let many = ["sample", "--estimate", "-N", "1000000000"];
    check_program(
        "sample",
        &many,
        "sample_billion",
        "0.5::a.\n0.5::b.\nq :- a, b.\nevidence(q).\nquery(a).\n",
        &Expect::Error("GroundingLimit"),
    );
}
