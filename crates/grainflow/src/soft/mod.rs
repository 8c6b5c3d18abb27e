//! Time-driven soft-sphere engine: neighbour search, contact forces, integration.

pub mod cells;
pub mod engine;
pub mod forces;
pub mod verlet;

pub use engine::{PairContact, SoftEngine, SoftSettings};
