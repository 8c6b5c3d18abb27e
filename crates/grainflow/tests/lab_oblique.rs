//! Oblique impacts in the laboratory (soft engine, velocity Verlet with rotation): the
//! sliding branch of the chapter's operator (25.23) at grazing incidence, and the reversal
//! of the surface velocity (β > 0) near normal incidence, for every soft friction model.

use grainflow::contact::normal::{NormalLaw, Unloading, WaltonBraun};
use grainflow::contact::tangential::{CoulombSpring, Mindlin, WaltonFriction};
use grainflow::contact::{
    ContactKinematics, ContactLaw, NormalHistory, NormalModel, TangentialModel,
};
use grainflow::lab::{Collider, Partner};
use grainflow::particles::SPHERE_INERTIA_FACTOR;

const RADIUS: f64 = 0.005;
const DENSITY: f64 = 2500.0;
const MU: f64 = 0.3;
const SPEED: f64 = 0.1;
/// Glass: E* = E / (2 (1 − ν²)) and G* = G / (2 (2 − ν)) for E = 70 GPa, ν = 0.25.
const E_STAR: f64 = 7e10 / (2.0 * (1.0 - 0.0625));
const G_STAR: f64 = 7e10 / (2.0 * 1.25) / (2.0 * 1.75);

/// Hertz-like Walton–Braun normal part (power 3/2, e = 0.8) with Hertz's K1 = (4/3) E* √R*.
fn normal(partner: Partner) -> NormalModel {
    let r_star = match partner {
        Partner::Sphere => 0.5 * RADIUS,
        Partner::Wall => RADIUS,
    };
    let k1 = 4.0 / 3.0 * E_STAR * r_star.sqrt();
    NormalModel::WaltonBraun(WaltonBraun {
        loading: k1,
        unloading: Unloading::Constant(k1 / 0.8f64.powi(3)),
        power: 1.5,
    })
}

/// Normal stiffness and contact radius at the peak of a head-on impact at `SPEED`.
fn peak(partner: Partner) -> (f64, f64) {
    let c = collider(TangentialModel::None, partner);
    let out = c.collide(SPEED, 0.0);
    let (m, r) = c.effective();
    let k = ContactKinematics {
        overlap: out.max_overlap,
        overlap_rate: 0.0,
        normal: glam::DVec3::X,
        slip_velocity: glam::DVec3::ZERO,
        relative_spin: glam::DVec3::ZERO,
        radius: r,
        mass: m,
        dt: 0.0,
    };
    let n = normal(partner).force(&k, &mut NormalHistory::default());
    (n.stiffness, n.contact_radius)
}

fn collider(tangential: TangentialModel, partner: Partner) -> Collider {
    Collider {
        law: ContactLaw {
            normal: normal(partner),
            tangential,
        },
        radius: RADIUS,
        density: DENSITY,
        partner,
        steps_per_contact: 2000.0,
    }
}

/// The three soft friction models, with tangential stiffness 2/7 of the peak normal one
/// (Coulomb) or Mindlin's 8 G* a (Mindlin, Walton).
fn friction_models(partner: Partner) -> Vec<(&'static str, TangentialModel)> {
    let (kn, a) = peak(partner);
    vec![
        (
            "coulomb",
            TangentialModel::CoulombSpring(CoulombSpring {
                stiffness: 2.0 / 7.0 * kn,
                damping: 0.0,
                friction: MU,
            }),
        ),
        (
            "mindlin",
            TangentialModel::Mindlin(Mindlin {
                shear_modulus: G_STAR,
                friction: MU,
            }),
        ),
        (
            "walton",
            TangentialModel::Walton(WaltonFriction {
                stiffness: 8.0 * G_STAR * a,
                friction: MU,
                exponent: 1.0 / 3.0,
            }),
        ),
    ]
}

#[test]
fn grazing_impacts_follow_the_sliding_branch() {
    for partner in [Partner::Wall, Partner::Sphere] {
        for (name, model) in friction_models(partner) {
            for psi in [4.0, 6.0, 10.0] {
                let out = collider(model, partner).collide(SPEED, psi * SPEED);
                assert!(out.separated);
                let e = out.restitution();
                let theory = -1.0 + MU * (1.0 + e) * (1.0 + 1.0 / SPHERE_INERTIA_FACTOR) / psi;
                let beta = out.beta();
                println!(
                    "{partner:?} {name}, tan ψ = {psi}: β = {beta:.5} vs 25.23 {theory:.5} ({:.2}%), e = {e:.4}",
                    100.0 * (beta - theory).abs() / theory.abs()
                );
                assert!((beta - theory).abs() < 0.02 * theory.abs());
            }
        }
    }
}

#[test]
fn near_normal_impacts_reverse_the_surface_velocity() {
    for partner in [Partner::Wall, Partner::Sphere] {
        for (name, model) in friction_models(partner) {
            // Inside the non-sliding range tan ψ < μ (1 + e)(1 + 1/K) / 2 ≈ 0.95.
            for psi in [0.75, 0.9] {
                let out = collider(model, partner).collide(SPEED, psi * SPEED);
                println!(
                    "{partner:?} {name}, tan ψ = {psi}: β = {:.4}, tan recoil = {:.4}",
                    out.beta(),
                    out.tan_recoil()
                );
                assert!(out.beta() > 0.05, "surface velocity must reverse");
                assert!(out.beta() <= 1.0 + 1e-6);
            }
        }
    }
}
