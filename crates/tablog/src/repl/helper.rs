//! The rustyline [`Helper`] of the interactive REPL: the line being edited → completions,
//! highlighting and whether the input is complete.
//!
//! Completion: `:commands` at the start of a line, file paths after `:load`, `:scene` and
//! `:render`, predicate names (from the committed program) elsewhere. Highlighting: the
//! bracket matching the one at the cursor (rustyline's own highlighter), and variables and
//! quoted atoms in colour. Validation: an input is complete at its final `.` (see
//! [`super::is_complete`]), so queries and clauses can span lines.

use super::commands::COMMANDS;
use rustyline::completion::{Completer, FilenameCompleter, Pair};
use rustyline::highlight::{CmdKind, Highlighter, MatchingBracketHighlighter};
use rustyline::hint::Hinter;
use rustyline::validate::{ValidationContext, ValidationResult, Validator};
use rustyline::{Context, Helper};
use std::borrow::Cow;

pub struct ReplHelper {
    /// Predicate names of the committed program, refreshed after each input.
    pub predicates: Vec<String>,
    files: FilenameCompleter,
    brackets: MatchingBracketHighlighter,
}

impl ReplHelper {
    pub fn new() -> ReplHelper {
        ReplHelper {
            predicates: Vec::new(),
            files: FilenameCompleter::new(),
            brackets: MatchingBracketHighlighter::new(),
        }
    }
}

impl Default for ReplHelper {
    fn default() -> Self {
        Self::new()
    }
}

/// The start of the identifier that ends at `pos`.
fn word_start(line: &str, pos: usize) -> usize {
    line[..pos]
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_')
        .last()
        .map_or(pos, |(i, _)| i)
}

/// Completions of `line` at `pos`: (start of the replaced text, candidates).
pub fn complete_words(line: &str, pos: usize, predicates: &[String]) -> (usize, Vec<String>) {
    let pos = pos.min(line.len());
    if !line.is_char_boundary(pos) {
        return (pos, Vec::new());
    }
    let head = &line[..pos];
    if head.starts_with(':') && !head.contains(char::is_whitespace) {
        let found = COMMANDS
            .iter()
            .map(|c| c.0)
            .filter(|c| c.starts_with(head))
            .map(|c| format!("{c} "))
            .collect();
        return (0, found);
    }
    let start = word_start(line, pos);
    let prefix = &line[start..pos];
    if prefix.is_empty()
        || prefix.starts_with(|c: char| c.is_uppercase() || c == '_' || c.is_ascii_digit())
    {
        return (pos, Vec::new());
    }
    let found = predicates
        .iter()
        .filter(|p| p.starts_with(prefix))
        .cloned()
        .collect();
    (start, found)
}

impl Completer for ReplHelper {
    type Candidate = Pair;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let takes_path = [":load ", ":scene ", ":render ", ":l "]
            .iter()
            .any(|c| line.starts_with(c));
        if takes_path {
            return self.files.complete(line, pos, ctx);
        }
        let (start, words) = complete_words(line, pos, &self.predicates);
        Ok((
            start,
            words
                .into_iter()
                .map(|w| Pair {
                    display: w.clone(),
                    replacement: w,
                })
                .collect(),
        ))
    }
}

impl Hinter for ReplHelper {
    type Hint = String;
}

/// Variables in green, quoted atoms and strings in yellow, `%` comments dimmed.
fn colour_line(line: &str) -> String {
    let mut out = String::with_capacity(line.len() + 16);
    let mut chars = line.char_indices().peekable();
    let mut prev_ident = false;
    while let Some((i, c)) = chars.next() {
        if c == '\'' || c == '"' {
            let end = line[i + 1..].find(c).map_or(line.len(), |j| i + 2 + j);
            out.push_str("\x1b[33m");
            out.push_str(&line[i..end]);
            out.push_str("\x1b[0m");
            while chars.peek().is_some_and(|(j, _)| *j < end) {
                chars.next();
            }
            prev_ident = false;
        } else if c == '%' {
            out.push_str("\x1b[2m");
            out.push_str(&line[i..]);
            out.push_str("\x1b[0m");
            break;
        } else if !prev_ident && (c.is_uppercase() || c == '_') {
            let end = line[i..]
                .find(|ch: char| !(ch.is_alphanumeric() || ch == '_'))
                .map_or(line.len(), |j| i + j);
            out.push_str("\x1b[32m");
            out.push_str(&line[i..end]);
            out.push_str("\x1b[0m");
            while chars.peek().is_some_and(|(j, _)| *j < end) {
                chars.next();
            }
            prev_ident = true;
        } else {
            out.push(c);
            prev_ident = c.is_alphanumeric() || c == '_';
        }
    }
    out
}

impl Highlighter for ReplHelper {
    fn highlight<'l>(&self, line: &'l str, pos: usize) -> Cow<'l, str> {
        let bracketed = self.brackets.highlight(line, pos);
        if let Cow::Owned(s) = bracketed {
            return Cow::Owned(s); // a matching bracket is shown; keep it readable
        }
        if line.starts_with(':') {
            return Cow::Borrowed(line);
        }
        Cow::Owned(colour_line(line))
    }

    fn highlight_char(&self, line: &str, pos: usize, kind: CmdKind) -> bool {
        // The bracket highlighter remembers the bracket at the cursor here (none on the final,
        // forced refresh); redraw on every key, so colours follow the text.
        self.brackets.highlight_char(line, pos, kind);
        true
    }
}

/// Every line is accepted as typed: an unfinished clause continues on the next line under
/// the continuation prompt (`terminal.rs`), not inside one multi-line buffer.
impl Validator for ReplHelper {
    fn validate(&self, _: &mut ValidationContext<'_>) -> rustyline::Result<ValidationResult> {
        Ok(ValidationResult::Valid(None))
    }
}

impl Helper for ReplHelper {}

#[cfg(test)]
mod tests {
    use super::{colour_line, complete_words};

    #[test]
    fn completes_commands_and_predicates() {
        let preds = vec!["dispMag".to_string(), "handMotion".to_string()];
        assert_eq!(
            complete_words(":lo", 3, &preds),
            (0, vec![":load ".to_string()])
        );
        assert_eq!(
            complete_words("?- disp", 7, &preds),
            (3, vec!["dispMag".to_string()])
        );
        assert_eq!(complete_words("?- X", 4, &preds).1, Vec::<String>::new());
    }

    #[test]
    fn colours_variables_and_quotes() {
        let s = colour_line("p(X, 'a b') % c");
        assert!(s.contains("\x1b[32mX\x1b[0m"));
        assert!(s.contains("\x1b[33m'a b'\x1b[0m"));
        assert!(s.contains("\x1b[2m% c\x1b[0m"));
    }
}
