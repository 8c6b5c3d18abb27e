//! The shared writer of VTK XML `UnstructuredGrid` files, ASCII or appended raw binary.

use std::io::{self, Write};

use glam::{DMat3, DVec3};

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
    /// `Float64`, nine components: a tensor's rows (T_xx T_xy T_xz T_yx … T_zz), VTK's
    /// order for tensors.
    Tensor(&'a str, &'a [DMat3]),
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

/// How the data arrays of a `.vtu` are stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VtkEncoding {
    /// Text inside each `DataArray`, full round-trip precision (the default).
    #[default]
    Ascii,
    /// VTK's appended raw binary: each `DataArray` names an `offset` into one
    /// `<AppendedData encoding="raw">` block after `_`, where every array is a UInt64 byte
    /// count (`header_type="UInt64"`) followed by its values, little-endian
    /// (`byte_order="LittleEndian"`). Read by ParaView, VTK and meshio.
    Raw,
}

/// The values of one array, as stored.
enum Values<'a> {
    F64(std::borrow::Cow<'a, [f64]>),
    I64(Vec<i64>),
    U8(Vec<u8>),
    U16(&'a [u16]),
    U32(&'a [u32]),
}

impl Values<'_> {
    fn type_name(&self) -> &'static str {
        match self {
            Values::F64(_) => "Float64",
            Values::I64(_) => "Int64",
            Values::U8(_) => "UInt8",
            Values::U16(_) => "UInt16",
            Values::U32(_) => "UInt32",
        }
    }

    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::U8(v) => v.len(),
            Values::U16(v) => v.len(),
            Values::U32(v) => v.len(),
        }
    }

    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.clone(),
            Values::U16(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        }
    }

    /// Entry `i` as text (floats to round-trip precision).
    fn text(&self, i: usize) -> String {
        match self {
            Values::F64(v) => Exact(v[i]).to_string(),
            Values::I64(v) => v[i].to_string(),
            Values::U8(v) => v[i].to_string(),
            Values::U16(v) => v[i].to_string(),
            Values::U32(v) => v[i].to_string(),
        }
    }
}

fn flatten(v: &[DVec3]) -> Values<'static> {
    Values::F64(
        v.iter()
            .flat_map(|x| x.to_array())
            .collect::<Vec<_>>()
            .into(),
    )
}

/// The rows of each tensor, one after the other (glam stores columns: the transpose's
/// columns are the rows).
fn flatten_rows(v: &[DMat3]) -> Values<'static> {
    Values::F64(
        v.iter()
            .flat_map(|m| m.transpose().to_cols_array())
            .collect::<Vec<_>>()
            .into(),
    )
}

/// Writes `DataArray`s in one encoding, keeping the appended blocks for the end.
struct Arrays<'w> {
    w: &'w mut dyn Write,
    encoding: VtkEncoding,
    appended: Vec<u8>,
}

impl Arrays<'_> {
    /// One `DataArray` of `components` per tuple, written as text `per_row` values a line.
    fn array(
        &mut self,
        name: &str,
        (components, per_row): (usize, usize),
        extra: &str,
        values: Values<'_>,
    ) -> io::Result<()> {
        let head = format!(
            "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{components}\"{extra}",
            values.type_name(),
            escape_attribute(name)
        );
        match self.encoding {
            VtkEncoding::Ascii => {
                writeln!(self.w, "{head} format=\"ascii\">")?;
                let per_row = per_row.max(1);
                for row in 0..values.len() / per_row {
                    let cells: Vec<String> = (0..per_row)
                        .map(|c| values.text(row * per_row + c))
                        .collect();
                    writeln!(self.w, "{}", cells.join(" "))?;
                }
                writeln!(self.w, "</DataArray>")
            }
            VtkEncoding::Raw => {
                let offset = self.appended.len();
                let bytes = values.bytes();
                self.appended
                    .extend_from_slice(&(bytes.len() as u64).to_le_bytes());
                self.appended.extend_from_slice(&bytes);
                writeln!(self.w, "{head} format=\"appended\" offset=\"{offset}\"/>")
            }
        }
    }
}

/// Writes a complete `.vtu` file in `encoding`: `field_data` (one `Float64` tuple each,
/// e.g. ParaView's `TimeValue`), the points, the per-point arrays and the cells.
pub(super) fn write_unstructured_grid(
    w: &mut dyn Write,
    field_data: &[(&str, f64)],
    points: &[DVec3],
    point_data: &[PointArray<'_>],
    cells: &UniformCells<'_>,
    encoding: VtkEncoding,
) -> io::Result<()> {
    let n_cells = cells.connectivity.len() / cells.points_per_cell;
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "<UnstructuredGrid>")?;
    let mut out = Arrays {
        w,
        encoding,
        appended: Vec::new(),
    };
    if !field_data.is_empty() {
        writeln!(out.w, "<FieldData>")?;
        for (name, value) in field_data {
            out.array(
                name,
                (1, 1),
                " NumberOfTuples=\"1\"",
                Values::F64(vec![*value].into()),
            )?;
        }
        writeln!(out.w, "</FieldData>")?;
    }
    writeln!(
        out.w,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{n_cells}\">",
        points.len()
    )?;
    writeln!(out.w, "<PointData>")?;
    for array in point_data {
        let (name, components, values) = match array {
            PointArray::Scalar(name, v) => (*name, 1, Values::F64((*v).into())),
            PointArray::Vector(name, v) => (*name, 3, flatten(v)),
            PointArray::Tensor(name, v) => (*name, 9, flatten_rows(v)),
            PointArray::UInt16(name, v) => (*name, 1, Values::U16(v)),
            PointArray::UInt32(name, v) => (*name, 1, Values::U32(v)),
            PointArray::Index(name) => (*name, 1, Values::I64((0..points.len() as i64).collect())),
        };
        out.array(name, (components, components), "", values)?;
    }
    writeln!(out.w, "</PointData>")?;
    writeln!(out.w, "<Points>")?;
    out.array("position", (3, 3), "", flatten(points))?;
    writeln!(out.w, "</Points>")?;
    writeln!(out.w, "<Cells>")?;
    let connectivity = cells.connectivity.iter().map(|&c| c as i64).collect();
    out.array(
        "connectivity",
        (1, cells.points_per_cell),
        "",
        Values::I64(connectivity),
    )?;
    let offsets = (1..=n_cells)
        .map(|k| (k * cells.points_per_cell) as i64)
        .collect();
    out.array("offsets", (1, 1), "", Values::I64(offsets))?;
    out.array(
        "types",
        (1, 1),
        "",
        Values::U8(vec![cells.cell_type; n_cells]),
    )?;
    writeln!(out.w, "</Cells>")?;
    writeln!(out.w, "</Piece>")?;
    writeln!(out.w, "</UnstructuredGrid>")?;
    if encoding == VtkEncoding::Raw {
        write!(out.w, "<AppendedData encoding=\"raw\">\n_")?;
        out.w.write_all(&out.appended)?;
        writeln!(out.w, "\n</AppendedData>")?;
    }
    writeln!(out.w, "</VTKFile>")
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
