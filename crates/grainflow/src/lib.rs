//! grainflow: discrete-element simulation of inelastic, frictional granular flows.
//!
//! The physics follows O. R. Walton, "Numerical simulation of inelastic, frictional
//! particle–particle interactions" (ch. 25 of *Particulate Two-Phase Flow*, 1993); equation
//! numbers in the docs are the chapter's. See `ARCHITECTURE.md` for the map of the crate.
//!
//! # Quickstart
//!
//! A [`Simulation`] built from a scenario (here the embedded settling bed, cut to 50
//! beads), advanced, its spheres read and its stress measured:
//!
//! ```
//! use grainflow::scenario::{Scenario, DEFAULT_SCENARIO};
//! use grainflow::{Engine, Simulation};
//!
//! let text = DEFAULT_SCENARIO.replace("count = 1500", "count = 50");
//! let scenario = Scenario::parse(&text, "bed.toml".as_ref()).unwrap();
//! let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
//! sim.advance_steps(100);
//! assert_eq!(sim.engine().step_count(), 100);
//! let lowest = sim.particles().pos.iter().map(|x| x.z).fold(f64::INFINITY, f64::min);
//! assert!(lowest > 0.0, "above the floor");
//! let p = sim.sample().pressure.total(); // eq. 25.6, compressive positive
//! assert!(p.z_axis.z >= 0.0);
//! let summary = sim.summary(); // what summary.json holds
//! assert_eq!(summary.particles, 50);
//! ```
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
pub mod parallel;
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
