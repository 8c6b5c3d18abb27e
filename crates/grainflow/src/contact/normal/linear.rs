//! Linear spring–dashpot, eq. 25.12: N = K α + D α̇.
//!
//! The worked example of how a model is written (see [`crate::contact`]).
//!
//! For a head-on impact the overlap obeys m* α̈ + D α̇ + K α = 0, a damped oscillator with
//! ω0² = K/m* and damping ratio ζ = D / (2 √(K m*)). The contact lasts half a damped period,
//! t_c = π / √(K/m* − (D/2m*)²), and the restitution coefficient is e = exp(−ζ π / √(1 − ζ²)),
//! so a target e fixes ζ = −ln e / √(π² + ln² e), independent of impact speed.
//!
//! The force is *not* clamped at zero: near the end of an impact the dashpot term makes N
//! slightly attractive, exactly as eq. 25.12 and the closed forms above assume (and as
//! LAMMPS `gran/hooke` and MercuryDPM's linear viscoelastic species do). This is the one
//! normal model that may pull; clamping it would raise e above the formula (by several
//! percent at e = 0.1) and shorten t_c. Models that must never pull are the others.

use super::{NormalForce, NormalLaw};
use crate::contact::ContactKinematics;
use serde::{Deserialize, Serialize};

/// How the dashpot coefficient D is given.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Damping {
    /// A fixed coefficient D (force per unit overlap rate).
    Coefficient(f64),
    /// A damping ratio ζ: D = 2 ζ √(K m*) for each contact's m*, giving the same
    /// restitution for every pair of sizes.
    Ratio(f64),
}

/// Parameters of the linear spring–dashpot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearSpringDashpot {
    /// Spring constant K.
    pub stiffness: f64,
    /// Dashpot D.
    pub damping: Damping,
}

/// Damping ratio ζ = −ln e / √(π² + ln² e) that gives restitution `e` (0 < e ≤ 1).
pub fn damping_ratio_for_restitution(e: f64) -> f64 {
    let l = e.ln();
    -l / (std::f64::consts::PI.powi(2) + l * l).sqrt()
}

impl LinearSpringDashpot {
    /// Dashpot coefficient D for a contact of effective mass `mass`.
    #[inline]
    pub fn dashpot(&self, mass: f64) -> f64 {
        match self.damping {
            Damping::Coefficient(d) => d,
            Damping::Ratio(zeta) => 2.0 * zeta * (self.stiffness * mass).sqrt(),
        }
    }
}

impl NormalLaw for LinearSpringDashpot {
    type History = ();

    #[inline]
    fn force(&self, k: &ContactKinematics, _history: &mut ()) -> NormalForce {
        let n = self.stiffness * k.overlap + self.dashpot(k.mass) * k.overlap_rate;
        NormalForce {
            force: n,
            stiffness: self.stiffness,
            contact_radius: (k.radius * k.overlap).sqrt(),
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, _history: &()) -> f64 {
        0.5 * self.stiffness * k.overlap * k.overlap
    }

    fn contact_time(&self, mass: f64, _radius: f64, _speed: f64) -> f64 {
        let d = self.dashpot(mass);
        let w2 = self.stiffness / mass - (d / (2.0 * mass)).powi(2);
        if w2 > 0.0 {
            std::f64::consts::PI / w2.sqrt()
        } else {
            // Overdamped: the relaxation time 2m*/D sets the scale.
            2.0 * mass / d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damping_ratio_reproduces_restitution_in_closed_form() {
        for e in [0.1, 0.5, 0.8, 0.95, 1.0] {
            let zeta: f64 = damping_ratio_for_restitution(e);
            let back = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
            assert!((back - e).abs() < 1e-12, "e = {e}: {back}");
        }
    }
}
