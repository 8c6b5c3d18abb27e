//! The `[hard]` table of a scenario: collision operator and engine settings.
//!
//! The operator keys of `[hard]` give the default operator of every pair of materials,
//! sphere–wall pairs included (through the wall's material); a `[[hard.pairs]]` entry
//! gives one pair its own, its keys left out taking the `[hard]` values.
//!
//! ```toml
//! [hard]
//! operator = "walton"        # "smooth" | "lun_savage" | "walton"
//! restitution = 0.8          # e, 0 < e ≤ 1
//! friction = 0.5             # μ ≥ 0            (walton)
//! beta0 = 0.3                # β0, −1 ≤ β0 ≤ 1  (walton; or beta0_table)
//! # beta0_table = [[0.0, 0.35], [60.0, 0.2], [90.0, 0.0]]  # (incidence angle in degrees, β0)
//! # beta = 1.0               # fixed β, −1 ≤ β ≤ 1 (lun_savage)
//! collapse = "tc"            # "tc" | "low_speed" | "none"
//! collapse_time = 1e-5       # t_c of the TC model (collapse = "tc")
//! # collapse_speed = 1e-6    # v_min below which e = 1 (collapse = "low_speed")
//! alarm_ratio = 100.0        # diagnostic: collision rate rise that raises an alarm
//! sample_interval = 0.1      # time between measurement samples
//!
//! [[hard.pairs]]
//! materials = ["glass", "steel"]
//! restitution = 0.6          # and any other operator key: operator, friction, beta0, …
//! ```

use serde::{Deserialize, Serialize};

use super::operator::{Beta0, Operator};
use crate::contact::PairTable;
use crate::error::{check_range, InvalidParameter, Range};

/// Which collision operator the `[hard]` table selects (chapter §25.5).
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum OperatorKind {
    /// Smooth inelastic spheres: restitution only, β = −1.
    Smooth,
    /// Lun–Savage rough inelastic spheres with a fixed β (25.15–25.17).
    LunSavage,
    /// Walton's three-parameter operator (e, μ, β0), 25.18–25.27.
    #[default]
    Walton,
}

/// How the engine keeps inelastic collapse (§25.2) from stalling it.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum CollapseKind {
    /// Luding–McNamara TC model: a collision of a sphere that already collided less than
    /// `collapse_time` ago is elastic and smooth (e = 1, β = −1).
    #[default]
    Tc,
    /// A collision with normal impact speed below `collapse_speed` is elastic (e = 1).
    LowSpeed,
    /// No guard. Allowed only with `restitution = 1`, where collapse cannot happen.
    None,
}

/// Settings of the event-driven engine: the `[hard]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct HardConfig {
    /// Collision operator.
    pub operator: OperatorKind,
    /// Normal restitution e, 0 < e ≤ 1.
    pub restitution: f64,
    /// Sliding friction μ ≥ 0 (walton).
    pub friction: f64,
    /// Maximum tangential restitution β0, −1 ≤ β0 ≤ 1 (walton, when no table is given).
    pub beta0: f64,
    /// β0 as a function of the incidence angle atan(|v_s|/|v_n|) in degrees: points
    /// (angle, β0) with increasing angles in [0, 90], interpolated linearly, held constant
    /// outside (the chapter's suggested extension, §25.5.1). Replaces `beta0` when present.
    pub beta0_table: Option<Vec<[f64; 2]>>,
    /// Fixed tangential restitution β, −1 ≤ β ≤ 1 (lun_savage).
    pub beta: f64,
    /// `[[hard.pairs]]`: operators of particular pairs of materials, by name.
    pub pairs: Vec<PairOperatorSpec>,
    /// The operator of every pair of materials, by material index: resolved from the keys
    /// above and `pairs` when a scenario is built (not a key of the file). `None`: the
    /// default operator for every pair, and then `pairs` must be empty.
    #[serde(skip)]
    pub operators: Option<PairTable<Operator>>,
    /// Inelastic-collapse guard.
    pub collapse: CollapseKind,
    /// t_c of the TC model, ≥ 0.
    pub collapse_time: f64,
    /// Impact speed below which collisions are elastic (low_speed), ≥ 0.
    pub collapse_speed: f64,
    /// The collision rate per sphere of a sample interval, divided by the mean rate of the
    /// run before it, above which the engine counts a collapse alarm (> 1).
    pub alarm_ratio: f64,
    /// Simulated time between measurement samples (> 0).
    pub sample_interval: f64,
}

impl Default for HardConfig {
    fn default() -> Self {
        HardConfig {
            operator: OperatorKind::Walton,
            restitution: 1.0,
            friction: 0.0,
            beta0: 0.0,
            beta0_table: None,
            beta: -1.0,
            pairs: Vec::new(),
            operators: None,
            collapse: CollapseKind::Tc,
            collapse_time: 1e-5,
            collapse_speed: 0.0,
            alarm_ratio: 100.0,
            sample_interval: 0.1,
        }
    }
}

impl HardConfig {
    /// Smooth spheres with restitution `e` and the default guard.
    pub fn smooth(e: f64) -> Self {
        HardConfig {
            operator: OperatorKind::Smooth,
            restitution: e,
            ..Default::default()
        }
    }

    /// Walton's operator with constant β0.
    pub fn walton(e: f64, mu: f64, beta0: f64) -> Self {
        HardConfig {
            operator: OperatorKind::Walton,
            restitution: e,
            friction: mu,
            beta0,
            ..Default::default()
        }
    }

    /// Lun–Savage operator with fixed β.
    pub fn lun_savage(e: f64, beta: f64) -> Self {
        HardConfig {
            operator: OperatorKind::LunSavage,
            restitution: e,
            beta,
            ..Default::default()
        }
    }

    /// Checks every range, the operator keys of each `pairs` entry included; key names are
    /// relative to `[hard]`.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        self.validate_operator()?;
        for (i, pair) in self.pairs.iter().enumerate() {
            pair.over(self)
                .validate_operator()
                .map_err(|e| e.within(&format!("pairs[{i}]")))?;
        }
        check_range("collapse_time", self.collapse_time, Range::NonNegative)?;
        check_range("collapse_speed", self.collapse_speed, Range::NonNegative)?;
        if self.alarm_ratio.is_nan() || self.alarm_ratio <= 1.0 {
            return Err(InvalidParameter::new(
                "alarm_ratio",
                self.alarm_ratio,
                "must be a number > 1 (infinity switches the alarm off)",
            ));
        }
        check_range("sample_interval", self.sample_interval, Range::Positive)?;
        let inelastic = std::iter::once(self.restitution)
            .chain(self.pairs.iter().filter_map(|p| p.restitution))
            .any(|e| e < 1.0);
        if self.collapse == CollapseKind::Tc && inelastic && self.collapse_time == 0.0 {
            return Err(InvalidParameter::new(
                "collapse_time",
                0,
                "must be > 0 with collapse = \"tc\" and inelastic spheres: 0 switches the \
                 guard off, and an inelastic collapse then stalls the engine",
            ));
        }
        if self.collapse == CollapseKind::None && inelastic {
            return Err(InvalidParameter::new(
                "collapse",
                "\"none\"",
                "needs restitution = 1 (in [hard] and every [[hard.pairs]]); inelastic spheres \
                 need \"tc\" or \"low_speed\"",
            ));
        }
        Ok(())
    }

    /// Checks the operator keys (e, μ, β0 or its table, β).
    fn validate_operator(&self) -> Result<(), InvalidParameter> {
        check_range("restitution", self.restitution, Range::OpenClosed(0.0, 1.0))?;
        check_range("friction", self.friction, Range::NonNegative)?;
        check_range("beta0", self.beta0, Range::Closed(-1.0, 1.0))?;
        check_range("beta", self.beta, Range::Closed(-1.0, 1.0))?;
        if let Some(table) = &self.beta0_table {
            if table.is_empty() {
                return Err(InvalidParameter::new(
                    "beta0_table",
                    "[]",
                    "needs at least one [angle, beta0] point",
                ));
            }
            for (k, p) in table.iter().enumerate() {
                check_range(
                    &format!("beta0_table[{k}][0]"),
                    p[0],
                    Range::Closed(0.0, 90.0),
                )?;
                check_range(
                    &format!("beta0_table[{k}][1]"),
                    p[1],
                    Range::Closed(-1.0, 1.0),
                )?;
                if k > 0 && p[0] <= table[k - 1][0] {
                    return Err(InvalidParameter::new(
                        format!("beta0_table[{k}][0]"),
                        p[0],
                        "angles must increase strictly",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The default collision operator these settings describe (§25.5: smooth, Lun–Savage
    /// 25.15–25.17, or Walton 25.18–25.24).
    pub fn operator(&self) -> Operator {
        let e = self.restitution;
        match self.operator {
            OperatorKind::Smooth => Operator::LunSavage { e, beta: -1.0 },
            OperatorKind::LunSavage => Operator::LunSavage { e, beta: self.beta },
            OperatorKind::Walton => Operator::Walton {
                e,
                mu: self.friction,
                beta0: match &self.beta0_table {
                    Some(t) => Beta0::table(t.iter().map(|p| (p[0].to_radians(), p[1]))),
                    None => Beta0::Constant(self.beta0),
                },
            },
        }
    }
}

/// One `[[hard.pairs]]` entry: the collision operator of one pair of materials. Each key
/// left out takes the `[hard]` value; `beta0` and `beta0_table` count as one key (giving
/// either replaces both).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PairOperatorSpec {
    /// The two material names (a sphere material and a sphere or wall material).
    pub materials: [String; 2],
    /// Collision operator.
    pub operator: Option<OperatorKind>,
    /// Normal restitution e, 0 < e ≤ 1.
    pub restitution: Option<f64>,
    /// Sliding friction μ ≥ 0 (walton).
    pub friction: Option<f64>,
    /// Maximum tangential restitution β0, −1 ≤ β0 ≤ 1 (walton).
    pub beta0: Option<f64>,
    /// β0 over the incidence angle, as `[hard] beta0_table` (walton).
    pub beta0_table: Option<Vec<[f64; 2]>>,
    /// Fixed tangential restitution β, −1 ≤ β ≤ 1 (lun_savage).
    pub beta: Option<f64>,
}

impl PairOperatorSpec {
    /// The `[hard]` operator keys of `default` with this entry's in their place (the other
    /// settings at their defaults): [`HardConfig::operator`] of the result is the pair's.
    pub fn over(&self, default: &HardConfig) -> HardConfig {
        let own_beta0 = self.beta0.is_some() || self.beta0_table.is_some();
        HardConfig {
            operator: self.operator.unwrap_or(default.operator),
            restitution: self.restitution.unwrap_or(default.restitution),
            friction: self.friction.unwrap_or(default.friction),
            beta0: self.beta0.unwrap_or(default.beta0),
            beta0_table: if own_beta0 {
                self.beta0_table.clone()
            } else {
                default.beta0_table.clone()
            },
            beta: self.beta.unwrap_or(default.beta),
            ..HardConfig::default()
        }
    }
}
