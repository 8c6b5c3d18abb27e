//! What the per-sphere outputs carry beside the state: contacts per sphere and each sphere's
//! share of the pressure tensor.
//!
//! The box's pressure tensor of eq. 25.6 times its volume, V P = Σ_i m_i c_i ⊗ c_i +
//! Σ_contacts r_ab ⊗ F_b←a ([`super::stress`]), is split among the spheres:
//!
//!   W_i = m_i c_i ⊗ c_i + Σ_{contacts of i} (x_i − x_c) ⊗ F_i ,
//!
//! F_i the contact's force on sphere i and x_c the point where it acts — on the line of
//! centres at l_a = R_a d/(R_a + R_b) from a (the lever arm of the torques,
//! [`crate::soft`]'s forces), or on the surface for a wall or mesh contact. A pair's term
//! r_ab ⊗ F_b←a is thus shared R_a : R_b (halves for equal spheres) and a wall contact's
//! term goes whole to its sphere, so Σ_i W_i = V P exactly (to round-off). W_i / V_i, V_i
//! the sphere's volume, is the mean stress inside sphere i of the Love–Weber formula (the
//! contact part) plus its momentum flux, compressive positive like P; LAMMPS's
//! `compute stress/atom` writes −W_i (its six symmetric entries; W_i's contact part is not
//! symmetric when friction transmits torque). The peculiar velocity c is measured against
//! the box's mean flow ([`super::MeanFlow`]), and frozen spheres carry contact terms only, as
//! in the box tensor. The event engine's spheres never stay in contact: its collisional
//! transfer is a rate over an interval, not an instant's sum, so it has no per-sphere
//! tensor.

use super::network::contact_counts;
use super::stress::outer;
use super::MeanFlow;
use crate::soft::Bearers;
use crate::Simulation;
use glam::DMat3;

/// The per-sphere fields of one instant, one entry per sphere (the default: none, which
/// the writers leave out).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphereFields {
    /// Spheres and walls each sphere touches ([`contact_counts`]).
    pub contacts: Vec<u32>,
    /// Each sphere's share W_i of V P (the module documentation); `None` for the event
    /// engine.
    pub pressure_volume: Option<Vec<DMat3>>,
}

impl SphereFields {
    /// The fields of `sim` now.
    pub fn of(sim: &Simulation) -> Self {
        Self {
            contacts: contact_counts(sim),
            pressure_volume: pressure_volumes(sim),
        }
    }
}

/// W_i of every sphere of `sim` now (the module documentation); `None` for the event
/// engine.
pub fn pressure_volumes(sim: &Simulation) -> Option<Vec<DMat3>> {
    let soft = sim.soft()?;
    let (p, domain) = (sim.particles(), sim.domain());
    let flow = MeanFlow::of(p, domain);
    let mut w: Vec<DMat3> = (0..p.len())
        .map(|i| {
            if p.fixed[i] {
                return DMat3::ZERO;
            }
            let c = flow.peculiar(domain, p.pos[i], p.vel[i]);
            outer(c, p.mass[i] * c)
        })
        .collect();
    for t in soft.contact_terms() {
        let term = outer(t.branch, t.force);
        match t.bearers {
            Bearers::Pair(a, b) => {
                let share_a = p.radius[a] / (p.radius[a] + p.radius[b]);
                w[a] += term * share_a;
                w[b] += term * (1.0 - share_a);
            }
            Bearers::Sphere(a) => w[a] += term,
        }
    }
    Some(w)
}
