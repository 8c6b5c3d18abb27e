//! The `[hard]` table of a scenario: collision operator and engine settings.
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
//! ```

use serde::{Deserialize, Serialize};

use super::operator::{Beta0, Operator};
use crate::error::{check_range, InvalidParameter, Range};

/// Which collision operator the `[hard]` table selects (chapter §25.5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

    /// Checks every range; key names are relative to `[hard]`.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        check_range("restitution", self.restitution, Range::OpenClosed(0.0, 1.0))?;
        check_range("friction", self.friction, Range::NonNegative)?;
        check_range("beta0", self.beta0, Range::Closed(-1.0, 1.0))?;
        check_range("beta", self.beta, Range::Closed(-1.0, 1.0))?;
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
        if self.collapse == CollapseKind::None && self.restitution < 1.0 {
            return Err(InvalidParameter::new(
                "collapse",
                "\"none\"",
                "needs restitution = 1; inelastic spheres need \"tc\" or \"low_speed\"",
            ));
        }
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

    /// The collision operator these settings describe.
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
