//! grainflow: discrete-element simulation of inelastic, frictional granular flows.
//!
//! The physics follows O. R. Walton, "Numerical simulation of inelastic, frictional
//! particle–particle interactions" (ch. 25 of *Particulate Two-Phase Flow*, 1993); equation
//! numbers in the docs are the chapter's. See `ARCHITECTURE.md` for the map of the crate.
#![warn(missing_docs)]

pub mod boundary;
pub mod contact;
pub mod domain;
pub mod engine;
pub mod error;
pub mod hard;
pub mod io;
pub mod lab;
pub mod material;
pub mod measure;
pub mod particles;
pub mod run;
pub mod scenario;
pub mod simulation;
pub mod soft;
pub mod sweep;
pub(crate) mod toml_file;

pub use domain::Domain;
pub use engine::Engine;
pub use error::{Error, Result};
pub use particles::Particles;
pub use simulation::Simulation;
