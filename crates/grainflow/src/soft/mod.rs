//! Time-driven soft-sphere engine: neighbour search, contact forces, integration.

pub(crate) mod cells;
pub mod engine;
pub(crate) mod force_slots;
pub(crate) mod forces;
pub(crate) mod mesh_contacts;
pub(crate) mod pair_contacts;
pub(crate) mod verlet;

/// Smallest number of spheres one parallel task handles: below it the work runs on one
/// thread, so small systems do not pay for scheduling more than for physics.
pub(crate) const PARTICLES_PER_TASK: usize = 2048;

pub use engine::{Bearers, ContactTerm, PairContact, SoftEngine, SoftSettings};
