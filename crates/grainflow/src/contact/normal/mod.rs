//! Normal force models, one per file.
//!
//! | model | force N(α, α̇) | chapter |
//! |---|---|---|
//! | [`LinearSpringDashpot`] | K α + D α̇ | 25.12 |
//! | [`Hertz`] | (4/3) E* √R* α^{3/2} (+ optional damping) | 25.9 |
//! | [`PowerLaw`] | K αⁿ + D α^m α̇, never attractive | 25.13 |
//! | [`WaltonBraun`] | K1 α^p loading, K2 (α − α0)^p unloading/reloading | 25.11, Fig. 25-6 |

pub mod hertz;
pub mod linear;
pub mod power_law;
pub mod walton_braun;

pub use hertz::Hertz;
pub use linear::LinearSpringDashpot;
pub use power_law::PowerLaw;
pub use walton_braun::{Unloading, WaltonBraun, WaltonBraunHistory};

use super::{with_history, ContactKinematics, NormalHistory, StoredIn};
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
    /// What the law remembers of a contact between steps (`()` for nothing; the contact's
    /// [`NormalHistory`] slot for the dispatch over all models, [`NormalModel`]).
    type History;
    /// Force for one contact; may update the contact's history.
    fn force(&self, k: &ContactKinematics, history: &mut Self::History) -> NormalForce;
    /// Elastic energy stored at the current overlap.
    fn elastic_energy(&self, k: &ContactKinematics, history: &Self::History) -> f64;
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
    /// Power-law viscoelastic (25.13).
    PowerLaw(PowerLaw),
    /// Walton–Braun hysteretic (25.11).
    WaltonBraun(WaltonBraun),
}

impl NormalLaw for NormalModel {
    type History = NormalHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, slot: &mut NormalHistory) -> NormalForce {
        match self {
            NormalModel::Linear(m) => with_history(slot, |h| m.force(k, h)),
            NormalModel::Hertz(m) => with_history(slot, |h| m.force(k, h)),
            NormalModel::PowerLaw(m) => with_history(slot, |h| m.force(k, h)),
            NormalModel::WaltonBraun(m) => with_history(slot, |h| m.force(k, h)),
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, slot: &NormalHistory) -> f64 {
        match self {
            NormalModel::Linear(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            NormalModel::Hertz(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            NormalModel::PowerLaw(m) => m.elastic_energy(k, &StoredIn::load(slot)),
            NormalModel::WaltonBraun(m) => m.elastic_energy(k, &StoredIn::load(slot)),
        }
    }

    fn contact_time(&self, mass: f64, radius: f64, speed: f64) -> f64 {
        match self {
            NormalModel::Linear(m) => m.contact_time(mass, radius, speed),
            NormalModel::Hertz(m) => m.contact_time(mass, radius, speed),
            NormalModel::PowerLaw(m) => m.contact_time(mass, radius, speed),
            NormalModel::WaltonBraun(m) => m.contact_time(mass, radius, speed),
        }
    }
}

/// Slope d(c x^p)/dx = p c x^{p−1} of a power-law branch, 0 at x ≤ 0 (no contact; this also
/// keeps p < 1 finite).
#[inline]
pub fn power_slope(coefficient: f64, p: f64, x: f64) -> f64 {
    if x > 0.0 {
        p * coefficient * x.powf(p - 1.0)
    } else {
        0.0
    }
}

/// Time from first contact to the peak overlap of an elastic impact on N = K α^p, in units
/// of α_max / v: I(p) = ∫₀¹ dx / √(1 − x^{p+1}) = B(1/(p+1), 1/2) / (p+1).
///
/// I(1) = π/2 (harmonic), I(3/2) = 1.4716 (half of Hertz's 2.943 in eq. 25.10).
/// Evaluated with x = 1 − u², which removes the end-point singularity, and Simpson's rule.
pub fn power_law_half_time(p: f64) -> f64 {
    let q = p + 1.0;
    let f = |u: f64| {
        if u == 0.0 {
            2.0 / q.sqrt()
        } else {
            2.0 * u / (1.0 - (1.0 - u * u).powf(q)).sqrt()
        }
    };
    let n = 256;
    let h = 1.0 / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(0.0) + inner + f(1.0)) * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::power_law_half_time;

    #[test]
    fn half_time_matches_harmonic_and_hertz_values() {
        assert!((power_law_half_time(1.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!((power_law_half_time(1.5) - 2.943 / 2.0).abs() < 1e-3);
    }
}
