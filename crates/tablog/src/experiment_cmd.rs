//! `tablog experiment placement`: command-line options → one run per setting (or a sweep over
//! seeds) → reports on disk and a summary on stdout.

use crate::args::{ExperimentArgs, ExperimentName};
use crate::print;
use std::process::ExitCode;

pub fn run(a: ExperimentArgs) -> ExitCode {
    use tablog::experiment::{self, report, sweep, Noise, Options, Setting};
    let ExperimentName::Placement = a.name;
    let mut settings: Vec<Setting> = Vec::new();
    for s in &a.setting {
        if !settings.contains(&s.setting()) {
            settings.push(s.setting());
        }
    }
    let options = Options {
        seed: a.seed,
        train_trials: a.trials,
        test_trials: a.trials.div_ceil(3),
        demos: a.demos,
        goals: a.goals,
        render: a.render,
        plans: a.plans,
        horizons: a.lookahead,
        setting: settings[0],
        noise: Noise {
            perception_cm: a.perception_noise,
            action: a.action_noise,
        },
        verbose: a.verbose,
        ..Options::default()
    };
    let write = |results: &[experiment::Results], dir: &std::path::Path| -> bool {
        for r in results {
            let out = if results.len() > 1 {
                dir.join(r.setting.name())
            } else {
                dir.to_path_buf()
            };
            if let Err(e) = report::write(r, &out) {
                eprintln!("IOError: cannot write the report to {}: {e}", out.display());
                return false;
            }
        }
        true
    };
    if let Some((first, last)) = a.seeds {
        let results = sweep::run(&options, first..=last, &settings, true);
        for (seed, r) in &results {
            for r in r.iter().flatten() {
                let dir = a.out.join(format!("seed_{seed}")).join(r.setting.name());
                if let Err(e) = report::write(r, &dir) {
                    eprintln!("IOError: cannot write the report to {}: {e}", dir.display());
                    return ExitCode::FAILURE;
                }
            }
        }
        let text = sweep::markdown(&results, &options);
        let path = a.out.join("summary.md");
        if let Err(e) = std::fs::create_dir_all(&a.out).and_then(|_| std::fs::write(&path, &text)) {
            eprintln!("IOError: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        print(&text);
        print(&format!("summary: {}\n", path.display()));
        return if results.iter().all(|(_, r)| r.is_ok()) {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    match experiment::placement_all(&options, &settings) {
        Ok(results) => {
            if !write(&results, &a.out) {
                return ExitCode::FAILURE;
            }
            for r in &results {
                if results.len() > 1 {
                    print(&format!("setting {}:\n", r.setting.name()));
                }
                print(&report::summary(r));
            }
            let report = if results.len() > 1 {
                a.out.join("SETTING").join("report.md")
            } else {
                a.out.join("report.md")
            };
            print(&format!("report: {}\n", report.display()));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
