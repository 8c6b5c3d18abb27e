//! The shared writer of VTK XML `UnstructuredGrid` files in ASCII format.

use std::io::{self, Write};

use glam::DVec3;

use crate::io::number::Exact;

/// `VTK_VERTEX`: a cell of one point.
pub(super) const VTK_VERTEX: u8 = 1;
/// `VTK_LINE`: a cell of two points.
pub(super) const VTK_LINE: u8 = 3;

/// One per-point data array.
pub(super) enum PointArray<'a> {
    /// `Float64`, one component.
    Scalar(&'a str, &'a [f64]),
    /// `Float64`, three components.
    Vector(&'a str, &'a [DVec3]),
    /// `UInt16`, one component.
    UInt16(&'a str, &'a [u16]),
    /// `UInt32`, one component.
    UInt32(&'a str, &'a [u32]),
    /// `Int64` 0, 1, …, n−1: the index of each point.
    Index(&'a str),
}

/// Cells that all have the same type and number of points.
pub(super) struct UniformCells<'a> {
    /// VTK cell type code.
    pub cell_type: u8,
    /// Point indices, `points_per_cell` per cell.
    pub connectivity: &'a [u64],
    /// Number of points of each cell.
    pub points_per_cell: usize,
}

/// Writes a complete `.vtu` file: `field_data` (one `Float64` tuple each, e.g. ParaView's
/// `TimeValue`), the points, the per-point arrays and the cells.
pub(super) fn write_unstructured_grid(
    w: &mut dyn Write,
    field_data: &[(&str, f64)],
    points: &[DVec3],
    point_data: &[PointArray<'_>],
    cells: &UniformCells<'_>,
) -> io::Result<()> {
    let n_cells = cells.connectivity.len() / cells.points_per_cell;
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "<UnstructuredGrid>")?;
    if !field_data.is_empty() {
        writeln!(w, "<FieldData>")?;
        for (name, value) in field_data {
            begin_array(w, "Float64", name, 1, " NumberOfTuples=\"1\"")?;
            writeln!(w, "{}", Exact(*value))?;
            end_array(w)?;
        }
        writeln!(w, "</FieldData>")?;
    }
    writeln!(
        w,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{n_cells}\">",
        points.len()
    )?;
    writeln!(w, "<PointData>")?;
    for array in point_data {
        write_point_array(w, array, points.len())?;
    }
    writeln!(w, "</PointData>")?;
    writeln!(w, "<Points>")?;
    write_vectors(w, "position", points)?;
    writeln!(w, "</Points>")?;
    writeln!(w, "<Cells>")?;
    begin_array(w, "Int64", "connectivity", 1, "")?;
    for cell in cells.connectivity.chunks(cells.points_per_cell) {
        write_row(w, cell.iter())?;
    }
    end_array(w)?;
    begin_array(w, "Int64", "offsets", 1, "")?;
    for k in 1..=n_cells {
        writeln!(w, "{}", k * cells.points_per_cell)?;
    }
    end_array(w)?;
    begin_array(w, "UInt8", "types", 1, "")?;
    for _ in 0..n_cells {
        writeln!(w, "{}", cells.cell_type)?;
    }
    end_array(w)?;
    writeln!(w, "</Cells>")?;
    writeln!(w, "</Piece>")?;
    writeln!(w, "</UnstructuredGrid>")?;
    writeln!(w, "</VTKFile>")
}

fn write_point_array(w: &mut dyn Write, array: &PointArray<'_>, n_points: usize) -> io::Result<()> {
    match array {
        PointArray::Scalar(name, values) => {
            begin_array(w, "Float64", name, 1, "")?;
            for value in *values {
                writeln!(w, "{}", Exact(*value))?;
            }
            end_array(w)
        }
        PointArray::Vector(name, values) => write_vectors(w, name, values),
        PointArray::UInt16(name, values) => {
            begin_array(w, "UInt16", name, 1, "")?;
            for value in *values {
                writeln!(w, "{value}")?;
            }
            end_array(w)
        }
        PointArray::UInt32(name, values) => {
            begin_array(w, "UInt32", name, 1, "")?;
            for value in *values {
                writeln!(w, "{value}")?;
            }
            end_array(w)
        }
        PointArray::Index(name) => {
            begin_array(w, "Int64", name, 1, "")?;
            for i in 0..n_points {
                writeln!(w, "{i}")?;
            }
            end_array(w)
        }
    }
}

fn write_vectors(w: &mut dyn Write, name: &str, values: &[DVec3]) -> io::Result<()> {
    begin_array(w, "Float64", name, 3, "")?;
    for v in values {
        write_row(w, v.to_array().iter().map(|x| Exact(*x)))?;
    }
    end_array(w)
}

fn write_row<T: std::fmt::Display>(
    w: &mut dyn Write,
    values: impl Iterator<Item = T>,
) -> io::Result<()> {
    for (i, value) in values.enumerate() {
        if i > 0 {
            w.write_all(b" ")?;
        }
        write!(w, "{value}")?;
    }
    w.write_all(b"\n")
}

fn begin_array(
    w: &mut dyn Write,
    type_name: &str,
    name: &str,
    components: usize,
    extra_attributes: &str,
) -> io::Result<()> {
    writeln!(
        w,
        "<DataArray type=\"{type_name}\" Name=\"{}\" NumberOfComponents=\"{components}\"{extra_attributes} format=\"ascii\">",
        escape_attribute(name)
    )
}

fn end_array(w: &mut dyn Write) -> io::Result<()> {
    writeln!(w, "</DataArray>")
}

/// Escapes the characters that may not appear literally in a double-quoted XML attribute.
pub(super) fn escape_attribute(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}
