//! REPL transcript tests: every `tests/repl/<case>.in` is piped into `tablog repl` (run from
//! the repository root, so paths in it are relative to it) and its stdout compared exactly with
//! the sibling `<case>.out`. The replies are plain (stdin is not a terminal: no prompt, no
//! colour); error replies, which the piped REPL writes to stderr, are merged in order. Bless with `UPDATE_REPL=1 cargo test --test repl` (a missing `.out` is created)
//! and review with `git diff tests/repl`. A case whose `tablog repl` exits unsuccessfully (a
//! panic, say) fails and is never written. Under `CI=true` nothing is written: a missing
//! `.out` fails, and `UPDATE_REPL` is refused.

mod common;

use common::slow_to_compile;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn run_case(input: &Path) -> String {
    // The repository root, two levels above this crate.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Replies that report errors go to stderr: both streams into one pipe, in order (each
    // reply is flushed as written).
    let mut child = Command::new("sh")
        .args(["-c", "exec \"$0\" repl 2>&1", env!("CARGO_BIN_EXE_tablog")])
        .current_dir(root)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start tablog repl");
    let text = std::fs::read(input).expect("read .in");
    child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(&text)
        .expect("write stdin");
    let out = child.wait_with_output().expect("tablog repl finishes");
    // Exit status 1 says some input failed; anything else (a panic's 101) is a failure.
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}: exit {:?}\n{}",
        input.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Equal, except that numbers at the end of `SCORE: x` lines (DTProbLog/MAP) and of JSON
/// `"key": x` lines (`:set format json`) compare within 1e-9: their last digits depend on the
/// summation order.
fn same(expected: &str, got: &str) -> bool {
    let (e, g): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), got.lines().collect());
    e.len() == g.len()
        && e.iter()
            .zip(&g)
            .all(|(a, b)| a == b || same_number_line(a, b))
}

/// `a` and `b` are the same text up to a number within 1e-9 after `SCORE: ` or `": `.
fn same_number_line(a: &str, b: &str) -> bool {
    let split = |line: &str| -> Option<(String, f64)> {
        let at = line
            .rfind("SCORE: ")
            .map(|i| i + 7)
            .or_else(|| line.rfind("\": ").map(|i| i + 3))?;
        let value = line[at..].trim_end_matches(',').parse::<f64>().ok()?;
        Some((
            format!(
                "{}{}",
                &line[..at],
                if line.ends_with(',') { "," } else { "" }
            ),
            value,
        ))
    };
    match (split(a), split(b)) {
        (Some((ta, x)), Some((tb, y))) => ta == tb && (x - y).abs() < 1e-9,
        _ => false,
    }
}

#[test]
fn transcripts() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/repl");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/repl")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "in"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty());
    let bless = std::env::var_os("UPDATE_REPL").is_some();
    // Under CI the transcripts are only read: a missing `.out` is a failure, not a blessing.
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    assert!(
        !(ci && bless),
        "UPDATE_REPL is refused under CI=true: bless locally and commit the files"
    );
    let mut failed = Vec::new();
    for case in &cases {
        let got = run_case(case);
        let expected_path = case.with_extension("out");
        match std::fs::read_to_string(&expected_path).ok() {
            Some(expected) if same(&expected, &got) => {}
            None if ci => {
                eprintln!(
                    "--- {} is missing (under CI=true a missing .out fails; bless locally \
                     and commit it)\n--- got\n{got}",
                    expected_path.display()
                );
                failed.push(case.display().to_string());
            }
            missing if bless || missing.is_none() => {
                std::fs::write(&expected_path, &got).expect("write .out")
            }
            Some(expected) => {
                eprintln!(
                    "--- {} expected\n{expected}--- got\n{got}",
                    expected_path.display()
                );
                failed.push(case.display().to_string());
            }
            None => unreachable!("handled above"),
        }
    }
    assert!(
        failed.is_empty(),
        "transcripts differ or lack their .out (bless with UPDATE_REPL=1, not under CI): {failed:?}"
    );
}

/// A clause typed after `:load` is parsed and lowered alone: the loaded clauses stay the same
/// shared objects (not re-lowered copies), and a query adds nothing to the committed program.
#[test]
fn typed_clause_reuses_the_loaded_program() {
    let mut repl = tablog::repl::Repl::new();
    let alarm = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/alarm.pl");
    assert_eq!(
        repl.load_files(std::slice::from_ref(&alarm)),
        format!("loaded {}\n", alarm.display())
    );
    let before = repl.session.program.clauses.clone();
    let sources = repl.session.sources.len();
    assert_eq!(
        repl.handle("0.5::extra(1).\n"),
        "% added extra/1 (1 clause)\n"
    );
    assert!(repl.handle("?- extra(X).\n").starts_with("extra(1): 0.5"));
    let after = &repl.session.program.clauses;
    assert_eq!(
        after.len(),
        before.len() + 1,
        "one clause added, nothing re-lowered"
    );
    assert!(before
        .iter()
        .zip(after.iter())
        .all(|(b, a)| std::sync::Arc::ptr_eq(b, a)));
    assert_eq!(
        repl.session.sources.len(),
        sources + 1,
        "only the typed source is new"
    );
}

/// The query cache (`src/repl/cache.rs`) answers exactly as a fresh run: the same inputs,
/// a sequence of edits among them, give the same replies with the cache on and off, and
/// the cached run did reuse and did forget entries.
#[test]
fn cached_answers_equal_fresh_ones() {
    let inputs = [
        "0.3::a. 0.6::b. c :- a. c :- b. d :- c, e. 0.5::e. f(1). f(2). 0.2::g(X) :- f(X).",
        "?- c.",
        "?- d.",
        "?- g(X).",
        "?- c.",
        "0.5::h.",
        "?- c.",
        "?- d.",
        "e :- h.",
        "?- d.",
        "?- c.",
        ":evidence e",
        "?- c.",
        "?- d.",
        // More evidence on atoms the kept circuits compiled: conjoined, not grounded again.
        ":evidence a false",
        "?- d.",
        "?- c.",
        ":evidence c",
        "?- d.",
        // Evidence on a cyclic atom, on an atom outside the goal, and evidence that becomes
        // inconsistent: the fresh path, with the same replies.
        "cy1 :- cy2. cy2 :- cy1. cy1 :- b. 0.5::cz. cy2 :- cz. q9 :- cy1. 0.5::p1. p2 :- p1. p3 :- \\+ p1. pq :- p2. pq :- p3.",
        "?- q9.",
        ":evidence cy2",
        "?- q9.",
        "?- pq.",
        ":evidence p2",
        "?- pq.",
        ":evidence p3",
        "?- pq.",
        ":unevidence",
        "?- c.",
        "f(3).",
        "?- g(X).",
        "?- \\+ c.",
        "0.1::b.",
        "?- c.",
        "?- d.",
        "?- \\+ c.",
        "k(p). p2 :- k(X), atom_concat(X, x, Y), call(Y). px :- a.",
        "?- p2.",
        "px :- b.",
        "?- p2.",
        "0.4::m(1). n :- m(1). :- dynamic zz/1.",
        "?- n.",
        "?- zz(X).",
        "zz(1).",
        "?- zz(X).",
        "s2(w1). w1 :- fail. r2 :- s2(X), call(X).",
        "?- r2.",
        "0.5::w9.",
        "?- r2.",
        "0.5::w1.",
        "?- r2.",
        "?::dd. 0.4::rr. win :- dd, rr. utility(win, 10). utility(dd, -3).",
        ":dt",
        "0.5::other.",
        ":dt",
        "rr :- other.",
        ":dt",
        ":evidence other false",
        ":dt",
        ":unevidence",
        ":dt",
        "query(c). query(rr).",
        ":map",
        "0.5::unrelated.",
        ":map",
        "0.2::a.",
        ":map",
        ":set search local",
        ":dt",
        ":set search exact",
        ":set format json",
        ":dt",
        "?- c.",
        ":set format text",
        ":set timeout 5",
        "?- c.",
        ":set logspace on",
        "?- c.",
        "?- c.",
        // Evidence typed with blanks between the arguments.
        "0.5::t1(1, 2). 0.5::t0. t2(X) :- t1(X, 2). t2(X) :- t0, X = 1.",
        "?- t2(1).",
        ":evidence t1( 1 , 2 ) false",
        "?- t2(1).",
        // Evidence typed with quotes and operators: read as terms, so matched as well.
        "0.5::'Q x'. 0.5::qy(1 - 2). qq :- 'Q x'. qq :- qy(1 - 2).",
        "?- qq.",
        ":evidence 'Q x' false",
        "?- qq.",
        ":evidence qy(1-2)",
        "?- qq.",
        // A non-ground goal: evidence may rule answers out, so it is grounded again.
        "u1(a). u1(b). 0.5::u2(X) :- u1(X). u3(X) :- u2(X).",
        "?- u3(X).",
        ":evidence u2(a) false",
        "?- u3(X).",
        ":clear",
        "?- c.",
    ];
    let mut cached = tablog::repl::Repl::new();
    let mut fresh = tablog::repl::Repl::new();
    fresh.cache.enabled = false;
    for input in inputs {
        let (a, b) = (cached.handle(input), fresh.handle(input));
        assert_eq!(a, b, "after {input:?}");
    }
    assert!(cached.cache.hits >= 5, "hits: {}", cached.cache.hits);
    assert!(
        cached.cache.extended >= 6,
        "extended: {}",
        cached.cache.extended
    );
    assert!(
        cached.cache.invalidated >= 4,
        "invalidated: {}",
        cached.cache.invalidated
    );
    assert_eq!(fresh.cache.hits, 0);
}

/// Ctrl-C (the interrupt flag) stops a query while it compiles, not only while it grounds,
/// and the REPL answers the next query.
#[test]
fn interrupt_stops_compilation() {
    let mut repl = tablog::repl::Repl::new();
    let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    repl.interrupt = Some(flag.clone());
    assert!(repl
        .handle(&slow_to_compile())
        .starts_with("% added edge/2"));
    let raiser = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(1500));
        flag.store(true, std::sync::atomic::Ordering::SeqCst);
    });
    let started = std::time::Instant::now();
    let reply = repl.handle("?- path(0,1).\n");
    raiser.join().unwrap();
    assert!(
        reply.contains("compile stage was interrupted"),
        "reply: {reply}"
    );
    assert!(
        started.elapsed() < std::time::Duration::from_secs(60),
        "the interrupt took {:?} to stop the compilation",
        started.elapsed()
    );
    assert!(repl.handle("?- edge(0,X).\n").contains(": 0.5"));
}

/// `:set timeout` bounds compilation as well as grounding, counted from the query's start.
#[test]
fn repl_timeout_bounds_compilation() {
    let mut repl = tablog::repl::Repl::new();
    assert!(repl
        .handle(&slow_to_compile())
        .starts_with("% added edge/2"));
    repl.handle(":set timeout 1\n");
    let started = std::time::Instant::now();
    let reply = repl.handle("?- path(0,1).\n");
    assert!(
        reply.contains("compile stage ran out of time"),
        "reply: {reply}"
    );
    assert!(
        started.elapsed() < std::time::Duration::from_secs(60),
        "a 1 s budget took {:?}",
        started.elapsed()
    );
}
