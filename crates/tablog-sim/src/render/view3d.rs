//! The 3-D view under each frame: the table in view, the bodies as the physics holds them
//! (boxes and cylinders turned by their whole orientation, so that a lifted, toppled or
//! stacked object shows as such) and the hand's path in space, in an orthographic projection
//! seen from the robot's side, from the left and from above. Faces turned away are dropped
//! and the rest are painted from the farthest object to the nearest (the objects are convex
//! and apart, so this order is right), shaded by one light.

use super::{esc, hand_polyline, Canvas, Frame, PALETTE};
use crate::{Object, Shape};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use std::fmt::Write;

/// Where the camera looks from: turned this far (degrees) to the robot's left ...
const AZIMUTH_DEG: f64 = 30.0;
/// ... and raised this far above the table.
const ELEVATION_DEG: f64 = 35.0;
/// Faces around a cylinder.
const CYLINDER_SIDES: usize = 24;
/// Room around the projected scene, in pixels.
const MARGIN: f64 = 18.0;

/// The orthographic camera shared by every frame of a strip, fitted to the strip's view.
#[derive(Clone, Copy, Debug)]
pub(super) struct Camera {
    /// Screen right, screen up and the direction towards the viewer (unit vectors).
    right: Vector3<f64>,
    up: Vector3<f64>,
    towards_viewer: Vector3<f64>,
    /// Pixels per cm, and the projected extent's left and top (cm on the screen plane).
    scale: f64,
    u_min: f64,
    v_max: f64,
    /// The panel's height in pixels (0 when there is no view).
    pub(super) height: f64,
    /// The view on the table (cm): x0, x1, y0, y1.
    view: (f64, f64, f64, f64),
}

impl Camera {
    /// A camera that shows the table part `view` (cm) up to `z_max` cm high in `width` pixels.
    pub(super) fn new(view: (f64, f64, f64, f64), z_max: f64, width: f64) -> Camera {
        let (a, e) = (AZIMUTH_DEG.to_radians(), ELEVATION_DEG.to_radians());
        let towards_viewer = Vector3::new(-a.sin() * e.cos(), -a.cos() * e.cos(), e.sin());
        let right = Vector3::new(a.cos(), -a.sin(), 0.0);
        let up = towards_viewer.cross(&right);
        let mut cam = Camera {
            right,
            up,
            towards_viewer,
            scale: 1.0,
            u_min: 0.0,
            v_max: 0.0,
            height: 0.0,
            view,
        };
        let (x0, x1, y0, y1) = view;
        let corners = [x0, x1].into_iter().flat_map(|x| {
            [y0, y1]
                .into_iter()
                .flat_map(move |y| [0.0, z_max].map(|z| Vector3::new(x, y, z)))
        });
        let (mut u_min, mut u_max, mut v_min, mut v_max) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for p in corners {
            let (u, v) = (p.dot(&right), p.dot(&up));
            (u_min, u_max) = (u_min.min(u), u_max.max(u));
            (v_min, v_max) = (v_min.min(v), v_max.max(v));
        }
        cam.scale = (width - 2.0 * MARGIN) / (u_max - u_min);
        cam.u_min = u_min;
        cam.v_max = v_max;
        cam.height = (v_max - v_min) * cam.scale + 2.0 * MARGIN + 12.0;
        cam
    }

    /// A point in cm → pixels from the panel's top left corner.
    fn project(&self, p: &Vector3<f64>) -> (f64, f64) {
        (
            MARGIN + (p.dot(&self.right) - self.u_min) * self.scale,
            MARGIN + 12.0 + (self.v_max - p.dot(&self.up)) * self.scale,
        )
    }

    fn depth(&self, p: &Vector3<f64>) -> f64 {
        p.dot(&self.towards_viewer)
    }
}

/// The height (cm) the 3-D view must show: the tallest object top or hand waypoint of any
/// frame, at least 15 cm and at most 40.
pub(super) fn z_max(frames: &[Frame]) -> f64 {
    let tops = frames.iter().flat_map(|f| {
        let objects = f
            .state
            .objects
            .iter()
            .map(|o| f64::from(o.pos[2] + o.shape.half_height().max(o.shape.half_width())));
        let hand = f.hand_path.iter().map(|p| f64::from(p[2]));
        objects.chain(hand).collect::<Vec<_>>()
    });
    (tops.fold(0.0, f64::max) * 100.0 + 3.0).clamp(15.0, 40.0)
}

/// A face of a body in world cm, with its outward normal.
struct Face {
    corners: Vec<Vector3<f64>>,
    normal: Vector3<f64>,
    /// A cylinder's side: drawn without edges, so that its strips read as one surface.
    smooth: bool,
}

/// The faces of an object as it lies: its shape in the body frame, turned and placed.
fn faces(o: &Object) -> Vec<Face> {
    let [qx, qy, qz, qw] = o.rot.map(f64::from);
    let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(qw, qx, qy, qz));
    let centre = Vector3::new(
        f64::from(o.pos[0]),
        f64::from(o.pos[1]),
        f64::from(o.pos[2]),
    ) * 100.0;
    let (hw, hh) = (
        f64::from(o.shape.half_width()) * 100.0,
        f64::from(o.shape.half_height()) * 100.0,
    );
    let place = |p: Vector3<f64>| centre + rot * p;
    let turn = |n: Vector3<f64>| rot * n;
    let mut out = Vec::new();
    match o.shape {
        Shape::Cube => {
            // Each face: its normal axis and sign; the corners go round it.
            for axis in 0..3 {
                for sign in [-1.0, 1.0] {
                    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                    let half = [hw, hw, hh];
                    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                        .into_iter()
                        .map(|(s, t)| {
                            let mut p = Vector3::zeros();
                            p[axis] = sign * half[axis];
                            p[i] = s * half[i];
                            p[j] = t * half[j];
                            place(p)
                        })
                        .collect();
                    let mut n = Vector3::zeros();
                    n[axis] = sign;
                    out.push(Face {
                        corners,
                        normal: turn(n),
                        smooth: false,
                    });
                }
            }
        }
        Shape::Cylinder => {
            let ring = |k: usize| {
                let t = k as f64 / CYLINDER_SIDES as f64 * std::f64::consts::TAU;
                (t.cos() * hw, t.sin() * hw)
            };
            for k in 0..CYLINDER_SIDES {
                let ((ax, ay), (bx, by)) = (ring(k), ring(k + 1));
                let mid = (k as f64 + 0.5) / CYLINDER_SIDES as f64 * std::f64::consts::TAU;
                out.push(Face {
                    corners: vec![
                        place(Vector3::new(ax, ay, -hh)),
                        place(Vector3::new(bx, by, -hh)),
                        place(Vector3::new(bx, by, hh)),
                        place(Vector3::new(ax, ay, hh)),
                    ],
                    normal: turn(Vector3::new(mid.cos(), mid.sin(), 0.0)),
                    smooth: true,
                });
            }
            for sign in [-1.0, 1.0] {
                out.push(Face {
                    corners: (0..CYLINDER_SIDES)
                        .map(|k| {
                            let (x, y) = ring(k);
                            place(Vector3::new(x, y, sign * hh))
                        })
                        .collect(),
                    normal: turn(Vector3::new(0.0, 0.0, sign)),
                    smooth: false,
                });
            }
        }
    }
    out
}

/// `#rrggbb` darkened or lightened by `light` (1 = as is).
fn shade(colour: &str, light: f64) -> String {
    let channel = |k: usize| {
        let v =
            u8::from_str_radix(colour.get(1 + 2 * k..3 + 2 * k).unwrap_or("80"), 16).unwrap_or(128);
        (f64::from(v) * light).round().clamp(0.0, 255.0) as u8
    };
    format!("#{:02x}{:02x}{:02x}", channel(0), channel(1), channel(2))
}

fn points(cam: &Camera, top: (f64, f64), corners: &[Vector3<f64>]) -> String {
    corners
        .iter()
        .map(|p| {
            let (x, y) = cam.project(p);
            format!("{:.1},{:.1}", top.0 + x, top.1 + y)
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Draws frame `f`'s 3-D view with its top left corner `top` pixels down the frame.
pub(super) fn draw(c: &mut Canvas, f: &Frame, cam: &Camera, width: f64, top: f64) {
    let origin = (c.ox, top);
    let _ = writeln!(
        c.out,
        r##"<g class="view3d"><rect x="{:.1}" y="{top:.1}" width="{width:.1}" height="{:.1}" fill="#fafafa" stroke="#ccc"/>"##,
        c.ox,
        cam.height - 4.0
    );
    c.text(
        c.ox + 4.0,
        top + 11.0,
        9.0,
        "start",
        "3-D view (from the robot, the left and above)",
    );
    draw_table(c, cam, origin);
    if let (Some(before), Some(fx)) = (&f.before, &f.effects) {
        for (o, d) in before.objects.iter().zip(&fx.disp) {
            if d.mag > 1 {
                let footprint = footprint(o);
                let _ = writeln!(
                    c.out,
                    r##"<polygon points="{}" fill="none" stroke="#777" stroke-width="1" stroke-dasharray="3 2"/>"##,
                    points(cam, origin, &footprint)
                );
            }
        }
    }
    let light = Vector3::new(-0.3, -0.5, 1.0).normalize();
    let mut order: Vec<usize> = (0..f.state.objects.len()).collect();
    let centre = |o: &Object| Vector3::new(o.pos[0], o.pos[1], o.pos[2]).map(f64::from) * 100.0;
    order.sort_by(|&a, &b| {
        cam.depth(&centre(&f.state.objects[a]))
            .total_cmp(&cam.depth(&centre(&f.state.objects[b])))
    });
    for i in order {
        let o = &f.state.objects[i];
        let colour = PALETTE[i % PALETTE.len()];
        let _ = writeln!(c.out, "<g><title>{}</title>", esc(&o.name));
        for face in faces(o) {
            if face.normal.dot(&cam.towards_viewer) <= 1e-9 {
                continue;
            }
            let fill = shade(colour, 0.55 + 0.5 * face.normal.dot(&light).max(0.0));
            let stroke = if face.smooth {
                format!(r#"stroke="{fill}" stroke-width="0.6""#)
            } else {
                r##"stroke="#222" stroke-width="0.8" stroke-linejoin="round""##.to_string()
            };
            let _ = writeln!(
                c.out,
                r#"<polygon points="{}" fill="{fill}" {stroke}/>"#,
                points(cam, origin, &face.corners)
            );
        }
        c.out.push_str("</g>\n");
    }
    draw_hand(c, cam, origin, &f.hand_path);
    c.out.push_str("</g>\n");
}

/// The outline an object leaves on the table: its bottom face (a cube's turned square, a
/// cylinder's circle), dropped to the table's top.
fn footprint(o: &Object) -> Vec<Vector3<f64>> {
    let upright = Object {
        pos: [o.pos[0], o.pos[1], o.shape.half_height()],
        rot: {
            let (s, c) = (o.yaw() * 0.5).sin_cos();
            [0.0, 0.0, s, c]
        },
        ..o.clone()
    };
    faces(&upright)
        .into_iter()
        .filter(|f| !f.smooth && f.normal.z < -0.5)
        .flat_map(|f| f.corners)
        .map(|p| Vector3::new(p.x, p.y, 0.0))
        .collect()
}

/// The table's part in view with its 10 cm grid, the robot's side named, and a 10 cm height
/// bar at the far left corner.
fn draw_table(c: &mut Canvas, cam: &Camera, origin: (f64, f64)) {
    let (x0, x1, y0, y1) = cam.view;
    let at = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
    let _ = writeln!(
        c.out,
        r##"<polygon points="{}" fill="#f1e2c4" stroke="#8b6b3d" stroke-width="1.5"/>"##,
        points(
            cam,
            origin,
            &[
                at(x0, y0, 0.0),
                at(x1, y0, 0.0),
                at(x1, y1, 0.0),
                at(x0, y1, 0.0)
            ]
        )
    );
    let mut grid = String::new();
    let mut gx = (x0 / 10.0).ceil() * 10.0;
    while gx < x1 {
        grid.push_str(&line(cam, origin, at(gx, y0, 0.0), at(gx, y1, 0.0)));
        gx += 10.0;
    }
    let mut gy = (y0 / 10.0).ceil() * 10.0;
    while gy < y1 {
        grid.push_str(&line(cam, origin, at(x0, gy, 0.0), at(x1, gy, 0.0)));
        gy += 10.0;
    }
    let _ = writeln!(
        c.out,
        r##"<g stroke="#e0cca5" stroke-width="1">{grid}</g>"##
    );
    let (rx, ry) = cam.project(&at((x0 + x1) / 2.0, y0, 0.0));
    c.text(origin.0 + rx, origin.1 + ry + 12.0, 9.0, "middle", "robot");
    let (base, tip) = (at(x0, y1, 0.0), at(x0, y1, 10.0));
    let (bx, by) = cam.project(&base);
    let (tx, ty) = cam.project(&tip);
    let _ = writeln!(
        c.out,
        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#333" stroke-width="1.5"/>"##,
        origin.0 + bx,
        origin.1 + by,
        origin.0 + tx,
        origin.1 + ty
    );
    c.text(
        origin.0 + tx + 3.0,
        origin.1 + (ty + by) / 2.0,
        8.0,
        "start",
        "10 cm",
    );
}

fn line(cam: &Camera, origin: (f64, f64), a: Vector3<f64>, b: Vector3<f64>) -> String {
    let ((ax, ay), (bx, by)) = (cam.project(&a), cam.project(&b));
    format!(
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}"/>"#,
        origin.0 + ax,
        origin.1 + ay,
        origin.0 + bx,
        origin.1 + by
    )
}

/// The hand's path in space (dashed, arrow at its end) with a dotted drop line from each of
/// its corners to the table, which shows how high the hand went.
fn draw_hand(c: &mut Canvas, cam: &Camera, origin: (f64, f64), path: &[[f32; 3]]) {
    let world: Vec<Vector3<f64>> = path
        .iter()
        .map(|p| Point3::new(p[0], p[1], p[2]).map(f64::from).coords * 100.0)
        .collect();
    let mut drops = String::new();
    for p in &world {
        if p.z > 0.5 {
            drops.push_str(&line(cam, origin, *p, Vector3::new(p.x, p.y, 0.0)));
        }
    }
    if !drops.is_empty() {
        let _ = writeln!(
            c.out,
            r##"<g stroke="#e67e00" stroke-width="0.7" stroke-dasharray="1 2" opacity="0.7">{drops}</g>"##
        );
    }
    let screen: Vec<(f64, f64)> = world
        .iter()
        .map(|p| {
            let (x, y) = cam.project(p);
            (origin.0 + x, origin.1 + y)
        })
        .collect();
    if let Some((sx, sy)) = hand_polyline(c, &screen) {
        let _ = writeln!(
            c.out,
            r##"<circle cx="{sx:.1}" cy="{sy:.1}" r="3" fill="#e67e00"/>"##
        );
    }
}
