//! The rigid motion of a wall: a translation and a rotation about an axis through a pivot
//! that travels with the wall.

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// A rigid motion: the wall translates with `velocity` u and turns with `angular_velocity` ω
/// about an axis through `pivot` a (at time 0; the pivot moves with the wall, a + u t).
/// Every point of the wall moves with u + ω × (p − a − u t).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// Translational velocity u.
    pub velocity: DVec3,
    /// Angular velocity ω.
    pub angular_velocity: DVec3,
    /// A point a of the rotation axis at time 0.
    pub pivot: DVec3,
}

impl Motion {
    /// Whether the wall neither translates nor turns.
    #[inline]
    pub fn is_rest(&self) -> bool {
        self.velocity == DVec3::ZERO && self.angular_velocity == DVec3::ZERO
    }

    /// The pivot at time `t`, a + u t.
    #[inline]
    pub fn pivot_at(&self, t: f64) -> DVec3 {
        self.pivot + self.velocity * t
    }

    /// Velocity u + ω × (p − a − u t) of the wall's point at `p` at time `t` (exactly u
    /// without rotation).
    #[inline]
    pub fn velocity_at(&self, p: DVec3, t: f64) -> DVec3 {
        if self.angular_velocity == DVec3::ZERO {
            self.velocity
        } else {
            self.velocity + self.angular_velocity.cross(p - self.pivot_at(t))
        }
    }

    /// The rotation the wall has turned through by time `t`: angle |ω| t about ω̂.
    fn rotation(&self, t: f64) -> DQuat {
        let w = self.angular_velocity.length();
        if w == 0.0 {
            DQuat::IDENTITY
        } else {
            DQuat::from_axis_angle(self.angular_velocity / w, w * t)
        }
    }

    /// Where the point of the body that is at `x` at time `t` is at time `t + dt`:
    /// a(t + dt) + R(ω dt) (x − a(t)). Applied step after step it composes to the rigid
    /// motion exactly in real arithmetic (rotations about one axis add); used to carry a
    /// frozen sphere (docs/boundaries.md, "Carried frozen spheres").
    pub fn carry(&self, x: DVec3, t: f64, dt: f64) -> DVec3 {
        self.pivot_at(t + dt) + self.rotation(dt) * (x - self.pivot_at(t))
    }

    /// Where the point now at `x` (time `t`) was at time 0 in the wall's frame: the wall's
    /// motion undone, R(−ω t) (x − a − u t) + a.
    pub(crate) fn undo(&self, x: DVec3, t: f64) -> DVec3 {
        self.rotation(t).inverse() * (x - self.pivot_at(t)) + self.pivot
    }

    /// A direction of the wall's frame at time 0, turned to where it points at time `t`.
    pub(crate) fn turn(&self, d: DVec3, t: f64) -> DVec3 {
        self.rotation(t) * d
    }
}

/// Whether unit vectors `a` and `b` are parallel (either sense) to round-off.
pub(crate) fn parallel(a: DVec3, b: DVec3) -> bool {
    a.normalize_or_zero().cross(b.normalize_or_zero()).length() < 1e-12
}

/// Whether the line through `p` along unit `d` passes through `q` (to round-off relative
/// to `scale`).
pub(crate) fn on_line(q: DVec3, p: DVec3, d: DVec3, scale: f64) -> bool {
    (q - p).cross(d).length() <= 1e-12 * scale.max((q - p).length())
}
