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
mod diameter;
mod grid;
mod insert;
mod lattice;
mod laws;
mod schema;
mod settings;
mod timestep;
mod validate;
mod velocity;

pub use build::{Built, EngineSetup};
pub use diameter::{DiameterDistribution, DiameterSpec};
pub use insert::TRIES_PER_SPHERE;
pub use lattice::Lattice;
pub use schema::{
    DomainSpec, EngineKind, InteractionSpec, LatticeKind, OutputSpec, ParticleSetSpec, Region,
    RunSpec, ScenarioSpec, ShearSpec, SnapshotFormat, SphereSpec,
};
pub use settings::{Interval, OutputSettings, RunLength, RunSettings};
pub use timestep::{impact_speed, shortest_contact_time, MIN_SPEED_PER_STEP, STEPS_PER_CONTACT};
pub use validate::PERIODIC_CELLS;
pub use velocity::VelocitySpec;

use crate::error::{Error, Result};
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
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Scenario::parse(&text, path)
    }

    /// Parses `text`, reporting errors against `path`. An unknown key or a wrong type gives
    /// [`Error::Parse`] with the line, column and key path, e.g.
    /// "line 12, column 54, in `interactions[0].tangential`: unknown field `frction`, …".
    pub fn parse(text: &str, path: &Path) -> Result<Scenario> {
        let deserializer = toml::Deserializer::new(text);
        let spec = serde_path_to_error::deserialize(deserializer).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: parse_message(text, &e),
        })?;
        Ok(Scenario {
            path: path.to_path_buf(),
            spec,
        })
    }

    /// Checks every value and builds the initial state.
    pub fn build(&self) -> Result<Built> {
        let mut built = build::build(&self.spec).map_err(|invalid| Error::Invalid {
            path: self.path.clone(),
            invalid,
        })?;
        built.source = self.path.clone();
        Ok(built)
    }
}

/// "line L, column C, in `key.path`: message" from a toml error and the path to it.
fn parse_message(text: &str, e: &serde_path_to_error::Error<toml::de::Error>) -> String {
    let key = e.path().to_string();
    let message = e.inner().message().trim_end();
    let mut out = String::new();
    if let Some(span) = e.inner().span() {
        let start = refine_start(text, span.start.min(text.len()), &key, message);
        let before = &text[..start];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        out.push_str(&format!("line {line}, column {column}"));
    }
    if key != "." {
        if !out.is_empty() {
            out.push_str(", ");
        }
        out.push_str(&format!("in `{key}`"));
    }
    if !out.is_empty() {
        out.push_str(": ");
    }
    out.push_str(message);
    out
}

/// A better place for an error inside an array of tables whose parts serde buffered
/// (tagged enums such as `[[particles]]`): toml then points at the first `[[name]]` header;
/// move to the header of element k, and to the unknown key itself when the message names it.
fn refine_start(text: &str, start: usize, key: &str, message: &str) -> usize {
    let Some((name, rest)) = key.split_once('[') else {
        return start;
    };
    let Some(k) = rest.split(']').next().and_then(|k| k.parse::<usize>().ok()) else {
        return start;
    };
    if !text[start..].starts_with("[[") {
        return start;
    }
    let mut offset = 0;
    let lines: Vec<(usize, &str)> = text
        .split_inclusive('\n')
        .map(|line| {
            offset += line.len();
            (offset - line.len(), line)
        })
        .collect();
    let header = format!("[[{name}]]");
    let Some(h) = (0..lines.len())
        .filter(|&i| lines[i].1.trim() == header)
        .nth(k)
    else {
        return start;
    };
    let element = lines[h].0;
    let Some(field) = message
        .strip_prefix("unknown field `")
        .and_then(|m| m.split('`').next())
    else {
        return element;
    };
    lines[h + 1..]
        .iter()
        .take_while(|(_, line)| !line.trim_start().starts_with('['))
        .find_map(|(at, line)| key_column(line, field).map(|c| at + c))
        .unwrap_or(element)
}

/// Byte offset in `line` of `field` written as a key (`field =`), if it is.
fn key_column(line: &str, field: &str) -> Option<usize> {
    line.match_indices(field).map(|(i, _)| i).find(|&i| {
        let before = line[..i].chars().next_back();
        let starts_key = !matches!(before, Some(c) if c.is_alphanumeric() || c == '_');
        starts_key && line[i + field.len()..].trim_start().starts_with('=')
    })
}
