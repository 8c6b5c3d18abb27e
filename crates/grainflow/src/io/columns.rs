//! Named columns of the particle tables that are read by header (`kind = "csv"`,
//! `kind = "lammps_dump"`): the size column and the numbers of one row.

use glam::DVec3;

use crate::io::lammps_data::{finite, FileError};

/// The size column among `names` (the header on line `header_line`) and the factor that
/// makes it a diameter: `diameter` (× 1) or `radius` (× 2), exactly one of the two;
/// `missing` is the message when neither is there.
pub(crate) fn size_column(
    names: &[&str],
    header_line: usize,
    missing: impl FnOnce() -> String,
) -> Result<(usize, f64), FileError> {
    let column = |name: &str| names.iter().position(|n| *n == name);
    match (column("diameter"), column("radius")) {
        (Some(c), None) => Ok((c, 1.0)),
        (None, Some(c)) => Ok((c, 2.0)),
        (Some(_), Some(_)) => Err(FileError::at(
            header_line,
            "columns \"diameter\" and \"radius\": give one of the two, not both",
        )),
        (None, None) => Err(FileError::at(header_line, missing())),
    }
}

/// One row of a table: its fields, read by column index, errors naming the column.
pub(crate) struct Row<'a> {
    /// 1-based line number.
    pub line: usize,
    /// The header's column names.
    pub names: &'a [&'a str],
    /// The row's fields, one per name.
    pub fields: &'a [&'a str],
}

impl Row<'_> {
    /// Column `c` as a finite number.
    pub fn number(&self, c: usize) -> Result<f64, FileError> {
        finite(self.line, self.names[c], self.fields[c])
    }

    /// The vector of three columns, an absent column (`None`) giving 0.
    pub fn vector(&self, columns: [Option<usize>; 3]) -> Result<DVec3, FileError> {
        let mut v = DVec3::ZERO;
        for (axis, c) in columns.iter().enumerate() {
            if let Some(c) = *c {
                v[axis] = self.number(c)?;
            }
        }
        Ok(v)
    }
}
