//! The placement experiment, stage by stage: the learned affordance model, recognition on a
//! fixed demonstration set, concept models, one planning decision whose answer is known, and
//! a short end-to-end run of `tablog experiment placement`.

use std::process::Command;
use std::sync::OnceLock;
use tablog::experiment::affordance::{self, Model};
use tablog::experiment::concept_model::{seen_at, ConceptModel, Interactions};
use tablog::experiment::concepts::{self, Concept, Demonstrations, Recognition};
use tablog::experiment::planner::{self, Goal, Planner, Step};
use tablog::experiment::{concepts::perceive, program, Noise, Setting};
use tablog_sim::rng::Rng;
use tablog_sim::{Object, Shape, State};

struct Fixture {
    model: Model,
    accuracy: affordance::Accuracy,
    demonstrations: Vec<Demonstrations>,
    recognition: Vec<Recognition>,
    models: Vec<ConceptModel>,
    interactions: Interactions,
}

/// Learned once for all tests: 400 training and 100 held-out trials, 5 demonstrations.
fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let noise = Noise::default();
        let (train, test) = affordance::explore(1, 400, 100, &noise).expect("exploration runs");
        let model = affordance::learn(&train, 1).expect("the model is learned");
        let accuracy = affordance::accuracy(&model, &test).expect("the model answers");
        let demonstrations = concepts::demonstrate_all(1, 5, &noise).expect("demonstrations run");
        let recognition: Vec<Recognition> = demonstrations
            .iter()
            .map(|d| {
                concepts::recognise(&model, d, accuracy.error_rate()).expect("recognition runs")
            })
            .collect();
        let models = demonstrations
            .iter()
            .zip(&recognition)
            .map(|(d, r)| ConceptModel::from_demonstrations(d, r, noise.perception_cm))
            .collect();
        let interactions =
            affordance::interactions(&model, &train, noise.perception_cm).expect("interactions");
        Fixture {
            model,
            accuracy,
            demonstrations,
            recognition,
            models,
            interactions,
        }
    })
}

#[test]
fn the_learned_model_is_a_program_with_one_distribution_per_parent_configuration() {
    let f = fixture();
    // Keyed parameters are written out per key, with every key variable substituted.
    assert!(
        f.model.text.contains("::dispMagGiven(M,4,push,cube,"),
        "{}",
        &f.model.text[..2000.min(f.model.text.len())]
    );
    assert!(
        f.model
            .text
            .lines()
            .filter(|l| !l.trim_start().starts_with('%'))
            .all(|l| !l.contains("t(_")),
        "every t(_) is replaced by a number"
    );
    // The paper's model predicts 58% of single actions; ours must do at least that.
    assert!(
        f.accuracy.total == 100 && f.accuracy.correct >= 58,
        "{:?}",
        f.accuracy
    );
}

#[test]
fn posterior_of_a_clear_push_prefers_push() {
    let f = fixture();
    let push = &f
        .demonstrations
        .iter()
        .find(|d| d.concept == Concept::NextTo)
        .expect("nextTo")
        .demos[0]
        .steps[0];
    let p = f
        .model
        .posterior(&affordance::observation(
            &push.before,
            &push.effects,
            push.index[0],
            push.index[1],
        ))
        .expect("inference");
    assert!(p[1] > p[0] && p[1] > p[2], "{p:?}");
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{p:?}");
}

#[test]
fn recognition_of_the_fixed_demonstrations() {
    let f = fixture();
    let steps: usize = f.recognition.iter().map(|r| r.steps.len()).sum();
    let right: usize = f.recognition.iter().map(Recognition::correct).sum();
    assert_eq!(steps, 10, "the five concepts hold 10 basic actions");
    // With the camera's centimetre of noise, one step may go wrong (the paper: 9 of 10).
    assert!(right >= 8, "recognised {right}/10: {:#?}", f.recognition);
    // makeSpace's second step acts on O2, found from the displacements alone.
    let make_space = f
        .recognition
        .iter()
        .find(|r| r.concept == Concept::MakeSpace)
        .expect("makeSpace");
    assert_eq!(make_space.steps[1].actor, 1, "{make_space:#?}");
}

#[test]
fn concept_models_take_their_preconditions_from_the_demonstrations() {
    let f = fixture();
    let model = |c: Concept| f.models.iter().find(|m| m.concept == c).expect("model");
    let pre = |c: Concept| {
        let m = model(c);
        (m.pre_dist, m.pre_ori)
    };
    // The paper's inaRow preconditions: relDist 2, relOri 3.
    assert_eq!(pre(Concept::InaRow), (Some(2), Some(3)));
    // nextTo is demonstrated with O2 at 9 and 11 cm (distance clusters 2 and 3): only the
    // direction is common to all demonstrations, so relDist is no precondition.
    assert_eq!(pre(Concept::NextTo), (None, Some(3)));
    assert_eq!(pre(Concept::MakeSpace), (Some(3), Some(1)));
    for m in &f.models {
        // Shapes were varied, so no shape precondition; postconditions are a distribution.
        assert_eq!(m.pre_shape, [None, None], "{:?}", m.concept);
        assert!((m.post.iter().map(|(_, p)| p).sum::<f64>() - 1.0).abs() < 1e-9);
        let rules = m.rules(Setting::Metric);
        assert!(
            rules.contains(&format!(
                "undefined(C2) :- {}(O1, O2, C2)",
                m.concept.name()
            )),
            "{rules}"
        );
    }
}

fn cube(name: &str, x: f32, y: f32) -> Object {
    Object::resting(name, Shape::Cube, x / 100.0, y / 100.0, 0.0)
}

#[test]
fn planning_moves_the_blocking_object_before_bringing_in_the_last_one() {
    let f = fixture();
    // o3 has been brought in; the goal was made by moveAway(o2,o1) then inaRow(o4,o1).
    let state = State {
        objects: vec![
            cube("o1", 0.0, -4.0),
            cube("o2", 8.0, -1.0),
            cube("o3", -6.0, 0.0),
        ],
    };
    let mut rng = Rng::new(7);
    let mut goal_state = state.clone();
    for (c, objects) in [
        (Concept::MoveAway, ["o2", "o1"]),
        (Concept::InaRow, ["o4", "o1"]),
    ] {
        let (next, _) = concepts::execute_concept(
            c,
            objects,
            Shape::Cube,
            c.script(),
            &goal_state,
            &Noise::default().arm(),
            &mut rng,
        )
        .expect("sim")
        .expect("executable");
        goal_state = next;
    }
    assert_eq!(goal_state.objects.len(), 4);
    // The robot's camera without noise here: the test is about the decision.
    let exact = Noise {
        perception_cm: 0.0,
        ..Noise::default()
    };
    let goal = Goal {
        sequence: Vec::new(),
        initial: state.clone(),
        shapes: [Shape::Cube; 4],
        seen: perceive(&goal_state, &exact, 0),
        state: goal_state,
    };
    // With one concept of lookahead too: o2 misplaced on the table costs more than o4 not
    // yet brought in, so inserting o4 (which ends the run) does not pay first.
    for lookahead in [1, 2] {
        let planner = Planner {
            models: &f.models,
            interactions: &f.interactions,
            setting: Setting::Metric,
            noise: exact,
        };
        let step = planner::plan_step(
            &planner,
            &perceive(&state, &exact, 0),
            &goal,
            lookahead,
            None,
        )
        .expect("planning runs")
        .expect("a concept is chosen");
        assert_eq!(
            step,
            Step {
                concept: Concept::MoveAway,
                objects: ["o2".into(), "o1".into()]
            },
            "lookahead {lookahead}"
        );
    }
    // The program is an ordinary DTProbLog program a user can run with `tablog dt`.
    let text = program::planning_program(
        &f.models,
        &f.interactions,
        Setting::Metric,
        &perceive(&state, &exact, 0),
        &goal.seen,
        &goal.shapes,
        2,
    );
    assert!(
        text.contains("?::moveAway(o2,o1,1)") && text.contains("utility(undefined_live(1), -100)"),
        "{text}"
    );
}

fn report_tables(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with("- ") || l.contains('→'))
        .filter(|l| !l.contains(" ms,") && !l.contains("Total time"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_short_placement_run_end_to_end_is_deterministic() {
    let dir = std::env::temp_dir().join(format!("tablog-experiment-{}", std::process::id()));
    // `threads`: rayon's pool size (None: all cores); the runs go over the pool.
    let run = |out: &str, threads: Option<&str>| {
        let out_dir = dir.join(out);
        let mut command = Command::new(env!("CARGO_BIN_EXE_tablog"));
        if let Some(n) = threads {
            command.env("RAYON_NUM_THREADS", n);
        }
        let status = command
            .args([
                "experiment",
                "placement",
                "--seed",
                "1",
                "--trials",
                "150",
                "--demos",
                "3",
                "--goals",
                "6",
                "--lookahead",
                "1",
                "--setting",
                "paper,metric",
                "-o",
            ])
            .arg(&out_dir)
            .output()
            .expect("tablog runs");
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let stdout = String::from_utf8_lossy(&status.stdout).to_string();
        assert!(
            stdout.contains("recognised basic actions:")
                && stdout.contains("setting metric:")
                && stdout.contains("lookahead 1: runs with every object placed"),
            "{stdout}"
        );
        for setting in ["paper", "metric"] {
            for f in [
                "report.md",
                "affordance_learned.pl",
                "concepts.pl",
                "planning_example.pl",
            ] {
                assert!(
                    out_dir.join(setting).join(f).exists(),
                    "{setting}/{f} written"
                );
            }
        }
        let concepts =
            std::fs::read_to_string(out_dir.join("paper/concepts.pl")).expect("concepts");
        assert!(
            concepts.contains("::post_dist(nextTo, ") && concepts.contains("hit_effect("),
            "the paper setting's relational postconditions: {concepts}"
        );
        std::fs::read_to_string(out_dir.join("paper/report.md")).expect("report")
    };
    let first = run("a", None);
    assert!(
        first.contains("### Table I, lookahead one concept, the paper's planner"),
        "{first}"
    );
    assert!(first.contains("| misplaced | runs | % | paper (of 20) |"));
    assert_eq!(
        report_tables(&first),
        report_tables(&run("b", Some("1"))),
        "same seed, same report, on all cores and on one"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_paper_settings_postconditions_are_the_perceived_frequencies() {
    let f = fixture();
    for (m, d) in f.models.iter().zip(&f.demonstrations) {
        // Counted here from what the camera saw at each demonstration's end.
        let mut dist = std::collections::BTreeMap::new();
        let mut ori = std::collections::BTreeMap::new();
        for x in &d.demos {
            let (dd, rr) = concepts::relation(seen_at(&x.seen_end, "a"), seen_at(&x.seen_end, "b"));
            *dist.entry(dd).or_insert(0usize) += 1;
            *ori.entry(rr).or_insert(0usize) += 1;
        }
        let n = d.demos.len() as f64;
        let sorted = |v: &[(u8, f64)]| {
            let mut v = v.to_vec();
            v.sort_by_key(|x| x.0);
            v
        };
        let expect = |m: &std::collections::BTreeMap<u8, usize>| {
            m.iter()
                .map(|(k, c)| (*k, *c as f64 / n))
                .collect::<Vec<_>>()
        };
        assert_eq!(sorted(&m.post_dist), expect(&dist), "{:?}", m.concept);
        assert_eq!(sorted(&m.post_ori), expect(&ori), "{:?}", m.concept);
        // The rules carry them as one AD each.
        let rules = m.rules(Setting::Paper);
        let (best, p) = m.post_dist[0];
        assert!(
            rules.contains(&format!(
                "{}::post_dist({}, {best}, O1, O2, C2)",
                tablog_core::ir::pretty::format_float(p),
                m.concept.name()
            )),
            "{rules}"
        );
    }
}

#[test]
fn the_planner_sees_the_scene_through_the_camera() {
    let f = fixture();
    let state = State {
        objects: vec![cube("o1", 0.0, -4.0), cube("o2", 8.0, -1.0)],
    };
    let program = |sigma: f64| {
        let noise = Noise {
            perception_cm: sigma,
            ..Noise::default()
        };
        let seen = perceive(&state, &noise, 42);
        program::planning_program(
            &f.models,
            &f.interactions,
            Setting::Paper,
            &seen,
            &seen,
            &[Shape::Cube; 4],
            1,
        )
    };
    let positions = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| l.starts_with("pos(o"))
            .map(str::to_string)
            .collect()
    };
    let exact = positions(&program(0.0));
    assert_eq!(
        exact,
        [
            "pos(o1, 0.00, -4.00, 0). shape(o1, cube).",
            "pos(o2, 8.00, -1.00, 0). shape(o2, cube)."
        ]
    );
    let noisy = positions(&program(2.0));
    assert_eq!(noisy.len(), 2);
    assert_ne!(
        noisy, exact,
        "a camera with noise changes the planner's state"
    );
    assert_eq!(noisy, positions(&program(2.0)), "one reading, one state");
}

/// The small fixed configuration without perception noise: 400 training trials, 5
/// demonstrations, 6 goals, seed 1 (learned once for the tests that use it).
fn exact_fixture() -> &'static (Vec<ConceptModel>, Interactions) {
    static F: OnceLock<(Vec<ConceptModel>, Interactions)> = OnceLock::new();
    F.get_or_init(|| {
        let noise = Noise {
            perception_cm: 0.0,
            ..Noise::default()
        };
        let (train, _) = affordance::explore(1, 400, 0, &noise).expect("exploration runs");
        let model = affordance::learn(&train, 1).expect("the model is learned");
        let demonstrations = concepts::demonstrate_all(1, 5, &noise).expect("demonstrations run");
        let models = demonstrations
            .iter()
            .map(|d| {
                let r = concepts::recognise(&model, d, 0.0).expect("recognition runs");
                ConceptModel::from_demonstrations(d, &r, noise.perception_cm)
            })
            .collect();
        let interactions =
            affordance::interactions(&model, &train, noise.perception_cm).expect("interactions");
        (models, interactions)
    })
}

#[test]
fn both_settings_place_a_known_share_of_a_small_fixed_configuration() {
    let (models, interactions) = exact_fixture();
    let options = tablog::experiment::Options {
        goals: 6,
        horizons: vec![1],
        ..Default::default()
    };
    let placed = |setting: Setting, sigma: f64| {
        let planner = Planner {
            models,
            interactions,
            setting,
            noise: Noise {
                perception_cm: sigma,
                ..Noise::default()
            },
        };
        let e = planner::evaluate(&planner, &options, &options.horizons).expect("runs");
        // Every run's strip names its concepts, shows the goal and marks what is misplaced.
        for run in e.runs.iter().filter(|r| r.horizon == 1) {
            let svg = tablog_sim::render::svg(&planner::strip(&e.goals[run.goal], run));
            let ghosts = svg.matches(r#"<g class="ghost">"#).count();
            let frames = run.outcomes.len() + 1;
            assert_eq!(ghosts, frames * e.goals[run.goal].state.objects.len());
            assert_eq!(svg.matches(r#"class="band""#).count(), frames);
            if let Some(first) = run.plan.first() {
                assert!(svg.contains(&format!("concept 1: {first}")), "{svg}");
            }
            assert_eq!(
                svg.matches(r#"class="misplaced""#).count(),
                run.errors
                    .iter()
                    .filter(|e| e.is_some_and(|d| d > 5.0))
                    .count()
            );
        }
        let count = |h: usize| {
            e.runs
                .iter()
                .filter(|r| r.horizon == h && r.misplaced() == 0)
                .count()
        };
        (count(planner::REPLAY_HORIZON), count(1))
    };
    // Measured 2026-12-24: replay 5, paper 0 (its one-concept planner inserts instead of
    // rearranging, docs/experiment.md), metric 5 with an exact camera and 2 with the paper's.
    // The bands are that ±1 (a change beyond them changes the documented results).
    let (paper, metric, noisy) = (
        placed(Setting::Paper, 0.0),
        placed(Setting::Metric, 0.0),
        placed(Setting::Metric, 1.0),
    );
    assert!((4..=6).contains(&paper.0), "replay {paper:?}");
    assert!(paper.1 <= 1, "paper setting, lookahead 1: {paper:?}");
    assert!(
        (4..=6).contains(&metric.1),
        "metric setting, exact camera: {metric:?}"
    );
    assert!(
        (1..=3).contains(&noisy.1),
        "metric setting, 1 cm camera: {noisy:?}"
    );
    assert!(noisy.1 < metric.1, "the camera's noise reaches the planner");
}

#[test]
fn the_cameras_false_alarms_are_taken_out_of_the_hit_probabilities() {
    // Rayleigh: P(|d| >= 3 cm) for the difference of two readings with σ = 1 cm per axis.
    let f = affordance::false_move_rate(1.0);
    assert!((f - (-9.0f64 / 4.0).exp()).abs() < 1e-12, "{f}");
    assert_eq!(affordance::false_move_rate(0.0), 0.0);
    // observed = p + (1 - p) f, inverted; never outside [0, 1].
    for p in [0.0, 0.2, 0.5, 0.9, 1.0] {
        let observed = p + (1.0 - p) * f;
        assert!((affordance::true_move_probability(observed, f) - p).abs() < 1e-12);
    }
    assert_eq!(affordance::true_move_probability(0.5 * f, f), 0.0);
    // The learned fixture (σ = 1 cm): every cell's hit probability is the model's probability
    // of a reading of 3 cm or more with the false alarms taken out, so a far object the
    // readings put near the false-alarm rate is no longer hit.
    let fx = fixture();
    let f = fx.interactions.false_move;
    assert!(f > 0.1);
    let mut lowered = 0;
    for (a, d, r, p) in &fx.interactions.p_move {
        let seen: f64 = fx
            .interactions
            .p_disp_mag
            .iter()
            .filter(|x| (x.0, x.1, x.2) == (*a, *d, *r) && x.3 >= 3)
            .map(|x| x.4)
            .sum();
        let expected = affordance::true_move_probability(seen, f);
        assert!(
            (p - expected).abs() < 1e-8,
            "p_move({a}, {d}, {r}) = {p}, seen {seen}"
        );
        if seen > 0.0 && seen < 1.0 {
            assert!(
                *p < seen - 0.9 * f * (1.0 - seen),
                "p_move({a}, {d}, {r}) = {p}, seen {seen}"
            );
            lowered += 1;
        }
    }
    assert!(lowered > 10, "{lowered} cells");
}

#[test]
fn an_object_that_only_the_camera_moved_stays_put_in_the_concept_model() {
    use tablog::experiment::concept_model::moved_in_demonstrations;
    let mut rng = Rng::new(7);
    let mut noise = |sigma: f64| {
        [
            (rng.gaussian() - rng.gaussian()) * sigma,
            (rng.gaussian() - rng.gaussian()) * sigma,
        ]
    };
    let mut false_alarms = 0;
    for _ in 0..1000 {
        let resting: Vec<[f64; 2]> = (0..5).map(|_| noise(1.0)).collect();
        false_alarms += usize::from(moved_in_demonstrations(&resting, 1.0));
    }
    // The test's level is 1%.
    assert!(
        false_alarms < 25,
        "{false_alarms} of 1000 resting objects seen moving"
    );
    let pushed: Vec<[f64; 2]> = (0..5)
        .map(|_| {
            let n = noise(1.0);
            [n[0], 4.0 + n[1]]
        })
        .collect();
    assert!(
        moved_in_demonstrations(&pushed, 1.0),
        "a 4 cm push is a move"
    );
    assert!(
        moved_in_demonstrations(&[[0.1, 0.0]; 5], 0.0),
        "without noise any move is one"
    );
    // In the fixture's concept models, an object that is not acted on does not move.
    for m in &fixture().models {
        if m.concept == Concept::MoveAway {
            assert!(
                m.effects.iter().all(|e| e[1] == [0.0, 0.0]),
                "{:?}",
                m.effects
            );
        }
    }
}

#[test]
fn preconditions_under_noise_are_tested_alike_by_the_planner_and_its_program() {
    use tablog::experiment::concept_model::{precondition_margin, relation_within, GEOMETRY};
    let margin = precondition_margin(1.0);
    assert!((margin - 1.644_853_626_951_472_2 * 2f64.sqrt()).abs() < 1e-12);
    let mut rng = Rng::new(11);
    let offsets: Vec<(f64, f64)> = (0..60)
        .map(|_| {
            (
                rng.uniform(-18.0, 18.0).round(),
                rng.uniform(-18.0, 18.0).round(),
            )
        })
        .collect();
    let mut text = String::from(GEOMETRY);
    for (i, (x, y)) in offsets.iter().enumerate() {
        text.push_str(&format!("v({i}, {x}, {y}).\n"));
    }
    text.push_str(&format!(
        "d(I, D) :- v(I, X, Y), between(1, 4, D), dist_within(X, Y, D, {margin}).\n\
         r(I, R) :- v(I, X, Y), between(1, 8, R), sector_within(X, Y, R, {margin}).\n\
         query(d(_, _)). query(r(_, _)).\n"
    ));
    let mut session = tablog_core::session::Session::new();
    session
        .load_source("within.pl", &text, std::path::Path::new("."))
        .expect("the geometry loads");
    let answers = session
        .probabilities(&tablog_core::session::RunOptions::default())
        .expect("answers");
    let shown: std::collections::BTreeSet<String> =
        answers.results.iter().map(|a| a.term.to_string()).collect();
    let mut widened = 0;
    for (i, (x, y)) in offsets.iter().enumerate() {
        let v = nalgebra::Vector2::new(*x, *y);
        for d in 1..=4u8 {
            let rust = relation_within(v, Some(d), None, margin);
            assert_eq!(
                rust,
                shown.contains(&format!("d({i},{d})")),
                "({x}, {y}) dist {d}"
            );
            widened += usize::from(rust && !relation_within(v, Some(d), None, 0.0));
        }
        for r in 1..=8u8 {
            let rust = relation_within(v, None, Some(r), margin);
            assert_eq!(
                rust,
                shown.contains(&format!("r({i},{r})")),
                "({x}, {y}) sector {r}"
            );
        }
        // The exact relation always counts.
        let (d, r) = concepts::relation(nalgebra::Vector2::zeros(), v);
        assert!(relation_within(v, Some(d), Some(r), margin), "({x}, {y})");
    }
    assert!(widened > 0, "the margin widens some relation");
    // The concept models learned under noise test their relations so.
    for m in &fixture().models {
        assert_eq!(m.margin_cm, margin);
        let rules = m.rules(Setting::Metric);
        if let Some(r) = m.pre_ori {
            assert!(
                rules.contains(&format!("sector_within(X, Y, {r}, 2.33)")),
                "{rules}"
            );
        }
    }
}

#[test]
fn one_demonstration_the_model_cannot_explain_does_not_veto_an_action() {
    // Four demonstrations of a grasp the model recognises, one where a grasp looked
    // impossible to it (the hand slipped): the push, mildly unlikely in all five, must lose.
    let mut posteriors = vec![[0.0, 0.1, 0.9]; 4];
    posteriors.push([0.0, 1.0, 0.0]);
    let best = |s: [f64; 3]| (0..3).fold(0, |b, i| if s[i] > s[b] { i } else { b });
    assert_eq!(
        best(concepts::outlier_log_scores(&posteriors, 0.06)),
        2,
        "grasp"
    );
    // Without outliers (the paper's plain product, floored at 1e-9), the push wins.
    assert_eq!(
        best(concepts::outlier_log_scores(&posteriors, 3e-9)),
        1,
        "push"
    );
    // An action no demonstration supports stays far behind either way.
    let s = concepts::outlier_log_scores(&posteriors, 0.06);
    assert!(s[0] < s[1] && s[0] < s[2], "{s:?}");
    // The experiment's ε is the learned model's held-out error rate.
    let f = fixture();
    let eps = f.accuracy.error_rate();
    assert!((eps - (1.0 - f.accuracy.correct as f64 / f.accuracy.total as f64)).abs() < 1e-12);
    assert!(eps > 0.0 && eps < 0.5, "{eps}");
}
