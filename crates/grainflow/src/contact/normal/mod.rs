//! Normal force models, one per file.
//!
//! | model | force N(α, α̇) | chapter |
//! |---|---|---|
//! | [`LinearSpringDashpot`] | K α + D α̇ | 25.12 |
//! | [`Hertz`] | (4/3) E* √R* α^{3/2} (+ optional damping) | 25.9 |

pub mod hertz;
pub mod linear;

pub use hertz::Hertz;
pub use linear::LinearSpringDashpot;

use super::{ContactKinematics, NormalHistory};
use serde::{Deserialize, Serialize};

/// What a normal model returns: the force and what the tangential part needs of it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalForce {
    /// Normal force N on b along n̂ (never negative, except at the very end of a linear
    /// spring–dashpot impact; see [`linear`]).
    pub force: f64,
    /// Elastic loading stiffness dN/dα at the current overlap (tangential models scale with it).
    pub stiffness: f64,
    /// Contact radius a = √(R* α) (Johnson), for Mindlin-type tangential models.
    pub contact_radius: f64,
}

/// A normal force law.
pub trait NormalLaw {
    /// Force for one contact; may update the contact's history.
    fn force(&self, k: &ContactKinematics, history: &mut NormalHistory) -> NormalForce;
    /// Elastic energy stored at the current overlap.
    fn elastic_energy(&self, k: &ContactKinematics, history: &NormalHistory) -> f64;
    /// Duration of a head-on binary impact at relative speed `speed` of spheres with
    /// effective mass `mass` and radius `radius`, used to check the time step.
    fn contact_time(&self, mass: f64, radius: f64, speed: f64) -> f64;
}

/// The closed set of normal models (dispatch by `match`, so the force loop stays generic).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum NormalModel {
    /// Linear spring–dashpot (25.12).
    Linear(LinearSpringDashpot),
    /// Hertz (25.9).
    Hertz(Hertz),
}

impl NormalLaw for NormalModel {
    #[inline]
    fn force(&self, k: &ContactKinematics, history: &mut NormalHistory) -> NormalForce {
        match self {
            NormalModel::Linear(m) => m.force(k, history),
            NormalModel::Hertz(m) => m.force(k, history),
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, history: &NormalHistory) -> f64 {
        match self {
            NormalModel::Linear(m) => m.elastic_energy(k, history),
            NormalModel::Hertz(m) => m.elastic_energy(k, history),
        }
    }

    fn contact_time(&self, mass: f64, radius: f64, speed: f64) -> f64 {
        match self {
            NormalModel::Linear(m) => m.contact_time(mass, radius, speed),
            NormalModel::Hertz(m) => m.contact_time(mass, radius, speed),
        }
    }
}
