//! The outline of the simulation cell as a `.vtu` of twelve lines.

use std::path::Path;

use glam::DVec3;

use super::xml::{write_unstructured_grid, UniformCells, VtkEncoding, VTK_LINE};
use crate::domain::Domain;
use crate::error::Result;
use crate::io::atomic::write_atomic_with;
use crate::io::cell::cell_edges;

/// Corner pairs of the twelve edges; corner `k` has bits (x, y, z) = (k & 1, k & 2, k & 4).
const EDGES: [u64; 24] = [
    0, 1, 2, 3, 4, 5, 6, 7, // along a
    0, 2, 1, 3, 4, 6, 5, 7, // along b
    0, 4, 1, 5, 2, 6, 3, 7, // along c
];

/// Writes the cell of `domain` to `path` atomically as eight corners joined by twelve
/// `VTK_LINE` cells, so ParaView draws it as a wireframe whatever the representation.
///
/// With Lees–Edwards shear the cell is the sheared parallelepiped whose top face is shifted
/// by the current offset reduced to [−L_x/2, L_x/2] (see the cell convention in
/// `io::cell`, shared with the LAMMPS dump's tilt); as the offset changes, a run writes
/// one box file per snapshot (`box.NNNNNNNNN.vtu` in `box.pvd`) to follow it.
pub fn write_box_vtu(path: &Path, domain: &Domain) -> Result<()> {
    let [a, b, c] = cell_edges(domain);
    let corners: Vec<DVec3> = (0..8)
        .map(|k| {
            let bit = |mask: usize| if k & mask != 0 { 1.0 } else { 0.0 };
            domain.lo + bit(1) * a + bit(2) * b + bit(4) * c
        })
        .collect();
    let cells = UniformCells {
        cell_type: VTK_LINE,
        connectivity: &EDGES,
        points_per_cell: 2,
    };
    write_atomic_with(path, |w| {
        write_unstructured_grid(w, &[], &corners, &[], &cells, VtkEncoding::Ascii)
    })
}
