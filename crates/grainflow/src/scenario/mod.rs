//! Scenario files: schema, validation and the builders that turn them into a state.
//!
//! A scenario is a TOML file (every key is documented in `docs/scenario-format.md`):
//!
//! ```toml
//! [run]
//! engine = "soft"
//! timestep = 1e-4
//! steps = 2000
//!
//! [domain]
//! lo = [0, 0, 0]
//! hi = [10, 10, 10]
//! periodic = [true, true, true]
//!
//! [[materials]]
//! name = "grain"
//! density = 1.909859317102744
//!
//! [[interactions]]
//! normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }
//!
//! [[particles]]
//! kind = "lattice"
//! lattice = "sc"
//! solid_fraction = 0.3
//! diameter = 1.0
//! material = "grain"
//! velocity = { distribution = "gaussian", std = 1.0 }
//! ```
//!
//! [`Scenario::parse`] refuses unknown keys and wrong types with the key path and line;
//! [`Scenario::build`] checks ranges and cross-references and builds the [`Built`] state.
//!
//! ```
//! use grainflow::scenario::{Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
//! let s = Scenario::parse(DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME.as_ref()).unwrap();
//! assert_eq!(s.spec.materials[0].name, "glass");
//! ```

mod build;
mod carried;
pub mod changes;
mod diameter;
mod flows;
mod given;
mod grid;
mod insert;
pub mod json_schema;
mod lattice;
mod laws;
mod schema;
mod settings;
mod timestep;
mod validate;
mod velocity;
mod walls;

pub use build::{Built, EngineSetup};
pub use diameter::{DiameterDistribution, DiameterSpec};
pub(crate) use grid::OverlapGrid;
pub use insert::TRIES_PER_SPHERE;
pub use lattice::Lattice;
pub use schema::{
    CsvSet, CylinderRegion, DomainSpec, EngineKind, InteractionSpec, LammpsDataSet, LammpsDumpSet,
    LatticeKind, LatticeSet, ListSet, OutputSpec, ParticleSetSpec, RandomSet, Region, RunSpec,
    ScenarioSpec, ShearSpec, SinkSpec, SnapshotFormat, SourceSpec, SphereSpec, TimestepSpec,
    UntilSteadySpec, WallKind, WallSpec,
};
pub use settings::{Interval, OutputSettings, ProfileCells, RunLength, RunSettings, PROFILE_CELLS};
pub use timestep::{impact_speed, shortest_contact_time, MIN_SPEED_PER_STEP, STEPS_PER_CONTACT};
pub use validate::PERIODIC_CELLS;
pub use velocity::VelocitySpec;

use crate::error::{Error, Result};
use crate::toml_file;
use std::path::{Path, PathBuf};

/// The scenario `grainflow run` uses without arguments: polydisperse glass beads settling
/// onto a floor (`examples/settling-bed.toml`).
pub const DEFAULT_SCENARIO: &str = include_str!("../../../../examples/settling-bed.toml");

/// The name under which [`DEFAULT_SCENARIO`] is reported.
pub const DEFAULT_SCENARIO_NAME: &str = "examples/settling-bed.toml";

/// A parsed scenario file.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The file it came from (used in error messages).
    pub path: PathBuf,
    /// Its contents.
    pub spec: ScenarioSpec,
}

impl Scenario {
    /// Reads and parses the file at `path`.
    pub fn load(path: &Path) -> Result<Scenario> {
        Scenario::parse(&toml_file::read_text(path)?, path)
    }

    /// Parses `text`, reporting errors against `path`; mesh files are taken relative to
    /// `path`'s directory. An unknown key or a wrong type gives
    /// [`Error::Parse`] with the line, column and key path, e.g.
    /// "line 12, column 54, in `interactions[0].tangential`: unknown field `frction`, …".
    pub fn parse(text: &str, path: &Path) -> Result<Scenario> {
        let spec: ScenarioSpec = toml_file::parse(text, path)?;
        Ok(Scenario {
            path: path.to_path_buf(),
            spec,
        })
    }

    /// Checks every value and builds the initial state; particle files are read
    /// relative to the directory of [`Scenario::path`].
    pub fn build(&self) -> Result<Built> {
        let base = self.path.parent().unwrap_or(Path::new(""));
        let mut built = build::build(&self.spec, base).map_err(|invalid| Error::Invalid {
            path: self.path.clone(),
            invalid,
        })?;
        built.source = self.path.clone();
        Ok(built)
    }
}
