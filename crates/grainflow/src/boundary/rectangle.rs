//! A finite plane wall: a rectangle, touched on either side, on its face, its edges and its
//! corners.

use super::motion::Motion;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A rectangle with centre `centre`, unit `normal`, in-plane unit axes `edge_u` and
/// `edge_v = normal × edge_u`, half-lengths `half_u`, `half_v` along them, moving rigidly
/// (see [`Motion`]). Spheres touch it from either side: the contact is with its nearest
/// point (face, edge or corner), so the normal of an edge or corner contact runs from the
/// sphere centre to that edge or corner.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rectangle {
    /// Centre (at time 0).
    pub centre: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// Unit in-plane axis of the first pair of edges (perpendicular to `normal`).
    pub edge_u: DVec3,
    /// Half-length along `edge_u`.
    pub half_u: f64,
    /// Half-length along `normal × edge_u`.
    pub half_v: f64,
    /// Material index (into the scenario's material table).
    pub material: u16,
    /// Translational velocity u.
    pub velocity: DVec3,
    /// Angular velocity ω.
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0, and the point its torque is taken about.
    pub pivot: DVec3,
}

impl Rectangle {
    /// A rectangle at rest; `normal` is normalised and `edge_u` made perpendicular to it
    /// and normalised (it must not be parallel to `normal`).
    pub fn new(
        centre: DVec3,
        normal: DVec3,
        edge_u: DVec3,
        half_u: f64,
        half_v: f64,
        material: u16,
    ) -> Self {
        let normal = normal.normalize();
        let edge_u = (edge_u - edge_u.dot(normal) * normal).normalize();
        Rectangle {
            centre,
            normal,
            edge_u,
            half_u,
            half_v,
            material,
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            pivot: centre,
        }
    }

    /// Distance from `x` to the nearest point of the rectangle (≥ 0) and the unit normal
    /// from `x` towards it, at time 0. A centre exactly on the rectangle has no direction;
    /// it gets the rectangle's normal.
    pub(crate) fn nearest(&self, x: DVec3) -> (f64, DVec3) {
        let edge_v = self.normal.cross(self.edge_u);
        let d = x - self.centre;
        let u = d.dot(self.edge_u).clamp(-self.half_u, self.half_u);
        let v = d.dot(edge_v).clamp(-self.half_v, self.half_v);
        let towards = self.centre + u * self.edge_u + v * edge_v - x;
        let distance = towards.length();
        if distance > 0.0 {
            (distance, towards / distance)
        } else {
            (0.0, -self.normal)
        }
    }

    /// The rectangle's rigid motion.
    pub fn motion(&self) -> Motion {
        Motion {
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
            pivot: self.pivot,
        }
    }

    /// Whether the motion carries the rectangle onto itself: only at rest.
    pub fn keeps_its_place(&self) -> bool {
        self.motion().is_rest()
    }
}

impl fmt::Display for Rectangle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rectangle centred at {} with normal {}, {} × {}",
            self.centre,
            self.normal,
            2.0 * self.half_u,
            2.0 * self.half_v
        )
    }
}
