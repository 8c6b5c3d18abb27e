//! An infinite plane wall.

use super::motion::{parallel, Motion};
use super::WallContact;
use crate::hard::predict::gap_closing_time;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// An infinite plane through `point` with unit `normal` pointing into the domain, moving
/// rigidly (see [`Motion`]): translating with `velocity`, turning with `angular_velocity`
/// about an axis through `pivot`. A plane sliding along itself or turning about its normal
/// keeps its place and only reports its surface velocity; one moving along its normal (a
/// piston) or tilting moves its geometry with time ([`super::Wall::contact_at`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// A point on the plane (at time 0).
    pub point: DVec3,
    /// Unit normal pointing into the domain (at time 0).
    pub normal: DVec3,
    /// Translational velocity u (zero for the box's face walls).
    pub velocity: DVec3,
    /// Material index (into the scenario's material table).
    pub material: u16,
    /// Angular velocity ω (zero for the box's face walls).
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0; also the point the wall's torque is taken
    /// about. [`Plane::new`] puts it at `point`.
    pub pivot: DVec3,
}

impl Plane {
    /// A plane at rest through `point` with normal `normal` (normalised here) pointing into
    /// the domain.
    pub fn new(point: DVec3, normal: DVec3, material: u16) -> Self {
        Plane {
            point,
            normal: normal.normalize(),
            velocity: DVec3::ZERO,
            material,
            angular_velocity: DVec3::ZERO,
            pivot: point,
        }
    }

    /// See [`Wall::contact`](super::Wall::contact).
    #[inline]
    pub fn contact(&self, x: DVec3, r: f64) -> WallContact {
        let (distance, normal) = self.nearest(x);
        WallContact {
            distance,
            overlap: r - distance,
            normal,
            velocity: self.motion().velocity_at(x + distance * normal, 0.0),
        }
    }

    /// Signed distance from `x` (positive on the domain side) and the unit normal from `x`
    /// towards the plane, at time 0.
    #[inline]
    pub(crate) fn nearest(&self, x: DVec3) -> (f64, DVec3) {
        ((x - self.point).dot(self.normal), -self.normal)
    }

    /// The plane's rigid motion.
    #[inline]
    pub fn motion(&self) -> Motion {
        Motion {
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
            pivot: self.pivot,
        }
    }

    /// Whether the motion carries the plane onto itself: u along the plane, ω along the
    /// normal (or zero).
    pub fn keeps_its_place(&self) -> bool {
        let m = self.motion();
        m.velocity.dot(self.normal).abs() <= 1e-12 * m.velocity.length()
            && (m.angular_velocity == DVec3::ZERO || parallel(m.angular_velocity, self.normal))
    }

    /// See [`Wall::time_to_contact`](super::Wall::time_to_contact): the gap
    /// distance − r closes at the approach speed (v − u)·n̂ and acceleration g·n̂.
    #[inline]
    pub fn time_to_contact(&self, x: DVec3, v: DVec3, r: f64, g: DVec3) -> Option<f64> {
        let c = self.contact(x, r);
        gap_closing_time(c.distance - r, c.approach_speed(v), g.dot(c.normal))
    }
}

/// "z = 0" for a plane normal to an axis, "(x − p)·n̂ = 0" with p and n̂ written out otherwise.
impl fmt::Display for Plane {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (0..3).find(|&axis| self.normal[axis].abs() == 1.0) {
            Some(axis) => write!(f, "{} = {}", ["x", "y", "z"][axis], self.point[axis]),
            None => write!(f, "(x − {})·{} = 0", self.point, self.normal),
        }
    }
}
