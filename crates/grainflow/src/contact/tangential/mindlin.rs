//! Mindlin's tangential loading curve, eq. 25.14, on a Hertzian contact.
//!
//! For spheres pressed together by N with contact radius a, a tangential surface
//! displacement δ growing from zero is resisted by (Mindlin 1949; Johnson 1985, eq. 7.42)
//!
//! T = μN [1 − (1 − δ/δ_f)^{3/2}],   δ_f = 3 μ N / (16 G* a),
//!
//! up to full sliding at δ = δ_f, where T = μN. The initial stiffness is dT/dδ = 8 G* a.
//! G* is the effective shear modulus 1/G* = (2 − ν_a)/G_a + (2 − ν_b)/G_b
//! ([`crate::material::effective_shear_modulus`]); the chapter's form with
//! 16 G a / (3 (2 − ν)) is the sphere-on-rigid-flat case G* = G/(2 − ν). The contact radius
//! is Johnson's a = √(R* α) from the normal part ([`crate::contact::NormalForce`]), not the
//! chapter's misprinted (E* N R)^{1/3} (docs/conventions.md §4).
//!
//! History: the contact stores the tangential force T (rotated into the current tangent
//! plane each step, keeping |T|). A step first finds where T lies on the curve of the
//! *current* N and a, δ = δ_f [1 − (1 − |T|/μN)^{2/3}] along −T̂, adds the displacement of the
//! step v_s Δt, and evaluates 25.14 there (|s| capped at δ_f: sliding). Holding T rather
//! than δ while N and a change is what keeps the model from creating energy: a stored δ
//! would make T, and the stored energy, grow by themselves as the contact loads (the spring
//! stiffens under a fixed δ), which in an oblique impact feeds the rebound spin. At fixed N
//! the model is exactly 25.14.
//!
//! The curve is used as a nonlinear-elastic spring: on a load reversal it retraces the
//! loading curve, without Mindlin–Deresiewicz hysteresis — for that use
//! [`super::WaltonFriction`] with γ = 1/3, which follows this same curve on first loading.

use super::{rotate_into_tangent_plane, TangentialLaw};
use crate::contact::{ContactKinematics, NormalForce, StoredIn, TangentialHistory};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Parameters of the Mindlin model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mindlin {
    /// Effective shear modulus G* of the material pair.
    pub shear_modulus: f64,
    /// Friction coefficient μ.
    pub friction: f64,
}

impl Mindlin {
    /// Full-slip displacement δ_f = 3 μ N / (16 G* a).
    #[inline]
    pub fn full_slip_displacement(&self, normal_force: f64, contact_radius: f64) -> f64 {
        if contact_radius > 0.0 {
            3.0 * self.friction * normal_force / (16.0 * self.shear_modulus * contact_radius)
        } else {
            0.0
        }
    }

    /// The displacement δ ≤ δ_f at which 25.14 gives the force `force` (its inverse).
    #[inline]
    fn displacement_of(&self, force: f64, normal_force: f64, df: f64) -> f64 {
        let x = (force / (self.friction * normal_force)).min(1.0);
        df * (1.0 - (1.0 - x).powf(2.0 / 3.0))
    }

    /// Magnitude of the tangential force at displacement `delta` (eq. 25.14).
    #[inline]
    pub fn force_magnitude(&self, delta: f64, normal_force: f64, contact_radius: f64) -> f64 {
        let df = self.full_slip_displacement(normal_force, contact_radius);
        if df <= 0.0 {
            return 0.0;
        }
        let x = (delta / df).min(1.0);
        self.friction * normal_force * (1.0 - (1.0 - x).powf(1.5))
    }
}

/// What a Mindlin contact remembers: the force T of eq. 25.14 (see the module documentation
/// for why the force and not the displacement) and the normal force it was set at.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MindlinHistory {
    /// Tangential force T on b after the last update.
    pub force: DVec3,
    /// Normal force N (≥ 0) at the last update, for the stored elastic energy.
    pub normal_force: f64,
}

impl StoredIn<TangentialHistory> for MindlinHistory {
    #[inline(always)]
    fn load(slot: &TangentialHistory) -> Self {
        MindlinHistory {
            force: slot.vector,
            normal_force: slot.scalars[1],
        }
    }

    #[inline(always)]
    fn store(self, slot: &mut TangentialHistory) {
        slot.vector = self.force;
        slot.scalars[1] = self.normal_force;
    }
}

impl TangentialLaw for Mindlin {
    type History = MindlinHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, n: &NormalForce, history: &mut MindlinHistory) -> DVec3 {
        let normal_force = n.force.max(0.0);
        history.normal_force = normal_force;
        let df = self.full_slip_displacement(normal_force, n.contact_radius);
        if df <= 0.0 {
            history.force = DVec3::ZERO;
            return DVec3::ZERO;
        }
        let t = rotate_into_tangent_plane(history.force, k.normal);
        let s = -t.normalize_or_zero() * self.displacement_of(t.length(), normal_force, df)
            + k.slip_velocity * k.dt;
        let delta = s.length();
        let t_new = if delta > 0.0 {
            -s * (self.force_magnitude(delta, normal_force, n.contact_radius) / delta)
        } else {
            DVec3::ZERO
        };
        history.force = t_new;
        t_new
    }

    fn elastic_energy(&self, k: &ContactKinematics, history: &MindlinHistory) -> f64 {
        // ∫₀^δ T dδ' = μN [δ − (2/5) δ_f (1 − (1 − δ/δ_f)^{5/2})].
        let a = (k.radius * k.overlap.max(0.0)).sqrt();
        let n = history.normal_force;
        let df = self.full_slip_displacement(n, a);
        if df <= 0.0 {
            return 0.0;
        }
        let delta = self.displacement_of(history.force.length(), n, df);
        self.friction * n * (delta - 0.4 * df * (1.0 - (1.0 - delta / df).powf(2.5)))
    }
}
