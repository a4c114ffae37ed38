//! Perception with the paper's discretisation: states → [`Percepts`], outcomes → [`Effects`].
//!
//! Cluster numbers are 1-based, as in the paper:
//! - relative distance (centre to centre, cm): 1 if d < 6, 2 if d < 10, 3 if d < 14, else 4;
//! - displacement magnitude (planar, cm): 1 if m < 1, 2 if m < 3, 3 if m < 5, else 4;
//! - orientation (relative position, or displacement direction): 8 sectors of 45° *centred*
//!   on the axes, S = 1 + ⌊((θ + 22.5) mod 360) / 45⌋ with θ = atan2(dy, dx) in degrees:
//!   1 right, 2 right-away, 3 away, 4 left-away, 5 left, 6 left-near, 7 near, 8 right-near.
//!   (The paper says only "8 clusters of 45°"; centring keeps pure left/right/away/near off a
//!   boundary.) A displacement in cluster 1 has no direction.
//!
//! Positions are read to 1 µm and distances and angles compared after rounding to 1e-6 of
//! their unit, so boundaries written in a scene (objects exactly 6 cm apart) are honoured
//! despite f32 poses and decimal arithmetic.
//!
//! Optional Gaussian position noise (σ in cm, the paper's segmentation error ≈ 1 cm) is drawn
//! per object from a seeded stream, so one state always reads the same way for one seed.

use super::rng::{derive, Rng};
use super::{actions::Outcome, Shape, State};
use nalgebra::Vector2;

/// Relative-distance cluster of a centre distance in cm.
pub fn rel_dist_cluster(d_cm: f64) -> u8 {
    if d_cm < 6.0 {
        1
    } else if d_cm < 10.0 {
        2
    } else if d_cm < 14.0 {
        3
    } else {
        4
    }
}

/// Displacement-magnitude cluster of a planar displacement in cm.
pub fn disp_mag_cluster(m_cm: f64) -> u8 {
    if m_cm < 1.0 {
        1
    } else if m_cm < 3.0 {
        2
    } else if m_cm < 5.0 {
        3
    } else {
        4
    }
}

/// Orientation sector (1..8) of an angle in degrees.
pub fn sector(theta_deg: f64) -> u8 {
    1 + (((theta_deg + 22.5).rem_euclid(360.0)) / 45.0)
        .floor()
        .min(7.0) as u8
}

/// Rounds a measurement to 1e-6 of its unit, so that a distance of 14 cm computed from two
/// decimal positions (13.999999999999998) falls on the boundary the user wrote.
fn snap(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}

/// Centre distance (cm) of two perceived positions.
pub fn distance(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    snap((b - a).norm())
}

/// Orientation sector of a planar vector.
pub fn sector_of(v: Vector2<f64>) -> u8 {
    sector(snap(v.y.atan2(v.x).to_degrees()))
}

/// The sector seen from the other object: S(B, A) from S(A, B).
pub fn opposite_sector(s: u8) -> u8 {
    (s - 1 + 4) % 8 + 1
}

pub const SECTOR_NAMES: [&str; 8] = [
    "right",
    "right_away",
    "away",
    "left_away",
    "left",
    "left_near",
    "near",
    "right_near",
];

/// Reading of one object.
#[derive(Clone, Debug, PartialEq)]
pub struct Seen {
    pub name: String,
    pub shape: Shape,
    /// Perceived centre on the table (cm).
    pub xy: Vector2<f64>,
}

/// The perceived state.
#[derive(Clone, Debug, PartialEq)]
pub struct Percepts {
    pub objects: Vec<Seen>,
    /// Pairs (i < j) in contact (from the exact poses: contact is seen from the overlap of the
    /// segmented areas, which noise of a centimetre does not change).
    pub touching: Vec<(usize, usize)>,
}

impl Percepts {
    pub fn rel_dist(&self, a: usize, b: usize) -> u8 {
        rel_dist_cluster(distance(self.objects[a].xy, self.objects[b].xy))
    }

    pub fn rel_ori(&self, a: usize, b: usize) -> u8 {
        sector_of(self.objects[b].xy - self.objects[a].xy)
    }

    pub fn touches(&self, a: usize, b: usize) -> bool {
        self.touching.contains(&(a.min(b), a.max(b)))
    }
}

/// Perception noise: σ (cm) and the seed of this reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorNoise {
    pub sigma_cm: f64,
    pub seed: u64,
}

impl SensorNoise {
    pub const NONE: SensorNoise = SensorNoise {
        sigma_cm: 0.0,
        seed: 0,
    };
}

/// Perceived centres (cm) of a state's objects.
fn positions(state: &State, noise: &SensorNoise) -> Vec<Vector2<f64>> {
    state
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            // Rounded to 1 µm: poses are f32 metres, and 0.06f32 m is 5.99999986 cm, which
            // would put an object placed 6 cm away on the wrong side of a cluster boundary.
            let cm = |v: f32| (f64::from(v) * 1e6).round() / 1e4;
            let exact = Vector2::new(cm(o.pos[0]), cm(o.pos[1]));
            if noise.sigma_cm == 0.0 {
                return exact;
            }
            let mut rng = Rng::new(derive(noise.seed, 0x5e45, i as u64));
            exact + Vector2::new(rng.gaussian(), rng.gaussian()) * noise.sigma_cm
        })
        .collect()
}

/// Perceives a state; `touching` are the pairs in contact (see [`super::world::touching`]).
pub fn percepts(state: &State, touching: Vec<(usize, usize)>, noise: &SensorNoise) -> Percepts {
    let xy = positions(state, noise);
    let objects = state
        .objects
        .iter()
        .zip(xy)
        .map(|(o, xy)| Seen {
            name: o.name.clone(),
            shape: o.shape,
            xy,
        })
        .collect();
    Percepts { objects, touching }
}

/// One object's discretised displacement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Displacement {
    /// The planar displacement (cm).
    pub delta: Vector2<f64>,
    pub mag: u8,
    /// Sector of the displacement, `None` when `mag` is 1.
    pub ori: Option<u8>,
}

impl Displacement {
    pub fn of(delta: Vector2<f64>) -> Displacement {
        let mag = disp_mag_cluster(snap(delta.norm()));
        Displacement {
            delta,
            mag,
            ori: (mag > 1).then(|| sector_of(delta)),
        }
    }
}

/// The discretised effects of one action.
#[derive(Clone, Debug, PartialEq)]
pub struct Effects {
    /// Per object of the state after the action (an object inserted by it did not move).
    pub disp: Vec<Displacement>,
    /// Pairs (i < j) in contact at some moment of the action.
    pub contacts: Vec<(usize, usize)>,
    /// Pairs (i < j) already in contact before it.
    pub touching_before: Vec<(usize, usize)>,
    /// Objects whose up axis ended more than 45° from vertical.
    pub toppled: Vec<usize>,
}

impl Effects {
    pub fn contact(&self, a: usize, b: usize) -> bool {
        self.contacts.contains(&(a.min(b), a.max(b)))
    }
}

/// The effects of an outcome, with the states before and after read through the given noise
/// (so that they agree with [`percepts`] of the same states and seeds).
pub fn effects(outcome: &Outcome, before: &SensorNoise, after: &SensorNoise) -> Effects {
    let before = positions(&outcome.before, before);
    let after = positions(&outcome.after, after);
    let disp = after
        .iter()
        .enumerate()
        .map(|(i, a)| match before.get(i) {
            Some(b) => Displacement::of(a - b),
            None => Displacement::of(Vector2::zeros()),
        })
        .collect();
    let toppled = outcome
        .after
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| o.tilt() > std::f32::consts::FRAC_PI_4)
        .map(|(i, _)| i)
        .collect();
    Effects {
        disp,
        contacts: outcome.contacts.clone(),
        touching_before: outcome.touching_before.clone(),
        toppled,
    }
}

#[cfg(test)]
mod tests {
    use super::{disp_mag_cluster, opposite_sector, rel_dist_cluster, sector, sector_of};
    use nalgebra::Vector2;

    #[test]
    fn relative_distance_splits_at_6_10_14_cm() {
        let cases = [
            (0.0, 1),
            (5.999, 1),
            (6.0, 2),
            (9.999, 2),
            (10.0, 3),
            (13.999, 3),
            (14.0, 4),
            (80.0, 4),
        ];
        for (d, k) in cases {
            assert_eq!(rel_dist_cluster(d), k, "d = {d}");
        }
    }

    #[test]
    fn displacement_splits_at_1_3_5_cm() {
        let cases = [
            (0.0, 1),
            (0.999, 1),
            (1.0, 2),
            (2.999, 2),
            (3.0, 3),
            (4.999, 3),
            (5.0, 4),
            (30.0, 4),
        ];
        for (m, k) in cases {
            assert_eq!(disp_mag_cluster(m), k, "m = {m}");
        }
    }

    #[test]
    fn sectors_are_centred_on_the_axes() {
        let cases = [
            (0.0, 1),
            (22.499, 1),
            (22.5, 2),
            (45.0, 2),
            (90.0, 3),
            (135.0, 4),
            (180.0, 5),
            (-180.0, 5),
            (-135.0, 6),
            (-90.0, 7),
            (-45.0, 8),
            (-22.5, 1),
            (-22.501, 8),
            (337.5, 1),
            (359.9, 1),
        ];
        for (theta, s) in cases {
            assert_eq!(sector(theta), s, "theta = {theta}");
        }
        assert_eq!(sector_of(Vector2::new(-1.0, 0.0)), 5);
        assert_eq!(sector_of(Vector2::new(0.0, 1.0)), 3);
        for s in 1..=8 {
            assert_eq!(opposite_sector(opposite_sector(s)), s);
            assert_eq!(opposite_sector(s), sector(f64::from(s - 1) * 45.0 + 180.0));
        }
    }
}
