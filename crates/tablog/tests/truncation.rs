//! Robustness, exhaustively and at random: every golden program cut at every character
//! boundary, and a bounded stream of random token soups, must yield results or diagnostics —
//! never a panic or a hang. Set `TABLOG_FUZZ_CASES` to run more random cases.

mod common;

use std::path::PathBuf;
use tablog_core::session::RunOptions;

/// Tight budgets: a cut program may recurse without end; that must end in a diagnostic.
fn options() -> RunOptions {
    let mut options = RunOptions::default();
    options.ground.budget.max_seconds = 1.0;
    options.ground.budget.max_tables = 20_000;
    options.ground.budget.max_nodes = 200_000;
    options.compile.max_nodes = 200_000;
    options
}

/// Runs each text through the whole pipeline on a big-stack thread; panics name the input.
fn run_all(texts: Vec<String>, dir: PathBuf, what: String) {
    common::run_each(texts, what, move |t| {
        let mut session = tablog::session();
        let _ = session
            .load_source("input.pl", t, &dir)
            .and_then(|()| session.probabilities(&options()).map(|_| ()));
    });
}

/// Every prefix is parsed; the prefixes that end right after a clause (the only ones that
/// lower without a syntax error, so the only ones that reach grounding) run the whole way.
#[test]
fn golden_programs_cut_at_every_character() {
    let mut runs = 0;
    for (path, text) in common::programs(&["tests/golden"]) {
        let text_for_parse = text.clone();
        let what = format!("a prefix of {}", path.display());
        let parsed = std::panic::catch_unwind(move || {
            for (i, _) in text_for_parse.char_indices() {
                let _ = tablog_core::syntax::parse(
                    tablog_core::source::FileId(0),
                    &text_for_parse[..i],
                );
            }
        });
        assert!(parsed.is_ok(), "parser panic on {what}");
        runs += text.len();
        let ends: Vec<String> = text
            .match_indices(".\n")
            .map(|(i, _)| text[..i + 1].to_string())
            .collect();
        let dir = path.parent().expect("parent").to_path_buf();
        run_all(ends, dir, what);
    }
    assert!(runs > 10_000, "only {runs} prefixes ran");
}

/// A small deterministic generator (xorshift), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[(self.next() % items.len() as u64) as usize]
    }
}

const TOKENS: &[&str] = &[
    "a",
    "b",
    "p",
    "q",
    "X",
    "Y",
    "_",
    "0.3",
    "1",
    "2",
    "::",
    ":-",
    ",",
    ";",
    ".\n",
    "(",
    ")",
    "[",
    "]",
    "|",
    "\\+",
    "->",
    "*->",
    "=",
    "is",
    "+",
    "-",
    "*",
    "/",
    "<",
    ">",
    "query",
    "evidence",
    "findall",
    "all",
    "member",
    "call",
    "length",
    "between",
    "sum<",
    "'q t'",
    "\"s\"",
    "true",
    "fail",
    ":",
    "=..",
    "subquery",
    "clause",
    "t(_)",
    "?",
    "use_module(library(lists))",
    "use_module(library(aggregate))",
    "0.5::a(X) :- b(X).\n",
    "query(p(_)).\n",
    "p(X) :- q(X).\n",
    "q(1).\n",
    "q(2).\n",
    "0.4::b(1).\n",
    "%c\n",
];

#[test]
fn random_token_soups_never_panic() {
    let cases: usize = std::env::var("TABLOG_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(400);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut texts = Vec::with_capacity(cases);
    for _ in 0..cases {
        let len = 1 + rng.next() % 40;
        let text: Vec<&str> = (0..len).map(|_| rng.pick(TOKENS)).collect();
        texts.push(text.join(" "));
    }
    run_all(texts, std::env::temp_dir(), "a random program".into());
}
