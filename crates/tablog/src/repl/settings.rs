//! `:set [OPTION [VALUE]]`: the REPL's options → their listing, or one changed.
//!
//! The options are the CLI flags that make sense between inputs: `approx` (`tablog prob
//! --bounds`: queries answered by bounds when exact compilation runs out of half the time
//! budget; such answers are not kept in the cache), `timeout` (`--timeout`, the
//! time budget of each run in seconds), `format` (`--format text|json`, the layout of answers,
//! `:dt`, `:map`, `:mpe` and `:explain`), `logspace` (`--logspace`, answers evaluated in log
//! space), `search` (`tablog dt -s`, the strategy search of `:dt`) and `time` (the same switch
//! as `:time`). They live in [`Repl`]: `approx`, `options` (the [`tablog_core::session::RunOptions`] every run
//! gets), `format`, `search` and `time`. A bad value changes nothing.

use super::Repl;
use tablog_core::session::DtSearch;

/// Layout of the REPL's results.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// The answer lines (`goal: p`) and the CLI's text layouts.
    #[default]
    Text,
    /// The CLI's `--format json` objects.
    Json,
}

/// Every option: name, accepted values, what it does (for the listing and `:help`).
pub const OPTIONS: &[(&str, &str, &str)] = &[
    (
        "approx",
        "on|off",
        "exact answers in half the time budget, else bounds [lo, hi] in the rest",
    ),
    (
        "format",
        "text|json",
        "layout of answers, :dt, :map, :mpe and :explain",
    ),
    (
        "logspace",
        "on|off",
        "evaluate answers in log space (exact below f64's range)",
    ),
    (
        "search",
        "exact|local",
        "strategy search of :dt (local: greedy, approximate)",
    ),
    (
        "time",
        "on|off",
        "print the time of each stage after each run (as :time)",
    ),
    (
        "timeout",
        "SECONDS",
        "time budget of each run (grounding and compiling)",
    ),
];

/// Runs `:set` with its argument (without the command word).
pub fn set(repl: &mut Repl, arg: &str) -> String {
    let mut words = arg.split_whitespace();
    let (name, value) = (words.next(), words.next());
    if words.next().is_some() {
        return usage();
    }
    match (name, value) {
        (None, _) => listing(repl),
        (Some(name), None) => match current(repl, name) {
            Some(v) => format!("{name} = {v}\n"),
            None => unknown(name),
        },
        (Some(name), Some(value)) => match assign(repl, name, value) {
            // A budget may now stop a run the cache answered: forget it. The other options
            // change the evaluation, the search or the printing, not the circuits.
            Ok(()) => {
                if name == "timeout" {
                    repl.cache.clear();
                }
                format!("{name} = {}\n", current(repl, name).unwrap_or_default())
            }
            Err(message) => message,
        },
    }
}

fn usage() -> String {
    "usage: :set [OPTION [VALUE]]   (:set alone lists the options)\n".into()
}

fn unknown(name: &str) -> String {
    let names: Vec<&str> = OPTIONS.iter().map(|o| o.0).collect();
    format!(
        "unknown option `{name}`; the options are {}\n",
        names.join(", ")
    )
}

/// One line per option: name, current value, accepted values, description.
fn listing(repl: &Repl) -> String {
    let mut out = String::new();
    for (name, values, what) in OPTIONS {
        let value = current(repl, name).unwrap_or_default();
        out.push_str(&format!("{name:<10}{value:<8}{values:<14}{what}\n"));
    }
    out
}

fn on_off(b: bool) -> String {
    if b { "on" } else { "off" }.to_string()
}

/// The current value of option `name` as `:set` prints it.
fn current(repl: &Repl, name: &str) -> Option<String> {
    Some(match name {
        "format" => match repl.format {
            Format::Text => "text".into(),
            Format::Json => "json".into(),
        },
        "approx" => on_off(repl.approx),
        "logspace" => on_off(repl.options.logspace),
        "search" => match repl.search {
            DtSearch::Exact => "exact".into(),
            DtSearch::Local => "local".into(),
        },
        "time" => on_off(repl.time),
        "timeout" => tablog_core::ir::pretty::format_float(repl.options.ground.budget.max_seconds),
        _ => return None,
    })
}

/// Sets option `name` from `value`; `Err` holds the reply when either is not accepted.
fn assign(repl: &mut Repl, name: &str, value: &str) -> Result<(), String> {
    let values = OPTIONS
        .iter()
        .find(|o| o.0 == name)
        .map(|o| o.1)
        .ok_or_else(|| unknown(name))?;
    let bad = || format!("bad value `{value}` for {name}: expected {values}\n");
    let switch = || match value {
        "on" | "true" => Ok(true),
        "off" | "false" => Ok(false),
        _ => Err(bad()),
    };
    match name {
        "format" => {
            repl.format = match value {
                "text" => Format::Text,
                "json" => Format::Json,
                _ => return Err(bad()),
            }
        }
        "approx" => repl.approx = switch()?,
        "logspace" => repl.options.logspace = switch()?,
        "search" => {
            repl.search = match value {
                "exact" | "exhaustive" => DtSearch::Exact,
                "local" => DtSearch::Local,
                _ => return Err(bad()),
            }
        }
        "time" => repl.time = switch()?,
        "timeout" => match value.parse::<f64>() {
            Ok(s) if s.is_finite() && s > 0.0 => repl.options.ground.budget.max_seconds = s,
            _ => {
                return Err(format!(
                    "bad value `{value}` for timeout: expected a positive number of seconds\n"
                ))
            }
        },
        _ => return Err(unknown(name)),
    }
    Ok(())
}
