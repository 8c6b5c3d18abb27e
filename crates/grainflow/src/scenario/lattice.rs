//! Cubic lattices: simple cubic (sc) and face-centred cubic (fcc), the one builder of
//! lattice starts (scenario `[[particles]] kind = "lattice"`, the hard-sphere benchmarks'
//! simple-cubic start, the tests' and benchmarks' lattice gases).
//!
//! [`Lattice::cube`] lays `n`³ cells of a given edge from the origin. [`Lattice::fit`]
//! fills a region: a region of edge L_i holds n_i = max(1, round(L_i / a)) cells along axis i, and the cell
//! edge along that axis becomes L_i / n_i, so that the lattice fills the region exactly
//! and tiles a periodic box without a seam; the requested edge a is a target that is met
//! to within half a cell over the region (to round-off when L_i is a multiple of a).
//! Points sit at lo + a_i (i + ½) (sc) or at lo + a_i (i + b) with the fcc basis
//! b ∈ {(¼,¼,¼), (¾,¾,¼), (¾,¼,¾), (¼,¾,¾)}.

use super::schema::{LatticeKind, Region};
use glam::DVec3;
use std::f64::consts::PI;

/// The fcc basis, in units of the cell edge.
const FCC_BASIS: [[f64; 3]; 4] = [
    [0.25, 0.25, 0.25],
    [0.75, 0.75, 0.25],
    [0.75, 0.25, 0.75],
    [0.25, 0.75, 0.75],
];

impl LatticeKind {
    /// Points per cubic cell.
    pub fn points_per_cell(self) -> usize {
        match self {
            LatticeKind::Sc => 1,
            LatticeKind::Fcc => 4,
        }
    }

    /// Cell edge that gives solid fraction `nu` for spheres of diameter `d`:
    /// ν = k (π/6) d³ / a³ with k points per cell.
    pub fn spacing_for_solid_fraction(self, d: f64, nu: f64) -> f64 {
        d * (self.points_per_cell() as f64 * PI / (6.0 * nu)).cbrt()
    }

    /// Nearest-neighbour distance in a lattice of cell edges `cell`.
    pub fn nearest_distance(self, cell: DVec3) -> f64 {
        match self {
            LatticeKind::Sc => cell.min_element(),
            // Face diagonals: half the diagonal of the smallest face.
            LatticeKind::Fcc => {
                let [x, y, z] = cell.to_array();
                0.5 * [x.hypot(y), y.hypot(z), z.hypot(x)]
                    .into_iter()
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// A lattice laid out in a region: built by [`Lattice::fit`] or [`Lattice::cube`].
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// Lattice type.
    pub kind: LatticeKind,
    /// Lower corner of the region.
    pub origin: DVec3,
    /// Cells along each axis.
    pub cells: [usize; 3],
    /// Cell edge along each axis (the region's edge over the cell count).
    pub cell: DVec3,
}

impl Lattice {
    /// The lattice of type `kind` with cells as close to `spacing` as fit `region`.
    pub fn fit(kind: LatticeKind, region: &Region, spacing: f64) -> Lattice {
        let size = region.hi - region.lo;
        let cells = size
            .to_array()
            .map(|l| ((l / spacing).round() as usize).max(1));
        let cell = size / DVec3::new(cells[0] as f64, cells[1] as f64, cells[2] as f64);
        Lattice {
            kind,
            origin: region.lo,
            cells,
            cell,
        }
    }

    /// `n`³ cells of edge `edge` from the origin, filling the cube [0, n·edge]³; its points
    /// are edge·(i + b) exactly, for cell corner i and basis point b.
    pub fn cube(kind: LatticeKind, n: usize, edge: f64) -> Lattice {
        Lattice {
            kind,
            origin: DVec3::ZERO,
            cells: [n; 3],
            cell: DVec3::splat(edge),
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.cells.iter().product::<usize>() * self.kind.points_per_cell()
    }

    /// True when the lattice has no points (never, since every axis has a cell).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points, x fastest, then y, then z, basis points innermost.
    pub fn points(&self) -> Vec<DVec3> {
        let basis: &[[f64; 3]] = match self.kind {
            LatticeKind::Sc => &[[0.5; 3]],
            LatticeKind::Fcc => &FCC_BASIS,
        };
        let mut out = Vec::with_capacity(self.len());
        for k in 0..self.cells[2] {
            for j in 0..self.cells[1] {
                for i in 0..self.cells[0] {
                    let corner = DVec3::new(i as f64, j as f64, k as f64);
                    for b in basis {
                        out.push(self.origin + (corner + DVec3::from_array(*b)) * self.cell);
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fcc_at_its_spacing_has_touching_neighbours_at_the_close_packed_fraction() {
        let a = LatticeKind::Fcc.spacing_for_solid_fraction(1.0, PI / 18f64.sqrt());
        assert!((LatticeKind::Fcc.nearest_distance(DVec3::splat(a)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sc_lattice_fits_its_region() {
        let region = Region {
            lo: DVec3::ZERO,
            hi: DVec3::new(4.0, 4.0, 2.0),
        };
        let l = Lattice::fit(LatticeKind::Sc, &region, 1.02);
        assert_eq!(l.cells, [4, 4, 2]);
        let p = l.points();
        assert_eq!(p.len(), 32);
        assert_eq!(p[0], DVec3::splat(0.5));
        assert_eq!(p[31], DVec3::new(3.5, 3.5, 1.5));
    }
}
