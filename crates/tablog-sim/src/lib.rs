//! The simulated robot tabletop: physics, actions, perception, pictures, exploration.
//!
//! Input: a [`State`] (named cubes and cylinders with poses) and an [`actions::Action`].
//! Output: an [`actions::Outcome`] (the next state, the hand's path, the contacts), which
//! [`perception`] turns into the paper's discretised properties and effects.
//!
//! This module knows nothing about terms or ProbLog; the `tablog-tabletop` crate is the only bridge.
//! Every outcome is a pure function of (state, action, noise seed): each action rebuilds the
//! rapier world from the state's poses (`world::World::from_state`), so an imagined action and
//! the real one give bit-identical results, and so does every run on the same build.
//!
//! Frame: x = the robot's right, y = away from the robot, z = up, origin on the table
//! surface. SI units (metres, f32 as rapier uses) inside; perception reports centimetres.
//!
//! Entry points, one per concern:
//! - [`actions::execute`]: state × action × noise → outcome (uses [`world`] for the physics);
//! - [`perception::percepts`] / [`perception::effects`]: states → discretised properties/effects;
//! - [`render::svg`]: frames → a top-down SVG strip;
//! - [`explore::run`]: seed × count → trial rows; [`explore::csv`] writes them.

#![forbid(unsafe_code)]

pub mod actions;
pub mod explore;
pub mod perception;
pub mod render;
pub mod rng;
pub mod world;

use std::fmt;

/// The two object shapes of the paper (its rules write `sq` and `cyl`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shape {
    /// A 5 cm wooden cube.
    Cube,
    /// A wooden cylinder, 5 cm across and 6 cm tall, standing on its base.
    Cylinder,
}

impl Shape {
    pub const ALL: [Shape; 2] = [Shape::Cube, Shape::Cylinder];

    pub fn name(self) -> &'static str {
        match self {
            Shape::Cube => "cube",
            Shape::Cylinder => "cylinder",
        }
    }

    /// Accepts our names and the paper's (`sq`, `cyl`).
    pub fn parse(s: &str) -> Option<Shape> {
        match s {
            "cube" | "sq" => Some(Shape::Cube),
            "cylinder" | "cyl" => Some(Shape::Cylinder),
            _ => None,
        }
    }

    /// Half the footprint width (m): the cube's half side, the cylinder's radius.
    pub fn half_width(self) -> f32 {
        0.025
    }

    /// Half the height (m).
    pub fn half_height(self) -> f32 {
        match self {
            Shape::Cube => 0.025,
            Shape::Cylinder => 0.03,
        }
    }
}

impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One object's pose: centre position (m) and orientation as a unit quaternion (x, y, z, w).
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub name: String,
    pub shape: Shape,
    pub pos: [f32; 3],
    pub rot: [f32; 4],
}

impl Object {
    /// An object resting upright on the table at (x, y) metres, turned `yaw` radians about z.
    pub fn resting(name: &str, shape: Shape, x: f32, y: f32, yaw: f32) -> Object {
        let (s, c) = (yaw * 0.5).sin_cos();
        Object {
            name: name.to_string(),
            shape,
            pos: [x, y, shape.half_height()],
            rot: [0.0, 0.0, s, c],
        }
    }

    /// Angle (radians) between the object's up axis and the world's z axis.
    pub fn tilt(&self) -> f32 {
        let [x, y, _, _] = self.rot;
        // z component of the rotated local z axis: 1 - 2(x^2 + y^2).
        (1.0 - 2.0 * (x * x + y * y)).clamp(-1.0, 1.0).acos()
    }

    /// Rotation about z (radians) of the object's local x axis projected on the table.
    pub fn yaw(&self) -> f32 {
        let [x, y, z, w] = self.rot;
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }
}

/// The world as a value: every object's pose, at rest. The hand is not part of it (it is
/// parked between actions).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct State {
    pub objects: Vec<Object>,
}

impl State {
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// A hash of every pose's exact bits: equal fingerprints mean bit-identical states.
    pub fn fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut mix = |w: u32| {
            h ^= u64::from(w);
            h = h.wrapping_mul(0x0100_0000_01b3);
        };
        for o in &self.objects {
            o.name.bytes().for_each(|b| mix(u32::from(b)));
            mix(o.shape as u32);
            o.pos
                .iter()
                .chain(o.rot.iter())
                .for_each(|v| mix(v.to_bits()));
        }
        h
    }
}

/// Why a simulation request cannot be carried out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("there is no object `{0}` on the table")]
    UnknownObject(String),
    #[error("an object named `{0}` is already on the table")]
    DuplicateObject(String),
    #[error("cannot {action}: {reason}")]
    ActionFailed { action: String, reason: String },
    #[error(
        "cannot parse action `{0}`: expected tap(O), push(O), grasp(O) or insert(O, cube|cylinder)"
    )]
    BadAction(String),
    #[error("objects `{0}` and `{1}` overlap in the scene")]
    Overlap(String, String),
}
