//! Many seeds: a seed range × settings → one [`Results`] per (seed, setting) → a summary table
//! (per-seed Table I rows, then the mean and standard deviation of every column).
//!
//! The seeds run over all cores (rayon; each seed's own stages use the same pool), and are
//! collected in seed order, so a sweep's summary is the same as the seeds' serial runs.

use super::planner::{Run, REPLAY_HORIZON};
use super::{placement_all, ExperimentError, Options, Results, Setting};
use std::fmt::Write;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The results of every seed of `seeds`, each with every setting; progress on stderr when
/// `progress`.
pub fn run(
    options: &Options,
    seeds: std::ops::RangeInclusive<u64>,
    settings: &[Setting],
    progress: bool,
) -> Vec<(u64, Result<Vec<Results>, ExperimentError>)> {
    use rayon::prelude::*;
    let seeds: Vec<u64> = seeds.collect();
    let done = AtomicUsize::new(0);
    let total = seeds.len();
    seeds
        .par_iter()
        .map(|&seed| {
            let options = Options {
                seed,
                verbose: false,
                ..options.clone()
            };
            let result = placement_all(&options, settings);
            let k = done.fetch_add(1, Ordering::Relaxed) + 1;
            if progress {
                let what = match &result {
                    Ok(all) => all
                        .iter()
                        .map(|r| {
                            format!(
                                "{} lookahead 1 placed {}",
                                r.setting.name(),
                                placed(&runs_of(r, 1))
                            )
                        })
                        .collect::<Vec<_>>()
                        .join(", "),
                    Err(e) => format!("failed: {e}"),
                };
                eprintln!("[experiment] seed {seed} done ({k}/{total}): {what}");
            }
            (seed, result)
        })
        .collect()
}

fn runs_of(r: &Results, horizon: usize) -> Vec<&Run> {
    r.evaluation
        .runs
        .iter()
        .filter(|x| x.horizon == horizon)
        .collect()
}

fn placed(runs: &[&Run]) -> String {
    format!(
        "{}/{}",
        runs.iter().filter(|x| x.misplaced() == 0).count(),
        runs.len()
    )
}

/// One row of the summary: a seed's numbers (shares in %).
struct Row {
    seed: u64,
    /// Single-action prediction (with all effects and without the main object's direction),
    /// recognised basic actions, valid sequences, then per horizon
    /// the share of runs with every object placed (true places) and as the robot saw it.
    values: Vec<f64>,
}

fn share(runs: &[&Run], count: impl Fn(&Run) -> usize) -> f64 {
    if runs.is_empty() {
        return 0.0;
    }
    100.0 * runs.iter().filter(|x| count(x) == 0).count() as f64 / runs.len() as f64
}

fn row(r: &Results, horizons: &[usize]) -> Row {
    let a = &r.accuracy;
    let mut values = vec![
        100.0 * a.correct as f64 / a.total.max(1) as f64,
        100.0 * a.correct_without_main_direction as f64 / a.total.max(1) as f64,
        r.recognition.iter().map(|x| x.correct()).sum::<usize>() as f64,
        r.evaluation.valid_sequences.len() as f64,
    ];
    for &h in horizons {
        let runs = runs_of(r, h);
        values.push(share(&runs, Run::misplaced));
        values.push(share(&runs, Run::misplaced_seen));
    }
    Row {
        seed: r.options_seed,
        values,
    }
}

/// Mean and sample standard deviation.
fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    if values.is_empty() {
        return (0.0, 0.0);
    }
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

/// The summary's markdown: one table per setting.
pub fn markdown(
    results: &[(u64, Result<Vec<Results>, ExperimentError>)],
    options: &Options,
) -> String {
    let mut out = String::new();
    let seeds: Vec<u64> = results.iter().map(|(s, _)| *s).collect();
    let _ = writeln!(
        out,
        "# Placement experiment over seeds {}-{}\n",
        seeds.first().copied().unwrap_or(0),
        seeds.last().copied().unwrap_or(0)
    );
    let _ = writeln!(
        out,
        "Perception noise σ = {} cm, arm noise scale {}, {} goals per seed, {} demonstrations per concept. Shares are of runs with every object within 5 cm of its target, on the true places (`placed`) and as the robot perceives the final scene and the goal (`seen`). Each seed's full report is `seed_N/SETTING/report.md`.\n",
        options.noise.perception_cm, options.noise.action, options.goals, options.demos
    );
    for (seed, r) in results {
        if let Err(e) = r {
            let _ = writeln!(out, "- seed {seed} failed: {e}");
        }
    }
    let mut horizons = vec![REPLAY_HORIZON];
    horizons.extend(options.horizons.iter().copied());
    let settings: Vec<Setting> = results
        .iter()
        .find_map(|(_, r)| r.as_ref().ok())
        .map(|all| all.iter().map(|r| r.setting).collect())
        .unwrap_or_default();
    for (k, setting) in settings.iter().enumerate() {
        let rows: Vec<Row> = results
            .iter()
            .filter_map(|(_, r)| r.as_ref().ok())
            .filter_map(|all| all.get(k))
            .map(|r| row(r, &horizons))
            .collect();
        let _ = writeln!(out, "\n## Setting `{}`\n", setting.name());
        let mut header = vec![
            "seed".to_string(),
            "prediction %".into(),
            "without main direction %".into(),
            "recognised /10".into(),
            "valid sequences".into(),
        ];
        for &h in &horizons {
            let who = if h == REPLAY_HORIZON {
                "replay".to_string()
            } else {
                format!("lookahead {h}")
            };
            header.push(format!("{who} placed %"));
            header.push(format!("{who} seen %"));
        }
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(header.len()));
        for r in &rows {
            let cells: Vec<String> = r.values.iter().map(|v| format!("{v:.0}")).collect();
            let _ = writeln!(out, "| {} | {} |", r.seed, cells.join(" | "));
        }
        let columns = header.len() - 1;
        let stats: Vec<(f64, f64)> = (0..columns)
            .map(|c| mean_sd(&rows.iter().map(|r| r.values[c]).collect::<Vec<_>>()))
            .collect();
        let mean_row: Vec<String> = stats.iter().map(|(m, _)| format!("**{m:.1}**")).collect();
        let sd_row: Vec<String> = stats.iter().map(|(_, sd)| format!("{sd:.1}")).collect();
        for (label, cells) in [("**mean**", mean_row), ("sd", sd_row)] {
            let _ = writeln!(out, "| {label} | {} |", cells.join(" | "));
        }
        let _ = writeln!(out, "\nThe paper: prediction 58%, recognised 9/10, 10 valid sequences, lookahead 1 placed 55%.");
    }
    out
}
