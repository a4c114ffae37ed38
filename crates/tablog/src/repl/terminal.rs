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
use std::sync::Arc;

/// The prompt: inputs starting with `?-` are queries, others are clauses or `:commands`.
pub const PROMPT: &str = "tablog> ";

/// The prompt of a line that continues an unfinished clause (SWI-Prolog's).
pub const CONTINUATION: &str = "|    ";

/// Raised by the SIGINT handler while a query runs.
static INTERRUPT: std::sync::LazyLock<Arc<AtomicBool>> =
    std::sync::LazyLock::new(|| Arc::new(AtomicBool::new(false)));

/// `tablog repl [FILE...]`: interactive on a terminal, scripted otherwise.
pub fn run(files: &[PathBuf]) -> ExitCode {
    if std::io::stdin().is_terminal() {
        interactive(files)
    } else {
        let stdin = std::io::stdin();
        let stdout = std::io::stdout();
        let stderr = std::io::stderr();
        let outcome = scripted(files, stdin.lock(), &mut stdout.lock(), &mut stderr.lock());
        match outcome {
            Scripted::AllGood => ExitCode::SUCCESS,
            Scripted::SomeFailed => ExitCode::from(1),
            Scripted::WriteFailed(e) => {
                eprintln!("IOError: cannot write the replies to standard output: {e}");
                ExitCode::from(1)
            }
        }
    }
}

/// How a scripted session went: the exit status of a piped `tablog repl`.
#[derive(Debug, PartialEq)]
pub enum Scripted {
    AllGood,
    /// Some input gave an error (or was not UTF-8 text).
    SomeFailed,
    /// The replies could not be written; reading stopped there.
    WriteFailed(String),
}

/// Reads inputs from `input` (line by line, joined until complete) and writes the replies:
/// answers to `out`, replies that report an error to `err`. A line that is not UTF-8 text is
/// reported and skipped.
pub fn scripted(
    files: &[PathBuf],
    mut input: impl BufRead,
    out: &mut impl Write,
    err: &mut impl Write,
) -> Scripted {
    let mut repl = Repl::new();
    let mut emit = |to_err: bool, text: &str| -> std::io::Result<()> {
        let stream: &mut dyn Write = if to_err { err } else { out };
        stream.write_all(text.as_bytes())?;
        stream.flush()
    };
    let mut any_failed = false;
    let loaded = repl.load_files(files);
    if let Err(e) = emit(repl.failed.get(), &loaded) {
        return Scripted::WriteFailed(e.to_string());
    }
    any_failed |= repl.failed.replace(false);
    let mut pending = String::new();
    let mut line_number = 0;
    let mut bytes = Vec::new();
    loop {
        bytes.clear();
        match input.read_until(b'\n', &mut bytes) {
            Ok(0) => break,
            Ok(_) => {}
            Err(e) => {
                let _ = emit(true, &format!("IOError: cannot read the input: {e}\n"));
                return Scripted::SomeFailed;
            }
        }
        line_number += 1;
        let line = match std::str::from_utf8(&bytes) {
            Ok(line) => line.trim_end_matches(['\n', '\r']),
            Err(e) => {
                let message = format!(
                    "ParseError: input line {line_number} is not UTF-8 text (invalid byte at column {}); the line is skipped\n",
                    e.valid_up_to() + 1
                );
                if let Err(e) = emit(true, &message) {
                    return Scripted::WriteFailed(e.to_string());
                }
                any_failed = true;
                continue;
            }
        };
        pending.push_str(line);
        pending.push('\n');
        if !is_complete(&pending) {
            continue;
        }
        let reply = repl.handle(&pending);
        pending.clear();
        if let Err(e) = emit(repl.failed.get(), &reply) {
            return Scripted::WriteFailed(e.to_string());
        }
        any_failed |= repl.failed.replace(false);
        if repl.quit {
            break;
        }
    }
    if !pending.trim().is_empty() && !repl.quit {
        let reply = repl.handle(&pending);
        if let Err(e) = emit(repl.failed.get(), &reply) {
            return Scripted::WriteFailed(e.to_string());
        }
        any_failed |= repl.failed.replace(false);
    }
    if any_failed {
        Scripted::SomeFailed
    } else {
        Scripted::AllGood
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
        repl.interrupt = Some(INTERRUPT.clone());
    }
    // Tab lists the candidates at once when they are several (as bash's show-all-if-ambiguous).
    let config = Config::builder()
        .auto_add_history(false)
        .completion_type(rustyline::CompletionType::List)
        .completion_show_all_if_ambiguous(true)
        .build();
    let mut editor: Editor<ReplHelper, DefaultHistory> = match Editor::with_config(config) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("cannot start the line editor: {e}");
            return ExitCode::from(1);
        }
    };
    let history = history_path();
    if let Some(h) = &history {
        if let Some(dir) = h.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = editor.load_history(h);
    }
    print!("{}", repl.load_files(files));
    println!("tablog repl: ?- GOAL. asks, CLAUSE. adds, :help lists the commands, Ctrl-D leaves.");
    let mut helper = ReplHelper::new();
    helper.predicates = repl.predicate_names();
    editor.set_helper(Some(helper));
    // An input that does not end its clause yet (no final `.`) goes on on the next line,
    // under the continuation prompt, as in SWI-Prolog.
    let mut pending = String::new();
    loop {
        let prompt = if pending.is_empty() {
            PROMPT
        } else {
            CONTINUATION
        };
        match editor.readline(prompt) {
            Ok(line) => {
                pending.push_str(&line);
                if !is_complete(&pending) {
                    pending.push('\n');
                    continue;
                }
                let input = std::mem::take(&mut pending);
                let _ = editor.add_history_entry(input.as_str());
                // Each entry reaches the file as it is entered (appended under a file lock, so
                // two sessions keep both their entries and a killed terminal loses nothing).
                if let Some(h) = &history {
                    let _ = editor.append_history(h);
                }
                let reply = repl.handle(&input);
                print!("{reply}");
                let _ = std::io::stdout().flush();
                if let Some(h) = editor.helper_mut() {
                    h.predicates = repl.predicate_names();
                }
                if repl.quit {
                    break;
                }
            }
            Err(ReadlineError::Interrupted) if !pending.is_empty() => {
                pending.clear();
                println!("(Ctrl-C: the unfinished input is dropped)");
            }
            Err(ReadlineError::Interrupted) => println!("(Ctrl-C: input dropped; Ctrl-D leaves)"),
            Err(ReadlineError::Eof) if !pending.trim().is_empty() => {
                // Ctrl-D inside an unfinished clause runs what was typed (its error says what
                // is missing), then leaves.
                print!("{}", repl.handle(&pending));
                break;
            }
            Err(ReadlineError::Eof) => break,
            Err(e) => {
                eprintln!("input error: {e}");
                break;
            }
        }
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::{scripted, Scripted};

    #[test]
    fn scripted_survives_garbage() {
        let input = "?- ).\n:nope\n((((\n\u{0}\u{7f}'x\n?- a(.\n:dump circuit\n:evidence\n:load /nonexistent\n";
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let outcome = scripted(&[], input.as_bytes(), &mut out, &mut err);
        assert_eq!(outcome, Scripted::SomeFailed);
        assert!(!err.is_empty());
    }
}
