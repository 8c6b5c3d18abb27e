//! Event-driven hard-sphere engine (chapter §25.2, §25.5).
//!
//! Rigid spheres fly on straight lines (parabolas under gravity) between instantaneous
//! collisions, which a collision operator ([`operator`]) resolves. The engine
//! ([`engine::HardEngine`]) jumps from event to event: pair collisions, wall collisions and
//! cell crossings, predicted exactly ([`predict`]) and kept in a calendar ([`calendar`]).

pub mod config;
pub mod operator;

pub use config::HardConfig;
