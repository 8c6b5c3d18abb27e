//! Walton–Braun hysteretic ("partially latching spring") model, eq. 25.11 and Fig. 25-6.
//!
//! Loading follows N = K1 α^p; unloading and reloading follow the steeper branch
//! N = K2 (α − α0)^p through the residual overlap α0, which passes through the point of
//! largest overlap α_max reached so far:
//!
//! ```text
//!  N │            ╱ K1 (loading)
//!    │          ╱ ╱
//!    │        ╱  ╱ K2 (unloading / reloading)
//!    │      ╱   ╱
//!    │    ╱    ╱
//!    └──────── α0 ── α_max ──→ α
//! ```
//!
//! * α ≥ α_max: loading, N = K1 α^p, and α_max, F_max, α0 follow;
//! * α0 < α < α_max: unloading or reloading along K2, N = K2 (α − α0)^p,
//!   α0 = α_max − (F_max / K2)^{1/p};
//! * α ≤ α0: N = 0 while the contact persists; reloading climbs the K2 branch again and
//!   rejoins the K1 line at α_max.
//!
//! p = 1 is the chapter's linear model, p = 3/2 its "Hertzian-like" variant (initial loading
//! of Hertz's form). The area between the branches is the energy lost to plastic deformation.
//!
//! Unloading slope ([`Unloading`]):
//! * constant K2 ≥ K1: the restitution is independent of impact speed,
//!   e = (K1/K2)^{1/(2p)}, i.e. √(K1/K2) for p = 1 and (K1/K2)^{1/3} for p = 3/2
//!   (the energy returned over the energy stored is (K1/K2)^{1/p});
//! * K2 = K0 + S F_max with K0 ≥ K1 and S ≥ 0: the branch stiffens with the largest force
//!   the contact has carried, so e = (K1/(K0 + S F_max))^{1/(2p)} is constant while
//!   S F_max ≪ K0 and falls as F_max^{−1/(2p)} (as v^{−1/(p+1)}) above (Fig. 25-3).
//!
//! [`WaltonBraun::restitution`] gives this closed form for a head-on impact.

use super::{power_law_half_time, power_slope, NormalForce, NormalLaw};
use crate::contact::{ContactKinematics, NormalHistory, StoredIn};
use serde::{Deserialize, Serialize};

/// How the unloading/reloading slope K2 is set.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Unloading {
    /// A fixed K2 (≥ K1).
    Constant(f64),
    /// K2 = K0 + S F_max, growing with the largest force of the contact.
    ForceDependent {
        /// K0 (≥ K1): the slope for a vanishing peak force.
        base: f64,
        /// S ≥ 0: slope increase per unit of peak force.
        slope: f64,
    },
}

/// Parameters of the Walton–Braun hysteretic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WaltonBraun {
    /// Loading stiffness K1 (force / length^p).
    pub loading: f64,
    /// Unloading/reloading slope K2.
    pub unloading: Unloading,
    /// Power p of the displacement terms (1: linear, 1.5: Hertzian-like).
    pub power: f64,
}

/// What a Walton–Braun contact remembers (eq. 25.11, Fig. 25-6): the peak of its loading
/// branch and the unloading branch through it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaltonBraunHistory {
    /// Largest overlap α_max reached so far.
    pub max_overlap: f64,
    /// Force F_max = K1 α_max^p at that overlap (sets K2 for [`Unloading::ForceDependent`]).
    pub max_force: f64,
    /// Residual overlap α0 = α_max − (F_max / K2)^{1/p} of the unloading branch.
    pub residual_overlap: f64,
}

impl StoredIn<NormalHistory> for WaltonBraunHistory {
    #[inline(always)]
    fn load(slot: &NormalHistory) -> Self {
        let [max_overlap, max_force, residual_overlap] = slot.scalars;
        WaltonBraunHistory {
            max_overlap,
            max_force,
            residual_overlap,
        }
    }

    #[inline(always)]
    fn store(self, slot: &mut NormalHistory) {
        slot.scalars = [self.max_overlap, self.max_force, self.residual_overlap];
    }
}

impl WaltonBraun {
    /// Unloading slope K2 for a contact whose largest force has been `max_force`.
    #[inline]
    pub fn unloading_slope(&self, max_force: f64) -> f64 {
        match self.unloading {
            Unloading::Constant(k2) => k2,
            Unloading::ForceDependent { base, slope } => base + slope * max_force,
        }
    }

    /// Peak overlap and peak force of a head-on impact at speed `speed` of effective mass
    /// `mass` (the loading branch stores all the kinetic energy: K1 α^{p+1}/(p+1) = m* v²/2).
    pub fn peak(&self, mass: f64, speed: f64) -> (f64, f64) {
        let p = self.power;
        let alpha = ((p + 1.0) * mass * speed * speed / (2.0 * self.loading)).powf(1.0 / (p + 1.0));
        (alpha, self.loading * alpha.powf(p))
    }

    /// Closed-form restitution of a head-on impact: e = (K1/K2(F_max))^{1/(2p)}.
    pub fn restitution(&self, mass: f64, speed: f64) -> f64 {
        let (_, f_max) = self.peak(mass, speed);
        (self.loading / self.unloading_slope(f_max)).powf(0.5 / self.power)
    }
}

impl NormalLaw for WaltonBraun {
    type History = WaltonBraunHistory;

    #[inline]
    fn force(&self, k: &ContactKinematics, h: &mut WaltonBraunHistory) -> NormalForce {
        let p = self.power;
        let alpha = k.overlap.max(0.0);
        let contact_radius = (k.radius * alpha).sqrt();
        if alpha >= h.max_overlap {
            // Loading along K1: the unloading branch moves with the new peak.
            let force = self.loading * alpha.powf(p);
            let k2 = self.unloading_slope(force);
            h.max_overlap = alpha;
            h.max_force = force;
            h.residual_overlap = alpha - (force / k2).powf(1.0 / p);
            NormalForce {
                force,
                stiffness: power_slope(self.loading, p, alpha),
                contact_radius,
            }
        } else {
            let k2 = self.unloading_slope(h.max_force);
            let d = (alpha - h.residual_overlap).max(0.0);
            NormalForce {
                force: k2 * d.powf(p),
                stiffness: power_slope(k2, p, d),
                contact_radius,
            }
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, h: &WaltonBraunHistory) -> f64 {
        // Only the unloading branch is recoverable: ∫ K2 (α − α0)^p dα from α0.
        let d = (k.overlap - h.residual_overlap).max(0.0);
        if k.overlap >= h.max_overlap {
            let f = self.loading * k.overlap.powf(self.power);
            let k2 = self.unloading_slope(f);
            return (f / k2).powf(1.0 / self.power) * f / (self.power + 1.0);
        }
        self.unloading_slope(h.max_force) * d.powf(self.power + 1.0) / (self.power + 1.0)
    }

    fn contact_time(&self, mass: f64, _radius: f64, speed: f64) -> f64 {
        // Loading quarter-period on K1, then the unloading one on K2 from rest at the peak.
        let p = self.power;
        let (alpha, f_max) = self.peak(mass, speed);
        let k2 = self.unloading_slope(f_max);
        let delta = (f_max / k2).powf(1.0 / p);
        let rebound = self.restitution(mass, speed) * speed;
        power_law_half_time(p) * (alpha / speed + delta / rebound)
    }
}
