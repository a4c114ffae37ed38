//! The real interactive REPL, driven through a pseudo-terminal (rexpect): the prompt, an
//! answer, Tab completion of a predicate name, Ctrl-C while typing, while a query grounds
//! and while it compiles (all return to the prompt), and Ctrl-D (leaves with exit status 0).
//!
//! Every wait has a generous timeout so a loaded machine does not make the test flaky; the
//! history goes to a fresh temporary `XDG_DATA_HOME`, never the user's.
//!
//! Run with `cargo test --test pty`.

#![cfg(unix)]

mod common;

use rexpect::process::WaitStatus;
use rexpect::session::{spawn_command, PtySession};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

const PROMPT: &str = "tablog> ";
/// Time for any one expected output to appear (a debug build on a busy machine).
const TIMEOUT_MS: u64 = 30_000;

fn start(data_home: &Path) -> PtySession {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tablog"));
    cmd.current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .args(["repl", "examples/alarm.pl"])
        .env("TERM", "xterm")
        .env("XDG_DATA_HOME", data_home)
        .env_remove("NO_COLOR");
    spawn_command(cmd, Some(TIMEOUT_MS)).expect("spawn tablog repl in a pty")
}

/// Waits for `needle`, with the output so far in the panic message.
fn expect(p: &mut PtySession, needle: &str) {
    if let Err(e) = p.exp_string(needle) {
        panic!("expected {needle:?} from the REPL: {e}");
    }
}

/// Reads output for up to `limit` and tells whether `needle` appeared (consumed up to it).
fn wait_for(p: &mut PtySession, needle: &str, limit: Duration) -> bool {
    let start = std::time::Instant::now();
    let mut seen = String::new();
    while start.elapsed() < limit {
        match p.try_read() {
            Some(c) => {
                seen.push(c);
                if seen.ends_with(needle) {
                    return true;
                }
            }
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    }
    false
}

fn send(p: &mut PtySession, text: &str) {
    p.send(text).expect("write to the pty");
    p.flush().expect("flush the pty");
}

#[test]
fn interactive_repl_prompt_completion_ctrl_c_ctrl_d() {
    let data_home = std::env::temp_dir().join(format!("tablog-pty-{}", std::process::id()));
    let mut p = start(&data_home);
    expect(&mut p, "loaded examples/alarm.pl");
    expect(&mut p, PROMPT);

    // A query answers, then the prompt comes back.
    send(&mut p, "?- earthquake.\r");
    expect(&mut p, "earthquake: 0.");
    expect(&mut p, PROMPT);

    // Tab completes `burg` to the only predicate starting so; the answer proves it.
    send(&mut p, "?- burg");
    send(&mut p, "\t");
    expect(&mut p, "burglary");
    send(&mut p, ".\r");
    expect(&mut p, "burglary: 0.");
    expect(&mut p, PROMPT);

    // Library predicates complete before their library is loaded (memberchk/2, lists).
    send(&mut p, "?- memberc");
    send(&mut p, "\t");
    expect(&mut p, "memberchk");
    p.send_control('c').expect("send Ctrl-C");
    expect(&mut p, "input dropped");
    expect(&mut p, PROMPT);

    // Ctrl-C while typing drops the line and stays in the REPL.
    send(&mut p, "?- alar");
    p.send_control('c').expect("send Ctrl-C");
    expect(&mut p, "input dropped");
    expect(&mut p, PROMPT);

    // Ctrl-C while a query runs: a goal that enumerates 10^9 numbers is interrupted.
    send(&mut p, "slow :- between(1, 1000000000, X), X < 0.\r");
    expect(&mut p, PROMPT);
    send(&mut p, "?- slow.\r");
    // Ctrl-C is SIGINT only once the REPL has read the line and left raw mode; on a loaded
    // machine that may take a while, so send it again until the query reports the interrupt
    // (an early one is read as Ctrl-C at the next prompt, which is harmless).
    let mut interrupted = false;
    for _ in 0..20 {
        std::thread::sleep(Duration::from_millis(500));
        p.send_control('c').expect("send Ctrl-C");
        if wait_for(&mut p, "interrupted", Duration::from_secs(3)) {
            interrupted = true;
            break;
        }
    }
    assert!(
        interrupted,
        "the running query never reported the interrupt"
    );
    expect(&mut p, PROMPT);

    // A clause typed over two lines: the second gets SWI-Prolog's continuation prompt, and
    // the clause is added once its `.` comes.
    send(&mut p, "twice :-\r");
    expect(&mut p, "|    ");
    send(&mut p, "alarm, alarm.\r");
    expect(&mut p, "added twice/0");
    expect(&mut p, PROMPT);

    // Still alive after both: another query answers.
    send(&mut p, "?- alarm.\r");
    expect(&mut p, "alarm: 0.");
    expect(&mut p, PROMPT);

    // Ctrl-D at an empty prompt leaves with status 0.
    p.send_control('d').expect("send Ctrl-D");
    p.exp_eof().expect("the REPL ends after Ctrl-D");
    let status = p.process().wait().expect("wait for tablog");
    assert!(
        matches!(status, WaitStatus::Exited(_, 0)),
        "exit status {status:?}"
    );
    let _ = std::fs::remove_dir_all(&data_home);
}

/// The history is on disk as soon as an entry is entered: a REPL killed without a chance to
/// clean up (a closed terminal, SIGKILL) loses nothing, and a second session appends to the
/// first's entries instead of overwriting them.
#[test]
fn history_survives_a_killed_session() {
    let data_home = std::env::temp_dir().join(format!("tablog-pty-history-{}", std::process::id()));
    let history = data_home.join("tablog/history");
    for (n, query) in ["?- earthquake.", "?- burglary."].iter().enumerate() {
        let mut p = start(&data_home);
        expect(&mut p, PROMPT);
        send(&mut p, &format!("{query}\r"));
        expect(&mut p, ": 0.");
        expect(&mut p, PROMPT);
        p.process_mut()
            .kill(rexpect::process::Signal::SIGKILL)
            .expect("kill the REPL");
        let text = std::fs::read_to_string(&history).unwrap_or_default();
        for earlier in &["?- earthquake.", "?- burglary."][..=n] {
            assert!(
                text.contains(earlier),
                "history after session {n}: {text:?}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&data_home);
}

/// Ctrl-C while a query *compiles* (the grounding is long done) stops it promptly and the
/// REPL answers the next query. The program is a random graph whose `path(0,1)` grounds in
/// milliseconds and compiles for minutes (the one of `tests/repl.rs`).
#[test]
fn ctrl_c_stops_a_compiling_query() {
    let data_home = std::env::temp_dir().join(format!("tablog-pty-compile-{}", std::process::id()));
    std::fs::create_dir_all(&data_home).expect("temporary dir");
    let graph = data_home.join("graph.pl");
    let text = common::slow_to_compile();
    std::fs::write(&graph, text).expect("write the graph");
    let mut p = start(&data_home);
    expect(&mut p, PROMPT);
    send(&mut p, &format!(":load {}\r", graph.display()));
    expect(&mut p, "loaded");
    expect(&mut p, PROMPT);
    send(&mut p, "?- path(0,1).\r");
    // Grounding takes milliseconds; after two seconds the query is compiling.
    std::thread::sleep(Duration::from_secs(2));
    let mut stopped = None;
    for _ in 0..10 {
        p.send_control('c').expect("send Ctrl-C");
        let sent = std::time::Instant::now();
        if wait_for(
            &mut p,
            "compile stage was interrupted",
            Duration::from_secs(3),
        ) {
            stopped = Some(sent.elapsed());
            break;
        }
    }
    let stopped = stopped.expect("the compiling query never reported the interrupt");
    assert!(
        stopped < Duration::from_secs(3),
        "took {stopped:?} after Ctrl-C"
    );
    expect(&mut p, PROMPT);
    send(&mut p, "?- edge(0,X).\r");
    expect(&mut p, ": 0.5");
    expect(&mut p, PROMPT);
    p.send_control('d').expect("send Ctrl-D");
    p.exp_eof().expect("the REPL ends after Ctrl-D");
    let _ = std::fs::remove_dir_all(&data_home);
}

/// At a terminal, long runs draw a progress bar on stderr (cleared at the end; never when
/// piped, which the transcript tests show): sampling counts its accepted samples, learning
/// names its iteration and log-likelihood, exploration counts its trials.
#[test]
fn long_runs_draw_progress_bars_at_a_terminal() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let csv = std::env::temp_dir().join(format!("tablog-pty-explore-{}.csv", std::process::id()));
    let csv = csv.to_str().expect("utf-8 path").to_string();
    let runs: [(&[&str], &str); 3] = [
        (
            &["sample", "examples/alarm.pl", "-N", "50000", "--estimate"],
            "sampling [",
        ),
        (&["explore", "--pairs", "400", "-o", &csv], "exploring ["),
        (
            &["lfi", "examples/affordance_model.pl", &csv, "-n", "30"],
            "learning",
        ),
    ];
    for (args, bar) in runs {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_tablog"));
        cmd.current_dir(&root).args(args).env("TERM", "xterm");
        let mut p = spawn_command(cmd, Some(TIMEOUT_MS)).expect("spawn tablog in a pty");
        expect(&mut p, bar);
        p.exp_eof().expect("the run ends");
    }
    let _ = std::fs::remove_file(&csv);
}
