//! The laboratory study file as written.

use crate::contact::spec::{NormalSpec, TangentialSpec};
use crate::error::Result;
use crate::lab::collide::Partner;
use crate::material::Material;
use crate::sweep::Steps;
use crate::toml_file;
use serde::Deserialize;
use std::path::Path;

/// Which figure a study reproduces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Experiment {
    /// Fig. 25-2: contact time vs impact speed, with the Hertz v^{−1/5} line.
    ContactTime,
    /// Fig. 25-3: restitution vs impact speed (with `reference_power = -0.25`, the v^{−1/4}
    /// reference line).
    Restitution,
    /// Fig. 25-8: tangent of recoil vs tangent of incidence, with the sliding line 25.29.
    Recoil,
    /// Fig. 25-5/25-6: quasi-static force–displacement loop through prescribed overlaps.
    Loop,
}

/// One contact law of a study.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// Legend text.
    pub label: String,
    /// Normal model.
    pub normal: NormalSpec,
    /// Tangential model (default none).
    #[serde(default)]
    pub tangential: TangentialSpec,
}

/// A study file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// The experiment.
    pub experiment: Experiment,
    /// Figure title (default: the experiment's).
    #[serde(default)]
    pub title: Option<String>,
    /// Sphere–sphere or sphere–wall.
    #[serde(default = "default_partner")]
    pub partner: Partner,
    /// Sphere radius.
    pub radius: f64,
    /// Material of spheres and wall.
    pub material: Material,
    /// Time steps per estimated contact time.
    #[serde(default = "default_steps")]
    pub steps_per_contact: f64,
    /// Impact speeds (contact_time, restitution), log-spaced.
    #[serde(default)]
    pub speeds: Option<Steps>,
    /// Normal impact speed (recoil).
    #[serde(default)]
    pub speed: Option<f64>,
    /// Tangents of incidence v_s/v_n (recoil), evenly spaced.
    #[serde(default)]
    pub tan_incidence: Option<Steps>,
    /// Turning points of the prescribed overlap (loop).
    #[serde(default)]
    pub overlaps: Option<Vec<f64>>,
    /// Steps per leg of the loop.
    #[serde(default = "default_loop_steps")]
    pub loop_steps: usize,
    /// Write `traces.csv`, the force–displacement history of every impact.
    #[serde(default)]
    pub traces: bool,
    /// Draw a reference line ∝ v^power through the fastest impact of the first series
    /// (contact_time, restitution), e.g. −0.25 for Fig. 25-3.
    #[serde(default)]
    pub reference_power: Option<f64>,
    /// β0 of the hard-sphere operator drawn next to a recoil study (25.28/25.29); without
    /// it, only the sliding line.
    #[serde(default)]
    pub operator_beta0: Option<f64>,
    /// The contact laws, one curve each.
    pub series: Vec<SeriesSpec>,
}

fn default_partner() -> Partner {
    Partner::Sphere
}
fn default_steps() -> f64 {
    1000.0
}
fn default_loop_steps() -> usize {
    200
}

impl Study {
    /// Parses a study from TOML text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Study> {
        toml_file::parse(text, path)
    }

    /// Reads and parses a study file.
    pub fn read(path: &Path) -> Result<Study> {
        toml_file::read(path)
    }
}
