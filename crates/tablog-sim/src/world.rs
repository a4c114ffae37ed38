//! The rapier3d scene: [`State`] → a stepping physics world → [`State`].
//!
//! A fixed table (top at z = 0), one kinematic hand (a 2 × 7 × 3 cm box whose thin axis is
//! its local x, the striking face), and one dynamic body per object: 5 cm cubes and 5 × 6 cm
//! cylinders of wood (density 600 kg/m³, so about 75 g and 71 g), friction 0.4, no bounce.
//! Fixed step 1/240 s; `length_unit` 0.1 because the bodies are centimetre-sized; contact
//! recycling off, because with it a slow kinematic hand tunnels into an object before the
//! contact is recomputed (see ../shared/docs/tabletop.md, "Pitfalls").

use super::{Object, Shape, State};
use rapier3d::math::{Pose, Rotation, Vector};
use rapier3d::parry::query;
use rapier3d::prelude::{
    Collider, ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    RigidBodyType,
};
use std::collections::BTreeSet;

/// Time step (s). Part of the model: outcomes change with it.
pub const DT: f32 = 1.0 / 240.0;
/// Half extents of the hand box (m): thin along local x.
pub const HAND_HALF: [f32; 3] = [0.01, 0.035, 0.015];
/// Where the hand waits between actions (out of reach of every object).
pub const PARK: [f32; 3] = [0.0, -0.45, 0.3];
/// Two bodies closer than this (m) are in contact.
pub const CONTACT_EPS: f32 = 1e-3;
const DENSITY: f32 = 600.0;
const FRICTION: f32 = 0.4;
const TABLE_HALF: [f32; 3] = [0.5, 0.4, 0.02];
const TABLE_CENTRE: [f32; 3] = [0.0, 0.1, -0.02];
/// Settling: every object slower than these for `SETTLE_STEPS` steps, at most `MAX_SETTLE` steps.
const SETTLE_V: f32 = 1e-3;
const SETTLE_W: f32 = 1e-2;
const SETTLE_STEPS: usize = 24;
const MAX_SETTLE: usize = 480;

/// The table's extent on the plane (m): x range and y range.
pub fn table_rect() -> ([f32; 2], [f32; 2]) {
    (
        [
            TABLE_CENTRE[0] - TABLE_HALF[0],
            TABLE_CENTRE[0] + TABLE_HALF[0],
        ],
        [
            TABLE_CENTRE[1] - TABLE_HALF[1],
            TABLE_CENTRE[1] + TABLE_HALF[1],
        ],
    )
}

struct Body {
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// A live physics world built from a state.
pub struct World {
    pw: PhysicsWorld,
    hand: RigidBodyHandle,
    bodies: Vec<Body>,
    meta: Vec<(String, Shape)>,
    /// Object-object pairs (i < j) seen in contact since the last [`World::take_contacts`].
    contacts: BTreeSet<(usize, usize)>,
    /// The object attached to the hand, with its pose relative to the hand.
    carried: Option<(usize, Pose)>,
    pub steps: usize,
}

fn vec3(a: [f32; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

fn object_collider(shape: Shape) -> ColliderBuilder {
    let c = match shape {
        Shape::Cube => ColliderBuilder::cuboid(0.025, 0.025, 0.025),
        // rapier's cylinders stand along y; turn it to stand along z.
        Shape::Cylinder => ColliderBuilder::cylinder(shape.half_height(), shape.half_width())
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0)),
    };
    c.density(DENSITY).friction(FRICTION).restitution(0.0)
}

impl World {
    /// Builds the world with every object at rest at its pose and the hand parked.
    pub fn from_state(state: &State) -> World {
        let mut pw = PhysicsWorld::new();
        pw.gravity = Vector::new(0.0, 0.0, -9.81);
        pw.integration_parameters.dt = DT;
        pw.integration_parameters.length_unit = 0.1;
        pw.integration_parameters.contact_recycling = false;
        pw.insert(
            RigidBodyBuilder::fixed().translation(vec3(TABLE_CENTRE)),
            ColliderBuilder::cuboid(TABLE_HALF[0], TABLE_HALF[1], TABLE_HALF[2]).friction(FRICTION),
        );
        let (hand, _) = pw.insert(
            RigidBodyBuilder::kinematic_position_based().translation(vec3(PARK)),
            ColliderBuilder::cuboid(HAND_HALF[0], HAND_HALF[1], HAND_HALF[2]).friction(0.6),
        );
        let mut bodies = Vec::new();
        for o in &state.objects {
            let pose = Pose::from_parts(
                vec3(o.pos),
                Rotation::from_xyzw(o.rot[0], o.rot[1], o.rot[2], o.rot[3]),
            );
            let (body, collider) = pw.insert(
                RigidBodyBuilder::dynamic().pose(pose).can_sleep(false),
                object_collider(o.shape),
            );
            bodies.push(Body { body, collider });
        }
        let meta = state
            .objects
            .iter()
            .map(|o| (o.name.clone(), o.shape))
            .collect();
        World {
            pw,
            hand,
            bodies,
            meta,
            contacts: BTreeSet::new(),
            carried: None,
            steps: 0,
        }
    }

    /// The current poses as a state.
    pub fn state(&self) -> State {
        let objects = self
            .bodies
            .iter()
            .zip(&self.meta)
            .map(|(b, (name, shape))| {
                let p = self.pw.bodies[b.body].position();
                let t = p.translation;
                let r = p.rotation;
                Object {
                    name: name.clone(),
                    shape: *shape,
                    pos: [t.x, t.y, t.z],
                    rot: [r.x, r.y, r.z, r.w],
                }
            })
            .collect();
        State { objects }
    }

    pub fn hand_pose(&self) -> Pose {
        *self.pw.bodies[self.hand].position()
    }

    /// Teleports the hand (zero velocity: nothing is struck by the jump).
    pub fn jump_hand(&mut self, pose: Pose) {
        self.pw.bodies[self.hand].set_position(pose, true);
    }

    /// One physics step with the hand driven to `hand_next`; a carried object follows it.
    pub fn step_hand(&mut self, hand_next: Pose) {
        self.pw.bodies[self.hand].set_next_kinematic_position(hand_next);
        if let Some((i, offset)) = self.carried {
            let b = self.bodies[i].body;
            self.pw.bodies[b].set_next_kinematic_position(hand_next * offset);
        }
        self.step();
    }

    fn step(&mut self) {
        self.pw.step();
        self.steps += 1;
        self.record_contacts();
    }

    fn record_contacts(&mut self) {
        for i in 0..self.bodies.len() {
            for j in i + 1..self.bodies.len() {
                let touching = self
                    .pw
                    .narrow_phase
                    .contact_pair(self.bodies[i].collider, self.bodies[j].collider)
                    .is_some_and(|p| {
                        p.manifolds()
                            .iter()
                            .any(|m| m.points.iter().any(|c| c.dist < CONTACT_EPS))
                    });
                if touching {
                    self.contacts.insert((i, j));
                }
            }
        }
    }

    /// The contact pairs seen since the last call.
    pub fn take_contacts(&mut self) -> BTreeSet<(usize, usize)> {
        std::mem::take(&mut self.contacts)
    }

    /// Attaches object `i` to the hand (a kinematic carry, as a firm grip).
    pub fn attach(&mut self, i: usize) {
        let b = self.bodies[i].body;
        let offset = self.hand_pose().inverse() * *self.pw.bodies[b].position();
        self.pw.bodies[b].set_body_type(RigidBodyType::KinematicPositionBased, true);
        self.carried = Some((i, offset));
    }

    /// Lets the carried object go, at rest (no inferred kinematic velocity carries over).
    pub fn release(&mut self) {
        if let Some((i, _)) = self.carried.take() {
            let b = &mut self.pw.bodies[self.bodies[i].body];
            b.set_body_type(RigidBodyType::Dynamic, true);
            b.set_linvel(Vector::ZERO, true);
            b.set_angvel(Vector::ZERO, true);
        }
    }

    /// Steps with the hand still until every object has come to rest (or 2 s have passed).
    pub fn settle(&mut self) {
        let hand = self.hand_pose();
        let mut calm = 0;
        for _ in 0..MAX_SETTLE {
            self.step_hand(hand);
            let still = self.bodies.iter().all(|b| {
                let rb = &self.pw.bodies[b.body];
                rb.linvel().length() < SETTLE_V && rb.angvel().length() < SETTLE_W
            });
            calm = if still { calm + 1 } else { 0 };
            if calm >= SETTLE_STEPS {
                break;
            }
        }
    }

    /// Pairs of objects (i < j) closer than [`CONTACT_EPS`] right now (exact distance query).
    pub fn touching(&self) -> Vec<(usize, usize)> {
        self.pairs_where(|a, b| {
            query::distance(a.position(), a.shape(), b.position(), b.shape())
                .is_ok_and(|d| d.distance < CONTACT_EPS)
        })
    }

    /// Pairs of objects (i < j) that interpenetrate by more than [`CONTACT_EPS`].
    pub fn overlapping(&self) -> Vec<(usize, usize)> {
        self.pairs_where(|a, b| {
            query::contact(a.position(), a.shape(), b.position(), b.shape(), 0.0)
                .is_ok_and(|c| c.is_some_and(|c| c.dist < -CONTACT_EPS))
        })
    }

    /// Pairs of objects (i < j) whose colliders satisfy `test`.
    fn pairs_where(&self, test: impl Fn(&Collider, &Collider) -> bool) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..self.bodies.len() {
            for j in i + 1..self.bodies.len() {
                let a = &self.pw.colliders[self.bodies[i].collider];
                let b = &self.pw.colliders[self.bodies[j].collider];
                if test(a, b) {
                    out.push((i, j));
                }
            }
        }
        out
    }
}

/// Object pairs (i < j) of a state that touch (within [`CONTACT_EPS`]).
pub fn touching(state: &State) -> Vec<(usize, usize)> {
    World::from_state(state).touching()
}
