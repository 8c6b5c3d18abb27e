//! Tangential (friction) models, one per file.
//!
//! | model | law | history |
//! |---|---|---|
//! | [`TangentialModel::None`] | smooth spheres, T = 0 | — |
//! | [`CoulombSpring`] | T = −k_t s − D_t v_s, \|T\| ≤ μ N (Cundall–Strack) | spring displacement s |
//! | [`Mindlin`] | T = μN [1 − (1 − δ/δ_f)^{3/2}], δ_f = 3μN/(16 G* a) (25.14) | displacement s, N |
//! | [`WaltonFriction`] | dT = k_t0 (1 − (T − T*)/(μN − T*))^γ dδ, incremental slip | force T, T*, N, direction |

pub mod coulomb;
pub mod mindlin;
pub mod walton;

pub use coulomb::{CoulombHistory, CoulombSpring};
pub use mindlin::{Mindlin, MindlinHistory};
pub use walton::{WaltonFriction, WaltonHistory};

use super::{with_history, ContactKinematics, NormalForce, StoredIn, TangentialHistory};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A tangential force law.
pub trait TangentialLaw {
    /// What the law remembers of a contact between steps (the contact's
    /// [`TangentialHistory`] slot for the dispatch over all models, [`TangentialModel`]).
    type History;
    /// Tangential force on b for one contact, given the normal part's result; may update
    /// the contact's history.
    fn force(&self, k: &ContactKinematics, n: &NormalForce, history: &mut Self::History) -> DVec3;
    /// Elastic energy stored in the tangential spring.
    fn elastic_energy(&self, k: &ContactKinematics, history: &Self::History) -> f64;
    /// Couple on b about the contact point (a receives the opposite), for the laws that
    /// exert one ([`crate::contact::ContactForce::torque`]); none of the current models does.
    #[inline]
    fn couple(&self, _k: &ContactKinematics) -> Option<DVec3> {
        None
    }
}

/// The closed set of tangential models.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TangentialModel {
    /// No tangential force (smooth spheres).
    None,
    /// Coulomb-capped linear spring with history.
    CoulombSpring(CoulombSpring),
    /// Mindlin's loading curve (25.14).
    Mindlin(Mindlin),
    /// Walton's incrementally-slipping friction.
    Walton(WaltonFriction),
    /// A couple without tangential force, for the tests of the force loop.
    #[cfg(test)]
    TestCouple(TestCouple),
}

impl TangentialLaw for TangentialModel {
    type History = TangentialHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, n: &NormalForce, slot: &mut TangentialHistory) -> DVec3 {
        match self {
            TangentialModel::None => DVec3::ZERO,
            TangentialModel::CoulombSpring(m) => with_history(slot, |h| m.force(k, n, h)),
            TangentialModel::Mindlin(m) => with_history(slot, |h| m.force(k, n, h)),
            TangentialModel::Walton(m) => with_history(slot, |h| m.force(k, n, h)),
            #[cfg(test)]
            TangentialModel::TestCouple(m) => with_history(slot, |h| m.force(k, n, h)),
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, slot: &TangentialHistory) -> f64 {
        match self {
            TangentialModel::None => 0.0,
            TangentialModel::CoulombSpring(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            TangentialModel::Mindlin(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            TangentialModel::Walton(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            #[cfg(test)]
            TangentialModel::TestCouple(m) => m.elastic_energy(k, &StoredIn::load(slot)),
        }
    }

    #[inline]
    fn couple(&self, k: &ContactKinematics) -> Option<DVec3> {
        match self {
            TangentialModel::None => None,
            TangentialModel::CoulombSpring(m) => m.couple(k),
            TangentialModel::Mindlin(m) => m.couple(k),
            TangentialModel::Walton(m) => m.couple(k),
            #[cfg(test)]
            TangentialModel::TestCouple(m) => m.couple(k),
        }
    }
}

/// A law for the tests of the force loop only: no tangential force, and a viscous couple
/// −c (ω_b − ω_a) on b (a receiving the opposite), standing in for the rolling and twisting
/// resistance laws to come.
#[cfg(test)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TestCouple {
    /// Coefficient c (torque per unit relative angular velocity).
    pub coefficient: f64,
}

#[cfg(test)]
impl TangentialLaw for TestCouple {
    type History = ();

    fn force(&self, _k: &ContactKinematics, _n: &NormalForce, _history: &mut ()) -> DVec3 {
        DVec3::ZERO
    }

    fn elastic_energy(&self, _k: &ContactKinematics, _history: &()) -> f64 {
        0.0
    }

    fn couple(&self, k: &ContactKinematics) -> Option<DVec3> {
        Some(-self.coefficient * k.relative_spin)
    }
}

/// Rotates a stored tangential vector into the plane normal to `normal`, keeping its
/// length (the contact frame turns as the spheres roll round each other).
#[inline]
pub fn rotate_into_tangent_plane(stored: DVec3, normal: DVec3) -> DVec3 {
    let len2 = stored.length_squared();
    if len2 == 0.0 {
        return stored;
    }
    let projected = stored - stored.dot(normal) * normal;
    let p2 = projected.length_squared();
    if p2 == 0.0 {
        DVec3::ZERO
    } else {
        projected * (len2 / p2).sqrt()
    }
}
