//! Walton's incrementally-slipping friction (Walton & Braun 1986; Walton 1993; docs/conventions.md §4).
//!
//! The contact stores the tangential force T itself. Each step the stored T is rotated into
//! the current tangent plane (keeping |T|), and the surface displacement of the step,
//! Δs = v_s Δt, is split into its part along the direction that loads the spring
//! (û = −T/|T|: a displacement along û makes |T| grow) and the part orthogonal to it.
//!
//! * Along û the stiffness falls as |T| approaches the Coulomb limit μN:
//!   - loading (|T| growing): k_t = k_t0 (1 − (|T| − T*)/(μN − T*))^γ,
//!   - unloading (|T| shrinking): k_t = k_t0 (1 − (T* − |T|)/(μN + T*))^γ,
//!
//!   where T* is the force at the last reversal of loading direction (0 for a new contact).
//!   A reversal therefore restarts at the initial stiffness k_t0: the contact unloads
//!   stiffer than it loaded, and reloads along a hysteresis loop back towards μN.
//!   T* is signed along the current force direction: when unloading carries T through zero
//!   its direction flips, T* changes sign and the motion is loading again.
//! * T* scales with the normal force, T* ← T* N/N_prev, so the loop shrinks and grows with it.
//! * The orthogonal part of Δs gets the initial stiffness k_t0.
//! * |T| is capped at μN (full sliding).
//!
//! With γ = 1/3 first loading follows Mindlin's curve (25.14) exactly:
//! dT/dδ = k_t0 (1 − T/μN)^{1/3} integrates to T = μN [1 − (1 − 2k_t0 δ/(3μN))^{3/2}], i.e.
//! [`super::Mindlin`] with k_t0 = 8 G* a. With γ = 0 the stiffness is always k_t0 and the model
//! is the Coulomb spring ([`super::CoulombSpring`] without dashpot), step for step. (As γ → 0
//! the two agree below the cap and for slip along a fixed line; at the cap a slip that turns
//! in the tangent plane turns T a little faster here, because no force is added along T
//! there, while the Coulomb spring adds k_t Δs and rescales.)

use super::{rotate_into_tangent_plane, TangentialLaw};
use crate::contact::{ContactKinematics, NormalForce, StoredIn, TangentialHistory};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Parameters of Walton's incrementally-slipping friction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaltonFriction {
    /// Initial tangential stiffness k_t0.
    pub stiffness: f64,
    /// Friction coefficient μ.
    pub friction: f64,
    /// Exponent γ in [0, 1] (1/3 mimics Mindlin, 0 is the Coulomb spring).
    pub exponent: f64,
}

impl WaltonFriction {
    /// k_t0 (1 − x)^γ for the fraction x = num/den of the way from T* to the limit.
    ///
    /// x = 0 while the force has not moved past T* (num ≤ 0; after T* grew with N), and
    /// x = 1 when there is no room left (den ≤ 0).
    #[inline]
    fn stiffness_at(&self, num: f64, den: f64) -> f64 {
        let x = if num <= 0.0 {
            0.0
        } else if den <= 0.0 {
            1.0
        } else {
            num / den
        };
        self.stiffness * (1.0 - x).clamp(0.0, 1.0).powf(self.exponent)
    }
}

/// What a contact under Walton's incremental slip remembers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaltonHistory {
    /// Tangential force T on b after the last update.
    pub force: DVec3,
    /// Turning-point force T* of the last load reversal, signed along the current direction
    /// of T (0 for a new contact).
    pub turning_force: f64,
    /// Normal force N (≥ 0) at the last update (T* scales with N).
    pub normal_force: f64,
    /// Whether the last increment unloaded T.
    pub unloading: bool,
}

impl StoredIn<TangentialHistory> for WaltonHistory {
    #[inline(always)]
    fn load(slot: &TangentialHistory) -> Self {
        let [turning_force, normal_force] = slot.scalars;
        WaltonHistory {
            force: slot.vector,
            turning_force,
            normal_force,
            unloading: slot.flag,
        }
    }

    #[inline(always)]
    fn store(self, slot: &mut TangentialHistory) {
        slot.vector = self.force;
        slot.scalars = [self.turning_force, self.normal_force];
        slot.flag = self.unloading;
    }
}

impl TangentialLaw for WaltonFriction {
    type History = WaltonHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, n: &NormalForce, h: &mut WaltonHistory) -> DVec3 {
        let normal_force = n.force.max(0.0);
        let cap = self.friction * normal_force;
        if h.normal_force > 0.0 {
            h.turning_force *= normal_force / h.normal_force;
        }
        h.normal_force = normal_force;

        let t = rotate_into_tangent_plane(h.force, k.normal);
        let ds = k.slip_velocity * k.dt;
        let f = t.length();
        let u = if f > 0.0 {
            -t / f
        } else {
            ds.normalize_or_zero()
        };
        let dx = ds.dot(u);
        let perp = ds - dx * u;
        if dx != 0.0 && (dx < 0.0) != h.unloading {
            h.unloading = dx < 0.0;
            h.turning_force = f;
        }
        let ts = h.turning_force;
        let kt = if h.unloading {
            self.stiffness_at(ts - f, cap + ts)
        } else {
            self.stiffness_at(f - ts, cap - ts)
        };
        let f_new = f + kt * dx;
        if f_new < 0.0 {
            // Unloaded through zero: the force direction flips and the motion loads again.
            h.turning_force = -ts;
            h.unloading = false;
        }
        let mut t_new = -f_new * u - self.stiffness * perp;
        let m2 = t_new.length_squared();
        if m2 > cap * cap {
            t_new *= cap / m2.sqrt();
        }
        h.force = t_new;
        t_new
    }

    fn elastic_energy(&self, _k: &ContactKinematics, h: &WaltonHistory) -> f64 {
        // Energy of a spring of the initial stiffness carrying T: exact for γ = 0, a lower
        // bound otherwise (the softened spring stores more per unit force).
        0.5 * h.force.length_squared() / self.stiffness
    }
}
