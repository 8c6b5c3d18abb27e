//! Initial velocities of a particle set.
//!
//! ```toml
//! velocity = { distribution = "gaussian", std = 1.0, zero_momentum = true }
//! velocity = { distribution = "constant", value = [0.5, 0, 0] }
//! ```
//!
//! Velocities written here are peculiar velocities: under `[domain.shear]` the streaming
//! profile is added afterwards, to every sphere.

use crate::error::{check_range, InvalidParameter, Range};
use glam::DVec3;
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// How the velocities of a set are drawn.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum VelocitySpec {
    /// All spheres at rest (the default).
    #[default]
    Rest,
    /// Every component independently N(0, std²), then (by default) the set's total momentum
    /// removed.
    Gaussian {
        /// Standard deviation of each component.
        std: f64,
        /// Subtract the set's centre-of-mass velocity (default true).
        #[serde(default = "yes")]
        zero_momentum: bool,
    },
    /// The same velocity for every sphere.
    Constant {
        /// The velocity.
        #[schemars(with = "[f64; 3]")]
        value: DVec3,
    },
}

fn yes() -> bool {
    true
}

impl VelocitySpec {
    /// Checks the parameters; keys are relative to this table.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        match self {
            VelocitySpec::Gaussian { std, .. } => {
                check_range("std", *std, Range::NonNegative)?;
            }
            VelocitySpec::Constant { value } => {
                if !value.is_finite() {
                    return Err(InvalidParameter::new(
                        "value",
                        format!("{value:?}"),
                        "must be finite",
                    ));
                }
            }
            VelocitySpec::Rest => {}
        }
        Ok(())
    }

    /// Velocities for spheres of masses `masses`, drawn from `rng`.
    pub fn sample(&self, masses: &[f64], rng: &mut impl Rng) -> Vec<DVec3> {
        match *self {
            VelocitySpec::Rest => vec![DVec3::ZERO; masses.len()],
            VelocitySpec::Constant { value } => vec![value; masses.len()],
            VelocitySpec::Gaussian { std, zero_momentum } => {
                let normal = Normal::new(0.0, std).expect("std checked ≥ 0");
                let mut v: Vec<DVec3> = masses
                    .iter()
                    .map(|_| DVec3::new(normal.sample(rng), normal.sample(rng), normal.sample(rng)))
                    .collect();
                if zero_momentum && !masses.is_empty() {
                    let momentum: DVec3 = masses.iter().zip(&v).map(|(m, v)| *m * *v).sum();
                    let drift = momentum / masses.iter().sum::<f64>();
                    v.iter_mut().for_each(|v| *v -= drift);
                }
                v
            }
        }
    }
}
