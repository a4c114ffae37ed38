//! Progress bars of the long runs (indicatif, on stderr): `lfi` (iterations and
//! log-likelihood), `explore` (trials), `experiment` (its stage) and `sample` (accepted
//! samples). Drawn only when stderr is a terminal and `-v` is off (its lines say the same),
//! and cleared when the run ends, so piped output never holds them.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// A bar of `len` steps named `what`, or `None` where none is drawn.
pub fn bar(len: u64, what: &str, verbose: bool) -> Option<ProgressBar> {
    if verbose || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::new(len);
    let style =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({elapsed}, ~{eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(what.to_string());
    Some(bar)
}

/// A spinner with a message that the run updates (for runs of unknown length), or `None`.
pub fn spinner(what: &str, verbose: bool) -> Option<ProgressBar> {
    if verbose || !std::io::stderr().is_terminal() {
        return None;
    }
    let spinner = ProgressBar::new_spinner();
    spinner.set_style(
        ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    spinner.set_message(what.to_string());
    spinner.enable_steady_tick(Duration::from_millis(120));
    Some(spinner)
}

/// Clears a bar or spinner once its run is over.
pub fn done(bar: Option<ProgressBar>) {
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
}

/// A spinner that clears itself when dropped, also on an early return.
pub struct Spinner(Option<ProgressBar>);

impl Spinner {
    pub fn new(what: &str, verbose: bool) -> Spinner {
        Spinner(spinner(what, verbose))
    }

    pub fn say(&self, what: &str) {
        if let Some(s) = &self.0 {
            s.set_message(what.to_string());
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        done(self.0.take());
    }
}
