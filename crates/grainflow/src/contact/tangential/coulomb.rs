//! Coulomb-capped tangential spring with history (Cundall & Strack 1979).
//!
//! The contact stores the tangential surface displacement s accumulated since it formed.
//! Each step s is first rotated into the current tangent plane (keeping |s|), then
//! incremented by v_s Δt. The trial force is T = −k_t s − D_t v_s; when |T| exceeds μ|N| the
//! contact slides: T is scaled back onto the Coulomb cone and s is reset to the spring
//! extension consistent with it, s = −(T + D_t v_s)/k_t (the LAMMPS `gran/*/history`
//! semantics, so benchmark cases mean the same thing in both codes).
//!
//! Storing a displacement rather than a force makes the history independent of the
//! order in which neighbour lists are rebuilt: it is carried over by pair identity.

use super::{rotate_into_tangent_plane, TangentialLaw};
use crate::contact::{ContactKinematics, NormalForce, StoredIn, TangentialHistory};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Parameters of the Coulomb spring.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoulombSpring {
    /// Tangential stiffness k_t.
    pub stiffness: f64,
    /// Tangential dashpot D_t (force per unit slip velocity).
    pub damping: f64,
    /// Friction coefficient μ.
    pub friction: f64,
}

/// What a Coulomb-spring contact remembers: the tangential spring's displacement.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoulombHistory {
    /// Spring displacement s accumulated since the contact formed (reset on sliding to the
    /// extension that carries μN).
    pub displacement: DVec3,
}

impl StoredIn<TangentialHistory> for CoulombHistory {
    #[inline(always)]
    fn load(slot: &TangentialHistory) -> Self {
        CoulombHistory {
            displacement: slot.vector,
        }
    }

    #[inline(always)]
    fn store(self, slot: &mut TangentialHistory) {
        slot.vector = self.displacement;
    }
}

impl TangentialLaw for CoulombSpring {
    type History = CoulombHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, n: &NormalForce, history: &mut CoulombHistory) -> DVec3 {
        let s = rotate_into_tangent_plane(history.displacement, k.normal) + k.slip_velocity * k.dt;
        let trial = -self.stiffness * s - self.damping * k.slip_velocity;
        let cap = self.friction * n.force.abs();
        let t2 = trial.length_squared();
        if t2 > cap * cap {
            let t = trial * (cap / t2.sqrt());
            history.displacement = -(t + self.damping * k.slip_velocity) / self.stiffness;
            t
        } else {
            history.displacement = s;
            trial
        }
    }

    fn elastic_energy(&self, _k: &ContactKinematics, history: &CoulombHistory) -> f64 {
        0.5 * self.stiffness * history.displacement.length_squared()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin(slip: DVec3) -> ContactKinematics {
        ContactKinematics {
            overlap: 1e-3,
            overlap_rate: 0.0,
            normal: DVec3::Z,
            slip_velocity: slip,
            relative_spin: DVec3::ZERO,
            radius: 0.25,
            mass: 0.5,
            dt: 1e-3,
        }
    }

    #[test]
    fn sticks_below_the_cap_and_slides_at_mu_n() {
        let law = CoulombSpring {
            stiffness: 100.0,
            damping: 0.0,
            friction: 0.5,
        };
        let n = NormalForce {
            force: 2.0,
            stiffness: 0.0,
            contact_radius: 0.0,
        };
        let mut h = CoulombHistory::default();
        let t = law.force(&kin(DVec3::X), &n, &mut h);
        assert!((t.x + 0.1).abs() < 1e-12, "elastic: −k_t v Δt");
        for _ in 0..1000 {
            law.force(&kin(DVec3::X), &n, &mut h);
        }
        let t = law.force(&kin(DVec3::X), &n, &mut h);
        assert!((t.length() - 1.0).abs() < 1e-12, "sliding at μN = 1: {t}");
        assert!(
            (h.displacement.x - 0.01).abs() < 1e-12,
            "spring reset to μN/k_t"
        );
    }

    #[test]
    fn rotation_keeps_length_and_removes_normal_part() {
        let s = rotate_into_tangent_plane(DVec3::new(1.0, 0.0, 1.0), DVec3::Z);
        assert!((s - DVec3::new(2f64.sqrt(), 0.0, 0.0)).length() < 1e-12);
    }
}
