//! An infinite plane wall.

use super::WallContact;
use crate::hard::predict::gap_closing_time;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// An infinite plane through `point` with unit `normal` pointing into the domain, moving
/// along itself with `velocity`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plane {
    /// A point on the plane.
    pub point: DVec3,
    /// Unit normal pointing into the domain.
    pub normal: DVec3,
    /// Velocity of the surface (along the plane; zero for every wall a scenario builds).
    pub velocity: DVec3,
    /// Material index (into the scenario's material table).
    pub material: u16,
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
        }
    }

    /// See [`Wall::contact`](super::Wall::contact).
    #[inline]
    pub fn contact(&self, x: DVec3, r: f64) -> WallContact {
        let distance = (x - self.point).dot(self.normal);
        WallContact {
            distance,
            overlap: r - distance,
            normal: -self.normal,
            velocity: self.velocity,
        }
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
