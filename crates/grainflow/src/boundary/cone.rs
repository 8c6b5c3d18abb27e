//! A cone wall: a frustum holding spheres inside, the funnel of a hopper.

use super::cylinder::{axial_frame, towards};
use super::motion::{on_line, parallel, Motion};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The inner surface of a truncated cone: axis through `point` along unit `axis`, radius
/// `radii.0` at axial coordinate `extent.0` and `radii.1` at `extent.1` (measured from
/// `point`, s₀ < s₁), open at both ends; the spheres are inside. Moves rigidly
/// ([`Motion`]).
///
/// In the half-plane of the axis and the centre (coordinates s, ρ) the surface is the
/// segment from (s₀, R₀) to (s₁, R₁). Its nearest point to (s, ρ) lies inside the segment
/// or at an end: inside, the distance is signed (positive towards the axis) and the normal
/// is the segment's outward normal n̂ = (n_s, n_ρ) turned into space, n_s ŝ + n_ρ ρ̂; at an
/// end it is the rim circle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cone {
    /// A point of the axis (at time 0); axial coordinates are measured from it.
    pub point: DVec3,
    /// Unit axis direction.
    pub axis: DVec3,
    /// Radii (R₀, R₁) at the two ends (≥ 0, not both 0).
    pub radii: (f64, f64),
    /// Axial coordinates (s₀, s₁) of the two ends, s₀ < s₁.
    pub extent: (f64, f64),
    /// Material index (into the scenario's material table).
    pub material: u16,
    /// Translational velocity u.
    pub velocity: DVec3,
    /// Angular velocity ω.
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0, and the point its torque is taken about.
    pub pivot: DVec3,
}

impl Cone {
    /// A frustum at rest (`axis` normalised here), pivot at `point`.
    pub fn new(
        point: DVec3,
        axis: DVec3,
        radii: (f64, f64),
        extent: (f64, f64),
        material: u16,
    ) -> Self {
        Cone {
            point,
            axis: axis.normalize(),
            radii,
            extent,
            material,
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            pivot: point,
        }
    }

    /// Distance from `x` to the surface (signed inside the segment, positive on the axis
    /// side) and the unit normal from `x` towards it, at time 0.
    pub(crate) fn nearest(&self, x: DVec3) -> (f64, DVec3) {
        let (s, radial, rho) = axial_frame(self.point, self.axis, x);
        let p0 = DVec2::new(self.extent.0, self.radii.0);
        let p1 = DVec2::new(self.extent.1, self.radii.1);
        let q = DVec2::new(s, rho);
        let along = p1 - p0;
        let t = (q - p0).dot(along) / along.length_squared();
        if (0.0..=1.0).contains(&t) {
            let tangent = along.normalize();
            // Outward: away from the axis (s₁ > s₀ makes the ρ component positive).
            let outward = DVec2::new(-tangent.y, tangent.x);
            let distance = (p0 - q).dot(outward);
            (distance, outward.x * self.axis + outward.y * radial)
        } else {
            let end = if t < 0.0 { p0 } else { p1 };
            towards(x, self.point + end.x * self.axis + end.y * radial)
        }
    }

    /// The cone's rigid motion.
    pub fn motion(&self) -> Motion {
        Motion {
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
            pivot: self.pivot,
        }
    }

    /// Whether the motion carries the cone onto itself: not translating, turning about its
    /// own axis or not at all.
    pub fn keeps_its_place(&self) -> bool {
        let m = self.motion();
        let scale = self.radii.0.max(self.radii.1);
        m.velocity == DVec3::ZERO
            && (m.angular_velocity == DVec3::ZERO
                || (parallel(m.angular_velocity, self.axis)
                    && on_line(m.pivot, self.point, self.axis, scale)))
    }
}

impl fmt::Display for Cone {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cone about the axis through {} along {}, radius {} at {} to {} at {}",
            self.point, self.axis, self.radii.0, self.extent.0, self.radii.1, self.extent.1
        )
    }
}
