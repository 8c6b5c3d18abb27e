//! Spheres from a CSV table (`[[particles]] kind = "csv"`), as YADE, pandas or a
//! spreadsheet write them.
//!
//! The first line is a header of column names, separated by commas (spaces around a
//! name or value are ignored); every further non-empty line is one sphere. Columns:
//!
//! | column | meaning | |
//! |---|---|---|
//! | `x`, `y`, `z` | centre | required |
//! | `diameter` or `radius` | size | exactly one of the two |
//! | `vx`, `vy`, `vz` | velocity | optional, 0 when absent |
//! | `wx`, `wy`, `wz` | angular velocity | optional, 0 when absent |
//! | `material` | material name | optional (else the set's `material` key) |
//! | `id` | ignored (the spheres keep the file's order) | optional |
//!
//! Any other column name is refused, so that a misspelt `vx` cannot silently leave the
//! spheres at rest. Numbers must be finite.

use glam::DVec3;

use crate::error::{check_size, MAX_SPHERES};
use crate::io::columns::{size_column, Row};
use crate::io::lammps_data::FileError;

/// One sphere of a CSV file.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvSphere {
    /// 1-based line number.
    pub line: usize,
    /// Centre.
    pub pos: DVec3,
    /// Diameter (twice the `radius` column when that one is given).
    pub diameter: f64,
    /// Velocity.
    pub vel: DVec3,
    /// Angular velocity.
    pub omega: DVec3,
    /// The `material` column, when there is one.
    pub material: Option<String>,
}

/// Column names a file may use.
pub const CSV_COLUMNS: [&str; 13] = [
    "x", "y", "z", "diameter", "radius", "vx", "vy", "vz", "wx", "wy", "wz", "material", "id",
];

/// Reads the spheres of a CSV file from `text`.
pub fn read_csv_particles(text: &str) -> Result<Vec<CsvSphere>, FileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(n, l)| (n + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((header_line, header)) = lines.next() else {
        return Err(FileError::at(
            1,
            "the file is empty: a header row is needed",
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |name: &str| names.iter().position(|n| *n == name);
    for (i, name) in names.iter().enumerate() {
        if !CSV_COLUMNS.contains(name) {
            return Err(FileError::at(
                header_line,
                format!(
                    "column {} {name:?}: unknown; the columns are {}",
                    i + 1,
                    CSV_COLUMNS.join(", ")
                ),
            ));
        }
        if names[..i].contains(name) {
            return Err(FileError::at(
                header_line,
                format!("column {name:?}: given twice"),
            ));
        }
    }
    let required = |name: &str| {
        column(name).ok_or_else(|| {
            FileError::at(
                header_line,
                format!("no column {name:?}: the header needs x, y, z and diameter (or radius)"),
            )
        })
    };
    let centre = [required("x")?, required("y")?, required("z")?];
    let (size, size_scale) = size_column(&names, header_line, || {
        "no column \"diameter\": the header needs x, y, z and diameter (or radius)".into()
    })?;
    let optional = |names: [&str; 3]| names.map(column);
    let velocity = optional(["vx", "vy", "vz"]);
    let spin = optional(["wx", "wy", "wz"]);
    let material = column("material");
    let rows = text.lines().count().saturating_sub(1);
    check_size("rows", rows as f64, MAX_SPHERES, "spheres")
        .map_err(|e| FileError::at(0, format!("{rows} rows: {}", e.allowed)))?;
    let mut spheres = Vec::with_capacity(rows);
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(FileError::at(
                line,
                format!(
                    "{} fields: the header names {} columns",
                    fields.len(),
                    names.len()
                ),
            ));
        }
        let row = Row {
            line,
            names: &names,
            fields: &fields,
        };
        spheres.push(CsvSphere {
            line,
            pos: row.vector(centre.map(Some))?,
            diameter: size_scale * row.number(size)?,
            vel: row.vector(velocity)?,
            omega: row.vector(spin)?,
            material: material.map(|c| fields[c].to_string()),
        });
    }
    Ok(spheres)
}
