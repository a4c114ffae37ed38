//! The playground's JSON API without the HTTP: a request object → a run of one task on the
//! program it carries → the response object (the CLI's `--format json` answers, or the
//! diagnostics with their spans as line/column ranges of the program).
//!
//! Request: `{"program": TEXT, "task": "prob"|"bounds"|"dt"|"map"|"mpe"|"sample"|"explain"|"lfi"|
//! "scene", "options": {...}}`. Options: `timeout` (seconds, at most the server's),
//! `actions` (tabletop actions done first, as the REPL's `:do`), `search` (`exact`|`local`
//! for dt), `samples` and `seed` (sample), `examples` (`.ev` text for lfi).
//! Response: `{"ok": true, "task": ..., "result": ..., "output": TEXT, "timings": {stage: s}}`
//! or `{"ok": false, "diagnostics": [...], "rendered": TEXT}`.

use crate::output;
use serde_json::{json, Value};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;
use tablog_core::diagnostics::{self, Diagnostic, ErrorClass};
use tablog_core::session::{DtSearch, MapMode, RunOptions, Session};
use tablog_core::source::SourceMap;

/// The source name of the program in diagnostics.
pub const PROGRAM: &str = "program.pl";

/// The server's limits on one run.
#[derive(Clone, Debug)]
pub struct RunLimits {
    /// Seconds for grounding and compiling together; a request may ask for less.
    pub timeout: f64,
    /// Bytes for the process while grounding and the circuits while compiling.
    pub max_memory: usize,
    /// The largest program text accepted.
    pub max_program_bytes: usize,
}

/// Runs one request; `interrupt` is the run's Stop flag.
pub fn run(request: &Value, limits: &RunLimits, dir: &Path, interrupt: Arc<AtomicBool>) -> Value {
    let started = Instant::now();
    let program = request["program"].as_str().unwrap_or("");
    if program.len() > limits.max_program_bytes {
        return usage(&format!(
            "the program has {} bytes; this server accepts at most {}",
            program.len(),
            limits.max_program_bytes
        ));
    }
    let task = request["task"].as_str().unwrap_or("prob");
    let options = &request["options"];
    let mut session = crate::session();
    if let Err(d) = session.load_source(PROGRAM, program, dir) {
        return failure(&session.sources, &d);
    }
    let actions: Vec<String> = options["actions"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let timeout = options["timeout"]
        .as_f64()
        .filter(|t| t.is_finite() && *t > 0.0)
        .map_or(limits.timeout, |t| t.min(limits.timeout));
    let mut run_options = RunOptions::budgeted(started, timeout, limits.max_memory);
    run_options.compile.interrupt = Some(interrupt);
    let result = if task == "scene" {
        scene(&session, &actions)
    } else {
        match crate::repl::actions_first(&mut session, &actions) {
            Ok(()) => task_result(&mut session, task, options, &run_options),
            Err(d) => Err(d),
        }
    };
    match result {
        Ok((result, text)) => {
            let timings: serde_json::Map<String, Value> = session
                .timings
                .stages
                .iter()
                .map(|(stage, t)| (stage.to_string(), json!(t.as_secs_f64())))
                .collect();
            json!({
                "ok": true,
                "task": task,
                "result": result,
                "output": text,
                "timings": timings,
                "seconds": started.elapsed().as_secs_f64(),
            })
        }
        Err(d) => failure(&session.sources, &d),
    }
}

type TaskResult = Result<(Value, String), Vec<Diagnostic>>;

/// The CLI's JSON text of a result as a value.
fn parsed(text: String) -> Value {
    serde_json::from_str(&text).unwrap_or(Value::String(text))
}

fn task_result(session: &mut Session, task: &str, options: &Value, run: &RunOptions) -> TaskResult {
    match task {
        "prob" => {
            let answers = session.probabilities(run)?;
            let text = answers.output.clone();
            Ok((parsed(output::json(&answers)), text))
        }
        "dt" => {
            let search = match options["search"].as_str() {
                Some("local") => DtSearch::Local,
                _ => DtSearch::Exact,
            };
            let (s, text) = session.decide(run, search)?;
            Ok((parsed(output::strategy_json(&s)), text))
        }
        "map" => {
            let (s, text) = session.map(run, MapMode::Joint)?;
            Ok((parsed(output::strategy_json(&s)), text))
        }
        "mpe" => {
            let (m, text) = session.mpe(run)?;
            Ok((parsed(output::mpe_json(&m)), text))
        }
        "explain" => {
            let (q, text) = session.explain(run)?;
            Ok((parsed(output::explain_json(&q)), text))
        }
        "bounds" => {
            let search = tablog_core::bounds::BoundsOptions {
                gap: options["gap"].as_f64().unwrap_or(1e-3).clamp(0.0, 1.0),
                ..Default::default()
            };
            let outcome = session.probabilities_or_bounds(run, &search, 0.5)?;
            let result = json!({
                "results": parsed(output::bounds_json(&outcome.bounds())),
                "exact": outcome.is_exact(),
                "note": output::outcome_note(&outcome),
            });
            Ok((result, outcome.output().to_string()))
        }
        "sample" => {
            use tablog_core::sample::Method;
            let sampling = tablog_core::sample::SampleOptions {
                samples: options["samples"]
                    .as_u64()
                    .unwrap_or(1000)
                    .clamp(1, 1_000_000) as usize,
                seed: options["seed"].as_u64().unwrap_or(0),
                method: match options["method"].as_str() {
                    Some("likelihood") => Method::Likelihood,
                    Some("mh") => Method::MetropolisHastings,
                    _ => Method::Rejection,
                },
                ..Default::default()
            };
            let (samples, _, text) = session.sample(run, &sampling)?;
            let estimates = parsed(output::estimates_json(&samples));
            let result = json!({
                "results": estimates,
                "method": sampling.method.name(),
                "accepted": samples.accepted,
                "rejected": samples.rejected,
            });
            Ok((result, text))
        }
        "lfi" => {
            let examples = options["examples"].as_str().unwrap_or("");
            let parsed_examples = tablog_core::lfi::examples::parse_ev(
                "examples.ev",
                examples,
                &mut session.sources,
            )?;
            let lfi = tablog_core::lfi::LfiOptions {
                ground: run.ground.clone(),
                compile: run.compile.clone(),
                ..Default::default()
            };
            let model = tablog_core::source::FileId(0);
            let learned = tablog_core::lfi::learn(session, model, &parsed_examples, &lfi)?;
            let program = tablog_core::lfi::model_text::learned_program(
                &session.sources.get(model).text,
                model,
                &learned,
            );
            let mut result = parsed(output::learned_json(&learned));
            result["program"] = Value::String(program);
            Ok((result, String::new()))
        }
        other => Err(vec![Diagnostic::new(
            ErrorClass::UserError,
            "tablog::web::task",
            format!("unknown task `{other}`"),
        )
        .help("tasks: prob, bounds, dt, map, mpe, sample, explain, lfi, scene")]),
    }
}

/// The tabletop after the actions: the SVG strip, the perceived objects and each step.
fn scene(session: &Session, actions: &[String]) -> TaskResult {
    let mut timeline = crate::tabletop_cli::replay(session, actions)?;
    let now = timeline.states.len() - 1;
    let seen = timeline.percepts(now).clone();
    let objects: Vec<Value> = seen
        .objects
        .iter()
        .map(|o| json!({"name": o.name, "shape": o.shape.name(), "x": o.xy.x, "y": o.xy.y}))
        .collect();
    let steps: Vec<Value> = timeline
        .steps
        .iter()
        .zip(actions)
        .map(|(step, action)| {
            let objs = &step.outcome.after.objects;
            let moved: Vec<Value> = objs
                .iter()
                .zip(&step.effects.disp)
                .map(|(o, d)| json!({"object": o.name, "disp_mag": d.mag, "disp_ori": d.ori}))
                .collect();
            let contacts: Vec<Value> = step
                .effects
                .contacts
                .iter()
                .map(|&(a, b)| json!([objs[a].name, objs[b].name]))
                .collect();
            json!({"action": action, "displacements": moved, "contacts": contacts})
        })
        .collect();
    let svg = crate::tabletop_cli::timeline_svg(&timeline, false);
    Ok((
        json!({"svg": svg, "objects": objects, "steps": steps}),
        String::new(),
    ))
}

/// A request the server refuses before running it.
pub fn usage(message: &str) -> Value {
    json!({
        "ok": false,
        "diagnostics": [{"class": "UserError", "code": "tablog::web::request", "message": message}],
        "rendered": format!("UserError: {message}\n"),
    })
}

/// The diagnostics of a failed run, each span as line/column ranges of its source (lines and
/// columns from 1, columns in characters), and the CLI's rendering of them all.
fn failure(sources: &SourceMap, diags: &[Diagnostic]) -> Value {
    let span_json = |span: tablog_core::source::Span| -> Value {
        let Some(file) = sources.try_get(span.file) else {
            return Value::Null;
        };
        let at = |offset: u32| {
            let before = file.text.get(..offset as usize).unwrap_or(&file.text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (line, column)
        };
        let ((line, column), (end_line, end_column)) = (at(span.start), at(span.end));
        json!({
            "file": file.name, "start": span.start, "end": span.end,
            "line": line, "column": column, "end_line": end_line, "end_column": end_column,
        })
    };
    let list: Vec<Value> = diags
        .iter()
        .map(|d| {
            json!({
                "class": d.class.name(),
                "code": d.code,
                "message": d.message,
                "label": d.label,
                "help": d.help,
                "span": d.span.map_or(Value::Null, span_json),
                "related": d.related.iter().map(|(s, l)| json!({"span": span_json(*s), "label": l})).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "ok": false,
        "diagnostics": list,
        "rendered": diagnostics::render(diags, sources, false),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> RunLimits {
        RunLimits {
            timeout: 10.0,
            max_memory: 1 << 30,
            max_program_bytes: 1 << 16,
        }
    }

    fn ask(program: &str, task: &str, options: Value) -> Value {
        let request = json!({"program": program, "task": task, "options": options});
        run(&request, &limits(), Path::new("."), Arc::default())
    }

    #[test]
    fn bounds_and_sampling_methods() {
        let r = ask("0.3::a. b :- a. query(b).", "bounds", json!({}));
        assert_eq!(r["ok"], true, "{r}");
        assert_eq!(r["result"]["exact"], true);
        let row = &r["result"]["results"][0];
        assert_eq!(row["query"], "b");
        assert!((row["lower"].as_f64().unwrap() - 0.3).abs() < 1e-12, "{r}");
        assert!((row["upper"].as_f64().unwrap() - 0.3).abs() < 1e-12, "{r}");
        let program = "0.3::a. 0.6::b. c :- a. c :- b. evidence(c). query(a).";
        for method in ["rejection", "likelihood", "mh"] {
            let options = json!({"samples": 2000, "seed": 1, "method": method});
            let r = ask(program, "sample", options);
            assert_eq!(r["ok"], true, "{r}");
            let row = &r["result"]["results"][0];
            let p = row["probability"].as_f64().unwrap();
            let se = row["std_error"].as_f64().unwrap();
            // P(a | c) = 0.3 / 0.72.
            assert!((p - 0.3 / 0.72).abs() < 5.0 * se + 1e-3, "{method}: {r}");
            assert!(row["interval"][0].as_f64().unwrap() <= p, "{r}");
        }
    }

    #[test]
    fn probabilities_and_strategies() {
        let r = ask("0.3::a. b :- a. query(b).", "prob", json!({}));
        assert_eq!(r["ok"], true, "{r}");
        assert_eq!(r["result"]["results"][0]["query"], "b");
        assert!((r["result"]["results"][0]["probability"].as_f64().unwrap() - 0.3).abs() < 1e-12);
        let r = ask(
            "?::d. 0.6::w :- d. utility(w, 5). utility(d, -1).",
            "dt",
            json!({}),
        );
        assert_eq!(r["ok"], true, "{r}");
        assert!(
            (r["result"]["score"].as_f64().unwrap() - 2.0).abs() < 1e-12,
            "{r}"
        );
    }

    #[test]
    fn diagnostics_carry_line_and_column() {
        let r = ask("a.\nb :- .\n", "prob", json!({}));
        assert_eq!(r["ok"], false);
        let d = &r["diagnostics"][0];
        assert_eq!(d["class"], "ParseError");
        assert_eq!(
            (d["span"]["line"].as_u64(), d["span"]["column"].as_u64()),
            (Some(2), Some(6))
        );
        assert!(r["rendered"].as_str().unwrap().contains("program.pl:2:6"));
    }

    #[test]
    fn limits_hold() {
        let big = "a. ".repeat(30_000);
        let r = ask(&big, "prob", json!({}));
        assert_eq!(r["ok"], false);
        assert!(r["rendered"].as_str().unwrap().contains("at most"));
        let r = ask(
            "p :- between(1, 1000000000, X), X < 0. query(p).",
            "prob",
            json!({"timeout": 0.5}),
        );
        assert_eq!(r["diagnostics"][0]["class"], "GroundingLimit", "{r}");
        let stop = Arc::new(AtomicBool::new(true));
        let request =
            json!({"program": "p :- between(1, 1000000000, X), X < 0. query(p).", "task": "prob"});
        let r = run(&request, &limits(), Path::new("."), stop);
        assert!(
            r["rendered"].as_str().unwrap().contains("interrupted"),
            "{r}"
        );
    }

    #[test]
    fn scene_and_actions() {
        let program = include_str!("../../../../examples/scene.pl");
        let r = ask(program, "scene", json!({"actions": ["push(o1)"]}));
        assert_eq!(r["ok"], true, "{r}");
        assert!(r["result"]["svg"].as_str().unwrap().starts_with("<svg"));
        assert_eq!(r["result"]["steps"][0]["action"], "push(o1)");
        let query = format!("{program}\nquery(tt_contact(o1, o2)).");
        let r = ask(&query, "prob", json!({"actions": ["push(o1)"]}));
        assert_eq!(r["result"]["results"][0]["probability"], 1.0, "{r}");
    }
}
