//! `tablog sample`: options → samples of the program's worlds, or estimates of its queries.

use super::*;

pub fn run(args: SampleArgs) -> ExitCode {
    use tablog_core::sample::Method;
    let method = match args.method {
        SampleMethod::Rejection => Method::Rejection,
        SampleMethod::Likelihood => Method::Likelihood,
        SampleMethod::Mh => Method::MetropolisHastings,
    };
    if method == Method::Likelihood && !args.estimate {
        eprintln!(
            "error: `--method likelihood` gives weighted worlds, which only estimates can use: add --estimate"
        );
        return ExitCode::from(2);
    }
    let common = CommonArgs {
        files: args.files,
        format: StrategyFormat::Text,
        verbose: args.verbose,
        budget: args.budget,
    };
    let bar = tablog::progress::bar(args.samples, "sampling", args.verbose);
    let sampling = tablog_core::sample::SampleOptions {
        samples: args.samples as usize,
        seed: args.seed,
        method,
        burn_in: args.burn_in,
        keep_worlds: !args.estimate,
        progress: bar.clone().map(|b| {
            tablog_core::sample::Observer(std::sync::Arc::new(move |n: usize| {
                b.set_position(n as u64)
            }))
        }),
        ..Default::default()
    };
    let start = std::time::Instant::now();
    let run = run_common(&common, |_| {}, |s, o| s.sample(o, &sampling));
    tablog::progress::done(bar);
    let (samples, names, output) = match run {
        Ok(r) => r,
        Err(code) => return code,
    };
    eprint!("{output}");
    if args.verbose {
        let refused = match method {
            Method::MetropolisHastings => "proposals refused by the evidence",
            _ => "worlds rejected by the evidence",
        };
        eprintln!(
            "% {}: {} samples, {} {refused}",
            method.name(),
            samples.accepted,
            samples.rejected
        );
    }
    let text = if args.estimate {
        let seconds = start.elapsed().as_secs_f64();
        match args.format {
            StrategyFormat::Text => tablog::output::estimates_text(&samples, seconds),
            StrategyFormat::Json => tablog::output::estimates_json(&samples),
        }
    } else {
        let layout = tablog::output::SampleLayout {
            with_facts: args.with_facts,
            with_probability: args.with_probability,
            oneline: args.oneline,
            as_evidence: args.as_evidence,
        };
        tablog::output::samples_text(&samples, &names, layout)
    };
    print(&text);
    ExitCode::SUCCESS
}
