//! Parameter studies: one base scenario, a grid of values for some of its keys, a table and
//! plots of chosen `summary.json` fields over the grid.
//!
//! ```toml
//! base = "../simple-shear.toml"          # scenario file, relative to the study file
//! [[vary]]                                # the grid is the product of all [[vary]] tables
//! key = "hard.friction"                   # dotted path into the scenario (array index as a number)
//! values = [0.0, 0.1, 0.3]               # or range = { from = 0.0, to = 1.0, steps = 6 }
//! [[vary]]                                # linked keys: they change together, one row per setting
//! name = "model"                          # required with keys: for `series` and the label column
//! keys = ["hard.beta0", "domain.hi"]
//! values = [[0.0, [5.2094, 5.2094, 5.2094]], [0.3, [4.836, 4.836, 4.836]]]
//! labels = ["β0 = 0, ν = 0.4", "β0 = 0.3, ν = 0.5"]   # optional, one per row
//! [[results]]                             # the table's columns: dotted paths into summary.json
//! name = "P_yy*"
//! path = "stress_star.yy.value"
//! error = "stress_star.yy.error"          # optional
//! label = "P_yy* = p_yy/(ρ_s d² γ̇²)"      # optional: the y axis title of its plots
//! [[plots]]                               # one PNG (and SVG) per y: OUT/<y>_vs_<x>.png
//! x = "hard.friction"                     # any varied key, also one of a linked table's keys
//! y = ["P_yy*"]
//! series = "model"                        # optional: one curve per row; or a list of tables
//! x_label = "friction coefficient μ"      # optional: the x axis title (default: the key)
//! x_log = false                           # optional: logarithmic axes (y_log too)
//! ```
//!
//! Every `[[vary]]` table is one factor of the grid: a single `key` with its `values` (or
//! `range`), or linked `keys` with a `name` and one row of `values` per setting (no
//! `range`); `labels` belong to linked tables only. Keys and names are used once across the
//! tables, and every key must already exist in the base scenario. Grid point `i` (the first
//! `[[vary]]` varies slowest) is the base with its keys replaced, parsed as `STUDY[point i]`
//! and run into `OUT/points/NNN/`; the points run in parallel. `OUT/results.csv` (one row
//! per finished point: index, for every table its label under its `name` where it has
//! labels and the value of every key, then every result and its `<name>_error`) is
//! rewritten atomically after each point, the plots at the end. A plot has one curve per
//! combination of the tables other than x's; `series` (a table's key or a linked table's
//! name, or a list of them) puts those first in the legend, which shows a row's label or
//! `key = value` for each of its keys, the parts joined with ", ". A point whose
//! `point.json` holds the fingerprint of its scenario (its tables and the contents of the
//! files it reads, [`crate::scenario::changes::inputs`]) and whose `summary.json` says
//! `"interrupted": false` is finished and is not run again.
//!
//! The module, one concern per file:
//!
//! * `schema`: the study file as written ([`StudySpec`], [`Vary`], [`Steps`],
//!   [`ResultColumn`], [`Plot`]);
//! * `grid`: the checked `[[vary]]` tables, the grid points and their scenario texts
//!   ([`Study::parse`]);
//! * `values`: TOML value helpers (replacing a dotted key, coercing numbers);
//! * `points`: running the grid points, in parallel, and skipping finished ones
//!   ([`Study::run`], [`SweepReport`]);
//! * `table`: a point's results and `results.csv`;
//! * `figure`: the plots, one curve per combination of the other tables.

mod figure;
mod grid;
mod points;
mod schema;
mod table;
mod values;

pub use grid::Study;
pub use points::SweepReport;
pub use schema::{Plot, ResultColumn, Steps, StudySpec, Vary};

use crate::error::{Error, InvalidParameter};
use std::path::Path;

fn invalid(path: &Path, key: impl Into<String>, value: impl ToString, allowed: &str) -> Error {
    Error::Invalid {
        path: path.to_path_buf(),
        invalid: InvalidParameter::new(key, value, allowed),
    }
}
