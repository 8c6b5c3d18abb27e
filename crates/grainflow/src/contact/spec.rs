//! Contact models as a scenario file writes them, validated and turned into per-pair laws.
//!
//! ```toml
//! [[interactions]]
//! materials = ["glass", "glass"]      # omit to apply to every pair
//! normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }
//! tangential = { model = "coulomb", stiffness = 5.7e4, damping = 22.4, friction = 0.5 }
//! ```
//!
//! | table | model |
//! |---|---|
//! | `{ model = "linear", stiffness, restitution \| damping }` | linear spring–dashpot (25.12) |
//! | `{ model = "hertz", restitution? }` | Hertz (25.9), moduli from the materials |
//! | `{ model = "power_law", stiffness, exponent, damping = 0, damping_exponent = 0 }` | K αⁿ + D α^m α̇ (25.13) |
//! | `{ model = "walton_braun", loading, unloading \| restitution \| (unloading_base, unloading_slope), power = 1 }` | hysteretic (25.11) |
//! | `{ model = "none" }` | smooth spheres |
//! | `{ model = "coulomb", stiffness, damping = 0, friction }` | Coulomb spring |
//! | `{ model = "mindlin", friction, shear_modulus? }` | Mindlin (25.14), G* from the materials unless given |
//! | `{ model = "walton", stiffness, friction, exponent = 1/3 }` | incrementally-slipping friction |

use super::normal::linear::{damping_ratio_for_restitution, Damping};
use super::normal::{Hertz, LinearSpringDashpot, PowerLaw, Unloading, WaltonBraun};
use super::tangential::{CoulombSpring, Mindlin, WaltonFriction};
use super::{ContactLaw, NormalModel, TangentialModel};
use crate::contact::normal::NormalLaw;
use crate::error::{check_range, InvalidParameter, Range};
use crate::material::{effective_modulus, effective_shear_modulus, Material};
use serde::{Deserialize, Serialize};

/// A normal model and its parameters, as written in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Power-law viscoelastic (25.13): N = K αⁿ + D α^m α̇, never attractive.
    PowerLaw {
        /// K > 0.
        stiffness: f64,
        /// n > 0 (1 Hookean, 1.5 Hertzian).
        exponent: f64,
        /// D ≥ 0.
        #[serde(default)]
        damping: f64,
        /// m ≥ 0 (0: force jump at first contact; m = n: none).
        #[serde(default)]
        damping_exponent: f64,
    },
    /// Walton–Braun hysteretic (25.11). Give the unloading slope as `unloading` (K2 ≥ K1),
    /// as `restitution` (K2 = K1 e^{−2p}), or as `unloading_base` (K0 ≥ K1) with
    /// `unloading_slope` (S ≥ 0) for K2 = K0 + S F_max.
    WaltonBraun {
        /// Loading slope K1 > 0.
        loading: f64,
        /// Constant unloading slope K2.
        #[serde(default)]
        unloading: Option<f64>,
        /// Restitution e in (0, 1], for a constant K2.
        #[serde(default)]
        restitution: Option<f64>,
        /// K0 of K2 = K0 + S F_max.
        #[serde(default)]
        unloading_base: Option<f64>,
        /// S of K2 = K0 + S F_max.
        #[serde(default)]
        unloading_slope: Option<f64>,
        /// Power p > 0 of the displacement terms (1 or 1.5).
        #[serde(default = "one")]
        power: f64,
    },
}

fn one() -> f64 {
    1.0
}

fn one_third() -> f64 {
    1.0 / 3.0
}

/// A tangential model and its parameters, as written in a scenario.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// Mindlin's loading curve (25.14).
    Mindlin {
        /// Friction coefficient μ ≥ 0.
        friction: f64,
        /// Effective shear modulus G* > 0; from the materials' moduli when absent.
        #[serde(default)]
        shear_modulus: Option<f64>,
    },
    /// Walton's incrementally-slipping friction.
    Walton {
        /// Initial tangential stiffness k_t0 > 0.
        stiffness: f64,
        /// Friction coefficient μ ≥ 0.
        friction: f64,
        /// Exponent γ in [0, 1] (default 1/3, Mindlin-like).
        #[serde(default = "one_third")]
        exponent: f64,
    },
}

/// A complete contact-law specification for one pair of materials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
            NormalSpec::PowerLaw {
                stiffness,
                exponent,
                damping,
                damping_exponent,
            } => Ok(NormalModel::PowerLaw(PowerLaw {
                stiffness: check_range("stiffness", stiffness, Range::Positive)?,
                exponent: check_range("exponent", exponent, Range::Positive)?,
                damping: check_range("damping", damping, Range::NonNegative)?,
                damping_exponent: check_range(
                    "damping_exponent",
                    damping_exponent,
                    Range::NonNegative,
                )?,
            })),
            NormalSpec::WaltonBraun {
                loading,
                unloading,
                restitution: e,
                unloading_base,
                unloading_slope,
                power,
            } => {
                let k1 = check_range("loading", loading, Range::Positive)?;
                let power = check_range("power", power, Range::Positive)?;
                let at_least_k1 = |key: &str, v: f64| {
                    if v.is_finite() && v >= k1 {
                        Ok(v)
                    } else {
                        Err(InvalidParameter::new(
                            key,
                            v,
                            format!("must be ≥ the loading slope `loading` = {k1} (K2 < K1 would create energy)"),
                        ))
                    }
                };
                let unloading = match (unloading, e, unloading_base, unloading_slope) {
                    (Some(k2), None, None, None) => {
                        Unloading::Constant(at_least_k1("unloading", k2)?)
                    }
                    (None, Some(e), None, None) => {
                        Unloading::Constant(k1 * restitution("restitution", e)?.powf(-2.0 * power))
                    }
                    (None, None, Some(k0), Some(s)) => Unloading::ForceDependent {
                        base: at_least_k1("unloading_base", k0)?,
                        slope: check_range("unloading_slope", s, Range::NonNegative)?,
                    },
                    given => {
                        let names = [
                            "unloading",
                            "restitution",
                            "unloading_base",
                            "unloading_slope",
                        ];
                        let set = [given.0, given.1, given.2, given.3];
                        let listed: Vec<&str> = names
                            .iter()
                            .zip(set)
                            .filter_map(|(n, v)| v.map(|_| *n))
                            .collect();
                        return Err(InvalidParameter::new(
                            "unloading",
                            format!("[{}]", listed.join(", ")),
                            "give exactly one of `unloading`, `restitution`, or \
                             `unloading_base` with `unloading_slope`",
                        ));
                    }
                };
                Ok(NormalModel::WaltonBraun(WaltonBraun {
                    loading: k1,
                    unloading,
                    power,
                }))
            }
        }
    }
}

impl TangentialSpec {
    /// Validates the parameters and builds the model.
    pub fn build(&self, a: &Material, b: &Material) -> Result<TangentialModel, InvalidParameter> {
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
            TangentialSpec::Mindlin {
                friction,
                shear_modulus,
            } => {
                let shear_modulus = match shear_modulus {
                    Some(g) => check_range("shear_modulus", g, Range::Positive)?,
                    None => effective_shear_modulus(a, b).ok_or_else(|| {
                        InvalidParameter::new(
                            "model",
                            "\"mindlin\"",
                            format!(
                                "Mindlin needs `shear_modulus` or `youngs_modulus` on materials \
                                 `{}` and `{}`",
                                a.name, b.name
                            ),
                        )
                    })?,
                };
                Ok(TangentialModel::Mindlin(Mindlin {
                    shear_modulus,
                    friction: check_range("friction", friction, Range::NonNegative)?,
                }))
            }
            TangentialSpec::Walton {
                stiffness,
                friction,
                exponent,
            } => Ok(TangentialModel::Walton(WaltonFriction {
                stiffness: check_range("stiffness", stiffness, Range::Positive)?,
                friction: check_range("friction", friction, Range::NonNegative)?,
                exponent: check_range("exponent", exponent, Range::Closed(0.0, 1.0))?,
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
    /// speed `speed` (the time-step check, docs/conventions.md §4).
    pub fn shortest_contact_time(&self, pairs: &[(f64, f64)], speed: f64) -> f64 {
        pairs
            .iter()
            .map(|&(m, r)| self.normal.contact_time(m, r, speed))
            .fold(f64::INFINITY, f64::min)
    }
}
