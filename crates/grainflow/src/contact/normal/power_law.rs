//! Power-law viscoelastic contact, eq. 25.13 (Hunt & Crossley 1975; Oden & Martins 1984):
//! N = K αⁿ + D α^m α̇, clamped at zero so it never pulls.
//!
//! All four parameters are free. Common choices:
//!
//! | n | m | model |
//! |---|---|---|
//! | 1 | 0 | linear spring–dashpot, force jumps to D v at first contact; the clamp makes e a little larger than exp(−ζπ/√(1−ζ²)) but still independent of speed ([`clamped_linear_restitution`]) |
//! | 1 | 1 | Hookean spring, damping weighted by the overlap (no jump) |
//! | 3/2 | 0 | Hertz spring with a constant dashpot |
//! | 3/2 | 3/2 | Hunt–Crossley: damping weighted by the elastic force, no jump, e falls with speed |
//!
//! With m > 0 the force starts from zero at first contact (α = 0), removing the
//! discontinuity that the chapter criticises in the m = 0 form. The loading stiffness
//! passed to the tangential part is the elastic one, n K α^{n−1}.

use super::{power_law_half_time, power_slope, NormalForce, NormalLaw};
use crate::contact::ContactKinematics;
use serde::{Deserialize, Serialize};

/// Parameters of the power-law viscoelastic model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PowerLaw {
    /// Spring coefficient K (force / length^n).
    pub stiffness: f64,
    /// Spring exponent n > 0.
    pub exponent: f64,
    /// Dashpot coefficient D (force / (length^m · velocity)).
    pub damping: f64,
    /// Dashpot exponent m ≥ 0.
    pub damping_exponent: f64,
}

/// Restitution of the clamped linear spring–dashpot (n = 1, m = 0) at damping ratio ζ < 1/√2.
///
/// The overlap α = (v/ω) e^{−ζω₀t} sin ωt (ω = ω₀√(1−ζ²)) follows the free oscillator until
/// the force K α + D α̇ = m* α̈ vanishes, at ωt* = π − atan(2ζ√(1−ζ²)/(1−2ζ²)); after that the
/// spheres drift apart with N = 0 (Schwager & Pöschel 2007). Then
/// e = −α̇(t*)/v = e^{−ζω₀t*} (ζ/√(1−ζ²) sin ωt* − cos ωt*).
pub fn clamped_linear_restitution(zeta: f64) -> f64 {
    let s = (1.0 - zeta * zeta).sqrt();
    let phase = std::f64::consts::PI - (2.0 * zeta * s / (1.0 - 2.0 * zeta * zeta)).atan();
    (-zeta / s * phase).exp() * (zeta / s * phase.sin() - phase.cos())
}

impl NormalLaw for PowerLaw {
    type History = ();

    #[inline]
    fn force(&self, k: &ContactKinematics, _history: &mut ()) -> NormalForce {
        let alpha = k.overlap.max(0.0);
        let elastic = self.stiffness * alpha.powf(self.exponent);
        let viscous = self.damping * alpha.powf(self.damping_exponent) * k.overlap_rate;
        NormalForce {
            force: (elastic + viscous).max(0.0),
            stiffness: power_slope(self.stiffness, self.exponent, alpha),
            contact_radius: (k.radius * alpha).sqrt(),
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, _history: &()) -> f64 {
        self.stiffness * k.overlap.max(0.0).powf(self.exponent + 1.0) / (self.exponent + 1.0)
    }

    fn contact_time(&self, mass: f64, _radius: f64, speed: f64) -> f64 {
        // The elastic part's contact time: a lower bound, as damping lengthens the contact.
        let n = self.exponent;
        let alpha =
            ((n + 1.0) * mass * speed * speed / (2.0 * self.stiffness)).powf(1.0 / (n + 1.0));
        2.0 * power_law_half_time(n) * alpha / speed
    }
}
