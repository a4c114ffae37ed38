//! What a frame shows besides the scene from above: grid labels in cm and a 10 cm scale bar,
//! an inset of the whole table with the part in view, the side view (heights, lifts and
//! grasps), and the strip's legend.

use super::{hand_polyline, Canvas, Frame, SCALE};
use crate::world::table_rect;
use crate::Object;
use std::fmt::Write;

/// Height of the side view under each frame, in pixels (20 cm of height).
pub(super) const SIDE_H: f64 = 20.0 * SCALE + 16.0;

/// Height of the legend at the bottom of the strip (two rows when one is too narrow).
pub(super) const LEGEND_H: f64 = 42.0;

/// The x and y of the grid lines in cm along the frame's top and left edges, and a 10 cm
/// scale bar in its lower left corner.
pub(super) fn draw_scale(c: &mut Canvas, w: f64, h: f64) {
    let (ox, oy) = (c.ox, c.oy);
    let style = r##"font-size="8" fill="#8b6b3d""##;
    let mut gx = (c.x0 / 10.0).ceil() * 10.0;
    while (gx - c.x0) * SCALE < w - 12.0 {
        let (px, _) = c.px(gx, 0.0);
        let _ = writeln!(
            c.out,
            r#"<text x="{:.1}" y="{:.1}" {style}>{gx:.0}</text>"#,
            px + 2.0,
            oy + 9.0
        );
        gx += 10.0;
    }
    let mut gy = (c.y1 / 10.0).floor() * 10.0;
    while (c.y1 - gy) * SCALE < h - 12.0 {
        let (_, py) = c.px(0.0, gy);
        let _ = writeln!(
            c.out,
            r#"<text x="{:.1}" y="{:.1}" {style}>{gy:.0}</text>"#,
            ox + 2.0,
            py - 2.0
        );
        gy -= 10.0;
    }
    let _ = writeln!(
        c.out,
        r#"<text x="{:.1}" y="{:.1}" {style} text-anchor="end">x, y in cm</text>"#,
        ox + w - 3.0,
        oy + h - 4.0
    );
    let (bx, by) = (ox + 8.0, oy + h - 10.0);
    let bar = 10.0 * SCALE;
    let _ = writeln!(
        c.out,
        r##"<path d="M {bx:.1} {:.1} V {by:.1} H {:.1} V {:.1}" fill="none" stroke="#333" stroke-width="1.5"/>"##,
        by - 4.0,
        bx + bar,
        by - 4.0
    );
    c.text(bx + bar / 2.0, by - 3.0, 9.0, "middle", "10 cm");
}

/// The whole table, small, in the title row's right corner (above the frame), with the part
/// of it in view.
pub(super) fn draw_inset(c: &mut Canvas, w: f64) {
    let (tx, ty) = table_rect();
    let cm = |v: f32| f64::from(v) * 100.0;
    let (table_w, table_h) = (cm(tx[1]) - cm(tx[0]), cm(ty[1]) - cm(ty[0]));
    let k = INSET_W / table_w;
    let (ix, iy) = (c.ox + w - INSET_W, c.oy - table_h * k - 4.0);
    let _ = writeln!(
        c.out,
        r##"<rect x="{ix:.1}" y="{iy:.1}" width="{INSET_W}" height="{:.1}" fill="#f1e2c4" stroke="#8b6b3d" stroke-width="1"><title>the whole table ({table_w:.0} × {table_h:.0} cm); the frame shows the dark part</title></rect>"##,
        table_h * k
    );
    let (vx, vy) = (ix + (c.x0 - cm(tx[0])) * k, iy + (cm(ty[1]) - c.y1) * k);
    let _ = writeln!(
        c.out,
        r##"<rect x="{vx:.1}" y="{vy:.1}" width="{:.1}" height="{:.1}" fill="#8b6b3d" fill-opacity="0.35" stroke="#333" stroke-width="0.8"/>"##,
        w / SCALE * k,
        c.view_h / SCALE * k
    );
}

/// Width of the table inset in pixels.
const INSET_W: f64 = 40.0;

/// The frame seen from the robot's side (x across, height up): the objects as they stand or
/// lie, and the hand's path with its lifts, under the top view and on its x scale.
pub(super) fn side_view(c: &mut Canvas, f: &Frame, w: f64, h: f64) {
    let top = c.oy + h + 22.0;
    let base = top + SIDE_H - 10.0;
    let ox = c.ox;
    let _ = writeln!(
        c.out,
        r##"<rect x="{ox:.1}" y="{top:.1}" width="{w:.1}" height="{:.1}" fill="#fafafa" stroke="#ccc"/>"##,
        SIDE_H - 4.0
    );
    let _ = writeln!(
        c.out,
        r##"<line x1="{ox:.1}" y1="{base:.1}" x2="{:.1}" y2="{base:.1}" stroke="#8b6b3d" stroke-width="3"/>"##,
        ox + w
    );
    c.text(
        ox + 4.0,
        top + 11.0,
        9.0,
        "start",
        "side view (from the robot)",
    );
    let z = |z_cm: f64| base - z_cm.clamp(0.0, 20.0) * SCALE;
    for (i, o) in f.state.objects.iter().enumerate() {
        let (x, _) = c.at(o);
        let (half_w, half_h) = standing_extent(o);
        let colour = super::PALETTE[i % super::PALETTE.len()];
        let centre = f64::from(o.pos[2]) * 100.0;
        let (y_top, y_bottom) = (z(centre + half_h), z(centre - half_h));
        let rounded = if matches!(o.shape, crate::Shape::Cylinder) {
            r#" rx="3""#
        } else {
            ""
        };
        let _ = writeln!(
            c.out,
            r##"<rect x="{:.1}" y="{y_top:.1}" width="{:.1}" height="{:.1}"{rounded} fill="{colour}" fill-opacity="0.85" stroke="#222"/>"##,
            x - half_w * SCALE,
            2.0 * half_w * SCALE,
            (y_bottom - y_top).max(1.0)
        );
    }
    let points: Vec<(f64, f64)> = f
        .hand_path
        .iter()
        .map(|p| {
            (
                c.px(f64::from(p[0]) * 100.0, 0.0).0,
                z(f64::from(p[2]) * 100.0),
            )
        })
        .collect();
    hand_polyline(c, &points);
}

/// Half the width across x and half the height (cm) of an object as it rests: upright, or on
/// its side once toppled (its centre then lower than half its height).
fn standing_extent(o: &Object) -> (f64, f64) {
    let (w, h) = (
        f64::from(o.shape.half_width()),
        f64::from(o.shape.half_height()),
    );
    if f64::from(o.pos[2]) < 0.8 * h {
        (h * 100.0, w * 100.0)
    } else {
        (w * 100.0, h * 100.0)
    }
}

/// The rows under the strip naming its marks, within `width` pixels.
pub(super) fn legend(c: &mut Canvas, x: f64, y: f64, width: f64) {
    let items: [(&str, &str); 4] = [
        (
            r##"<line x1="0" y1="0" x2="26" y2="0" stroke="#111" stroke-width="2" marker-end="url(#arrow)"/>"##,
            "displacement",
        ),
        (
            r##"<line x1="0" y1="0" x2="26" y2="0" stroke="#e67e00" stroke-width="2" stroke-dasharray="6 3" marker-end="url(#arrow-hand)"/>"##,
            "hand path",
        ),
        (
            r##"<rect x="4" y="-7" width="14" height="14" fill="none" stroke="#777" stroke-dasharray="4 3"/>"##,
            "place before the action",
        ),
        (
            r##"<line x1="0" y1="0" x2="26" y2="0" stroke="#e00" stroke-width="2" stroke-dasharray="2 2"/>"##,
            "contact during the action",
        ),
    ];
    let (mut at, mut y) = (x, y);
    for (mark, label) in items {
        let item_w = 40.0 + 6.0 * label.len() as f64;
        if at > x && at + item_w > x + width {
            (at, y) = (x, y + 18.0);
        }
        let _ = writeln!(
            c.out,
            r#"<g transform="translate({at:.1} {y:.1})">{mark}</g>"#
        );
        c.text(at + 32.0, y + 4.0, 11.0, "start", label);
        at += item_w;
    }
}
