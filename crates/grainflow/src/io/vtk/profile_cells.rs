//! A grid profile's time averages as a `.vtu` of points at the cell centres.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::xml::{write_unstructured_grid, PointArray, UniformCells, VtkEncoding, VTK_VERTEX};
use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::measure::profile::CellAverage;
use crate::measure::Estimate;

/// Writes the means of `cells` (from [`crate::measure::profile::ProfileSeries::averages`])
/// to `path` atomically: one point per cell centre with the arrays `solid_fraction`,
/// `velocity`, `temperature`, `stress` (kinetic + contact, nine components row by row) and
/// `contact_stress`; the standard errors are in `profile.csv`. In ParaView, a *Point
/// Gaussian* representation or *Resample To Image* makes it a map.
pub fn write_profile_vtu(path: &Path, cells: &[CellAverage]) -> Result<()> {
    let points: Vec<DVec3> = cells.iter().map(|c| c.centre).collect();
    let means = |f: &dyn Fn(&CellAverage) -> Estimate| -> Vec<f64> {
        cells.iter().map(|c| f(c).mean).collect()
    };
    let tensor = |t: &[[Estimate; 3]; 3]| {
        DMat3::from_cols_array_2d(&[0, 1, 2].map(|j| [0, 1, 2].map(|i| t[i][j].mean)))
    };
    let solid = means(&|c| c.solid_fraction);
    let temperature = means(&|c| c.temperature);
    let velocity: Vec<DVec3> = cells
        .iter()
        .map(|c| DVec3::from_array(c.velocity.map(|e| e.mean)))
        .collect();
    let stress: Vec<DMat3> = cells.iter().map(|c| tensor(&c.stress)).collect();
    let contact: Vec<DMat3> = cells.iter().map(|c| tensor(&c.contact_stress)).collect();
    let point_data = [
        PointArray::Scalar("solid_fraction", &solid),
        PointArray::Vector("velocity", &velocity),
        PointArray::Scalar("temperature", &temperature),
        PointArray::Tensor("stress", &stress),
        PointArray::Tensor("contact_stress", &contact),
    ];
    let connectivity: Vec<u64> = (0..cells.len() as u64).collect();
    let vertices = UniformCells {
        cell_type: VTK_VERTEX,
        connectivity: &connectivity,
        points_per_cell: 1,
    };
    write_atomic_with(path, |w| {
        write_unstructured_grid(w, &[], &points, &point_data, &vertices, VtkEncoding::Ascii)
    })
}
