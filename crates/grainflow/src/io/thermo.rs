//! The thermo time series (`thermo.csv`): one row of named scalars per output interval.
//!
//! The table lives in memory (and in the checkpoint, so a continued run keeps its history)
//! and is rewritten whole, atomically, at each output. Rewriting costs O(rows) per output,
//! which is negligible next to a simulation step for the few thousand rows a run writes,
//! and it keeps the file consistent with the checkpoint after a restart.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::io::atomic::write_atomic;
use crate::io::number::Exact;
use crate::io::units::thermo_column;

/// Rows of named scalars with a fixed set of columns.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ThermoTable {
    /// Column names, fixed by the first [`ThermoTable::push`].
    pub columns: Vec<String>,
    /// One entry per column in every row.
    pub rows: Vec<Vec<f64>>,
}

impl ThermoTable {
    /// An empty table; the first row pushed fixes the columns.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a row of `(column, value)` pairs.
    ///
    /// # Panics
    /// If the names differ from those of the first row (in name or order): the columns
    /// are chosen by code, not by the user, so a mismatch is a bug in the caller.
    pub fn push(&mut self, row: &[(&str, f64)]) {
        if self.columns.is_empty() && self.rows.is_empty() {
            self.columns = row.iter().map(|(name, _)| name.to_string()).collect();
        } else {
            let names: Vec<&str> = row.iter().map(|(name, _)| *name).collect();
            assert!(
                names.iter().eq(self.columns.iter()),
                "thermo row columns {names:?} differ from the table's {:?}",
                self.columns
            );
        }
        self.rows
            .push(row.iter().map(|(_, value)| *value).collect());
    }

    /// The table as CSV: a header line of column names, then one line per row, values
    /// separated by `,` and written with the shortest digits that parse back to the same
    /// `f64` (so no precision is lost between a run and its post-processing).
    pub fn to_csv(&self) -> String {
        let mut text = self.columns.join(",");
        text.push('\n');
        for row in &self.rows {
            for (i, value) in row.iter().enumerate() {
                if i > 0 {
                    text.push(',');
                }
                write!(text, "{}", Exact(*value)).expect("writing to a String cannot fail");
            }
            text.push('\n');
        }
        text
    }

    /// Writes [`ThermoTable::to_csv`] to `path` atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.to_csv().as_bytes())
    }

    /// The sidecar `thermo.columns.csv`: a header `column,dimension,description`, then one
    /// line per column of the table, in order, from [`crate::io::units`] (a column nobody
    /// described gets empty fields; the tests see that none does). Descriptions are
    /// quoted, as they may hold commas.
    pub fn columns_csv(&self) -> String {
        let mut text = String::from("column,dimension,description\n");
        for name in &self.columns {
            let (dimension, description) =
                thermo_column(name).map_or(("", ""), |q| (q.dimension, q.description));
            writeln!(
                text,
                "{name},{dimension},\"{}\"",
                description.replace('"', "\"\"")
            )
            .expect("writing to a String cannot fail");
        }
        text
    }
}
