//! Contact laws of the soft-sphere engine.
//!
//! A [`ContactLaw`] is composed of a normal part ([`NormalModel`]) and a tangential part
//! ([`TangentialModel`]) after MercuryDPM's species and LAMMPS's granular sub-models. Each
//! part is a pure function of the contact's kinematics and of its own history; the normal
//! part returns what the tangential part needs ([`NormalForce`]), so no part reads what
//! another wrote behind its back. Physical parameters (moduli, restitution) are turned into
//! per-material-pair coefficients once, by [`spec`], when a scenario is built.
//!
//! Sign conventions (chapter §25.5.1): the unit normal n̂ points from sphere a to sphere b;
//! the overlap α is positive in contact and α̇ positive while the spheres approach; the
//! returned forces act on b (a receives the opposite).
//!
//! # Adding a model
//! Take [`normal::linear`] as the worked example: a parameter struct with its doc comment as
//! the tutorial, an implementation of [`normal::NormalLaw`], a variant in [`NormalModel`],
//! a variant in [`spec::NormalSpec`] that validates its parameters, and tests against the
//! closed-form result.

pub mod normal;
pub mod spec;
pub mod tangential;

use glam::DVec3;
use serde::{Deserialize, Serialize};

pub use normal::{NormalForce, NormalLaw, NormalModel};
pub use tangential::{TangentialLaw, TangentialModel};

/// The state of a contact at one instant, as the force laws see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactKinematics {
    /// Overlap α = R_a + R_b − |x_b − x_a| (> 0 in contact).
    pub overlap: f64,
    /// Overlap rate α̇ = −v_rel · n̂, positive while approaching.
    pub overlap_rate: f64,
    /// Unit normal from a to b.
    pub normal: DVec3,
    /// Tangential part of the relative surface velocity of b with respect to a.
    pub slip_velocity: DVec3,
    /// Effective radius R* = R_a R_b / (R_a + R_b) (R_a for a wall).
    pub radius: f64,
    /// Effective mass m* = m_a m_b / (m_a + m_b) (m_a for a wall).
    pub mass: f64,
    /// Time step, for laws that integrate a displacement.
    pub dt: f64,
}

/// Per-contact memory of the normal models (unused fields stay zero).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NormalHistory {
    /// Largest overlap this contact has reached.
    pub max_overlap: f64,
    /// Largest normal force this contact has carried.
    pub max_force: f64,
    /// Residual overlap α0 of the current unloading branch (hysteretic models).
    pub residual_overlap: f64,
}

/// Per-contact memory of the tangential models (unused fields stay zero).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TangentialHistory {
    /// Stored tangential spring displacement (Coulomb spring), or stored tangential force
    /// (force-incremental models).
    pub spring: DVec3,
    /// Turning-point force T* of the last load reversal (Walton's incremental slip), signed
    /// along the current direction of the stored force.
    pub turning_force: f64,
    /// Normal force at the last update (Walton's T* scales with N; Mindlin's energy).
    pub normal_force: f64,
    /// Whether the last increment unloaded the stored force (Walton's incremental slip).
    pub unloading: bool,
}

/// Everything a contact remembers between steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Memory of the normal part.
    pub normal: NormalHistory,
    /// Memory of the tangential part.
    pub tangential: TangentialHistory,
}

/// The force on b of one contact, split into its parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactForce {
    /// Normal force magnitude N ≥ 0 (acts along n̂ on b).
    pub normal: f64,
    /// Tangential force on b (perpendicular to n̂).
    pub tangential: DVec3,
}

impl ContactForce {
    /// Total force on b, N n̂ + T.
    pub fn total(&self, normal: DVec3) -> DVec3 {
        self.normal * normal + self.tangential
    }
}

/// A contact law for one pair of materials: normal part plus tangential part.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactLaw {
    /// Normal force model.
    pub normal: NormalModel,
    /// Tangential (friction) model.
    pub tangential: TangentialModel,
}

impl ContactLaw {
    /// Evaluates the law for one contact, updating its history.
    #[inline]
    pub fn force(&self, k: &ContactKinematics, history: &mut ContactHistory) -> ContactForce {
        let n = self.normal.force(k, &mut history.normal);
        let t = self.tangential.force(k, &n, &mut history.tangential);
        ContactForce {
            normal: n.force,
            tangential: t,
        }
    }

    /// Elastic energy stored in a contact (normal plus tangential springs).
    pub fn elastic_energy(&self, k: &ContactKinematics, history: &ContactHistory) -> f64 {
        self.normal.elastic_energy(k, &history.normal)
            + self.tangential.elastic_energy(k, &history.tangential)
    }
}

/// A value for every pair of materials (symmetric), indexed by material number: the
/// contact law of the soft engine (the default `L`), or the collision operator of the hard
/// engine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairTable<L = ContactLaw> {
    materials: usize,
    laws: Vec<L>,
}

impl<L: Clone> PairTable<L> {
    /// A table for `materials` materials with `law` for every pair.
    pub fn uniform(materials: usize, law: L) -> Self {
        PairTable {
            materials,
            laws: vec![law; materials * materials],
        }
    }

    /// Sets the law of the pair (a, b) and (b, a).
    pub fn set(&mut self, a: u16, b: u16, law: L) {
        let (a, b) = (a as usize, b as usize);
        self.laws[a * self.materials + b] = law.clone();
        self.laws[b * self.materials + a] = law;
    }

    /// The law of the pair (a, b).
    #[inline]
    pub fn get(&self, a: u16, b: u16) -> &L {
        &self.laws[a as usize * self.materials + b as usize]
    }

    /// Number of materials.
    pub fn materials(&self) -> usize {
        self.materials
    }
}
