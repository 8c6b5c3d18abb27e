//! The study file as written: the `[[vary]]`, `[[results]]` and `[[plots]]` tables.

use serde::Deserialize;
use std::path::PathBuf;

/// A study file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Base scenario, relative to the study file.
    pub base: PathBuf,
    /// The varied keys; the grid is their product.
    pub vary: Vec<Vary>,
    /// The table's result columns.
    #[serde(default)]
    pub results: Vec<ResultColumn>,
    /// Plots of results against a varied key.
    #[serde(default)]
    pub plots: Vec<Plot>,
}

/// One factor of the grid: a scenario key with its values, or several keys that change
/// together (a linked table), one row of values per setting.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Dotted path into the scenario TOML (`interactions.0.normal.restitution`).
    #[serde(default)]
    pub key: Option<String>,
    /// Or several such paths, set together from one row of `values`.
    #[serde(default)]
    pub keys: Option<Vec<String>>,
    /// The linked table's name, for plots' `series` and the label column (required with
    /// `keys`, not allowed with `key`).
    #[serde(default)]
    pub name: Option<String>,
    /// The values, as written; with `keys`, one list per setting, one value per key.
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// Or evenly spaced values (with `key` only).
    #[serde(default)]
    pub range: Option<Steps>,
    /// One label per row of a linked table, for legends and the label column.
    #[serde(default)]
    pub labels: Option<Vec<String>>,
}

/// `steps` evenly spaced values from `from` to `to` inclusive: a sweep study's `range`
/// (`steps = n`) and a laboratory study's speeds and incidences (written `count = n`).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Steps {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    #[serde(alias = "count")]
    pub steps: usize,
}

impl Steps {
    /// Position of value `i` between `from` (0) and `to` (1).
    fn fraction(&self, i: usize) -> f64 {
        if self.steps > 1 {
            i as f64 / (self.steps - 1) as f64
        } else {
            0.0
        }
    }

    /// Evenly spaced values: `from`, then up to `to`.
    pub fn linear(&self) -> Vec<f64> {
        (0..self.steps)
            .map(|i| self.from + (self.to - self.from) * self.fraction(i))
            .collect()
    }

    /// Logarithmically spaced values (from, to > 0).
    pub fn logarithmic(&self) -> Vec<f64> {
        (0..self.steps)
            .map(|i| self.from * (self.to / self.from).powf(self.fraction(i)))
            .collect()
    }
}

/// A column of the results table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResultColumn {
    /// Column name.
    pub name: String,
    /// Dotted path into `summary.json`.
    pub path: String,
    /// Dotted path of its standard error, if any.
    #[serde(default)]
    pub error: Option<String>,
    /// The y axis title of its plots, with symbol and units (`"shear stress τ* = −p_xy /
    /// (ρ_s d² γ̇²)"`); the name when absent.
    #[serde(default)]
    pub label: Option<String>,
}

/// A figure: results against one varied key.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plot {
    /// The varied key on the x axis (a single key or one of a linked table's keys).
    pub x: String,
    /// Result names, one figure each.
    pub y: Vec<String>,
    /// The `[[vary]]` tables (a single key, or a linked table's name) that label the curves,
    /// first in the legend; written as one name or a list. Points that differ in any
    /// `[[vary]]` table other than x's are always on separate curves.
    #[serde(default, deserialize_with = "one_or_many")]
    pub series: Vec<String>,
    /// The x axis title, with symbol and units (`"friction coefficient μ"`); the key when
    /// absent.
    #[serde(default)]
    pub x_label: Option<String>,
    /// Logarithmic x axis (a power law is then a straight line); points with x ≤ 0 are
    /// left out of such a plot.
    #[serde(default)]
    pub x_log: bool,
    /// Logarithmic y axis; points with y ≤ 0 are left out of such a plot.
    #[serde(default)]
    pub y_log: bool,
}

/// A name or a list of names.
fn one_or_many<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Vec<String>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged, expecting = "a name or a list of names")]
    enum OneOrMany {
        One(String),
        Many(Vec<String>),
    }
    Ok(match OneOrMany::deserialize(d)? {
        OneOrMany::One(s) => vec![s],
        OneOrMany::Many(v) => v,
    })
}
