//! Stage 5: [`Results`] → the markdown report and the programs beside it (the learned
//! affordance model, the concept models, one planning program).

use super::affordance::ACTIONS;
use super::concept_model;
use super::concepts;
use super::planner::{self, PLACED_CM};
use super::program;
use super::Results;
use std::fmt::Write;
use std::path::Path;
use tablog_sim::perception::SECTOR_NAMES;

fn pct(n: usize, of: usize) -> String {
    if of == 0 {
        "–".into()
    } else {
        format!("{:.0}%", 100.0 * n as f64 / of as f64)
    }
}

/// The concept models as one program (shared rules first).
pub fn concept_program(r: &Results) -> String {
    let mut p = String::from(
        "% Concept models learned from the demonstrations (tablog experiment placement).\n",
    );
    p.push_str(&concept_model::program(
        &r.concept_models,
        &r.interactions,
        r.setting,
    ));
    p
}

/// The report's markdown.
pub fn markdown(r: &Results) -> String {
    let mut out = String::new();
    write_times(&mut out, r);
    write_affordance(&mut out, r);
    write_concepts(&mut out, r);
    write_recognition(&mut out, r);
    write_planning(&mut out, r);
    out
}

/// The title and the time of each stage.
fn write_times(out: &mut String, r: &Results) {
    let total: f64 = r.stage_times.iter().map(|(_, t)| t.as_secs_f64()).sum();
    let _ = writeln!(out, "# Placement experiment (seed {})\n", r.options_seed);
    let _ = writeln!(out, "Reproduces Moldovan et al. (learn affordances, recognise demonstrated concepts, plan with DTProbLog) on tablog's simulated tabletop. Total time {total:.1} s:");
    for (name, t) in &r.stage_times {
        let _ = writeln!(out, "- {name}: {:.2} s", t.as_secs_f64());
    }
}

/// Section 1: the learned model and its confusion matrix on the held-out trials.
fn write_affordance(out: &mut String, r: &Results) {
    let a = &r.accuracy;
    let _ = writeln!(out, "\n## 1. Affordance model\n");
    let _ = writeln!(out, "Learned by `tablog lfi` from {} exploration trials ({} parameters, {} EM iterations, log-likelihood {:.1}); the program is `affordance_learned.pl`.\n", r.model.examples, r.model.parameters, r.model.iterations, r.model.log_likelihood);
    let _ = writeln!(out, "Single-action prediction argmax_A P(A | O, E) on {} held-out trials: **{} correct ({})**; the paper: 58%. With the main object's displacement direction withheld: {} ({}).\n", a.total, a.correct, pct(a.correct, a.total), a.correct_without_main_direction, pct(a.correct_without_main_direction, a.total));
    let _ = writeln!(
        out,
        "| true \\ predicted | tap | push | grasp | impossible |\n|---|---|---|---|---|"
    );
    for (i, row) in a.confusion.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            ACTIONS[i], row[0], row[1], row[2], row[3]
        );
    }
}

/// Section 2: each concept's agreed preconditions and its postconditions.
fn write_concepts(out: &mut String, r: &Results) {
    let _ = writeln!(out, "\n## 2. Concepts and their models\n");
    let _ = writeln!(out, "Each concept was demonstrated {} times (shapes varied, positions jittered by up to {} cm, nextTo against an object 11 and 9 cm ahead in turn, action noise on). Preconditions are the properties equal in all demonstrations; postconditions the demonstrated effects (the table shows the distribution of the final relation of O2 seen from O1: distance cluster, orientation sector). The rules are in `concepts.pl`.\n", r.concept_models.first().map_or(0, |m| m.demos), super::concepts::JITTER_CM);
    let _ = writeln!(
        out,
        "| concept | what it does | preconditions | postconditions |\n|---|---|---|---|"
    );
    for m in &r.concept_models {
        let mut parts = Vec::new();
        if let Some(d) = m.pre_dist {
            parts.push(format!("relDist {d}"));
        }
        if let Some(o) = m.pre_ori {
            parts.push(format!("relOri {o} ({})", SECTOR_NAMES[usize::from(o - 1)]));
        }
        let pre = if parts.is_empty() {
            "none agreed".to_string()
        } else {
            parts.join(", ")
        };
        let post: Vec<String> = m
            .post
            .iter()
            .map(|((d, o), p)| format!("{p:.1}: ({d}, {o})"))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {pre} | {} |",
            m.concept.name(),
            m.concept.description(),
            post.join(", ")
        );
    }
}

/// Section 3: the basic action recognised for each step of each concept.
fn write_recognition(out: &mut String, r: &Results) {
    let recognised: usize = r.recognition.iter().map(|x| x.correct()).sum();
    let steps: usize = r.recognition.iter().map(|x| x.steps.len()).sum();
    let _ = writeln!(out, "\n## 3. Recognised basic actions\n");
    let _ = writeln!(out, "argmax_A Π_i ((1 − ε) P(A | O_t^i, E_t^i) + ε/3) over the demonstrations of each step (ε = {:.3}, the model's held-out error rate: a demonstration may be an outlier), the acting object read off the displacements: **{recognised} of {steps} right** (the paper: 9 of 10).\n", r.accuracy.error_rate());
    let _ = writeln!(out, "| concept | step | demonstrated | recognised | ln-scores tap / push / grasp |\n|---|---|---|---|---|");
    for x in &r.recognition {
        for (t, s) in x.steps.iter().enumerate() {
            let rec = s
                .recognised
                .map_or("?".to_string(), |a| format!("{a}(O{})", s.actor + 1));
            let scores: Vec<String> = s
                .log_scores
                .iter()
                .map(|v| format!("{v:.1}").replace("-0.0", "0.0"))
                .collect();
            let _ = writeln!(
                out,
                "| {} | {} | {}(O{}) | {rec} | {} |",
                x.concept.name(),
                t + 1,
                s.truth,
                s.true_actor + 1,
                scores.join(" / ")
            );
        }
    }
}

/// Section 4: the valid sequences, then Table I and the runs for each lookahead.
fn write_planning(out: &mut String, r: &Results) {
    let e = &r.evaluation;
    let _ = writeln!(out, "\n## 4. Planning\n");
    let _ = writeln!(out, "Initial scene: {}. Valid sequences of three concepts (two of them bringing in an object, the last one the fourth): **{}** (the paper: 10), executed in turn with random shapes to make {} goal configurations:\n", planner::INITIAL.iter().map(|(n, [x, y])| format!("{n} at ({x}, {y}) cm")).collect::<Vec<_>>().join(", "), e.valid_sequences.len(), e.goals.len());
    for s in &e.valid_sequences {
        let _ = writeln!(
            out,
            "- {}",
            s.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(" → ")
        );
    }
    let horizons: Vec<usize> = {
        let mut h: Vec<usize> = e.runs.iter().map(|x| x.horizon).collect();
        h.dedup();
        h
    };
    for h in horizons {
        write_table_one(out, e, h);
    }
}

/// Table I for lookahead `h` (or the replayed sequences), its statistics and its runs.
fn write_table_one(out: &mut String, e: &planner::Evaluation, h: usize) {
    let runs: Vec<&planner::Run> = e.runs.iter().filter(|x| x.horizon == h).collect();
    let n = runs.len();
    let who = match h {
        planner::REPLAY_HORIZON => "none, the generating sequence replayed with the recognised actions (the most a planner could reach under execution noise)".to_string(),
        1 => "one concept, the paper's planner".to_string(),
        _ => format!("{h} concepts"),
    };
    let _ = writeln!(out, "\n### Table I, lookahead {who}: objects misplaced (more than {PLACED_CM} cm from the goal) over {n} runs\n");
    let paper = [11, 4, 5, 0, 0];
    let _ = writeln!(
        out,
        "| misplaced | runs | % | paper (of 20) |\n|---|---|---|---|"
    );
    for (k, in_paper) in paper.iter().enumerate() {
        let c = runs.iter().filter(|x| x.misplaced() == k).count();
        let _ = writeln!(out, "| {k} | {c} | {} | {in_paper} |", pct(c, n));
    }
    let successes: Vec<&&planner::Run> = runs.iter().filter(|x| x.misplaced() == 0).collect();
    let reused = successes
        .iter()
        .filter(|x| x.plan == e.goals[x.goal].sequence)
        .count();
    let mut lengths: Vec<usize> = runs.iter().map(|x| x.plan.len()).collect();
    lengths.sort_unstable();
    let times: Vec<f64> = runs
        .iter()
        .flat_map(|x| x.step_times.iter().map(|t| t.as_secs_f64() * 1000.0))
        .collect();
    let mean = if times.is_empty() {
        0.0
    } else {
        times.iter().sum::<f64>() / times.len() as f64
    };
    let max = times.iter().copied().fold(0.0, f64::max);
    if h == planner::REPLAY_HORIZON {
        let _ = writeln!(out, "\nNo planning: each goal's own sequence is executed again from the initial scene (new execution noise), so a miss here is one that no choice of concepts avoids.\n");
    } else {
        let _ = writeln!(out, "\nSuccessful runs that reused the generating plan: {reused} of {} (the paper: 3 of 11). Plan lengths: {} to {} concepts (the generating plans have 3). Time per planning step (write the program, ground, compile, exact MEU): mean {mean:.1} ms, max {max:.1} ms.\n", successes.len(), lengths.first().unwrap_or(&0), lengths.last().unwrap_or(&0));
    }
    let _ = writeln!(out, "| run | goal sequence | planned and executed | misplaced | distance to target (cm) |\n|---|---|---|---|---|");
    for run in &runs {
        let g = &e.goals[run.goal];
        let errs: Vec<String> = run
            .errors
            .iter()
            .map(|d| d.map_or("absent".into(), |d| format!("{d:.1}")))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} |",
            run.goal + 1,
            g.sequence
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(" "),
            run.plan
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(" "),
            run.misplaced(),
            errs.join(", ")
        );
    }
}

/// Writes `report.md`, `affordance_learned.pl`, `concepts.pl` and `planning_example.pl`.
pub fn write(r: &Results, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("report.md"), markdown(r))?;
    std::fs::write(dir.join("affordance_learned.pl"), &r.model.text)?;
    std::fs::write(dir.join("concepts.pl"), concept_program(r))?;
    if let Some(g) = r.evaluation.goals.first() {
        std::fs::write(
            dir.join("planning_example.pl"),
            program::planning_program(
                &r.concept_models,
                &r.interactions,
                r.setting,
                &concepts::perceive(&g.initial, &r.noise, 0),
                &g.seen,
                &g.shapes,
                2,
            ),
        )?;
    }
    Ok(())
}

/// The few lines printed on stdout.
pub fn summary(r: &Results) -> String {
    let mut out = String::new();
    let a = &r.accuracy;
    let recognised: usize = r.recognition.iter().map(|x| x.correct()).sum();
    let steps: usize = r.recognition.iter().map(|x| x.steps.len()).sum();
    let e = &r.evaluation;

    let _ = writeln!(
        out,
        "affordance model: {}/{} held-out actions predicted ({})",
        a.correct,
        a.total,
        pct(a.correct, a.total)
    );
    let _ = writeln!(
        out,
        "  without the main object's displacement direction: {}/{} ({})",
        a.correct_without_main_direction,
        a.total,
        pct(a.correct_without_main_direction, a.total)
    );
    let _ = writeln!(out, "recognised basic actions: {recognised}/{steps}");
    let _ = writeln!(
        out,
        "valid concept sequences: {}, goals: {}",
        e.valid_sequences.len(),
        e.goals.len()
    );
    for h in 0..=e.runs.iter().map(|x| x.horizon).max().unwrap_or(0) {
        let runs: Vec<&super::planner::Run> = e.runs.iter().filter(|x| x.horizon == h).collect();
        if runs.is_empty() {
            continue;
        }
        let who = if h == super::planner::REPLAY_HORIZON {
            "replayed generating sequence".to_string()
        } else {
            format!("lookahead {h}")
        };
        let placed = runs.iter().filter(|x| x.misplaced() == 0).count();
        let misplaced: Vec<String> = (0..=4)
            .map(|k| {
                runs.iter()
                    .filter(|x| x.misplaced() == k)
                    .count()
                    .to_string()
            })
            .collect();
        let _ = writeln!(
            out,
            "{who}: runs with every object placed {placed}/{} ({}); by misplaced 0-4: {}",
            runs.len(),
            pct(placed, runs.len()),
            misplaced.join(" / ")
        );
    }
    out
}
