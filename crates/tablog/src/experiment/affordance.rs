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

/// Runs `train + test` exploration trials under the robot's `noise` (over all cores; trial `i` depends only on the
/// seed and `i`, so the trials are those of a serial run), split into the training and the
/// held-out set.
pub fn explore(
    seed: u64,
    train: usize,
    test: usize,
    noise: &super::Noise,
) -> Result<(Vec<Trial>, Vec<Trial>), ExperimentError> {
    let options = explore::Options {
        seed,
        trials: train + test,
        action_noise: noise.action,
        sensor_sigma_cm: noise.perception_cm,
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
        let mut evidence = String::new();
        for (atom, value) in observed {
            let _ = writeln!(evidence, "evidence({atom}, {value}).");
        }
        let queries = ACTIONS.map(|a| format!("handMotion(main,sec,{a})"));
        let mut out = [0.0; 3];
        if let Some(ps) = ask(self, "recognition", &evidence, &queries)? {
            out.copy_from_slice(&ps);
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
    /// The ablation: actions predicted right when the main object's displacement direction
    /// (`dispOri(main, _)`) is withheld from the evidence.
    pub correct_without_main_direction: usize,
}

impl Accuracy {
    /// The share of held-out trials whose action the model got wrong (0 without trials).
    pub fn error_rate(&self) -> f64 {
        if self.total == 0 {
            return 0.0;
        }
        1.0 - self.correct as f64 / self.total as f64
    }
}

/// argmax_A P(A | O, E) against the true action of every test trial, with all of E and with
/// the main object's displacement direction withheld.
pub fn accuracy(model: &Model, test: &[Trial]) -> Result<Accuracy, ExperimentError> {
    let mut acc = Accuracy {
        total: test.len(),
        ..Default::default()
    };
    for t in test {
        let truth =
            action_index(t.action.verb()).expect("exploration uses the three basic actions");
        let observed = observation(&t.before, &t.effects, 0, 1);
        let predicted = argmax(&model.posterior(&observed)?);
        acc.confusion[truth][predicted.unwrap_or(3)] += 1;
        acc.correct += usize::from(predicted == Some(truth));
        let withheld: Vec<(String, bool)> = observed
            .into_iter()
            .filter(|(atom, _)| !atom.starts_with("dispOri(main,"))
            .collect();
        let predicted = argmax(&model.posterior(&withheld)?);
        acc.correct_without_main_direction += usize::from(predicted == Some(truth));
    }
    Ok(acc)
}

/// What the affordance model and the exploration data say about objects that get hit, and
/// what a discretised relation or displacement typically is in centimetres.
#[derive(Clone, Debug, Default)]
pub struct Interactions {
    /// `(action, relDist, relOri, P(the secondary object moves))` from the learned model.
    pub p_move: Vec<(&'static str, u8, u8, f64)>,
    /// Mean displacement (cm) of a secondary object that moved, per action (metric setting).
    pub push_shift: Vec<(&'static str, [f64; 2])>,
    /// `(action, relDist, relOri, dispMag, P(dispMag(sec) = dispMag))` for dispMag 2..4, from
    /// the learned model (paper setting).
    pub p_disp_mag: Vec<(&'static str, u8, u8, u8, f64)>,
    /// `(action, dispOri, P(dispOri(sec) = dispOri | it moved))`, from the learned model.
    pub p_disp_ori: Vec<(&'static str, u8, f64)>,
    /// Prototype of each relation cell `(relDist, relOri)`: the mean offset (cm) of the
    /// secondary object from the main one over the exploration trials in that cell.
    pub rel_proto: Vec<(u8, u8, [f64; 2])>,
    /// Prototype of each displacement cell `(dispMag, dispOri)`: the mean displacement (cm) of
    /// the objects of the exploration trials that moved into that cell.
    pub disp_proto: Vec<(u8, u8, [f64; 2])>,
    /// The camera's false-alarm rate for a move ([`false_move_rate`]), taken out of every
    /// probability that a bystander is hit.
    pub false_move: f64,
}

/// The smallest displacement cluster that counts as a bystander being hit: 3, a move of 3 cm
/// or more. Two readings with a centimetre of perception noise each differ by 1.4 cm per axis,
/// so cluster 2 (1 to 3 cm) is mostly the camera's noise: with it counted, every bystander
/// was "hit" with probability about 0.8 and moved by a random average (seed 1, development).
pub const HIT_MIN_MAG: u8 = 3;
/// The smallest displacement (cm) in cluster [`HIT_MIN_MAG`] (`perception::disp_mag_cluster`).
const HIT_MIN_CM: f64 = 3.0;

/// How often the camera reports a resting object as moved by [`HIT_MIN_CM`] or more: its
/// false-alarm rate. Two readings with Gaussian noise of σ per axis differ by a Gaussian of
/// σ√2 per axis, whose length is Rayleigh distributed: P(|d| ≥ r) = exp(−r² / 4σ²)
/// (0.105 at σ = 1 cm, 0 without noise).
pub fn false_move_rate(sigma_cm: f64) -> f64 {
    if sigma_cm <= 0.0 {
        return 0.0;
    }
    (-(HIT_MIN_CM * HIT_MIN_CM) / (4.0 * sigma_cm * sigma_cm)).exp()
}

/// The probability that an object really moved, from the probability `observed` that the
/// camera saw it move ([`HIT_MIN_CM`] or more) and the camera's false-alarm rate
/// `false_move`: observed = p + (1 − p) · false_move, solved for p (clamped to [0, 1]). The
/// learned model is fitted to readings, so without this every bystander on the table, however
/// far, would be "hit" by every action with about the false-alarm rate.
pub fn true_move_probability(observed: f64, false_move: f64) -> f64 {
    if false_move >= 1.0 {
        return 0.0;
    }
    ((observed - false_move) / (1.0 - false_move)).clamp(0.0, 1.0)
}

/// What a basic action does to a bystander in one relation, by the learned model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitEffect {
    pub action: &'static str,
    pub rel_dist: u8,
    pub rel_ori: u8,
    /// P(dispMag(sec) ≥ [`HIT_MIN_MAG`] | A, relDist, relOri), the camera's false alarms taken
    /// out ([`true_move_probability`]).
    pub p_moved: f64,
    /// E[displacement | moved] (cm): Σ_{M ≥ HIT_MIN_MAG, S} P(M | A, relDist, relOri) P(S | A,
    /// moved) · prototype(M, S) / P(moved).
    pub shift: [f64; 2],
}

impl Interactions {
    /// The relation and displacement prototypes (`rel_proto/4`, `disp_proto/4`) of the paper
    /// setting.
    pub fn prototype_facts(&self) -> String {
        let mut out = String::from("% From the exploration data: the mean offset (cm) of each relation cell, and the\n% mean displacement of each displacement cell (a relation's place, for reading the others).\n");
        for (d, r, [x, y]) in &self.rel_proto {
            let _ = writeln!(out, "rel_proto({d}, {r}, {x:.2}, {y:.2}).");
        }
        for (m, o, [x, y]) in &self.disp_proto {
            let _ = writeln!(out, "disp_proto({m}, {o}, {x:.2}, {y:.2}).");
        }
        out.push_str("% From the learned affordance model: hit_effect(A, relDist, relOri, P(moved), E[DX, DY | moved]).\n");
        for h in self.hit_effects() {
            if h.p_moved >= PRINTED_ZERO {
                let _ = writeln!(
                    out,
                    "hit_effect({}, {}, {}, {:.6}, {:.2}, {:.2}).",
                    h.action, h.rel_dist, h.rel_ori, h.p_moved, h.shift[0], h.shift[1]
                );
            }
        }
        out
    }

    /// The learned model's effect on a bystander for every (action, relDist, relOri) the
    /// model finds possible.
    pub fn hit_effects(&self) -> Vec<HitEffect> {
        let mut out = Vec::new();
        for a in ACTIONS {
            for d in 1..=4u8 {
                for r in 1..=8u8 {
                    let mags: Vec<(u8, f64)> = self
                        .p_disp_mag
                        .iter()
                        .filter(|x| (x.0, x.1, x.2) == (a, d, r) && x.3 >= HIT_MIN_MAG)
                        .map(|x| (x.3, x.4))
                        .collect();
                    if mags.is_empty() {
                        continue;
                    }
                    let seen_moved: f64 = mags.iter().map(|(_, p)| p).sum();
                    let mut shift = [0.0; 2];
                    for (m, pm) in &mags {
                        for (_, s, ps) in self.p_disp_ori.iter().filter(|x| x.0 == a) {
                            if let Some((_, _, v)) =
                                self.disp_proto.iter().find(|x| (x.0, x.1) == (*m, *s))
                            {
                                shift[0] += pm * ps * v[0];
                                shift[1] += pm * ps * v[1];
                            }
                        }
                    }
                    if seen_moved > 0.0 {
                        shift = [shift[0] / seen_moved, shift[1] / seen_moved];
                    }
                    let p_moved = true_move_probability(seen_moved, self.false_move);
                    out.push(HitEffect {
                        action: a,
                        rel_dist: d,
                        rel_ori: r,
                        p_moved: (p_moved * 1e9).round() / 1e9,
                        shift,
                    });
                }
            }
        }
        out
    }

    /// The `p_move/4` and `push_shift/3` facts of the planning program.
    pub fn facts(&self) -> String {
        let mut out = String::from("% From the learned affordance model: P(a secondary object moves 3 cm or more | A, relDist, relOri),\n% the camera's false alarms taken out; cells where it is 0 are left out (a clause of probability 0\n% never fires, but its ground instances would still multiply the predicted places).\n");
        for (a, d, r, p) in &self.p_move {
            if *p >= PRINTED_ZERO {
                let _ = writeln!(out, "p_move({a}, {d}, {r}, {p:.6}).");
            }
        }
        out.push_str("% From the exploration data: how far a secondary object that moved went.\n");
        for (a, [x, y]) in &self.push_shift {
            let _ = writeln!(out, "push_shift({a}, {x:.2}, {y:.2}).");
        }
        out
    }
}

/// Probabilities below this print as `0.000000` in a planning program (six decimals), so their
/// facts are left out.
const PRINTED_ZERO: f64 = 5e-7;

/// The affordance model's view of bystanders for the planner: P(a secondary object moves | A,
/// relDist, relOri) for every combination (from the learned program), and the mean
/// displacement of secondary objects that moved under each action (from the training trials).
///
/// Both are corrected for the camera's false alarms at perception noise `sigma_cm`
/// ([`false_move_rate`]): probabilities by [`true_move_probability`], and the mean
/// displacement by dividing the summed displacements by the number of secondary objects that
/// really moved (the false alarms' displacements are noise around zero).
pub fn interactions(
    model: &Model,
    train: &[Trial],
    sigma_cm: f64,
) -> Result<Interactions, ExperimentError> {
    let false_move = false_move_rate(sigma_cm);
    let (p_disp_mag, p_disp_ori) = effect_distributions(model)?;
    let mut p_move = Vec::new();
    for a in ACTIONS {
        for d in 1..=4u8 {
            for r in 1..=8u8 {
                // A situation the exploration never produced (impossible under the model)
                // gives no reason to expect a bystander to move.
                let p: f64 = p_disp_mag
                    .iter()
                    .filter(|x| (x.0, x.1, x.2) == (a, d, r) && x.3 >= HIT_MIN_MAG)
                    .map(|x| x.4)
                    .sum();
                let p = true_move_probability(p, false_move);
                p_move.push((a, d, r, (p * 1e9).round() / 1e9));
            }
        }
    }
    let (rel_proto, disp_proto) = prototypes(train);
    let mut push_shift = Vec::new();
    for a in ACTIONS {
        let with_action = train.iter().filter(|t| t.action.verb() == a).count() as f64;
        let moved: Vec<nalgebra::Vector2<f64>> = train
            .iter()
            .filter(|t| t.action.verb() == a && t.effects.disp[1].mag >= HIT_MIN_MAG)
            .map(|t| t.effects.disp[1].delta)
            .collect();
        // Of the n seen moving, n_true = (n − f·N) / (1 − f) really moved.
        let seen = moved.len() as f64;
        let really = if with_action > 0.0 {
            true_move_probability(seen / with_action, false_move) * with_action
        } else {
            0.0
        };
        let mean = moved
            .iter()
            .fold(nalgebra::Vector2::zeros(), |acc, v| acc + v)
            / really.max(1.0);
        push_shift.push((a, [mean.x, mean.y]));
    }
    Ok(Interactions {
        p_move,
        push_shift,
        p_disp_mag,
        p_disp_ori,
        rel_proto,
        disp_proto,
        false_move,
    })
}

/// Answers `queries` of the learned model under `evidence` (in the experiment's `stage`); a
/// situation the model finds impossible answers `None`.
fn ask(
    model: &Model,
    stage: &'static str,
    evidence: &str,
    queries: &[String],
) -> Result<Option<Vec<f64>>, ExperimentError> {
    let mut text = String::from(evidence);
    for q in queries {
        let _ = writeln!(text, "query({q}).");
    }
    let mut session = model
        .session
        .with_facts(stage, &text)
        .map_err(|e| ExperimentError::inference(stage, &model.session.sources, &e))?;
    match session.probabilities(&super::reproducible()) {
        Ok(answers) => Ok(Some(
            queries
                .iter()
                .map(|q| {
                    answers
                        .results
                        .iter()
                        .find(|a| a.term.to_string() == *q)
                        .map_or(0.0, |a| a.probability)
                })
                .collect(),
        )),
        Err(d)
            if d.iter()
                .all(|x| x.class == ErrorClass::InconsistentEvidenceError) =>
        {
            Ok(None)
        }
        Err(d) => Err(ExperimentError::inference(stage, &session.sources, &d)),
    }
}

/// The learned model's distribution of a secondary object's displacement: P(dispMag(sec) = M |
/// A, relDist, relOri) for M = 2..4, and P(dispOri(sec) = S | A, it moved).
#[allow(clippy::type_complexity)]
fn effect_distributions(
    model: &Model,
) -> Result<
    (
        Vec<(&'static str, u8, u8, u8, f64)>,
        Vec<(&'static str, u8, f64)>,
    ),
    ExperimentError,
> {
    let round = |p: f64| (p * 1e9).round() / 1e9;
    let mut mags = Vec::new();
    let mut oris = Vec::new();
    let mag_queries: Vec<String> = (2..=4).map(|m| format!("dispMag(sec,{m})")).collect();
    let ori_queries: Vec<String> = (1..=8).map(|s| format!("dispOri(sec,{s})")).collect();
    for a in ACTIONS {
        for d in 1..=4u8 {
            for r in 1..=8u8 {
                let evidence = format!("evidence(handMotion(main,sec,{a}), true). evidence(initRelDist(main,sec,{d}), true). evidence(initRelOri(main,sec,{r}), true).\n");
                if let Some(ps) = ask(model, "interactions", &evidence, &mag_queries)? {
                    for (m, p) in (2..=4u8).zip(ps) {
                        mags.push((a, d, r, m, round(p)));
                    }
                }
            }
        }
        let evidence = format!(
            "evidence(handMotion(main,sec,{a}), true). evidence(dispMag(sec,1), false). evidence(dispMag(sec,2), false).\n"
        );
        if let Some(ps) = ask(model, "interactions", &evidence, &ori_queries)? {
            for (s, p) in (1..=8u8).zip(ps) {
                oris.push((a, s, round(p)));
            }
        }
    }
    Ok((mags, oris))
}

/// The prototypes of the relation cells (over the trials' perceived initial relations) and
/// of the displacement cells (over every perceived displacement that moved an object).
#[allow(clippy::type_complexity)]
fn prototypes(train: &[Trial]) -> (Vec<(u8, u8, [f64; 2])>, Vec<(u8, u8, [f64; 2])>) {
    use std::collections::BTreeMap;
    let mut rel: BTreeMap<(u8, u8), (nalgebra::Vector2<f64>, f64)> = BTreeMap::new();
    let mut disp: BTreeMap<(u8, u8), (nalgebra::Vector2<f64>, f64)> = BTreeMap::new();
    for t in train {
        let offset = t.before.objects[1].xy - t.before.objects[0].xy;
        let e = rel
            .entry((t.before.rel_dist(0, 1), t.before.rel_ori(0, 1)))
            .or_insert((nalgebra::Vector2::zeros(), 0.0));
        e.0 += offset;
        e.1 += 1.0;
        for d in &t.effects.disp {
            if let Some(ori) = d.ori {
                let e = disp
                    .entry((d.mag, ori))
                    .or_insert((nalgebra::Vector2::zeros(), 0.0));
                e.0 += d.delta;
                e.1 += 1.0;
            }
        }
    }
    let mean = |m: BTreeMap<(u8, u8), (nalgebra::Vector2<f64>, f64)>| -> Vec<(u8, u8, [f64; 2])> {
        m.into_iter()
            .map(|((a, b), (sum, n))| {
                let v = sum / n;
                (
                    a,
                    b,
                    [(v.x * 100.0).round() / 100.0, (v.y * 100.0).round() / 100.0],
                )
            })
            .collect()
    };
    let (mut rel, mut disp) = (mean(rel), mean(disp));
    // A cell the exploration never produced gets its geometric centre (a distance in the
    // middle of its cluster, the sector's axis), so every relation has a place.
    let centre = |length: f64, sector: u8| {
        let angle = f64::from(sector - 1) * std::f64::consts::FRAC_PI_4;
        [
            (length * angle.cos() * 100.0).round() / 100.0,
            (length * angle.sin() * 100.0).round() / 100.0,
        ]
    };
    for (d, length) in [(1u8, 5.5), (2, 8.0), (3, 12.0), (4, 16.0)] {
        for r in 1..=8u8 {
            if !rel.iter().any(|(a, b, _)| (*a, *b) == (d, r)) {
                rel.push((d, r, centre(length, r)));
            }
        }
    }
    for (m, length) in [(2u8, 2.0), (3, 4.0), (4, 7.0)] {
        for o in 1..=8u8 {
            if !disp.iter().any(|(a, b, _)| (*a, *b) == (m, o)) {
                disp.push((m, o, centre(length, o)));
            }
        }
    }
    rel.sort_by_key(|(a, b, _)| (*a, *b));
    disp.sort_by_key(|(a, b, _)| (*a, *b));
    (rel, disp)
}
