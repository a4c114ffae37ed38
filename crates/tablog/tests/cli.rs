//! CLI transcripts: the `tablog` binary's output format, formats, dumps and exit codes.

mod common;

use common::tablog;

#[test]
fn prints_problog_format_sorted() {
    let (code, out, _) = tablog(&["../../examples/alarm.pl"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "     alarm:\t0.25381473\n  burglary:\t0.15967648\nearthquake:\t0.23351585\n"
    );
}

#[test]
fn prob_subcommand_is_the_default() {
    assert_eq!(
        tablog(&["prob", "../../examples/alarm.pl"]).1,
        tablog(&["../../examples/alarm.pl"]).1
    );
}

#[test]
fn json_and_prolog_formats() {
    let (code, out, _) = tablog(&["../../examples/graph.pl", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["results"][3]["query"], "reachable_from_a(d)");
    assert!((v["results"][3]["probability"].as_f64().unwrap() - 0.348).abs() < 1e-12);
    let (_, out, _) = tablog(&["../../examples/graph.pl", "--format", "prolog"]);
    assert!(out
        .lines()
        .any(|l| l.starts_with("problog_result(reachable_from_a(d), 0.34")));
}

/// `--dump ast` prints each parsed item, in order, with its spans (byte offsets): an annotated
/// fact, then a rule whose body is a conjunction with a negated compound goal.
#[test]
fn dump_ast_prints_the_parsed_items() {
    let program = std::env::temp_dir().join(format!("tablog-dump-ast-{}.pl", std::process::id()));
    std::fs::write(&program, "0.3::a.\nb :- a, \\+ c(1).\n").expect("write the program");
    let (code, out, err) = tablog(&[program.to_str().expect("utf-8 path"), "--dump", "ast"]);
    let _ = std::fs::remove_file(&program);
    assert_eq!(code, 0, "{err}");
    let span =
        |start: u32, end: u32| format!("Span {{ file: FileId(0), start: {start}, end: {end} }}");
    let term =
        |start, end, kind: &str| format!("Term {{ span: {}, kind: {kind} }}", span(start, end));
    let fact = format!(
        "Clause {{ head: Choices([Choice {{ annotation: Value({}), atom: {}, span: {} }}]), \
         body: None, span: {} }}",
        term(0, 3, "Float(0.3)"),
        term(5, 6, "Atom(\"a\")"),
        span(0, 6),
        span(0, 6),
    );
    // `b :- a, \+ c(1).`: offsets 8..23 of the text.
    let c1 = term(
        19,
        23,
        &format!("Compound(\"c\", [{}])", term(21, 22, "Int(1)")),
    );
    let negation = term(16, 23, &format!("Compound(\"\\\\+\", [{c1}])"));
    let a = term(13, 14, "Atom(\"a\")");
    let body = term(13, 23, &format!("Compound(\",\", [{a}, {negation}])"));
    let rule = format!(
        "Clause {{ head: Plain({}), body: Some({body}), span: {} }}",
        term(8, 9, "Atom(\"b\")"),
        span(8, 23),
    );
    assert_eq!(out, format!("{fact}\n{rule}\n"));
}

#[test]
fn every_dump_stage_prints() {
    for (stage, needle) in [
        ("ir", "% alarm/0"),
        ("ground", "burglary :- burglary#"),
        ("circuit", "evidence = n"),
    ] {
        let (code, out, _) = tablog(&["../../examples/alarm.pl", "--dump", stage]);
        assert_eq!(code, 0, "{stage}");
        assert!(out.contains(needle), "{stage}: {out}");
    }
}

#[test]
fn verbose_times_each_stage() {
    let (_, _, err) = tablog(&["../../examples/alarm.pl", "-v"]);
    for stage in ["parse", "ground", "compile", "evaluate", "circuit:"] {
        assert!(err.contains(stage), "{err}");
    }
    // One merged line for the compiler's members, with its last report.
    assert!(
        err.contains("% compile ") && err.contains("components (finished)"),
        "{err}"
    );
    // The process's peak resident memory, where the system tells it (Linux).
    if cfg!(target_os = "linux") {
        assert!(
            err.contains("% peak memory: ") && err.contains(" MiB"),
            "{err}"
        );
    }
}

#[test]
fn program_errors_exit_1_with_the_class_name() {
    let (code, out, err) = tablog(&["tests/golden/errors/unknown_clause.pl"]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(
        err.contains("UnknownClause: no clauses found for 'c/0'"),
        "{err}"
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(tablog(&["prob"]).0, 2);
    assert_eq!(
        tablog(&["../../examples/alarm.pl", "--format", "yaml"]).0,
        2
    );
}

#[test]
fn missing_file_is_a_program_error() {
    let (code, _, err) = tablog(&["no/such/file.pl"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("IOError: cannot read no/such/file.pl"),
        "{err}"
    );
}

#[test]
fn dt_prints_decisions_and_score_like_problog() {
    let (code, out, _) = tablog(&["dt", "tests/golden/dt/umbrella.pl"]);
    assert_eq!(code, 0);
    assert_eq!(out, "raincoat:\t0 \numbrella:\t1 \nSCORE: 43.0\n");
    let (code, out, _) = tablog(&["dt", "-s", "local", "tests/golden/dt/umbrella.pl"]);
    assert_eq!((code, out.lines().last()), (0, Some("SCORE: 43.0")));
}

#[test]
fn dt_json_and_verbose_statistics() {
    let (code, out, err) = tablog(&[
        "dt",
        "../../examples/placement_dt.pl",
        "--format",
        "json",
        "-v",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    assert_eq!(v["exact"], true);
    assert!((v["score"].as_f64().unwrap() - 3.4).abs() < 1e-9);
    assert!(v["choices"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["decision"] == "act(1,grasp)" && c["value"] == 1));
    assert!(
        err.contains("complete strategies evaluated") && err.contains("optimise"),
        "{err}"
    );
}

#[test]
fn map_prints_the_assignment() {
    let (code, out, _) = tablog(&["map", "tests/golden/map/joint.pl"]);
    assert_eq!((code, out.as_str()), (0, "a:\t0 \nb:\t1 \nSCORE: 0.375\n"));
    let (code, out, _) = tablog(&["map", "--marginal", "tests/golden/map/joint.pl"]);
    assert_eq!((code, out.as_str()), (0, "a:\t1 \nb:\t1 \nSCORE: 1.25\n"));
}

#[test]
fn lfi_prints_problogs_line_and_writes_the_learned_program() {
    let out_model = std::env::temp_dir().join(format!("tablog-lfi-{}.pl", std::process::id()));
    let out_arg = out_model.display().to_string();
    let (code, out, _) = tablog(&[
        "lfi",
        "tests/golden/lfi/ad.pl",
        "tests/golden/lfi/ad.ev",
        "-s",
        "1",
        "-O",
        &out_arg,
    ]);
    assert_eq!(code, 0);
    assert!(
        out.ends_with(" [0.75, 0.25] [t(_)::a, t(_)::b] 2\n"),
        "{out}"
    );
    let learned = std::fs::read_to_string(&out_model).expect("learned program written");
    assert!(learned.contains("0.75::a; 0.25::b."), "{learned}");
    let _ = std::fs::remove_file(out_model);
    // Impossible examples are named; an undefined observed atom names its example.
    let dir = std::env::temp_dir();
    let ev = dir.join(format!("tablog-lfi-bad-{}.ev", std::process::id()));
    std::fs::write(
        &ev,
        "evidence(a,true).\n---\nevidence(a,true).\nevidence(b,true).\n",
    )
    .expect("temporary file");
    let ev_arg = ev.display().to_string();
    let (code, _, err) = tablog(&["lfi", "tests/golden/lfi/ad.pl", &ev_arg]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "1 of 2 examples have impossible evidence (probability 0) and were skipped: 2"
        ),
        "{err}"
    );
    std::fs::write(&ev, "evidence(a,true).\n---\nevidence(nosuch(1),false).\n")
        .expect("temporary file");
    let (code, _, err) = tablog(&["lfi", "tests/golden/lfi/ad.pl", &ev_arg]);
    assert_eq!(code, 1);
    assert!(
        err.contains("UnknownClause") && err.contains("`nosuch(1)`, observed in example 2"),
        "{err}"
    );
    // ... pointing at the example file's line that observes it.
    assert!(
        err.contains(".ev:3:1]") && err.contains("observed here"),
        "{err}"
    );
    let _ = std::fs::remove_file(&ev);
    let (code, _, err) = tablog(&["lfi", "tests/golden/lfi/ad.pl", "no/such.ev"]);
    assert_eq!(code, 1);
    assert!(err.contains("IOError"), "{err}");
}

#[test]
fn lfi_learned_program_keeps_every_learnable_clause() {
    // A keyed clause no example reaches (unseen/1) is written with its start value, keys bound
    // only by the body get one copy per key, and the comments and facts stay.
    let out_model = std::env::temp_dir().join(format!("tablog-lfi-keys-{}.pl", std::process::id()));
    let out_arg = out_model.display().to_string();
    let (code, _, err) = tablog(&[
        "lfi",
        "tests/golden/lfi/key_in_body.pl",
        "tests/golden/lfi/key_in_body.ev",
        "-s",
        "1",
        "-O",
        &out_arg,
    ]);
    assert_eq!(code, 0, "{err}");
    let learned = std::fs::read_to_string(&out_model).expect("learned program written");
    let _ = std::fs::remove_file(&out_model);
    for line in [
        "% Key variables bound only by the body",
        "item(1). item(2). item(3).",
        "1.0::pick(1) :- item(1).",
        "0.0::pick(2) :- item(2).",
        "1.0::pick(3) :- item(3).",
        "0.2062994740159::keep :- item(1).",
        "0.2062994740159::keep :- item(3).",
        "0.54760425753053::unseen(X) :- item(X).",
    ] {
        assert!(
            learned.lines().any(|l| l.starts_with(line)),
            "{line} missing:\n{learned}"
        );
    }
}

#[test]
fn logspace_prints_probabilities_below_f64s_range() {
    let (code, out, _) = tablog(&["tests/golden/logspace/underflow.pl", "--logspace"]);
    assert_eq!(code, 0);
    assert_eq!(out, "all_heads:\t8.7098098e-603\n heads(7):\t0.5       \n");
    // Without it the value underflows to 0, as ProbLog prints it.
    assert!(tablog(&["tests/golden/logspace/underflow.pl"])
        .1
        .starts_with("all_heads:\t0 "));
}

#[test]
fn mpe_prints_signed_queries_and_probability_like_problog() {
    let (code, out, _) = tablog(&["mpe", "tests/golden/mpe/ad_evidence.pl"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "\\+c(r)\nc(g)\n\\+c(b)\n\\+d(g)\n% Probability: 0.18\n"
    );
    let (_, full, _) = tablog(&["mpe", "--full", "tests/golden/mpe/ad_evidence.pl"]);
    assert!(
        full.starts_with(&out[..out.find('%').expect("score line")]) && full.contains("\ne\n"),
        "{full}"
    );
}

#[test]
fn sample_prints_worlds_and_estimates_like_problog() {
    let (code, out, _) = tablog(&[
        "sample",
        "tests/golden/sample/alarm_evidence.pl",
        "-N",
        "3",
        "--seed",
        "2",
        "--with-facts",
    ]);
    assert_eq!(code, 0);
    assert_eq!(out.matches("----------------\n").count(), 2, "{out}");
    assert!(
        out.lines()
            .all(|l| l.ends_with('.') || l.starts_with("----")),
        "{out}"
    );
    assert_eq!(
        out,
        tablog(&[
            "sample",
            "tests/golden/sample/alarm_evidence.pl",
            "-N",
            "3",
            "--seed",
            "2",
            "--with-facts"
        ])
        .1
    );
    let (code, out, _) = tablog(&[
        "sample",
        "--estimate",
        "-N",
        "500",
        "tests/golden/sample/alarm_evidence.pl",
    ]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with("% Probability estimate after 500 samples ("),
        "{out}"
    );
    assert!(out.contains("\n   burglary:\t0."), "{out}");
}

#[test]
fn explain_prints_proofs_and_probabilities_like_problog() {
    let (code, out, _) = tablog(&["explain", "tests/golden/explain/certain_and_failing.pl"]);
    assert_eq!(code, 0);
    let expected = "Proofs\n------\nc :- a, b.  % P=0.18\n\na :- a.  % P=0.3\n\nk :- true.\nz :- fail.\n\nProbabilities\n-------------\n";
    assert!(out.starts_with(expected), "{out}");
    let (_, out, _) = tablog(&["explain", "tests/golden/explain/bn_evidence.pl"]);
    assert!(
        out.contains("\nProbabilities given the evidence\n"),
        "{out}"
    );
}

/// An error raised while grounding the examples' queries (ProbLog's completion of AD evidence
/// asks `c(1,1)`, an unknown predicate, as ProbLog does) is reported, not a crash: its span
/// points into a source of the learner's own copy of the session.
#[test]
fn lfi_errors_in_the_example_queries_are_reported() {
    let (code, out, err) = tablog(&[
        "lfi",
        "tests/golden/errors/lfi_completion_unknown.model",
        "tests/golden/errors/lfi_completion_unknown.ev",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("UnknownClause: no clauses found for 'c/2'"),
        "{err}"
    );
    assert!(!err.contains("internal error"), "{err}");
}

#[test]
fn a_time_budget_that_is_not_a_positive_number_is_a_usage_error() {
    for bad in ["nan", "inf", "-1", "0", "soon"] {
        let (code, _, err) = tablog(&["tests/golden/lfi/ad.pl", "--timeout", bad]);
        assert_eq!(code, 2, "--timeout {bad}: {err}");
        assert!(err.contains("--timeout"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// A ProbLog command line runs unchanged: `-` reads the model from stdin, `-t` is
/// `--timeout`, `ground` prints the ground program, `shell` is the REPL, and ProbLog's flags
/// that do not apply (`-k sdd`, `--combine`, `--nologspace`) are accepted with a note.
#[test]
fn problog_command_lines() {
    let (code, out, _) = run_stdin(&["-"], "0.3::a. b :- a. query(b).");
    assert_eq!((code, out.as_str()), (Some(0), "b:\t0.3       \n"));
    let (code, out, err) = run_stdin(
        &["-k", "sdd", "--combine", "--nologspace", "-", "-t", "5"],
        "0.3::a. query(a).",
    );
    assert_eq!(code, Some(0));
    assert_eq!(out, "a:\t0.3       \n");
    assert_eq!(err.matches("% note: `").count(), 3, "{err}");
    let written = std::env::temp_dir().join(format!("tablog-cli-o-{}.txt", std::process::id()));
    let (code, out, _) = run_stdin(&["-", "-o", written.to_str().unwrap()], "0.3::a. query(a).");
    assert_eq!((code, out.as_str()), (Some(0), ""));
    assert_eq!(
        std::fs::read_to_string(&written).unwrap(),
        "a:\t0.3       \n"
    );
    let _ = std::fs::remove_file(&written);
    let (code, out, _) = run_stdin(&["ground", "-"], "0.3::a. b :- a. query(b).");
    assert_eq!(code, Some(0));
    assert!(out.contains("b :- a."), "{out}");
    let (code, out, _) = run_stdin(&["shell"], "?- 1 < 2.\n");
    assert_eq!(code, Some(0));
    assert!(out.starts_with("1<2: 1"), "{out}");
}

/// A misspelt mode is a usage error that names the mode meant, not "cannot read smaple";
/// ProbLog's modes that tablog lacks say so.
#[test]
fn misspelt_modes_suggest_the_right_one() {
    let (code, _, err) = tablog(&["smaple", "x.pl"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `sample`?"), "{err}");
    let (code, _, err) = tablog(&["expalin", "x.pl"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `explain`?"), "{err}");
    let (code, _, err) = tablog(&["lfi-bn", "x.pl"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("ProbLog mode that tablog does not have"),
        "{err}"
    );
    // A file whose name is close to a mode is still a file.
    let (code, _, err) = tablog(&["nosuchfile"]);
    assert_eq!(code, 1, "{err}");
}

/// A DTProbLog model run as `tablog prob` (no queries) says which mode answers it.
#[test]
fn no_queries_but_utilities_hints_at_dt() {
    let (code, out, err) = tablog(&["../../examples/placement_dt.pl"]);
    assert_eq!(code, 0);
    assert_eq!(out, "");
    assert!(err.contains("try `tablog dt`"), "{err}");
}

/// Diagnostics leave out their stable code unless `-v` asks for it.
#[test]
fn error_codes_only_with_verbose() {
    let (code, _, err) = tablog(&["../../crates/tablog/tests/golden/errors/instantiation.pl"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("CallModeError") && !err.contains("tablog::ground"),
        "{err}"
    );
    let (_, _, err) = tablog(&[
        "-v",
        "../../crates/tablog/tests/golden/errors/instantiation.pl",
    ]);
    assert!(err.contains("tablog::ground::instantiation"), "{err}");
}

/// ProbLog's `-a ARG` (`cmd_args/1`, `[]` without any) and `-L DIR` (a folder of libraries).
#[test]
fn model_arguments_and_library_folders() {
    let dir = std::env::temp_dir().join(format!("tablog-cli-args-{}", std::process::id()));
    let libs = dir.join("libs");
    std::fs::create_dir_all(&libs).expect("scratch folders");
    let model = dir.join("args.pl");
    std::fs::write(&model, "p(X) :- cmd_args(X).\nquery(p(_)).\n").expect("write");
    std::fs::write(libs.join("mylib.pl"), "twice(X, Y) :- Y is 2 * X.\n").expect("write");
    let uses = dir.join("uses.pl");
    std::fs::write(
        &uses,
        ":- use_module(library(mylib)).\np(Y) :- twice(21, Y).\nquery(p(_)).\n",
    )
    .expect("write");
    let model_text = model.to_str().expect("utf-8 path");
    let (code, out, _) = tablog(&[model_text, "-a", "hello", "-a", "two words"]);
    assert_eq!(
        (code, out.as_str()),
        (0, "p([hello, 'two words']):\t1         \n")
    );
    let (code, out, _) = tablog(&[model_text]);
    assert_eq!((code, out.as_str()), (0, "p([]):\t1         \n"));
    let (code, out, _) = tablog(&[uses.to_str().unwrap(), "-L", libs.to_str().unwrap()]);
    assert_eq!((code, out.as_str()), (0, "p(42):\t1         \n"));
    let (code, _, err) = tablog(&[uses.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("unknown library `mylib`") && err.contains("-L"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `tablog ground` on a decision problem (utilities, no queries) writes the part relevant to
/// the utilities, decisions as `?::`, and `tablog dt` on it finds the same strategy; ProbLog's
/// `ground` prints an empty program there.
#[test]
fn ground_of_a_decision_problem_keeps_its_decisions_and_utilities() {
    let program = "?::umbrella. 0.3::rain. 0.1::unused.\n\
                   dry :- umbrella. dry :- \\+rain.\n\
                   utility(dry, 10). utility(umbrella, -2).\n";
    let (code, strategy, err) = run_stdin(&["dt", "-"], program);
    assert_eq!(code, Some(0), "{err}");
    let (code, ground, err) = run_stdin(&["ground", "-"], program);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        ground.contains("?::umbrella.")
            && ground.contains("utility(dry, 10.0).")
            && !ground.contains("unused"),
        "{ground}"
    );
    let (code, again, err) = run_stdin(&["dt", "-"], &ground);
    assert_eq!(
        (code, again.as_str()),
        (Some(0), strategy.as_str()),
        "{err}\n{ground}"
    );
}

/// `tablog ground`: the default `pl` runs again to the same answers (an annotated disjunction,
/// negation, evidence), `dot` is a Graphviz graph, `cnf` is weighted DIMACS (a cycle unrolled
/// into derivation levels); `tablog bn` writes each of its four formats and refuses a cycle.
#[test]
fn ground_exports_a_rerunnable_program_a_graph_and_a_cnf() {
    let program = "0.3::b. 0.2::e. 0.4::c(x); 0.5::c(y).\n\
                   a :- b, \\+e. a :- c(y), e.\n\
                   evidence(a, true). query(b). query(c(x)).\n";
    let (code, answers, _) = run_stdin(&["-"], program);
    assert_eq!(code, Some(0));
    let (code, ground, err) = run_stdin(&["ground", "-"], program);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        ground.contains("0.3::b.\n") && ground.contains("evidence(a, true)."),
        "{ground}"
    );
    let (code, again, err) = run_stdin(&["-"], &ground);
    assert_eq!(
        (code, again.as_str()),
        (Some(0), answers.as_str()),
        "{err}\n{ground}"
    );
    let (code, dot, _) = run_stdin(&["ground", "--format", "dot", "-"], program);
    assert_eq!(code, Some(0));
    assert!(
        dot.starts_with("digraph ground {") && dot.contains("label=\"AND\""),
        "{dot}"
    );
    let (code, cnf, _) = run_stdin(&["ground", "--format", "cnf", "-"], program);
    assert_eq!(code, Some(0));
    assert!(
        cnf.contains("\np cnf ") && cnf.contains("c p weight "),
        "{cnf}"
    );
    // Queries of control constructs and builtins run again from their parts.
    let control = "0.5::a. 0.4::b. query((a; b)). query(true). query(\\+ a). query(a = a).";
    let (_, answers, _) = run_stdin(&["-"], control);
    let (code, ground, err) = run_stdin(&["ground", "-"], control);
    assert_eq!(code, Some(0), "{err}");
    let (code, again, err) = run_stdin(&["-"], &ground);
    assert_eq!(
        (code, again.as_str()),
        (Some(0), answers.as_str()),
        "{err}\n{ground}"
    );
    // Heads whose names are one identifier get states of their own in a network.
    let (code, net, err) = run_stdin(
        &["bn", "-"],
        "0.5::v(1); 0.3::v(-1); 0.1::none. query(v(1)). query(v(-1)). query(none).",
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        net.contains(r#"states = ("v_1" "v_1_2" "none" "none_2");"#),
        "{net}"
    );
    let cyclic =
        "0.5::e(1,2). 0.5::e(2,1). p(X,Y) :- e(X,Y). p(X,Y) :- e(X,Z), p(Z,Y). query(p(1,1)).";
    // The cycle p(1,1) <- p(2,1) <- p(1,1) is unrolled into derivation levels: more
    // variables than the ground program's atoms and choices (`c var` lines).
    let (code, cnf, err) = run_stdin(&["ground", "--format", "cnf", "-"], cyclic);
    assert_eq!(code, Some(0), "{err}");
    let vars: usize = cnf
        .lines()
        .find_map(|l| l.strip_prefix("p cnf "))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("a problem line");
    let named = cnf.lines().filter(|l| l.starts_with("c var ")).count();
    assert!(vars > named && cnf.contains("c query 6 p(1,1)"), "{cnf}");
    for format in ["hugin", "xdsl", "uai08", "dot"] {
        let (code, net, err) = run_stdin(&["bn", "--format", format, "-"], program);
        assert_eq!(code, Some(0), "{format}: {err}");
        let start = match format {
            "hugin" => "% the ground program as a Bayesian network",
            "xdsl" => "<?xml",
            "uai08" => "BAYES\n",
            _ => "// the ground program",
        };
        assert!(net.starts_with(start), "{format}:\n{net}");
    }
    let (code, _, err) = run_stdin(&["bn", "-"], cyclic);
    assert_eq!(code, Some(1));
    assert!(err.contains("cycle"), "{err}");
    let (code, ground, _) = run_stdin(&["ground", "-"], cyclic);
    assert_eq!(code, Some(0));
    let (_, again, _) = run_stdin(&["-"], &ground);
    assert_eq!(again.trim(), "p(1,1):\t0.25", "{ground}");
}

/// Runs tablog with `input` on stdin: exit code, stdout, stderr.
fn run_stdin(args: &[&str], input: &str) -> (Option<i32>, String, String) {
    use std::io::Write;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(args)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start tablog");
    // A run that stops at a usage error may close stdin before reading it.
    let _ = child
        .stdin
        .take()
        .expect("stdin")
        .write_all(input.as_bytes());
    let out = child.wait_with_output().expect("tablog ends");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// ProbLog's printing builtins of several arguments: `write/N` and `writenl/N` join their
/// arguments with spaces, unquoted; `debugprint/N` quoted; all on stderr, off the answers.
#[test]
fn write_writenl_and_debugprint_of_several_arguments() {
    let program =
        "p :- debugprint('A b', f(x)), writenl('A b', 2), write(x, \"s\"), nl.\nquery(p).\n";
    let (code, out, err) = run_stdin(&["-"], program);
    assert_eq!((code, out.as_str()), (Some(0), "p:\t1         \n"));
    assert_eq!(err, "'A b' f(x)\nA b 2\nx s\n");
}

/// `-j N` (and `TABLOG_THREADS`) limits the threads; the answers are the same, and a bad
/// count is a usage error.
#[test]
fn jobs_limit_the_threads_and_keep_the_answers() {
    let program = "0.3::a. 0.6::b. c :- a, \\+b. query(c).";
    let (code, out, _) = run_stdin(&["-j", "1", "-"], program);
    assert_eq!((code, out.as_str()), (Some(0), "c:\t0.12      \n"));
    let (code, _, err) = run_stdin(&["-j", "0", "-"], program);
    assert_eq!(code, Some(2));
    assert!(err.contains("number of threads"), "{err}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(["-", "--timeout", "5"])
        .env("TABLOG_THREADS", "two")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("tablog runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("TABLOG_THREADS"));
}
