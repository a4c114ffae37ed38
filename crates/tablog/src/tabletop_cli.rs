//! The `tablog sim` and `tablog explore` commands: requests → a text report (and an SVG or a
//! CSV file). `src/main.rs` only parses the flags and prints.

use std::fmt::Write;
use std::path::PathBuf;
use std::time::Instant;
use tablog_core::diagnostics::{Diagnostic, ErrorClass};
use tablog_core::session::Session;
use tablog_sim::actions::Action;
use tablog_sim::perception::SECTOR_NAMES;
use tablog_sim::{explore, render};
use tablog_tabletop::{scene, Timeline};

/// `tablog sim SCENE [--do ACTION]... [--render OUT.svg|OUT.html]`.
#[derive(Clone, Debug, Default)]
pub struct SimRequest {
    pub scene: PathBuf,
    pub actions: Vec<String>,
    pub render: Option<PathBuf>,
    /// Overrides of the scene's `scene_option/2` facts.
    pub seed: Option<u64>,
    pub action_noise: Option<f32>,
    pub perception_noise: Option<f64>,
}

/// The report of a run: `text` for stdout, `timing` (wall times) for stderr.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub text: String,
    pub timing: String,
}

fn io_error(code: &'static str, message: String) -> Vec<Diagnostic> {
    vec![Diagnostic::new(ErrorClass::IoError, code, message)]
}

fn describe_state(tl: &mut Timeline, i: usize, out: &mut String) {
    let p = tl.percepts(i).clone();
    for o in &p.objects {
        let _ = writeln!(
            out,
            "  {} {} at ({:.2}, {:.2}) cm",
            o.name, o.shape, o.xy.x, o.xy.y
        );
    }
    let n = p.objects.len();
    for a in 0..n {
        for b in a + 1..n {
            let s = p.rel_ori(a, b);
            let _ = writeln!(
                out,
                "  rel_dist({an},{bn},{}) rel_ori({an},{bn},{s}) ({}){}",
                p.rel_dist(a, b),
                SECTOR_NAMES[usize::from(s - 1)],
                if p.touches(a, b) { " touching" } else { "" },
                an = p.objects[a].name,
                bn = p.objects[b].name,
            );
        }
    }
}

/// The scene of `session`'s program (its `scene_object/4` facts) with `actions` executed in
/// order: the timeline the REPL's `:do`, the Python API and the web playground report and draw.
pub fn replay(session: &Session, actions: &[String]) -> Result<Timeline, Vec<Diagnostic>> {
    let mut timeline = Timeline::new(scene::from_program(&session.program)?);
    for (k, text) in actions.iter().enumerate() {
        let action = parse_action(text)?;
        timeline.execute(&action).map_err(|e| {
            vec![Diagnostic::new(
                ErrorClass::UserError,
                "tablog::sim::action_failed",
                format!("step {}: {e}", k + 1),
            )]
        })?;
    }
    Ok(timeline)
}

/// An action from its text (`push(o1)`), or the diagnostic that lists the actions.
pub fn parse_action(text: &str) -> Result<Action, Vec<Diagnostic>> {
    text.parse().map_err(|e: tablog_sim::SimError| {
        vec![
            Diagnostic::new(ErrorClass::UserError, "tablog::sim::action", e.to_string())
                .help("actions: tap(O), push(O), grasp(O), insert(O, cube|cylinder)"),
        ]
    })
}

/// The timeline drawn from above as SVG: the scene and one frame per step (`last_only`: the
/// last frame alone).
pub fn timeline_svg(timeline: &Timeline, last_only: bool) -> String {
    let outcomes: Vec<_> = timeline.steps.iter().map(|s| s.outcome.clone()).collect();
    let frames = render::frames(&timeline.states[0], &outcomes);
    let from = if last_only {
        frames.len().saturating_sub(1)
    } else {
        0
    };
    render::svg(&frames[from..])
}

/// Pixels of a PNG per pixel of the SVG strip: twice, sharp enough to print.
const PNG_ZOOM: f32 = 2.0;

/// What `--render FILE` writes, by the file's extension.
#[derive(Clone, Copy, PartialEq)]
enum RenderFormat {
    Svg,
    Html,
    Png,
}

fn render_format(path: &std::path::Path) -> Option<RenderFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "svg" => Some(RenderFormat::Svg),
        "html" | "htm" => Some(RenderFormat::Html),
        "png" => Some(RenderFormat::Png),
        _ => None,
    }
}

/// Loads the scene, runs the actions in order, reports each step's effects, and renders.
pub fn sim(session: &mut Session, req: &SimRequest) -> Result<Report, Vec<Diagnostic>> {
    if let Some(path) = &req.render {
        if render_format(path).is_none() {
            return Err(vec![Diagnostic::new(
                ErrorClass::UserError,
                "tablog::sim::render_format",
                format!(
                    "cannot render to {}: the picture is an SVG strip (FILE.svg), a PNG image of it (FILE.png) or an animation (FILE.html)",
                    path.display()
                ),
            )
            .help("name the file FILE.svg, FILE.png or FILE.html")]);
        }
    }
    session.load_file(&req.scene)?;
    let mut scene = scene::from_program(&session.program)?;
    scene.seed = req.seed.unwrap_or(scene.seed);
    scene.action_noise = req.action_noise.unwrap_or(scene.action_noise);
    scene.sensor_sigma_cm = req.perception_noise.unwrap_or(scene.sensor_sigma_cm);
    let mut report = Report::default();
    let out = &mut report.text;
    let _ = writeln!(
        out,
        "scene {}: {} objects (seed {}, action noise {}, perception noise {} cm)",
        req.scene.display(),
        scene.state.objects.len(),
        scene.seed,
        scene.action_noise,
        scene.sensor_sigma_cm
    );
    let mut tl = Timeline::new(scene);
    describe_state(&mut tl, 0, out);
    for (k, text) in req.actions.iter().enumerate() {
        let action = parse_action(text)?;
        let start = Instant::now();
        let i = tl.execute(&action).map_err(|e| {
            vec![Diagnostic::new(
                ErrorClass::UserError,
                "tablog::sim::action_failed",
                format!("step {}: {e}", k + 1),
            )]
        })?;
        let step = &tl.steps[i - 1];
        let _ = writeln!(
            report.timing,
            "% step {} {}: {} physics steps, {:.2} ms",
            k + 1,
            action,
            step.outcome.steps,
            start.elapsed().as_secs_f64() * 1e3
        );
        let _ = writeln!(out, "step {}: {}", k + 1, action);
        for (o, d) in step.outcome.after.objects.iter().zip(&step.effects.disp) {
            let dir = d
                .ori
                .map(|s| format!(", disp_ori {s} ({})", SECTOR_NAMES[usize::from(s - 1)]))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "  {}: disp_mag {}{dir}, moved ({:.2}, {:.2}) cm",
                o.name, d.mag, d.delta.x, d.delta.y
            );
        }
        let objs = &step.outcome.after.objects;
        let contacts: Vec<String> = step
            .effects
            .contacts
            .iter()
            .map(|&(a, b)| format!("contact({},{})", objs[a].name, objs[b].name))
            .collect();
        let _ = writeln!(
            out,
            "  {}",
            if contacts.is_empty() {
                "no contact".to_string()
            } else {
                contacts.join(" ")
            }
        );
        for &t in &step.effects.toppled {
            let _ = writeln!(out, "  {} toppled", objs[t].name);
        }
        let _ = writeln!(out, "state after step {}:", k + 1);
        describe_state(&mut tl, i, out);
    }
    if let Some(path) = &req.render {
        let start = tl.states[0].clone();
        let outcomes: Vec<_> = tl.steps.iter().map(|s| s.outcome.clone()).collect();
        let frames = render::frames(&start, &outcomes);
        let picture = match render_format(path) {
            Some(RenderFormat::Html) => render::html(&frames).into_bytes(),
            Some(RenderFormat::Png) => {
                let (bytes, note) = render::png(&render::svg(&frames), PNG_ZOOM).map_err(|e| {
                    vec![Diagnostic::new(
                        ErrorClass::UserError,
                        "tablog::sim::png",
                        format!("cannot draw {}: {e}", path.display()),
                    )]
                })?;
                if let Some(note) = note {
                    let _ = writeln!(out, "note: {note}");
                }
                bytes
            }
            Some(RenderFormat::Svg) | None => render::svg(&frames).into_bytes(),
        };
        std::fs::write(path, picture).map_err(|e| {
            io_error(
                "tablog::sim::write",
                format!("cannot write {}: {e}", path.display()),
            )
        })?;
        let _ = writeln!(out, "wrote {} ({} frames)", path.display(), frames.len());
    }
    Ok(report)
}

/// `tablog explore --pairs N --seed S -o data.csv`.
#[derive(Clone, Debug)]
pub struct ExploreRequest {
    pub pairs: usize,
    pub seed: u64,
    pub output: PathBuf,
    pub action_noise: f32,
    pub perception_noise: f64,
}

/// Runs the trials and writes the CSV (format: `tablog_sim::explore`).
pub fn explore(req: &ExploreRequest) -> Result<Report, Vec<Diagnostic>> {
    let start = Instant::now();
    let options = explore::Options {
        seed: req.seed,
        trials: req.pairs,
        action_noise: req.action_noise,
        sensor_sigma_cm: req.perception_noise,
    };
    let bar = crate::progress::bar(req.pairs as u64, "exploring", false);
    let trials = explore::run_watched(&options, &|| {
        if let Some(b) = &bar {
            b.inc(1)
        }
    });
    crate::progress::done(bar);
    let trials = trials.map_err(|e| {
        vec![Diagnostic::new(
            ErrorClass::UserError,
            "tablog::explore::trial",
            e.to_string(),
        )]
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    std::fs::write(&req.output, explore::csv(&trials)).map_err(|e| {
        io_error(
            "tablog::explore::write",
            format!("cannot write {}: {e}", req.output.display()),
        )
    })?;
    let mut counts = [0usize; 3];
    for t in &trials {
        counts[["tap", "push", "grasp"]
            .iter()
            .position(|v| *v == t.action.verb())
            .unwrap_or(0)] += 1;
    }
    Ok(Report {
        text: format!(
            "wrote {} trials to {} (tap {}, push {}, grasp {})\n",
            trials.len(),
            req.output.display(),
            counts[0],
            counts[1],
            counts[2]
        ),
        timing: format!(
            "% {} trials simulated in {:.3} s ({:.2} ms per trial)\n",
            trials.len(),
            elapsed,
            elapsed * 1e3 / trials.len().max(1) as f64
        ),
    })
}
