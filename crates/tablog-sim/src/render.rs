//! Pictures: a start state and the outcomes of a sequence of actions → one SVG document, a
//! strip of top-down frames like the paper's Fig. 5.
//!
//! Frame 0 is the start state; frame k shows the state after action k with the old place (a
//! dashed outline) and a displacement arrow for every object that moved at least 1 cm,
//! the hand's path (dashed, arrow at its end), a red link between objects that touched during
//! the action, and a caption with the discretised effects. The robot sits at the bottom edge
//! (x = right, y = away from the robot, as in the sim). Every frame uses the same view, and
//! shows grid labels in cm, a scale bar, where its view lies on the whole table, and a side
//! view with heights and the hand's lifts and a 3-D view of the bodies; a legend closes the
//! strip. A caller may add a stage band over the titles (the planned concept a frame belongs
//! to), goal ghosts (dotted outlines where the objects should end) and marks on misplaced
//! objects ([`Frame::band`], [`Frame::ghosts`], [`Frame::marked`]). [`html`] plays the frames as
//! an animation and [`png`] rasterises a strip.

use super::actions::Outcome;
use super::perception::{effects, Effects, SensorNoise, SECTOR_NAMES};
use super::world::table_rect;
use super::{Object, Shape, State};
use std::fmt::Write;

mod animation;
mod decor;
mod png;
mod view3d;
pub use animation::html;
use decor::{draw_inset, draw_scale, legend, side_view, LEGEND_H, SIDE_H};
pub use png::png;

/// One picture of the strip.
#[derive(Clone, Debug)]
pub struct Frame {
    pub title: String,
    pub state: State,
    /// The state before the action (None for the start frame).
    pub before: Option<State>,
    pub hand_path: Vec<[f32; 3]>,
    pub effects: Option<Effects>,
    /// The label of the stage this frame belongs to (a planned concept), drawn as a band over
    /// the title; `band_index` colours it (consecutive stages alternate).
    pub band: Option<String>,
    pub band_index: usize,
    /// Where objects should end up: dotted outlines (goal ghosts).
    pub ghosts: Vec<Object>,
    /// Objects to mark as misplaced (a red ring and a cross).
    pub marked: Vec<String>,
}

/// The frames of a run: the start state, then one per outcome.
pub fn frames(start: &State, outcomes: &[Outcome]) -> Vec<Frame> {
    let mut out = vec![Frame {
        title: "start".into(),
        state: start.clone(),
        before: None,
        hand_path: Vec::new(),
        effects: None,
        band: None,
        band_index: 0,
        ghosts: Vec::new(),
        marked: Vec::new(),
    }];
    for (k, o) in outcomes.iter().enumerate() {
        out.push(Frame {
            title: format!("{}: {}", k + 1, o.action),
            state: o.after.clone(),
            before: Some(o.before.clone()),
            hand_path: o.hand_path.clone(),
            effects: Some(effects(o, &SensorNoise::NONE, &SensorNoise::NONE)),
            band: None,
            band_index: 0,
            ghosts: Vec::new(),
            marked: Vec::new(),
        });
    }
    out
}

const SCALE: f64 = 6.0; // pixels per cm
const GAP: f64 = 16.0;
const TITLE_H: f64 = 40.0;
const CAPTION_LINE: f64 = 15.0;
const PALETTE: [&str; 8] = [
    "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

/// The view in cm: (x0, x1, y0, y1), covering every object and hand waypoint plus a margin,
/// within the table.
fn view(frames: &[Frame]) -> (f64, f64, f64, f64) {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for f in frames {
        for s in std::iter::once(&f.state).chain(f.before.iter()) {
            pts.extend(
                s.objects
                    .iter()
                    .map(|o| (f64::from(o.pos[0]) * 100.0, f64::from(o.pos[1]) * 100.0)),
            );
        }
        pts.extend(
            f.ghosts
                .iter()
                .map(|o| (f64::from(o.pos[0]) * 100.0, f64::from(o.pos[1]) * 100.0)),
        );
        pts.extend(
            f.hand_path
                .iter()
                .map(|p| (f64::from(p[0]) * 100.0, f64::from(p[1]) * 100.0)),
        );
    }
    if pts.is_empty() {
        pts.push((0.0, 0.0));
    }
    let m = 8.0;
    let (tx, ty) = table_rect();
    let lo = |v: f32| f64::from(v) * 100.0;
    let x0 = pts.iter().map(|p| p.0).fold(f64::INFINITY, f64::min) - m;
    let x1 = pts.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max) + m;
    let y0 = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) - m;
    let y1 = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max) + m;
    // At least 45 cm wide, so that a frame's caption fits under it.
    let widen = ((45.0 - (x1 - x0)) / 2.0).max(0.0);
    (
        (x0 - widen).max(lo(tx[0])),
        (x1 + widen).min(lo(tx[1])),
        y0.max(lo(ty[0])),
        y1.min(lo(ty[1])),
    )
}

/// Escapes text for XML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

struct Canvas {
    out: String,
    ox: f64,
    oy: f64,
    x0: f64,
    y1: f64,
    /// Height of the top view in pixels.
    view_h: f64,
    /// The 3-D view's camera, the same for every frame.
    camera: view3d::Camera,
}

impl Canvas {
    /// Table cm → pixels.
    fn px(&self, x_cm: f64, y_cm: f64) -> (f64, f64) {
        (
            self.ox + (x_cm - self.x0) * SCALE,
            self.oy + (self.y1 - y_cm) * SCALE,
        )
    }

    fn at(&self, o: &Object) -> (f64, f64) {
        self.px(f64::from(o.pos[0]) * 100.0, f64::from(o.pos[1]) * 100.0)
    }

    fn shape(&mut self, o: &Object, style: &str) {
        let (cx, cy) = self.at(o);
        let r = f64::from(o.shape.half_width()) * 100.0 * SCALE;
        match o.shape {
            Shape::Cylinder => {
                let _ = writeln!(
                    self.out,
                    r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="{r:.1}" {style}/>"#
                );
            }
            Shape::Cube => {
                // Screen y points down, so a counter-clockwise yaw turns the square clockwise.
                let yaw = -f64::from(o.yaw()).to_degrees();
                let _ = writeln!(
                    self.out,
                    r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" transform="rotate({yaw:.1} {cx:.1} {cy:.1})" {style}/>"#,
                    cx - r,
                    cy - r,
                    2.0 * r,
                    2.0 * r
                );
            }
        }
    }

    fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, text: &str) {
        let _ = writeln!(
            self.out,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" text-anchor="{anchor}">{}</text>"#,
            esc(text)
        );
    }
}

/// Caption lines for an action's effects.
fn caption(f: &Frame) -> Vec<String> {
    let Some(fx) = &f.effects else {
        return f
            .state
            .objects
            .iter()
            .map(|o| {
                format!(
                    "{} {} at ({:.1}, {:.1}) cm",
                    o.name,
                    o.shape,
                    o.pos[0] * 100.0,
                    o.pos[1] * 100.0
                )
            })
            .collect();
    };
    let mut lines: Vec<String> = f
        .state
        .objects
        .iter()
        .zip(&fx.disp)
        .map(|(o, d)| match d.ori {
            Some(s) => format!(
                "{}: {:.1} cm, dispMag {}, dispOri {} {}",
                o.name,
                d.delta.norm(),
                d.mag,
                s,
                SECTOR_NAMES[usize::from(s - 1)]
            ),
            None => format!("{}: still, dispMag 1", o.name),
        })
        .collect();
    let names = |&(i, j): &(usize, usize)| {
        format!("{}-{}", f.state.objects[i].name, f.state.objects[j].name)
    };
    let contacts: Vec<String> = fx.contacts.iter().map(names).collect();
    lines.push(if contacts.is_empty() {
        "contact: none".into()
    } else {
        format!("contact: {}", contacts.join(", "))
    });
    lines
}

/// The SVG document of a strip of frames.
pub fn svg(frames: &[Frame]) -> String {
    document(frames, 0..frames.len(), true)
}

/// The SVG documents of the frames one by one, all with the strip's view: the pictures of an
/// animation ([`html`]). They refer to the arrowheads of [`MARKERS`] without defining them
/// (a page defines them once: ids must be unique in it).
pub fn frame_svgs(frames: &[Frame]) -> Vec<String> {
    (0..frames.len())
        .map(|k| document(frames, k..k + 1, false))
        .collect()
}

/// The frames `shown` side by side, in the view that covers all `frames`; with `markers`, the
/// document defines its arrowheads.
fn document(frames: &[Frame], shown: std::ops::Range<usize>, markers: bool) -> String {
    let (x0, x1, y0, y1) = view(frames);
    debug_assert!(x1 > x0 && y1 > y0);
    let (w, h) = ((x1 - x0) * SCALE, (y1 - y0) * SCALE);
    let lines = frames.iter().map(|f| caption(f).len()).max().unwrap_or(0) as f64;
    let frames = &frames[shown];
    let total_w = GAP + frames.len() as f64 * (w + GAP);
    let camera = view3d::Camera::new((x0, x1, y0, y1), view3d::z_max(frames), w);
    let total_h =
        TITLE_H + h + 22.0 + SIDE_H + camera.height + lines * CAPTION_LINE + GAP + LEGEND_H;
    let mut c = Canvas {
        out: String::new(),
        ox: 0.0,
        oy: TITLE_H,
        x0,
        y1,
        view_h: h,
        camera,
    };
    let _ = writeln!(
        c.out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="sans-serif">"#
    );
    if markers {
        c.out.push_str(MARKERS);
    }
    c.out
        .push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    for (k, f) in frames.iter().enumerate() {
        c.ox = GAP + k as f64 * (w + GAP);
        draw_frame(&mut c, f, w, h);
    }
    legend(&mut c, GAP, total_h - LEGEND_H + 4.0, total_w - 2.0 * GAP);
    c.out.push_str("</svg>\n");
    c.out
}

/// Arrowheads as SVG 1.1 draws them (one marker per colour, turned along the line's end; SVG
/// 2's `context-stroke` and `auto-start-reverse` draw black or not at all in some renderers).
pub(crate) const MARKERS: &str = concat!(
    r##"<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto">"##,
    r##"<path d="M 0 0 L 10 5 L 0 10 z" fill="#111"/></marker>"##,
    r##"<marker id="arrow-hand" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto">"##,
    r##"<path d="M 0 0 L 10 5 L 0 10 z" fill="#e67e00"/></marker></defs>"##,
    "\n"
);

/// One frame at the canvas origin: the table, then (bottom to top) the old places of the
/// objects that moved, the objects and their names, their motion and contacts, the hand's
/// path, the scale bar and the table inset; below, the side view, the 3-D view and the caption.
fn draw_frame(c: &mut Canvas, f: &Frame, w: f64, h: f64) {
    draw_table(c, &f.title, w, h);
    draw_band(c, f, w);
    draw_ghosts(c, f);
    draw_old_places(c, f);
    draw_objects(c, f);
    draw_marks(c, f);
    draw_labels(c, f);
    draw_motion(c, f);
    draw_hand_path(c, &f.hand_path);
    draw_scale(c, w, h);
    draw_inset(c, w);
    side_view(c, f, w, h);
    let camera = c.camera;
    view3d::draw(c, f, &camera, w, c.oy + h + 22.0 + SIDE_H);
    let (ox, oy) = (c.ox, c.oy);
    for (n, line) in caption(f).iter().enumerate() {
        c.text(
            ox + 2.0,
            oy + h + 30.0 + SIDE_H + camera.height + n as f64 * CAPTION_LINE,
            11.0,
            "start",
            line,
        );
    }
}

/// The title, the table top with its 10 cm grid, and the robot's side.
fn draw_table(c: &mut Canvas, title: &str, w: f64, h: f64) {
    let (ox, oy) = (c.ox, c.oy);
    c.text(ox, oy - 9.0, 15.0, "start", title);
    let _ = writeln!(
        c.out,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{w:.1}" height="{h:.1}" fill="#f1e2c4" stroke="#8b6b3d" stroke-width="2"/>"##
    );
    // 10 cm grid, and the robot's side.
    let _ = writeln!(c.out, r##"<g stroke="#e0cca5" stroke-width="1">"##);
    let (x0, y1) = (c.x0, c.y1);
    let mut gx = (x0 / 10.0).ceil() * 10.0;
    while (gx - x0) * SCALE < w {
        let (px, _) = c.px(gx, 0.0);
        let _ = writeln!(
            c.out,
            r#"<line x1="{px:.1}" y1="{oy:.1}" x2="{px:.1}" y2="{:.1}"/>"#,
            oy + h
        );
        gx += 10.0;
    }
    let mut gy = (y1 / 10.0).floor() * 10.0;
    while (y1 - gy) * SCALE < h {
        let (_, py) = c.px(0.0, gy);
        let _ = writeln!(
            c.out,
            r#"<line x1="{ox:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}"/>"#,
            ox + w
        );
        gy -= 10.0;
    }
    c.out.push_str("</g>\n");
    c.text(ox + w / 2.0, oy + h + 14.0, 11.0, "middle", "robot");
}

/// The stage band over the title: a coloured bar with the stage's label.
fn draw_band(c: &mut Canvas, f: &Frame, w: f64) {
    let Some(label) = &f.band else { return };
    let colour = ["#dbe9f6", "#fde4c8"][f.band_index % 2];
    let (ox, oy) = (c.ox, c.oy);
    let _ = writeln!(
        c.out,
        r#"<rect class="band" x="{:.1}" y="{:.1}" width="{:.1}" height="14" fill="{colour}"/>"#,
        ox - GAP / 2.0,
        oy - 38.0,
        w + GAP
    );
    c.text(ox + 2.0, oy - 27.0, 11.0, "start", label);
}

/// Dotted outlines where the objects should end up.
fn draw_ghosts(c: &mut Canvas, f: &Frame) {
    for o in &f.ghosts {
        let _ = writeln!(c.out, r#"<g class="ghost">"#);
        c.shape(
            o,
            r##"fill="none" stroke="#2a7" stroke-width="1.5" stroke-dasharray="1.5 2.5""##,
        );
        let (x, y) = c.at(o);
        c.text(x, y + 3.5, 9.0, "middle", &format!("{}*", o.name));
        c.out.push_str(
            "</g>
",
        );
    }
}

/// A red ring and a cross on every misplaced object.
fn draw_marks(c: &mut Canvas, f: &Frame) {
    for o in f
        .state
        .objects
        .iter()
        .filter(|o| f.marked.contains(&o.name))
    {
        let (x, y) = c.at(o);
        let r = f64::from(o.shape.half_width()) * 100.0 * SCALE * 1.6;
        let _ = writeln!(
            c.out,
            r##"<g class="misplaced" stroke="#c00" stroke-width="2.5" fill="none"><circle cx="{x:.1}" cy="{y:.1}" r="{r:.1}"/><path d="M {:.1} {:.1} l 8 8 m 0 -8 l -8 8"/></g>"##,
            x + r * 0.7,
            y - r * 0.7 - 8.0
        );
    }
}

/// Dashed outlines where the objects that moved stood before the action.
fn draw_old_places(c: &mut Canvas, f: &Frame) {
    if let (Some(before), Some(fx)) = (&f.before, &f.effects) {
        for (o, d) in before.objects.iter().zip(&fx.disp) {
            if d.mag > 1 {
                c.shape(
                    o,
                    r##"fill="none" stroke="#777" stroke-width="1.2" stroke-dasharray="4 3""##,
                );
            }
        }
    }
}

/// The hand's path (dashed, arrow at its end, a dot at its start).
fn draw_hand_path(c: &mut Canvas, hand_path: &[[f32; 3]]) {
    // Seen from above, a lift or a descent is a point.
    let points: Vec<(f64, f64)> = hand_path
        .iter()
        .map(|p| c.px(f64::from(p[0]) * 100.0, f64::from(p[1]) * 100.0))
        .collect();
    if let Some((sx, sy)) = hand_polyline(c, &points) {
        let _ = writeln!(
            c.out,
            r##"<circle cx="{sx:.1}" cy="{sy:.1}" r="3" fill="#e67e00"/>"##
        );
    }
}

/// Draws a hand path through `points` (pixels) with its arrowhead, keeping one of each run
/// of points less than a pixel apart so that its last segment has a direction; its first
/// point, or `None` when fewer than two are left.
fn hand_polyline(c: &mut Canvas, points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let mut seen: Vec<(f64, f64)> = Vec::new();
    for &q in points {
        if seen
            .last()
            .is_none_or(|l| (l.0 - q.0).hypot(l.1 - q.1) >= 1.0)
        {
            seen.push(q);
        }
    }
    if seen.len() < 2 {
        return None;
    }
    let pts: Vec<String> = seen.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(
        c.out,
        r##"<polyline points="{}" fill="none" stroke="#e67e00" stroke-width="2" stroke-dasharray="6 3" marker-end="url(#arrow-hand)"/>"##,
        pts.join(" ")
    );
    Some(seen[0])
}

/// The objects, filled in their palette colours.
fn draw_objects(c: &mut Canvas, f: &Frame) {
    for (i, o) in f.state.objects.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        c.shape(
            o,
            &format!(r##"fill="{colour}" fill-opacity="0.85" stroke="#222" stroke-width="1""##),
        );
    }
}

/// A displacement arrow for every object that moved, and a red link between objects that
/// touched during the action.
fn draw_motion(c: &mut Canvas, f: &Frame) {
    if let (Some(before), Some(fx)) = (&f.before, &f.effects) {
        for (i, d) in fx.disp.iter().enumerate() {
            let (Some(b), Some(a)) = (before.objects.get(i), f.state.objects.get(i)) else {
                continue;
            };
            if d.mag > 1 {
                let ((bx, by), (ax, ay)) = (c.at(b), c.at(a));
                let _ = writeln!(
                    c.out,
                    r##"<line x1="{bx:.1}" y1="{by:.1}" x2="{ax:.1}" y2="{ay:.1}" stroke="#111" stroke-width="2" marker-end="url(#arrow)"/>"##
                );
            }
        }
        for &(i, j) in &fx.contacts {
            let ((ax, ay), (bx, by)) = (c.at(&f.state.objects[i]), c.at(&f.state.objects[j]));
            let _ = writeln!(
                c.out,
                r##"<line x1="{ax:.1}" y1="{ay:.1}" x2="{bx:.1}" y2="{by:.1}" stroke="#e00" stroke-width="2" stroke-dasharray="2 2"/>"##
            );
        }
    }
}

/// The objects' names.
fn draw_labels(c: &mut Canvas, f: &Frame) {
    for o in &f.state.objects {
        let (x, y) = c.at(o);
        let _ = writeln!(
            c.out,
            r##"<text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle" fill="white" font-weight="bold">{}</text>"##,
            y + 4.0,
            esc(&o.name)
        );
    }
}
