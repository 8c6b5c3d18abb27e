//! A cylinder wall: a drum holding spheres inside, or a core with spheres outside.

use super::motion::{on_line, parallel, Motion};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The lateral surface of a circular cylinder: axis through `point` along unit `axis`,
/// radius `radius`, between axial coordinates `extent` = (s₀, s₁) measured from `point`
/// (infinite when `None`), open at both ends. With `inside` the spheres are inside it (a
/// drum, an outer ring), otherwise outside (an inner core). Moves rigidly ([`Motion`]).
///
/// Contact on the lateral surface has signed distance R − ρ inside (ρ the centre's
/// distance from the axis), ρ − R outside, and normal ±ρ̂ (radial), so a sphere pushed
/// past the surface is still pushed back. Beyond an end the nearest point is on the rim
/// circle, at distance √((ρ − R)² + (s − s_end)²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    /// A point of the axis (at time 0); axial coordinates are measured from it.
    pub point: DVec3,
    /// Unit axis direction.
    pub axis: DVec3,
    /// Radius R.
    pub radius: f64,
    /// Axial extent (s₀ < s₁); `None` for an infinite cylinder.
    pub extent: Option<(f64, f64)>,
    /// Spheres inside (true) or outside (false).
    pub inside: bool,
    /// Material index (into the scenario's material table).
    pub material: u16,
    /// Translational velocity u.
    pub velocity: DVec3,
    /// Angular velocity ω.
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0, and the point its torque is taken about.
    pub pivot: DVec3,
}

impl Cylinder {
    /// A cylinder at rest (`axis` normalised here), pivot at `point`.
    pub fn new(
        point: DVec3,
        axis: DVec3,
        radius: f64,
        extent: Option<(f64, f64)>,
        inside: bool,
        material: u16,
    ) -> Self {
        Cylinder {
            point,
            axis: axis.normalize(),
            radius,
            extent,
            inside,
            material,
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            pivot: point,
        }
    }

    /// Distance from `x` to the surface (signed on the lateral surface, positive on the
    /// spheres' side) and the unit normal from `x` towards it, at time 0.
    pub(crate) fn nearest(&self, x: DVec3) -> (f64, DVec3) {
        let (s, radial, rho) = axial_frame(self.point, self.axis, x);
        let (s0, s1) = self.extent.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        if (s0..=s1).contains(&s) {
            if self.inside {
                (self.radius - rho, radial)
            } else {
                (rho - self.radius, -radial)
            }
        } else {
            let end = s.clamp(s0, s1);
            towards(x, self.point + end * self.axis + self.radius * radial)
        }
    }

    /// The cylinder's rigid motion.
    pub fn motion(&self) -> Motion {
        Motion {
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
            pivot: self.pivot,
        }
    }

    /// Whether the motion carries the cylinder onto itself: turning about its own axis
    /// (or not at all) and, when infinite, sliding along it.
    pub fn keeps_its_place(&self) -> bool {
        let m = self.motion();
        let slides = match self.extent {
            None => m.velocity == DVec3::ZERO || parallel(m.velocity, self.axis),
            Some(_) => m.velocity == DVec3::ZERO,
        };
        let turns_about_axis = m.angular_velocity == DVec3::ZERO
            || (parallel(m.angular_velocity, self.axis)
                && on_line(m.pivot, self.point, self.axis, self.radius));
        slides && turns_about_axis
    }
}

/// Distance from `x` to the point `target` and the unit direction from `x` towards it (a
/// rim's nearest point, for the walls whose surface ends in one).
pub(crate) fn towards(x: DVec3, target: DVec3) -> (f64, DVec3) {
    let d = target - x;
    let distance = d.length();
    (distance, d / distance)
}

/// Axial coordinate s of `x` from `point` along unit `axis`, the unit radial direction ρ̂
/// from the axis to `x` and the distance ρ from the axis. On the axis ρ̂ is any
/// perpendicular direction.
pub(crate) fn axial_frame(point: DVec3, axis: DVec3, x: DVec3) -> (f64, DVec3, f64) {
    let d = x - point;
    let s = d.dot(axis);
    let off = d - s * axis;
    let rho = off.length();
    let radial = if rho > 0.0 {
        off / rho
    } else {
        axis.any_orthonormal_vector()
    };
    (s, radial, rho)
}

impl fmt::Display for Cylinder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cylinder of radius {} about the axis through {} along {}",
            self.radius, self.point, self.axis
        )
    }
}
