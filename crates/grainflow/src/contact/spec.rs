//! Contact models as a scenario file writes them, validated and turned into per-pair laws.
//!
//! ```toml
//! [[interactions]]
//! materials = ["glass", "glass"]      # omit to apply to every pair
//! normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }
//! tangential = { model = "coulomb", stiffness = 5.7e4, damping = 22.4, friction = 0.5 }
//! ```

use super::normal::linear::{damping_ratio_for_restitution, Damping};
use super::normal::{Hertz, LinearSpringDashpot};
use super::tangential::CoulombSpring;
use super::{ContactLaw, NormalModel, TangentialModel};
use crate::contact::normal::NormalLaw;
use crate::error::{check_range, InvalidParameter, Range};
use crate::material::{effective_modulus, Material};
use serde::{Deserialize, Serialize};

/// A normal model and its parameters, as written in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum NormalSpec {
    /// Linear spring–dashpot (25.12). Give `restitution` (0 < e ≤ 1) or `damping` (D ≥ 0).
    Linear {
        /// Spring constant K > 0.
        stiffness: f64,
        /// Target restitution; sets D = 2ζ√(K m*) for each contact.
        #[serde(default)]
        restitution: Option<f64>,
        /// Dashpot coefficient D, instead of `restitution`.
        #[serde(default)]
        damping: Option<f64>,
    },
    /// Hertz (25.9) from the materials' Young's moduli and Poisson ratios.
    Hertz {
        /// Optional target restitution (Tsuji damping); elastic when absent.
        #[serde(default)]
        restitution: Option<f64>,
    },
}

/// A tangential model and its parameters, as written in a scenario.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum TangentialSpec {
    /// Smooth spheres.
    #[default]
    None,
    /// Coulomb-capped spring with history.
    Coulomb {
        /// Tangential stiffness k_t > 0.
        stiffness: f64,
        /// Tangential dashpot D_t ≥ 0.
        #[serde(default)]
        damping: f64,
        /// Friction coefficient μ ≥ 0.
        friction: f64,
    },
}

/// A complete contact-law specification for one pair of materials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    /// Normal part.
    pub normal: NormalSpec,
    /// Tangential part (default: none).
    #[serde(default)]
    pub tangential: TangentialSpec,
}

fn restitution(key: &str, e: f64) -> Result<f64, InvalidParameter> {
    check_range(key, e, Range::OpenClosed(0.0, 1.0))
}

impl NormalSpec {
    /// Validates the parameters and builds the model for materials `a` and `b`.
    pub fn build(&self, a: &Material, b: &Material) -> Result<NormalModel, InvalidParameter> {
        match *self {
            NormalSpec::Linear {
                stiffness,
                restitution: e,
                damping,
            } => {
                check_range("stiffness", stiffness, Range::Positive)?;
                let damping = match (e, damping) {
                    (Some(e), None) => Damping::Ratio(damping_ratio_for_restitution(restitution(
                        "restitution",
                        e,
                    )?)),
                    (None, Some(d)) => {
                        Damping::Coefficient(check_range("damping", d, Range::NonNegative)?)
                    }
                    (None, None) => Damping::Coefficient(0.0),
                    (Some(e), Some(_)) => {
                        return Err(InvalidParameter::new(
                            "restitution",
                            e,
                            "give either `restitution` or `damping`, not both",
                        ))
                    }
                };
                Ok(NormalModel::Linear(LinearSpringDashpot {
                    stiffness,
                    damping,
                }))
            }
            NormalSpec::Hertz { restitution: e } => {
                let modulus = effective_modulus(a, b).ok_or_else(|| {
                    InvalidParameter::new(
                        "model",
                        "\"hertz\"",
                        format!(
                            "Hertz needs `youngs_modulus` on materials `{}` and `{}`",
                            a.name, b.name
                        ),
                    )
                })?;
                Ok(NormalModel::Hertz(match e {
                    Some(e) => Hertz::with_restitution(modulus, restitution("restitution", e)?),
                    None => Hertz::elastic(modulus),
                }))
            }
        }
    }
}

impl TangentialSpec {
    /// Validates the parameters and builds the model.
    pub fn build(&self, _a: &Material, _b: &Material) -> Result<TangentialModel, InvalidParameter> {
        match *self {
            TangentialSpec::None => Ok(TangentialModel::None),
            TangentialSpec::Coulomb {
                stiffness,
                damping,
                friction,
            } => Ok(TangentialModel::CoulombSpring(CoulombSpring {
                stiffness: check_range("stiffness", stiffness, Range::Positive)?,
                damping: check_range("damping", damping, Range::NonNegative)?,
                friction: check_range("friction", friction, Range::NonNegative)?,
            })),
        }
    }
}

impl ContactSpec {
    /// Validates and builds the law for materials `a` and `b`; error keys are relative to
    /// this table (`normal.…`, `tangential.…`).
    pub fn build(&self, a: &Material, b: &Material) -> Result<ContactLaw, InvalidParameter> {
        Ok(ContactLaw {
            normal: self.normal.build(a, b).map_err(|e| e.within("normal"))?,
            tangential: self
                .tangential
                .build(a, b)
                .map_err(|e| e.within("tangential"))?,
        })
    }
}

impl ContactLaw {
    /// Shortest binary contact time over the given effective masses and radii at impact
    /// speed `speed` (the time-step check, DESIGN.md §3).
    pub fn shortest_contact_time(&self, pairs: &[(f64, f64)], speed: f64) -> f64 {
        pairs
            .iter()
            .map(|&(m, r)| self.normal.contact_time(m, r, speed))
            .fold(f64::INFINITY, f64::min)
    }
}
