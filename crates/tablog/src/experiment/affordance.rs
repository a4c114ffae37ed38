//! Stage 1: exploration trials → the learned affordance model (a ProbLog program) → its
//! single-action prediction accuracy on held-out trials.
//!
//! The model is `examples/affordance_model.pl` with every `t(_)` learned by [`tablog_core::lfi::learn`]
//! from one interpretation per trial (properties O, the action, effects E; all observed). A
//! prediction is argmax_A P(handMotion(main, sec, A) | O, E), computed by the ordinary
//! pipeline on the learned program with O and E as evidence.

use super::ExperimentError;
use std::fmt::Write;
use std::path::Path;
use tablog_core::diagnostics::ErrorClass;
use tablog_core::lfi::{self, examples::Example, LfiOptions};
use tablog_core::session::Session;
use tablog_sim::explore::{self, Trial};
use tablog_sim::perception::{Effects, Percepts};
use tablog_sim::Shape;

/// The model before learning.
pub const TEMPLATE: &str = include_str!("../../../../examples/affordance_model.pl");

/// The robot's basic actions, in the order of every score array.
pub const ACTIONS: [&str; 3] = ["tap", "push", "grasp"];

/// Index of a verb in [`ACTIONS`].
pub fn action_index(verb: &str) -> Option<usize> {
    ACTIONS.iter().position(|a| *a == verb)
}

/// Runs `train + test` exploration trials (over all cores; trial `i` depends only on the
/// seed and `i`, so the trials are those of a serial run), split into the training and the
/// held-out set.
pub fn explore(
    seed: u64,
    train: usize,
    test: usize,
) -> Result<(Vec<Trial>, Vec<Trial>), ExperimentError> {
    let options = explore::Options {
        seed,
        trials: train + test,
        action_noise: 1.0,
        sensor_sigma_cm: 0.0,
    };
    let mut trials = explore::run(&options).map_err(ExperimentError::sim("exploration"))?;
    let test_set = trials.split_off(train);
    Ok((trials, test_set))
}

/// The observed atoms O and E of one action on object `main` with secondary object `sec`
/// (indices into the percepts before the action and into the effects).
pub fn observation(
    before: &Percepts,
    effects: &Effects,
    main: usize,
    sec: usize,
) -> Vec<(String, bool)> {
    let mut out = Vec::new();
    for (role, i) in [("main", main), ("sec", sec)] {
        for s in Shape::ALL {
            out.push((
                format!("shape({role},{})", s.name()),
                before.objects[i].shape == s,
            ));
        }
    }
    let (d, r) = (before.rel_dist(main, sec), before.rel_ori(main, sec));
    out.extend((1..=4).map(|k| (format!("initRelDist(main,sec,{k})"), d == k)));
    out.extend((1..=8).map(|k| (format!("initRelOri(main,sec,{k})"), r == k)));
    out.push(("touching(main,sec)".into(), before.touches(main, sec)));
    for (role, i) in [("main", main), ("sec", sec)] {
        let disp = effects.disp[i];
        out.extend((1..=4).map(|k| (format!("dispMag({role},{k})"), disp.mag == k)));
        out.extend((1..=8).map(|k| (format!("dispOri({role},{k})"), disp.ori == Some(k))));
    }
    out.push(("contact(main,sec)".into(), effects.contact(main, sec)));
    out
}

fn example(t: &Trial) -> Example {
    let mut atoms = observation(&t.before, &t.effects, 0, 1);
    atoms.extend(
        ACTIONS
            .iter()
            .map(|a| (format!("handMotion(main,sec,{a})"), t.action.verb() == *a)),
    );
    Example::new(atoms)
}

/// The learned affordance model, loaded and ready to answer queries.
#[derive(Clone)]
pub struct Model {
    /// The learned program's text (the template with numbers in place of `t(_)`).
    pub text: String,
    pub parameters: usize,
    pub log_likelihood: f64,
    pub iterations: usize,
    pub examples: usize,
    session: Session,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("parameters", &self.parameters)
            .field("log_likelihood", &self.log_likelihood)
            .finish_non_exhaustive()
    }
}

/// Learns the model's parameters from the training trials (ProbLog's EM, at most 50 rounds).
pub fn learn(train: &[Trial], seed: u64) -> Result<Model, ExperimentError> {
    let mut template = crate::session();
    template
        .load_source("affordance_model.pl", TEMPLATE, Path::new("."))
        .map_err(|d| ExperimentError::inference("learning", &template.sources, &d))?;
    let file = template
        .asts
        .last()
        .map(|(f, _)| *f)
        .expect("the template was just loaded");
    let examples: Vec<Example> = train.iter().map(example).collect();
    let options = LfiOptions {
        max_iter: 50,
        seed,
        compile: super::reproducible().compile,
        ..Default::default()
    };
    let learned = lfi::learn(&template, file, &examples, &options)
        .map_err(|d| ExperimentError::inference("learning", &template.sources, &d))?;
    let text = lfi::model_text::learned_program(TEMPLATE, file, &learned);
    Model::from_text(
        text,
        learned.named().len(),
        learned.log_likelihood,
        learned.iterations,
        examples.len(),
    )
}

impl Model {
    /// A model from a learned program's text.
    pub fn from_text(
        text: String,
        parameters: usize,
        log_likelihood: f64,
        iterations: usize,
        examples: usize,
    ) -> Result<Model, ExperimentError> {
        let mut session = crate::session();
        session
            .load_source("affordance_learned.pl", &text, Path::new("."))
            .map_err(|d| {
                ExperimentError::inference("loading the learned model", &session.sources, &d)
            })?;
        Ok(Model {
            text,
            parameters,
            log_likelihood,
            iterations,
            examples,
            session,
        })
    }

    /// P(A | O, E) for each action of [`ACTIONS`]; all zero when the model finds the
    /// observation impossible (an effect never seen in that situation).
    pub fn posterior(&self, observed: &[(String, bool)]) -> Result<[f64; 3], ExperimentError> {
        let mut text = String::new();
        for (atom, value) in observed {
            let _ = writeln!(text, "evidence({atom}, {value}).");
        }
        for a in ACTIONS {
            let _ = writeln!(text, "query(handMotion(main,sec,{a})).");
        }
        let mut session = self
            .session
            .with_facts("observation", &text)
            .map_err(|d| ExperimentError::inference("recognition", &self.session.sources, &d))?;
        let answers = match session.probabilities(&super::reproducible()) {
            Ok(a) => a,
            Err(d)
                if d.iter()
                    .all(|x| x.class == ErrorClass::InconsistentEvidenceError) =>
            {
                return Ok([0.0; 3])
            }
            Err(d) => {
                return Err(ExperimentError::inference(
                    "recognition",
                    &session.sources,
                    &d,
                ))
            }
        };
        let mut out = [0.0; 3];
        for answer in answers.results {
            let t = &answer.term;
            let [main, sec, action] = t.args() else {
                continue;
            };
            let (main, sec) = (main.as_atom(), sec.as_atom());
            if t.is_functor("handMotion", 3) && main == Some("main") && sec == Some("sec") {
                if let Some(i) = action.as_atom().and_then(action_index) {
                    out[i] = answer.probability;
                }
            }
        }
        Ok(out)
    }
}

/// The index of the largest score (the first on ties), `None` when all are zero.
pub fn argmax(scores: &[f64; 3]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, s) in scores.iter().enumerate() {
        if *s > 0.0 && best.is_none_or(|b| *s > scores[b]) {
            best = Some(i);
        }
    }
    best
}

/// Single-action prediction on held-out trials.
#[derive(Clone, Debug, Default)]
pub struct Accuracy {
    pub correct: usize,
    pub total: usize,
    /// `confusion[true][predicted]`; column 3 counts observations the model found impossible.
    pub confusion: [[usize; 4]; 3],
}

/// argmax_A P(A | O, E) against the true action of every test trial.
pub fn accuracy(model: &Model, test: &[Trial]) -> Result<Accuracy, ExperimentError> {
    let mut acc = Accuracy {
        total: test.len(),
        ..Default::default()
    };
    for t in test {
        let truth =
            action_index(t.action.verb()).expect("exploration uses the three basic actions");
        let predicted = argmax(&model.posterior(&observation(&t.before, &t.effects, 0, 1))?);
        acc.confusion[truth][predicted.unwrap_or(3)] += 1;
        acc.correct += usize::from(predicted == Some(truth));
    }
    Ok(acc)
}

/// What the affordance model and the exploration data say about objects that get hit.
#[derive(Clone, Debug, Default)]
pub struct Interactions {
    /// `(action, relDist, relOri, P(the secondary object moves))` from the learned model.
    pub p_move: Vec<(&'static str, u8, u8, f64)>,
    /// Mean displacement (cm) of a secondary object that moved, per action.
    pub push_shift: Vec<(&'static str, [f64; 2])>,
}

impl Interactions {
    /// The `p_move/4` and `push_shift/3` facts of the planning program.
    pub fn facts(&self) -> String {
        let mut out = String::from("% From the learned affordance model: P(a secondary object moves | A, relDist, relOri).\n");
        for (a, d, r, p) in &self.p_move {
            let _ = writeln!(out, "p_move({a}, {d}, {r}, {p:.6}).");
        }
        out.push_str("% From the exploration data: how far a secondary object that moved went.\n");
        for (a, [x, y]) in &self.push_shift {
            let _ = writeln!(out, "push_shift({a}, {x:.2}, {y:.2}).");
        }
        out
    }
}

/// The affordance model's view of bystanders for the planner: P(a secondary object moves | A,
/// relDist, relOri) for every combination (from the learned program), and the mean
/// displacement of secondary objects that moved under each action (from the training trials).
pub fn interactions(model: &Model, train: &[Trial]) -> Result<Interactions, ExperimentError> {
    let mut p_move = Vec::new();
    for a in ACTIONS {
        for d in 1..=4u8 {
            for r in 1..=8u8 {
                let text = format!(
                    "evidence(handMotion(main,sec,{a}), true). evidence(initRelDist(main,sec,{d}), true). evidence(initRelOri(main,sec,{r}), true).\nquery(dispMag(sec,1)).\n"
                );
                let mut session = model
                    .session
                    .with_facts("interaction", &text)
                    .map_err(|e| {
                        ExperimentError::inference("interactions", &model.session.sources, &e)
                    })?;
                // A situation the exploration never produced (impossible under the model)
                // gives no reason to expect a bystander to move.
                let still = match session.probabilities(&super::reproducible()) {
                    Ok(answers) => answers.results.first().map_or(1.0, |a| a.probability),
                    Err(d)
                        if d.iter()
                            .all(|x| x.class == ErrorClass::InconsistentEvidenceError) =>
                    {
                        1.0
                    }
                    Err(d) => {
                        return Err(ExperimentError::inference(
                            "interactions",
                            &session.sources,
                            &d,
                        ))
                    }
                };
                p_move.push((a, d, r, ((1.0 - still) * 1e9).round() / 1e9));
            }
        }
    }
    let mut push_shift = Vec::new();
    for a in ACTIONS {
        let moved: Vec<nalgebra::Vector2<f64>> = train
            .iter()
            .filter(|t| t.action.verb() == a && t.effects.disp[1].mag > 1)
            .map(|t| t.effects.disp[1].delta)
            .collect();
        let n = moved.len().max(1) as f64;
        let mean = moved
            .iter()
            .fold(nalgebra::Vector2::zeros(), |acc, v| acc + v)
            / n;
        push_shift.push((a, [mean.x, mean.y]));
    }
    Ok(Interactions { p_move, push_shift })
}
