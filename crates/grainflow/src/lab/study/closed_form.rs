//! Closed forms drawn next to the simulated collisions: the restitution and contact time of
//! a head-on impact where the normal model has one, and the recoil of the chapter's
//! hard-sphere operator (25.28–25.29). The matches are exhaustive over the model enums, so
//! that a new model has to say whether it has a closed form.

use crate::contact::normal::power_law::clamped_linear_restitution;
use crate::contact::normal::NormalModel;
use crate::contact::NormalLaw;
use crate::lab::collide::Collider;
use crate::particles::SPHERE_INERTIA_FACTOR;

/// Closed-form restitution of a head-on impact, where the model has one: Walton–Braun's
/// e = √(K1/K2) (25.11), 1 for elastic Hertz (25.9), the damped oscillator of the linear
/// spring–dashpot (25.12) and of the linear power law (25.13); none for damped Hertz or a
/// nonlinear power law.
pub(super) fn restitution_theory(model: &NormalModel, mass: f64, speed: f64) -> Option<f64> {
    match model {
        NormalModel::WaltonBraun(m) => Some(m.restitution(mass, speed)),
        NormalModel::Hertz(h) => (h.damping_factor == 0.0).then_some(1.0),
        NormalModel::Linear(l) => {
            let zeta = l.dashpot(mass) / (2.0 * (l.stiffness * mass).sqrt());
            (zeta < 1.0).then(|| (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp())
        }
        NormalModel::PowerLaw(p) => {
            let linear = p.exponent == 1.0 && p.damping_exponent == 0.0;
            let zeta = p.damping / (2.0 * (p.stiffness * mass).sqrt());
            (linear && zeta < std::f64::consts::FRAC_1_SQRT_2)
                .then(|| clamped_linear_restitution(zeta))
        }
    }
}

/// Closed-form contact time, where the model has one (Hertz elastic, 25.10; Walton–Braun);
/// none for damped Hertz, the linear spring–dashpot or the power law.
pub(super) fn contact_time_theory(
    model: &NormalModel,
    mass: f64,
    radius: f64,
    speed: f64,
) -> Option<f64> {
    let closed = match model {
        NormalModel::WaltonBraun(_) => true,
        NormalModel::Hertz(h) => h.damping_factor == 0.0,
        NormalModel::Linear(_) | NormalModel::PowerLaw(_) => false,
    };
    closed.then(|| model.contact_time(mass, radius, speed))
}

/// Recoil tangent of the chapter's hard-sphere operator (§25.5.1), tan ψ₂ = −β tan ψ₁ / e,
/// with β = min(β0, β*) and the sliding value β* = −1 + μ (1 + e)(1 + 1/K) / tan ψ₁ (25.23):
/// the rolling line tan ψ₂ = −(β0/e) tan ψ₁ (25.28) and the sliding line
/// tan ψ₂ = tan ψ₁/e − μ (1 + 1/e)(1 + 1/K) (25.29). Without β0, the sliding line alone.
pub fn operator_recoil(tan_incidence: f64, e: f64, friction: f64, beta0: Option<f64>) -> f64 {
    let k = SPHERE_INERTIA_FACTOR;
    let sliding = tan_incidence / e - friction * (1.0 + 1.0 / e) * (1.0 + 1.0 / k);
    match beta0 {
        Some(b0) => sliding.max(-b0 * tan_incidence / e),
        None => sliding,
    }
}

/// The friction coefficient μ of the tangential model, if it has friction.
pub(super) fn friction_of(c: &Collider) -> Option<f64> {
    use crate::contact::TangentialModel as T;
    match c.law.tangential {
        T::None => None,
        T::CoulombSpring(m) => Some(m.friction),
        T::Mindlin(m) => Some(m.friction),
        T::Walton(m) => Some(m.friction),
        #[cfg(test)]
        T::TestCouple(_) => None,
    }
}
