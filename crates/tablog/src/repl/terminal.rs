//! The REPL's IO edge: stdin → inputs for [`Repl::handle`] → stdout.
//!
//! On a terminal: rustyline with [`ReplHelper`], the prompt `tablog> `, history in
//! `$XDG_DATA_HOME/tablog/history` (or `~/.local/share/tablog/history`); Ctrl-C at the prompt
//! drops the line, Ctrl-C while a query runs sets the interrupt flag that grounding checks
//! (the query stops with an error, the REPL stays), Ctrl-D exits. Otherwise (piped stdin):
//! lines are gathered into complete inputs and only the replies are printed, without colour
//! or prompt, which is how the transcript tests drive it.

use super::helper::ReplHelper;
use super::{is_complete, Repl};
use rustyline::error::ReadlineError;
use rustyline::history::DefaultHistory;
use rustyline::{Config, Editor};
use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// The prompt: inputs starting with `?-` are queries, others are clauses or `:commands`.
pub const PROMPT: &str = "tablog> ";

/// Raised by the SIGINT handler while a query runs.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// `tablog repl [FILE...]`: interactive on a terminal, scripted otherwise.
pub fn run(files: &[PathBuf]) -> ExitCode {
    if std::io::stdin().is_terminal() {
        interactive(files)
    } else {
        let stdin = std::io::stdin();
        let stdout = std::io::stdout();
        scripted(files, stdin.lock(), &mut stdout.lock());
        ExitCode::SUCCESS
    }
}

/// Reads inputs from `input` (line by line, joined until complete) and writes the replies.
pub fn scripted(files: &[PathBuf], input: impl BufRead, out: &mut impl Write) {
    let mut repl = Repl::new();
    let _ = out.write_all(repl.load_files(files).as_bytes());
    let mut pending = String::new();
    for line in input.lines() {
        let Ok(line) = line else { break };
        pending.push_str(&line);
        pending.push('\n');
        if !is_complete(&pending) {
            continue;
        }
        let reply = repl.handle(&pending);
        pending.clear();
        let _ = out.write_all(reply.as_bytes());
        let _ = out.flush();
        if repl.quit {
            return;
        }
    }
    if !pending.trim().is_empty() {
        let _ = out.write_all(repl.handle(&pending).as_bytes());
    }
}

fn history_path() -> Option<PathBuf> {
    let data = match std::env::var_os("XDG_DATA_HOME").filter(|v| !v.is_empty()) {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(std::env::var_os("HOME")?).join(".local/share"),
    };
    Some(data.join("tablog").join("history"))
}

fn interactive(files: &[PathBuf]) -> ExitCode {
    // Ctrl-C during evaluation (rustyline handles it itself at the prompt, in raw mode).
    let handler = ctrlc::set_handler(|| INTERRUPT.store(true, Ordering::SeqCst));
    let mut repl = Repl::new();
    repl.colour = std::io::stdout().is_terminal();
    if handler.is_ok() {
        repl.interrupt = Some(&INTERRUPT);
    }
    let config = Config::builder().auto_add_history(false).build();
    let mut editor: Editor<ReplHelper, DefaultHistory> = match Editor::with_config(config) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("cannot start the line editor: {e}");
            return ExitCode::from(1);
        }
    };
    let history = history_path();
    if let Some(h) = &history {
        let _ = editor.load_history(h);
    }
    print!("{}", repl.load_files(files));
    println!("tablog repl: ?- GOAL. asks, CLAUSE. adds, :help lists the commands, Ctrl-D leaves.");
    let mut helper = ReplHelper::new();
    helper.predicates = repl.predicate_names();
    editor.set_helper(Some(helper));
    loop {
        match editor.readline(PROMPT) {
            Ok(line) => {
                let _ = editor.add_history_entry(line.as_str());
                let reply = repl.handle(&line);
                print!("{reply}");
                let _ = std::io::stdout().flush();
                if let Some(h) = editor.helper_mut() {
                    h.predicates = repl.predicate_names();
                }
                if repl.quit {
                    break;
                }
            }
            Err(ReadlineError::Interrupted) => println!("(Ctrl-C: input dropped; Ctrl-D leaves)"),
            Err(ReadlineError::Eof) => break,
            Err(e) => {
                eprintln!("input error: {e}");
                break;
            }
        }
    }
    if let Some(h) = &history {
        if let Some(dir) = h.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = editor.save_history(h);
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::scripted;

    #[test]
    fn scripted_survives_garbage() {
        let input = "?- ).\n:nope\n((((\n\u{0}\u{7f}'x\n?- a(.\n:dump circuit\n:evidence\n:load /nonexistent\n";
        let mut out = Vec::new();
        scripted(&[], input.as_bytes(), &mut out);
        assert!(!out.is_empty());
    }
}
