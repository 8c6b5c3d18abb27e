//! Hertz contact, eq. 25.9 in its general form: N = (4/3) E* √R* α^{3/2}.
//!
//! E* combines both materials' Young's moduli and Poisson ratios (docs/conventions.md §1), R* the radii.
//! An elastic head-on impact at speed v lasts (25.10)
//! τ = 2.943 (15 m* / (16 E* √R*))^{2/5} v^{−1/5}.
//!
//! Optional damping (Tsuji et al. 1992, in the form used by LIGGGHTS and EDEM): a dashpot
//! D = −2 √(5/6) β √(S_n m*) with S_n = 2 E* √(R* α) and β = ln e / √(ln² e + π²), which
//! keeps the restitution close to (not exactly) e at every speed. The force never pulls.

use super::{NormalForce, NormalLaw};
use crate::contact::ContactKinematics;
use serde::{Deserialize, Serialize};

/// Parameters of the Hertz model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hertz {
    /// Effective modulus E* of the material pair.
    pub modulus: f64,
    /// Damping factor −2 √(5/6) β (0 for an elastic contact).
    pub damping_factor: f64,
}

impl Hertz {
    /// An elastic Hertz contact of effective modulus `modulus`.
    pub fn elastic(modulus: f64) -> Self {
        Hertz {
            modulus,
            damping_factor: 0.0,
        }
    }

    /// A damped Hertz contact aiming at restitution `e` (0 < e ≤ 1).
    pub fn with_restitution(modulus: f64, e: f64) -> Self {
        let l = e.ln();
        let beta = l / (l * l + std::f64::consts::PI.powi(2)).sqrt();
        Hertz {
            modulus,
            damping_factor: -2.0 * (5.0f64 / 6.0).sqrt() * beta,
        }
    }
}

impl NormalLaw for Hertz {
    type History = ();

    #[inline]
    fn force(&self, k: &ContactKinematics, _history: &mut ()) -> NormalForce {
        let a = (k.radius * k.overlap).sqrt(); // contact radius √(R* α)
        let elastic = 4.0 / 3.0 * self.modulus * a * k.overlap;
        let sn = 2.0 * self.modulus * a; // dN/dα
        let damping = self.damping_factor * (sn * k.mass).sqrt() * k.overlap_rate;
        NormalForce {
            force: (elastic + damping).max(0.0),
            stiffness: sn,
            contact_radius: a,
        }
    }

    fn elastic_energy(&self, k: &ContactKinematics, _history: &()) -> f64 {
        8.0 / 15.0 * self.modulus * k.radius.sqrt() * k.overlap.powf(2.5)
    }

    fn contact_time(&self, mass: f64, radius: f64, speed: f64) -> f64 {
        2.943 * (15.0 * mass / (16.0 * self.modulus * radius.sqrt())).powf(0.4) * speed.powf(-0.2)
    }
}
