//! `tablog lfi`: options → learned parameters (ProbLog's EM) → the learned program on stdout.

use super::*;

pub fn run(args: LfiArgs) -> ExitCode {
    let start = std::time::Instant::now();
    let mut session = tablog::session();
    let model_file = tablog_core::source::FileId(session.sources.len() as u32);
    if let Err(e) = session.load_file(&args.model) {
        return report(&session, &e);
    }
    let mut examples = Vec::new();
    for path in &args.examples {
        match tablog_core::lfi::examples::read(&mut session, path) {
            Ok(mut e) => examples.append(&mut e),
            Err(e) => return report(&session, &e),
        }
    }
    let spinner = tablog::progress::spinner("learning", args.verbose);
    let watch = spinner.clone().map(|s| {
        tablog_core::sample::Observer(std::sync::Arc::new(move |(i, ll): (usize, f64)| {
            s.set_message(format!("learning: iteration {i}, log-likelihood {ll:.6}"))
        }))
    });
    let options = tablog_core::lfi::LfiOptions {
        max_iter: args.max_iter,
        min_improv: args.min_improv,
        seed: args.seed,
        normalize: !args.nonormalize,
        progress: watch,
        ..Default::default()
    };
    let learned = tablog_core::lfi::learn(&session, model_file, &examples, &options);
    tablog::progress::done(spinner);
    let learned = match learned {
        Ok(l) => l,
        Err(e) => return report(&session, &e),
    };
    if let Some(out) = &args.output_model {
        let text = tablog_core::lfi::model_text::learned_program(
            &session.sources.get(model_file).text,
            model_file,
            &learned,
        );
        if let Err(e) = std::fs::write(out, text) {
            eprintln!("IOError: cannot write {}: {e}", out.display());
            return ExitCode::from(1);
        }
    }
    if !learned.ignored_examples.is_empty() {
        let numbers: Vec<String> = learned
            .ignored_examples
            .iter()
            .map(|n| n.to_string())
            .collect();
        eprintln!(
            "% warning: {} of {} examples have impossible evidence (probability 0) and were skipped: {}",
            numbers.len(),
            examples.len(),
            numbers.join(", ")
        );
    }
    if args.verbose {
        eprintln!(
            "% {} examples ({} distinct, {} with impossible evidence skipped), {} iterations, {:.6} s",
            examples.len(),
            learned.distinct_examples,
            learned.ignored_examples.len(),
            learned.iterations,
            start.elapsed().as_secs_f64()
        );
    }
    print(&match args.format {
        StrategyFormat::Text => tablog::output::learned_text(&learned),
        StrategyFormat::Json => tablog::output::learned_json(&learned),
    });
    ExitCode::SUCCESS
}
