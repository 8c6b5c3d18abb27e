//! Time-driven soft-sphere engine: neighbour search, contact forces, integration.

pub mod cells;
pub mod engine;
pub mod forces;
pub mod verlet;

/// Smallest number of spheres one parallel task handles: below it the work runs on one
/// thread, so small systems do not pay for scheduling more than for physics.
pub const PARTICLES_PER_TASK: usize = 2048;

pub use engine::{PairContact, SoftEngine, SoftSettings};
